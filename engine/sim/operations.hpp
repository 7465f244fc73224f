// Operations O (paper Def. 3, and the ω(t) of its missing Algorithm 1): tasks,
// their dispatch to idle AGVs, and AGVs driving the lane graph, planned by the
// traffic planner (traffic.hpp) and kept apart by node/edge reservations.
#pragma once

#include "engine/physics/physics_world.hpp"
#include "engine/base/rng.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/scratch.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// Draws the episode's tasks (counts, kinds, shelves, stations, goods, release
// times, t_e, t_d) from the scenario.
void generate_tasks(const SimContext& c, SimState& st, Rng& rng);

// Places the fleet at its parking nodes and makes their bodies.
void place_agvs(const SimContext& c, SimState& st, PhysicsWorld& world);

// Gives released tasks (earliest deadline first) to the nearest idle AGVs.
void dispatch_tasks(const SimContext& c, SimState& st, SimScratch& sc);

// One physics step of every AGV: handling, driving, reservations, re-routing.
// Moves their kinematic bodies.
void drive_agvs(const SimContext& c, SimState& st, SimScratch& sc, PhysicsWorld& world, double dt);

// Judges deadlines that have passed: eq. 3.2 violations and -r_w into the
// pending reward. `final` (episode end) also marks every undone task missed.
void judge_deadlines(const SimContext& c, SimState& st, bool final);

// Frees every reservation an AGV holds (used when it is stopped for good).
void release_all(SimState& st, AgvId id);

// An AGV disabled where it is (a fire): it keeps the reservations within
// touching distance of where it stands, lets its way ahead go, drops its
// route, and an operation whose goods it has not yet loaded goes back to be
// dispatched to another AGV.
void hand_over(const SimContext& c, SimState& st, AgvId id);

}  // namespace wire::engine
