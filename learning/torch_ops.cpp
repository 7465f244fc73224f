#include "learning/torch_ops.hpp"

#include <limits>

namespace wire::learning {

torch::Tensor masked_logits(const torch::Tensor& logits, const torch::Tensor& mask) {
  return logits.masked_fill(mask.logical_not(), -std::numeric_limits<float>::infinity());
}

torch::Tensor gumbel_softmax(const torch::Tensor& logits, double temperature, at::Generator& gen) {
  // u in (0, 1): log(-log(u)) stays finite.
  const auto u = torch::rand(logits.sizes(), gen, logits.options()).clamp(1e-10, 1.0 - 1e-7);
  return torch::softmax((logits - torch::log(-torch::log(u))) / temperature, -1);
}

torch::Tensor with_random_allowed(const torch::Tensor& actions, const torch::Tensor& logits, double epsilon,
                                  at::Generator& gen) {
  const auto rows = actions.sizes().slice(0, actions.dim() - 1);
  const auto pick = torch::rand(rows, gen, actions.options()).lt(epsilon).unsqueeze(-1);
  // Uniform over the allowed actions: the argmax of Gumbel noise on 0 (allowed) or -inf.
  const auto u = torch::rand(logits.sizes(), gen, logits.options()).clamp(1e-10, 1.0 - 1e-7);
  const auto noise = -torch::log(-torch::log(u));
  const auto uniform = one_hot_argmax(torch::where(torch::isinf(logits), logits, torch::zeros_like(logits)) + noise);
  return torch::where(pick, uniform, actions);
}

torch::Tensor one_hot_argmax(const torch::Tensor& logits) {
  return torch::one_hot(logits.argmax(-1), logits.size(-1)).to(logits.scalar_type());
}

torch::Tensor masked_entropy(const torch::Tensor& logits) {
  const auto logp = torch::log_softmax(logits, -1);
  const auto plogp = torch::where(torch::isinf(logits), torch::zeros_like(logp), logp.exp() * logp);
  return -plogp.sum(-1).mean();
}

namespace {
std::string adam_key(const torch::Tensor& p) { return c10::guts::to_string(p.unsafeGetTensorImpl()); }
}  // namespace

void save_adam(Writer& w, const torch::optim::Adam& opt, const torch::nn::Module& net) {
  for (const auto& p : net.parameters()) {
    auto it = opt.state().find(adam_key(p));
    w.u64(it != opt.state().end());
    if (it == opt.state().end()) continue;
    const auto& st = static_cast<const torch::optim::AdamParamState&>(*it->second);
    w.u64(uint64_t(st.step()));
    w.tensor(st.exp_avg());
    w.tensor(st.exp_avg_sq());
  }
}

void load_adam(Reader& r, torch::optim::Adam& opt, const torch::nn::Module& net, const std::string& what) {
  for (const auto& p : net.parameters()) {
    const std::string key = adam_key(p);
    if (!r.u64()) {
      opt.state().erase(key);
      continue;
    }
    auto st = std::make_unique<torch::optim::AdamParamState>();
    st->step(int64_t(r.u64()));
    st->exp_avg(torch::zeros_like(p));
    st->exp_avg_sq(torch::zeros_like(p));
    r.tensor(st->exp_avg(), what + " moments");
    r.tensor(st->exp_avg_sq(), what + " moments");
    opt.state()[key] = std::move(st);
  }
}


}  // namespace wire::learning
