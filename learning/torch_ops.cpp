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

torch::Tensor one_hot_argmax(const torch::Tensor& logits) {
  return torch::one_hot(logits.argmax(-1), logits.size(-1)).to(logits.scalar_type());
}

torch::Tensor masked_entropy(const torch::Tensor& logits) {
  const auto logp = torch::log_softmax(logits, -1);
  const auto plogp = torch::where(torch::isinf(logits), torch::zeros_like(logp), logp.exp() * logp);
  return -plogp.sum(-1).mean();
}

}  // namespace wire::learning
