#include "learning/trainer.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <sstream>

#include "engine/base/error.hpp"
#include "engine/base/output_file.hpp"
#include "learning/maddpg.hpp"
#include "learning/replay.hpp"
#include "learning/safety_layer.hpp"
#include "learning/shaping.hpp"

namespace wire::learning {
namespace {

using Clock = std::chrono::steady_clock;

// The env's buffers of one step, the states and the joint relaxed actions.
struct Buffers : engine::EnvStorage {
  std::vector<float> state, probs, phi;  // phi: shaping potentials, per environment
  explicit Buffers(const MultiEnvShapes& s)
      : engine::EnvStorage(env_shapes(s), s.envs), state(size_t(s.envs) * s.state_size),
        probs(size_t(s.envs) * s.agents * s.actions), phi(s.envs) {}
};

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void get(std::istream& in, T& v) {
  in.read(reinterpret_cast<char*>(&v), sizeof v);
}

}  // namespace

struct Trainer::State {
  Buffers buf;
  Replay replay;
  Maddpg agent;
  engine::Rng rng;  // replay sampling
  ReplayBatch batch;
  int episodes_done = 0;
  int64_t env_steps = 0, transitions = 0, updates = 0, next_update = 0;
  double best = -1e300;
  bool boundary = true;  // the last checkpoint was taken as every episode started
  std::string csv;  // metrics.csv rows
  std::deque<std::vector<double>> window;  // the last episodes' metrics (for best and progress)
  UpdateStats since{};
  // Safe-MADDPG: the safety layer, with its counts in each running episode.
  bool safe = false;
  SafetyLayerRunner layer;
  std::vector<float> costs_now;
  double cost_model_loss = 0;
  int since_n = 0;

  State(const MultiEnvShapes& s, const TrainSpec& spec)
      : buf(s), replay(s, size_t(spec.cfg.replay_capacity)),
        agent(s, spec.cfg, spec.seed, spec.algo == Algo::safe_maddpg),
        rng(spec.seed ^ 0x5EED5EED5EED5EEDull) {}

