// Goods on shelves: data (a slot each) until a shelf anomaly disturbs their
// shelf, then Bullet bodies: static on the level boards, and those thrown
// moving. 51,200 goods kept as bodies made a quiet hall's episode a third
// slower than the same hall without goods, for goods nothing touches.
#pragma once

#include "engine/physics/physics_world.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// Where slot `slot` of shelf `shelf` holds its box (floor coordinates).
Vec3 cargo_slot_position(const SimContext& c, int shelf, int slot);

// The static scenery, shelves and obstacles, into a world.
void build_scenery(const SimContext& c, PhysicsWorld& world);
// Every shelf's goods as the scenario stocks it (data: no bodies).
void stock_shelves(const SimContext& c, SimState& st);

// Takes up to n goods off a shelf (top levels first); returns how many.
int take_shelf_goods(SimState& st, PhysicsWorld& world, int shelf, int n);

// Goods on one level of a shelf (goods stored beyond its slots count on the
// top level), and taking n of them (burnt); returns how many were taken.
int level_goods(const SimContext& c, const SimState& st, int shelf, int level);
int take_level_goods(const SimContext& c, SimState& st, PhysicsWorld& world, int shelf, int level, int n);

// Puts n goods on a shelf, in free slots while there are any.
void put_shelf_goods(const SimContext& c, SimState& st, int shelf, int n);
// Gives every good in a slot of the shelf a static body (disturbed: what is
// thrown off knocks against the rest).
void materialise_shelf(const SimContext& c, SimState& st, PhysicsWorld& world, int shelf);

// The static boxes a shelf is built of in its own frame: one board per level
// and four posts (also used where a mesh gives the shelf its look).
std::vector<BoxPart> shelf_parts(const SimContext& c, int shelf_type, bool posts);

}  // namespace wire::engine
