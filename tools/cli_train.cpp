// wire train TARGET --algo maddpg --episodes N --seed S --envs E --threads T
// --config F --out DIR [--resume]: train response agents (or MPE's particles,
// TARGET mpe:spread) and write a run directory: config.yaml, run.json,
// metrics.csv, curve.png, checkpoints best and last.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/base/output_file.hpp"
#include "learning/torch_info.hpp"
#include "learning/trainer.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"
#include "tools/train_target.hpp"

namespace wire::tools {
namespace {

struct TrainArgs {
  std::string target;
  std::string algo = "maddpg";
  int episodes = 10000;
  uint64_t seed = 0;
  bool seed_given = false;
  int envs = 8;
  int threads = 1;
  std::string config;
  std::string out;
  bool resume = false;
};

// Draws curve.png from metrics.csv with tools/plot_curve.py (matplotlib);
// a machine without them gets a warning, the run stays valid. True when drawn.
bool plot_curve(const std::string& dir) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto script = exe.parent_path() / "plot_curve.py";
  if (ec || !std::filesystem::exists(script)) {
    std::fprintf(stderr, "wire train: warning: %s is missing; no curve.png\n", script.c_str());
    return false;
  }
  // Debian's python3 (with python3-matplotlib), not whatever python3 a PATH finds first.
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script.string() + "' '" + dir + "/metrics.csv' '" + dir + "/curve.png'";
  if (std::system(cmd.c_str()) == 0) return true;
  std::fprintf(stderr, "wire train: warning: could not draw curve.png (python3-matplotlib installed?)\n");
  return false;
}

int run_train(const TrainArgs& a) {
  learning::configure_threads(a.threads);
  Target t = make_target(a.target, a.envs, a.threads);
  learning::TrainSpec spec;
  spec.env_id = a.target;
  spec.env_digest = t.digest;
  spec.algo = a.algo == "safe-maddpg" ? learning::Algo::safe_maddpg : learning::Algo::maddpg;
  spec.cfg = a.config.empty() ? learning::TrainConfig{} : learning::load_train_config(a.config);
  spec.config_file = a.config;
  spec.seed = a.seed_given ? a.seed : t.default_seed;
  spec.episodes = a.episodes;
  spec.out_dir = a.out;
  spec.resume = a.resume;
  spec.version = WIRE_VERSION;
  // A new run needs an empty folder (an old run's files would mix in); a
  // resumed one its own.
  engine::OutputDir dir(a.out, !a.resume);
  learning::Trainer trainer(*t.env, spec);
  const auto& sh = t.env->shapes();
  const nlohmann::json run = {{"target", a.target}, {"algo", a.algo}, {"episodes", a.episodes},
                              {"seed", spec.seed},  {"envs", a.envs}, {"threads", a.threads},
                              {"wire_version", WIRE_VERSION}, {"torch", learning::torch_info().torch_version},
                              {"blas", learning::torch_info().blas}};
  engine::write_file_atomic(a.out + "/config.yaml", learning::to_yaml(spec.cfg));
  engine::write_file_atomic(a.out + "/run.json", run.dump(2) + "\n");
  dir.keep();
  std::printf("wire train: %s, %s, %d agents x %d actions, %d envs, %d threads, seed %llu, %s episodes %d..%d\n",
              a.target.c_str(), a.algo.c_str(), sh.agents, sh.actions, a.envs, a.threads,
              (unsigned long long)spec.seed, a.resume ? "resuming at" : "", trainer.episodes_done(), a.episodes);
  std::printf("  replay: %zu transitions x %zu bytes = %.0f MiB\n", trainer.replay_capacity(), trainer.replay_row_bytes(),
              double(trainer.replay_capacity()) * double(trainer.replay_row_bytes()) / (1 << 20));
  std::fflush(stdout);

  install_interrupt_handler();
  Progress bar("train", a.episodes);
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  int logged = trainer.episodes_done();
  const int log_every = std::max(1, spec.cfg.checkpoint_every);
  const auto names = t.env->episode_metric_names();
  const bool finished = trainer.run([] { return interrupted(); }, [&](const learning::TrainStatus& s) {
    char extra[160];
    std::snprintf(extra, sizeof extra, "%s %.4g (last 100), %.0f steps/s, %.1f updates/s", names[0].c_str(),
                  s.recent.empty() ? 0.0 : s.recent[0], s.env_steps_per_s, s.updates_per_s);
    bar.update(s.episodes_done, extra);
    if (!tty && s.episodes_done / log_every != logged / log_every) {
      std::printf("episode %d/%d: %s\n", s.episodes_done, s.episodes_total, extra);
      std::fflush(stdout);
    }
    logged = s.episodes_done;
  });
  bar.finish();
  if (!trainer.cost_model_losses().empty()) {
    std::printf("  cost models (pretrained on %lld random-action transitions): MSE per epoch", (long long)spec.cfg.cost_pretrain_steps);
    for (double l : trainer.cost_model_losses()) std::printf(" %.4g", l);
    std::printf("\n");
  }
  const bool drawn = plot_curve(a.out);
  if (!finished) {
    std::printf("wire train: interrupted after %d episodes; %s/last written (--resume continues)\n",
                trainer.episodes_done(), a.out.c_str());
    return kInterrupted;
  }
  std::printf("wire train: %d episodes done; %s/{metrics.csv,%sbest,last}\n", trainer.episodes_done(), a.out.c_str(),
              drawn ? "curve.png," : "");
  return kOk;
}

}  // namespace

void add_train(CLI::App& app, Action& action) {
  auto a = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train", "Train response agents (MADDPG) on a scenario, or on MPE's spread task");
  cmd->add_option("target", a->target, "Scenario file, or mpe:spread / mpe:spread-safe (MPE cooperative navigation)")
      ->required();
  cmd->add_option("--algo", a->algo, "Learning algorithm")->check(CLI::IsMember({"maddpg", "safe-maddpg"}))->capture_default_str();
  cmd->add_option("-n,--episodes", a->episodes, "Episodes in all (over every environment)")
      ->check(CLI::Range(1, 100'000'000))
      ->capture_default_str();
  add_seed_option(cmd, a->seed, a->seed_given, "Run seed (default: the scenario's seed; 0 for MPE)");
  cmd->add_option("--envs", a->envs, "Environments stepped together")->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_option("-j,--threads", a->threads, "Threads for LibTorch, its BLAS and the environments")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--config", a->config, "Training config (YAML; keys in docs/train.md)");
  cmd->add_option("-o,--out", a->out, "Run directory (new: must be empty; --resume: the run's own)")->required();
  cmd->add_flag("--resume", a->resume, "Continue the run in --out from its checkpoint 'last'");
  cmd->callback([a, &action] { action = [a] { return run_train(*a); }; });
}

}  // namespace wire::tools
