#include "learning/constraint_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/base/error.hpp"
#include "engine/env/env.hpp"

namespace wire::learning {

ConstraintDataset load_constraint_dataset(const std::vector<std::string>& dirs, int steps) {
  ConstraintDataset d;
  ConstraintShapes& s = d.shapes;
  s.steps = steps;
  s.vocab = int(engine::log_vocabulary().size());
  s.max_tokens = 1;
  for (const std::string& dir : dirs) {
    ConstraintLogs logs;
    logs.dir = dir;
    logs.manifest = engine::read_manifest(dir);
    const engine::LogManifest& m = logs.manifest;
    const engine::SourceLoc at{(std::filesystem::path(dir) / "manifest.json").string()};
    if (m.version < 2)
      throw engine::InputError(at, "version", "version 1 logs carry no G' edges (and a constant h_c): regenerate them "
                                              "with this wire's `wire logs generate`");
    if (d.logs.empty()) {
      s.agents = m.agents, s.grid = m.grid, s.channels = m.channels, s.node_features = m.node_features;
    } else if (m.agents != s.agents || m.grid != s.grid || m.channels != s.channels || m.node_features != s.node_features) {
      throw engine::InputError(at, "agents", "these logs have " + std::to_string(m.agents) + " agents and a " +
                                                 std::to_string(m.grid) + "-cell grid; " + d.logs[0].dir + " has " +
                                                 std::to_string(s.agents) + " and " + std::to_string(s.grid));
    }
    for (const std::string& f : m.files) {
      logs.episodes.push_back(engine::read_episode_log((std::filesystem::path(dir) / f).string(), m));
      for (const engine::LogStep& st : logs.episodes.back()) s.max_tokens = std::max(s.max_tokens, int(st.tokens.size()));
    }
    d.logs.push_back(std::move(logs));
  }
  return d;
}

std::vector<SampleRef> samples(const ConstraintDataset& d, Split split) {
  std::vector<SampleRef> out;
  for (size_t l = 0; l < d.logs.size(); ++l)
    for (size_t e = 0; e < d.logs[l].episodes.size(); ++e) {
      const bool held = e % 5 == 4;
      if ((split == Split::train && held) || (split == Split::held_out && !held)) continue;
      for (size_t t = 0; t < d.logs[l].episodes[e].size(); ++t) out.push_back({int(l), int(e), int(t)});
    }
  return out;
}

ConstraintBatch make_batch(const ConstraintDataset& d, const SampleRef* refs, int n, int graph) {
  const ConstraintShapes& s = d.shapes;
  ConstraintBatch b;
  b.size = n;
  b.graph = graph;
  for (int k = 0; k < n; ++k) {
    const auto& ep = d.logs[size_t(refs[k].log)].episodes[size_t(refs[k].episode)];
    for (int j = 0; j < s.steps; ++j) {
      const engine::LogStep& st = ep[size_t(std::max(0, refs[k].step - (s.steps - 1 - j)))];
      b.nodes.insert(b.nodes.end(), st.nodes.begin(), st.nodes.end());
      b.fx.insert(b.fx.end(), st.fx.begin(), st.fx.end());
    }
    const engine::LogStep& last = ep[size_t(refs[k].step)];
    b.mc.insert(b.mc.end(), last.mc.begin(), last.mc.end());
    b.hc.push_back(last.hc);
    // Texts past max_tokens (a layout longer than those trained on) are cut.
    for (int j = 0; j < s.max_tokens; ++j) b.tokens.push_back(j < int(last.tokens.size()) ? last.tokens[size_t(j)] : 0);
  }
  return b;
}

namespace {

struct Tally {
  long samples = 0, tp = 0, fp = 0, fn = 0, tokens = 0, tokens_right = 0, exact = 0;
  double hc_abs = 0;
  // In double: a fitted threshold near 1 may lie between two floats.
  void cells(const std::vector<uint8_t>& truth, const std::vector<float>& p, double threshold) {
    for (size_t i = 0; i < truth.size(); ++i) {
      const bool yes = double(p[i]) >= threshold;
      tp += yes && truth[i], fp += yes && !truth[i], fn += !yes && truth[i];
    }
  }
  ConstraintScores scores() const {
    ConstraintScores s;
    s.samples = samples;
    s.precision = tp + fp > 0 ? double(tp) / double(tp + fp) : 0;
    s.recall = tp + fn > 0 ? double(tp) / double(tp + fn) : 0;
    s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
    s.hc_mae = samples ? hc_abs / double(samples) : 0;
    s.token_accuracy = tokens ? double(tokens_right) / double(tokens) : 0;
    s.exact_match = samples ? double(exact) / double(samples) : 0;
    return s;
  }
};

// Predictions batch by batch, each batch within one folder (one graph).
template <class F>
void for_each_prediction(ConstraintModel& m, const ConstraintDataset& d, const std::vector<int>& graphs,
                         const std::vector<SampleRef>& refs, int batch, F&& f) {
  for (size_t i = 0; i < refs.size();) {
    size_t j = i;
    while (j < refs.size() && j - i < size_t(batch) && refs[j].log == refs[i].log) ++j;
    const ConstraintBatch b = make_batch(d, refs.data() + i, int(j - i), graphs[size_t(refs[i].log)]);
    f(b, m.predict(b));
    i = j;
  }
}

}  // namespace

double best_f1_threshold(const std::vector<float>& p, const std::vector<uint8_t>& truth) {
  // Cells per logit bin, positive and negative; the threshold at bin k's
  // lower edge marks the cells of bins k and above.
  constexpr double kLo = -16, kPerUnit = 40;
  constexpr int kBins = int(32 * kPerUnit);
  std::vector<long> pos(kBins, 0), neg(kBins, 0);
  for (size_t i = 0; i < truth.size(); ++i) {
    const double q = std::clamp(double(p[i]), 1e-12, 1 - 1e-12), logit = std::log(q / (1 - q));
    const int k = std::clamp(int(std::floor((logit - kLo) * kPerUnit)), 0, kBins - 1);
    (truth[i] ? pos : neg)[size_t(k)]++;
  }
  long all_pos = 0;
  for (long v : pos) all_pos += v;
  if (all_pos == 0) return 0.5;
  double best_f1 = -1, best_logit = 0;
  long tp = 0, fp = 0;
  for (int k = kBins - 1; k >= 1; --k) {
    tp += pos[size_t(k)], fp += neg[size_t(k)];
    const double f1 = 2.0 * double(tp) / double(2 * tp + fp + (all_pos - tp));
    if (f1 > best_f1) best_f1 = f1, best_logit = kLo + k / kPerUnit;
  }
  return 1 / (1 + std::exp(-best_logit));
}

double fit_mc_threshold(ConstraintModel& m, const ConstraintDataset& d, const std::vector<int>& graphs,
                        const std::vector<SampleRef>& refs, int batch) {
  std::vector<float> p;
  std::vector<uint8_t> truth;
  for_each_prediction(m, d, graphs, refs, batch, [&](const ConstraintBatch& b, const ConstraintPrediction& q) {
    p.insert(p.end(), q.mc.begin(), q.mc.end());
    truth.insert(truth.end(), b.mc.begin(), b.mc.end());
  });
  return best_f1_threshold(p, truth);
}

ConstraintScores score_model(ConstraintModel& m, const ConstraintDataset& d, const std::vector<int>& graphs,
                             const std::vector<SampleRef>& refs, int batch, double mc_threshold) {
  Tally t;
  const int T = d.shapes.max_tokens;
  for_each_prediction(m, d, graphs, refs, batch, [&](const ConstraintBatch& b, const ConstraintPrediction& p) {
    t.cells(b.mc, p.mc, mc_threshold);
    for (int k = 0; k < b.size; ++k) {
      ++t.samples;
      t.hc_abs += std::abs(double(p.hc[size_t(k)]) - b.hc[size_t(k)]);
      bool same = true;
      for (int q = 0; q < T; ++q) {
        const int32_t want = b.tokens[size_t(k) * T + q], got = p.tokens[size_t(k) * T + q];
        same = same && want == got;
        if (want == 0) continue;
        ++t.tokens;
        t.tokens_right += want == got;
      }
      t.exact += same;
    }
  });
  return t.scores();
}

ConstraintScores score_marked_cells(const ConstraintDataset& d, const std::vector<SampleRef>& refs) {
  Tally t;
  const ConstraintShapes& s = d.shapes;
  const size_t cells = size_t(s.grid) * s.grid;
  std::vector<float> p;
  for (const SampleRef& r : refs) {
    const ConstraintLogs& logs = d.logs[size_t(r.log)];
    const engine::LogStep& st = logs.episodes[size_t(r.episode)][size_t(r.step)];
    p.assign(st.mc.size(), 0.0f);
    for (int a = 0; a < s.agents; ++a)
      for (int ch : {engine::kChSolid, engine::kChAgvMoving, engine::kChAgvStopped, engine::kChResponder, engine::kChCargo,
                     engine::kChFire})
        for (size_t c = 0; c < cells; ++c)
          if (st.fx[(size_t(a) * s.channels + size_t(ch)) * cells + c] >= (ch == engine::kChFire ? 1.0f : 0.5f))
            p[size_t(a) * cells + c] = 1.0f;
    t.cells(st.mc, p, 0.5);
    ++t.samples;
    t.hc_abs += std::abs(logs.manifest.threshold - st.hc);
    for (uint16_t tok : st.tokens) t.tokens += tok != 0;
  }
  return t.scores();
}

}  // namespace wire::learning
