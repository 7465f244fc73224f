#include "learning/maddpg.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "learning/torch_ops.hpp"

namespace wire::learning {
namespace {

namespace nn = torch::nn;

// Actor: [grid CNN ->] MLP -> logits.
struct ActorImpl : nn::Module {
  ActorImpl(int channels, int grid, int vec_in, int hidden, int actions) : channels(channels), grid(grid) {
    int in = vec_in;
    if (grid > 0) {
      conv1 = register_module("conv1", nn::Conv2d(nn::Conv2dOptions(channels, 16, 3).padding(1)));
      conv2 = register_module("conv2", nn::Conv2d(nn::Conv2dOptions(16, 32, 3).stride(2).padding(1)));
      const int half = (grid + 1) / 2;
      grid_fc = register_module("grid_fc", nn::Linear(32 * half * half, hidden));
      in += hidden;
    }
    fc1 = register_module("fc1", nn::Linear(in, hidden));
    fc2 = register_module("fc2", nn::Linear(hidden, hidden));
    out = register_module("out", nn::Linear(hidden, actions));
  }
  // grid: [B, C, n, n] (undefined when the env has none); vec: [B, V].
  torch::Tensor forward(const torch::Tensor& g, const torch::Tensor& vec) {
    torch::Tensor x = vec;
    if (grid > 0) {
      auto h = torch::relu(conv2(torch::relu(conv1(g))));
      x = torch::cat({torch::relu(grid_fc(h.flatten(1))), vec}, 1);
    }
    return out(torch::relu(fc2(torch::relu(fc1(x)))));
  }
  int channels, grid;
  nn::Conv2d conv1{nullptr}, conv2{nullptr};
  nn::Linear grid_fc{nullptr}, fc1{nullptr}, fc2{nullptr}, out{nullptr};
};
TORCH_MODULE(Actor);

struct CriticImpl : nn::Module {
  CriticImpl(int in, int hidden) {
    fc1 = register_module("fc1", nn::Linear(in, hidden));
    fc2 = register_module("fc2", nn::Linear(hidden, hidden));
    out = register_module("out", nn::Linear(hidden, 1));
  }
  torch::Tensor forward(const torch::Tensor& x) { return out(torch::relu(fc2(torch::relu(fc1(x))))).squeeze(-1); }
  nn::Linear fc1{nullptr}, fc2{nullptr}, out{nullptr};
};
TORCH_MODULE(Critic);

// Safe-MADDPG's cost model g_ik(S): the sensitivities of one agent's cost of
// one kind to every entry of the joint action.
struct CostNetImpl : nn::Module {
  CostNetImpl(int in, int hidden, int out) {
    fc1 = register_module("fc1", nn::Linear(in, hidden));
    fc2 = register_module("fc2", nn::Linear(hidden, hidden));
    head = register_module("out", nn::Linear(hidden, out));
  }
  torch::Tensor forward(const torch::Tensor& x) { return head(torch::relu(fc2(torch::relu(fc1(x))))); }
  nn::Linear fc1{nullptr}, fc2{nullptr}, head{nullptr};
};
TORCH_MODULE(CostNet);

void hard_copy(nn::Module& from, nn::Module& to) {
  torch::NoGradGuard no_grad;
  auto src = from.parameters();
  auto dst = to.parameters();
  for (size_t k = 0; k < src.size(); ++k) dst[k].copy_(src[k]);
}

void soft_update(nn::Module& from, nn::Module& to, double tau) {
  torch::NoGradGuard no_grad;
  auto src = from.parameters();
  auto dst = to.parameters();
  for (size_t k = 0; k < src.size(); ++k) dst[k].mul_(1 - tau).add_(src[k], tau);
}

torch::Tensor view(const float* p, std::initializer_list<int64_t> sizes) {
  return torch::from_blob(const_cast<float*>(p), sizes, torch::kFloat32);
}
torch::Tensor view_mask(const uint8_t* p, std::initializer_list<int64_t> sizes) {
  return torch::from_blob(const_cast<uint8_t*>(p), sizes, torch::kUInt8).to(torch::kBool);
}

}  // namespace

struct Maddpg::Impl {
  MultiEnvShapes sh;
  TrainConfig cfg;
  int nets = 0;  // 1 when shared, else one per agent
  int64_t chosen_features = 0;  // F of the critics' chosen-move input (0: none)
  int64_t N, A, V, S, C, G;
  std::vector<Actor> actor, target_actor;
  std::vector<Critic> critic, target_critic;
  std::vector<std::unique_ptr<torch::optim::Adam>> actor_opt, critic_opt;
  std::vector<CostNet> cost_net;  // agent-major: i * K + k
  at::Generator gen;

