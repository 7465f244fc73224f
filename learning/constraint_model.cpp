#include "learning/constraint_model.hpp"

#include <torch/torch.h>

#include <cblas.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "learning/torch_ops.hpp"

namespace wire::learning {
namespace {

namespace nn = torch::nn;
constexpr int64_t kPad = 0, kBos = 1, kEos = 2;

// D^-1/2 (A + I) D^-1/2 of an undirected graph, dense (G' has a few hundred nodes).
torch::Tensor normalised_adjacency(int n, const std::vector<std::pair<int, int>>& edges) {
  auto a = torch::eye(n);
  for (const auto& [i, j] : edges) {
    if (i < 0 || j < 0 || i >= n || j >= n) throw std::invalid_argument("gcn: an edge names a node out of range");
    if (i == j) continue;
    a[i][j] = 1.0f;
    a[j][i] = 1.0f;
  }
  const auto d = a.sum(1).pow(-0.5);
  return d.unsqueeze(1) * a * d.unsqueeze(0);
}

torch::Tensor view(const float* p, std::vector<int64_t> sizes) {
  return torch::from_blob(const_cast<float*>(p), sizes, torch::kFloat32);
}

// Eigen on the weights' own memory, for the recurrences at inference: per
// LSTM step LibTorch dispatches some forty small ops (about 0.1 ms a decoded
// word here). The arithmetic is LibTorch's LSTMCell: gates in its order
// (input, forget, cell, output).
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
Eigen::Map<const RowMatrix> matrix(const torch::Tensor& t) {
  return {t.data_ptr<float>(), t.size(0), t.dim() > 1 ? t.size(1) : 1};
}
Eigen::VectorXf biases(const nn::LSTMCell& cell) { return (matrix(cell->bias_ih) + matrix(cell->bias_hh)).col(0); }

// y = a x + beta y, with `a` a row-major block of a weight (its rows
// outerStride() apart) and x, y column-major: BLAS's sgemm, the library
// LibTorch calls (Eigen's own kernels are built for baseline x86-64 here,
// 2-3x slower than OpenBLAS's for these matrix-vector products).
template <class Block>
void product(const Block& a, const Eigen::MatrixXf& x, Eigen::MatrixXf& y, float beta = 0) {
  const int m = int(a.rows()), k = int(a.cols()), n = int(x.cols());
  if (beta == 0) y.resize(m, n);
  cblas_sgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, n, k, 1.0f, a.data(), int(a.outerStride()), x.data(), k, beta,
              y.data(), m);
}

void lstm_update(const Eigen::MatrixXf& gates, Eigen::MatrixXf& h, Eigen::MatrixXf& c) {
  const Eigen::Index H = h.rows();
  const auto sigmoid = [](const auto& x) { return (1.0f + (-x).exp()).inverse(); };
  const auto rows = [&](int k) { return gates.middleRows(k * H, H).array(); };
  c.array() = sigmoid(rows(1)) * c.array() + sigmoid(rows(0)) * rows(2).tanh();
  h.array() = sigmoid(rows(3)) * c.array().tanh();
}

// An LSTM cell's weights as Eigen sees them (no copies but the summed bias).
struct CellWeights {
  Eigen::Map<const RowMatrix> ih, hh;
  Eigen::VectorXf bias;
  // One step on column states: gates = ih x + hh h + bias, then the update.
  // An `x` of fewer rows than ih takes reads zeros for the rest; `per_column`
  // (one column per state) stands in place of `bias` where given.
  void step(const Eigen::MatrixXf& x, Eigen::MatrixXf& h, Eigen::MatrixXf& c, Eigen::MatrixXf& g,
            const Eigen::MatrixXf* per_column = nullptr) const {
    product(ih.leftCols(x.rows()), x, g);
    product(hh, h, g, 1);
    if (per_column) g += *per_column;
    else g.colwise() += bias;
    lstm_update(g, h, c);
  }
  // A step reading zeros (S2VT's layer 1 while decoding).
  void step_without_input(Eigen::MatrixXf& h, Eigen::MatrixXf& c, Eigen::MatrixXf& g) const {
    product(hh, h, g);
    g.colwise() += bias;
    lstm_update(g, h, c);
  }
};
CellWeights weights(const nn::LSTMCell& cell) { return {matrix(cell->weight_ih), matrix(cell->weight_hh), biases(cell)}; }

struct Net : nn::Module {
  Net(const ConstraintShapes& s, const ConstraintConfig& c) : s(s), c(c) {
    int in = s.node_features;
    if (c.gcn) {
      for (int l = 0; l < c.gcn_layers; ++l) {
        gcn.push_back(register_module("gcn" + std::to_string(l), nn::Linear(nn::LinearOptions(in, c.gcn_hidden).bias(false))));
        in = c.gcn_hidden;
      }
    } else {
      node_fc = register_module("node_fc", nn::Linear(in, c.gcn_hidden));
    }
    lstm1 = register_module("s2vt1", nn::LSTMCell(c.gcn_hidden, c.lstm_hidden));
    lstm2 = register_module("s2vt2", nn::LSTMCell(c.lstm_hidden + c.embed, c.lstm_hidden));
    embed = register_module("embed", nn::Embedding(nn::EmbeddingOptions(s.vocab, c.embed).padding_idx(kPad)));
    word = register_module("word", nn::Linear(c.lstm_hidden, s.vocab));
    text_lstm = register_module("text", nn::LSTM(nn::LSTMOptions(c.embed, c.text_hidden).batch_first(true)));
    conv1 = register_module("conv1", nn::Conv2d(nn::Conv2dOptions(s.channels, 16, 3).padding(1)));
    conv2 = register_module("conv2", nn::Conv2d(nn::Conv2dOptions(16, 32, 3).stride(2).padding(1)));
    const int half = (s.grid + 1) / 2;
    grid_fc = register_module("grid_fc", nn::Linear(32 * half * half, c.cnn_hidden));
    mc_cell = register_module("mc_cell", nn::LSTMCell(c.cnn_hidden + c.text_hidden + s.agents, c.cnn_hidden));
    mc_out = register_module("mc_out", nn::Linear(c.cnn_hidden, s.grid * s.grid));
    hc_out = register_module("hc_out", nn::Linear(c.lstm_hidden, 1));
  }

