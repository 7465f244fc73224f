// The traffic planner on tiny graphs, executed the way the simulation runs it:
// 60 Hz motion, a new plan every second, each AGV starting a visit only when
// the dependency graph lets it, some AGVs slower than planned. Each case must
// bring every AGV to its goal with no two ever closer than the clearance.
#include "engine/sim/traffic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wire::engine {
namespace {

constexpr double kSpacing = 1.5, kClearance = 1.2, kSpeed = 1.5;

struct Tiny {
  OperationGraph g;
  NodeId add(double x, double y) {
    g.nodes.push_back(OpNode{});
    g.nodes.back().pos = {x, y};
    return NodeId(g.nodes.size() - 1);
  }
  // n nodes in a row along x, kSpacing apart, each linked to the next.
  std::vector<NodeId> corridor(int n) {
    std::vector<NodeId> c;
    for (int i = 0; i < n; ++i) c.push_back(add(i * kSpacing, 0));
    for (int i = 0; i + 1 < n; ++i) link(c[i], c[i + 1]);
    return c;
  }
  EdgeId link(NodeId a, NodeId b) {
    OpEdge e;
    e.a = a;
    e.b = b;
    e.path = {g.nodes[a].pos, g.nodes[b].pos};
    e.length = distance(e.path[0], e.path[1]);
    g.edges.push_back(e);
    return EdgeId(g.edges.size() - 1);
  }
};

struct Runner {
  struct Bot {
    NodeId at;          // node reached last
    NodeId to;          // node driving to (== at standing)
    EdgeId edge;
    double along = 0, slow = 1.0;
    int progress = 0;   // last visit reached
    double stood = 0;   // s standing with a goal to go to, since it last set off
    size_t k = 0;       // visit driving to
    std::vector<NodeId> goals;
    bool done() const { return goals.empty() && to == at; }
  };
  const Tiny& t;
  ReservationConflicts rc;
  TrafficMap map;
  TrafficPlanner planner;
  std::vector<Bot> bots;
  std::vector<uint8_t> closed_edges;
  std::vector<uint8_t> passing_nodes;  // closed every round (a responder driving by), none: nowhere
  double min_gap = 1e9;
  double time = 0;
  std::vector<int> edges_driven_after_close;