  Impl(const MultiEnvShapes& s, const TrainConfig& c, uint64_t seed, bool cost_models)
      : sh(s), cfg(c), gen(at::detail::createCPUGenerator(seed)) {
    torch::manual_seed(seed);  // initial weights
    N = s.agents, A = s.actions, V = int64_t(s.vector_size), S = int64_t(s.state_size), C = s.channels, G = s.grid;
    const bool shared = c.share_parameters;
    nets = shared ? 1 : int(N);
    const int vec_in = int(V + (shared ? N : 0));
    const engine::MoveSlotLayout& af = s.action_features;
    chosen_features = c.action_features && af.slots > 0 ? af.features : 0;
    const int critic_in = int(S + N * A + N * chosen_features + (shared ? N : 0));
    for (int k = 0; k < nets; ++k) {
      actor.emplace_back(int(C), int(G), vec_in, c.hidden, int(A));
      target_actor.emplace_back(int(C), int(G), vec_in, c.hidden, int(A));
      critic.emplace_back(critic_in, c.hidden);
      target_critic.emplace_back(critic_in, c.hidden);
      hard_copy(*actor[k], *target_actor[k]);
      hard_copy(*critic[k], *target_critic[k]);
      actor_opt.push_back(std::make_unique<torch::optim::Adam>(actor[k]->parameters(),
                                                               torch::optim::AdamOptions(c.lr_actor)));
      critic_opt.push_back(std::make_unique<torch::optim::Adam>(critic[k]->parameters(),
                                                                torch::optim::AdamOptions(c.lr_critic)));
    }
    if (cost_models)
      for (int ik = 0; ik < N * s.cost_kinds; ++ik) cost_net.emplace_back(int(S), c.hidden, int(N * A));
  }

