// The figures `wire bench` reports, read from Google Benchmark's JSON output:
// each is one benchmark's time or counter, beside the baseline measured in the
// same run where there is one (the bare library doing the same work).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wire::tools {

struct Figure {
  std::string name;  // "engine.world_step"
  double value = 0;
  std::string unit;                 // "us", "steps/s", ...
  std::optional<double> baseline;   // the bare library's figure, same unit
  std::optional<double> ratio;      // value / baseline
  std::string note;                 // what the baseline is
};

// The benchmark suites (bench/<suite>_bench), in the order they run.
const std::vector<std::string>& bench_suites();

// Figures of one suite from one run's JSON (`--benchmark_out_format=json`).
// `tag` is appended to every name ("threads1" for the render suite's runs).
// A benchmark the run lacks (filtered out) gives no figure.
std::vector<Figure> figures_from_run(const std::string& suite, const nlohmann::json& run, const std::string& tag = "");

// {"name", "value", "unit", "baseline", "ratio"} per figure (baseline and ratio null when none).
nlohmann::json figures_json(const std::vector<Figure>& figures);

}  // namespace wire::tools
