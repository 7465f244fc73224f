// The Python API: a VecEnv of 8 environments on 2 threads (layout A 3x6)
// stepped from Python with masked random actions (bench/python_env_bench.py
// through build/python) beside the same VecEnv stepped from C++; what
// ParallelEnv's PettingZoo layer adds per step over the bare binding; and
// MADDPG training end to end, `wire train` (LibTorch) beside the PyTorch
// reference driving the same environments through the binding
// (bench/maddpg_reference.py train, Debian's python3-torch): layout A 2x4,
// 16 episodes on 8 environments and 2 threads, the same seeds and config.
//
//   build/bench/python_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include "engine/base/rng.hpp"
#include "engine/env/env_buffers.hpp"
#include "engine/env/vec_env.hpp"
#include "engine/sim/model.hpp"

namespace {

using namespace wire::engine;

const char* kScenario = WIRE_SOURCE_DIR "/scenarios/layout-a-3x6.yaml";
constexpr int kEnvs = 8, kThreads = 2;

void BM_VecEnvFromCpp(benchmark::State& state) {
  VecEnv v(Model::load(kScenario), kEnvs, kThreads);
  EnvStorage b(v.shapes(), kEnvs);
  v.reset(1, b.obs());
  Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    random_allowed_actions(rng, b.mask, v.n_actions(), b.actions);
    v.step(b.actions, b.vec());
  }
  long steps = 0;
  for (auto _ : state) {
    random_allowed_actions(rng, b.mask, v.n_actions(), b.actions);
    v.step(b.actions, b.vec());
    steps += kEnvs;
  }
  state.counters["decisions/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VecEnvFromCpp)->Unit(benchmark::kMillisecond)->MinTime(4.0)->UseRealTime();

// The Python script's own timings ("name value" lines), run once.
void BM_VecEnvFromPython(benchmark::State& state) {
  std::map<std::string, double> got;
  for (auto _ : state) {
    const std::string cmd = "PYTHONPATH=" WIRE_PYTHON_DIR " /usr/bin/python3 " WIRE_SOURCE_DIR
                            "/bench/python_env_bench.py " + std::string(kScenario) + " 400 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    char name[64];
    double v = 0;
    while (p && std::fscanf(p, "%63s %lf", name, &v) == 2) got[name] = v;
    if (p) ::pclose(p);
  }
  if (got.size() != 3) {
    state.SkipWithError("bench/python_env_bench.py failed (is the wire module built in " WIRE_PYTHON_DIR "?)");
    return;
  }
  state.counters["decisions/s"] = got["vec_steps_per_s"];
  state.counters["parallel_env_us"] = got["parallel_env_us"];
  state.counters["bare_env_us"] = got["bare_env_us"];
  state.counters["overhead_us"] = got["parallel_env_us"] - got["bare_env_us"];
}
BENCHMARK(BM_VecEnvFromPython)->Unit(benchmark::kMillisecond)->Iterations(1);

// Training: both sides replay 16 episodes of layout A 2x4 with the config
// below (updates from the second round of episodes on).
const char* kTrainScenario = WIRE_SOURCE_DIR "/scenarios/layout-a-2x4.yaml";
constexpr int kTrainEpisodes = 16, kTrainWarmup = 2400;

std::filesystem::path scratch_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("wire-python-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

void BM_TrainLibTorch(benchmark::State& state) {
  double sps = 0;
  for (auto _ : state) {
    const auto dir = scratch_dir();
    std::ofstream(dir / "config.yaml") << "warmup: " << kTrainWarmup << "\nreplay_capacity: 100000\n";
    const std::string cmd = std::string(WIRE_BINARY) + " train " + kTrainScenario + " --episodes " +
                            std::to_string(kTrainEpisodes) + " --envs " + std::to_string(kEnvs) + " --threads " +
                            std::to_string(kThreads) + " --seed 1 --config " + (dir / "config.yaml").string() +
                            " --out " + (dir / "run").string() + " >/dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    // metrics.csv's last column is env_steps_per_s since the start, on its last row the whole run's.
    std::ifstream csv(dir / "run" / "metrics.csv");
    std::string line, last;
    while (std::getline(csv, line))
      if (!line.empty()) last = line;
    std::filesystem::remove_all(dir);
    if (rc != 0 || last.rfind(',') == std::string::npos) {
      state.SkipWithError("wire train failed");
      return;
    }
    sps = std::stod(last.substr(last.rfind(',') + 1));
  }
  state.counters["env_steps/s"] = sps;
}
BENCHMARK(BM_TrainLibTorch)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_TrainPyTorch(benchmark::State& state) {
  double sps = 0;
  for (auto _ : state) {
    const std::string cmd = "PYTHONPATH=" WIRE_PYTHON_DIR " /usr/bin/python3 " WIRE_SOURCE_DIR
                            "/bench/maddpg_reference.py train " + std::string(kTrainScenario) + " " +
                            std::to_string(kTrainEpisodes) + " " + std::to_string(kEnvs) + " " +
                            std::to_string(kThreads) + " " + std::to_string(kTrainWarmup) + " 2>/dev/null";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p || std::fscanf(p, "env_steps_per_s %lf", &sps) != 1) {
      if (p) ::pclose(p);
      state.SkipWithError("python3-torch is not installed (apt-get install python3-torch)");
      return;
    }
    ::pclose(p);
  }
  state.counters["env_steps/s"] = sps;
}
BENCHMARK(BM_TrainPyTorch)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
