// wire logs generate | check: incident logs for constraint extraction.
#include <cstdio>
#include <memory>
#include <string>

#include "engine/base/output_file.hpp"
#include "engine/env/incident_log.hpp"
#include "engine/sim/model.hpp"
#include "engine/scenario/scenario.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"

namespace wire::tools {

namespace {
struct LogsArgs {
  std::string file, out, dir;
  std::string policy = "greedy";
  int episodes = 10;
  uint64_t seed = 0;
  bool seed_given = false, force = false;
};
}  // namespace

void add_logs(CLI::App& app, Action& action) {
  auto a = std::make_shared<LogsArgs>();
  CLI::App* logs = app.add_subcommand("logs", "Incident logs for constraint extraction: generate, check");
  logs->require_subcommand(1);
  CLI::App* gen = logs->add_subcommand("generate", "Simulate episodes and log every decision step");
  gen->footer(
      "Writes DIR/manifest.json and DIR/episode-NNNNNN.wlog: per decision step the G' snapshot, the stacked\n"
      "local observations F_X, the ground-truth constraint matrix M_c and threshold h_c, and the constraint\n"
      "text as tokens (docs/incident-log-format.md). Files are written whole or not at all; the manifest is\n"
      "rewritten after each episode, so an interrupted run leaves a valid log of the episodes done.");
  gen->add_option("SCENARIO", a->file, "Scenario YAML file")->required();
  gen->add_option("-n,--episodes", a->episodes, "Episodes to log")->check(CLI::Range(1, 100000))->capture_default_str();
  gen->add_option("-p,--policy", a->policy, "random | greedy | assign")
      ->check(CLI::IsMember({"random", "greedy", "assign"}))->capture_default_str();
  add_seed_option(gen, a->seed, a->seed_given, "Base seed");
  gen->add_option("-o,--out", a->out, "Output folder: new or empty, unless --force")->required();
  gen->add_flag("--force", a->force, "Write into a folder that holds files (an earlier run's episodes are overwritten)");
  gen->callback([&action, a] {
    action = [a] {
      const engine::Scenario s = engine::load_scenario(a->file);
      const engine::ModelPtr model = engine::Model::make(s);
      print_input_warnings(s, model->layout);
      engine::OutputDir out(a->out, /*fresh=*/!a->force);  // an earlier run's episodes would mix in
      install_interrupt_handler();
      Progress progress("logs " + s.name, a->episodes);
      const engine::LogManifest m = engine::generate_logs(
          model, a->policy, a->episodes, a->seed_given ? a->seed : s.seed, a->out, [&](int done) {
            progress.update(done);
            if (interrupted()) throw Interrupted{};
          });
      progress.finish();
      out.keep();
      std::printf("%s: %zu episodes logged to %s\n", s.name.c_str(), m.files.size(), a->out.c_str());
      return int(kOk);
    };
  });
  CLI::App* check = logs->add_subcommand("check", "Validate an incident log folder and summarise it");
  check->add_option("DIR", a->dir, "Log folder")->required();
  check->callback([&action, a] {
    action = [a] {
      const engine::LogSummary sum = engine::check_logs(a->dir);
      const engine::LogManifest& m = sum.manifest;
      std::printf("ok %s: wire-incident-log v%u, scenario %s, policy %s, %d episodes, %ld steps\n", a->dir.c_str(),
                  m.version, m.scenario.c_str(), m.policy.c_str(), sum.episodes, sum.steps);
      std::printf("  %d agents, grid %dx%d x %d channels at %.2g m, %d G' nodes x %d features, h_c = %g\n", m.agents,
                  m.grid, m.grid, m.channels, m.cell, m.nodes, m.node_features, m.threshold);
      std::printf("  %ld constraint tokens, %ld constraint cells in M_c\n", sum.tokens, sum.constraint_cells);
      return int(kOk);
    };
  });
}

}  // namespace wire::tools
