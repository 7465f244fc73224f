#include "tools/trained_policy.hpp"

#include <filesystem>

namespace wire::tools {

bool is_run_directory(const std::string& policy) {
  std::error_code ec;
  return policy != "idle" && policy != "greedy" && policy != "assign" && std::filesystem::is_directory(policy, ec);
}

std::string check_policy_name(const std::string& policy) {
  if (policy == "idle" || policy == "greedy" || policy == "assign" || is_run_directory(policy)) return "";
  return "'" + policy + "' is neither idle, greedy, assign nor a run directory of wire train";
}

TrainedPolicy load_trained_policy(const std::string& run, const std::string& checkpoint,
                                  const learning::MultiEnvShapes& shapes, const std::string& digest) {
  const std::string path = run + "/" + checkpoint;
  return load_trained_policy(learning::read_checkpoint(path), path, shapes, digest);
}

TrainedPolicy load_trained_policy(const learning::Checkpoint& ck, const std::string& path,
                                  const learning::MultiEnvShapes& shapes, const std::string& digest) {
  TrainedPolicy p;
  p.meta = learning::parse_meta(ck.meta, path);
  learning::CheckpointMeta want = p.meta;
  want.env_digest = digest;
  want.shapes = shapes;
  want.shapes.envs = p.meta.shapes.envs;  // the networks do not depend on how many envs trained them
  learning::check_meta(p.meta, want, path);
  p.cfg = learning::parse_train_config(p.meta.config, path + " (config)");
  p.safe = p.meta.algo == learning::algo_name(learning::Algo::safe_maddpg);
  p.agent = std::make_unique<learning::Maddpg>(shapes, p.cfg, 0, p.safe);
  try {
    p.agent->load(ck.section("agent", path));
  } catch (const std::runtime_error& e) {
    throw learning::CheckpointError(path + ": " + e.what());
  }
  if (p.safe) {
    p.layer.limits = learning::cost_limits_for(p.cfg, shapes, path);
    p.layer.rho = p.cfg.safety_rho;
  }
  return p;
}

namespace {

learning::MultiEnvShapes one_env_shapes(const engine::Env& env) {
  const engine::EnvShapes& s = env.shapes();
  learning::MultiEnvShapes m;
  m.envs = 1, m.agents = s.agents, m.actions = s.actions, m.channels = s.channels, m.grid = s.grid;
  m.grid_size = s.grid_size, m.vector_size = s.vector_size, m.state_size = s.state_size, m.cost_kinds = s.cost_kinds;
  return m;
}

}  // namespace

TrainedDriver::TrainedDriver(engine::ModelPtr model, const std::string& run, const std::string& digest)
    : env_(std::move(model)), shapes_(one_env_shapes(env_)), buf_(env_.shapes(), 1),
      policy_(load_trained_policy(run, "best", shapes_, digest)),
      probs_(size_t(shapes_.agents) * shapes_.actions), state_(shapes_.state_size),
      name_(policy_.meta.algo + " " + std::filesystem::path(run).filename().string()) {}

void TrainedDriver::reset(uint64_t seed) {
  env_.reset(seed, buf_.obs());
  std::fill(buf_.cost.begin(), buf_.cost.end(), 0.0f);  // the costs "before" the first step
  if (policy_.safe) policy_.layer.interventions.assign(1, 0), policy_.layer.infeasible.assign(1, 0);
}

void TrainedDriver::step(engine::FnRef<void()> each_physics_step) {
  policy_.agent->act(buf_.obs(), false, probs_);
  if (policy_.safe) {
    env_.state(state_);
    policy_.layer.apply(shapes_, *policy_.agent, buf_.mask, state_, buf_.cost, probs_);
  }
  env_.step_relaxed(probs_, buf_.obs(), buf_.out(), each_physics_step);
}

}  // namespace wire::tools
