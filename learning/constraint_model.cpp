#include "learning/constraint_model.hpp"

#include <torch/torch.h>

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

  // [B, K, V, F] -> graph features [B, K, H]: propagation over A^ [V, V],
  // then the mean over nodes.
  torch::Tensor graph_features(const torch::Tensor& nodes, const torch::Tensor& ahat) {
    const int64_t B = nodes.size(0), K = nodes.size(1);
    auto x = nodes.reshape({B * K, nodes.size(2), s.node_features});
    if (c.gcn) {
      for (auto& layer : gcn) x = torch::relu(torch::matmul(ahat, layer(x)));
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
  // One decoding step: layer 1 reads padding, layer 2 the previous word.
  // One word; `pad` [B, gcn_hidden] of zeros is what layer 1 reads while decoding.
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

  // M_c logits [B, N, n, n] from F_X [B, K, N, C, n, n] and F_Ctext.
  torch::Tensor mc_logits(const torch::Tensor& fx, const torch::Tensor& text) {
    const int64_t B = fx.size(0), K = fx.size(1), N = s.agents;
    torch::Tensor feat;
    if (c.cnn) {
      auto g = fx.reshape({B * K * N, s.channels, s.grid, s.grid});
      feat = torch::relu(grid_fc(torch::relu(conv2(torch::relu(conv1(g)))).flatten(1))).reshape({B, K, N, c.cnn_hidden});
    } else {
      feat = torch::zeros({B, K, N, c.cnn_hidden});
    }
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
      text = net->text_features(v.tokens);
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
  std::vector<torch::Tensor> graphs;  // A^ per graph
};

ConstraintModel::ConstraintModel(const ConstraintShapes& s, const ConstraintConfig& c, uint64_t seed)
    : impl_(std::make_unique<Impl>(s, c, seed)) {}
ConstraintModel::~ConstraintModel() = default;

int ConstraintModel::add_graph(int nodes, const std::vector<std::pair<int, int>>& edges) {
  if (nodes < 1) throw std::invalid_argument("ConstraintModel::add_graph: a graph needs a node");
  impl_->graphs.push_back(normalised_adjacency(nodes, edges));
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

ConstraintPrediction ConstraintModel::predict(const ConstraintBatch& b) {
  Impl& m = *impl_;
  c10::InferenceMode inference;  // lighter than NoGradGuard: no version counters or views tracked
  const auto v = m.views(b);
  const int64_t B = b.size, T = m.s.max_tokens;
  auto st = m.net->encode(m.net->graph_features(v.nodes, m.graphs[size_t(b.graph)]));
  ConstraintPrediction p;
  const auto hc = m.net->hc_out(st.h2).squeeze(1).contiguous();
  p.hc.assign(hc.data_ptr<float>(), hc.data_ptr<float>() + B);
  auto tokens = torch::zeros({B, T}, torch::kInt64);
  torch::Tensor text = torch::zeros({B, m.c.text_hidden});
  if (m.c.text) {
    auto prev = torch::full({B}, kBos, torch::kInt64);
    auto eos_seen = torch::zeros({B}, torch::kInt64);
    const auto pad = torch::zeros({B, m.c.gcn_hidden});
    for (int64_t j = 0; j < T; ++j) {
      auto next = m.net->decode_step(st, prev, pad).argmax(1);
      // Past the last agent's <eos>, padding.
      next = torch::where(eos_seen >= m.s.agents, torch::full_like(next, kPad), next);
      tokens.select(1, j).copy_(next);
      eos_seen += (next == kEos).to(torch::kInt64);
      prev = next;
      // Every text ended: the rest is padding (tokens are zeros already).
      if ((eos_seen >= m.s.agents).all().item<bool>()) break;
    }
    text = m.net->text_features(tokens);
  }
  const auto t32 = tokens.to(torch::kInt32).contiguous();
  p.tokens.assign(t32.data_ptr<int32_t>(), t32.data_ptr<int32_t>() + B * T);
  const auto mc = torch::sigmoid(m.net->mc_logits(v.fx, text)).contiguous();
  p.mc.assign(mc.data_ptr<float>(), mc.data_ptr<float>() + mc.numel());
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
