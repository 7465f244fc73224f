// The fire field against its laws, at the real update rate (4 Hz, heating at
// 1 Hz): each package's t-squared growth and fuel-limited decay, a fire's HRR
// as the sum of its packages', exponential decay under suppression, radiant
// flux against hand-computed values and capped, spread up a shelf, along a
// row and across aisles, goods lost to burning and heat, and loss that falls
// as the response comes sooner.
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
    build_scenery(c, world);
    stock_shelves(c, st);
    st.node_loss.assign(L.gp.nodes.size(), 0);
    init_fire(c, st);
  }
  size_t cell_at(Vec2 p) const {
    int x, y;
    L.raster.grid.cell_of(p, x, y);
    return L.raster.grid.index(x, y);
  }
  void step(double dt) {
    st.time += dt;
    step_fire(c, st, world, dt, scratch);
  }
  // Packages of shelf s burning now.
  int burning_levels(int s) const {
    int n = 0;
    for (int k = st.fire.shelf_package[s]; k < st.fire.shelf_package[s + 1]; ++k) n += st.fire.packages[k].cluster >= 0;
    return n;
  }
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
      ASSERT_NEAR(q, expected, 1e-6 * expected + 1e-9) << growth << " at t = " << t;
    }
  }
}

TEST(Fire, APackageDecaysLinearlyOnceSeventyPercentOfItsFuelIsGone) {
  // 20 MJ on open floor, fast growth. By hand: growth until alpha t^3 / 3 =
  // 0.7 F, then Q falls linearly from Q_d to 0, releasing the last 0.3 F in
  // 2 (0.3 F) / Q_d.
  Field f(two_shelves(8, 1.0));
  const double F = 20000, a = f.s.fire.alpha;
  const double t_d = std::cbrt(3 * 0.7 * F / a), q_d = a * t_d * t_d, t_end = t_d + 2 * 0.3 * F / q_d;
  const size_t cell = f.cell_at({25, 15});
  const int cl = ignite(f.c, f.st, cell, F);
  double end = 0, released = 0;
  for (int i = 1; i <= 4 * 600 && f.st.fire.clusters[cl].alive; ++i) {
    f.step(0.25);
    released += f.st.fire.clusters[cl].hrr * 0.25;
    const double t = i * 0.25;
    if (t > t_d + 1 && t < t_end - 1) {  // halfway down the line at the decay's midpoint
      const double expected = q_d * (1 - (t - t_d) / (t_end - t_d));
      ASSERT_NEAR(f.st.fire.clusters[cl].hrr, expected, 0.03 * q_d) << "t = " << t;
    }
    end = t;
  }
  EXPECT_FALSE(f.st.fire.clusters[cl].alive);
  EXPECT_NEAR(end, t_end, 1.0);
  EXPECT_NEAR(released, F, 0.01 * F);
  EXPECT_LE(f.st.fire.fuel[cell], 1e-3);
}

