// G' properties: on every shipped scenario and on layouts built here.
#include "engine/layout/op_graph.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <numeric>
#include <set>

#include "engine/layout/graph_io.hpp"
#include "engine/layout/layout.hpp"
#include "engine/scenario/synthetic_layout.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

// Every property a user of G' relies on.
void check_graph(const Scenario& s, const Layout& L) {
  const OperationGraph& gp = L.gp;
  const Grid& g = L.raster.grid;
  ASSERT_FALSE(gp.nodes.empty());
  EXPECT_EQ(gp.components(), 1) << s.name;
  // Simple graph: no loops, no parallel edges.
  std::set<std::pair<NodeId, NodeId>> pairs;
  for (const OpEdge& e : gp.edges) {
    EXPECT_NE(e.a, e.b) << s.name;
    EXPECT_TRUE(pairs.insert(std::minmax(e.a, e.b)).second) << s.name << " parallel edge " << e.a << "-" << e.b;
  }
  // Every station and shelf has its node, and all are reachable from the depot.
  const NodeDistances dist = gp.distances_from(gp.station_node[0]);
  for (size_t i = 0; i < s.stations.size(); ++i) {
    ASSERT_NE(gp.station_node[i], kNoNode);
    EXPECT_TRUE(std::isfinite(dist[gp.station_node[i]])) << s.stations[i].id;
    EXPECT_LE(distance(gp.nodes[gp.station_node[i]].pos, s.stations[i].pos), 0.75) << s.stations[i].id;
  }
  for (size_t i = 0; i < s.shelves.size(); ++i) {
    ASSERT_NE(gp.shelf_node[i], kNoNode) << s.shelves[i].id;
    EXPECT_TRUE(std::isfinite(dist[gp.shelf_node[i]])) << s.shelves[i].id;
  }
  // No edge through a solid or off the floor: sample every polyline finely
  // against the occupancy raster (solids, not their inflation).
  for (size_t ei = 0; ei < gp.edges.size(); ++ei) {
    const OpEdge& e = gp.edges[ei];
    ASSERT_GE(e.path.size(), 2u);
    EXPECT_EQ(e.path.front(), gp.nodes[e.a].pos);
    EXPECT_EQ(e.path.back(), gp.nodes[e.b].pos);
    double len = 0;
    for (size_t k = 1; k < e.path.size(); ++k) {
      const Vec2 a = e.path[k - 1], b = e.path[k];
      len += distance(a, b);
      const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / (g.cell / 8))));
      for (int j = 0; j <= n; ++j) {
        const Vec2 p = a + (double(j) / n) * (b - a);
        int x, y;
        ASSERT_TRUE(g.cell_of(p, x, y)) << s.name << " edge " << ei << " leaves the floor";
        ASSERT_FALSE(L.raster.solid(g.index(x, y))) << s.name << " edge " << ei << " crosses a solid at (" << p.x
                                                    << ", " << p.y << ")";
      }
    }
    EXPECT_NEAR(e.length, len, 1e-9);
    EXPECT_GE(e.length + 1e-9, distance(gp.nodes[e.a].pos, gp.nodes[e.b].pos));
  }
  // Node count bounded by the things that make nodes.
  const double area_nodes = s.floor.size.x * s.floor.size.y / 4.0;
  EXPECT_LE(gp.nodes.size(), 2 * s.shelves.size() + s.stations.size() + area_nodes) << s.name;
  // w: every unit of goods counted exactly once.
  double w = 0;
  for (const OpNode& n : gp.nodes) w += n.w;
  EXPECT_DOUBLE_EQ(w, s.total_goods());
  // G: shelves and stations, connected, with positive distances.
  EXPECT_EQ(L.g.nodes.size(), s.shelves.size() + s.stations.size());
  std::vector<int> root(L.g.nodes.size());
  std::iota(root.begin(), root.end(), 0);
  const std::function<int(int)> find = [&](int x) { return root[x] == x ? x : root[x] = find(root[x]); };
  for (const PhysEdge& e : L.g.edges) {
    EXPECT_LT(e.a, e.b);
    EXPECT_GT(e.d, 0);
    root[find(e.a)] = find(e.b);
  }
  std::set<int> parts;
  for (size_t i = 0; i < root.size(); ++i) parts.insert(find(static_cast<int>(i)));
  EXPECT_EQ(parts.size(), 1u) << s.name << ": G falls apart";
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, GraphProperties) {
  const Scenario s = load_scenario(test::repo_path("scenarios/" + GetParam()));
  const Layout L = derive_layout(s);
  check_graph(s, L);
  EXPECT_GT(L.g.edges.size(), s.shelves.size() / 2);
}

