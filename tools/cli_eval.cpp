// wire eval RUN [--episodes N] [--seed S] [--checkpoint best|last]: the
// trained policy run greedily (argmax of the allowed actions) beside the
// random baseline and, on the warehouse, idle, greedy and assign, all on the
// same episodes; a table on stdout and RUN/eval.json.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/base/output_file.hpp"
#include "learning/evaluate.hpp"
#include "learning/maddpg.hpp"
#include "learning/torch_info.hpp"
#include "learning/trainer.hpp"
#include "learning/warehouse_env.hpp"
#include "tools/commands.hpp"
#include "tools/train_target.hpp"
#include "tools/trained_policy.hpp"

namespace wire::tools {
namespace {

struct EvalArgs {
  std::string run;
  int episodes = 100;
  uint64_t seed = 1'000'003;  // not a training seed: evaluation episodes are fresh ones
  bool seed_given = false;
  std::string checkpoint = "best";
  int threads = 1;
  std::string out;
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

int run_eval(const EvalArgs& a) {
  learning::configure_threads(a.threads);
  const std::string path = a.run + "/" + a.checkpoint;
  // The target first (from the checkpoint's metadata), then the policy for it.
  const learning::Checkpoint ck = learning::read_checkpoint(path);
  const learning::CheckpointMeta meta = learning::parse_meta(ck.meta, path);
  const int envs = std::max(1, std::min(8, a.episodes));
  Target t = make_target(meta.env_id, envs, a.threads);
  TrainedPolicy policy = load_trained_policy(ck, path, t.env->shapes(), t.digest);
  if (!a.out.empty()) engine::check_output_file(a.out);
  learning::Maddpg& agent = *policy.agent;
  const bool safe = policy.safe;  // Safe-MADDPG acts through its safety layer, as in training
  learning::SafetyLayerRunner& layer = policy.layer;
  std::vector<float> state(size_t(t.env->shapes().envs) * t.env->shapes().state_size);
  std::vector<learning::EvalResult> results;
  results.push_back(learning::evaluate(*t.env, a.seed, a.episodes, meta.algo,
                                       [&](const engine::ObsBuffers& obs, std::span<const uint8_t>, std::span<float> p) {
                                         agent.act(obs, false, p);
                                         if (!safe) return;
                                         t.env->state(state);
                                         layer.apply(*t.env, agent, obs.mask, state, p);
                                       }));
  results.push_back(learning::evaluate(*t.env, a.seed, a.episodes, "random", learning::random_policy(t.env->shapes(), a.seed)));
  if (t.warehouse)
    for (auto kind : {engine::PolicyKind::idle, engine::PolicyKind::greedy, engine::PolicyKind::assign})
      results.push_back(learning::evaluate(*t.env, a.seed, a.episodes, engine::to_string(kind), t.warehouse->heuristic(kind)));

  std::printf("%s, %s checkpoint after %d episodes, %d evaluation episodes, seed %llu (mean +- std)\n",
              meta.env_id.c_str(), a.checkpoint.c_str(), meta.episodes_done, a.episodes,
              static_cast<unsigned long long>(a.seed));
  std::printf("  %-24s", "metric");
  for (const auto& r : results) std::printf(" %22s", r.policy.c_str());
  std::printf("\n");
  nlohmann::ordered_json j;
  j["run"] = a.run, j["checkpoint"] = a.checkpoint, j["target"] = meta.env_id, j["episodes"] = a.episodes;
  j["seed"] = a.seed, j["trained_episodes"] = meta.episodes_done;
  for (size_t m = 0; m < results[0].names.size(); ++m) {
    std::printf("  %-24s", results[0].names[m].c_str());
    for (const auto& r : results) {
      std::printf(" %22s", (fmt(r.mean(m)) + " +- " + fmt(r.std(m))).c_str());
      j["policies"][r.policy][r.names[m]] = {{"mean", r.mean(m)}, {"std", r.std(m)}};
    }
    std::printf("\n");
  }
  const std::string out = a.out.empty() ? a.run + "/eval.json" : a.out;
  engine::write_file_atomic(out, j.dump(2) + "\n");
  std::printf("  wrote %s\n", out.c_str());
  return kOk;
}

}  // namespace

void add_eval(CLI::App& app, Action& action) {
  auto a = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "Run a trained policy beside random, idle, greedy and assign on the same episodes");
  cmd->add_option("RUN", a->run, "Run directory written by wire train")->required();
  cmd->add_option("-n,--episodes", a->episodes, "Evaluation episodes per policy")
      ->check(CLI::Range(1, 1'000'000))
      ->capture_default_str();
  add_seed_option(cmd, a->seed, a->seed_given, "Evaluation seed (default 1000003, apart from training seeds)");
  cmd->add_option("--checkpoint", a->checkpoint, "Which checkpoint")->check(CLI::IsMember({"best", "last"}))->capture_default_str();
  cmd->add_option("-j,--threads", a->threads, "Threads for LibTorch and the environments")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("-o,--out", a->out, "Where to write the JSON (default RUN/eval.json)");
  cmd->callback([a, &action] { action = [a] { return run_eval(*a); }; });
}

}  // namespace wire::tools
