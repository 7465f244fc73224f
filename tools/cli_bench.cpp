// wire bench: runs the Google Benchmark suites (bench/*_bench, built beside
// wire) and reports every figure beside its bare-library baseline, as a table
// and, with --json, as {name, value, unit, baseline, ratio} records that can
// be compared across commits.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/base/error.hpp"
#include "engine/base/output_file.hpp"
#include "tools/bench_figures.hpp"
#include "tools/commands.hpp"

namespace wire::tools {

namespace {
struct BenchArgs {
  std::vector<std::string> suites;
  std::string json, bench_dir, filter;
};

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// bench/ beside the wire executable (build/wire -> build/bench/).
std::string default_bench_dir() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "bench" : (self.parent_path() / "bench").string();
}

struct Run {
  std::string suite, tag, env;  // env: assignments before the command
};

std::vector<Run> runs_of(const std::string& suite) {
  // llvmpipe fixes its rasteriser threads per process: one run per count.
  if (suite == "render") return {{suite, "threads1", "WIRE_BENCH_THREADS=1"}, {suite, "threads2", "WIRE_BENCH_THREADS=2"}};
  return {{suite, "", ""}};
}

// Runs one suite; its console output goes to stderr as progress. Returns the
// JSON it wrote, or throws; 130 as the exit status when interrupted.
nlohmann::json run_suite(const std::string& exe, const Run& r, const std::string& filter, int& status) {
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("wire-bench-" + std::to_string(::getpid()) + "-" + r.suite + r.tag + ".json")).string();
  std::string cmd = (r.env.empty() ? "" : r.env + " ") + quoted(exe) + " --benchmark_out=" + quoted(out) +
                    " --benchmark_out_format=json";
  if (!filter.empty()) cmd += " --benchmark_filter=" + quoted(filter);
  cmd += " 1>&2";
  const int st = std::system(cmd.c_str());
  nlohmann::json j;
  std::ifstream in(out);
  if (in) {
    try {
      in >> j;
    } catch (const nlohmann::json::exception&) {
      j = nlohmann::json();
    }
  }
  std::filesystem::remove(out);
  if (st != 0) {
    status = (WIFSIGNALED(st) && WTERMSIG(st) == SIGINT) || (WIFEXITED(st) && WEXITSTATUS(st) == 130) ? kInterrupted : kBadInput;
    if (status == kBadInput) std::fprintf(stderr, "wire bench: %s failed (status %d)\n", exe.c_str(), st);
  }
  return j;
}

void print_table(const std::vector<Figure>& figs) {
  std::printf("%-42s %14s %-22s %14s %8s\n", "figure", "value", "unit", "baseline", "ratio");
  for (const Figure& f : figs) {
    char base[32] = "", ratio[32] = "";
    if (f.baseline) std::snprintf(base, sizeof base, "%.4g", *f.baseline);
    if (f.ratio) std::snprintf(ratio, sizeof ratio, "%.3f", *f.ratio);
    std::printf("%-42s %14.4g %-22s %14s %8s\n", f.name.c_str(), f.value, f.unit.c_str(), base, ratio);
  }
}

int run_bench(const BenchArgs& a) {
  const std::string dir = a.bench_dir.empty() ? default_bench_dir() : a.bench_dir;
  const std::vector<std::string> suites = a.suites.empty() ? bench_suites() : a.suites;
  std::vector<Figure> figs;
  nlohmann::json context;
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& suite : suites) {
    const std::string exe = (std::filesystem::path(dir) / (suite + "_bench")).string();
    if (::access(exe.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "wire bench: no %s (build the benchmarks: cmake -DWIRE_BUILD_BENCH=ON, or --bench-dir)\n",
                   exe.c_str());
      return kBadInput;
    }
    for (const Run& r : runs_of(suite)) {
      std::fprintf(stderr, "bench: %s%s%s\n", suite.c_str(), r.tag.empty() ? "" : ", ", r.tag.c_str());
      int status = kOk;
      const nlohmann::json j = run_suite(exe, r, a.filter, status);
      if (status != kOk) return status;
      if (context.is_null() && j.contains("context")) context = j["context"];
      for (Figure& f : figures_from_run(suite, j, r.tag)) figs.push_back(std::move(f));
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_table(figs);
  std::printf("%zu figures in %.0f s\n", figs.size(), wall);
  if (!a.json.empty()) {
    nlohmann::json out;
    out["wire"] = version_text();
    out["context"] = context;
    out["figures"] = figures_json(figs);
    engine::write_file_atomic(a.json, out.dump(1) + "\n");
    std::printf("  json: %s\n", a.json.c_str());
  }
  return kOk;
}
}  // namespace

void add_bench(CLI::App& app, Action& action) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Run the benchmarks; each figure beside the bare library doing the same work");
  cmd->footer(
      "Runs bench/{scenario,engine,env,learning,python,render}_bench (built beside wire) and reads their\n"
      "Google Benchmark JSON. The render suite runs once per rasteriser thread count (1 and 2). A full run\n"
      "takes about 8 minutes on 2 cores. Example:\n"
      "  wire bench --json bench.json\n"
      "  wire bench --suite engine --suite env");
  cmd->add_option("--suite", a->suites, "scenario | engine | env | learning | python | render (repeatable; default: all)")
      ->check(CLI::IsMember(bench_suites()));
  cmd->add_option("--json", a->json, "Write the figures as JSON here");
  cmd->add_option("--filter", a->filter, "Only benchmarks matching this regex (Google Benchmark's filter)");
  cmd->add_option("--bench-dir", a->bench_dir, "Where the *_bench programs are (default: bench/ beside wire)");
  cmd->callback([&action, a] { action = [a] { return run_bench(*a); }; });
}

}  // namespace wire::tools