  explicit Runner(Tiny& tiny) : t((tiny.g.build_adjacency(), tiny)), rc(reservation_conflicts(tiny.g, kClearance)) {
    map = make_traffic_map(tiny.g, rc, nullptr, nullptr, kSpeed);
    closed_edges.assign(tiny.g.edges.size(), 0);
  }
  void add(NodeId start, std::vector<NodeId> goals, double slow = 1.0) {
    Bot b;
    b.at = b.to = start;
    b.goals = std::move(goals);
    b.slow = slow;
    bots.push_back(b);
  }
  Vec2 pos(const Bot& b) const {
    if (b.to == b.at) return t.g.nodes[b.at].pos;
    const Vec2 p = t.g.nodes[b.at].pos, q = t.g.nodes[b.to].pos;
    return p + (b.along / t.g.edges[b.edge].length) * (q - p);
  }
  void replan() {
    std::vector<TrafficAgent> agents;
    for (size_t i = 0; i < bots.size(); ++i) {
      const Bot& b = bots[i];
      TrafficAgent a;
      if (b.to != b.at) {
        a.at = b.to;
        a.left = b.at;
        a.edge = b.edge;
        a.arrive = static_cast<int>(std::ceil((t.g.edges[b.edge].length - b.along) / (kSpeed * map.step)));
      } else {
        a.at = b.at;
      }
      a.goal = b.goals.empty() ? a.at : b.goals.front();
      a.rank = static_cast<double>(i);
      a.stood = b.stood;
      agents.push_back(a);
    }
    planner.plan(map, agents, nullptr, [&](EdgeId e) { return !closed_edges[e.index()]; }, nullptr, nullptr,
                 passing_nodes.empty() ? nullptr : &passing_nodes);
    for (Bot& b : bots) {
      b.progress = b.to != b.at ? -1 : 0;
      b.k = 0;
    }
  }
  std::vector<int> progress() const {
    std::vector<int> p;
    for (const Bot& b : bots) p.push_back(b.progress);
    return p;
  }
  // Runs until every bot has reached all its goals; false on a timeout.
  bool run(double limit, std::function<void(Runner&)> each_second = nullptr) {
    const double dt = 1.0 / 60;
    int64_t step = 0;
    while (time < limit) {
      if (step % 60 == 0) {
        if (each_second) each_second(*this);
        replan();
      }
      bool all = true;
      for (size_t i = 0; i < bots.size(); ++i) {
        Bot& b = bots[i];
        if (b.to == b.at) {
          if (!b.goals.empty() && b.at == b.goals.front()) {
            b.goals.erase(b.goals.begin());
            continue;
          }
          const auto& v = planner.visits(i);
          b.stood += b.goals.empty() ? 0 : dt;
          if (b.k + 1 < v.size() && planner.may_start(map, i, b.k + 1, progress())) {
            b.stood = 0;
            ++b.k;
            b.to = v[b.k].node;
            b.edge = v[b.k].via;
            b.along = 0;
            if (closed_edges[b.edge.index()]) edges_driven_after_close.push_back(b.edge.value());
          }
        } else {
          b.along += kSpeed * b.slow * dt;
          if (b.along >= t.g.edges[b.edge].length) {
            b.at = b.to;
            b.along = 0;
            b.progress = static_cast<int>(b.k);
          }
        }
        all = all && b.done();
      }
      for (size_t i = 0; i < bots.size(); ++i)
        for (size_t j = i + 1; j < bots.size(); ++j) min_gap = std::min(min_gap, distance(pos(bots[i]), pos(bots[j])));
      time += dt;
      ++step;
      if (all) return true;
    }
    return false;
  }
};

// A corridor of seven nodes with one passing bay: two AGVs meet head on.
TEST(Traffic, HeadOnSwapInACorridorUsesTheBay) {
  Tiny t;
  std::vector<NodeId> c;
  for (int i = 0; i < 7; ++i) c.push_back(t.add(i * kSpacing, 0));
  for (int i = 0; i + 1 < 7; ++i) t.link(c[i], c[i + 1]);
  const NodeId bay = t.add(3 * kSpacing, kSpacing);
  t.link(c[3], bay);
  Runner r(t);
  r.add(c[0], {c[6]});
  r.add(c[6], {c[0]}, 0.7);  // slower than its plan
  ASSERT_TRUE(r.run(60)) << "not there after 60 s";
  EXPECT_GE(r.min_gap, kClearance - 1e-9);
  // 9 m each at 1.5 m/s, one of them waiting in the bay for the other.
  EXPECT_LT(r.time, 20.0);
}

// A one-lane corridor of 20 nodes (28.5 m, longer than the 12 s the planner
// sees) with a bay by one end: two AGVs bound for each other's end meet head
// on in the middle, past where either window reached the other. The rescue
// sees one through: the other, which cannot get off its way on its own side,
// is seen out first, backs to the bay, and then goes on.
TEST(Traffic, HeadOnInACorridorLongerThanTheWindowIsRescued) {
  Tiny t;
  constexpr int kNodes = 20;
  std::vector<NodeId> c;
  for (int i = 0; i < kNodes; ++i) c.push_back(t.add(i * kSpacing, 0));
  for (int i = 0; i + 1 < kNodes; ++i) t.link(c[i], c[i + 1]);
  t.link(c[1], t.add(kSpacing, kSpacing));
  Runner r(t);
  ASSERT_GT(kNodes * kSpacing, r.map.window * r.map.step * kSpeed);
  r.add(c[0], {c[kNodes - 1]});
  r.add(c[kNodes - 1], {c[0]}, 0.8);
  ASSERT_TRUE(r.run(180)) << "still head on after 180 s; rescues " << r.planner.stats().rescues;
  EXPECT_GE(r.min_gap, kClearance - 1e-9);
  EXPECT_GE(r.planner.stats().rescues, 1);
  EXPECT_GE(r.planner.stats().escapes, 1);
}

// Four AGVs on a ring of eight, each bound for the node opposite: they must
// all turn the same way round.
TEST(Traffic, FourOnARingReachTheOppositeSide) {
  Tiny t;
  std::vector<NodeId> ring;
  const double radius = kSpacing / (2 * std::sin(M_PI / 8));
  for (int i = 0; i < 8; ++i) ring.push_back(t.add(radius * std::cos(i * M_PI / 4), radius * std::sin(i * M_PI / 4)));
  for (int i = 0; i < 8; ++i) t.link(ring[i], ring[(i + 1) % 8]);
  Runner r(t);
  for (int i = 0; i < 8; i += 2) r.add(ring[i], {ring[(i + 4) % 8]}, i == 2 ? 0.6 : 1.0);
  ASSERT_TRUE(r.run(120)) << "a knot on the ring";
  EXPECT_GE(r.min_gap, kClearance - 1e-9);
}

// Two rooms of 5 x 3 nodes joined by a one-lane corridor of three nodes:
// five AGVs on the outer column of each room are bound for the middle
// column of the other, all through the corridor (the inner column is the
// rooms' lane to it).
TEST(Traffic, TenThroughABottleneck) {
  Tiny t;
  // Room nodes by row and column: 3 * row + column; column 0 is the outer one.
  const auto room = [&](double x_outer, double dx) {
    std::vector<NodeId> n;
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 3; ++x) {
        n.push_back(t.add(x_outer + x * dx, y * kSpacing));
        if (x > 0) t.link(n[3 * y + x - 1], n[3 * y + x]);
        if (y > 0) t.link(n[3 * (y - 1) + x], n[3 * y + x]);
      }
    return n;
  };
  const std::vector<NodeId> left = room(0, kSpacing), right = room(8 * kSpacing, -kSpacing);
  NodeId prev = left[3 * 2 + 2];  // the middle of the left room's inner column
  for (int i = 0; i < 3; ++i) {
    const NodeId n = t.add((3 + i) * kSpacing, 2 * kSpacing);
    t.link(prev, n);
    prev = n;
  }
  t.link(prev, right[3 * 2 + 2]);
  Runner r(t);
  for (int y = 0; y < 5; ++y) r.add(left[3 * y], {right[3 * y + 1]}, 0.8 + 0.04 * y);
  for (int y = 0; y < 5; ++y) r.add(right[3 * y], {left[3 * (4 - y) + 1]});
  const bool through = r.run(300);
  int left_behind = 0;
  for (const auto& b : r.bots) left_behind += !b.done();
  ASSERT_TRUE(through) << left_behind << " not through the bottleneck in 300 s; repairs " << r.planner.stats().repairs
                       << " fallbacks " << r.planner.stats().fallbacks;
  EXPECT_GE(r.min_gap, kClearance - 1e-9);
  // One lane: about 4 s a crossing (6 m at 1.5 m/s) for each of ten, less what overlaps.
  EXPECT_LT(r.time, 120.0);
}

