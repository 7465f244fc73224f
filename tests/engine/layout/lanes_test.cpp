// The AGVs' lane graph: two one-way lanes where a corridor fits two AGVs,
// one where it fits one, every place an AGV works reachable both ways.
#include "engine/layout/lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/layout/layout.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

// Every node an AGV can stand on reaches `to` and is reached from it.
void expect_both_ways(const LaneGraph& lanes, NodeId to, const std::string& what) {
  const NodeDistances back = distances_to(lanes, to);
  std::vector<NodeId> path;
  for (size_t n = 0; n < lanes.g.nodes.size(); ++n) {
    if (lanes.g.degree(NodeId(n)) == 0) continue;
    EXPECT_TRUE(std::isfinite(back[NodeId(n)])) << what << ": node " << n << " cannot drive to " << to;
    drive_path(lanes, to, NodeId(n), path);
    EXPECT_FALSE(path.empty()) << what << ": " << to << " cannot drive to node " << n;
  }
}

class ShippedLanes : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedLanes, DrivableEverywhereApartAndOnTheFloor) {
  const Scenario s = load_scenario(test::repo_path("scenarios/" + GetParam()));
  const Layout L = derive_layout(s);
  const LaneGraph& lanes = L.lanes;
  EXPECT_GT(lanes.two_lane_corridors, 0) << GetParam();
  for (NodeId st : lanes.station_node) expect_both_ways(lanes, st, GetParam());
  const double clearance = agv_clearance(s);
  const size_t first_lane = L.gp.nodes.size();
  for (size_t n = first_lane; n < lanes.g.nodes.size(); ++n) {
    const Vec2 p = lanes.g.nodes[n].pos;
    EXPECT_TRUE(on_mask(L.raster.grid, L.agv_free, p)) << GetParam() << ": lane node " << n;
    // The two lanes beside one G' node never come within the clearance.
    for (size_t m = n + 1; m < lanes.g.nodes.size(); ++m) {
      if (lanes.gp_node[NodeId(m)] != lanes.gp_node[NodeId(n)]) continue;
      EXPECT_GE(distance(p, lanes.g.nodes[m].pos), clearance) << GetParam() << ": lanes " << n << ", " << m;
    }
  }
  // Every way an AGV drives keeps its footprint, aligned with the way, off
  // every solid and on the floor (exactly: the raster is a cell coarse).
  const FootprintSweep agv(L.solids, L.raster, s.floor.size, {s.fleet.size.x, s.fleet.size.y}, 0.0);
  for (const OpEdge& ed : lanes.g.edges)
    for (size_t k = 0; k + 1 < ed.path.size(); ++k) {
      const SweepHit h = agv.drive(ed.path[k], ed.path[k + 1]);
      EXPECT_TRUE(h.clear()) << GetParam() << ": " << h.depth << " m into solid " << h.solid << " at " << h.at.x << ", " << h.at.y;
    }
  // A lane's edges are one-way and join the lane copies of two G' nodes
  // (neighbours along a corridor, or where corridors meet, the end of a lane
  // coming in and the start of one going out); a crossing from lane to lane
  // is two-way.
  int crossings = 0, short_cuts = 0;
  for (size_t e = 0; e < lanes.g.edges.size(); ++e) {
    const OpEdge& ed = lanes.g.edges[e];
    if (ed.a.index() < first_lane || ed.b.index() < first_lane) continue;
    if (!lanes.one_way[e]) {
      ++crossings;
      continue;
    }
    EXPECT_NE(lanes.gp_node[ed.a], lanes.gp_node[ed.b]) << GetParam() << ": edge " << e;
    bool neighbours = false;
    for (auto l = L.gp.links_begin(lanes.gp_node[ed.a]); l != L.gp.links_end(lanes.gp_node[ed.a]); ++l)
      neighbours = neighbours || l->node == lanes.gp_node[ed.b];
    short_cuts += !neighbours;
  }
  EXPECT_GT(crossings, 0) << GetParam();
  EXPECT_GT(short_cuts, 0) << GetParam();
  // An AGV turns in place from the way it came in to the way on (the least
  // turn: it may back out) at every lane node, its corners off the racks.
  const auto way = [&](EdgeId e, NodeId from) {
    const auto& path = lanes.g.edges[e].path;
    return lanes.g.edges[e].a == from ? heading(path[0], path[1]) : heading(path.back(), path[path.size() - 2]);
  };
  for (size_t n = first_lane; n < lanes.g.nodes.size(); ++n) {
    const NodeId at(n);
    for (auto in = lanes.g.links_begin(at); in != lanes.g.links_end(at); ++in) {
      if (!lanes.drivable(in->edge, in->node)) continue;
      for (auto on = lanes.g.links_begin(at); on != lanes.g.links_end(at); ++on) {
        if (!lanes.drivable(on->edge, at) || on->edge == in->edge) continue;
        const SweepHit h = agv.turn(lanes.g.nodes[at].pos, way(in->edge, at) + M_PI, way(on->edge, at));
        EXPECT_TRUE(h.clear()) << GetParam() << ": node " << n << " turning from edge " << in->edge << " onto " << on->edge
                               << " goes " << h.depth << " m into solid " << h.solid;
      }
    }
  }
  // A shelf inside a two-lane corridor is served from the lane on its side.
  for (size_t i = 0; i < s.shelves.size(); ++i) {
    const NodeId n = lanes.shelf_node[i], g = lanes.gp_node[n];
    EXPECT_GT(lanes.g.degree(n), 0) << GetParam() << ": shelf " << s.shelves[i].id;
    if (n.index() < first_lane) continue;
    EXPECT_LT(distance(lanes.g.nodes[n].pos, s.shelves[i].pos), distance(L.gp.nodes[g].pos, s.shelves[i].pos))
        << GetParam() << ": shelf " << s.shelves[i].id;
  }
}

