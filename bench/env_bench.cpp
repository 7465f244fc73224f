// The environment: decision steps per second with random allowed actions
// (layout A 3x6), beside the bound bare Bullet sets for the same bodies (its
// steps per second over the physics steps per decision); VecEnv scaling over
// threads; heap allocations per step in steady state (a counting allocator).
//
//   build/bench/env_bench
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "bench/bare_world.hpp"
#include "engine/env/env.hpp"
#include "engine/base/rng.hpp"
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

struct Buffers {
  std::vector<float> obs, rewards, costs;
  std::vector<uint8_t> masks, dones;
  std::vector<int32_t> actions;
  Buffers(size_t envs, size_t agents, size_t obs_size, size_t n_actions)
      : obs(envs * agents * obs_size),
        rewards(envs * agents),
        costs(envs * agents * kCostKinds),
        masks(envs * agents * n_actions),
        dones(envs * agents),
        actions(envs * agents) {}
};

void random_allowed(Rng& rng, const std::vector<uint8_t>& masks, size_t n_actions, std::vector<int32_t>& out) {
  for (size_t i = 0; i < out.size(); ++i) {
    int32_t pick = 0, seen = 0;
    for (size_t k = 0; k < n_actions; ++k)
      if (masks[i * n_actions + k] && rng.uniform_int(0, seen++) == 0) pick = static_cast<int32_t>(k);
    out[i] = pick;
  }
}

void BM_BareBulletBound(benchmark::State& state) {
  BareWorld w;
  long i = 0;
  for (auto _ : state) w.step(i++);
  const double substeps = fx().s.episode.decision_interval * fx().s.episode.physics_rate;
  state.counters["decisions/s bound"] = benchmark::Counter(static_cast<double>(i) / substeps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareBulletBound)->Unit(benchmark::kMicrosecond);

void BM_EnvRandomActions(benchmark::State& state) {
  Env env(fx().s, fx().L);
  Buffers b(1, env.n_agents(), env.obs_size(), env.n_actions());
  env.reset(1, b.obs.data(), b.masks.data());
  Rng rng(3);
  uint64_t seed = 1;
  long steps = 0, allocs = 0, counted = 0;
  for (auto _ : state) {
    if (env.done()) env.reset(++seed, b.obs.data(), b.masks.data());
    random_allowed(rng, b.masks, env.n_actions(), b.actions);
    const long before = g_allocations.load();
    env.step(b.actions.data(), b.obs.data(), b.masks.data(), b.rewards.data(), b.costs.data(), b.dones.data());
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
  VecEnv v(fx().s, fx().L, envs, threads);
  Buffers b(envs, v.n_agents(), v.obs_size(), v.n_actions());
  v.reset(1, b.obs.data(), b.masks.data());
  Rng rng(3);
  long steps = 0;
  for (auto _ : state) {
    random_allowed(rng, b.masks, v.n_actions(), b.actions);
    v.step(b.actions.data(), b.obs.data(), b.masks.data(), b.rewards.data(), b.costs.data(), b.dones.data());
    steps += envs;
  }
  state.counters["decisions/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VecEnv)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(4.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