// A 3 x 4 grid: the edge an AGV is about to take closes mid-route; it goes
// round and never drives the closed edge.
TEST(Traffic, ABlockedEdgeMidRouteIsDrivenAround) {
  Tiny t;
  std::vector<NodeId> n;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) n.push_back(t.add(x * kSpacing, y * kSpacing));
  std::vector<EdgeId> bottom;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      if (x + 1 < 4) {
        const EdgeId e = t.link(n[y * 4 + x], n[y * 4 + x + 1]);
        if (y == 0) bottom.push_back(e);
      }
      if (y + 1 < 3) t.link(n[y * 4 + x], n[(y + 1) * 4 + x]);
    }
  Runner r(t);
  r.add(n[0], {n[3]});
  r.add(n[11], {n[8]});
  bool closed = false;
  ASSERT_TRUE(r.run(60, [&](Runner& run) {
    if (run.time >= 1.0 && !closed) {
      run.closed_edges[bottom[2].index()] = 1;  // the last edge of the straight way
      closed = true;
    }
  }));
  EXPECT_TRUE(closed);
  EXPECT_TRUE(r.edges_driven_after_close.empty());
  EXPECT_GE(r.min_gap, kClearance - 1e-9);
}

// The same plan twice: the planner is deterministic.
TEST(Traffic, PlansAreDeterministic) {
  Tiny t;
  std::vector<NodeId> c;
  for (int i = 0; i < 7; ++i) c.push_back(t.add(i * kSpacing, 0));
  for (int i = 0; i + 1 < 7; ++i) t.link(c[i], c[i + 1]);
  t.link(c[3], t.add(3 * kSpacing, kSpacing));
  Runner a(t), b(t);
  for (Runner* r : {&a, &b}) {
    r->add(c[0], {c[6]});
    r->add(c[6], {c[0]});
    r->replan();
  }
  for (size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(a.planner.visits(i).size(), b.planner.visits(i).size());
    for (size_t k = 0; k < a.planner.visits(i).size(); ++k) {
      EXPECT_EQ(a.planner.visits(i)[k].node, b.planner.visits(i)[k].node);
      EXPECT_EQ(a.planner.visits(i)[k].start, b.planner.visits(i)[k].start);
    }
  }
}

