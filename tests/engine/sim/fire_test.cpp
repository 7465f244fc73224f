// The fire field against its laws: t-squared growth, exponential decay under
// suppression, spread across aisles by radiant heat.
#include "engine/sim/fire.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/sim/cargo.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

// One episode's constant and changing parts for calling the fire functions.
struct Field {
  Scenario s;
  Layout L;
  SimContext c;
  SimState st;
  PhysicsWorld world{PhysicsSettings{}};

  explicit Field(const std::string& text) : s(test::parse(text)), L(derive_layout(s)), c(s, L) {
    world.add_floor(s.floor.size);
    build_shelves(c, st, world);
    st.node_loss.assign(L.gp.nodes.size(), 0);
    init_fire(c, st);
  }
  size_t cell_at(Vec2 p) const {
    int x, y;
    L.raster.grid.cell_of(p, x, y);
    return L.raster.grid.index(x, y);
  }
  void step(double dt) { step_fire(c, st, world, dt, scratch); }
  SimScratch scratch;
};

std::string two_shelves(double gap, double spread, const std::string& growth = "fast") {
  // Two shelves facing each other across an aisle `gap` wide.
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(floor: {size: [30, 20]}
shelves:
  - {id: s1, pos: [10, 8], size: [4, 1, 2.4], levels: 4, goods_per_level: 8, good_mass: 20}
  - {id: s2, pos: [10, %.3f], size: [4, 1, 2.4], levels: 4, goods_per_level: 8, good_mass: 20}
stations:
  - {id: in, kind: inbound, pos: [2, 18]}
  - {id: out, kind: outbound, pos: [28, 2]}
  - {id: depot, kind: depot, pos: [2, 2]}
fire: {growth: %s, spread_scale: %g, peak_hrr: 3000}
)",
                8 + 1 + gap, growth.c_str(), spread);
  return test::scenario_with(buf);
}

TEST(Fire, OpenFloorIgnitionFollowsAlphaTSquared) {
  for (const char* growth : {"slow", "medium", "fast", "ultrafast"}) {
    Field f(two_shelves(8, 1.0, growth));
    const double alpha = f.s.fire.alpha;
    const int cl = ignite(f.c, f.st, f.cell_at({25, 15}), 5e6);  // open floor, plenty of fuel
    const double dt = 0.25;
    for (int i = 1; i <= 4 * 600; ++i) {
      f.step(dt);
      const double t = i * dt;
      const double expected = std::min(alpha * t * t, f.s.fire.peak_hrr);
      const double q = f.st.fire.clusters[cl].hrr;
      ASSERT_NEAR(q, expected, 0.05 * expected + 1e-9) << growth << " at t = " << t;
    }
  }
}

TEST(Fire, FuelRunningOutEndsTheFire) {
  Field f(two_shelves(8, 1.0));
  const size_t cell = f.cell_at({25, 15});
  const int cl = ignite(f.c, f.st, cell, 20000);  // 20 MJ
  double burnt = 0;
  for (int i = 0; i < 4 * 600 && f.st.fire.clusters[cl].alive; ++i) {
    burnt += f.st.fire.clusters[cl].hrr * 0.25;
    f.step(0.25);
  }
  EXPECT_FALSE(f.st.fire.clusters[cl].alive);
  EXPECT_LE(f.st.fire.fuel[cell], 1e-3);
}

