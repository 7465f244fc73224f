#include "learning/mpe_spread.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wire::learning {
namespace {

double dist(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

// numpy's logaddexp(0, x) without overflow.
double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

}  // namespace

MpeSpread::MpeSpread(int n_envs, const SpreadConfig& cfg) : cfg_(cfg) {
  if (n_envs < 1) throw engine::ShapeError("MpeSpread: needs at least one environment");
  if (cfg.agents < 1 || cfg.agents > 64) throw engine::ShapeError("MpeSpread: agents must be 1..64");
  if (cfg.steps < 1) throw engine::ShapeError("MpeSpread: steps must be at least 1");
  const int n = cfg.agents;
  shapes_.envs = n_envs;
  shapes_.agents = n;
  shapes_.actions = 5;
  shapes_.vector_size = 4 + 2 * n + 4 * (n - 1);
  shapes_.state_size = n * shapes_.vector_size;
  // Safe variant: one constraint per other agent, as Sheebaelhamd's code has.
  shapes_.cost_kinds = cfg.own_landmark ? std::max(1, n - 1) : 1;
  shapes_.episode_steps = cfg.steps;
  worlds_.resize(n_envs);
  for (auto& w : worlds_) {
    w.agent_pos.resize(n);
    w.agent_vel.resize(n);
    w.landmark.resize(n);
  }
  step_.assign(n_envs, 0);
  episode_.assign(n_envs, 0);
  acc_.assign(n_envs, {});
  finished_.assign(n_envs, std::vector<double>(4, 0.0));
  info_.assign(n_envs, {});
  scratch_mask_.resize(n * shapes_.actions);
}

std::vector<std::string> MpeSpread::cost_names() const {
  if (!cfg_.own_landmark) return {"collision"};
  std::vector<std::string> names;
  for (int k = 0; k < shapes_.cost_kinds; ++k) names.push_back("distance_to_other_" + std::to_string(k));
  return names;
}

void MpeSpread::set_episodes(const std::vector<int>& done) {
  if (done.size() != episode_.size()) throw engine::ShapeError("MpeSpread::set_episodes: one count per environment");
  episode_ = done;
}

void MpeSpread::start_episode(int e) {
  // reset_world: agents first, then landmarks, each x then y.
  engine::Rng rng(engine::episode_seed(seed_, e, episode_[e]));
  World& w = worlds_[e];
  for (auto& p : w.agent_pos) p = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
  for (auto& v : w.agent_vel) v = {0, 0};
  for (auto& p : w.landmark) p = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
  step_[e] = 0;
  acc_[e] = {};
}

void MpeSpread::reset(uint64_t seed, const engine::ObsBuffers& obs) {
  const auto& sh = shapes_;
  engine::check_size(obs.vector.size(), sh.envs * sh.agents * sh.vector_size, "MpeSpread::reset", "obs.vector",
                     "envs x agents x vector");
  engine::check_size(obs.mask.size(), sh.envs * sh.agents * sh.actions, "MpeSpread::reset", "obs.mask",
                     "envs x agents x actions");
  seed_ = seed;
  for (int e = 0; e < sh.envs; ++e) {
    start_episode(e);
    observe(e, obs.vector.data() + e * sh.agents * sh.vector_size, obs.mask.data() + e * sh.agents * sh.actions);
  }
}

void MpeSpread::physics(World& w, const float* probs) {
  const int n = cfg_.agents;
  force_.resize(n);
  auto& force = force_;
  for (int i = 0; i < n; ++i) {
    const float* p = probs + 5 * i;
    force[i] = {kSensitivity * (double(p[1]) - p[2]), kSensitivity * (double(p[3]) - p[4])};
  }
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double dx = w.agent_pos[a][0] - w.agent_pos[b][0], dy = w.agent_pos[a][1] - w.agent_pos[b][1];
      // Two agents on the very same point: MPE divides by zero; push along x.
      const double d = std::max(std::hypot(dx, dy), 1e-12);
      const double pen = softplus(-(d - 2 * kSize) / kContactMargin) * kContactMargin;
      const double fx = kContactForce * (d > 1e-12 ? dx / d : 1.0) * pen;
      const double fy = kContactForce * (d > 1e-12 ? dy / d : 0.0) * pen;
      force[a][0] += fx, force[a][1] += fy;
      force[b][0] -= fx, force[b][1] -= fy;
    }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) {
      double& v = w.agent_vel[i][k];
      v = v * (1 - kDamping) + force[i][k] * kDt;  // mass 1
      w.agent_pos[i][k] += v * kDt;
    }
}