INSTANTIATE_TEST_SUITE_P(AllNine, ShippedLanes, ::testing::ValuesIn(test::shipped_scenarios()),
                         [](const auto& info) { return test::scenario_param_name(info.param); });

// Layout A's 2.4 m aisles take two 0.7 m AGVs: each aisle between two rack
// rows becomes two lanes, one each way, kept to the right.
TEST(Lanes, LayoutAAislesHaveALaneEachWay) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  const LaneGraph& lanes = L.lanes;
  // The aisle between the first two double rows runs along y = 6.7 m.
  int east = 0, west = 0;
  for (size_t e = 0; e < lanes.g.edges.size(); ++e) {
    if (!lanes.one_way[e]) continue;
    const Vec2 a = lanes.g.nodes[lanes.g.edges[e].a].pos, b = lanes.g.nodes[lanes.g.edges[e].b].pos;
    if (std::abs(a.y - b.y) > 1e-6 || std::abs(0.5 * (a.y + b.y) - 6.7) > 1.0 || a.x < 6 || a.x > 34) continue;
    if (b.x > a.x) {
      ++east;
      EXPECT_LT(a.y, 6.7) << "eastbound keeps right (south)";
    } else {
      ++west;
      EXPECT_GT(a.y, 6.7) << "westbound keeps right (north)";
    }
  }
  EXPECT_GE(east, 15);
  EXPECT_GE(west, 15);
}

// A station beside a corridor (layout A's in-2 on the west side, off G' node
// (2.375, 13.875)) does not cut it: the corridor keeps its two lanes through
// the spur's node, and the station is a short way off each lane, so AGVs
// queue for it in their lane while the other lane and the station's way out
// stay open. Before, the corridor ended there and the piece beside the
// station was one lane through a junction AGVs could not wait on.
TEST(Lanes, AStationBesideACorridorIsReachedFromBothItsLanes) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  const LaneGraph& lanes = L.lanes;
  int in2 = -1;
  for (size_t i = 0; i < s.stations.size(); ++i)
    if (s.stations[i].id == "in-2") in2 = static_cast<int>(i);
  ASSERT_GE(in2, 0);
  const NodeId st = lanes.station_node[static_cast<size_t>(in2)], gp_station = L.gp.station_node[static_cast<size_t>(in2)];
  ASSERT_EQ(L.gp.degree(gp_station), 1);
  const NodeId spur = L.gp.links_begin(gp_station)->node;
  EXPECT_EQ(lanes.g.degree(spur), 0) << "the corridor's own node is no longer driven";
  const size_t first_lane = L.gp.nodes.size();
  std::vector<NodeId> ways;
  for (auto l = lanes.g.links_begin(st); l != lanes.g.links_end(st); ++l) {
    EXPECT_GE(l->node.index(), first_lane) << "a way to a lane node";
    EXPECT_EQ(lanes.gp_node[l->node], spur);
    EXPECT_FALSE(lanes.one_way[l->edge.index()]) << "driven in and out";
    EXPECT_TRUE(lanes.junction[l->node.index()]) << "where ways meet: kept clear";
    ways.push_back(l->node);
  }
  ASSERT_EQ(ways.size(), 2u) << "one way to each lane";
  EXPECT_GE(distance(lanes.g.nodes[ways[0]].pos, lanes.g.nodes[ways[1]].pos), agv_clearance(s));
  expect_both_ways(lanes, st, "in-2");
}

// An aisle that fits one AGV stays one two-way lane.
TEST(Lanes, ANarrowAisleStaysOneLane) {
  const Scenario s = test::parse(test::scenario_with(R"(floor:
  size: [20, 10]
racks:
  - id: R
    origin: [5, 3.5]
    rows: 2
    cols: 6
    spacing: [1.3, 2.2]
    shelf: {size: [1.2, 1.0, 2.4]}
stations:
  - {id: in-1, kind: inbound, pos: [1.5, 8.5]}
  - {id: out-1, kind: outbound, pos: [18.5, 1.5]}
  - {id: depot, kind: depot, pos: [1.5, 1.5]}
)"));
  const Layout L = derive_layout(s);
  // The 1.2 m aisle between the rows (y 4.0 .. 5.2) keeps its G' nodes.
  int in_aisle = 0;
  for (size_t n = 0; n < L.gp.nodes.size(); ++n) {
    const Vec2 p = L.gp.nodes[n].pos;
    if (p.y < 4.0 || p.y > 5.2 || p.x < 6 || p.x > 11) continue;
    ++in_aisle;
    EXPECT_GT(L.lanes.g.degree(NodeId(n)), 0) << "node " << n << " still driven";
  }
  EXPECT_GT(in_aisle, 0);
  for (NodeId st : L.lanes.station_node) expect_both_ways(L.lanes, st, "narrow");
}

}  // namespace
}  // namespace wire::engine
