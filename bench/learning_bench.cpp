// The learners: one MADDPG update (critics and actors of all agents, batch
// 1024; 3 agents of MPE spread, 64-unit layers) beside the same update in
// PyTorch (bench/maddpg_reference.py with Debian's python3-torch, same
// threads), the actors' action selection per environment step, and the
// constraint model (Alg. 2): its inference for one env step and its training.
// Threads: LibTorch and OpenBLAS at 1 (set below), as the reference.
//
//   build/bench/learning_bench
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "engine/base/rng.hpp"
#include "engine/env/env.hpp"
#include "engine/env/incident_log.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/model.hpp"
#include "learning/constraint_model.hpp"
#include "learning/maddpg.hpp"
#include "learning/mpe_spread.hpp"
#include "learning/torch_info.hpp"

namespace {

using namespace wire::learning;

MultiEnvShapes spread_shapes(int envs) { return MpeSpread(envs).shapes(); }

ReplayBatch random_batch(const MultiEnvShapes& s, int B) {
  wire::engine::Rng rng(1);
  ReplayBatch b;
  const size_t na = s.agents;
  auto fill = [&](std::vector<float>& v, size_t n) {
    v.resize(n);
    for (auto& x : v) x = float(rng.uniform(-1, 1));
  };
  b.size = B;
  fill(b.vector, B * na * s.vector_size), fill(b.next_vector, B * na * s.vector_size);
  fill(b.state, B * s.state_size), fill(b.next_state, B * s.state_size);
  fill(b.reward, B * na), fill(b.cost, B * na * s.cost_kinds);
  b.action.assign(B * na * s.actions, 1.0f / s.actions);
  b.mask.assign(B * na * s.actions, 1), b.next_mask = b.mask;
  b.not_done.assign(B, 1.0f);
  return b;
}

void BM_MaddpgUpdate(benchmark::State& state) {
  const MultiEnvShapes s = spread_shapes(1);
  Maddpg m(s, TrainConfig{}, 0);
  const ReplayBatch b = random_batch(s, 1024);
  for (int k = 0; k < 5; ++k) m.update(b);
  for (auto _ : state) benchmark::DoNotOptimize(m.update(b));
  // kIsRate | kInvert: seconds per (value), so value = updates / 1e3 gives ms per update.
  state.counters["ms/update"] =
      benchmark::Counter(double(state.iterations()) / 1e3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MaddpgUpdate)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The PyTorch reference, run once per repetition: its own timing of 50 updates.
void BM_PyTorchUpdate(benchmark::State& state) {
  double ms = 0;
  for (auto _ : state) {
    const std::string cmd = "/usr/bin/python3 " WIRE_SOURCE_DIR "/bench/maddpg_reference.py 50 1 2>/dev/null";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p || std::fscanf(p, "ms/update %lf", &ms) != 1) {
      if (p) ::pclose(p);
      state.SkipWithError("python3-torch is not installed (apt-get install python3-torch)");
      return;
    }
    ::pclose(p);
  }
  state.counters["ms/update"] = ms;
}
BENCHMARK(BM_PyTorchUpdate)->Unit(benchmark::kMillisecond)->Iterations(1);

// Joint actions for 8 environments of MPE spread (exploring: the Gumbel
// sample), per environment step.
void BM_ActionSelection(benchmark::State& state) {
  const int envs = 8;
  MpeSpread env(envs);
  const MultiEnvShapes s = env.shapes();
  Maddpg m(s, TrainConfig{}, 0);
  std::vector<float> grid, vec(envs * s.agents * s.vector_size, 0.1f), probs(envs * s.agents * s.actions);
  std::vector<uint8_t> mask(envs * s.agents * s.actions, 1);
  for (auto _ : state) m.act({grid, vec, mask}, true, probs);
  state.counters["us/env"] = benchmark::Counter(double(state.iterations()) * envs / 1e6,
                                                benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ActionSelection)->Unit(benchmark::kMicrosecond);

// The constraint model on layout A 3x6 (3 responders, its G' of 145 nodes):
// batches of the env's own K = 4 last observations, the defaults of
// docs/constraints.md. The text is a typical one: 19 tokens, about what the
// logs of layouts A and B hold per step for 3 agents (12-14 for 2).
struct ConstraintFixture {
  ConstraintShapes shapes;
  std::vector<std::pair<int, int>> edges;
  int nodes = 0;
  std::vector<float> node_steps, fx_steps;  // K steps of one env
  std::vector<int32_t> text;
  ConstraintFixture() {
    using namespace wire::engine;
    const ModelPtr model = Model::make(load_scenario(WIRE_SOURCE_DIR "/scenarios/layout-a-3x6.yaml"));
    Env env(model);
    shapes.agents = int(env.n_agents()), shapes.grid = env.config().grid;
    shapes.channels = int(env.grid_size() / (size_t(shapes.grid) * shapes.grid));
    shapes.node_features = kNodeFeatures, shapes.vocab = int(log_vocabulary().size());
    nodes = int(env.node_count());
    for (const OpEdge& e : model->layout.gp.edges) edges.emplace_back(e.a.index(), e.b.index());
    const std::vector<std::string>& vocab = log_vocabulary();
    for (const char* w : {"AGENT", "0", "NONE", "<eos>", "AGENT", "1", "KEEP", "1.0", "FROM", "AGV", "3", "<eos>", "AGENT", "2",
                          "AVOID", "FIRE", "6", "4", "<eos>"})
      text.push_back(int32_t(std::find(vocab.begin(), vocab.end(), w) - vocab.begin()));
    const size_t na = env.n_agents();
    std::vector<float> grid(na * env.grid_size()), vec(na * env.vector_size()), rew(na), cost(na * kCostKinds);
    std::vector<uint8_t> masks(na * env.n_actions());
    const ObsBuffers obs{grid, vec, masks};
    env.reset(1, obs);
    std::vector<float> snap(env.node_count() * kNodeFeatures), fx(na * env.grid_size());
    std::vector<int32_t> a(na);
    for (int k = 0; k < shapes.steps; ++k) {
      env.graph_snapshot(snap);
      env.stacked_grids(fx);
      node_steps.insert(node_steps.end(), snap.begin(), snap.end());
      fx_steps.insert(fx_steps.end(), fx.begin(), fx.end());
      for (size_t i = 0; i < na; ++i) {  // each agent's first allowed action
        a[i] = 0;
        while (!masks[i * env.n_actions() + size_t(a[i])]) ++a[i];
      }
      env.step(a, obs, StepBuffers{rew, cost});
    }
  }
  ConstraintBatch batch(int B) const {
    ConstraintBatch b;
    b.size = B;
    const size_t cells = size_t(shapes.grid) * shapes.grid;
    for (int i = 0; i < B; ++i) {
      b.nodes.insert(b.nodes.end(), node_steps.begin(), node_steps.end());
      b.fx.insert(b.fx.end(), fx_steps.begin(), fx_steps.end());
      for (int t = 0; t < shapes.max_tokens; ++t) b.tokens.push_back(t < int(text.size()) ? text[size_t(t)] : 0);
      b.hc.push_back(10.0f);
    }
    b.mc.assign(size_t(B) * shapes.agents * cells, 0);
    for (size_t c = 0; c < b.mc.size(); c += 97) b.mc[c] = 1;
    return b;
  }
};
const ConstraintFixture& constraint_fixture() {
  static const ConstraintFixture f;
  return f;
}

// M_c, h_c and C_text for every agent of one env step (batch 1): a model
// taught the typical text first, so decoding stops where it does in use
// (an untrained one never says <eos> and decodes all T = 48 tokens).
void BM_ConstraintInference(benchmark::State& state) {
  const ConstraintFixture& f = constraint_fixture();
  ConstraintModel m(f.shapes, ConstraintConfig{}, 1);
  ConstraintBatch b = f.batch(1);
  b.graph = m.add_graph(f.nodes, f.edges);
  for (int k = 0; k < 400 && m.predict(b).tokens != b.tokens; ++k) m.train_step(b);
  const auto decoded = m.predict(b).tokens;
  const long words = std::count_if(decoded.begin(), decoded.end(), [](int32_t t) { return t != 0; });
  for (auto _ : state) benchmark::DoNotOptimize(m.predict(b));
  state.counters["ms/step"] =
      benchmark::Counter(double(state.iterations()) / 1e3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["tokens"] = double(words);
}
BENCHMARK(BM_ConstraintInference)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Training steps of the full model (batch 32, text by teacher forcing).
void BM_ConstraintTrain(benchmark::State& state) {
  const ConstraintFixture& f = constraint_fixture();
  ConstraintModel m(f.shapes, ConstraintConfig{}, 1);
  ConstraintBatch b = f.batch(32);
  b.graph = m.add_graph(f.nodes, f.edges);
  for (auto _ : state) benchmark::DoNotOptimize(m.train_step(b));
  state.counters["samples/s"] = benchmark::Counter(double(state.iterations()) * b.size, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ConstraintTrain)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  // As `wire` does: glibc's thresholds raised, one thread for LibTorch and BLAS.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  configure_threads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
