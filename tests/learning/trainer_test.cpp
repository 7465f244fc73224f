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

TEST(Trainer, ResumeEqualsAnUninterruptedRun) {
  test::ScratchDir a, b;
  {
    MpeSpread env(4);
    Trainer t(env, small_spec(a.path().string(), 48));
    EXPECT_TRUE(t.run(nullptr, nullptr));
  }
  {
    MpeSpread env(4);
    Trainer t(env, small_spec(b.path().string(), 48));
    int calls = 0;
    // Stops at the first episode boundary after 20 episodes (24: all 4 envs end together).
    EXPECT_FALSE(t.run([&] { return ++calls > 5; }, nullptr));
    EXPECT_EQ(t.episodes_done(), 24);
  }
  {
    MpeSpread env(4);
    auto spec = small_spec(b.path().string(), 48);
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
