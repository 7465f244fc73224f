// Checks a YAML text before it is turned into a tree: size, encoding, nesting
// depth, alias expansion and duplicate keys. Hostile documents are refused here,
// quickly and with a located message, before anything recursive touches them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace wire::engine {

struct YamlLimits {
  size_t max_bytes = 4u << 20;          // 4 MiB
  int max_depth = 64;                   // nested sequences/maps
  size_t max_nodes = 1'000'000;         // counting every alias as a full copy
};

// Throws InputError (file:line:col) when `text` is not a single, sane YAML
// document within `limits`.
void guard_yaml(const std::string& text, const std::string& file, const YamlLimits& limits = {});

// Throws the located error for a scenario file of `bytes` over the limit
// (checked on the file before it is read, and on text given directly).
void check_scenario_size(uint64_t bytes, const std::string& file, const YamlLimits& limits = {});

}  // namespace wire::engine
