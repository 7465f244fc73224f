// The paper's constraint extraction (Alg. 2, eqs. 3.9-3.10), LibTorch behind
// this header: a GCN over each G' snapshot of the last K decision steps; the
// sequence of graph features into an S2VT encoder-decoder LSTM (Venugopalan
// et al. 2015: one stack reads the frames, then emits the words) that
// generates the constraint text C_text; an LSTM embedding F_Ctext of the
// text; a CNN over each agent's grids F_X joined with F_Ctext through an LSTM
// cell over the K steps, giving M_c (per agent n x n, sigmoid; the BCE of eq.
// 3.9); and a head on the encoder's state for h_c (the MSE of eq. 3.10).
// The text path, the GCN and the CNN can each be switched off (ablations).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace wire::learning {

// What every sample shares; G' differs from layout to layout (add_graph).
struct ConstraintShapes {
  int agents = 0, grid = 0, channels = 0, node_features = 0;
  int vocab = 0;        // token ids 0..vocab-1; 0 is <pad>, 1 <bos>, 2 <eos> (docs/incident-log-format.md)
  int steps = 4;        // K: decision steps a sample looks back over, oldest first
  int max_tokens = 48;  // T: the longest constraint text of a step (every agent's)
};

struct ConstraintConfig {
  int gcn_layers = 2, gcn_hidden = 64;
  int lstm_hidden = 128;  // S2VT's two layers
  int embed = 32;         // word embedding
  int text_hidden = 64;   // F_Ctext
  int cnn_hidden = 64;    // per agent, and the M_c cell
  double lr = 1e-3;
  double grad_clip = 1.0;  // global norm
  bool gcn = true;         // off: each node's features through a layer, no propagation
  bool text = true;        // off: F_Ctext is zero (no text is generated either)
  bool cnn = true;         // off: M_c from the text and the agent's id alone
};

// B samples of K consecutive steps on one graph; the targets are the last step's.
struct ConstraintBatch {
  int size = 0;
  int graph = 0;                // add_graph's id
  std::vector<float> nodes;     // B x K x the graph's nodes x node_features
  std::vector<float> fx;        // B x K x agents x channels x n x n
  std::vector<int32_t> tokens;  // B x T: the text, <pad> (0) after its end
  std::vector<uint8_t> mc;      // B x agents x n x n
  std::vector<float> hc;        // B
};

struct ConstraintLosses {
  double mc_bce = 0, hc_mse = 0, text_ce = 0;  // text_ce over the text's tokens (0 with the text off)
  double total() const { return mc_bce + hc_mse + text_ce; }
};

struct ConstraintPrediction {
  std::vector<float> mc;        // B x agents x n x n: probabilities
  std::vector<float> hc;        // B
  std::vector<int32_t> tokens;  // B x T: greedy decoding, <pad> after the last agent's <eos>
};

class ConstraintModel {
 public:
  ConstraintModel(const ConstraintShapes& s, const ConstraintConfig& c, uint64_t seed);
  ~ConstraintModel();
  ConstraintModel(const ConstraintModel&) = delete;
  ConstraintModel& operator=(const ConstraintModel&) = delete;

  // A G' of `nodes` nodes (edges: pairs of node indices, both ways implied);
  // returns its id for batches. Graphs are data, not weights: not saved.
  int add_graph(int nodes, const std::vector<std::pair<int, int>>& edges);

  // One Adam step on the batch: the text's loss by teacher forcing; F_Ctext
  // (and so M_c) from the greedily decoded text, as in inference.
  ConstraintLosses train_step(const ConstraintBatch& b);
  // The same losses, no step.
  ConstraintLosses losses(const ConstraintBatch& b);
  // Greedy decoding of the text; M_c from the decoded text. The recurrences
  // run in Eigen on the weights (a test holds them to the training forward).
  ConstraintPrediction predict(const ConstraintBatch& b);

  const ConstraintShapes& shapes() const;
  const ConstraintConfig& config() const;
  int64_t parameter_count() const;
  // Weights and optimiser as bytes (torch_ops.hpp's format).
  std::string save() const;
  void load(const std::string& bytes);  // throws std::runtime_error on another shape

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One GCN propagation, D^-1/2 (A + I) D^-1/2 H W, over n nodes (h: n x f,
// w: f x o, row-major), without the nonlinearity: the rule the model's
// layers apply, exposed for tests.
std::vector<float> gcn_propagate(int n, const std::vector<std::pair<int, int>>& edges, const std::vector<float>& h, int f,
                                 const std::vector<float>& w, int o);

}  // namespace wire::learning