INSTANTIATE_TEST_SUITE_P(AllNine, ShippedScenario, ::testing::ValuesIn(test::shipped_scenarios()),
                         [](const auto& info) { return test::scenario_param_name(info.param); });

std::string stations_at(const std::string& a, const std::string& b, const std::string& c) {
  return "stations:\n  - {id: in, kind: inbound, pos: " + a + "}\n  - {id: out, kind: outbound, pos: " + b +
         "}\n  - {id: depot, kind: depot, pos: " + c + "}\n";
}

TEST(OperationGraph, StraightCorridorIsOnePathOfTheRightLength) {
  // A 2 m wide corridor, 30 m long, between two walls of obstacles.
  const std::string text = test::scenario_with(
      "floor: {size: [30, 6]}\nobstacles:\n  - {id: s, pos: [15, 1], size: [30, 2, 2]}\n"
      "  - {id: n, pos: [15, 5], size: [30, 2, 2]}\n" +
      stations_at("[1, 3]", "[29, 3]", "[15, 3]") + "operations: {count: 0}\nincidents: {count: 0}\n");
  const Scenario s = test::parse(text);
  const Layout L = derive_layout(s);
  check_graph(s, L);
  const auto& gp = L.gp;
  const std::vector<NodeId> path = gp.shortest_path(gp.station_node[0], gp.station_node[1]);
  ASSERT_GE(path.size(), 2u);
  double len = 0;
  for (size_t i = 1; i < path.size(); ++i) len += distance(gp.nodes[path[i - 1]].pos, gp.nodes[path[i]].pos);
  // Within two raster cells: the stations sit between cell centres.
  EXPECT_NEAR(len, 28.0, 2 * s.floor.raster);
  EXPECT_NEAR(gp.distances_from(gp.station_node[0])[gp.station_node[1]], 28.0, 2 * s.floor.raster);
  // The depot sits on the corridor: the line runs through it.
  EXPECT_LE(gp.degree(gp.station_node[2]), 2);
}

TEST(OperationGraph, PillarInOpenFloorMakesALoopWithWaypoints) {
  const std::string text = test::scenario_with(
      "floor: {size: [12, 12]}\nobstacles:\n  - {id: p, pos: [6, 6], size: [2, 2, 3]}\n" +
      stations_at("[1, 11]", "[11, 1]", "[1, 1]") + "operations: {count: 0}\nincidents: {count: 0}\n");
  const Scenario s = test::parse(text);
  const Layout L = derive_layout(s);
  check_graph(s, L);
  // A cycle around the pillar: more edges than a tree would have.
  EXPECT_GE(L.gp.edges.size(), L.gp.nodes.size());
}

