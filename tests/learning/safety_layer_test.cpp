#include "learning/safety_layer.hpp"

#include <gtest/gtest.h>

#include <random>

namespace wire::learning {
namespace {

struct Instance {
  int N, A, K;
  std::vector<float> mu, cost, g;
  std::vector<uint8_t> mask;
  std::vector<double> limits;
  SafetyProblem problem() const { return {N, A, K, mu, mask, cost, g, limits}; }
};

Instance random_instance(std::mt19937& rng, int N, int A, int K) {
  std::uniform_real_distribution<float> U(0, 1);
  std::normal_distribution<float> G(0, 1);
  Instance s{N, A, K, {}, {}, {}, {}, {}};
  s.mask.assign(N * A, 1);
  for (int i = 0; i < N; ++i)
    for (int a = 1; a < A; ++a) s.mask[i * A + a] = U(rng) > 0.3f;  // action 0 always allowed
  s.mu.assign(N * A, 0);
  for (int i = 0; i < N; ++i) {
    float sum = 0;
    for (int a = 0; a < A; ++a) sum += s.mu[i * A + a] = s.mask[i * A + a] ? U(rng) : 0;
    for (int a = 0; a < A; ++a) s.mu[i * A + a] /= sum;
  }
  for (int k = 0; k < N * K; ++k) s.cost.push_back(U(rng));
  for (int k = 0; k < N * K * N * A; ++k) s.g.push_back(G(rng));
  for (int k = 0; k < K; ++k) s.limits.push_back(0.5);
  return s;
}

void expect_on_simplex(const Instance& s, const std::vector<float>& u) {
  for (int i = 0; i < s.N; ++i) {
    double sum = 0;
    for (int a = 0; a < s.A; ++a) {
      EXPECT_GE(u[i * s.A + a], -1e-6f);
      if (!s.mask[i * s.A + a]) EXPECT_EQ(u[i * s.A + a], 0.0f);
      sum += u[i * s.A + a];
    }
    EXPECT_NEAR(sum, 1.0, 1e-5);
  }
}

double linearised(const Instance& s, const std::vector<float>& u, int ik) {
  double v = s.cost[ik];
  for (int j = 0; j < s.N * s.A; ++j) v += double(s.g[size_t(ik) * s.N * s.A + j]) * u[j];
  return v;
}

TEST(SafetyLayer, HardCorrectionSatisfiesEveryFeasibleConstraint) {
  std::mt19937 rng(11);
  int feasible = 0, infeasible = 0, intervened = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Instance s = random_instance(rng, 1 + trial % 3, 5, 1 + trial % 2);
    const SafetyResult r = safe_action(s.problem(), 0.0);
    if (r.infeasible) {
      ++infeasible;
      EXPECT_EQ(r.u, s.mu);  // kept as it was
      continue;
    }
    ++feasible;
    intervened += r.intervened;
    expect_on_simplex(s, r.u);
    for (int ik = 0; ik < s.N * s.K; ++ik) EXPECT_LE(linearised(s, r.u, ik), s.limits[ik % s.K] + 1e-5) << trial;
  }
  EXPECT_GT(feasible, 100);
  EXPECT_GT(infeasible, 10);
  EXPECT_GT(intervened, 50);
}

TEST(SafetyLayer, SafeActionsPassUnchangedAndSoftEqualsHardWhenFeasible) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Instance s = random_instance(rng, 2, 4, 1);
    // Limits well above anything: nothing to correct.
    Instance loose = s;
    loose.limits = {1e6};
    const SafetyResult same = safe_action(loose.problem(), 1000);
    EXPECT_FALSE(same.intervened);
    for (size_t a = 0; a < s.mu.size(); ++a) EXPECT_NEAR(same.u[a], s.mu[a], 1e-6);
    const SafetyResult hard = safe_action(s.problem(), 0.0), soft = safe_action(s.problem(), 1000);
    if (hard.infeasible) {
      // Soft always answers, with the violation in its slack.
      EXPECT_GT(soft.slack, 0.0);
      expect_on_simplex(s, soft.u);
      continue;
    }
    EXPECT_FALSE(soft.infeasible);
    for (size_t a = 0; a < s.mu.size(); ++a) EXPECT_NEAR(soft.u[a], hard.u[a], 1e-4) << trial;
  }
}

TEST(SafetyLayer, OneAgentOneConstraintIsDalalsProjectionOnTheSimplex) {
  // g pushes away from action 1; with c + g'u <= C the mass on action 1 is
  // cut to exactly what the limit allows, the rest spread to keep u near mu.
  Instance s{1, 3, 1, {0.2f, 0.6f, 0.2f}, {0.0f}, {0.0f, 1.0f, 0.0f}, {1, 1, 1}, {0.3}};
  const SafetyResult r = safe_action(s.problem(), 0.0);
  ASSERT_FALSE(r.infeasible);
  EXPECT_NEAR(r.u[1], 0.3, 1e-6);
  EXPECT_NEAR(r.u[0], 0.35, 1e-6);
  EXPECT_NEAR(r.u[2], 0.35, 1e-6);
  EXPECT_TRUE(r.intervened);
}

}  // namespace
}  // namespace wire::learning
