// wire simulate SCENARIO --policy P --episodes N --seed S --out DIR: run
// episodes with a heuristic policy, print the metrics, write them.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "engine/base/output_file.hpp"
#include "engine/base/rng.hpp"
#include "engine/policy/policy.hpp"
#include "tools/train_target.hpp"
#include "tools/trained_policy.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/simulation.hpp"
#include "engine/sim/trace.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"

namespace wire::tools {

namespace {

struct SimulateArgs {
  std::string file;
  std::string policy = "greedy";
  int episodes = 10;
  uint64_t seed = 0;
  bool seed_given = false;
  std::string out;
  std::string trace;
  bool ghosts = false;
  int threads = 1;
};

struct Stat {
  double mean = 0, std = 0;
  int n = 0;
};

Stat stat_of(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
  return s;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

int run_simulate(const SimulateArgs& a) {
  const engine::Scenario s = engine::load_scenario(a.file);
  const engine::ModelPtr model = engine::Model::make(s);
  print_input_warnings(s, model->layout);
  const bool trained = is_run_directory(a.policy);
  const engine::PolicyKind kind = trained ? engine::PolicyKind::idle : engine::parse_policy(a.policy);
  const std::string digest = trained ? scenario_digest(a.file) : "";
  if (trained) {
    if (!a.trace.empty() || a.ghosts)
      throw engine::InputError({a.policy, 0, 0}, "", "--trace and --ghost-agvs are for the heuristic policies");
    TrainedDriver check(model, a.policy, digest);  // a foreign or broken run fails here, before any episode
  }
  const uint64_t base = a.seed_given ? a.seed : s.seed;
  if (!a.out.empty()) engine::make_output_dir(a.out);
  if (!a.trace.empty()) engine::check_output_file(a.trace);  // found out now, not after the episodes have run

  install_interrupt_handler();
  std::vector<engine::EpisodeMetrics> results(a.episodes);
  std::vector<uint8_t> finished(a.episodes, 0);
  std::vector<std::string> traces(a.trace.empty() ? 0 : a.episodes);
  std::atomic<int> next{0}, done{0};
  std::atomic<long> steps{0};
  std::mutex report;
  Progress progress("simulate " + s.name + " (" + a.policy + ")", a.episodes);
  const auto t0 = std::chrono::steady_clock::now();
  std::string failure;
  auto worker = [&] {
    engine::Simulation heuristic_sim(model);
    engine::HeuristicPolicy policy(kind);
    heuristic_sim.set_trace(!a.trace.empty());
    heuristic_sim.set_ghost_agvs(a.ghosts);
    // A trained policy acts through an Env of its own, on the same seeds.
    std::unique_ptr<TrainedDriver> driver = trained ? std::make_unique<TrainedDriver>(model, a.policy, digest) : nullptr;
    const engine::Simulation& sim = driver ? driver->sim() : heuristic_sim;
    std::vector<engine::TraceEvent> events;
    for (int e; (e = next.fetch_add(1)) < a.episodes && !interrupted();) {
      if (driver) {
        driver->reset(engine::episode_seed(base, 0, e));
        while (!sim.done() && !interrupted()) {
          driver->step(nullptr);
          steps.fetch_add(1);
        }
      } else {
        heuristic_sim.reset(engine::episode_seed(base, 0, e));
        policy.reset();
      }
      while (!sim.done() && !interrupted()) {
        const double r = heuristic_sim.step(policy.act(heuristic_sim));
        steps.fetch_add(1);
        if (a.trace.empty()) continue;
        std::string& t = traces[e];
        heuristic_sim.take_trace(events);
        for (const engine::TraceEvent& ev : events) (t += engine::trace_event_json(sim.context(), sim.state(), ev, e)) += '\n';
        (t += engine::trace_step_json(sim.state(), r, e)) += '\n';
      }
      if (interrupted() && !sim.done()) break;
      results[e] = sim.metrics();
      finished[e] = 1;
      if (sim.state().blew_up) {
        std::lock_guard<std::mutex> lock(report);
        std::fprintf(stderr, "\nwarning: episode %d: %s\n", e, sim.state().blow_up_message.c_str());
      }
      const int d = done.fetch_add(1) + 1;
      std::lock_guard<std::mutex> lock(report);
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress.update(d, number(steps.load() * s.episode.decision_interval / std::max(el, 1e-9)) + "x real time");
    }
  };
  const int nthreads = std::max(1, std::min(a.threads, a.episodes));
  std::vector<std::thread> pool;
  for (int i = 1; i < nthreads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Only episodes run to their end count, in episode order.
  std::vector<int> kept;
  for (int e = 0; e < a.episodes; ++e)
    if (finished[e]) kept.push_back(e);
  std::vector<std::string> names;
  for (const auto& [name, v] : engine::metric_list(engine::EpisodeMetrics{})) names.push_back(name);
  std::vector<Stat> stats;
  for (size_t m = 0; m < names.size(); ++m) {
    std::vector<double> v;
    for (int e : kept) v.push_back(engine::metric_list(results[e])[m].second);
    stats.push_back(stat_of(v));
  }
  std::printf("%s, policy %s, %zu episodes, seed %llu\n", s.name.c_str(), a.policy.c_str(), kept.size(),
              static_cast<unsigned long long>(base));
  for (size_t m = 0; m < names.size(); ++m)
    std::printf("  %-24s %12s +- %s\n", names[m].c_str(), number(stats[m].mean).c_str(), number(stats[m].std).c_str());
  const double sim_seconds = steps.load() * s.episode.decision_interval;
  std::printf("  %.0f simulated seconds in %.2f s wall (%.0fx real time)\n", sim_seconds, wall, sim_seconds / std::max(wall, 1e-9));

  if (!a.out.empty()) {
    nlohmann::ordered_json j;
    j["scenario"] = s.name;
    j["scenario_file"] = a.file;
    j["policy"] = a.policy;
    j["seed"] = base;
    j["episodes"] = kept.size();
    for (size_t m = 0; m < names.size(); ++m)
      j[names[m]] = {{"mean", stats[m].mean}, {"std", stats[m].std}, {"n", stats[m].n}};
    const std::filesystem::path dir(a.out);
    engine::write_file_atomic((dir / "metrics.json").string(), j.dump(2) + "\n");
    std::ostringstream csv;
    csv << "episode,seed";
    for (const auto& n : names) csv << ',' << n;
    csv << '\n';
    for (int e : kept) {
      csv << e << ',' << engine::episode_seed(base, 0, e);
      for (const auto& [n, v] : engine::metric_list(results[e])) csv << ',' << number(v);
      csv << '\n';
    }
    engine::write_file_atomic((dir / "episodes.csv").string(), csv.str());
    std::printf("  wrote %s/{metrics.json, episodes.csv}\n", a.out.c_str());
  }
  if (!a.trace.empty()) {
    std::string all;
    for (int e : kept) all += traces[e];
    engine::write_file_atomic(a.trace, all);
    std::printf("  wrote %s (%zu lines, %.1f KiB)\n", a.trace.c_str(), static_cast<size_t>(std::count(all.begin(), all.end(), '\n')),
                all.size() / 1024.0);
  }
  if (interrupted()) {
    std::fprintf(stderr, "interrupted: %zu of %d episodes done and written\n", kept.size(), a.episodes);
    return kInterrupted;
  }
  return kOk;
}

void add_simulate(CLI::App& app, Action& action) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run episodes with a heuristic responder policy; print and write metrics");
  cmd->footer(
      "Each episode is seeded from --seed (default: the scenario's seed) and its index, so results do not\n"
      "depend on --threads. Writes DIR/metrics.json (every metric as {mean, std, n}, with the scenario,\n"
      "policy and seed) and DIR/episodes.csv (one row per episode). Ctrl-C stops after the running\n"
      "episodes' current step and writes the episodes already finished. --trace FILE.jsonl writes every\n"
      "episode's timeline: one JSON line per decision and per event (docs/model.md, \"Trace\").");
  cmd->add_option("SCENARIO", a->file, "Scenario YAML file")->required();
  cmd->add_option("-p,--policy", a->policy, "idle | greedy | assign | RUN (a run directory of wire train: its best policy)")
      ->check(CLI::Validator(check_policy_name, "POLICY"))
      ->capture_default_str();
  cmd->add_option("-n,--episodes", a->episodes, "Episodes to run")->check(CLI::Range(1, 1000000))->capture_default_str();
  add_seed_option(cmd, a->seed, a->seed_given, "Base seed");
  cmd->add_option("-o,--out", a->out, "Output folder for metrics.json and episodes.csv");
  cmd->add_option("--trace", a->trace, "Write the episodes' timelines here (JSON lines)");
  cmd->add_flag("--ghost-agvs", a->ghosts, "AGVs pass through each other (the bound traffic is measured against)");
  cmd->add_option("-j,--threads", a->threads, "Episodes run in parallel")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->callback([&action, a] { action = [a] { return run_simulate(*a); }; });
}

}  // namespace wire::tools