  std::string save() const {
    std::string out;
    put(out, episodes_done), put(out, env_steps), put(out, transitions), put(out, updates), put(out, next_update);
    put(out, best), put(out, rng), put(out, boundary), put(out, cost_model_loss);
    put(out, uint64_t(window.size()));
    for (const auto& w : window) {
      put(out, uint64_t(w.size()));
      out.append(reinterpret_cast<const char*>(w.data()), w.size() * sizeof(double));
    }
    put(out, uint64_t(csv.size()));
    out += csv;
    return out;
  }
  void load(const std::string& bytes) {
    std::istringstream in(bytes);
    get(in, episodes_done), get(in, env_steps), get(in, transitions), get(in, updates), get(in, next_update);
    get(in, best), get(in, rng), get(in, boundary), get(in, cost_model_loss);
    uint64_t n = 0;
    get(in, n);
    if (!in || n > bytes.size()) throw CheckpointError("trainer state cut short");
    window.clear();
    for (uint64_t k = 0; k < n; ++k) {
      uint64_t m = 0;
      get(in, m);
      if (!in || m > 1024) throw CheckpointError("trainer state cut short");
      std::vector<double> w(m);
      in.read(reinterpret_cast<char*>(w.data()), std::streamsize(m * sizeof(double)));
      window.push_back(std::move(w));
    }
    get(in, n);
    if (!in || n > bytes.size()) throw CheckpointError("trainer state cut short");
    csv.resize(n);
    in.read(csv.data(), std::streamsize(n));
  }
};

Trainer::Trainer(MultiEnv& env, TrainSpec spec) : env_(env), spec_(std::move(spec)) {
  const auto& sh = env.shapes();
  columns_ = {"episode", "env_steps", "updates"};
  for (const auto& m : env.episode_metric_names()) columns_.push_back(m);
  for (const char* c : {"interventions", "infeasible_steps", "critic_loss", "actor_loss", "entropy", "cost_model_loss",
                        "env_steps_per_s"})
    columns_.push_back(c);
  // The replay is allocated whole: refuse one this machine cannot hold.
  const double bytes = double(spec_.cfg.replay_capacity) * Replay::row_bytes(sh);
  const double ram = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  if (ram > 0 && bytes > 0.5 * ram)
    throw engine::InputError({spec_.config_file.empty() ? "the default training config" : spec_.config_file, 0, 0},
                             "replay_capacity",
                             std::to_string(spec_.cfg.replay_capacity) + " transitions of " +
                                 std::to_string(Replay::row_bytes(sh)) + " bytes need " +
                                 std::to_string(int64_t(bytes / (1 << 20))) + " MiB, more than half of this machine's " +
                                 std::to_string(int64_t(ram / (1 << 20))) + " MiB: lower it");
  st_ = std::make_unique<State>(sh, spec_);
  if (spec_.algo == Algo::safe_maddpg) {
    State& s = *st_;
    s.safe = true;
    s.layer.limits = cost_limits_for(spec_.cfg, sh, spec_.config_file);
    s.layer.rho = spec_.cfg.safety_rho;
    s.costs_now.resize(size_t(sh.envs) * sh.agents * sh.cost_kinds);
  }
  if (spec_.resume) {
    const std::string path = spec_.out_dir + "/last";
    const Checkpoint c = read_checkpoint(path);
    check_meta(parse_meta(c.meta, path), meta("last"), path);
    try {
      st_->agent.load(c.section("agent", path));
      std::istringstream r(c.section("replay", path));
      st_->replay.load(r);
      st_->load(c.section("trainer", path));
      const std::string& ep = c.section("env_episodes", path);
      std::vector<int> counts(sh.envs);
      if (ep.size() != counts.size() * sizeof(int)) throw CheckpointError("another number of environments");
      std::memcpy(counts.data(), ep.data(), ep.size());
      env_.set_episodes(counts);
    } catch (const std::runtime_error& e) {
      throw CheckpointError(path + ": " + e.what());
    }
  }
}

Trainer::~Trainer() = default;

int Trainer::episodes_done() const { return st_->episodes_done; }
size_t Trainer::replay_row_bytes() const { return st_->replay.bytes_per_row(); }
size_t Trainer::replay_capacity() const { return st_->replay.capacity(); }

CheckpointMeta Trainer::meta(const char* kind) const {
  CheckpointMeta m;
  m.kind = kind;
  m.env_id = spec_.env_id, m.env_digest = spec_.env_digest, m.algo = algo_name(spec_.algo);
  m.version = spec_.version, m.config = to_yaml(spec_.cfg), m.seed = spec_.seed;
  m.episodes_done = st_ ? st_->episodes_done : 0;
  m.shapes = env_.shapes();
  return m;
}

void Trainer::write_metrics() const {
  std::string text;
  for (size_t k = 0; k < columns_.size(); ++k) text += (k ? "," : "") + columns_[k];
  engine::write_file_atomic(spec_.out_dir + "/metrics.csv", text + "\n" + st_->csv);
}

void Trainer::write_checkpoint_files(bool best) {
  Checkpoint c;
  c.meta = meta_json(meta(best ? "best" : "last"));
  c.sections["agent"] = st_->agent.save();
  if (!best) {
    std::ostringstream r;
    st_->replay.save(r);
    c.sections["replay"] = r.str();
    c.sections["trainer"] = st_->save();
    const auto& ep = env_.episodes();
    c.sections["env_episodes"] = std::string(reinterpret_cast<const char*>(ep.data()), ep.size() * sizeof(int));
  }
  write_checkpoint(spec_.out_dir + (best ? "/best" : "/last"), c);
}

void SafetyLayerRunner::apply(MultiEnv& env, Maddpg& agent, std::span<const uint8_t> mask,
                              std::span<const float> state, std::span<float> probs) {
  const auto& sh = env.shapes();
  costs.resize(size_t(sh.envs) * sh.agents * sh.cost_kinds);
  env.state_costs(costs);
  apply(sh, agent, mask, state, costs, probs);
}

void SafetyLayerRunner::apply(const MultiEnvShapes& sh, Maddpg& agent, std::span<const uint8_t> mask,
                              std::span<const float> state, std::span<const float> costs, std::span<float> probs) {
  const size_t NA = size_t(sh.agents) * sh.actions, NK = size_t(sh.agents) * sh.cost_kinds;
  g.resize(sh.envs * NK * NA);
  interventions.resize(sh.envs, 0);
  infeasible.resize(sh.envs, 0);
  agent.cost_sensitivities(state, g);
  for (int e = 0; e < sh.envs; ++e) {
    SafetyProblem p;
    p.agents = sh.agents, p.actions = sh.actions, p.kinds = sh.cost_kinds;
    p.mu = std::span<const float>(probs).subspan(e * NA, NA);
    p.mask = mask.subspan(e * NA, NA);
    p.cost = costs.subspan(e * NK, NK);
    p.g = std::span<const float>(g).subspan(e * NK * NA, NK * NA);
    p.limits = limits;
    const SafetyResult r = safe_action(p, rho);
    std::copy(r.u.begin(), r.u.end(), probs.begin() + e * NA);
    interventions[e] += r.intervened;
    infeasible[e] += r.infeasible;
  }
}

std::vector<double> cost_limits_for(const TrainConfig& cfg, const MultiEnvShapes& sh, const std::string& config_file) {
  std::vector<double> limits = cfg.cost_limits.empty() ? std::vector<double>(sh.cost_kinds, 0.0) : cfg.cost_limits;
  if (int(limits.size()) != sh.cost_kinds)
    throw engine::InputError({config_file.empty() ? "the default training config" : config_file, 0, 0}, "cost_limits",
                             "has " + std::to_string(limits.size()) + " limits; this env has " +
                                 std::to_string(sh.cost_kinds) + " cost kinds");
  return limits;
}

void Trainer::pretrain_cost_models() {
  State& s = *st_;
  const auto& sh = env_.shapes();
  // Random allowed actions, one-hot (Dalal et al.'s random-action data), on
  // episodes of a seed of their own, apart from the training ones.
  const uint64_t seed = spec_.seed ^ 0xC057C057C057C057ull;
  engine::Rng rng(seed);
  CostSamples d;
  env_.set_episodes(std::vector<int>(sh.envs, 0));
  env_.reset(seed, s.buf.obs());
  env_.state(s.buf.state);
  auto vb = s.buf.vec();
  std::vector<int32_t> picks(size_t(sh.envs) * sh.agents);
  while (d.n < spec_.cfg.cost_pretrain_steps) {
    engine::random_allowed_actions(rng, s.buf.mask, sh.actions, picks);
    std::fill(s.buf.probs.begin(), s.buf.probs.end(), 0.0f);
    for (size_t k = 0; k < picks.size(); ++k) s.buf.probs[k * sh.actions + picks[k]] = 1.0f;
    env_.state_costs(s.costs_now);
    d.state.insert(d.state.end(), s.buf.state.begin(), s.buf.state.end());
    d.action.insert(d.action.end(), s.buf.probs.begin(), s.buf.probs.end());
    d.cost.insert(d.cost.end(), s.costs_now.begin(), s.costs_now.end());
    env_.step_relaxed(s.buf.probs, vb);
    // The cost the action led to: the step's (for MPE, the next state's).
    d.next_cost.insert(d.next_cost.end(), s.buf.cost.begin(), s.buf.cost.end());
    env_.state(s.buf.state);
    d.n += sh.envs;
  }
  engine::Rng fit(seed ^ 0xF17F17F17F17F17Full);
  cost_losses_ = s.agent.pretrain_cost_models(d, spec_.cfg.cost_pretrain_epochs, spec_.cfg.cost_lr, fit);
  s.cost_model_loss = cost_losses_.empty() ? 0 : cost_losses_.back();
  env_.set_episodes(std::vector<int>(sh.envs, 0));
}

bool Trainer::run(const std::function<bool()>& stop, const std::function<void(const TrainStatus&)>& progress) {
  State& s = *st_;
  const auto& sh = env_.shapes();
  const TrainConfig& cfg = spec_.cfg;
  const size_t n_metrics = env_.episode_metric_names().size();
  // The cost models learn first, on episodes of their own; it leaves the
  // episode counters at 0, where a MADDPG run starts.
  if (s.safe && !spec_.resume) pretrain_cost_models();
  // Episode k of environment e always starts from the same seed, resumed or not.
  env_.reset(spec_.seed, s.buf.obs());
  env_.state(s.buf.state);
  if (!spec_.resume) {
    s.replay.start(s.buf.obs(), s.buf.state);
  } else if (!s.boundary) {
    // `last` was taken mid-episode: the running episodes restart from their
    // seeds, and the observation each stopped on becomes its final one.
    s.replay.cut_episodes();
    s.replay.start(s.buf.obs(), s.buf.state);
  }
  write_metrics();
  const auto t0 = Clock::now();
  const int64_t steps0 = s.env_steps, updates0 = s.updates;
  auto vb = s.buf.vec();
  int64_t stop_at = 0;  // env steps by which a requested stop happens, at the latest
  bool aligned = true;   // every episode so far ended together: checkpoints wait for such steps
  const bool shaped = cfg.shaping > 0;
  if (shaped) env_.potentials(s.buf.vector, s.buf.phi);
  while (s.episodes_done < spec_.episodes) {
    s.agent.act(s.buf.obs(), true, s.buf.probs);
    if (s.safe) s.layer.apply(env_, s.agent, s.buf.mask, s.buf.state, s.buf.probs);
    const auto& infos = env_.step_relaxed(s.buf.probs, vb);
    env_.state(s.buf.state);
    if (shaped) shape_rewards(env_, cfg.shaping, cfg.gamma, vb, infos, s.buf.phi);
    s.replay.add(s.buf.probs, vb, s.buf.state);
    s.env_steps += sh.envs;
    s.transitions += sh.envs;
    while (int64_t(s.replay.size()) >= cfg.warmup && s.transitions >= s.next_update) {
      s.replay.sample(s.rng, cfg.batch, s.batch);
      const UpdateStats u = s.agent.update(s.batch);
      s.since.critic_loss += u.critic_loss, s.since.actor_loss += u.actor_loss, s.since.entropy += u.entropy;
      ++s.since_n;
      ++s.updates;
      s.next_update = s.transitions + cfg.update_every;
    }
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const double sps = secs > 0 ? double(s.env_steps - steps0) / secs : 0;
    int ended = 0;
    for (int e = 0; e < sh.envs; ++e) {
      if (!infos[e].done()) continue;
      ++ended;
      // Environments out of step (a physics blow-up ends an episode early)
      // can end more episodes in the last step than are left: those past the
      // budget are not counted (a 400-episode run reported 401).
      if (s.episodes_done >= spec_.episodes) continue;
      const auto m = env_.finished_metrics(e);
      std::ostringstream row;
      row.precision(9);
      row << s.episodes_done << "," << s.env_steps << "," << s.updates;
      for (double v : m) row << "," << v;
      const double n = std::max(1, s.since_n);
      row << "," << (s.safe ? s.layer.interventions[e] : 0) << "," << (s.safe ? s.layer.infeasible[e] : 0);
      if (s.safe) s.layer.interventions[e] = s.layer.infeasible[e] = 0;
      row << "," << s.since.critic_loss / n << "," << s.since.actor_loss / n << "," << s.since.entropy / n << ","
          << s.cost_model_loss << ","
          << std::lround(sps) << "\n";
      s.csv += row.str();
      s.window.emplace_back(m.begin(), m.end());
      if (int(s.window.size()) > cfg.eval_window) s.window.pop_front();
      ++s.episodes_done;
    }
    if (ended) s.since = {}, s.since_n = 0;
    if (progress) {
      TrainStatus ts;
      ts.episodes_done = s.episodes_done, ts.episodes_total = spec_.episodes;
      ts.env_steps = s.env_steps, ts.updates = s.updates, ts.env_steps_per_s = sps;
      ts.updates_per_s = secs > 0 ? double(s.updates - updates0) / secs : 0;
      ts.recent.assign(n_metrics, 0.0);
      const size_t k0 = s.window.size() > 100 ? s.window.size() - 100 : 0;
      for (size_t k = k0; k < s.window.size(); ++k)
        for (size_t j = 0; j < n_metrics; ++j) ts.recent[j] += s.window[k][j] / double(s.window.size() - k0);
      progress(ts);
    }
    // Checkpoints go where every environment has just started afresh, so a
    // resumed run equals an uninterrupted one; environments out of step (a
    // physics blow-up ends an episode early) give no such step, and then the
    // checkpoint is taken anyway and resuming restarts the running episodes.
    const bool boundary = ended == sh.envs;
    if (ended && !boundary) aligned = false;  // from now on no step need see them all end
    if (!stop_at && stop && stop()) stop_at = s.env_steps + int64_t(sh.episode_steps) * sh.envs;
    const bool stop_now = stop_at && (boundary || s.env_steps >= stop_at);
    const bool finished = s.episodes_done >= spec_.episodes;
    const bool due = ended && s.episodes_done / cfg.checkpoint_every != (s.episodes_done - ended) / cfg.checkpoint_every;
    if ((due && (boundary || !aligned)) || finished || stop_now) {
      s.boundary = boundary;
      // `best`: the highest running mean of the first metric over a full window.
      if (int(s.window.size()) >= std::min(cfg.eval_window, spec_.episodes)) {
        double mean = 0;
        for (const auto& w : s.window) mean += w[0] / double(s.window.size());
        if (mean > s.best) {
          s.best = mean;
          write_checkpoint_files(true);
        }
      }
      write_checkpoint_files(false);
      write_metrics();
      if (stop_now && !finished) return false;
    }
  }
  return true;
}

}  // namespace wire::learning