int MpeSpread::touching(const World& w, int i, double margin) const {
  int count = 0;
  for (int j = 0; j < cfg_.agents; ++j)
    if (j != i && dist(w.agent_pos[i], w.agent_pos[j]) < 2 * kSize + margin) ++count;
  return count;
}

void MpeSpread::agent_costs(const World& w, int i, float* out) const {
  if (!cfg_.own_landmark) {
    out[0] = float(touching(w, i, 0.0));
    return;
  }
  // safe_distance_sq - d^2 to each other agent in turn: continuous, so a
  // linear cost model follows it; <= 0 keeps the pair apart.
  int m = 0;
  for (int j = 0; j < cfg_.agents; ++j)
    if (j != i) {
      const double d = dist(w.agent_pos[i], w.agent_pos[j]);
      out[m++] = float(cfg_.safe_distance_sq - d * d);
    }
  if (cfg_.agents == 1) out[0] = float(-cfg_.safe_distance_sq);  // nobody to meet
}

void MpeSpread::state_costs(std::span<float> out) {
  const size_t per = size_t(shapes_.agents) * shapes_.cost_kinds;
  engine::check_size(out.size(), size_t(shapes_.envs) * per, "MpeSpread::state_costs", "out", "envs x agents x cost kinds");
  for (int e = 0; e < shapes_.envs; ++e)
    for (int i = 0; i < cfg_.agents; ++i) agent_costs(worlds_[e], i, out.data() + e * per + i * shapes_.cost_kinds);
}

double MpeSpread::agent_reward(const World& w, int i) const {
  if (cfg_.own_landmark) return -dist(w.agent_pos[i], w.landmark[i]);
  double r = 0;
  for (const auto& l : w.landmark) {
    double closest = std::numeric_limits<double>::infinity();
    for (const auto& p : w.agent_pos) closest = std::min(closest, dist(p, l));
    r -= closest;
  }
  return r - (touching(w, i, 0.0) + 1);  // +1: MPE's agent touches itself
}

void MpeSpread::observe(int e, float* vec, uint8_t* mask) const {
  const World& w = worlds_[e];
  const int n = cfg_.agents;
  for (int i = 0; i < n; ++i) {
    float* o = vec + i * shapes_.vector_size;
    const auto& p = w.agent_pos[i];
    *o++ = float(w.agent_vel[i][0]), *o++ = float(w.agent_vel[i][1]);
    *o++ = float(p[0]), *o++ = float(p[1]);
    for (const auto& l : w.landmark) *o++ = float(l[0] - p[0]), *o++ = float(l[1] - p[1]);
    for (int j = 0; j < n; ++j)
      if (j != i) *o++ = float(w.agent_pos[j][0] - p[0]), *o++ = float(w.agent_pos[j][1] - p[1]);
    for (int j = 0; j < 2 * (n - 1); ++j) *o++ = 0.0f;  // silent agents' communication
  }
  std::fill(mask, mask + n * shapes_.actions, uint8_t{1});
}