  // [B, K, V, F] -> graph features [B, K, H]: propagation over A^ [V, V]
  // (sparse: G' has about 3 entries a row, and dense A^ made the GCN most of
  // a step's work), then the mean over nodes.
  torch::Tensor graph_features(const torch::Tensor& nodes, const torch::Tensor& ahat) {
    const int64_t B = nodes.size(0), K = nodes.size(1), V = nodes.size(2);
    auto x = nodes.reshape({B * K, V, s.node_features});
    if (c.gcn) {
      for (auto& layer : gcn) {
        // Every snapshot's nodes side by side: [V, B K H], one sparse product.
        const auto h = layer(x).transpose(0, 1).reshape({V, B * K * c.gcn_hidden});
        x = torch::relu(torch::mm(ahat, h).reshape({V, B * K, c.gcn_hidden}).transpose(0, 1));
      }
    } else {
      x = torch::relu(node_fc(x));
    }
    return x.mean(1).reshape({B, K, c.gcn_hidden});
  }

  struct S2vtState {
    torch::Tensor h1, c1, h2, c2;
  };
  // The encoding half: layer 1 reads the frames, layer 2 sees no word yet.
  S2vtState encode(const torch::Tensor& frames) {
    const int64_t B = frames.size(0);
    S2vtState st{torch::zeros({B, c.lstm_hidden}), torch::zeros({B, c.lstm_hidden}), torch::zeros({B, c.lstm_hidden}),
                 torch::zeros({B, c.lstm_hidden})};
    const auto no_word = torch::zeros({B, c.embed});
    for (int64_t t = 0; t < frames.size(1); ++t) {
      std::tie(st.h1, st.c1) = lstm1(frames.select(1, t), std::make_tuple(st.h1, st.c1));
      std::tie(st.h2, st.c2) = lstm2(torch::cat({st.h1, no_word}, 1), std::make_tuple(st.h2, st.c2));
    }
    return st;
  }
  // One decoding step (teacher forcing): layer 1 reads `pad` ([B, gcn_hidden]
  // of zeros), layer 2 the previous word.
  torch::Tensor decode_step(S2vtState& st, const torch::Tensor& prev, const torch::Tensor& pad) {
    std::tie(st.h1, st.c1) = lstm1(pad, std::make_tuple(st.h1, st.c1));
    std::tie(st.h2, st.c2) = lstm2(torch::cat({st.h1, embed(prev)}, 1), std::make_tuple(st.h2, st.c2));
    return word(st.h2);
  }

