#include "learning/shaping.hpp"

#include <gtest/gtest.h>

#include "engine/env/env_buffers.hpp"

namespace wire::learning {
namespace {

// Three environments of two agents; an environment's potential is the first
// entry of its vector part.
class Potentials : public MultiEnv {
 public:
  Potentials() { sh_.envs = 3, sh_.agents = 2, sh_.actions = 1, sh_.vector_size = 2, sh_.state_size = 1, sh_.cost_kinds = 1; }
  const MultiEnvShapes& shapes() const override { return sh_; }
  std::vector<std::string> cost_names() const override { return {"c"}; }
  std::vector<std::string> episode_metric_names() const override { return {}; }
  void reset(uint64_t, const engine::ObsBuffers&) override {}
  const std::vector<engine::StepInfo>& step_relaxed(std::span<const float>, const engine::VecBuffers&) override {
    return info_;
  }
  void state(std::span<float>) override {}
  void state_costs(std::span<float>) override {}
  std::span<const double> finished_metrics(int) const override { return {}; }
  const std::vector<int>& episodes() const override { return episodes_; }
  void set_episodes(const std::vector<int>&) override {}
  void potentials(std::span<const float> v, std::span<float> out) const override {
    for (int e = 0; e < sh_.envs; ++e) out[e] = v[e * sh_.agents * sh_.vector_size];
  }

 private:
  MultiEnvShapes sh_;
  std::vector<engine::StepInfo> info_;
  std::vector<int> episodes_;
};

TEST(Shaping, AddsGammaPhiNextMinusPhiWithTheFinalObservationAtEpisodeEnds) {
  Potentials env;
  engine::EnvStorage b(env_shapes(env.shapes()), 3);
  std::fill(b.reward.begin(), b.reward.end(), 1.0f);
  for (int e = 0; e < 3; ++e) {
    b.vector[e * 4] = -0.5f * (e + 1);        // after the step (for 1 and 2: the next episode's start)
    b.final_vector[e * 4] = -0.1f * (e + 1);  // where 1 and 2 ended
  }
  std::vector<engine::StepInfo> infos(3);
  infos[1].truncated = true;
  infos[2].terminated = true;
  std::vector<float> phi = {-1.0f, -2.0f, -3.0f};
  shape_rewards(env, 10.0, 0.9, b.vec(), infos, phi);
  // 0 goes on: 10 (0.9 x -0.5 - -1); 1 was cut off at -0.2: 10 (0.9 x -0.2 + 2);
  // 2 reached a terminal state: 10 (0 + 3).
  const float want[3] = {1 + 10 * (0.9f * -0.5f + 1), 1 + 10 * (0.9f * -0.2f + 2), 1 + 10 * 3.0f};
  for (int e = 0; e < 3; ++e)
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(b.reward[e * 2 + i], want[e], 1e-5) << e << " " << i;
  EXPECT_FLOAT_EQ(phi[0], -0.5f);
  EXPECT_FLOAT_EQ(phi[1], -1.0f) << "the next episode starts from its first observation";
  EXPECT_FLOAT_EQ(phi[2], -1.5f);
}

}  // namespace
}  // namespace wire::learning