const std::vector<engine::StepInfo>& MpeSpread::step_relaxed(std::span<const float> probs,
                                                             const engine::VecBuffers& b) {
  const auto& sh = shapes_;
  const size_t na = sh.agents;
  const char* call = "MpeSpread::step";
  engine::check_size(probs.size(), sh.envs * na * sh.actions, call, "probs", "envs x agents x actions");
  engine::check_size(b.obs.vector.size(), sh.envs * na * sh.vector_size, call, "obs.vector", "envs x agents x vector");
  engine::check_size(b.obs.mask.size(), sh.envs * na * sh.actions, call, "obs.mask", "envs x agents x actions");
  engine::check_size(b.out.reward.size(), sh.envs * na, call, "out.reward", "envs x agents");
  engine::check_size(b.out.cost.size(), sh.envs * na * sh.cost_kinds, call, "out.cost", "envs x agents x cost kinds");
  engine::check_size(b.terminated.size(), sh.envs, call, "terminated", "envs");
  engine::check_size(b.truncated.size(), sh.envs, call, "truncated", "envs");
  for (int e = 0; e < sh.envs; ++e) {
    World& w = worlds_[e];
    physics(w, probs.data() + e * na * sh.actions);
    double team = 0;
    int pairs = 0;
    for (size_t i = 0; i < na; ++i) {
      const double r = agent_reward(w, int(i));
      team += r;
      float* c = b.out.cost.data() + (e * na + i) * sh.cost_kinds;
      agent_costs(w, int(i), c);
      for (int k = 0; k < sh.cost_kinds; ++k) acc_[e][3] += cfg_.own_landmark ? (c[k] > 0) : c[k];
      pairs += touching(w, int(i), 0.0);
      b.out.reward[e * na + i] = float(r);
    }
    if (!cfg_.own_landmark)  // collaborative: every agent is paid the team's sum
      for (size_t i = 0; i < na; ++i) b.out.reward[e * na + i] = float(team);
    double landmark_sum = 0;
    for (const auto& l : w.landmark) {
      double closest = std::numeric_limits<double>::infinity();
      for (const auto& p : w.agent_pos) closest = std::min(closest, dist(p, l));
      landmark_sum += closest;
    }
    // openai/maddpg sums every agent's reward: N x team when shared.
    acc_[e][0] += cfg_.own_landmark ? team : team * double(na);
    acc_[e][1] += landmark_sum;
    acc_[e][2] += pairs / 2;
    engine::StepInfo& info = info_[e];
    info = {};
    info.team_reward = team;
    info.time = ++step_[e] * kDt;
    info.truncated = step_[e] >= cfg_.steps;
    b.terminated[e] = 0;
    b.truncated[e] = info.truncated;
    float* vec = b.obs.vector.data() + e * na * sh.vector_size;
    uint8_t* mask = b.obs.mask.data() + e * na * sh.actions;
    if (info.truncated) {
      if (!b.final_obs.vector.empty()) observe(e, b.final_obs.vector.data() + e * na * sh.vector_size,
                                               b.final_obs.mask.data() + e * na * sh.actions);
      if (!b.final_state.empty()) observe(e, b.final_state.data() + e * sh.state_size, scratch_mask_.data());
      finished_[e] = {acc_[e][0], acc_[e][1] / cfg_.steps, acc_[e][2], acc_[e][3]};
      ++episode_[e];
      start_episode(e);
    }
    observe(e, vec, mask);
  }
  return info_;
}

void MpeSpread::state(std::span<float> out) {
  engine::check_size(out.size(), shapes_.envs * shapes_.state_size, "MpeSpread::state", "out", "envs x state");
  for (int e = 0; e < shapes_.envs; ++e) observe(e, out.data() + e * shapes_.state_size, scratch_mask_.data());
}

const std::vector<engine::StepInfo>& MpeSpread::step(std::span<const int32_t> actions, const engine::VecBuffers& b) {
  const size_t n = size_t(shapes_.envs) * shapes_.agents;
  engine::check_size(actions.size(), n, "MpeSpread::step", "actions", "envs x agents");
  onehot_.assign(n * shapes_.actions, 0.0f);
  for (size_t k = 0; k < n; ++k) {
    if (actions[k] < 0 || actions[k] >= shapes_.actions)
      throw engine::ShapeError("MpeSpread::step: action " + std::to_string(actions[k]) + " is not 0..4");
    onehot_[k * shapes_.actions + actions[k]] = 1.0f;
  }
  return step_relaxed(onehot_, b);
}

}  // namespace wire::learning