  // F_Ctext [B, TH] of token ids [B, T].
  torch::Tensor text_features(const torch::Tensor& tokens) {
    auto out = text_lstm->forward(embed(tokens));
    return std::get<0>(std::get<1>(out)).squeeze(0);
  }

  // Grid features [B, K, N, cnn_hidden] of F_X [B, K, N, C, n, n] (zeros with the CNN off).
  torch::Tensor grid_features(const torch::Tensor& fx) {
    const int64_t B = fx.size(0), K = fx.size(1), N = s.agents;
    if (!c.cnn) return torch::zeros({B, K, N, c.cnn_hidden});
    auto g = fx.reshape({B * K * N, s.channels, s.grid, s.grid});
    return torch::relu(grid_fc(torch::relu(conv2(torch::relu(conv1(g)))).flatten(1))).reshape({B, K, N, c.cnn_hidden});
  }

  // M_c logits [B, N, n, n] from F_X [B, K, N, C, n, n] and F_Ctext.
  torch::Tensor mc_logits(const torch::Tensor& fx, const torch::Tensor& text) {
    const int64_t B = fx.size(0), K = fx.size(1), N = s.agents;
    const torch::Tensor feat = grid_features(fx);
    const auto ids = torch::eye(N).unsqueeze(0).expand({B, N, N});
    const auto t = text.unsqueeze(1).expand({B, N, c.text_hidden});
    auto h = torch::zeros({B * N, c.cnn_hidden}), cs = torch::zeros({B * N, c.cnn_hidden});
    for (int64_t k = 0; k < K; ++k) {
      const auto in = torch::cat({feat.select(1, k), t, ids}, 2).reshape({B * N, -1});
      std::tie(h, cs) = mc_cell(in, std::make_tuple(h, cs));
    }
    return mc_out(h).reshape({B, N, s.grid, s.grid});
  }

  ConstraintShapes s;
  ConstraintConfig c;
  std::vector<nn::Linear> gcn;
  nn::Linear node_fc{nullptr}, word{nullptr}, grid_fc{nullptr}, mc_out{nullptr}, hc_out{nullptr};
  nn::LSTMCell lstm1{nullptr}, lstm2{nullptr}, mc_cell{nullptr};
  nn::Embedding embed{nullptr};
  nn::LSTM text_lstm{nullptr};
  nn::Conv2d conv1{nullptr}, conv2{nullptr};
};

// S2VT's decoding half, greedily, from the encoder's state (each H x B):
// layer 1 reads zeros, layer 2 the previous word. B x T tokens, padding
// after each text's last agent's <eos>. Training feeds F_Ctext with these
// words too, as inference does: with the logged text there (teacher
// forcing), M_c learnt to trust words it never gets when decoding.
std::vector<int32_t> greedy_decode(Net& net, const ConstraintShapes& s, Eigen::MatrixXf h1, Eigen::MatrixXf c1,
                                   Eigen::MatrixXf h2, Eigen::MatrixXf c2) {
  const int64_t B = h1.cols(), T = s.max_tokens, N = s.agents;
  const Eigen::Index H = h1.rows();
  const CellWeights layer1 = weights(net.lstm1), layer2 = weights(net.lstm2);
  const auto emb = matrix(net.embed->weight), word = matrix(net.word->weight);
  const Eigen::VectorXf bw = matrix(net.word->bias).col(0);
  const Eigen::Index E = emb.cols();
  Eigen::MatrixXf g, x2(H + E, B), logits;
  std::vector<int32_t> tokens(size_t(B * T), 0), prev(static_cast<size_t>(B), static_cast<int32_t>(kBos));
  std::vector<int> eos_seen(size_t(B), 0);
  for (int64_t j = 0; j < T; ++j) {
    layer1.step_without_input(h1, c1, g);
    x2.topRows(H) = h1;
    for (int64_t i = 0; i < B; ++i) x2.col(i).tail(E) = emb.row(prev[size_t(i)]).transpose();
    layer2.step(x2, h2, c2, g);
    product(word, h2, logits);
    logits.colwise() += bw;
    bool all_ended = true;
    for (int64_t i = 0; i < B; ++i) {
      Eigen::Index next = kPad;  // past the last agent's <eos>, padding
      if (eos_seen[size_t(i)] < N) logits.col(i).maxCoeff(&next);
      tokens[size_t(i * T + j)] = prev[size_t(i)] = int32_t(next);
      eos_seen[size_t(i)] += next == kEos;
      all_ended = all_ended && eos_seen[size_t(i)] >= N;
    }
    if (all_ended) break;  // the rest is padding
  }
  return tokens;
}

// Eigen's H x B copy of a [B, H] state.
Eigen::MatrixXf columns(const torch::Tensor& t) { return matrix(t.contiguous()).transpose(); }

}  // namespace

