// Incident logs as the constraint model's data: every step of every episode
// a sample (the K steps up to it, the first repeated before an episode's
// start), split by episode, batched per log folder (one G' each), and scored:
// M_c precision, recall and F1 at the model's threshold, h_c's mean absolute
// error, the text's token accuracy and exact matches; and the trivial
// predictor beside it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/env/incident_log.hpp"
#include "learning/constraint_model.hpp"

namespace wire::learning {

struct ConstraintLogs {
  std::string dir;
  engine::LogManifest manifest;
  std::vector<std::vector<engine::LogStep>> episodes;
};

struct ConstraintDataset {
  std::vector<ConstraintLogs> logs;
  ConstraintShapes shapes;  // shared by every folder; max_tokens the longest text
};

// Reads and checks the folders (engine::check_logs's rules). Throws
// engine::InputError naming the folder for version 1 logs (no G' edges) and
// for shapes that differ between folders (agents, grid, channels).
ConstraintDataset load_constraint_dataset(const std::vector<std::string>& dirs, int steps);

// Which episodes: all, training (4 of every 5) or held out (every 5th: 4, 9, ...).
enum class Split { all, train, held_out };
struct SampleRef {
  int log = 0, episode = 0, step = 0;
};
std::vector<SampleRef> samples(const ConstraintDataset& d, Split split);

// The samples refs[0..n) (all of one log folder) as a batch on `graph`.
ConstraintBatch make_batch(const ConstraintDataset& d, const SampleRef* refs, int n, int graph);

struct ConstraintScores {
  long samples = 0;
  double precision = 0, recall = 0, f1 = 0;  // M_c cells at the threshold
  double hc_mae = 0;
  double token_accuracy = 0;  // over the logged text's tokens, position by position
  double exact_match = 0;     // whole texts
};

// The model's predictions, batch by batch (graphs: the model's id per log
// folder); a cell is constrained where its probability is >= mc_threshold.
ConstraintScores score_model(ConstraintModel& m, const ConstraintDataset& d, const std::vector<int>& graphs,
                             const std::vector<SampleRef>& refs, int batch, double mc_threshold);

// The M_c threshold with the best F1 on `refs` (training samples: the loss
// weights the rare positives by up to 1000, so the model's probabilities
// are not calibrated and 0.5 marks far too many cells). Thresholds are
// tried at logits -16..16 in steps of 1/40 (probabilities near 1 matter);
// 0.5 when no cell is positive.
double best_f1_threshold(const std::vector<float>& p, const std::vector<uint8_t>& truth);
double fit_mc_threshold(ConstraintModel& m, const ConstraintDataset& d, const std::vector<int>& graphs,
                        const std::vector<SampleRef>& refs, int batch);
// The trivial predictor: every cell a grid channel marks as solid, an AGV,
// a responder, cargo or fire is constrained; h_c the threshold; no text.
ConstraintScores score_marked_cells(const ConstraintDataset& d, const std::vector<SampleRef>& refs);

}  // namespace wire::learning
