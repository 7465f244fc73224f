// What `wire train` and `wire eval` run on: a scenario file (the warehouse)
// or an MPE task (mpe:spread, mpe:spread-safe).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "learning/multi_env.hpp"

namespace wire::learning {
class WarehouseEnv;
}

namespace wire::tools {

struct Target {
  std::unique_ptr<learning::MultiEnv> env;
  learning::WarehouseEnv* warehouse = nullptr;  // env, when it is the warehouse
  std::string digest;                           // what a checkpoint must match
  uint64_t default_seed = 0;                    // the scenario's seed (0 for MPE)
};

// FNV-1a-64 of a scenario file's bytes, in hex: what a warehouse run's
// checkpoint is tied to.
std::string scenario_digest(const std::string& path);

// Throws engine::InputError for an unknown task or a bad scenario.
Target make_target(const std::string& target, int envs, int threads);

}  // namespace wire::tools