struct ConstraintModel::Impl {
  Impl(const ConstraintShapes& s, const ConstraintConfig& c, uint64_t seed) : s(s), c(c) {
    if (s.agents < 1 || s.grid < 1 || s.channels < 1 || s.node_features < 1 || s.vocab <= kEos ||
        s.steps < 1 || s.max_tokens < 1)
      throw std::invalid_argument("ConstraintModel: every shape must be positive (and the vocabulary hold <eos>)");
    torch::manual_seed(seed);
    net = std::make_shared<Net>(s, c);
    opt = std::make_unique<torch::optim::Adam>(net->parameters(), torch::optim::AdamOptions(c.lr));
  }

  struct Views {
    torch::Tensor nodes, fx, tokens, mc, hc;
  };
  Views views(const ConstraintBatch& b) const {
    if (b.graph < 0 || b.graph >= int(graphs.size())) throw std::invalid_argument("ConstraintBatch: no graph " + std::to_string(b.graph));
    const int64_t B = b.size, K = s.steps, N = s.agents, n = s.grid, V = graphs[size_t(b.graph)].size(0);
    auto check = [&](size_t got, int64_t want, const char* what) {
      if (got != size_t(want))
        throw std::invalid_argument(std::string("ConstraintBatch: ") + what + " has " + std::to_string(got) +
                                    " values, expected " + std::to_string(want));
    };
    check(b.nodes.size(), B * K * V * s.node_features, "nodes");
    check(b.fx.size(), B * K * N * s.channels * n * n, "fx");
    check(b.tokens.size(), B * s.max_tokens, "tokens");
    check(b.mc.size(), B * N * n * n, "mc");
    check(b.hc.size(), B, "hc");
    Views v;
    v.nodes = view(b.nodes.data(), {B, K, V, s.node_features});
    v.fx = view(b.fx.data(), {B, K, N, s.channels, n, n});
    v.tokens = torch::from_blob(const_cast<int32_t*>(b.tokens.data()), {B, s.max_tokens}, torch::kInt32).to(torch::kInt64);
    v.mc = torch::from_blob(const_cast<uint8_t*>(b.mc.data()), {B, N, n, n}, torch::kUInt8).to(torch::kFloat32);
    v.hc = view(b.hc.data(), {B});
    return v;
  }

  // The losses with teacher forcing.
  std::pair<torch::Tensor, ConstraintLosses> forward(const ConstraintBatch& b) {
    const Views v = views(b);
    const int64_t B = b.size;
    auto st = net->encode(net->graph_features(v.nodes, graphs[size_t(b.graph)]));
    const auto hc = net->hc_out(st.h2).squeeze(1);
    torch::Tensor text_ce = torch::zeros({}), text = torch::zeros({B, c.text_hidden});
    if (c.text) {
      // F_Ctext from the encoder's own words (greedy, no gradient through them).
      const torch::Tensor h1 = st.h1.detach(), c1 = st.c1.detach(), h2 = st.h2.detach(), c2 = st.c2.detach();
      auto words = greedy_decode(*net, s, columns(h1), columns(c1), columns(h2), columns(c2));
      text = net->text_features(torch::from_blob(words.data(), {B, s.max_tokens}, torch::kInt32).to(torch::kInt64));
      // The text's loss by teacher forcing.
      std::vector<torch::Tensor> logits;
      auto prev = torch::full({B}, kBos, torch::kInt64);
      const auto pad = torch::zeros({B, c.gcn_hidden});
      for (int64_t j = 0; j < s.max_tokens; ++j) {
        logits.push_back(net->decode_step(st, prev, pad));
        prev = v.tokens.select(1, j);
      }
      text_ce = torch::nn::functional::cross_entropy(
          torch::stack(logits, 1).reshape({B * s.max_tokens, s.vocab}), v.tokens.reshape({B * s.max_tokens}),
          torch::nn::functional::CrossEntropyFuncOptions().ignore_index(kPad));
    }
    // M_c is sparse (a few cells in a thousand): positives weighted by the
    // batch's negatives per positive (at most 1000), or the model learns "none".
    const double pos = v.mc.sum().item<double>(), all = double(v.mc.numel());
    const auto weight = torch::full({1}, pos > 0 ? std::min(1000.0, (all - pos) / pos) : 1.0);
    const auto mc = torch::binary_cross_entropy_with_logits(net->mc_logits(v.fx, text), v.mc, {}, weight);
    const auto mse = torch::mse_loss(hc, v.hc);
    ConstraintLosses l;
    l.mc_bce = mc.item<double>(), l.hc_mse = mse.item<double>(), l.text_ce = text_ce.item<double>();
    return {mc + mse + text_ce, l};
  }

