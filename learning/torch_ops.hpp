// Tensor operations the learners share (internal: exposes LibTorch types, so
// only learning/*.cpp and tests include it).
#pragma once

#include <torch/torch.h>

namespace wire::learning {

// Logits with the forbidden actions (mask == 0) at -inf.
torch::Tensor masked_logits(const torch::Tensor& logits, const torch::Tensor& mask);
// softmax((logits + Gumbel noise) / temperature): a relaxed sample that
// gradients flow through; masked (-inf) actions get probability 0.
torch::Tensor gumbel_softmax(const torch::Tensor& logits, double temperature, at::Generator& gen);
// One-hot of the largest logit per row.
torch::Tensor one_hot_argmax(const torch::Tensor& logits);
// Mean entropy of softmax(logits) per row, masked actions counting 0.
torch::Tensor masked_entropy(const torch::Tensor& logits);

}  // namespace wire::learning
