// Whole numbers written as text: one rule for the scenario's YAML and the
// command line. Decimal digits only (no sign, spaces or 0x), below 2^64:
// "-5" is not a seed, and 2^64 is not silently 2^64 - 1.
#pragma once

#include <charconv>
#include <cstdint>
#include <string_view>

namespace wire::engine {

enum class U64Text { ok, not_a_number, too_large };

inline U64Text parse_u64(std::string_view s, uint64_t& v) {
  if (s.empty() || s.front() < '0' || s.front() > '9') return U64Text::not_a_number;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range) return U64Text::too_large;
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return U64Text::not_a_number;
  return U64Text::ok;
}

}  // namespace wire::engine
