#include "learning/train_config.hpp"

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace wire::learning {
namespace {

TEST(TrainConfig, ParsesKeysAndRoundTripsThroughYaml) {
  const TrainConfig c = parse_train_config("lr_actor: 0.001\nbatch: 256\nshare_parameters: true\nshaping: 10\n", "c.yaml");
  EXPECT_EQ(c.lr_actor, 0.001);
  EXPECT_EQ(c.shaping, 10);
  EXPECT_EQ(TrainConfig{}.shaping, 0) << "the env's reward as it is by default";
  EXPECT_EQ(c.batch, 256);
  EXPECT_TRUE(c.share_parameters);
  EXPECT_EQ(c.gamma, TrainConfig{}.gamma);
  const TrainConfig back = parse_train_config(to_yaml(c), "back.yaml");
  EXPECT_EQ(to_yaml(back), to_yaml(c));
  EXPECT_EQ(parse_train_config("", "empty.yaml").batch, TrainConfig{}.batch);
}

TEST(TrainConfig, TheShippedWarehouseConfigLoads) {
  const TrainConfig c = load_train_config(test::source_dir() + "/configs/maddpg-warehouse.yaml");
  EXPECT_TRUE(c.action_features);
  EXPECT_GT(c.shaping, 0);
  EXPECT_GT(c.explore_epsilon, 0);
}

// The Safe-MADDPG warehouse config is MADDPG's with the safe distance alone
// constrained: the two must not drift apart.
TEST(TrainConfig, TheShippedSafeConfigIsTheWarehouseConfigWithCostLimits) {
  const TrainConfig plain = load_train_config(test::source_dir() + "/configs/maddpg-warehouse.yaml");
  TrainConfig safe = load_train_config(test::source_dir() + "/configs/safe-maddpg-warehouse.yaml");
  ASSERT_EQ(safe.cost_limits.size(), 3u);
  EXPECT_EQ(safe.cost_limits[0], 0);
  EXPECT_GE(safe.cost_limits[1], 1e6);
  EXPECT_GE(safe.cost_limits[2], 1e6);
  safe.cost_limits = plain.cost_limits;
  EXPECT_EQ(to_yaml(safe), to_yaml(plain));
}

TEST(TrainConfig, BadKeysAndValuesAreLocatedErrors) {
  auto err = test::expect_input_error([] { parse_train_config("gamma: 0.9\nbatchsize: 3\n", "c.yaml"); });
  EXPECT_EQ(err.loc().line, 2);
  EXPECT_NE(err.message().find("batchsize"), std::string::npos) << err.message();
  err = test::expect_input_error([] { parse_train_config("tau: 2\n", "c.yaml"); });
  EXPECT_EQ(err.key(), "tau");
  EXPECT_EQ(err.loc().line, 1);
  err = test::expect_input_error([] { parse_train_config("shaping: -1\n", "c.yaml"); });
  EXPECT_EQ(err.key(), "shaping");
  err = test::expect_input_error([] { parse_train_config("share_parameters: maybe\n", "c.yaml"); });
  EXPECT_EQ(err.key(), "share_parameters");
  err = test::expect_input_error([] { parse_train_config("- a list\n", "c.yaml"); });
  err = test::expect_input_error([] { parse_train_config("batch: [1\n", "c.yaml"); });
  EXPECT_EQ(err.loc().file, "c.yaml");
  err = test::expect_input_error([] { load_train_config("/nonexistent/c.yaml"); });
}

}  // namespace
}  // namespace wire::learning