  // Agent i's observation parts out of [B, N, ...] tensors, as its network
  // takes them ([B*N, ...] with ids appended when shared).
  torch::Tensor ids(int64_t B) const {
    return torch::eye(N).unsqueeze(0).expand({B, N, N}).reshape({B * N, N});
  }
  torch::Tensor logits_of(int k, const torch::Tensor& grid, const torch::Tensor& vec, const torch::Tensor& mask,
                          bool target) {
    // grid [B, N, C, n, n] or undefined; vec [B, N, V]; mask [B, N, A]. Returns [B, N, A] when shared, [B, A] else.
    Actor& net = target ? target_actor[k] : actor[k];
    const int64_t B = vec.size(0);
    if (nets == 1 && cfg.share_parameters) {
      auto g = G > 0 ? grid.reshape({B * N, C, G, G}) : torch::Tensor();
      auto v = torch::cat({vec.reshape({B * N, V}), ids(B)}, 1);
      return masked_logits(net->forward(g, v).reshape({B, N, A}), mask);
    }
    auto g = G > 0 ? grid.select(1, k) : torch::Tensor();
    return masked_logits(net->forward(g, vec.select(1, k)), mask.select(1, k));
  }
  // Logits of every agent, [B, N, A].
  torch::Tensor all_logits(const torch::Tensor& grid, const torch::Tensor& vec, const torch::Tensor& mask,
                           bool target) {
    if (cfg.share_parameters) return logits_of(0, grid, vec, mask, target);
    std::vector<torch::Tensor> out;
    for (int i = 0; i < N; ++i) out.push_back(logits_of(i, grid, vec, mask, target));
    return torch::stack(out, 1);
  }
  // What each agent's (relaxed) action chooses, in the env's own terms: the
  // action-weighted sum of the move slots' features, [B, N * F]. Linear in
  // the action, so the actors' gradients flow through it; it spares the
  // critic learning products of action and state inputs.
  torch::Tensor chosen(const torch::Tensor& state, const torch::Tensor& actions) const {
    const engine::MoveSlotLayout& af = sh.action_features;
    const int64_t B = state.size(0), M = af.slots, F = chosen_features;
    auto agents = state.narrow(1, 0, N * V).reshape({B, N, V});
    auto slots = agents.narrow(2, int64_t(af.offset), M * F).reshape({B, N, M, F});
    auto pick = actions.reshape({B, N, A}).narrow(2, af.first_action, M).unsqueeze(-1);
    return (slots * pick).sum(2).reshape({B, N * F});
  }
  torch::Tensor q(int k, bool target, const torch::Tensor& state, const torch::Tensor& actions, int agent) {
    // state [B, S]; actions [B, N*A]; agent: whose Q (for the id when shared).
    Critic& net = target ? target_critic[k] : critic[k];
    std::vector<torch::Tensor> in = {state, actions};
    if (chosen_features > 0) in.push_back(chosen(state, actions));
    if (cfg.share_parameters) {
      auto id = torch::zeros({state.size(0), N});
      id.select(1, agent).fill_(1.0f);
      in.push_back(id);
    }
    return net->forward(torch::cat(in, 1));
  }
  void step(torch::optim::Adam& opt, nn::Module& net, const torch::Tensor& loss) {
    opt.zero_grad();
    loss.backward();
    // Each tensor's gradient on its own, as openai/maddpg's clip_by_norm (a
    // global norm of 0.5 slows the critics to a crawl).
    for (auto& p : net.parameters()) nn::utils::clip_grad_norm_(p, cfg.grad_clip);
    opt.step();
  }
};

Maddpg::Maddpg(const MultiEnvShapes& shapes, const TrainConfig& cfg, uint64_t seed, bool cost_models)
    : impl_(std::make_unique<Impl>(shapes, cfg, seed, cost_models)) {}

bool Maddpg::has_cost_models() const { return !impl_->cost_net.empty(); }

std::vector<double> Maddpg::pretrain_cost_models(const CostSamples& d, int epochs, double lr, engine::Rng& rng) {
  Impl& m = *impl_;
  const int64_t n = d.n, NA = m.N * m.A, K = m.sh.cost_kinds;
  if (m.cost_net.empty() || n == 0) return {};
  auto state = view(d.state.data(), {n, m.S}), action = view(d.action.data(), {n, NA});
  auto cost = view(d.cost.data(), {n, m.N * K}), next = view(d.next_cost.data(), {n, m.N * K});
  std::vector<torch::Tensor> params;
  for (auto& net : m.cost_net)
    for (auto& p : net->parameters()) params.push_back(p);
  torch::optim::Adam opt(params, torch::optim::AdamOptions(lr));
  std::vector<int64_t> order(n);
  for (int64_t k = 0; k < n; ++k) order[k] = k;
  std::vector<double> losses;
  const int64_t B = 256;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    // Fisher-Yates with the run's generator: the same samples, the same fit.
    for (int64_t k = n - 1; k > 0; --k) std::swap(order[k], order[rng.uniform_int(0, k)]);
    double sum = 0;
    int64_t batches = 0;
    for (int64_t b0 = 0; b0 < n; b0 += B) {
      const int64_t b1 = std::min(n, b0 + B);
      auto idx = torch::from_blob(order.data() + b0, {b1 - b0}, torch::kInt64);
      auto s_b = state.index_select(0, idx), a_b = action.index_select(0, idx);
      auto c_b = cost.index_select(0, idx), n_b = next.index_select(0, idx);
      std::vector<torch::Tensor> pred;
      for (int64_t ik = 0; ik < m.N * K; ++ik)
        pred.push_back(c_b.select(1, ik) + (m.cost_net[ik]->forward(s_b) * a_b).sum(1));
      auto loss = torch::mse_loss(torch::stack(pred, 1), n_b);
      opt.zero_grad();
      loss.backward();
      opt.step();
      sum += loss.item<double>();
      ++batches;
    }
    losses.push_back(sum / double(std::max<int64_t>(1, batches)));
  }
  return losses;
}

void Maddpg::cost_sensitivities(std::span<const float> state, std::span<float> g) {
  Impl& m = *impl_;
  torch::NoGradGuard no_grad;
  const int64_t E = m.sh.envs, NA = m.N * m.A, NK = int64_t(m.cost_net.size());
  engine::check_size(state.size(), size_t(E * m.S), "Maddpg::cost_sensitivities", "state", "envs x state");
  engine::check_size(g.size(), size_t(E * NK * NA), "Maddpg::cost_sensitivities", "g", "envs x (N K) x (N A)");
  auto s = view(state.data(), {E, m.S});
  std::vector<torch::Tensor> out;
  for (auto& net : m.cost_net) out.push_back(net->forward(s));
  auto all = torch::stack(out, 1).contiguous();  // [E, NK, NA]
  std::memcpy(g.data(), all.data_ptr<float>(), g.size() * sizeof(float));
}
Maddpg::~Maddpg() = default;

