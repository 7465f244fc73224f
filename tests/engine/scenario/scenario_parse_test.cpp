// SCENARIO_FORMAT v1 parsing: documented defaults, and a located error (file,
// line, column, key) for every kind of bad input.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

using test::expect_input_error;
using test::line_of;
using test::minimal_scenario;
using test::parse;
using test::scenario_with;

// Expects `text` to fail with a message containing `what`, at the line holding
// `at` (and its key path, when given).
void expect_error(const std::string& text, const std::string& what, const std::string& at,
                  const std::string& key = "") {
  const InputError e = expect_input_error([&] { parse(text, "s.yaml"); });
  EXPECT_NE(e.message().find(what), std::string::npos) << "message: " << e.what();
  EXPECT_EQ(e.loc().file, "s.yaml");
  if (!at.empty()) {
    EXPECT_EQ(e.loc().line, line_of(text, at)) << e.what();
  }
  EXPECT_GT(e.loc().column, 0) << e.what();
  if (!key.empty()) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(ScenarioParse, DefaultsAreTheDocumentedOnes) {
  const Scenario s = parse(minimal_scenario());
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.seed, 0u);
  EXPECT_DOUBLE_EQ(s.floor.raster, 0.25);
  EXPECT_EQ(s.fleet.count, 10);
  EXPECT_EQ(s.fleet.size, (Vec3{0.9, 0.7, 0.35}));
  EXPECT_DOUBLE_EQ(s.fleet.max_speed, 1.5);
  EXPECT_EQ(s.responders.count, 3);
  EXPECT_EQ(s.responders.size, (Vec3{0.8, 0.8, 0.6}));
  EXPECT_DOUBLE_EQ(s.responders.max_speed, 2.0);
  EXPECT_DOUBLE_EQ(s.responders.safe_distance, 1.0);
  EXPECT_EQ(s.responders.carry_capacity, 2);
  EXPECT_DOUBLE_EQ(s.responders.extinguishant, 60);
  EXPECT_EQ(s.operations.count, 40);
  EXPECT_DOUBLE_EQ(s.operations.inbound_share, 0.5);
  EXPECT_EQ(s.operations.goods, (std::array<int, 2>{1, 4}));
  EXPECT_EQ(s.operations.release, (std::array<double, 2>{0, 240}));
  EXPECT_EQ(s.operations.deadline_slack, (std::array<double, 2>{1.5, 3.0}));
  EXPECT_EQ(s.incidents.count, 6);
  EXPECT_EQ(s.incidents.weights, (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(s.incidents.onset, (std::array<double, 2>{10, 180}));
  EXPECT_DOUBLE_EQ(s.incidents.response_time, 20);
  EXPECT_EQ(s.incidents.severity[2].alpha, (std::array<double, 3>{0.0, 0.2, -0.5}));
  EXPECT_EQ(s.incidents.severity[0].beta[2], (std::array<double, 3>{0.5, 0.2, 0.4}));
  EXPECT_EQ(s.fire.growth, "fast");
  EXPECT_DOUBLE_EQ(s.fire.alpha, 0.04688);
  EXPECT_DOUBLE_EQ(s.fire.peak_hrr, 3000);
  EXPECT_DOUBLE_EQ(s.fire.ignition_temperature, 300);
  EXPECT_DOUBLE_EQ(s.fire.spread_scale, 1.0);
  EXPECT_DOUBLE_EQ(s.fire.suppression_tau, 20);
  EXPECT_DOUBLE_EQ(s.episode.duration, 300);
  EXPECT_DOUBLE_EQ(s.episode.decision_interval, 1.0);
  EXPECT_DOUBLE_EQ(s.episode.physics_rate, 60);
  EXPECT_DOUBLE_EQ(s.reward.alpha, 1.0);
  EXPECT_DOUBLE_EQ(s.reward.beta, 0.5);
  EXPECT_DOUBLE_EQ(s.reward.gamma, 0.8);
  EXPECT_DOUBLE_EQ(s.reward.r_s, 10);
  EXPECT_DOUBLE_EQ(s.reward.r_w, 2);
  ASSERT_EQ(s.shelf_types.size(), 1u);
  EXPECT_EQ(s.shelf_types[0].levels, 3);
  EXPECT_EQ(s.shelf_types[0].goods_per_level, 4);
  EXPECT_DOUBLE_EQ(s.shelf_types[0].good_mass, 8);
  EXPECT_DOUBLE_EQ(s.shelf_types[0].good_value, 100);
}

TEST(ScenarioParse, RacksExpandIntoShelvesRowByRow) {
  const Scenario s = parse(minimal_scenario());
  ASSERT_EQ(s.shelves.size(), 10u);
  EXPECT_EQ(s.shelves[0].id, "R-0-0");
  EXPECT_EQ(s.shelves[6].id, "R-1-1");
  EXPECT_NEAR(s.shelves[6].pos.x, 5 + 1.3, 1e-12);
  EXPECT_NEAR(s.shelves[6].pos.y, 4 + 3.5, 1e-12);
  EXPECT_EQ(s.total_goods(), 120);
}

TEST(ScenarioParse, RackYawTurnsTheBlockAboutItsOrigin) {
  const Scenario s = parse(scenario_with(R"(floor: {size: [20, 20]}
racks:
  - {id: R, origin: [10, 5], rows: 2, cols: 3, spacing: [1.3, 3.5], yaw: 90, shelf: {size: [1.2, 1.0, 2]}}
stations:
  - {id: i, kind: inbound, pos: [1.5, 18.5]}
  - {id: o, kind: outbound, pos: [18.5, 1.5]}
  - {id: d, kind: depot, pos: [1.5, 1.5]}
)"));
  // col 2 of row 1: local (2.6, 3.5) turned by 90 degrees is (-3.5, 2.6).
  const Shelf& sh = s.shelves[5];
  EXPECT_EQ(sh.id, "R-1-2");
  EXPECT_NEAR(sh.pos.x, 10 - 3.5, 1e-9);
  EXPECT_NEAR(sh.pos.y, 5 + 2.6, 1e-9);
  EXPECT_DOUBLE_EQ(sh.yaw, 90);
}

TEST(ScenarioParse, NamedIncidentTypesReplaceTheDefaultMix) {
  const Scenario s = parse(minimal_scenario("incidents: {types: {fire: 2}}\n"));
  EXPECT_EQ(s.incidents.weights, (std::array<double, 3>{0, 0, 2}));
}

TEST(ScenarioParse, FireGrowthClassesAndNumbers) {
  EXPECT_DOUBLE_EQ(parse(minimal_scenario("fire: {growth: slow}\n")).fire.alpha, 0.00293);
  EXPECT_DOUBLE_EQ(parse(minimal_scenario("fire: {growth: medium}\n")).fire.alpha, 0.01172);
  EXPECT_DOUBLE_EQ(parse(minimal_scenario("fire: {growth: ultrafast}\n")).fire.alpha, 0.1876);
  const Scenario s = parse(minimal_scenario("fire: {growth: 0.02}\n"));
  EXPECT_EQ(s.fire.growth, "custom");
  EXPECT_DOUBLE_EQ(s.fire.alpha, 0.02);
  const std::string bad = minimal_scenario("fire: {growth: blazing}\n");
  expect_error(bad, "expected slow, medium, fast, ultrafast or a number", "growth", "fire.growth");
}

TEST(ScenarioParse, SeverityOverridesOnlyWhatIsGiven) {
  const Scenario s = parse(minimal_scenario("incidents:\n  severity:\n    fire: {alpha: [0, 1, 2]}\n"));
  EXPECT_EQ(s.incidents.severity[2].alpha, (std::array<double, 3>{0, 1, 2}));
  EXPECT_EQ(s.incidents.severity[2].beta[1], (std::array<double, 3>{0.2, 0.2, 0.5}));
  EXPECT_EQ(s.incidents.severity[0].alpha, (std::array<double, 3>{0.0, -0.4, -1.2}));
}

TEST(ScenarioParse, UnknownKeySuggestsTheNearestOne) {
  const std::string text = replace(minimal_scenario(), "    rows: 2", "    rowz: 2");
  expect_error(text, "unknown key 'rowz'; did you mean 'rows'?", "rowz", "racks[0].rowz");
}

TEST(ScenarioParse, UnknownTopLevelKey) {
  const std::string text = minimal_scenario("lighting: {sun: true}\n");
  expect_error(text, "unknown key 'lighting'", "lighting", "lighting");
}

TEST(ScenarioParse, WrongTypes) {
  expect_error(replace(minimal_scenario(), "rows: 2", "rows: two"), "expected an integer, got 'two'", "rows: two",
               "racks[0].rows");
  expect_error(replace(minimal_scenario(), "rows: 2", "rows: 2.5"), "expected an integer", "rows: 2.5");
  expect_error(replace(minimal_scenario(), "size: [20, 12]", "size: 20"), "expected a sequence of 2 numbers",
               "size: 20", "floor.size");
  expect_error(replace(minimal_scenario(), "size: [20, 12]", "size: [20, \"12\"]"),
               "expected a number, got the quoted string '12'", "size: [20", "floor.size[1]");
  expect_error(replace(minimal_scenario(), "size: [20, 12]", "size: [20, 12, 3]"), "got 3 entries", "size: [20");
  const std::string no_list = minimal_scenario().substr(0, minimal_scenario().find("stations:")) + "stations: many\n";
  expect_error(no_list, "expected a sequence", "stations:", "stations");
  expect_error(minimal_scenario("fleet: [1, 2]\n"), "expected a mapping", "fleet:", "fleet");
  expect_error(minimal_scenario("seed: -3\n"), "expected a non-negative integer", "seed:", "seed");
}

TEST(ScenarioParse, OutOfRangeAndNonFiniteNumbers) {
  expect_error(minimal_scenario("fleet: {max_speed: 0}\n"), "must be > 0", "fleet:", "fleet.max_speed");
  expect_error(replace(minimal_scenario(), "shelf: {size: [1.2, 1.0, 2.4]}", "shelf: {size: [1.2, 1.0, 2.4], good_mass: 0}"),
               "must be > 0", "good_mass", "racks[0].shelf.good_mass");
  expect_error(minimal_scenario("operations: {inbound_share: 1.5}\n"), "must be between 0 and 1", "operations:");
  expect_error(minimal_scenario("reward: {alpha: .nan}\n"), "must be a finite number", "reward:", "reward.alpha");
  expect_error(minimal_scenario("reward: {r_s: .inf}\n"), "must be a finite number", "reward:");
  expect_error(minimal_scenario("reward: {r_s: 1e999}\n"), "must be a finite number", "reward:");
  expect_error(minimal_scenario("responders: {count: 0}\n"), "must be between 1 and 64", "responders:",
               "responders.count");
  expect_error(minimal_scenario("operations: {release: [100, 10]}\n"), "low <= high", "operations:",
               "operations.release");
  expect_error(minimal_scenario("episode: {decision_interval: 0.001}\n"), "at least one physics step", "episode:",
               "episode.decision_interval");
}

TEST(ScenarioParse, AbsurdSizesAreCapped) {
  expect_error(replace(minimal_scenario(), "rows: 2", "rows: 100000"), "between 1 and 20000", "rows:", "racks[0].rows");
  expect_error(replace(replace(minimal_scenario(), "rows: 2", "rows: 200"), "cols: 5", "cols: 200"),
               "more than 20000 shelves", "rows:");
  expect_error(replace(minimal_scenario(), "size: [20, 12]", "size: [20, 1e9]"), "must be > 0 and <= 2000",
               "size: [20", "floor.size[1]");
  expect_error(replace(minimal_scenario(), "size: [20, 12]", "size: [2000, 2000]\n  raster: 0.05"),
               "more than the 8,000,000 allowed", "raster: 0.05", "floor.raster");
  expect_error(minimal_scenario("fleet: {count: 1000000}\n"), "between 0 and 1000", "fleet:");
}

TEST(ScenarioParse, RequiredKeys) {
  expect_error("name: x\nfloor: {size: [1, 1]}\n", "required key 'version' is missing", "", "version");
  expect_error("version: 1\nfloor: {size: [1, 1]}\n", "required key 'name' is missing", "", "name");
  expect_error(scenario_with("floor: {raster: 0.5}\n"), "required key 'size' is missing", "floor:", "floor.size");
  expect_error(scenario_with("floor: {size: [10, 10]}\n"), "required key 'stations' is missing", "", "stations");
  expect_error(replace(minimal_scenario(), "  - {id: depot, kind: depot, pos: [1.5, 1.5]}\n", ""),
               "at least one station of kind 'depot'", "- {id: in-1", "stations");
  expect_error(replace(minimal_scenario(), "shelf: {size: [1.2, 1.0, 2.4]}", "shelf: {levels: 2}"),
               "needs 'size' (or a 'mesh'", "shelf:", "racks[0].shelf");
}

TEST(ScenarioParse, VersionAndName) {
  expect_error("version: 2\nname: x\n", "unsupported version 2", "version", "version");
  expect_error("version: 1\nname: Big_Warehouse\n", "[a-z0-9-]", "name", "name");
  expect_error("- just\n- a list\n", "a scenario must be a mapping", "");
}

TEST(ScenarioParse, IdsAreUniqueWhereTheFormatSaysSo) {
  expect_error(minimal_scenario("shelves:\n  - {id: R, pos: [15, 10], size: [1, 1, 1]}\n"), "id 'R' is already used",
               "- {id: R, pos", "shelves[0].id");
  expect_error(minimal_scenario("shelves:\n  - {id: R-0-1, pos: [15, 10], size: [1, 1, 1]}\n"),
               "id 'R-0-1' is already used", "- {id: R-0-1", "shelves[0].id");
  expect_error(replace(minimal_scenario(), "id: out-1", "id: in-1"), "station id 'in-1' is already used",
               "kind: outbound", "stations[1].id");
  expect_error(replace(minimal_scenario(), "kind: outbound", "kind: exit"), "unknown station kind 'exit'", "kind: exit",
               "stations[1].kind");
}

TEST(ScenarioParse, MissingMeshIsAnErrorAtTheMeshKey) {
  const std::string text = replace(minimal_scenario(), "shelf: {size: [1.2, 1.0, 2.4]}", "shelf: {mesh: nowhere.obj}");
  expect_error(text, "mesh file 'nowhere.obj' not found", "nowhere.obj", "racks[0].shelf.mesh");
}

TEST(ScenarioParse, UnsupportedMeshFormat) {
  const std::string text = replace(minimal_scenario(), "shelf: {size: [1.2, 1.0, 2.4]}", "shelf: {mesh: shelf.blend}");
  expect_error(text, "unsupported format", "shelf.blend", "racks[0].shelf.mesh");
}

TEST(ScenarioParse, DocumentedExampleParsesVerbatim) {
  // SCENARIO_FORMAT.md's example, byte for byte, in a folder beside an assets/
  // folder holding the shelf mesh it names.
  test::ScratchDir dir;
  std::ifstream in(test::repo_path("tests/engine/data/format_example.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ifstream mesh(test::repo_path("assets/shelf.obj"));
  dir.write("assets/shelf.obj", std::string((std::istreambuf_iterator<char>(mesh)), std::istreambuf_iterator<char>()));
  const Scenario s = load_scenario(dir.write("scenarios/example.yaml", text));
  EXPECT_EQ(s.name, "layout-a-3x6");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.shelves.size(), 40u);
  EXPECT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.stations.size(), 5u);
  ASSERT_TRUE(s.shelf_types[0].mesh.has_value());
  EXPECT_NEAR(s.shelf_types[0].size.z, 2.4, 1e-6);  // from the mesh's float vertices
  // The example's placeholder `mesh: optional` means "no mesh", with a warning.
  EXPECT_FALSE(s.fleet.mesh.has_value());
  EXPECT_FALSE(s.obstacles[0].mesh.has_value());
  ASSERT_EQ(s.warnings.size(), 3u);
  const std::string first = to_string(s.warnings[0]);
  EXPECT_NE(first.find(": warning: "), std::string::npos) << first;
  EXPECT_NE(first.find("'mesh: optional' means no mesh"), std::string::npos) << first;
  EXPECT_NO_THROW(derive_layout(s));
}

TEST(ScenarioParse, KeysWithNoValueTakeTheirDefaults) {
  const Scenario s = parse(minimal_scenario("shelves:\nobstacles: ~\ndescription:\nseed:\n"));
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.seed, 0u);
  expect_error(scenario_with("floor:\n  size:\n"), "required key 'size' has no value", "  size:", "floor.size");
}

// Legal but self-defeating settings are warnings at their key (issue 15, defect 4).
std::string warnings_of(const Scenario& s) {
  std::string all;
  for (const InputWarning& w : s.warnings) all += to_string(w) + "\n";
  return all;
}

TEST(ScenarioParse, OnsetsAndReleasesAfterTheEndAreWarnings) {
  const std::string text = minimal_scenario(
      "episode: {duration: 100}\nincidents: {count: 4, onset: [50, 150]}\noperations: {count: 10, release: [0, 400]}\n");
  const Scenario s = parse(text);
  ASSERT_EQ(s.warnings.size(), 2u) << warnings_of(s);
  EXPECT_EQ(s.warnings[0].key, "incidents.onset");
  EXPECT_EQ(s.warnings[0].loc.line, line_of(text, "incidents:"));
  EXPECT_NE(s.warnings[0].message.find("about 50 % of them never happen"), std::string::npos) << warnings_of(s);
  EXPECT_EQ(s.warnings[1].key, "operations.release");
  EXPECT_NE(s.warnings[1].message.find("about 75 % of them can never be done"), std::string::npos) << warnings_of(s);
  // Left at its default, the onset window is judged against the duration given.
  const Scenario none = parse(minimal_scenario("episode: {duration: 5}\nincidents: {count: 2}\noperations: {count: 0}\n"));
  ASSERT_EQ(none.warnings.size(), 1u) << warnings_of(none);
  EXPECT_EQ(none.warnings[0].key, "episode.duration");
  EXPECT_NE(none.warnings[0].message.find("none of the 2 incidents can happen"), std::string::npos) << warnings_of(none);
  EXPECT_TRUE(parse(minimal_scenario()).warnings.empty()) << warnings_of(parse(minimal_scenario()));
}

TEST(ScenarioParse, IncidentTypesWithNothingToStrikeAreWarnings) {
  const Scenario no_agvs = parse(minimal_scenario(
      "fleet: {count: 0}\noperations: {count: 0}\nincidents: {count: 3, types: {device_failure: 1, fire: 1}}\n"));
  ASSERT_EQ(no_agvs.warnings.size(), 1u) << warnings_of(no_agvs);
  EXPECT_EQ(no_agvs.warnings[0].key, "incidents.types");
  EXPECT_NE(no_agvs.warnings[0].message.find("device_failure incidents can never happen"), std::string::npos);
  // Empty shelves and no inbound work: no cargo to drop, ever.
  const std::string empty = test::scenario_with(R"(floor: {size: [20, 12]}
shelves:
  - {id: s1, pos: [10, 6], size: [1.2, 1, 2], goods_per_level: 0}
stations:
  - {id: in, kind: inbound, pos: [1.5, 10.5]}
  - {id: out, kind: outbound, pos: [18.5, 1.5]}
  - {id: depot, kind: depot, pos: [1.5, 1.5]}
operations: {count: 5, inbound_share: 0}
incidents: {count: 2, types: {shelf_anomaly: 1}}
)");
  const Scenario s = parse(empty);
  ASSERT_EQ(s.warnings.size(), 1u) << warnings_of(s);
  EXPECT_NE(s.warnings[0].message.find("shelf_anomaly incidents can never happen: no shelf ever holds goods"),
            std::string::npos)
      << warnings_of(s);
}

TEST(ScenarioParse, NullMeshMeansNoMesh) {
  const Scenario s = parse(minimal_scenario("fleet: {mesh: ~}\n"));
  EXPECT_FALSE(s.fleet.mesh.has_value());
  EXPECT_TRUE(s.warnings.empty());
}

}  // namespace
}  // namespace wire::engine
