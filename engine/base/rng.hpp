// The one random number generator of an episode: xoshiro256** seeded through
// splitmix64, with distributions written here (the standard library's differ
// between implementations, which would break bit-identical runs).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace wire::engine {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    uint64_t x = seed;
    for (uint64_t& w : s_) w = splitmix(x);
  }

  uint64_t next() {
    const uint64_t out = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return out;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi] (inclusive), without modulo bias.
  int64_t uniform_int(int64_t lo, int64_t hi) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
    if (span == 0) return static_cast<int64_t>(next());
    const uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    uint64_t v;
    do v = next();
    while (v >= limit);
    return lo + static_cast<int64_t>(v % span);
  }
  // Index drawn with probability proportional to weights (all >= 0, sum > 0).
  size_t categorical(const double* w, size_t n) {
    double total = 0;
    for (size_t i = 0; i < n; ++i) total += w[i];
    double u = uniform() * total;
    for (size_t i = 0; i < n; ++i) {
      if (u < w[i]) return i;
      u -= w[i];
    }
    for (size_t i = n; i-- > 0;)
      if (w[i] > 0) return i;
    return 0;
  }
  size_t categorical(const std::vector<double>& w) { return categorical(w.data(), w.size()); }
  // Standard normal (Box-Muller; one of the pair is dropped for simplicity).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  // A generator for a sub-stream, so adding draws in one system leaves the
  // others' sequences unchanged.
  Rng fork(uint64_t stream) { return Rng(next() ^ (stream * 0x9E3779B97F4A7C15ull)); }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t s_[4];
};

// The seed of episode `episode` of environment `env` under a run's `seed`:
// the one rule `wire simulate` (env 0), `wire logs generate` (env 0) and
// VecEnv (env e) share, so VecEnv's environment 0 replays `wire simulate`.
inline uint64_t episode_seed(uint64_t seed, int env, int episode) {
  uint64_t key = seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(episode + 1));
  if (env > 0) key ^= 0xC2B2AE3D27D4EB4Full * static_cast<uint64_t>(env);
  return Rng(key).next();
}

}  // namespace wire::engine
