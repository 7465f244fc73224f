// Scenario load + G' derivation for a 120 m x 80 m warehouse with 3,000
// shelves at raster 0.25 m, beside bare yaml-cpp parsing the same text.
//
//   build/bench/scenario_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include "engine/layout/layout.hpp"
#include "engine/layout/raster.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/scenario/synthetic_layout.hpp"

namespace {

using namespace wire::engine;

const std::string& text() {
  static const std::string t = synthetic_warehouse_yaml();
  return t;
}

// Baseline: yaml-cpp alone, building the node tree and reading every scalar.
void BM_BareYamlCppLoad(benchmark::State& state) {
  for (auto _ : state) {
    YAML::Node root = YAML::Load(text());
    size_t n = 0;
    for (const auto& r : root["racks"]) n += r["id"].Scalar().size() + r["origin"][0].as<double>();
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_BareYamlCppLoad)->Unit(benchmark::kMillisecond);

void BM_ParseScenario(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(parse_scenario(text(), "synthetic.yaml"));
  state.counters["shelves"] = static_cast<double>(parse_scenario(text(), "synthetic.yaml").shelves.size());
}
BENCHMARK(BM_ParseScenario)->Unit(benchmark::kMillisecond);

void BM_Rasterise(benchmark::State& state) {
  const Scenario s = parse_scenario(text(), "synthetic.yaml");
  const auto solids = build_solids(s);
  for (auto _ : state) benchmark::DoNotOptimize(rasterise(s.floor.size, s.floor.raster, solids));
}
BENCHMARK(BM_Rasterise)->Unit(benchmark::kMillisecond);

void BM_DeriveLayout(benchmark::State& state) {
  const Scenario s = parse_scenario(text(), "synthetic.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(derive_layout(s));
  const Layout L = derive_layout(s);
  state.counters["V'"] = static_cast<double>(L.gp.nodes.size());
  state.counters["E'"] = static_cast<double>(L.gp.edges.size());
}
BENCHMARK(BM_DeriveLayout)->Unit(benchmark::kMillisecond);

// The whole of `wire validate` on this file, bar reading it from disk.
void BM_LoadAndDerive(benchmark::State& state) {
  for (auto _ : state) {
    const Scenario s = parse_scenario(text(), "synthetic.yaml");
    benchmark::DoNotOptimize(derive_layout(s));
  }
}
BENCHMARK(BM_LoadAndDerive)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
