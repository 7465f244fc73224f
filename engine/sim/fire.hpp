// The fire field (paper Def. 5 type c, and the f(t) it leaves unspecified): a
// grid at floor.raster with fuel from the goods on each shelf cell. A fire is a
// cluster of burning cells whose heat release follows Q = alpha t^2 up to
// peak_hrr while fuel lasts; it heats other fuel cells by point-source
// radiation, q'' = spread_scale chi_r Q / (4 pi R^2), and ignites them above
// ignition_temperature; under suppression Q decays as exp(-n t / tau).
// docs/model.md has the constants and their sources.
#pragma once

#include <vector>

#include "engine/physics/physics_world.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/scratch.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// Fuel from every shelf's goods, ambient temperature, nothing burning.
void init_fire(const SimContext& c, SimState& st);

// Starts a fire at `cell` (adding `extra_fuel` kJ there, e.g. a burning AGV);
// returns its cluster.
int ignite(const SimContext& c, SimState& st, size_t cell, double extra_fuel);

// Advances the field by dt: growth, decay under suppression, fuel use,
// heating, ignition, burnt goods (w_i, f(t), loss). Cells that start burning
// in this update are left in scratch.ignited (for chain incidents).
void step_fire(const SimContext& c, SimState& st, PhysicsWorld& world, double dt, SimScratch& scratch);

// Temperature at a floor point: the cell's own, or the radiant heat there.
double temperature_at(const SimContext& c, const SimState& st, Vec2 p);

// Radiant flux (kW/m^2) a cluster sends to a point.
double radiant_flux(const SimContext& c, const FireCluster& f, Vec2 p);

}  // namespace wire::engine
