// The rule of which places two AGVs may not hold at once: by hand on a lane
// and a corner, and on every shipped layout's lanes against every pose an AGV
// can take there (finer than the rule draws them). Then the reservation
// table's one-look-up answers against the rule walked out over the conflict
// lists, on a random lane-like graph with random holds, holds written over
// and resets (the planner's results depend on it exactly).
#include "engine/sim/reservation_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

OperationGraph grid_graph(int w, int h, double spacing) {
  OperationGraph g;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      g.nodes.push_back(OpNode{});
      g.nodes.back().pos = {x * spacing, y * spacing};
    }
  const auto link = [&](int a, int b) {
    OpEdge e;
    e.a = NodeId(a);
    e.b = NodeId(b);
    e.path = {g.nodes[e.a].pos, g.nodes[e.b].pos};
    e.length = distance(e.path[0], e.path[1]);
    g.edges.push_back(e);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w) link(y * w + x, y * w + x + 1);
      if (y + 1 < h) link(y * w + x, (y + 1) * w + x);
    }
  g.build_adjacency();
  return g;
}

constexpr double kMargin = 0.1;  // the shipped fleets' (kAgvMargin)
const Vec2 kAgv{0.9, 0.7};

bool has(const std::vector<NodeId>& v, NodeId n) { return std::find(v.begin(), v.end(), n) != v.end(); }
bool has(const std::vector<EdgeId>& v, EdgeId e) { return std::find(v.begin(), v.end(), e) != v.end(); }

TEST(ReservationConflicts, AgvsFollowNoseToTailOnALaneButNotRoundACorner) {
  // A lane east with nodes 1.05 m apart, then a right-angle turn north at node 3.
  OperationGraph g;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1.05, 0}, Vec2{2.1, 0}, Vec2{3.15, 0}, Vec2{3.15, 1.05}}) {
    g.nodes.push_back(OpNode{});
    g.nodes.back().pos = p;
  }
  for (int i = 0; i + 1 < 5; ++i) {
    OpEdge e;
    e.a = NodeId(i);
    e.b = NodeId(i + 1);
    e.path = {g.nodes[e.a].pos, g.nodes[e.b].pos};
    e.length = 1.05;
    g.edges.push_back(e);
  }
  g.build_adjacency();
  const ReservationConflicts rc = reservation_conflicts(g, kAgv, kMargin);
  // Nose to tail along the lane: 1.05 - 0.9 = 0.15 m apart, more than the margin.
  EXPECT_FALSE(has(rc.node_conflicts[NodeId(0)], NodeId(1)));
  EXPECT_FALSE(has(rc.node_conflicts[NodeId(1)], NodeId(2)));
  // Round the corner the AGV turns through every heading of a right angle:
  // at 38.7 degrees its diagonal lies along the lane and reaches 0.57 m, so
  // one standing on node 2 (0.45 m toward it) is 1.05 - 1.02 m off.
  EXPECT_TRUE(has(rc.node_conflicts[NodeId(2)], NodeId(3)));
  EXPECT_TRUE(has(rc.node_conflicts[NodeId(3)], NodeId(4)));
  // Round AGVs (the diagonal's circle) would keep every neighbour off.
  const ReservationConflicts round = reservation_conflicts(g, std::hypot(kAgv.x, kAgv.y) + kMargin);
  EXPECT_TRUE(has(round.node_conflicts[NodeId(0)], NodeId(1)));
  // Driving 0-1 reaches 1.5 m, node 2's AGV back to 1.65 m: not near. Driving
  // 1-2 reaches 2.55 m, the turn on node 3 back to 2.58 m: near.
  EXPECT_FALSE(has(rc.edge_near_nodes[EdgeId(0)], NodeId(2)));
  EXPECT_TRUE(has(rc.edge_near_nodes[EdgeId(1)], NodeId(3)));
  EXPECT_FALSE(has(rc.edge_conflicts[EdgeId(0)], EdgeId(2)));
}

