// An AGV's footprint driven and turned against solids: depths by hand.
#include "engine/layout/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/layout/layout.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 10 x 4 m floor with one 1 x 1 m box at [4, 5] x [0, 1], and one at
// [4, 5] x [2.5, 3.5].
struct Floor {
  std::vector<Solid> solids;
  OccupancyRaster r;
  Floor() {
    Solid box;
    box.hull = oriented_rect({4.5, 0.5}, {1.0, 1.0}, 0);
    solids.push_back(box);
    box.hull = oriented_rect({4.5, 3.0}, {1.0, 1.0}, 0);
    solids.push_back(box);
    r = rasterise({10, 4}, 0.25, solids);
  }
};

TEST(FootprintSweep, DepthsOfAFootprintBesideABox) {
  const Floor f;
  const FootprintSweep agv(f.solids, f.r, {10, 4}, {1.0, 0.6}, 0.0);
  // Heading +x at (3.2, 0.5): its front at 3.7, 0.3 m short of the box.
  // (A depth <= 0 says only that nothing is touched.)
  EXPECT_TRUE(agv.at({3.2, 0.5}, 0).clear());
  // At (3.6, 0.5) its front is 0.1 m into the box.
  SweepHit h = agv.at({3.6, 0.5}, 0);
  EXPECT_NEAR(h.depth, 0.1, 1e-9);
  EXPECT_EQ(h.solid, 0);
  // Heading +y beside the box, its half-width 0.3 from x = 3.6 leaves 0.1
  // to the box's face at 4; from x = 3.8, 0.1 m in.
  EXPECT_TRUE(agv.at({3.6, 0.8}, kPi / 2).clear());
  EXPECT_NEAR(agv.at({3.8, 0.8}, kPi / 2).depth, 0.1, 1e-9);
  // Past the floor's edge: at (0.3, 2) heading +x its back is at -0.2.
  h = agv.at({0.3, 2.0}, 0);
  EXPECT_NEAR(h.depth, 0.2, 1e-9);
  EXPECT_EQ(h.solid, -1);
  // A margin grows the footprint on every side.
  const FootprintSweep kept(f.solids, f.r, {10, 4}, {1.0, 0.6}, 0.05);
  EXPECT_NEAR(kept.at({3.6, 0.5}, 0).depth, 0.15, 1e-9);
  EXPECT_FALSE(kept.at({3.47, 0.5}, 0).clear());
}

TEST(FootprintSweep, DrivingTakesTheWorstPlaceOnTheWay) {
  const Floor f;
  const FootprintSweep agv(f.solids, f.r, {10, 4}, {1.0, 0.6}, 0.0);
  // Along y = 1.5 past the box's top face at 1: the half-width 0.3 leaves 0.2.
  EXPECT_TRUE(agv.drive({1, 1.5}, {8, 1.5}).clear());
  // Along y = 1.2 it grazes the box by 0.1 somewhere over it.
  const SweepHit h = agv.drive({1, 1.2}, {8, 1.2});
  EXPECT_NEAR(h.depth, 0.1, 1e-9);
  EXPECT_GT(h.at.x, 3.4);
  EXPECT_LT(h.at.x, 5.6);
}

TEST(FootprintSweep, TurningInPlaceNeedsTheCircumscribedRadius) {
  const Floor f;
  const FootprintSweep agv(f.solids, f.r, {10, 4}, {1.0, 0.6}, 0.0);
  // At (3.45, 3) heading +x the front is at 3.95: 5 cm short of the upper
  // box; heading +y it is 0.6 wide: clear too...
  const Vec2 p{3.45, 3.0};
  EXPECT_TRUE(agv.at(p, 0).clear());
  EXPECT_TRUE(agv.at(p, kPi / 2).clear());
  // ...but turning from one to the other swings a corner out to the
  // circumscribed radius, hypot(0.5, 0.3) = 0.583 m: 3.45 + 0.583 - 4 = 0.033 m in
  // (sampled every 3 degrees: within 2 mm).
  const double r = std::hypot(0.5, 0.3);
  EXPECT_NEAR(agv.turn(p, 0, kPi / 2).depth, 3.45 + r - 4.0, 2e-3);
  // Turning half round is no turn: the footprint is the same and the AGV
  // backs out. From +x to 170 degrees it turns 10 degrees, not 170.
  EXPECT_NEAR(agv.turn(p, 0, kPi).depth, agv.at(p, 0).depth, 1e-12);
  EXPECT_NEAR(agv.turn(p, 0, 170 * kPi / 180).depth, agv.turn(p, 0, -10 * kPi / 180).depth, 1e-12);
  EXPECT_NEAR(heading({0, 0}, {0, 1}), kPi / 2, 1e-12);
}

// The case: 3.0 x 0.6 m AGVs fit layout A's aisles side by side but
// stick out past the floor at its stations and through racks where they
// turn: refused, naming the fleet's size and the narrowest place.
TEST(FleetFits, LongAgvsAreRefusedNamingTheNarrowestPlace) {
  std::string text = test::slurp(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const auto at = text.find("  size: [0.9, 0.7, 0.35]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 24, "  size: [3.0, 0.6, 0.35]");
  const auto mesh = text.find("  mesh: ../assets/agv.obj\n");
  ASSERT_NE(mesh, std::string::npos);
  text.erase(mesh, 26);
  const Scenario s = test::parse(text, test::repo_path("scenarios/layout-a-3x6.yaml"));
  try {
    derive_layout(s);
    FAIL() << "3.0 m AGVs were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "fleet.size");
    EXPECT_GT(e.loc().line, 0);
    EXPECT_NE(e.message().find("AGVs of 3 x 0.6 m cannot "), std::string::npos) << e.message();
    EXPECT_NE(e.message().find(") they would overlap "), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("the narrowest of"), std::string::npos) << e.message();
  }
  // A little longer than shipped still fits (its lanes become one where two do not).
  std::string longer = test::slurp(test::repo_path("scenarios/layout-a-3x6.yaml"));
  longer.replace(longer.find("  size: [0.9, 0.7, 0.35]"), 24, "  size: [1.3, 0.7, 0.35]");
  longer.erase(longer.find("  mesh: ../assets/agv.obj\n"), 26);
  EXPECT_NO_THROW(derive_layout(test::parse(longer, test::repo_path("scenarios/layout-a-3x6.yaml"))));
}

}  // namespace
}  // namespace wire::engine