// A plan ending where ways meet pays TrafficPlanner::kKeepClear (20 steps).
// With a window of 8 steps, an AGV before a junction it cannot cross within
// the window gains less by moving than that and stands. Once it has stood
// kRescueAfter it is rescued, and the rescued AGV's plan may end on the
// junction: it used not to, so it stood on, the rescue never ended and no
// other could begin (the jam hall stood still from t = 40 s with the
// junction cost at 25 steps and the window at 24).
TEST(Traffic, TheRescuedAgvMovesOnToAJunction) {
  Tiny t;
  const std::vector<NodeId> c = t.corridor(12);
  t.g.build_adjacency();
  std::vector<uint8_t> junctions(t.g.nodes.size(), 0);
  for (int i = 1; i <= 6; ++i) junctions[c[i].index()] = 1;
  Runner r(t);
  r.map = make_traffic_map(t.g, r.rc, nullptr, &junctions, kSpeed, 0.5, 8);
  ASSERT_FALSE(r.map.keep_clear(c[0]));
  int clear_run = 0;  // keep-clear steps from c[0] on: more than the window
  for (size_t i = 1; i < c.size() && r.map.keep_clear(c[i]); ++i) clear_run += 2;
  ASSERT_GT(clear_run, r.map.window);
  ASSERT_LT(r.map.window, TrafficPlanner::kKeepClear);
  r.add(c[0], {c[11]});
  ASSERT_TRUE(r.run(120)) << "still standing before the junction after 120 s; rescues " << r.planner.stats().rescues;
  EXPECT_EQ(r.planner.stats().rescues, 1);
  // It stood until the rescue, then drove the 16.5 m at 1.5 m/s.
  EXPECT_GT(r.time, TrafficPlanner::kRescueAfter);
  EXPECT_LT(r.time, TrafficPlanner::kRescueAfter + 16);
}