// The poses an AGV of kAgv can take: facing along each edge of a node and
// turning (the least way) between any two, 2 degrees apart; along each edge
// every 5 cm, and through its bends. `from_a` is the distance driven from the
// edge's end a.
struct Pose {
  Vec2 c;
  double yaw, from_a;
};
void turn_poses(Vec2 p, double from, double to, double from_a, std::vector<Pose>& out) {
  const double by = std::remainder(to - from, M_PI);
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(by) / deg_to_rad(2))));
  for (int k = 0; k <= n; ++k) out.push_back({p, from + by * k / n, from_a});
}
std::vector<Pose> node_poses(const OperationGraph& g, NodeId n) {
  std::vector<double> ways;
  for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
    const auto& path = g.edges[l->edge].path;
    ways.push_back(g.edges[l->edge].a == n ? heading(path[0], path[1]) : heading(path.back(), path[path.size() - 2]));
  }
  std::vector<Pose> out;
  for (double a : ways)
    for (double b : ways) turn_poses(g.nodes[n].pos, a, b, 0, out);
  return out;
}
std::vector<Pose> edge_poses(const OpEdge& e) {
  std::vector<Pose> out;
  double from_a = 0;
  for (size_t i = 0; i + 1 < e.path.size(); ++i) {
    const Vec2 a = e.path[i], b = e.path[i + 1];
    if (i > 0) turn_poses(a, heading(e.path[i - 1], a), heading(a, b), from_a, out);
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / 0.05)));
    for (int k = 0; k <= n; ++k) out.push_back({a + (double(k) / n) * (b - a), heading(a, b), from_a + distance(a, b) * k / n});
    from_a += distance(a, b);
  }
  return out;
}
double closest(Vec2 agv, const std::vector<Pose>& x, const std::vector<Pose>& y, double skip_within,
               bool (*skip)(const Pose&, const Pose&, double)) {
  double d = 1e300;
  const double apart = norm(agv) + kMargin;  // centres this far apart keep the margin whichever way they face
  for (const Pose& p : x)
    for (const Pose& q : y)
      if (distance(p.c, q.c) < apart && !(skip && skip(p, q, skip_within)))
        d = std::min(d, rect_distance(p.c, agv, p.yaw, q.c, agv, q.yaw));
  return d;
}

class ShippedReservations : public ::testing::TestWithParam<std::string> {};

// Two AGVs allowed at once on any two places keep the margin (less a
// millimetre for the rule's 5-degree turns), wherever on them they are.
TEST_P(ShippedReservations, PlacesAllowedAtOnceKeepTheMarginInEveryPose) {
  const Scenario s = load_scenario(test::repo_path("scenarios/" + GetParam()));
  const Vec2 agv{s.fleet.size.x, s.fleet.size.y};
  const Layout L = derive_layout(s);
  const OperationGraph& g = L.lanes.g;
  const ReservationConflicts rc = reservation_conflicts(g, agv, kMargin);
  const double tol = 1e-3, clearance = std::hypot(agv.x, agv.y) + kMargin;
  const ReservationConflicts round = reservation_conflicts(g, clearance);
  std::vector<std::vector<Pose>> np(g.nodes.size()), ep(g.edges.size());
  for (size_t n = 0; n < g.nodes.size(); ++n) np[n] = node_poses(g, NodeId(n));
  for (size_t e = 0; e < g.edges.size(); ++e) ep[e] = edge_poses(g.edges[e]);
  const auto near = [](Vec2 a, Vec2 b, double r) { return distance(a, b) < r; };
  size_t pairs = 0, rect_only = 0;
  for (size_t a = 0; a < g.nodes.size(); ++a)
    for (size_t b = a + 1; b < g.nodes.size(); ++b) {
      if (np[a].empty() || np[b].empty() || has(rc.node_conflicts[NodeId(a)], NodeId(b))) continue;
      if (!near(g.nodes[a].pos, g.nodes[b].pos, 2.0)) continue;
      ++pairs;
      rect_only += has(round.node_conflicts[NodeId(a)], NodeId(b));
      ASSERT_GE(closest(agv, np[a], np[b], 0, nullptr), kMargin - tol) << "nodes " << a << ", " << b;
    }
  for (size_t e = 0; e < g.edges.size(); ++e) {
    const OpEdge& ed = g.edges[e];
    const Vec2 mid = 0.5 * (g.nodes[ed.a].pos + g.nodes[ed.b].pos);
    const double reach = 0.5 * ed.length + 2.0;
    for (size_t n = 0; n < g.nodes.size(); ++n) {
      if (np[n].empty() || has(rc.edge_blockers[EdgeId(e)], NodeId(n)) || !near(g.nodes[n].pos, mid, reach)) continue;
      ++pairs;
      rect_only += has(round.edge_blockers[EdgeId(e)], NodeId(n));
      ASSERT_GE(closest(agv, ep[e], np[n], 0, nullptr), kMargin - tol) << "edge " << e << ", node " << n;
    }
    for (size_t f = e + 1; f < g.edges.size(); ++f) {
      const OpEdge& fd = g.edges[f];
      if (has(rc.edge_blocking_edges[EdgeId(e)], EdgeId(f))) continue;
      if (!near(0.5 * (g.nodes[fd.a].pos + g.nodes[fd.b].pos), mid, reach + 0.5 * fd.length)) continue;
      ++pairs;
      rect_only += has(round.edge_blocking_edges[EdgeId(e)], EdgeId(f));
      // Edges meeting at a node j: an AGV driving to j holds it, one that
      // left it holds it till a clearance on (operations.cpp), so two within
      // that of j are never there at once.
      std::vector<Pose> x = ep[e], y = ep[f];
      const auto from_end = [](const OpEdge& ed, NodeId j, std::vector<Pose>& poses) {
        for (Pose& p : poses) p.from_a = ed.a == j ? p.from_a : ed.b == j ? ed.length - p.from_a : 1e300;
      };
      NodeId j;
      for (NodeId u : {ed.a, ed.b})
        if (u == fd.a || u == fd.b) j = u;
      from_end(ed, j, x);
      from_end(fd, j, y);
      const auto both_hold = [](const Pose& p, const Pose& q, double within) { return p.from_a <= within && q.from_a <= within; };
      ASSERT_GE(closest(agv, x, y, clearance, both_hold), kMargin - tol)
          << "edges " << e << " (" << ed.a << "-" << ed.b << "), " << f << " (" << fd.a << "-" << fd.b << ")";
    }
  }
  EXPECT_GT(pairs, 1000u) << pairs;
  EXPECT_GT(rect_only, 100u) << rect_only;  // places round AGVs could not hold at once
}