TEST(OperationGraph, PackedShelvesUseTheirOpenFaces) {
  // Ten shelves side by side against the south wall: only +y faces are open,
  // and the end shelves' outer sides.
  const std::string text = test::scenario_with(
      "floor: {size: [20, 8]}\nracks:\n  - {id: R, origin: [4.6, 0.5], rows: 1, cols: 10, spacing: [1.2, 1], "
      "shelf: {size: [1.2, 1.0, 2]}}\n" +
      stations_at("[1, 7]", "[19, 7]", "[10, 7]") + "incidents: {count: 0}\n");
  const Scenario s = test::parse(text);
  const Layout L = derive_layout(s);
  check_graph(s, L);
  int open_y = 0, sides = 0, other = 0;
  for (const ShelfAccess& a : L.gp.access) {
    if (a.face == Face::pos_y) ++open_y;
    else if ((a.face == Face::pos_x && a.shelf == 9) || (a.face == Face::neg_x && a.shelf == 0)) ++sides;
    else ++other;
  }
  EXPECT_EQ(open_y, 10);
  EXPECT_EQ(sides, 2);
  EXPECT_EQ(other, 0);
}

TEST(OperationGraph, RotatedRacksGetAccessOnTheirRotatedFaces) {
  const std::string text = test::scenario_with(
      "floor: {size: [20, 20]}\nracks:\n  - {id: R, origin: [10, 6], rows: 1, cols: 6, spacing: [1.3, 1], yaw: 90, "
      "shelf: {size: [1.2, 1.0, 2]}}\n" +
      stations_at("[1, 19]", "[19, 1]", "[1, 1]") + "incidents: {count: 0}\n");
  const Scenario s = test::parse(text);
  const Layout L = derive_layout(s);
  check_graph(s, L);
  for (const ShelfAccess& a : L.gp.access) {
    const Vec2 node = L.gp.nodes[a.node].pos;
    const Vec2 shelf = s.shelves[a.shelf].pos;
    if (a.face == Face::pos_y) {
      EXPECT_LT(node.x, shelf.x);  // local +y turned by 90 degrees points west
    }
    if (a.face == Face::neg_y) {
      EXPECT_GT(node.x, shelf.x);
    }
  }
}

TEST(OperationGraph, ThreeThousandShelvesAtScale) {
  const Scenario s = parse_scenario(synthetic_warehouse_yaml(), "synthetic.yaml");
  ASSERT_EQ(s.shelves.size(), 3000u);
  const Layout L = derive_layout(s);
  check_graph(s, L);
  EXPECT_LT(L.g.edges.size(), 4 * L.g.nodes.size());
}

TEST(OperationGraph, DeterministicJson) {
  const std::string path = test::repo_path("scenarios/layout-c-3x6.yaml");
  const Scenario s1 = load_scenario(path), s2 = load_scenario(path);
  EXPECT_EQ(graph_json(s1, derive_layout(s1)), graph_json(s2, derive_layout(s2)));
  EXPECT_EQ(graph_dot(s1, derive_layout(s1)), graph_dot(s2, derive_layout(s2)));
}

TEST(OperationGraph, SharedThirdPartyMeshesMakeAUsableLayout) {
  // The AWS small-warehouse shelves (COLLADA, cm, Z up) in rows with 1.6 m aisles.
  const std::string mesh = test::repo_path("assets/third_party/aws-small-warehouse/ShelfD_01_collision.dae");
  const std::string bucket = test::repo_path("assets/third_party/aws-small-warehouse/Bucket_01_collision.dae");
  const std::string text = test::scenario_with(
      "floor: {size: [16, 14]}\nracks:\n  - {id: D, origin: [4.5, 3], rows: 4, cols: 2, spacing: [4.0, 2.5], "
      "shelf: {mesh: " + mesh + "}}\nobstacles:\n  - {id: b, pos: [13.5, 11], yaw: 90, mesh: " + bucket + "}\n" +
      stations_at("[1, 13]", "[15, 1]", "[1, 1]") + "fleet: {size: [0.8, 0.6, 0.3]}\nresponders: {size: [0.7, 0.7, 0.5]}\n");
  const Scenario s = test::parse(text);
  EXPECT_NEAR(s.shelf_types[0].size.x, 3.92, 0.01);
  const Layout L = derive_layout(s);
  check_graph(s, L);
}

}  // namespace
}  // namespace wire::engine
