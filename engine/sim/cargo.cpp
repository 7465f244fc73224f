#include "engine/sim/cargo.hpp"

#include <algorithm>

namespace wire::engine {

Vec3 cargo_slot_position(const SimContext& c, int shelf, int slot) {
  const Shelf& sh = c.s.shelves[shelf];
  const Vec3 local = c.cargo_slots[sh.shelf_type][slot].centre;
  const Vec2 p = sh.pos + rotate({local.x, local.y}, deg_to_rad(sh.yaw));
  return {p.x, p.y, local.z};
}

std::vector<BoxPart> shelf_parts(const SimContext& c, int shelf_type, bool posts) {
  const ShelfType& t = c.s.shelf_types[shelf_type];
  std::vector<BoxPart> parts;
  for (double top : c.level_tops[shelf_type]) parts.push_back({{0, 0, top - 0.02}, {t.size.x, t.size.y, 0.04}});
  if (posts) {
    const double p = std::min(0.06, 0.1 * std::min(t.size.x, t.size.y));
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        parts.push_back({{sx * (0.5 * t.size.x - 0.5 * p), sy * (0.5 * t.size.y - 0.5 * p), 0.5 * t.size.z}, {p, p, t.size.z}});
    parts.push_back({{0, 0, t.size.z - 0.02}, {t.size.x, t.size.y, 0.04}});
  }
  return parts;
}

void build_scenery(const SimContext& c, PhysicsWorld& world) {
  for (const Shelf& sh : c.s.shelves) {
    const ShelfType& t = c.s.type_of(sh);
    if (t.mesh) {
      // The mesh is what AGVs and falling goods hit; invisible boards at the
      // level heights carry the goods whatever the mesh's own boards are.
      world.add_static_mesh(t.mesh->mesh, sh.pos, sh.yaw);
      world.add_static_parts(shelf_parts(c, sh.shelf_type, false), sh.pos, sh.yaw);
    } else {
      world.add_static_parts(shelf_parts(c, sh.shelf_type, true), sh.pos, sh.yaw);
    }
  }
  for (const Obstacle& o : c.s.obstacles) {
    if (o.mesh) world.add_static_mesh(o.mesh->mesh, o.pos, o.yaw);
    else world.add_static_parts({{{0, 0, 0.5 * o.size.z}, o.size}}, o.pos, o.yaw);
  }
}

void stock_shelves(const SimContext& c, SimState& st) {
  st.shelf_cargo.assign(c.s.shelves.size(), {});
  st.shelf_goods.assign(c.s.shelves.size(), 0);
  for (size_t i = 0; i < c.s.shelves.size(); ++i)
    put_shelf_goods(c, st, static_cast<int>(i), c.s.type_of(c.s.shelves[i]).goods());
}

int take_shelf_goods(SimState& st, PhysicsWorld& world, int shelf, int n) {
  auto& slots = st.shelf_cargo[shelf];
  std::sort(slots.begin(), slots.end(), [](const auto& a, const auto& b) { return a.slot < b.slot; });
  int taken = 0;
  while (taken < n && st.shelf_goods[shelf] > 0) {
    if (!slots.empty()) {
      if (slots.back().body.valid()) world.remove(slots.back().body);
      slots.pop_back();
    }
    --st.shelf_goods[shelf];
    ++taken;
  }
  return taken;
}

int level_goods(const SimContext& c, const SimState& st, int shelf, int level) {
  const ShelfType& t = c.s.type_of(c.s.shelves[shelf]);
  const int per = std::max(1, t.goods_per_level);
  const auto& slots = st.shelf_cargo[shelf];
  int n = 0;
  for (const auto& sb : slots) n += sb.slot / per == level;
  if (level == t.levels - 1) n += st.shelf_goods[shelf] - static_cast<int>(slots.size());
  return n;
}

int take_level_goods(const SimContext& c, SimState& st, PhysicsWorld& world, int shelf, int level, int n) {
  const ShelfType& t = c.s.type_of(c.s.shelves[shelf]);
  const int per = std::max(1, t.goods_per_level);
  auto& slots = st.shelf_cargo[shelf];
  int taken = 0;
  if (level == t.levels - 1) {  // goods without a body go first
    const int unslotted = st.shelf_goods[shelf] - static_cast<int>(slots.size());
    taken = std::min(n, unslotted);
    st.shelf_goods[shelf] -= taken;
  }
  for (size_t k = slots.size(); k-- > 0 && taken < n;) {
    if (slots[k].slot / per != level) continue;
    if (slots[k].body.valid()) world.remove(slots[k].body);
    slots.erase(slots.begin() + static_cast<std::ptrdiff_t>(k));
    --st.shelf_goods[shelf];
    ++taken;
  }
  return taken;
}

void put_shelf_goods(const SimContext& c, SimState& st, int shelf, int n) {
  const int capacity = static_cast<int>(c.cargo_slots[c.s.shelves[shelf].shelf_type].size());
  auto& slots = st.shelf_cargo[shelf];
  std::vector<uint8_t> used(capacity, 0);
  for (const auto& sb : slots) used[sb.slot] = 1;
  for (int k = 0; k < n; ++k) {
    ++st.shelf_goods[shelf];
    const auto free = std::find(used.begin(), used.end(), 0);
    if (free == used.end()) continue;  // over capacity: stored without a slot
    const int slot = static_cast<int>(free - used.begin());
    used[slot] = 1;
    slots.push_back({slot, kNoBody});
  }
}

void materialise_shelf(const SimContext& c, SimState& st, PhysicsWorld& world, int shelf) {
  const Shelf& sh = c.s.shelves[shelf];
  const int type = sh.shelf_type;
  for (auto& sb : st.shelf_cargo[shelf]) {
    if (!sb.body.valid())
      sb.body = world.add_dynamic_box(c.cargo_size[type], c.s.shelf_types[type].good_mass,
                                      cargo_slot_position(c, shelf, sb.slot), deg_to_rad(sh.yaw), true);
    world.materialise(sb.body);
  }
}

}  // namespace wire::engine