INSTANTIATE_TEST_SUITE_P(AllNine, ShippedReservations, ::testing::ValuesIn(test::shipped_scenarios()),
                         [](const auto& info) { return test::scenario_param_name(info.param); });

// The rule as the AGVs' execution applies it (operations.cpp:
// node_available, edge_available), walked out over the conflict lists.
struct Plain {
  const ReservationConflicts& rc;
  size_t nn, ne;
  std::vector<int32_t> node, edge;
  bool ok(int32_t h, int32_t who) const { return h == 0 || h == who; }
  // Standing on n: nobody else on it or touching it, nor driving near it.
  bool node_free(size_t t, NodeId n, int32_t who) const {
    if (!ok(node[t * nn + n.index()], who)) return false;
    for (NodeId x : rc.node_conflicts[n])
      if (!ok(node[t * nn + x.index()], who)) return false;
    for (EdgeId f : rc.node_near_edges[n])
      if (!ok(edge[t * ne + f.index()], who)) return false;
    return true;
  }
  // Driving e: both ends free to stand on, nobody else standing near it,
  // nor driving it or an edge too close to it.
  bool edge_free(const OperationGraph& g, size_t t, EdgeId e, int32_t who) const {
    if (!node_free(t, g.edges[e].a, who) || !node_free(t, g.edges[e].b, who)) return false;
    for (NodeId x : rc.edge_near_nodes[e])
      if (!ok(node[t * nn + x.index()], who)) return false;
    if (!ok(edge[t * ne + e.index()], who)) return false;
    for (EdgeId f : rc.edge_conflicts[e])
      if (!ok(edge[t * ne + f.index()], who)) return false;
    return true;
  }
};

TEST(ReservationTable, AnswersAsTheConflictListsSayThroughOverwritesAndResets) {
  // Nodes 0.8 m apart with a 1.2 m clearance: neighbours and diagonals touch,
  // edges come near nodes beside them.
  const OperationGraph g = grid_graph(6, 5, 0.8);
  const ReservationConflicts rc = reservation_conflicts(g, 1.2);
  const size_t nn = g.nodes.size(), ne = g.edges.size(), steps = 5;
  ASSERT_GT(rc.edge_near_nodes[EdgeId(0)].size() + rc.node_conflicts[NodeId(0)].size(), 0u);
  ReservationTable table;
  Plain plain{rc, nn, ne, {}, {}};
  std::mt19937 rng(7);
  int checked_busy = 0;
  for (int round = 0; round < 30; ++round) {
    table.reset(rc, steps);
    plain.node.assign(nn * steps, 0);
    plain.edge.assign(ne * steps, 0);
    const int holds = static_cast<int>(rng() % 40);
    for (int k = 0; k < holds; ++k) {
      const size_t t = rng() % steps;
      const int32_t who = 1 + static_cast<int32_t>(rng() % 4);  // few agents: overwrites happen
      if (rng() % 3 == 0) {
        const EdgeId e(static_cast<int32_t>(rng() % ne));
        table.hold_edge(t, e, who);
        plain.edge[t * ne + e.index()] = who;
      } else {
        const NodeId n(static_cast<int32_t>(rng() % nn));
        table.hold_node(t, n, who);
        plain.node[t * nn + n.index()] = who;
      }
    }
    for (size_t t = 0; t < steps; ++t)
      for (int32_t who = 1; who <= 5; ++who) {
        for (size_t n = 0; n < nn; ++n) {
          const bool want = plain.node_free(t, NodeId(n), who);
          ASSERT_EQ(table.node_free(t, NodeId(n), who), want) << "round " << round << " step " << t << " node " << n;
          checked_busy += !want;
        }
        for (size_t e = 0; e < ne; ++e)
          ASSERT_EQ(table.edge_free(t, EdgeId(e), who), plain.edge_free(g, t, EdgeId(e), who))
              << "round " << round << " step " << t << " edge " << e;
      }
  }
  EXPECT_GT(checked_busy, 1000);  // the holds did block something
}

}  // namespace
}  // namespace wire::engine