void Maddpg::act(const engine::ObsBuffers& obs, bool explore, std::span<float> probs) {
  Impl& m = *impl_;
  torch::NoGradGuard no_grad;
  const int64_t E = m.sh.envs;
  auto vec = view(obs.vector.data(), {E, m.N, m.V});
  auto mask = view_mask(obs.mask.data(), {E, m.N, m.A});
  auto grid = m.G > 0 ? view(obs.grid.data(), {E, m.N, m.C, m.G, m.G}) : torch::Tensor();
  auto logits = m.all_logits(grid, vec, mask, false);
  auto a = explore ? gumbel_softmax(logits, m.cfg.temperature, m.gen) : one_hot_argmax(logits);
  if (explore && m.cfg.explore_epsilon > 0) a = with_random_allowed(a, logits, m.cfg.explore_epsilon, m.gen);
  engine::check_size(probs.size(), size_t(E * m.N * m.A), "Maddpg::act", "probs", "envs x agents x actions");
  std::memcpy(probs.data(), a.contiguous().data_ptr<float>(), probs.size() * sizeof(float));
}

UpdateStats Maddpg::update(const ReplayBatch& b) {
  Impl& m = *impl_;
  const int64_t B = b.size, N = m.N, A = m.A;
  auto grid = m.G > 0 ? view(b.grid.data(), {B, N, m.C, m.G, m.G}) : torch::Tensor();
  auto next_grid = m.G > 0 ? view(b.next_grid.data(), {B, N, m.C, m.G, m.G}) : torch::Tensor();
  auto vec = view(b.vector.data(), {B, N, m.V}), next_vec = view(b.next_vector.data(), {B, N, m.V});
  auto mask = view_mask(b.mask.data(), {B, N, A}), next_mask = view_mask(b.next_mask.data(), {B, N, A});
  auto state = view(b.state.data(), {B, m.S}), next_state = view(b.next_state.data(), {B, m.S});
  auto action = view(b.action.data(), {B, N, A});
  auto reward = view(b.reward.data(), {B, N});
  auto not_done = view(b.not_done.data(), {B});

  torch::Tensor next_actions;
  {
    torch::NoGradGuard no_grad;
    next_actions = gumbel_softmax(m.all_logits(next_grid, next_vec, next_mask, true), m.cfg.temperature, m.gen)
                       .reshape({B, N * A});
  }
  const auto flat_action = action.reshape({B, N * A});
  UpdateStats st;
  const auto eye = torch::eye(N).reshape({1, N, N, 1});
  for (int i = 0; i < N; ++i) {
    const int k = m.cfg.share_parameters ? 0 : i;
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      y = reward.select(1, i) + m.cfg.gamma * not_done * m.q(k, true, next_state, next_actions, i);
    }
    auto critic_loss = torch::mse_loss(m.q(k, false, state, flat_action, i), y);
    m.step(*m.critic_opt[k], *m.critic[k], critic_loss);
    st.critic_loss += critic_loss.item<double>() / N;
    if (m.cfg.share_parameters) continue;
    auto logits = m.logits_of(k, grid, vec, mask, false);
    auto own = gumbel_softmax(logits, m.cfg.temperature, m.gen);
    auto joint = action.clone();
    joint.select(1, i).zero_();
    joint = joint + own.unsqueeze(1) * eye.select(1, i).reshape({1, N, 1});
    const auto allowed = mask.select(1, i);
    auto reg = logits.masked_fill(allowed.logical_not(), 0).pow(2).sum() / allowed.sum().clamp_min(1);
    auto actor_loss = -m.q(k, false, state, joint.reshape({B, N * A}), i).mean() + m.cfg.logit_reg * reg;
    m.step(*m.actor_opt[k], *m.actor[k], actor_loss);
    st.actor_loss += actor_loss.item<double>() / N;
    st.entropy += masked_entropy(logits.detach()).item<double>() / N;
  }
  if (m.cfg.share_parameters) {
    // Every agent's own action replaced by its sample, the others' kept.
    auto logits = m.logits_of(0, grid, vec, mask, false);                  // [B, N, A]
    auto own = gumbel_softmax(logits, m.cfg.temperature, m.gen);           // [B, N, A]
    auto joint = action.unsqueeze(1) * (1 - eye) + own.unsqueeze(2) * eye;  // [B, N(whose Q), N, A]
    const auto every_state = state.unsqueeze(1).expand({B, N, m.S}).reshape({B * N, m.S});
    const auto every_joint = joint.reshape({B * N, N * A});
    std::vector<torch::Tensor> parts = {every_state, every_joint};  // as q() lays them out
    if (m.chosen_features > 0) parts.push_back(m.chosen(every_state, every_joint));
    parts.push_back(m.ids(B));
    auto in = torch::cat(parts, 1);
    auto reg = logits.masked_fill(mask.logical_not(), 0).pow(2).sum() / mask.sum().clamp_min(1);
    auto actor_loss = -m.critic[0]->forward(in).mean() + m.cfg.logit_reg * reg;
    m.step(*m.actor_opt[0], *m.actor[0], actor_loss);
    st.actor_loss = actor_loss.item<double>();
    st.entropy = masked_entropy(logits.detach().reshape({B * N, A})).item<double>();
  }
  for (int k = 0; k < m.nets; ++k) {
    soft_update(*m.actor[k], *m.target_actor[k], m.cfg.tau);
    soft_update(*m.critic[k], *m.target_critic[k], m.cfg.tau);
  }
  return st;
}

