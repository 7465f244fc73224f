// Incidents Em = (St, Loc, Type, P_Type(K)) (paper Defs. 4, 5, 8; eq. 3.1):
// drawn from the scenario, judged by the multinomial logit over X = [speed,
// load, environment], made physical (a stopped AGV, falling cargo, a fire),
// and resolved when responders make P(I) the largest again.
#pragma once

#include <array>
#include <vector>

#include "engine/physics/physics_world.hpp"
#include "engine/base/rng.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// P(K) for K = I, II, III by eq. 3.1.
std::array<double, 3> severity(const SeverityModel& m, const std::array<double, 3>& x);

// An incident enters V^f when P(I) <= P(II) or P(I) <= P(III) (Def. 4); it is
// handled when P(I) is larger than both (Def. 8).
inline bool has_impact(const std::array<double, 3>& p) { return p[0] <= p[1] || p[0] <= p[2]; }

// X for an incident now (docs/model.md): speed in m/s, load in units of 10 kg,
// environment = (T - T_ignition) / (T_ignition - T_ambient).
std::array<double, 3> explanatory(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Incident& inc);

// Draws the episode's incidents: count, type by weight, onset in the window.
void schedule_incidents(const SimContext& c, SimState& st, Rng& rng);

// Starts incidents whose onset has come: picks the device or shelf, judges
// severity, and when it has impact, makes it happen.
void start_due_incidents(const SimContext& c, SimState& st, PhysicsWorld& world, Rng& rng);

// Fires that reached shelves of a node with no open fire become chain incidents.
void chain_fires(const SimContext& c, SimState& st, const PhysicsWorld& world, const std::vector<size_t>& ignited);

// Re-judges open incidents: response work (t_m = CT / n, eq. 3.4), resolution.
void update_incidents(const SimContext& c, SimState& st, const PhysicsWorld& world, double dt);

// At the episode's end every open incident has failed (-r_s each).
void finish_incidents(const SimContext& c, SimState& st);

// A fallen box still lying on free floor (not back on a shelf): in the way.
bool cargo_in_the_way(const SimContext& c, const PhysicsWorld& world, BodyId b);

// Where an incident is now (its device, its shelf's aisle side, its fire).
Vec2 incident_position(const SimContext& c, const SimState& st, const Incident& inc);

}  // namespace wire::engine
