// The response agents' bodies and physical actions (eq. 3.11): driving G',
// repairing a stopped device (U_s), spraying a fire (U_s, uses extinguishant,
// refilled at the depot), picking up and dropping fallen cargo (U_c).
#pragma once

#include <vector>

#include "engine/physics/physics_world.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// Whether a responder may enter node n now: on its floor, no fallen cargo
// there, and cooler than impassable_temperature (not in or beside a fire).
bool responder_may_enter(const SimContext& c, const SimState& st, NodeId n);

// Responders start at the depot, tanks full.
void place_responders(const SimContext& c, SimState& st, PhysicsWorld& world);

// What each action would do now, for masks and policies.
struct ActionOptions {
  std::vector<NodeId> moves;      // nodes a move may head for
  IncidentId respond;             // the incident a respond would work on (none: none)
  BodyId pickup = kNoBody;        // the cargo a pickup would take
  bool drop = false;
  bool at_drop_zone = false;
};
ActionOptions action_options(const SimContext& c, const SimState& st, const PhysicsWorld& world, ResponderId r);
// The same into `out`, reusing its storage.
void action_options(const SimContext& c, const SimState& st, const PhysicsWorld& world, ResponderId r, ActionOptions& out);

// Sets each responder's action for the coming decision interval; pickups and
// drops happen here, at once. Invalid actions become `stay`.
void begin_decision(const SimContext& c, SimState& st, PhysicsWorld& world, const std::vector<ResponderAction>& actions,
                    ActionOptions& scratch);

// One physics step of every responder: driving, repairing, spraying, refilling.
void drive_responders(const SimContext& c, SimState& st, PhysicsWorld& world, double dt);

}  // namespace wire::engine
