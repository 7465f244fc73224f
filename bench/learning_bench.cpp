// The learners: one MADDPG update (critics and actors of all agents, batch
// 1024; 3 agents of MPE spread, 64-unit layers) beside the same update in
// PyTorch (bench/maddpg_reference.py with Debian's python3-torch, same
// threads), and the actors' action selection per environment step.
// Threads: LibTorch and OpenBLAS at 1 (set below), as the reference.
//
//   build/bench/learning_bench
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdio>
#include <string>

#include "engine/base/rng.hpp"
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