TEST(Fire, AFiresHeatReleaseIsTheSumOfItsPackages) {
  Field f(two_shelves(8, 1.0, "ultrafast"));
  const int cl = ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  const double a = f.s.fire.alpha, peak = f.s.fire.peak_hrr;
  int most = 0;
  for (int i = 0; i < 4 * 240; ++i) {
    f.step(0.25);
    double expected = 0;
    for (const FuelPackage& p : f.st.fire.packages)
      if (p.cluster == cl) expected += std::min(a * (f.st.time - p.ignited_at) * (f.st.time - p.ignited_at), peak);
    ASSERT_NEAR(f.st.fire.clusters[cl].hrr, expected, 1e-6 * expected + 1e-9) << "t = " << f.st.time;
    most = std::max(most, f.st.fire.clusters[cl].packages);
  }
  EXPECT_GE(most, 3) << "the fire climbed the shelf";
  EXPECT_GT(f.st.fire.clusters[cl].hrr, 1.5 * peak) << "and the fire is more than one package";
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
    ASSERT_NEAR(f.st.fire.clusters[cl].hrr, expected, 1e-6 * expected) << "t = " << t;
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
  EXPECT_NEAR(g.st.fire.clusters[c2].hrr, q2 * std::exp(-2 * 10.0 / tau), 1e-6 * q2);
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

TEST(Fire, RadiantFluxMatchesAHandComputedPointSourceAndIsCapped) {
  Field f(two_shelves(8, 1.0));
  FuelPackage src;  // 2 m x 2 m, 1 m high, burning at 1 MW
  src.centre = {20, 10};
  src.half = {1, 1};
  src.height = 1;
  src.cluster = 0;
  src.hrr = 1000;
  src.flame = std::max(flame_height(src.hrr, 2.256758), src.height);  // kept by step_fire for burning packages
  // By hand: D = sqrt(4 * 4 / pi) = 2.2568 m; flame height 0.235 Q^0.4 -
  // 1.02 D = 3.72466 - 2.30189 = 1.42261 m, its centre 0.71130 m up. A target
  // 5 m from the centre, 0.5 m up: the flame's centre lies D/2 behind the near
  // face, 4 + 1.12838 = 5.12838 m away, 0.21130 m above: R^2 = 26.34492, and
  // q = 0.35 * 1000 / (4 pi R^2) = 1.05722 kW/m^2.
  EXPECT_NEAR(flame_height(1000, 2.256758), 1.42261, 1e-5);
  EXPECT_NEAR(package_flux(f.c, src, {25, 10}, 0.5), 1.05722, 1e-4);
  // No flux exceeds a black flame's emissive power, sigma (800 + 273.15)^4 =
  // 75.20 kW/m^2, whatever spread_scale multiplies it by, and no target gets
  // hotter than the flame.
  EXPECT_NEAR(flame_emissive_power(f.c), 75.20, 0.01);
  Field hot(two_shelves(8, 20.0));
  const int cl = ignite(hot.c, hot.st, hot.cell_at({25, 15}), 5e6);
  for (int i = 0; i < 4 * 300; ++i) hot.step(0.25);
  ASSERT_GE(hot.st.fire.clusters[cl].hrr, 2999);
  EXPECT_GT(20.0 * package_flux(hot.c, hot.st.fire.packages.back(), {25.5, 15}, hot.c.k.target_height), 100);
  EXPECT_NEAR(flux_at(hot.c, hot.st, {25.5, 15}), 75.20, 0.01);
  EXPECT_LT(temperature_at(hot.c, hot.st, {25.5, 15}), hot.c.k.flame_temperature);
}

TEST(Fire, ASurfaceSettlesWhereConvectionAndReradiationCarryOffItsFlux) {
  Field f(two_shelves(8, 1.0));
  const double sigma = 5.670374e-11, Ta = f.c.k.ambient + 273.15;
  for (double q : {0.0, 1.0, 9.9, 20.0, 75.2}) {
    const double T = surface_temperature(f.c, q) + 273.15;
    EXPECT_NEAR(f.c.k.convection * (T - Ta) + sigma * (std::pow(T, 4) - std::pow(Ta, 4)), q, 1e-6) << q;
  }
  // About 10 kW/m^2, the critical flux of cellulosic goods, holds a surface at
  // the default ignition temperature.
  EXPECT_NEAR(surface_temperature(f.c, 9.9), 300, 5);
}

// A row of shelves 0.1 m apart along x; the fire starts on the first.
std::string shelf_row(const std::string& growth) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(floor: {size: [30, 20]}
shelves:
  - {id: s1, pos: [10, 8], size: [2, 1, 2.4], levels: 4, goods_per_level: 4, good_mass: 10}
  - {id: s2, pos: [12.1, 8], size: [2, 1, 2.4], levels: 4, goods_per_level: 4, good_mass: 10}
  - {id: s3, pos: [14.2, 8], size: [2, 1, 2.4], levels: 4, goods_per_level: 4, good_mass: 10}
stations:
  - {id: in, kind: inbound, pos: [2, 18]}
  - {id: out, kind: outbound, pos: [28, 2]}
  - {id: depot, kind: depot, pos: [2, 2]}
fire: {growth: %s}
)",
                growth.c_str());
  return test::scenario_with(buf);
}

TEST(Fire, AFastFireClimbsItsShelfAndReachesTheNextWithinMinutes) {
  Field f(shelf_row("fast"));
  ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  double upper = -1, next = -1;
  for (int i = 0; i < 4 * 600 && next < 0; ++i) {
    f.step(0.25);
    if (upper < 0 && f.burning_levels(0) >= 2) upper = f.st.time;
    if (next < 0 && f.burning_levels(1) >= 1) next = f.st.time;
  }
  ASSERT_GT(upper, 0);
  ASSERT_GT(next, 0);
  EXPECT_LT(upper, next);
  EXPECT_LT(upper, 180) << "the level above catches within three minutes";
  EXPECT_LT(next, 300) << "the neighbour within five";
  EXPECT_GT(upper, 30) << "but not at once";
}