// A rescue whose AGV cannot move passes on. A, the more senior, waits
// behind a place closed every round (a responder driving by: the distance
// fields do not see it, so A is not cut off from its goal). B stands before a
// run of junctions longer than the window, which only a rescue takes it
// over. A's rescue used to last for good, and B stood for good too.
TEST(Traffic, TheRescuePassesOnFromAnAgvThatCannotMove) {
  Tiny t;
  const std::vector<NodeId> a = t.corridor(5);
  std::vector<NodeId> b;
  for (int i = 0; i < 12; ++i) b.push_back(t.add(i * kSpacing, 10));
  for (int i = 0; i + 1 < 12; ++i) t.link(b[i], b[i + 1]);
  t.g.build_adjacency();
  std::vector<uint8_t> junctions(t.g.nodes.size(), 0);
  for (int i = 1; i <= 6; ++i) junctions[b[i].index()] = 1;
  Runner r(t);
  r.map = make_traffic_map(t.g, r.rc, nullptr, &junctions, kSpeed, 0.5, 8);
  r.passing_nodes.assign(t.g.nodes.size(), 0);
  r.passing_nodes[a[2].index()] = 1;
  r.add(a[0], {a[4]});
  r.add(b[0], {b[11]});
  EXPECT_FALSE(r.run(120));
  EXPECT_TRUE(r.bots[1].done()) << "B still standing; rescues " << r.planner.stats().rescues;
  EXPECT_FALSE(r.bots[0].done());
  EXPECT_EQ(r.bots[0].at, a[1]);  // short of the closed place
  EXPECT_GE(r.planner.stats().abandoned, 1);
}

// Two AGVs each committed to the rest of an edge, into places that touch
// (B drives 1 -> 2; A arrives at S, beside B's edge). A is planned after B
// and finds no plan, so the two are searched as a group (repair): keeping
// A off S cannot be planned, and keeping B off its edge cannot either. The
// second used to come back as the same plan, so the constraint tree grew
// one such child per node until its limit (259 searches in this round).
TEST(Traffic, AConstraintOnTheEdgeAnAgvIsDrivingEndsTheRepair) {
  Tiny t;
  const std::vector<NodeId> c = t.corridor(4);
  const NodeId side = t.add(1.5 * kSpacing, 1.0);  // 1.0 m from edge 1-2, under the clearance
  const NodeId far = t.add(1.5 * kSpacing, 3.0);
  const EdgeId in = t.link(far, side);
  const EdgeId e12(1);
  t.g.build_adjacency();
  const ReservationConflicts rc = reservation_conflicts(t.g, kClearance);
  ASSERT_NE(std::find(rc.edge_near_nodes[e12].begin(), rc.edge_near_nodes[e12].end(), side), rc.edge_near_nodes[e12].end());
  const TrafficMap map = make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed);
  std::vector<TrafficAgent> agents(2);
  agents[0].at = c[2], agents[0].left = c[1], agents[0].edge = e12, agents[0].arrive = 2, agents[0].goal = c[3];
  agents[0].rank = 0;
  agents[1].at = side, agents[1].left = far, agents[1].edge = in, agents[1].arrive = 1, agents[1].goal = side;
  agents[1].rank = 1;
  TrafficPlanner planner;
  planner.plan(map, agents);
  EXPECT_LT(planner.stats().searches, 16);
  EXPECT_EQ(planner.stats().repairs, 0);
  EXPECT_EQ(planner.stats().fallbacks, 1);  // A stands this round
  EXPECT_EQ(planner.visits(1).size(), 1u);
}

// Where the plan has an agent at step t (its last visit begun by then).
NodeId node_at(const std::vector<Visit>& plan, int t) {
  NodeId at = plan.front().node;
  for (const Visit& v : plan)
    if (v.arrive <= t) at = v.node;
  return at;
}

// The search names a state's step in 8 bits of its queue key: a window it
// cannot name is refused where the map is made, not planned wrong.
TEST(Traffic, AWindowPastTheQueueKeyIsRefused) {
  Tiny t;
  t.corridor(3);
  t.g.build_adjacency();
  const ReservationConflicts rc = reservation_conflicts(t.g, kClearance);
  EXPECT_NO_THROW(make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed, 0.5, (1 << kStepBits) - 1));
  EXPECT_THROW(make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed, 0.5, 1 << kStepBits), std::invalid_argument);
  EXPECT_THROW(make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed, 0.5, 0), std::invalid_argument);
}

