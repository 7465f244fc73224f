// One episode of the warehouse: the Bullet world and every system over the
// episode state, stepped one decision interval at a time. Reset rebuilds the
// world from the model, so the same seed gives a bit-identical episode.
#pragma once

#include <memory>
#include <vector>

#include "engine/base/fn_ref.hpp"
#include "engine/sim/metrics.hpp"
#include "engine/physics/physics_world.hpp"
#include "engine/sim/responders.hpp"
#include "engine/base/rng.hpp"
#include "engine/sim/model.hpp"
#include "engine/sim/scratch.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

class Simulation {
 public:
  // Shares the model; starts an episode from the scenario's seed.
  explicit Simulation(ModelPtr model);
  ~Simulation();

  // A fresh episode: world rebuilt, tasks and incidents drawn from `seed`.
  void reset(uint64_t seed);

  // Applies the responders' actions and advances one decision interval
  // (episode.decision_interval of physics steps at episode.physics_rate).
  // Returns the team reward of the interval (eq. 3.12).
  double step(const std::vector<ResponderAction>& actions);
  // The same, calling `each_physics_step` after every physics step (video
  // frames between decisions); it must not change the simulation.
  double step(const std::vector<ResponderAction>& actions, FnRef<void()> each_physics_step);

  bool done() const { return done_; }
  const SimState& state() const { return st_; }
  const SimContext& context() const { return ctx_; }
  const ModelPtr& model() const { return model_; }
  const PhysicsWorld& world() const { return *world_; }
  ActionOptions options(ResponderId r) const { return action_options(ctx_, st_, *world_, r); }
  EpisodeMetrics metrics() const { return compute_metrics(ctx_, st_); }
  int substeps() const { return substeps_; }
  // Tracing (engine/sim/trace.hpp): events are recorded from the next reset
  // on; take_trace moves those since the last call into `out`.
  void set_trace(bool on) { trace_ = on; }
  // AGVs as ghosts that never meet (the traffic bound; from the next reset).
  void set_ghost_agvs(bool on) { ghosts_ = on; }
  void take_trace(std::vector<TraceEvent>& out) {
    out.clear();
    out.swap(st_.trace.events);
  }
  // Fault injection for tests (a NaN, a lost body); not for normal use.
  PhysicsWorld& physics_for_testing() { return *world_; }
  SimState& state_for_testing() { return st_; }

 private:
  void physics_step();
  void update_blocking();
  void count_distances(double dt);
  void finish();

  ModelPtr model_;
  const SimContext& ctx_;  // model_->context
  std::unique_ptr<PhysicsWorld> world_;
  std::shared_ptr<const PhysicsWorld::Scenery> scenery_;  // built at the first reset, shared by every episode's world
  SimState st_;
  Rng rng_;
  int substeps_ = 60;
  bool done_ = false;
  double next_dispatch_ = 0, next_fire_ = 0, next_block_ = 0;
  double last_loss_frac_ = 0;
  std::vector<uint8_t> pair_close_;  // responder x AGV pairs inside d
  // Per AGV, where its footprint was last tested against the solids, and
  // whether it cut one: an AGV that has not moved is not tested again.
  struct StaticTest {
    Vec2 pos{1e300, 1e300};
    double yaw = 0;
    bool hit = false;
  };
  std::vector<StaticTest> static_tests_;
  bool nothing_blocked_ = false;  // the last blocking update found no cargo on the floor (all clear)
  bool ghosts_ = false;
  SimScratch scratch_;               // the one scratch arena of this simulation
  bool trace_ = false;
};

}  // namespace wire::engine
