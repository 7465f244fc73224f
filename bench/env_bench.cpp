// The environment: decision steps per second with random allowed actions
// (layout A 3x6), beside the bound bare Bullet sets for the same bodies (its
// steps per second over the physics steps per decision); VecEnv scaling over
// threads; heap allocations per step in steady state (a counting allocator).
//
//   build/bench/env_bench
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <malloc.h>
#include <memory>
#include <new>

#include "bench/bare_world.hpp"
#include "engine/env/env.hpp"
#include "engine/base/rng.hpp"
#include "engine/env/env_buffers.hpp"
#include "engine/env/vec_env.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace wire::engine;
using wire::bench::BareWorld;
using wire::bench::fx;

void BM_BareBulletBound(benchmark::State& state) {
  BareWorld w;
  long i = 0;
  for (auto _ : state) w.step(i++);
  const double substeps = fx().s.episode.decision_interval * fx().s.episode.physics_rate;
  state.counters["decisions/s bound"] = benchmark::Counter(static_cast<double>(i) / substeps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareBulletBound)->Unit(benchmark::kMicrosecond);

void BM_EnvRandomActions(benchmark::State& state) {
  Env env(fx().model);
  EnvStorage b(env.shapes());
  env.reset(1, b.obs());
  Rng rng(3);
  uint64_t seed = 1;
  long steps = 0, allocs = 0, counted = 0;
  for (auto _ : state) {
    if (env.done()) env.reset(++seed, b.obs());
    random_allowed_actions(rng, b.mask, env.n_actions(), b.actions);
    const long before = g_allocations.load();
    env.step(b.actions, b.obs(), b.out());
    if (steps > 50) {  // steady state: past the first decisions of the run
      allocs += g_allocations.load() - before;
      ++counted;
    }
    ++steps;
  }
  state.counters["decisions/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["allocs/step"] = counted ? static_cast<double>(allocs) / counted : 0.0;
}
BENCHMARK(BM_EnvRandomActions)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_VecEnv(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int envs = 4;
  VecEnv v(fx().model, envs, threads);
  EnvStorage b(v.shapes(), envs);
  v.reset(1, b.obs());
  Rng rng(3);
  long steps = 0;
  for (auto _ : state) {
    random_allowed_actions(rng, b.mask, v.n_actions(), b.actions);
    v.step(b.actions, b.vec());
    steps += envs;
  }
  state.counters["decisions/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VecEnv)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(4.0)->UseRealTime();


// Heap bytes in use (glibc's count): unlike the resident set, it does not
// depend on what earlier benchmarks freed and the allocator kept.
double heap_mib() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

// Memory of a VecEnv's environments, as a user makes them: the first with
// the Model it needs (scenario, layout, per-scenario context), then each of
// the 2nd..8th, which share that Model and add only their world and state.
void BM_VecEnvMemory(benchmark::State& state) {
  const int envs = 8;
  double first = 0, rest = 0, model_mib = 0;
  for (auto _ : state) {
    const double before = heap_mib();
    const ModelPtr model = Model::load(WIRE_SOURCE_DIR "/scenarios/layout-a-3x6.yaml");
    const double with_model = heap_mib();
    std::vector<std::unique_ptr<Env>> made;
    made.push_back(std::make_unique<Env>(model));
    const double one = heap_mib();
    for (int e = 1; e < envs; ++e) made.push_back(std::make_unique<Env>(model));
    const double all = heap_mib();
    model_mib = with_model - before;
    first = one - before;
    rest = (all - one) / (envs - 1);
  }
  state.counters["MiB model"] = model_mib;
  state.counters["MiB first env"] = first;
  state.counters["MiB each of envs 2..8"] = rest;
  state.counters["share of first"] = first > 0 ? rest / first : 0.0;
}
BENCHMARK(BM_VecEnvMemory)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