TEST(Fire, SuppressionDecaysAsExpMinusTOverTau) {
  Field f(two_shelves(8, 1.0));
  const int cl = ignite(f.c, f.st, f.cell_at({25, 15}), 5e6);
  for (int i = 0; i < 4 * 200; ++i) f.step(0.25);
  const double q0 = f.st.fire.clusters[cl].hrr;
  ASSERT_GT(q0, 100);
  const double tau = f.s.fire.suppression_tau;
  for (int i = 1; i <= 4 * 60; ++i) {
    f.st.fire.clusters[cl].spray_seconds = 0.25;  // one responder spraying for the update
    f.step(0.25);
    const double t = i * 0.25, expected = q0 * std::exp(-t / tau);
    if (expected < 2) break;
    ASSERT_NEAR(f.st.fire.clusters[cl].hrr, expected, 0.05 * expected) << "t = " << t;
  }
  // Two responders: twice the rate.
  Field g(two_shelves(8, 1.0));
  const int c2 = ignite(g.c, g.st, g.cell_at({25, 15}), 5e6);
  for (int i = 0; i < 4 * 200; ++i) g.step(0.25);
  const double q2 = g.st.fire.clusters[c2].hrr;
  for (int i = 0; i < 40; ++i) {
    g.st.fire.clusters[c2].spray_seconds = 2 * 0.25;
    g.step(0.25);
  }
  EXPECT_NEAR(g.st.fire.clusters[c2].hrr, q2 * std::exp(-2 * 10.0 / tau), 0.05 * q2 * std::exp(-20 / tau));
}

TEST(Fire, SuppressedToNothingTheFireIsOut) {
  Field f(two_shelves(8, 1.0));
  const int cl = ignite(f.c, f.st, f.cell_at({10, 8}), 0);  // on shelf s1
  for (int i = 0; i < 4 * 60; ++i) f.step(0.25);
  for (int i = 0; i < 4 * 400 && f.st.fire.clusters[cl].alive; ++i) {
    f.st.fire.clusters[cl].spray_seconds = 0.25;
    f.step(0.25);
  }
  EXPECT_FALSE(f.st.fire.clusters[cl].alive);
  EXPECT_TRUE(f.st.fire.burning.empty());
}

bool second_shelf_ignites(double gap, double spread) {
  Field f(two_shelves(gap, spread));
  ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  for (int i = 0; i < 4 * 600; ++i) {
    f.step(0.25);
    for (uint32_t cell : f.st.fire.burning)
      if (f.st.fire.shelf[cell] == 1) return true;
  }
  return false;
}

TEST(Fire, SpreadsAcrossAWideAisleOnlyAtHighSpread) {
  EXPECT_FALSE(second_shelf_ignites(4.0, 0.3));
  EXPECT_TRUE(second_shelf_ignites(4.0, 8.0));
  // A narrow aisle at the default spread does burn across.
  EXPECT_TRUE(second_shelf_ignites(1.2, 1.0));
}

TEST(Fire, BurntGoodsLeaveTheShelfAndCountAsLoss) {
  Field f(two_shelves(8, 1.0, "ultrafast"));
  const int goods = f.st.shelf_goods[0];
  ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  for (int i = 0; i < 4 * 900; ++i) f.step(0.25);
  EXPECT_LT(f.st.shelf_goods[0], goods);
  const int burnt = goods - f.st.shelf_goods[0];
  EXPECT_DOUBLE_EQ(f.st.counters.loss_value, burnt * 100.0);
  EXPECT_DOUBLE_EQ(f.st.node_loss[f.L.gp.shelf_node[0]], burnt * 100.0);
  EXPECT_EQ(f.st.shelf_cargo[0].size(), static_cast<size_t>(f.st.shelf_goods[0]));
}

TEST(Fire, TemperatureNearAFireRises) {
  Field f(two_shelves(8, 1.0));
  ignite(f.c, f.st, f.cell_at({25, 15}), 5e6);
  EXPECT_NEAR(temperature_at(f.c, f.st, {25, 12}), f.c.k.ambient, 1e-9);
  for (int i = 0; i < 4 * 300; ++i) f.step(0.25);
  EXPECT_GT(temperature_at(f.c, f.st, {25, 13}), f.c.k.ambient + 50);
  EXPECT_LT(temperature_at(f.c, f.st, {2, 2}), temperature_at(f.c, f.st, {25, 13}));
}

}  // namespace
}  // namespace wire::engine