bool second_shelf_ignites(double gap, double spread) {
  Field f(two_shelves(gap, spread));
  ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  for (int i = 0; i < 4 * 900; ++i) {
    f.step(0.25);
    if (f.burning_levels(1) > 0) return true;
  }
  return false;
}

TEST(Fire, SpreadsAcrossAnAisleOnlyWhenNarrowOrAtHighSpread) {
  EXPECT_FALSE(second_shelf_ignites(6.0, 1.0));
  EXPECT_TRUE(second_shelf_ignites(6.0, 8.0));
  EXPECT_TRUE(second_shelf_ignites(1.2, 1.0));
  EXPECT_FALSE(second_shelf_ignites(1.2, 0.05));
}

TEST(Fire, BurntAndHeatDamagedGoodsCountAsLoss) {
  Field f(two_shelves(8, 1.0, "ultrafast"));
  const int goods = f.st.shelf_goods[0];
  ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  bool damaged_before_burning = false;
  for (int i = 0; i < 4 * 900; ++i) {
    f.step(0.25);
    for (const FuelPackage& p : f.st.fire.packages)
      damaged_before_burning |= p.shelf == 0 && p.cluster < 0 && p.lost_present > 0;
  }
  EXPECT_TRUE(damaged_before_burning) << "heat past damage_temperature costs goods not yet alight";
  const int burnt = goods - f.st.shelf_goods[0];
  EXPECT_GT(burnt, 0);
  int damaged = 0;
  for (const FuelPackage& p : f.st.fire.packages)
    if (p.shelf == 0) damaged += p.lost_present;
  EXPECT_DOUBLE_EQ(f.st.node_loss[f.L.gp.shelf_node[0]], (burnt + damaged) * 100.0);
  double total = 0;
  for (double v : f.st.node_loss) total += v;
  EXPECT_DOUBLE_EQ(f.st.counters.loss_value, total);
  EXPECT_EQ(f.st.shelf_cargo[0].size(), static_cast<size_t>(f.st.shelf_goods[0]));
}

TEST(Fire, PuttingALevelOutSavesWhatIsLeftOnIt) {
  Field f(two_shelves(8, 1.0, "ultrafast"));
  const int cl = ignite(f.c, f.st, f.cell_at({10, 8}), 0);
  while (f.st.fire.clusters[cl].hrr < 300) f.step(0.25);
  for (int i = 0; i < 4 * 400 && f.st.fire.clusters[cl].alive; ++i) {
    f.st.fire.clusters[cl].spray_seconds = 3 * 0.25;
    f.step(0.25);
  }
  ASSERT_FALSE(f.st.fire.clusters[cl].alive);
  EXPECT_TRUE(f.st.fire.clusters[cl].put_out);
  const double lost = f.st.counters.loss_value;
  for (int i = 0; i < 4 * 120; ++i) f.step(0.25);
  EXPECT_EQ(f.st.counters.loss_value, lost) << "wet goods are not lost to heat afterwards";
  EXPECT_LT(lost, 32 * 100.0) << "most of the shelf's 32 units are saved";
  for (const FuelPackage& p : f.st.fire.packages) EXPECT_LT(p.temperature, f.c.k.damage_temperature);
}

// Loss 300 s after a burning AGV stops in the aisle beside a shelf row, with
// two responders spraying from `delay` s on (never when negative).
double loss_after_response(double delay) {
  Field f(shelf_row("fast"));
  const int cl = ignite(f.c, f.st, f.cell_at({12.1, 9.0}), 300000);
  for (int i = 0; i < 4 * 300; ++i) {
    if (delay >= 0 && f.st.time >= delay && f.st.fire.clusters[cl].alive) f.st.fire.clusters[cl].spray_seconds = 2 * 0.25;
    for (FireCluster& k : f.st.fire.clusters)  // and every fire it set
      if (delay >= 0 && f.st.time >= delay && k.alive) k.spray_seconds = 2 * 0.25;
    f.step(0.25);
  }
  return f.st.counters.loss_value;
}

TEST(Fire, LossFallsAsTheResponseComesSooner) {
  const double never = loss_after_response(-1);
  EXPECT_GE(never, 0.25 * 48 * 100) << "unattended, a quarter of the row's goods is lost";
  double last = never;
  for (double delay : {240.0, 180.0, 120.0, 90.0, 60.0, 30.0, 10.0}) {
    const double l = loss_after_response(delay);
    EXPECT_LE(l, last) << "responding at " << delay << " s";
    last = l;
  }
  EXPECT_LT(last, 0.1 * never);
  EXPECT_LT(loss_after_response(60.0), loss_after_response(180.0));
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