namespace {

constexpr uint64_t kNetsMagic = 0x5749524E45545331ull;  // "WIRNETS1"

}  // namespace

std::string Maddpg::save() const {
  const Impl& m = *impl_;
  Writer w;
  w.u64(kNetsMagic);
  w.u64(uint64_t(m.nets));
  for (int k = 0; k < m.nets; ++k) {
    for (const nn::Module* net : {static_cast<const nn::Module*>(m.actor[k].get()), static_cast<const nn::Module*>(m.target_actor[k].get()),
                                  static_cast<const nn::Module*>(m.critic[k].get()), static_cast<const nn::Module*>(m.target_critic[k].get())})
      for (const auto& p : net->parameters()) w.tensor(p);
    save_adam(w, *m.actor_opt[k], *m.actor[k]);
    save_adam(w, *m.critic_opt[k], *m.critic[k]);
  }
  w.u64(m.cost_net.size());
  for (const auto& net : m.cost_net)
    for (const auto& p : net->parameters()) w.tensor(p);
  w.tensor(m.gen.get_state());
  return std::move(w.out);
}

void Maddpg::load(const std::string& bytes) {
  Impl& m = *impl_;
  Reader r{bytes};
  if (r.u64() != kNetsMagic) throw std::runtime_error("not wire's networks");
  if (r.u64() != uint64_t(m.nets))
    throw std::runtime_error("networks do not match this run's shapes: parameter sharing differs");
  for (int k = 0; k < m.nets; ++k) {
    const std::string s = std::to_string(k);
    const std::pair<nn::Module*, std::string> nets[] = {{m.actor[k].get(), "actor " + s},
                                                        {m.target_actor[k].get(), "target actor " + s},
                                                        {m.critic[k].get(), "critic " + s},
                                                        {m.target_critic[k].get(), "target critic " + s}};
    for (const auto& [net, name] : nets) {
      const auto named = net->named_parameters();
      for (const auto& p : named) r.tensor(p.value(), name + " " + p.key());
    }
    load_adam(r, *m.actor_opt[k], *m.actor[k], "actor " + s);
    load_adam(r, *m.critic_opt[k], *m.critic[k], "critic " + s);
  }
  if (r.u64() != m.cost_net.size())
    throw std::runtime_error("networks do not match this run's shapes: cost models differ (maddpg vs safe-maddpg)");
  for (size_t k = 0; k < m.cost_net.size(); ++k)
    for (const auto& p : m.cost_net[k]->named_parameters()) r.tensor(p.value(), "cost model " + std::to_string(k) + " " + p.key());
  auto g = m.gen.get_state();
  r.tensor(g, "noise generator");
  m.gen.set_state(g);
  if (r.at != bytes.size()) throw std::runtime_error("networks followed by stray bytes");
}

int64_t Maddpg::parameter_count() const {
  int64_t n = 0;
  for (int k = 0; k < impl_->nets; ++k) {
    for (const auto& p : impl_->actor[k]->parameters()) n += p.numel();
    for (const auto& p : impl_->critic[k]->parameters()) n += p.numel();
  }
  return n;
}

}  // namespace wire::learning
