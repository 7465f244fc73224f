// Tensor operations the learners share (internal: exposes LibTorch types, so
// only learning/*.cpp and tests include it).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace wire::learning {

// Logits with the forbidden actions (mask == 0) at -inf.
torch::Tensor masked_logits(const torch::Tensor& logits, const torch::Tensor& mask);
// softmax((logits + Gumbel noise) / temperature): a relaxed sample that
// gradients flow through; masked (-inf) actions get probability 0.
torch::Tensor gumbel_softmax(const torch::Tensor& logits, double temperature, at::Generator& gen);
// One-hot of the largest logit per row.
torch::Tensor one_hot_argmax(const torch::Tensor& logits);
// Each row of `actions` (one-hot or relaxed) replaced, with probability
// epsilon, by the one-hot of an action drawn uniformly among those `logits`
// allows (masked ones are -inf).
torch::Tensor with_random_allowed(const torch::Tensor& actions, const torch::Tensor& logits, double epsilon,
                                  at::Generator& gen);
// Mean entropy of softmax(logits) per row, masked actions counting 0.
torch::Tensor masked_entropy(const torch::Tensor& logits);

// Networks as bytes: every tensor as (rank, sizes, float32 data) in a fixed
// order, so the same state always gives the same bytes (LibTorch's own
// archives name modules by a process-wide counter) and a network of another
// shape is caught at the first tensor that differs.
struct Writer {
  std::string out;
  void u64(uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }
  void tensor(const torch::Tensor& t) {
    const auto c = t.contiguous();
    u64(uint64_t(c.dim()));
    for (int64_t d : c.sizes()) u64(uint64_t(d));
    out.append(static_cast<const char*>(c.data_ptr()), c.numel() * c.element_size());
  }
};

struct Reader {
  const std::string& in;
  size_t at = 0;
  uint64_t u64() {
    if (in.size() - at < 8) throw std::runtime_error("networks cut short");
    uint64_t v;
    std::memcpy(&v, in.data() + at, 8);
    at += 8;
    return v;
  }
  // Into `t` (same sizes and type), or throws naming what differs.
  void tensor(torch::Tensor t, const std::string& what) {
    const uint64_t rank = u64();
    if (rank > 8) throw std::runtime_error("networks corrupted (" + what + ")");
    std::vector<int64_t> sizes(rank);
    for (auto& d : sizes) d = int64_t(u64());
    if (sizes != t.sizes().vec())
      throw std::runtime_error("networks do not match this run's shapes: " + what + " is " +
                               c10::str(c10::IntArrayRef(sizes)) + ", this run's is " + c10::str(t.sizes()));
    const size_t n = size_t(t.numel()) * t.element_size();
    if (in.size() - at < n) throw std::runtime_error("networks cut short");
    torch::NoGradGuard no_grad;
    std::memcpy(t.data_ptr(), in.data() + at, n);
    at += n;
  }
};

// Adam's moments and step counts of `net`'s parameters, in their order.
void save_adam(Writer& w, const torch::optim::Adam& opt, const torch::nn::Module& net);
void load_adam(Reader& r, torch::optim::Adam& opt, const torch::nn::Module& net, const std::string& what);

}  // namespace wire::learning
