// The fire field (paper Def. 5 type c, and the f(t) it leaves unspecified),
// modelled the way fire engineers model rack storage: every shelf level (and a
// burning device) is a fuel package with its own t-squared growth to its own
// peak and a fuel-limited decay; a fire's heat release is the sum of its
// packages'. Packages not burning heat up under the radiant flux of the
// flames around them (a point source at each flame's centre, Heskestad's
// flame height, capped at the flame's emissive power), ignite at
// ignition_temperature and lose their goods to heat past damage_temperature.
// Burning goods are lost as their mass burns (HRR / heat of combustion) and
// as the flame covers them. Under suppression Q decays as exp(-n t / tau).
// docs/model.md has the equations, the constants and their sources.
#pragma once

#include <vector>

#include "engine/physics/physics_world.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/scratch.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// One package per shelf level with goods as fuel, ambient temperature,
// nothing burning.
void init_fire(const SimContext& c, SimState& st);

// Starts a fire at `cell`: a shelf cell ignites its shelf's lowest level
// (with `extra_fuel` kJ added there), any other cell a device package of
// `extra_fuel` kJ (a burning AGV). Returns its cluster.
int ignite(const SimContext& c, SimState& st, size_t cell, double extra_fuel);

// Advances the field by dt: growth, decay under suppression or for want of
// fuel, heating, ignition, goods burnt and damaged (w_i, f(t), loss). Cells
// of packages that start burning in this update are left in scratch.ignited
// (for chain incidents).
void step_fire(const SimContext& c, SimState& st, PhysicsWorld& world, double dt, SimScratch& scratch);

// Temperature at a floor point: a package's surface there, or the steady
// temperature of a surface at target_height under the flames' flux.
double temperature_at(const SimContext& c, const SimState& st, Vec2 p);

// n goods worth `value` are lost at `node` (f(t) there, and loss), to fire
// `cluster`; traced with the shelf they stood on (-1: an AGV's load) and the
// incident (-1: none named).
void count_loss(SimState& st, NodeId node, int n, double value, int cluster, int shelf, int incident);

// --- the laws, for tests and views ---------------------------------------------

// Heskestad's mean flame height (m) of a fire of Q kW on diameter D m.
double flame_height(double Q, double D);

// A black flame's emissive power at flame_temperature (kW/m^2): no radiant
// flux exceeds it.
double flame_emissive_power(const SimContext& c);

// Radiant flux (kW/m^2, uncapped, before spread_scale) package `src` sends to
// a point at height z, or to package `dst`'s nearest face.
double package_flux(const SimContext& c, const FuelPackage& src, Vec2 p, double z);
double package_flux(const SimContext& c, const FuelPackage& src, const FuelPackage& dst);

// Total flux at a floor point (target_height up): every flame's, times
// spread_scale, capped at flame_emissive_power.
double flux_at(const SimContext& c, const SimState& st, Vec2 p);

// The steady temperature (C) of a surface that takes in q kW/m^2 and loses it
// by convection and re-radiation.
double surface_temperature(const SimContext& c, double q);

}  // namespace wire::engine
