// Geometry errors found without a raster: off the floor, overlapping.
#include "engine/scenario/scenario_check.hpp"

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace wire::engine {
namespace {

using test::expect_input_error;
using test::line_of;
using test::minimal_scenario;

void expect_geometry_error(const std::string& text, const std::string& what, const std::string& at,
                           const std::string& key) {
  const InputError e = expect_input_error([&] { test::parse(text, "g.yaml"); });
  EXPECT_NE(e.message().find(what), std::string::npos) << e.what();
  EXPECT_EQ(e.loc().line, line_of(text, at)) << e.what();
  EXPECT_EQ(e.key(), key) << e.what();
}

TEST(ScenarioCheck, OverlappingShelves) {
  const std::string text = minimal_scenario("shelves:\n  - {id: extra, pos: [5.5, 4.2], size: [1, 1, 2]}\n");
  expect_geometry_error(text, "shelf 'extra' overlaps shelf 'R-0-0'", "- {id: extra", "shelves[0]");
}

TEST(ScenarioCheck, ShelvesPackedSideBySideAreFine) {
  EXPECT_NO_THROW(test::parse(minimal_scenario("shelves:\n  - {id: touch, pos: [11.5, 4], size: [1.4, 1, 2]}\n")));
}

TEST(ScenarioCheck, ObstacleOverlappingAShelfNamesBoth) {
  const std::string text = minimal_scenario("obstacles:\n  - {id: pillar, pos: [7.6, 4.0], size: [0.6, 0.6, 4]}\n");
  const InputError e = expect_input_error([&] { test::parse(text, "g.yaml"); });
  EXPECT_NE(e.message().find("obstacle 'pillar' overlaps shelf 'R-0-2'"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("racks[0] at g.yaml:"), std::string::npos) << e.what();
}

TEST(ScenarioCheck, StationInsideASolid) {
  std::string text = minimal_scenario();
  text.replace(text.find("pos: [18.5, 1.5]"), 16, "pos: [6.3, 4.0]");
  expect_geometry_error(text, "station 'out-1' overlaps shelf", "id: out-1", "stations[1]");
}

TEST(ScenarioCheck, ShelfOffTheFloor) {
  const std::string text = minimal_scenario("shelves:\n  - {id: edge, pos: [19.8, 6], size: [1, 1, 2]}\n");
  expect_geometry_error(text, "shelf 'edge' lies off the floor", "- {id: edge", "shelves[0]");
}

TEST(ScenarioCheck, TurnedShelfOffTheFloor) {
  // 2 m long, turned 90 degrees at 0.8 m from the south wall: it pokes out.
  const std::string text = minimal_scenario("shelves:\n  - {id: turned, pos: [15, 0.8], yaw: 90, size: [2, 0.5, 2]}\n");
  expect_geometry_error(text, "lies off the floor", "- {id: turned", "shelves[0]");
}

TEST(ScenarioCheck, StationOffTheFloor) {
  std::string text = minimal_scenario();
  text.replace(text.find("pos: [1.5, 1.5]"), 15, "pos: [-0.5, 1.5]");
  expect_geometry_error(text, "station 'depot' lies off the floor", "id: depot", "stations[2]");
  // With an explicit footprint, all of it must be on the floor.
  text = minimal_scenario();
  text.replace(text.find("pos: [1.5, 1.5]}"), 16, "pos: [1.5, 1.5], size: [4, 1]}");
  expect_geometry_error(text, "station 'depot' lies off the floor", "id: depot", "stations[2]");
}

TEST(ScenarioCheck, ObstaclesMayReachPastTheFloorsEdge) {
  EXPECT_NO_THROW(test::parse(minimal_scenario("obstacles:\n  - {id: wall, pos: [10, 0], size: [4, 0.4, 3]}\n")));
  const std::string text = minimal_scenario("obstacles:\n  - {id: lost, pos: [30, 5], size: [1, 1, 1]}\n");
  expect_geometry_error(text, "obstacle 'lost' lies off the floor", "- {id: lost", "obstacles[0]");
}

TEST(ScenarioCheck, RackRunningOffTheFloor) {
  std::string text = minimal_scenario();
  text.replace(text.find("cols: 5"), 7, "cols: 15");
  expect_geometry_error(text, "shelf 'R-0-12' lies off the floor", "- id: R", "racks[0]");
}

}  // namespace
}  // namespace wire::engine
