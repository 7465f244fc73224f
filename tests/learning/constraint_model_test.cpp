// The constraint extraction model: the GCN's propagation by hand, S2VT
// fitting a text and decoding it back exactly, and every loss falling on a
// small generated log.
#include "learning/constraint_data.hpp"
#include "learning/constraint_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/env/incident_log.hpp"
#include "engine/layout/layout.hpp"
#include "engine/sim/model.hpp"
#include "support/test_files.hpp"

namespace wire::learning {
namespace {

TEST(Gcn, PropagatesAsAHandComputedStar) {
  // Node 0 joined to 1, 2 and 3. With self-loops node 0 has degree 4 and the
  // others 2: A^ = D^-1/2 (A + I) D^-1/2 has 1/4 at (0, 0), 1/2 at (j, j) and
  // 1/sqrt(8) between 0 and j.
  const std::vector<std::pair<int, int>> star = {{0, 1}, {0, 2}, {3, 0}};
  const std::vector<float> h = {1, 2, 3, 4};  // one feature per node
  const double r = 1 / std::sqrt(8.0);
  const double want[4] = {0.25 * 1 + r * (2 + 3 + 4), r * 1 + 0.5 * 2, r * 1 + 0.5 * 3, r * 1 + 0.5 * 4};
  const std::vector<float> out = gcn_propagate(4, star, h, 1, {1.0f, -2.0f}, 2);  // W = [1, -2]
  ASSERT_EQ(out.size(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(out[2 * i], want[i], 1e-6) << i;
    EXPECT_NEAR(out[2 * i + 1], -2 * want[i], 1e-6) << i;
  }
  // A repeated or self edge changes nothing; an edge out of range is refused.
  EXPECT_EQ(gcn_propagate(4, {{0, 1}, {1, 0}, {0, 2}, {3, 0}, {2, 2}}, h, 1, {1.0f, -2.0f}, 2), out);
  EXPECT_THROW(gcn_propagate(4, {{0, 4}}, h, 1, {1.0f}, 1), std::invalid_argument);
}

ConstraintShapes tiny_shapes() {
  ConstraintShapes s;
  s.agents = 1, s.grid = 3, s.channels = 1, s.node_features = 2, s.vocab = 12, s.steps = 3, s.max_tokens = 7;
  return s;
}

ConstraintConfig small_config() {
  ConstraintConfig c;
  c.gcn_hidden = 16, c.lstm_hidden = 32, c.embed = 8, c.text_hidden = 16, c.cnn_hidden = 16, c.lr = 1e-2;
  return c;
}

TEST(S2vt, FitsTwoFixedTextsAndDecodesThemBackExactly) {
  const ConstraintShapes s = tiny_shapes();
  ConstraintModel m(s, small_config(), 1);
  ConstraintBatch b;
  b.size = 2;
  b.graph = m.add_graph(4, {{0, 1}, {1, 2}, {2, 3}});
  b.nodes.assign(size_t(2) * s.steps * 4 * s.node_features, 0.0f);
  for (size_t k = 0; k < b.nodes.size() / 2; ++k) b.nodes[k] = float(k % 5) / 5;  // sample 0
  for (size_t k = b.nodes.size() / 2; k < b.nodes.size(); ++k) b.nodes[k] = -1.0f + float(k % 3);  // sample 1
  b.fx.assign(size_t(2) * s.steps * s.channels * 9, 0.0f);
  b.mc.assign(18, 0);
  b.hc = {1.0f, 3.0f};
  // "AGENT 5 KEEP 9 <eos>" and "AGENT 7 <eos>" in a vocabulary of 12.
  b.tokens = {4, 5, 6, 9, 2, 0, 0, /**/ 4, 7, 2, 0, 0, 0, 0};
  const double before = m.losses(b).text_ce;
  for (int k = 0; k < 300; ++k) m.train_step(b);
  const ConstraintLosses after = m.losses(b);
  EXPECT_LT(after.text_ce, 0.05 * before);
  const ConstraintPrediction p = m.predict(b);
  EXPECT_EQ(p.tokens, b.tokens);  // after the last <eos>, padding
  EXPECT_NEAR(p.hc[0], 1.0, 0.1);
  EXPECT_NEAR(p.hc[1], 3.0, 0.1);
  // Saved and loaded, the same predictions; another shape is refused.
  ConstraintModel again(s, small_config(), 9);
  again.add_graph(4, {{0, 1}, {1, 2}, {2, 3}});
  again.load(m.save());
  EXPECT_EQ(again.predict(b).tokens, p.tokens);
  ConstraintShapes other = s;
  other.grid = 5;
  ConstraintModel wrong(other, small_config(), 1);
  EXPECT_THROW(wrong.load(m.save()), std::runtime_error);
}

// Windows of K steps from a generated log, the last step's targets.
ConstraintBatch windows(const std::vector<engine::LogStep>& ep, const engine::LogManifest&, const ConstraintShapes& s,
                        int count) {
  ConstraintBatch b;
  b.size = count;
  for (int w = 0; w < count; ++w) {
    // Window w ends at step `last` (every third); steps before the
    // episode's start repeat its first.
    const int last = (s.steps - 1 + 3 * w) % int(ep.size());
    for (int k = 0; k < s.steps; ++k) {
      const engine::LogStep& st = ep[size_t(std::max(0, last - (s.steps - 1 - k)))];
      b.nodes.insert(b.nodes.end(), st.nodes.begin(), st.nodes.end());
      b.fx.insert(b.fx.end(), st.fx.begin(), st.fx.end());
    }
    const engine::LogStep& st = ep[size_t(last)];
    b.mc.insert(b.mc.end(), st.mc.begin(), st.mc.end());
    b.hc.push_back(st.hc);
    for (int j = 0; j < s.max_tokens; ++j) b.tokens.push_back(j < int(st.tokens.size()) ? st.tokens[j] : 0);
  }
  return b;
}

// A generated log of a minimal scenario (random responders, one episode).
struct GeneratedLog {
  engine::LogManifest man;
  std::vector<engine::LogStep> ep;
  ConstraintShapes s;
};
GeneratedLog generated_log(const test::ScratchDir& dir) {
  GeneratedLog g;
  const engine::Scenario sc = test::parse(test::minimal_scenario("episode: {duration: 25}\nincidents: {onset: [2, 15]}\n"));
  const engine::Layout L = engine::derive_layout(sc);
  g.man = engine::generate_logs(engine::Model::make(sc, L), "random", 1, 7, dir.path().string());
  g.ep = engine::read_episode_log((dir.path() / g.man.files[0]).string(), g.man);
  ConstraintShapes& s = g.s;
  s.agents = g.man.agents, s.grid = g.man.grid, s.channels = g.man.channels;
  s.node_features = g.man.node_features, s.vocab = int(engine::log_vocabulary().size()), s.steps = 3;
  s.max_tokens = 0;
  for (const auto& st : g.ep) s.max_tokens = std::max(s.max_tokens, int(st.tokens.size()));
  return g;
}

TEST(ConstraintModel, EveryLossFallsOnAGeneratedLog) {
  test::ScratchDir dir;
  const GeneratedLog g = generated_log(dir);
  const engine::LogManifest& man = g.man;
  const auto& ep = g.ep;
  const ConstraintShapes& s = g.s;
  ConstraintConfig c = small_config();
  c.lr = 3e-3;
  ConstraintModel m(s, c, 3);
  ASSERT_FALSE(man.edges.empty());
  ConstraintBatch b = windows(ep, man, s, 8);
  b.graph = m.add_graph(man.nodes, man.edges);
  const ConstraintLosses before = m.losses(b);
  for (int k = 0; k < 60; ++k) m.train_step(b);
  const ConstraintLosses after = m.losses(b);
  EXPECT_LT(after.mc_bce, 0.7 * before.mc_bce);
  EXPECT_LT(after.hc_mse, 0.1 * before.hc_mse + 1e-4);
  EXPECT_LT(after.text_ce, 0.5 * before.text_ce);
  // Every part off but the heads: the losses still compute and fall.
  ConstraintConfig bare = c;
  bare.gcn = bare.text = bare.cnn = false;
  ConstraintModel ablated(s, bare, 3);
  ablated.add_graph(man.nodes, man.edges);
  const ConstraintLosses b0 = ablated.losses(b);
  EXPECT_EQ(b0.text_ce, 0);
  for (int k = 0; k < 30; ++k) ablated.train_step(b);
  EXPECT_LT(ablated.losses(b).total(), b0.total());
  EXPECT_EQ(ablated.predict(b).tokens, std::vector<int32_t>(size_t(b.size) * s.max_tokens, 0));
}

// Inference runs the recurrences in Eigen: it must compute what the
// training forward does. Given the decoded text as the batch's, the M_c
// BCE and the h_c MSE from predict() equal losses()'s.
TEST(ConstraintModel, InferenceAgreesWithTheTrainingForward) {
  test::ScratchDir dir;
  const GeneratedLog g = generated_log(dir);
  for (const bool text : {true, false}) {
    ConstraintConfig c = small_config();
    c.text = text;
    ConstraintModel m(g.s, c, 5);
    ConstraintBatch b = windows(g.ep, g.man, g.s, 6);
    b.graph = m.add_graph(g.man.nodes, g.man.edges);
    for (int k = 0; k < 10; ++k) m.train_step(b);  // weights away from their start
    const ConstraintPrediction p = m.predict(b);
    b.tokens = p.tokens;
    const ConstraintLosses l = m.losses(b);
    double pos = 0, bce = 0, mse = 0;
    for (uint8_t y : b.mc) pos += y;
    const double w = pos > 0 ? std::min(1000.0, (double(b.mc.size()) - pos) / pos) : 1.0;
    for (size_t i = 0; i < b.mc.size(); ++i)
      bce -= b.mc[i] ? w * std::log(double(p.mc[i])) : std::log(1.0 - double(p.mc[i]));
    bce /= double(b.mc.size());
    for (int i = 0; i < b.size; ++i) mse += std::pow(double(p.hc[size_t(i)]) - b.hc[size_t(i)], 2) / b.size;
    EXPECT_NEAR(bce, l.mc_bce, 1e-4 * std::max(1.0, l.mc_bce)) << "text " << text;
    EXPECT_NEAR(mse, l.hc_mse, 1e-4 * std::max(1.0, l.hc_mse)) << "text " << text;
    if (!text) {
      EXPECT_EQ(p.tokens, std::vector<int32_t>(size_t(b.size) * g.s.max_tokens, 0));
    }
  }
}

// The M_c threshold is the one with the best F1: here the only one that
// separates the positives (0.999) from the negatives (0.99 and below).
TEST(ConstraintData, ThresholdWithTheBestF1) {
  std::vector<float> p = {0.999f, 0.999f, 0.99f, 0.5f, 0.1f, 0.99f};
  std::vector<uint8_t> truth = {1, 1, 0, 0, 0, 0};
  const double t = best_f1_threshold(p, truth);
  EXPECT_GT(t, 0.99);
  EXPECT_LE(t, 0.999);
  // Two more positives at 0.5: taking them with 0.5's and 0.99's negatives
  // (F1 8/11) beats leaving them (F1 4/6).
  p.insert(p.end(), {0.5f, 0.5f}), truth.insert(truth.end(), {1, 1});
  const double lower = best_f1_threshold(p, truth);
  EXPECT_LE(lower, 0.5);
  EXPECT_GT(lower, 0.1);
  EXPECT_EQ(best_f1_threshold({0.7f}, {0}), 0.5);  // no positives
  // Near 1, where neighbouring floats are 6e-8 apart: the threshold still
  // lies above the negative (it is compared in double).
  const double tight = best_f1_threshold({1.0f, 0.99999994f, 0.99999988f}, {1, 1, 0});
  EXPECT_GT(tight, double(0.99999988f));
  EXPECT_LE(tight, double(0.99999994f));
}

}  // namespace
}  // namespace wire::learning