// A responder is coming down the corridor: the AGV standing in its way
// drives off it into the side spur by kYieldFrom, and stays off.
TEST(Traffic, AgvsGiveWayToAResponderOnTheMove) {
  Tiny t;
  const std::vector<NodeId> c = t.corridor(5);
  const NodeId spur = t.add(2 * kSpacing, 2 * kSpacing);
  t.link(c[2], spur);
  t.g.build_adjacency();
  const ReservationConflicts rc = reservation_conflicts(t.g, kClearance);
  const TrafficMap m = make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed);
  TrafficAgent a;
  a.at = a.goal = c[2];  // it would rather stay where it is
  std::vector<uint8_t> yield_node(t.g.nodes.size(), 0), yield_edge(t.g.edges.size(), 0);
  for (NodeId n : c) yield_node[n.index()] = 1;  // the responder's way: the whole corridor
  for (size_t e = 0; e + 1 < t.g.edges.size(); ++e) yield_edge[e] = 1;
  TrafficPlanner p;
  p.plan(m, {a}, nullptr, nullptr, &yield_node, &yield_edge);
  const std::vector<Visit>& plan = p.visits(0);
  for (int step = TrafficPlanner::kYieldFrom; step <= m.window; ++step)
    EXPECT_EQ(node_at(plan, step), spur) << "step " << step;
  // Without the responder it stays.
  p.plan(m, {a});
  EXPECT_EQ(p.visits(0).size(), 1u);
}

// A responder driving by closes its place for this round only: the AGV never
// plans onto it, but its goal beyond is not cut off, so it comes up to the
// place and waits there. Closed for good (a responder standing), the goal is
// cut off and the AGV stays where it is.
TEST(Traffic, APassingClosureKeepsAgvsOffWithoutCuttingTheirGoalOff) {
  Tiny t;
  const std::vector<NodeId> c = t.corridor(5);
  t.g.build_adjacency();
  const ReservationConflicts rc = reservation_conflicts(t.g, kClearance);
  const TrafficMap m = make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed);
  TrafficAgent a;
  a.at = c[0];
  a.goal = c[4];
  std::vector<uint8_t> passing_node(t.g.nodes.size(), 0), passing_edge(t.g.edges.size(), 0);
  passing_node[c[3].index()] = 1;
  TrafficPlanner p;
  p.plan(m, {a}, nullptr, nullptr, nullptr, nullptr, &passing_node, &passing_edge);
  const std::vector<Visit>& plan = p.visits(0);
  for (int step = 0; step <= m.window; ++step) EXPECT_NE(node_at(plan, step), c[3]) << "step " << step;
  EXPECT_EQ(plan.back().node, c[2]);
  p.plan(m, {a}, [&](NodeId n) { return n != c[3]; });
  ASSERT_EQ(p.visits(0).size(), 1u);
  EXPECT_EQ(p.visits(0)[0].node, c[0]);
}

// A responder is held up by an AGV standing still: asked to make way, it
// leaves its node by kMakeWayBy, though its goal is where it stands.
TEST(Traffic, AnAgvAskedToMakeWayLeavesItsNode) {
  Tiny t;
  const std::vector<NodeId> c = t.corridor(4);
  t.g.build_adjacency();
  const ReservationConflicts rc = reservation_conflicts(t.g, kClearance);
  const TrafficMap m = make_traffic_map(t.g, rc, nullptr, nullptr, kSpeed);
  TrafficAgent a;
  a.at = a.goal = c[1];
  a.make_way = true;
  TrafficPlanner p;
  p.plan(m, {a});
  const std::vector<Visit>& plan = p.visits(0);
  ASSERT_GT(plan.size(), 1u);
  for (int step = TrafficPlanner::kMakeWayBy; step <= m.window; ++step) {
    const NodeId n = node_at(plan, step);
    EXPECT_NE(n, c[1]) << "step " << step;
    for (NodeId x : rc.node_conflicts[c[1]]) EXPECT_NE(n, x) << "step " << step;
  }
}

}  // namespace
}  // namespace wire::engine