  ConstraintShapes s;
  ConstraintConfig c;
  std::shared_ptr<Net> net;
  std::unique_ptr<torch::optim::Adam> opt;
  std::vector<torch::Tensor> graphs;  // A^ per graph, sparse
};

ConstraintModel::ConstraintModel(const ConstraintShapes& s, const ConstraintConfig& c, uint64_t seed)
    : impl_(std::make_unique<Impl>(s, c, seed)) {}
ConstraintModel::~ConstraintModel() = default;

int ConstraintModel::add_graph(int nodes, const std::vector<std::pair<int, int>>& edges) {
  if (nodes < 1) throw std::invalid_argument("ConstraintModel::add_graph: a graph needs a node");
  impl_->graphs.push_back(normalised_adjacency(nodes, edges).to_sparse());
  return int(impl_->graphs.size()) - 1;
}

ConstraintLosses ConstraintModel::train_step(const ConstraintBatch& b) {
  Impl& m = *impl_;
  auto [loss, l] = m.forward(b);
  m.opt->zero_grad();
  loss.backward();
  nn::utils::clip_grad_norm_(m.net->parameters(), m.c.grad_clip);
  m.opt->step();
  return l;
}

ConstraintLosses ConstraintModel::losses(const ConstraintBatch& b) {
  torch::NoGradGuard no_grad;
  return impl_->forward(b).second;
}

