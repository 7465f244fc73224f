// Reachability: what derive_layout refuses, and where it says so.
#include "engine/layout/layout.hpp"

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace wire::engine {
namespace {

using test::expect_input_error;
using test::line_of;
using test::minimal_scenario;

InputError derive_error(const std::string& text) {
  return expect_input_error([&] { derive_layout(test::parse(text, "r.yaml")); });
}

TEST(Layout, MinimalScenarioDerives) {
  const Scenario s = test::parse(minimal_scenario());
  const Layout L = derive_layout(s);
  EXPECT_EQ(L.solids.size(), 10u);
  EXPECT_EQ(L.raster.grid.nx, 80);
  EXPECT_DOUBLE_EQ(L.agv_half_width, 0.35);
  EXPECT_EQ(L.responder_reachable.size(), L.gp.nodes.size());
}

TEST(Layout, StationWalledOffFromTheOthers) {
  // A box of obstacles around the inbound station.
  const std::string text = minimal_scenario(
      "obstacles:\n  - {id: w1, pos: [1.5, 9.0], size: [3, 0.4, 2]}\n  - {id: w2, pos: [3.2, 10.6], size: [0.4, 2.8, 2]}\n");
  const InputError e = derive_error(text);
  EXPECT_NE(e.message().find("station 'in-1' cannot be reached by an AGV"), std::string::npos) << e.what();
  EXPECT_EQ(e.key(), "stations[0]");
  EXPECT_EQ(e.loc().line, line_of(text, "id: in-1"));
}

TEST(Layout, StationWithNoRoomForAnAgv) {
  // A 1 x 1 m niche between obstacles, narrower than the AGV needs.
  std::string text = minimal_scenario(
      "obstacles:\n  - {id: a, pos: [16.6, 1.5], size: [1.2, 3, 2]}\n  - {id: b, pos: [18.5, 3.5], size: [3, 1, 2]}\n"
      "  - {id: c, pos: [19.8, 1.5], size: [0.4, 3, 2]}\n");
  text.replace(text.find("pos: [18.5, 1.5]"), 16, "pos: [18.6, 1.5]");
  const InputError e = derive_error(text);
  EXPECT_NE(e.message().find("station 'out-1'"), std::string::npos) << e.what();
  EXPECT_EQ(e.key(), "stations[1]");
}

TEST(Layout, ShelfWithNoReachableFace) {
  // A shelf boxed in by four obstacles 0.1 m away.
  const std::string text = minimal_scenario(
      "shelves:\n  - {id: boxed, pos: [15, 8], size: [1, 1, 2]}\n"
      "obstacles:\n"
      "  - {id: n, pos: [15, 8.8], size: [1.8, 0.4, 2]}\n  - {id: s, pos: [15, 7.2], size: [1.8, 0.4, 2]}\n"
      "  - {id: e, pos: [15.8, 8], size: [0.4, 1.2, 2]}\n  - {id: w, pos: [14.2, 8], size: [0.4, 1.2, 2]}\n");
  const InputError e = derive_error(text);
  EXPECT_NE(e.message().find("shelf 'boxed' has no face an AGV can reach"), std::string::npos) << e.what();
  EXPECT_EQ(e.key(), "shelves[0]");
  EXPECT_EQ(e.loc().line, line_of(text, "- {id: boxed"));
}

TEST(Layout, ResponderTooLargeForTheDepot) {
  const InputError e = derive_error(minimal_scenario("responders: {size: [3, 3, 1]}\n"));
  EXPECT_EQ(e.key(), "responders.size");
  EXPECT_NE(e.message().find("do not fit at depot 'depot'"), std::string::npos) << e.what();
}

TEST(Layout, ResponderLargerThanEveryWayToTheShelves) {
  // A wall splits the floor; the shelves lie beyond a 1.6 m gap that AGVs
  // (0.7 m) and default responders (0.8 m) pass and 1.4 m responders do not.
  const std::string text = test::scenario_with(R"(floor: {size: [20, 12]}
shelves:
  - {id: s1, pos: [15, 6], size: [1.2, 1, 2]}
obstacles:
  - {id: wall, pos: [10, 5.2], size: [0.4, 10.4, 3]}
stations:
  - {id: in, kind: inbound, pos: [1.5, 10.5]}
  - {id: out, kind: outbound, pos: [1.5, 6]}
  - {id: depot, kind: depot, pos: [1.5, 1.5]}
responders: {size: [1.4, 1.4, 1]}
)");
  const InputError e = derive_error(text);
  EXPECT_EQ(e.key(), "responders.size");
  EXPECT_EQ(e.loc().line, line_of(text, "responders:"));
  EXPECT_NE(e.message().find("cannot reach any shelf"), std::string::npos) << e.what();
  EXPECT_NO_THROW(derive_layout(test::parse(text.substr(0, text.find("responders:")))));
}

TEST(Layout, ShelvesResponderCannotReachAreAWarning) {
  // 2.4 m responders pass the outer ways but not the 2.5 m inner aisle, where
  // every shelf of the minimal rack has its access node: legal, self-defeating.
  const std::string text = minimal_scenario("responders: {size: [2.4, 2.4, 1]}\n");
  const Layout L = derive_layout(test::parse(text));
  ASSERT_EQ(L.warnings.size(), 1u);
  EXPECT_EQ(L.warnings[0].key, "responders.size");
  EXPECT_EQ(L.warnings[0].loc.line, line_of(text, "responders:"));
  EXPECT_NE(L.warnings[0].message.find("cannot reach the access nodes of 10 of 10 shelves"), std::string::npos)
      << to_string(L.warnings[0]);
  EXPECT_TRUE(derive_layout(test::parse(minimal_scenario())).warnings.empty());
}

TEST(Layout, AgvWiderThanTheAislesLeavesShelvesUnreachable) {
  // 2.4 m wide AGVs cannot use 2.5 m aisles on a 0.25 m raster: the inner faces
  // close, but each shelf still has an outer face.
  const Scenario s = test::parse(minimal_scenario("fleet: {size: [2.4, 2.4, 0.5]}\nresponders: {size: [0.5, 0.5, 0.5]}\n"));
  const std::vector<Solid> solids = build_solids(s);
  const OccupancyRaster r = rasterise(s.floor.size, s.floor.raster, solids);
  std::vector<uint8_t> agv_free;
  const OperationGraph gp = build_operation_graph(s, solids, r, agv_free);
  for (const ShelfAccess& a : gp.access) {
    const Shelf& sh = s.shelves[a.shelf];
    EXPECT_FALSE(sh.row == 0 && a.face == Face::pos_y) << sh.id << " inner face used";
    EXPECT_FALSE(sh.row == 1 && a.face == Face::neg_y) << sh.id << " inner face used";
  }
  // Their length does not fit the stations by the floor's edge: the layout
  // is refused, naming the fleet's size and the narrowest place.
  try {
    derive_layout(s);
    FAIL() << "2.4 m AGVs were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "fleet.size");
    EXPECT_NE(e.message().find("AGVs of 2.4 x 2.4 m cannot reach station"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("the floor's edge by"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace wire::engine
