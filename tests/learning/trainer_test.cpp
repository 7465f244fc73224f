#include "learning/trainer.hpp"

#include <gtest/gtest.h>

#include "learning/mpe_spread.hpp"
#include "support/test_files.hpp"

namespace wire::learning {
namespace {

TrainSpec small_spec(const std::string& dir, int episodes) {
  TrainSpec s;
  s.env_id = "mpe:spread";
  s.env_digest = "test";
  s.seed = 11;
  s.episodes = episodes;
  s.out_dir = dir;
  s.cfg.batch = 32;
  s.cfg.warmup = 200;
  s.cfg.update_every = 25;
  s.cfg.replay_capacity = 4000;
  s.cfg.checkpoint_every = 8;
  s.cfg.eval_window = 8;
  return s;
}

// metrics.csv without the wall-clock column (steps/s).
std::string without_speed(const std::string& csv) {
  std::string out, line;
  std::istringstream in(csv);
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

void expect_resume_equals_an_uninterrupted_run(double epsilon) {
  test::ScratchDir a, b;
  const auto spec_of = [&](const std::string& dir) {
    TrainSpec spec = small_spec(dir, 48);
    spec.cfg.explore_epsilon = epsilon;  // its draws come from the saved generator too
    return spec;
  };
  {
    MpeSpread env(4);
    Trainer t(env, spec_of(a.path().string()));
    EXPECT_TRUE(t.run(nullptr, nullptr));
  }
  {
    MpeSpread env(4);
    Trainer t(env, spec_of(b.path().string()));
    int calls = 0;
    // Asked to stop at step 131, it stops where the episodes end together
    // next: step 150, 6 x 4 episodes.
    EXPECT_FALSE(t.run([&] { return ++calls > 130; }, nullptr));
    EXPECT_EQ(t.episodes_done(), 24);
  }
  {
    MpeSpread env(4);
    auto spec = spec_of(b.path().string());
    spec.resume = true;
    Trainer t(env, spec);
    EXPECT_EQ(t.episodes_done(), 24);
    EXPECT_TRUE(t.run(nullptr, nullptr));
  }
  const auto ca = read_checkpoint(a.path().string() + "/last"), cb = read_checkpoint(b.path().string() + "/last");
  EXPECT_EQ(ca.section("agent", "a"), cb.section("agent", "b"));
  EXPECT_EQ(ca.section("replay", "a"), cb.section("replay", "b"));
  EXPECT_EQ(without_speed(test::slurp(a.path().string() + "/metrics.csv")),
            without_speed(test::slurp(b.path().string() + "/metrics.csv")));
  EXPECT_EQ(read_checkpoint(a.path().string() + "/best").section("agent", "a"),
            read_checkpoint(b.path().string() + "/best").section("agent", "b"));
}

TEST(Trainer, ResumeEqualsAnUninterruptedRun) {
  expect_resume_equals_an_uninterrupted_run(0.0);
  expect_resume_equals_an_uninterrupted_run(0.3);
}

// Two environments whose episodes end at different steps (25 and 20): as
// when a physics blow-up cuts a warehouse episode short.
class UnevenSpread : public MultiEnv {
 public:
  UnevenSpread() : a_(1), b_(1, short_cfg()) {
    sh_ = a_.shapes();
    sh_.envs = 2;
    info_.resize(2);
    episodes_.resize(2);
  }
  const MultiEnvShapes& shapes() const override { return sh_; }
  std::vector<std::string> cost_names() const override { return a_.cost_names(); }
  std::vector<std::string> episode_metric_names() const override { return a_.episode_metric_names(); }
  void reset(uint64_t seed, const engine::ObsBuffers& obs) override {
    a_.reset(seed, half(obs, 0));
    b_.reset(seed + 1, half(obs, 1));
  }
  const std::vector<engine::StepInfo>& step_relaxed(std::span<const float> p, const engine::VecBuffers& v) override {
    const size_t n = p.size() / 2;
    info_[0] = a_.step_relaxed(p.subspan(0, n), half(v, 0))[0];
    info_[1] = b_.step_relaxed(p.subspan(n, n), half(v, 1))[0];
    episodes_ = {a_.episodes()[0], b_.episodes()[0]};
    return info_;
  }
  void state(std::span<float> out) override {
    a_.state(out.subspan(0, out.size() / 2));
    b_.state(out.subspan(out.size() / 2));
  }
  void state_costs(std::span<float> out) override {
    a_.state_costs(out.subspan(0, out.size() / 2));
    b_.state_costs(out.subspan(out.size() / 2));
  }
  std::span<const double> finished_metrics(int e) const override {
    return e ? b_.finished_metrics(0) : a_.finished_metrics(0);
  }
  const std::vector<int>& episodes() const override { return episodes_; }
  void set_episodes(const std::vector<int>& d) override {
    a_.set_episodes({d[0]});
    b_.set_episodes({d[1]});
  }

 private:
  static SpreadConfig short_cfg() {
    SpreadConfig c;
    c.steps = 20;
    return c;
  }
  template <class T>
  static std::span<T> h(std::span<T> s, int k) {
    return s.subspan(k * s.size() / 2, s.size() / 2);
  }
  static engine::ObsBuffers half(const engine::ObsBuffers& o, int k) { return {h(o.grid, k), h(o.vector, k), h(o.mask, k)}; }
  static engine::VecBuffers half(const engine::VecBuffers& v, int k) {
    return {half(v.obs, k), {h(v.out.reward, k), h(v.out.cost, k)}, h(v.terminated, k), h(v.truncated, k),
            half(v.final_obs, k), h(v.final_state, k)};
  }
  MpeSpread a_, b_;
  MultiEnvShapes sh_;
  std::vector<engine::StepInfo> info_;
  std::vector<int> episodes_;
};

TEST(Trainer, EpisodesOutOfStepStillCheckpointAndResume) {
  test::ScratchDir a;
  auto spec = small_spec(a.path().string(), 40);
  {
    UnevenSpread env;
    Trainer t(env, spec);
    int calls = 0;
    // Never a step where both end together after the first 100: stopped
    // within one episode length of the request, mid-episode.
    EXPECT_FALSE(t.run([&] { return ++calls > 150; }, nullptr));
    EXPECT_GT(t.episodes_done(), 8);
    EXPECT_LT(t.episodes_done(), 40);
  }
  UnevenSpread env;
  spec.resume = true;
  Trainer t(env, spec);
  const int before = t.episodes_done();
  EXPECT_TRUE(t.run(nullptr, nullptr));
  EXPECT_EQ(t.episodes_done(), 40);
  const std::string csv = test::slurp(a.path().string() + "/metrics.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), t.episodes_done() + 1);
  EXPECT_GT(t.episodes_done(), before);
}

// The budget is the episodes run, though two end in the step that passes
// it: 7 are done by step 99 (three of 25 steps, four of 20), and both
// environments end one at step 100. A budget of 8 used to report 9.
TEST(Trainer, EpisodesPastTheBudgetAreNotCounted) {
  test::ScratchDir a;
  UnevenSpread env;
  Trainer t(env, small_spec(a.path().string(), 8));
  EXPECT_TRUE(t.run(nullptr, nullptr));
  EXPECT_EQ(t.episodes_done(), 8);
  const std::string csv = test::slurp(a.path().string() + "/metrics.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);  // the header and 8 rows
}

TEST(Trainer, SafeMaddpgPretrainsItsCostModelsIntervenesAndResumesBitForBit) {
  test::ScratchDir a, b;
  auto spec_for = [&](const test::ScratchDir& d) {
    auto spec = small_spec(d.path().string(), 48);
    spec.env_id = "mpe:spread-safe";
    spec.algo = Algo::safe_maddpg;
    spec.cfg.cost_pretrain_steps = 2000;
    spec.cfg.cost_pretrain_epochs = 3;
    return spec;
  };
  SpreadConfig safe;
  safe.own_landmark = true;
  {
    MpeSpread env(4, safe);
    Trainer t(env, spec_for(a));
    EXPECT_TRUE(t.run(nullptr, nullptr));
    ASSERT_EQ(t.cost_model_losses().size(), 3u);
    EXPECT_LT(t.cost_model_losses().back(), t.cost_model_losses().front());
  }
  {
    MpeSpread env(4, safe);
    Trainer t(env, spec_for(b));
    int calls = 0;
    EXPECT_FALSE(t.run([&] { return ++calls > 130; }, nullptr));
  }
  {
    MpeSpread env(4, safe);
    auto spec = spec_for(b);
    spec.resume = true;
    Trainer t(env, spec);
    EXPECT_TRUE(t.cost_model_losses().empty());  // loaded, not trained again
    EXPECT_TRUE(t.run(nullptr, nullptr));
  }
  EXPECT_EQ(read_checkpoint(a.path().string() + "/last").section("agent", "a"),
            read_checkpoint(b.path().string() + "/last").section("agent", "b"));
  const std::string csv = test::slurp(a.path().string() + "/metrics.csv");
  EXPECT_EQ(without_speed(csv), without_speed(test::slurp(b.path().string() + "/metrics.csv")));
  // The layer acted: some episode has interventions (column 8).
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  long interventions = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int k = 0; k <= 7 && std::getline(row, cell, ','); ++k)
      if (k == 7) interventions += std::stol(cell);
  }
  EXPECT_GT(interventions, 0);
  // Cost limits of the wrong number are refused, naming the key.
  auto bad = spec_for(a);
  bad.cfg.cost_limits = {0, 0, 0};
  MpeSpread env(4, safe);
  EXPECT_THROW(Trainer(env, bad), engine::InputError);
}

TEST(Trainer, ResumeRefusesAnotherRunsCheckpoint) {
  test::ScratchDir a;
  {
    MpeSpread env(2);
    Trainer t(env, small_spec(a.path().string(), 4));
    t.run(nullptr, nullptr);
  }
  auto expect_refused = [&](TrainSpec spec, MultiEnv& env, const std::string& needle) {
    spec.resume = true;
    try {
      Trainer t(env, spec);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  MpeSpread two(2), four(4);
  SpreadConfig big;
  big.agents = 4;
  MpeSpread more_agents(2, big);
  auto other_env = small_spec(a.path().string(), 8);
  other_env.env_digest = "another";
  expect_refused(other_env, two, "checkpoint of 'mpe:spread'");
  expect_refused(small_spec(a.path().string(), 8), more_agents, "checkpoint of shape 3 agents");
  expect_refused(small_spec(a.path().string(), 8), four, "--envs must match");
  test::ScratchDir empty;
  expect_refused(small_spec(empty.path().string(), 8), two, "no such checkpoint");
}

// MADDPG learns MPE spread: with openai/maddpg's settings but batches of 256
// every 25 transitions, the running return climbs clear of the random
// policy's -694 +- 144 (mean of 100: +- 14) within 1,500 episodes (-576 here).
TEST(Trainer, MaddpgImprovesMpeSpreadWithinAShortRun) {
  test::ScratchDir a;
  MpeSpread env(8);
  TrainSpec spec;
  spec.env_id = "mpe:spread", spec.env_digest = "test", spec.seed = 3, spec.episodes = 1500;
  spec.out_dir = a.path().string();
  spec.cfg.update_every = 25;
  spec.cfg.batch = 256;
  spec.cfg.warmup = 2560;
  spec.cfg.checkpoint_every = 1500;
  Trainer t(env, spec);
  std::vector<double> recent;
  t.run(nullptr, [&](const TrainStatus& s) { recent = s.recent; });
  ASSERT_FALSE(recent.empty());
  EXPECT_GT(recent[0], -620) << "return of the last 100 episodes";
  EXPECT_LT(recent[1], 1.6) << "landmark distance (random 2.06)";
}

}  // namespace
}  // namespace wire::learning
