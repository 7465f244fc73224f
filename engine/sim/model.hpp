// The constant model of a scenario (MuJoCo's mjModel): the scenario, its
// derived layout and the per-scenario context the systems need, built once
// and shared, read-only, by every Simulation, Env, VecEnv environment and
// renderer of that scenario. Episodes keep their changing state elsewhere
// (SimState), so any number of them can share one Model across threads.
#pragma once

#include <memory>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/sim_context.hpp"

namespace wire::engine {

class Model;
using ModelPtr = std::shared_ptr<const Model>;

class Model {
  struct Token {};

 public:
  // Derives the layout (throws InputError when the fleet cannot work on it).
  static ModelPtr make(Scenario s);
  static ModelPtr make(Scenario s, Layout L);
  // load_scenario + make.
  static ModelPtr load(const std::string& path);

  Model(Token, Scenario s, Layout L);
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const Scenario scenario;
  const Layout layout;
  const SimContext context;  // refers to the two above
};

}  // namespace wire::engine
