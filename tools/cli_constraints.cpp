// wire constraints train LOGS... --out MODEL [--config F] [--epochs N] [--seed S] [--resume]
// wire constraints eval MODEL LOGS... [--against MODEL2]... [--split all|held-out] [--json F]
// The paper's constraint extraction (Alg. 2) trained on incident logs
// (version 2), and scored beside the trivial predictor. MODEL is one
// checkpoint file (atomic, checksummed; learning/checkpoint.hpp) written
// after every epoch, so a stopped run resumes from its last epoch.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/base/error.hpp"
#include "engine/base/output_file.hpp"
#include "engine/base/rng.hpp"
#include "learning/checkpoint.hpp"
#include "learning/constraint_data.hpp"
#include "learning/torch_info.hpp"
#include "learning/train_config.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"

namespace wire::tools {
namespace {

constexpr const char* kKind = "wire-constraint-model";

struct ConstraintsArgs {
  std::vector<std::string> logs, against;
  std::string out, config, model, json, split = "all";
  int epochs = 10;
  uint64_t seed = 1;
  bool seed_given = false, resume = false;
};

// What MODEL's metadata says: enough to rebuild the model before its weights.
struct ModelMeta {
  learning::ConstraintShapes shapes;
  learning::ConstraintTrainConfig cfg;
  uint64_t seed = 1;
  int epochs_done = 0;
  double mc_threshold = 0.5;  // fitted on training samples after each epoch
  std::vector<std::string> logs;
};

std::string meta_text(const ModelMeta& m) {
  const auto& s = m.shapes;
  const auto& c = m.cfg.model;
  nlohmann::ordered_json j = {
      {"kind", kKind}, {"format", 1}, {"wire_version", WIRE_VERSION},
      {"shapes", {{"agents", s.agents}, {"grid", s.grid}, {"channels", s.channels}, {"node_features", s.node_features},
                  {"vocab", s.vocab}, {"steps", s.steps}, {"max_tokens", s.max_tokens}}},
      {"config", {{"batch", m.cfg.batch}, {"gcn_layers", c.gcn_layers}, {"gcn_hidden", c.gcn_hidden},
                  {"lstm_hidden", c.lstm_hidden}, {"embed", c.embed}, {"text_hidden", c.text_hidden},
                  {"cnn_hidden", c.cnn_hidden}, {"lr", c.lr}, {"grad_clip", c.grad_clip}, {"gcn", c.gcn},
                  {"text", c.text}, {"cnn", c.cnn}}},
      {"seed", m.seed}, {"epochs_done", m.epochs_done}, {"mc_threshold", m.mc_threshold}, {"logs", m.logs}};
  return j.dump(1);
}

ModelMeta parse_meta_text(const std::string& text, const std::string& path) {
  ModelMeta m;
  try {
    const auto j = nlohmann::json::parse(text);
    if (j.at("kind") != kKind) throw learning::CheckpointError(path + ": not a constraint model (a " + j.at("kind").dump() + ")");
    const auto& s = j.at("shapes");
    auto& sh = m.shapes;
    sh.agents = s.at("agents"), sh.grid = s.at("grid"), sh.channels = s.at("channels");
    sh.node_features = s.at("node_features"), sh.vocab = s.at("vocab"), sh.steps = s.at("steps");
    sh.max_tokens = s.at("max_tokens");
    const auto& c = j.at("config");
    auto& mc = m.cfg.model;
    m.cfg.batch = c.at("batch"), m.cfg.steps = sh.steps;
    mc.gcn_layers = c.at("gcn_layers"), mc.gcn_hidden = c.at("gcn_hidden"), mc.lstm_hidden = c.at("lstm_hidden");
    mc.embed = c.at("embed"), mc.text_hidden = c.at("text_hidden"), mc.cnn_hidden = c.at("cnn_hidden");
    mc.lr = c.at("lr"), mc.grad_clip = c.at("grad_clip"), mc.gcn = c.at("gcn"), mc.text = c.at("text"), mc.cnn = c.at("cnn");
    m.seed = j.at("seed"), m.epochs_done = j.at("epochs_done");
    m.mc_threshold = j.value("mc_threshold", 0.5);
    if (!(m.mc_threshold > 0 && m.mc_threshold < 1)) throw learning::CheckpointError(path + ": mc_threshold out of (0, 1)");
    m.logs = j.at("logs").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw learning::CheckpointError(path + ": constraint model metadata unreadable: " + e.what());
  }
  return m;
}

void save_model(const std::string& path, const ModelMeta& meta, const learning::ConstraintModel& m) {
  learning::Checkpoint c;
  c.meta = meta_text(meta);
  c.sections["model"] = m.save();
  learning::write_checkpoint(path, c);
}

// The model of a file, with the graphs of `d`'s folders (ids in order).
std::unique_ptr<learning::ConstraintModel> load_model(const learning::Checkpoint& c, const ModelMeta& meta,
                                                      const std::string& path) {
  auto m = std::make_unique<learning::ConstraintModel>(meta.shapes, meta.cfg.model, meta.seed);
  try {
    m->load(c.section("model", path));
  } catch (const std::runtime_error& e) {
    throw learning::CheckpointError(path + ": " + e.what());
  }
  return m;
}

// The logs must be what the model was made for.
void check_fits(const learning::ConstraintShapes& model, const learning::ConstraintShapes& logs, const std::string& path) {
  if (model.agents != logs.agents || model.grid != logs.grid || model.channels != logs.channels ||
      model.node_features != logs.node_features)
    throw learning::CheckpointError(path + ": a model for " + std::to_string(model.agents) + " agents and a " +
                                    std::to_string(model.grid) + "-cell grid; these logs have " +
                                    std::to_string(logs.agents) + " agents and a " + std::to_string(logs.grid) +
                                    "-cell grid");
}

std::vector<int> add_graphs(learning::ConstraintModel& m, const learning::ConstraintDataset& d) {
  std::vector<int> ids;
  for (const auto& l : d.logs) ids.push_back(m.add_graph(l.manifest.nodes, l.manifest.edges));
  return ids;
}

int run_train(const ConstraintsArgs& a) {
  learning::configure_threads(1);
  engine::check_output_file(a.out);  // before any work: a bad path would waste the run
  ModelMeta meta;
  std::unique_ptr<learning::ConstraintModel> model;
  if (a.resume) {
    const learning::Checkpoint c = learning::read_checkpoint(a.out);
    meta = parse_meta_text(c.meta, a.out);
    model = load_model(c, meta, a.out);
  } else {
    meta.cfg = a.config.empty() ? learning::ConstraintTrainConfig{} : learning::load_constraint_config(a.config);
    meta.seed = a.seed_given ? a.seed : 1;
    meta.logs = a.logs;
  }
  learning::ConstraintDataset d = learning::load_constraint_dataset(a.logs, meta.cfg.steps);
  if (a.resume) {
    check_fits(meta.shapes, d.shapes, a.out);
    d.shapes.max_tokens = meta.shapes.max_tokens;
  } else {
    meta.shapes = d.shapes;
    model = std::make_unique<learning::ConstraintModel>(meta.shapes, meta.cfg.model, meta.seed);
  }
  const std::vector<int> graphs = add_graphs(*model, d);
  const auto train = learning::samples(d, learning::Split::train), held = learning::samples(d, learning::Split::held_out);
  if (train.empty()) throw engine::InputError({a.logs[0]}, "", "no training samples (the logs hold no steps)");
  if (held.empty())
    std::printf("wire constraints train: note: no episode is held out (every 5th is: 4, 9, ...; these folders hold "
                "fewer than 5)\n");
  std::printf("wire constraints train: %zu folders, %zu training samples, %zu held out (every 5th episode), "
              "%lld parameters, K %d, T %d, seed %llu, epochs %d..%d\n",
              d.logs.size(), train.size(), held.size(), (long long)model->parameter_count(), d.shapes.steps,
              d.shapes.max_tokens, (unsigned long long)meta.seed, meta.epochs_done, a.epochs);
  if (meta.epochs_done >= a.epochs)
    std::printf("wire constraints train: note: %s has %d epochs already (--epochs is the total)\n", a.out.c_str(),
                meta.epochs_done);
  std::fflush(stdout);
  install_interrupt_handler();
  const int B = meta.cfg.batch;
  // Batches of one folder each; their order and contents from (seed, epoch) alone.
  const auto batches_of = [&](int epoch) {
    engine::Rng rng(engine::episode_seed(meta.seed, 0, epoch));
    std::vector<std::vector<learning::SampleRef>> by_log(d.logs.size()), out;
    for (const auto& r : train) by_log[size_t(r.log)].push_back(r);
    for (auto& v : by_log) {
      for (size_t k = v.size(); k > 1; --k) std::swap(v[k - 1], v[size_t(rng.uniform_int(0, int64_t(k) - 1))]);
      for (size_t i = 0; i < v.size(); i += size_t(B)) out.emplace_back(v.begin() + i, v.begin() + std::min(v.size(), i + size_t(B)));
    }
    for (size_t k = out.size(); k > 1; --k) std::swap(out[k - 1], out[size_t(rng.uniform_int(0, int64_t(k) - 1))]);
    return out;
  };
  // The M_c threshold is fitted on at most kCalibration training samples, evenly spread.
  constexpr size_t kCalibration = 2000;
  std::vector<learning::SampleRef> calibration;
  for (size_t i = 0, stride = (train.size() + kCalibration - 1) / kCalibration; i < train.size(); i += stride)
    calibration.push_back(train[i]);
  const long per_epoch = long((train.size() + size_t(B) - 1) / size_t(B)) + long(d.logs.size());
  Progress bar("constraints", (a.epochs - meta.epochs_done) * per_epoch);
  long done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  long seen = 0;
  for (int epoch = meta.epochs_done; epoch < a.epochs; ++epoch) {
    double sum = 0;
    int n = 0;
    for (const auto& batch : batches_of(epoch)) {
      if (interrupted()) {
        bar.finish();
        std::printf("wire constraints train: interrupted in epoch %d; %s holds %d epochs (--resume continues)\n",
                    epoch + 1, a.out.c_str(), meta.epochs_done);
        return kInterrupted;
      }
      const auto b = learning::make_batch(d, batch.data(), int(batch.size()), graphs[size_t(batch[0].log)]);
      sum += model->train_step(b).total();
      ++n;
      seen += b.size;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char extra[128];
      std::snprintf(extra, sizeof extra, "epoch %d/%d, loss %.4g, %.0f samples/s", epoch + 1, a.epochs, sum / n,
                    secs > 0 ? seen / secs : 0.0);
      bar.update(++done, extra);
    }
    // Held-out losses, then the checkpoint: what a resumed run starts from.
    learning::ConstraintLosses h;
    long hn = 0;
    for (size_t i = 0; i < held.size();) {
      size_t j = i;
      while (j < held.size() && j - i < size_t(B) && held[j].log == held[i].log) ++j;
      const auto l = model->losses(learning::make_batch(d, held.data() + i, int(j - i), graphs[size_t(held[i].log)]));
      const double w = double(j - i);
      h.mc_bce += l.mc_bce * w, h.hc_mse += l.hc_mse * w, h.text_ce += l.text_ce * w;
      hn += long(j - i);
      i = j;
    }
    meta.epochs_done = epoch + 1;
    meta.mc_threshold = learning::fit_mc_threshold(*model, d, graphs, calibration, B);
    save_model(a.out, meta, *model);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char rate[48];
    std::snprintf(rate, sizeof rate, "%.0f samples/s", secs > 0 ? double(seen) / secs : 0.0);
    char text_ce[40] = "";
    if (meta.cfg.model.text && hn > 0) std::snprintf(text_ce, sizeof text_ce, ", text CE %.4g", h.text_ce / hn);
    bar.clear();
    if (hn > 0)
      std::printf("epoch %d: train loss %.4g, %s; held out: M_c BCE %.4g, h_c MSE %.4g%s; M_c threshold %.6g\n",
                  epoch + 1, sum / n, rate, h.mc_bce / hn, h.hc_mse / hn, text_ce, meta.mc_threshold);
    else
      std::printf("epoch %d: train loss %.4g, %s; M_c threshold %.6g\n", epoch + 1, sum / n, rate, meta.mc_threshold);
    std::fflush(stdout);
  }
  bar.finish();
  std::printf("wire constraints train: %d epochs done; %s\n", meta.epochs_done, a.out.c_str());
  return kOk;
}

// The text's scores are null for what generates no text.
nlohmann::ordered_json scores_json(const learning::ConstraintScores& s, bool text) {
  const auto or_null = [&](double v) { return text ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  return {{"samples", s.samples},  {"mc_precision", s.precision}, {"mc_recall", s.recall},
          {"mc_f1", s.f1},         {"hc_mae", s.hc_mae},          {"token_accuracy", or_null(s.token_accuracy)},
          {"exact_match", or_null(s.exact_match)}};
}

// What a model's switches leave on: "GCN + text + CNN", "CNN only", ...
std::string paths(const learning::ConstraintConfig& c) {
  std::string out;
  for (const auto& [on, name] : {std::pair{c.gcn, "GCN"}, std::pair{c.text, "text"}, std::pair{c.cnn, "CNN"}})
    if (on) out += (out.empty() ? "" : " + ") + std::string(name);
  return out.empty() ? "heads only" : out == "CNN" ? "CNN only" : out;
}

int run_eval(const ConstraintsArgs& a) {
  learning::configure_threads(1);
  if (!a.json.empty()) engine::check_output_file(a.json);  // before any work
  struct Scored {
    std::string file, name;
    ModelMeta meta;
    learning::ConstraintScores scores;
  };
  std::vector<Scored> rows;
  std::vector<learning::SampleRef> refs;
  learning::ConstraintDataset d;
  std::vector<std::string> files = {a.model};
  files.insert(files.end(), a.against.begin(), a.against.end());
  for (const std::string& file : files) {
    const learning::Checkpoint c = learning::read_checkpoint(file);
    Scored r{file, "", parse_meta_text(c.meta, file), {}};
    if (rows.empty()) {
      d = learning::load_constraint_dataset(a.logs, r.meta.shapes.steps);
      refs = learning::samples(d, a.split == "held-out" ? learning::Split::held_out : learning::Split::all);
      if (refs.empty())
        throw engine::InputError({a.logs[0]}, "", a.split == "held-out"
                                                      ? "no held-out samples: every 5th episode (4, 9, ...) is held out, and "
                                                        "these folders hold fewer than 5 (--split all scores them all)"
                                                      : "no samples (the logs hold no steps)");
    } else if (r.meta.shapes.steps != rows[0].meta.shapes.steps) {
      throw learning::CheckpointError(file + ": a model over " + std::to_string(r.meta.shapes.steps) + " steps; " +
                                      a.model + " looks back over " + std::to_string(rows[0].meta.shapes.steps));
    }
    check_fits(r.meta.shapes, d.shapes, file);
    d.shapes.max_tokens = r.meta.shapes.max_tokens;  // longer texts are cut to what the model emits
    auto model = load_model(c, r.meta, file);
    const std::vector<int> graphs = add_graphs(*model, d);
    r.scores = learning::score_model(*model, d, graphs, refs, std::max(1, r.meta.cfg.batch), r.meta.mc_threshold);
    char at[32];
    std::snprintf(at, sizeof at, ", M_c at %.4g", r.meta.mc_threshold);
    r.name = std::filesystem::path(file).filename().string() + " (" + paths(r.meta.cfg.model) + at + ")";
    rows.push_back(std::move(r));
  }
  const auto marked = learning::score_marked_cells(d, refs);
  std::printf("wire constraints eval: %s (%d epochs) on %zu folders, %s episodes, %zu samples\n", a.model.c_str(),
              rows[0].meta.epochs_done, d.logs.size(), a.split.c_str(), refs.size());
  std::printf("%-52s %9s %9s %9s %9s %9s %9s\n", "", "M_c P", "M_c R", "M_c F1", "h_c MAE", "token acc", "exact");
  const auto row = [](const std::string& name, const learning::ConstraintScores& s, bool text) {
    char acc[16] = "-", exact[16] = "-";
    if (text) std::snprintf(acc, sizeof acc, "%.3f", s.token_accuracy), std::snprintf(exact, sizeof exact, "%.3f", s.exact_match);
    std::printf("%-52s %9.3f %9.3f %9.3f %9.3f %9s %9s\n", name.c_str(), s.precision, s.recall, s.f1, s.hc_mae, acc, exact);
  };
  for (const Scored& r : rows) row(r.name, r.scores, r.meta.cfg.model.text);
  row("every marked cell (h_c: threshold)", marked, false);
  if (!a.json.empty()) {
    nlohmann::ordered_json j = {{"model", a.model}, {"logs", a.logs}, {"split", a.split},
                                {"epochs", rows[0].meta.epochs_done}, {"mc_threshold", rows[0].meta.mc_threshold},
                                {"paths", paths(rows[0].meta.cfg.model)}, {"scores", scores_json(rows[0].scores, rows[0].meta.cfg.model.text)},
                                {"marked_cells", scores_json(marked, false)}};
    j["against"] = nlohmann::json::array();
    for (size_t k = 1; k < rows.size(); ++k)
      j["against"].push_back({{"model", rows[k].file}, {"paths", paths(rows[k].meta.cfg.model)},
                              {"mc_threshold", rows[k].meta.mc_threshold},
                              {"scores", scores_json(rows[k].scores, rows[k].meta.cfg.model.text)}});
    engine::write_file_atomic(a.json, j.dump(2) + "\n");
    std::printf("  json: %s\n", a.json.c_str());
  }
  return kOk;
}

}  // namespace

void add_constraints(CLI::App& app, Action& action) {
  auto a = std::make_shared<ConstraintsArgs>();
  CLI::App* cmd = app.add_subcommand("constraints", "Train and evaluate the constraint extraction model (Alg. 2) on incident logs");
  cmd->require_subcommand(1);
  CLI::App* train = cmd->add_subcommand("train", "Train on incident logs (version 2); MODEL is written after every epoch");
  train->footer("Every 5th episode of each folder is held out (its losses are printed per epoch). Config keys:\n"
                "docs/constraints.md. Ctrl-C stops; --resume continues from MODEL's last epoch.");
  train->add_option("LOGS", a->logs, "Log folders (wire logs generate)")->required()->check(CLI::ExistingDirectory);
  train->add_option("-o,--out", a->out, "The model file")->required();
  CLI::Option* config = train->add_option("--config", a->config, "Model and training config (YAML)");
  train->add_option("--epochs", a->epochs, "Epochs in all")->check(CLI::Range(1, 100000))->capture_default_str();
  CLI::Option* seed = add_seed_option(train, a->seed, a->seed_given, "Weights and shuffling", "1");
  // A resumed model goes on with its own config and seed.
  train->add_flag("--resume", a->resume, "Continue the model in --out (with its own config and seed)")->excludes(config)->excludes(seed);
  train->callback([&action, a] { action = [a] { return run_train(*a); }; });
  CLI::App* eval = cmd->add_subcommand("eval", "Score a model on incident logs beside the trivial predictor");
  eval->add_option("MODEL", a->model, "A model file of wire constraints train")->required();
  eval->add_option("LOGS", a->logs, "Log folders")->required()->check(CLI::ExistingDirectory);
  eval->add_option("--split", a->split, "all | held-out (every 5th episode)")->check(CLI::IsMember({"all", "held-out"}))->capture_default_str();
  eval->add_option("--against", a->against, "Other models scored in the same table (e.g. CNN only: gcn and text off)");
  eval->add_option("--json", a->json, "Write the scores as JSON here");
  eval->callback([&action, a] { action = [a] { return run_eval(*a); }; });
}

}  // namespace wire::tools