// Inference: the batched parts (GCN, CNN) in LibTorch, the recurrences in
// Eigen on the same weights (LibTorch dispatches some forty small ops per
// LSTM step: 0.1 ms a decoded word here). The arithmetic is the training
// forward's: LSTMCell gates in LibTorch's order, layer 1 reading zeros while
// decoding, the text LSTM over all T positions, padding included.
ConstraintPrediction ConstraintModel::predict(const ConstraintBatch& b) {
  Impl& m = *impl_;
  Net& net = *m.net;
  c10::InferenceMode inference;
  const auto v = m.views(b);
  const int64_t B = b.size, T = m.s.max_tokens, K = m.s.steps, N = m.s.agents;
  const Eigen::Index H = m.c.lstm_hidden, GH = m.c.gcn_hidden, TH = m.c.text_hidden, C = m.c.cnn_hidden;
  const torch::Tensor frames = net.graph_features(v.nodes, m.graphs[size_t(b.graph)]).contiguous();
  const Eigen::Map<const RowMatrix> frame(frames.data_ptr<float>(), B * K, GH);  // row b K + t
  const CellWeights layer1 = weights(net.lstm1), layer2 = weights(net.lstm2);
  // S2VT's encoding half: layer 1 reads the frames, layer 2 no word yet.
  Eigen::MatrixXf h1 = Eigen::MatrixXf::Zero(H, B), c1 = h1, h2 = h1, c2 = h1, g, x(GH, B);
  for (int64_t t = 0; t < K; ++t) {
    for (int64_t i = 0; i < B; ++i) x.col(i) = frame.row(i * K + t).transpose();
    layer1.step(x, h1, c1, g);
    layer2.step(h1, h2, c2, g);
  }
  ConstraintPrediction p;
  const Eigen::VectorXf hc = (matrix(net.hc_out->weight) * h2).transpose();
  p.hc.resize(size_t(B));
  for (int64_t i = 0; i < B; ++i) p.hc[size_t(i)] = hc(i) + net.hc_out->bias.item<float>();
  p.tokens.assign(size_t(B * T), 0);
  Eigen::MatrixXf text = Eigen::MatrixXf::Zero(TH, B);  // F_Ctext
  if (m.c.text) {
    p.tokens = greedy_decode(net, m.s, h1, c1, h2, c2);
    const auto emb = matrix(net.embed->weight);
    const Eigen::Index E = emb.cols();
    // F_Ctext: the text LSTM over all T positions, as text_features reads them.
    const auto params = net.text_lstm->named_parameters();
    const CellWeights cell{matrix(params["weight_ih_l0"]), matrix(params["weight_hh_l0"]),
                           (matrix(params["bias_ih_l0"]) + matrix(params["bias_hh_l0"])).col(0)};
    Eigen::MatrixXf tc = text, xt(E, B);
    for (int64_t j = 0; j < T; ++j) {
      for (int64_t i = 0; i < B; ++i) xt.col(i) = emb.row(p.tokens[size_t(i * T + j)]).transpose();
      cell.step(xt, text, tc, g);
    }
  }
  // M_c: an LSTM cell over the K steps' grid features, with F_Ctext and the
  // agent's id (columns b N + agent), then the n x n logits.
  const torch::Tensor feats = net.grid_features(v.fx).contiguous();
  const Eigen::Map<const RowMatrix> feat(feats.data_ptr<float>(), B * K * N, C);  // row (b K + t) N + agent
  const CellWeights cell = weights(net.mc_cell);
  // The text's and the id's part of the gates is the same at every step:
  // with the bias, one column per agent of each sample.
  Eigen::MatrixXf fixed;
  product(cell.ih.middleCols(C, TH), text, fixed);  // [4C, B]
  Eigen::MatrixXf per(4 * C, B * N), h = Eigen::MatrixXf::Zero(C, B * N), cs = h, xf(C, B * N);
  for (int64_t i = 0; i < B; ++i)
    for (int64_t a = 0; a < N; ++a) per.col(i * N + a) = fixed.col(i) + cell.ih.col(C + TH + a) + cell.bias;
  for (int64_t t = 0; t < K; ++t) {
    for (int64_t i = 0; i < B; ++i)
      for (int64_t a = 0; a < N; ++a) xf.col(i * N + a) = feat.row((i * K + t) * N + a).transpose();
    cell.step(xf, h, cs, g, &per);
  }
  Eigen::MatrixXf mc;
  product(matrix(net.mc_out->weight), h, mc);  // [n n, B N]: column-major is p.mc's order
  mc.colwise() += matrix(net.mc_out->bias).col(0);
  mc = (1.0f + (-mc.array()).exp()).inverse().matrix();
  p.mc.assign(mc.data(), mc.data() + mc.size());
  return p;
}

const ConstraintShapes& ConstraintModel::shapes() const { return impl_->s; }
const ConstraintConfig& ConstraintModel::config() const { return impl_->c; }

int64_t ConstraintModel::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

namespace {
constexpr uint64_t kConstraintMagic = 0x57495243534D3031ull;  // "WIRCSM01"
}

std::string ConstraintModel::save() const {
  Writer w;
  w.u64(kConstraintMagic);
  for (const auto& p : impl_->net->parameters()) w.tensor(p);
  save_adam(w, *impl_->opt, *impl_->net);
  return std::move(w.out);
}

void ConstraintModel::load(const std::string& bytes) {
  Reader r{bytes};
  if (r.u64() != kConstraintMagic) throw std::runtime_error("not a wire constraint model");
  for (const auto& p : impl_->net->named_parameters()) r.tensor(p.value(), p.key());
  load_adam(r, *impl_->opt, *impl_->net, "constraint model");
  if (r.at != bytes.size()) throw std::runtime_error("constraint model: bytes after its end");
}

std::vector<float> gcn_propagate(int n, const std::vector<std::pair<int, int>>& edges, const std::vector<float>& h, int f,
                                 const std::vector<float>& w, int o) {
  if (h.size() != size_t(n) * f || w.size() != size_t(f) * o) throw std::invalid_argument("gcn_propagate: sizes");
  const auto out = torch::matmul(normalised_adjacency(n, edges), torch::matmul(view(h.data(), {n, f}), view(w.data(), {f, o})))
                       .contiguous();
  return {out.data_ptr<float>(), out.data_ptr<float>() + out.numel()};
}

}  // namespace wire::learning
