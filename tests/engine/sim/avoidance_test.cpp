// Responders among AGVs: the rooms each keeps out of, against hand-computed
// gaps; a responder stops short of an AGV, overtakes one in a two-lane
// corridor, and an AGV does not set off into a responder (whole episodes:
// simulation_test.cpp).
#include "engine/sim/avoidance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/policy/policy.hpp"
#include "engine/sim/motion.hpp"
#include "engine/sim/simulation.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

ModelPtr quiet_model(const std::string& extra = "") {
  return Model::make(test::parse(test::minimal_scenario("fleet: {count: 2}\noperations: {count: 0}\nincidents: {count: 0}\n" + extra)));
}

// A lane node of a two-lane corridor and the one-way lane edge leaving it.
bool lane_edge(const SimContext& c, EdgeId& e, NodeId& from) {
  const LaneGraph& L = c.L.lanes;
  for (size_t k = 0; k < L.g.edges.size(); ++k)
    if (L.one_way[k] && L.g.edges[k].a.index() >= c.L.gp.nodes.size() && L.g.edges[k].b.index() >= c.L.gp.nodes.size()) {
      e = EdgeId(k);
      from = L.g.edges[k].a;
      return true;
    }
  return false;
}

// Puts AGV 0 at lane node n facing `yaw`, standing; AGV 1 out of the way.
void stand_agv(Simulation& sim, NodeId n, double yaw) {
  SimState& st = sim.state_for_testing();
  Agv& a = st.agvs[0];
  a.place = {n, n, kNoEdge, 0};
  a.pos = sim.context().L.lanes.g.nodes[n].pos;
  a.yaw = yaw;
  a.speed = 0;
}

// A quiet floor and a lane edge inside a two-lane corridor (`from` its start).
class AvoidanceOnALane : public ::testing::Test {
 protected:
  void SetUp() override {
    sim.reset(1);
    ASSERT_TRUE(lane_edge(c, e, from));
  }
  Simulation sim{quiet_model()};
  const SimContext& c = sim.context();
  EdgeId e;
  NodeId from;
};

TEST_F(AvoidanceOnALane, GapToAStandingAgvIsTheFootprintsDistance) {
  stand_agv(sim, from, 0.0);
  const Vec2 p = sim.state().agvs[0].pos;
  const double ax = 0.5 * c.s.fleet.size.x, ay = 0.5 * c.s.fleet.size.y;
  const double rx = 0.5 * c.s.responders.size.x, ry = 0.5 * c.s.responders.size.y;
  // Face to face along x, then along y, then overlapping.
  EXPECT_NEAR(gap_to_agvs(c, sim.state(), p + Vec2{ax + rx + 0.2, 0}, 0.0), 0.2, 1e-9);
  EXPECT_NEAR(gap_to_agvs(c, sim.state(), p + Vec2{0, -(ay + ry + 0.1)}, 0.0), 0.1, 1e-9);
  EXPECT_NEAR(gap_to_agvs(c, sim.state(), p + Vec2{ax + rx - 0.05, 0}, 0.0), -0.05, 1e-9);
}

TEST_F(AvoidanceOnALane, AMovingAgvClaimsTheRestOfItsEdgeNotWhatLiesBehind) {
  SimState& st = sim.state_for_testing();
  Agv& a = st.agvs[0];
  const OpEdge& ed = c.L.lanes.g.edges[e];
  a.place = {from, ed.b, e, 0.0};
  a.speed = 1.0;
  a.next_ready = false;
  double heading = 0;
  a.pos = c.lane_point(e, from, 0.0, &heading);
  a.yaw = heading;
  const Vec2 ahead = c.lane_point(e, from, ed.length, nullptr);  // where it will be: its edge's end
  const Vec2 dir{std::cos(heading), std::sin(heading)};
  const Vec2 behind = a.pos - (0.5 * c.s.fleet.size.x + 0.5 * c.s.responders.size.x + 0.3) * dir;
  EXPECT_LT(gap_to_agvs(c, st, ahead, heading), 0.0) << "its edge's end is its room";
  EXPECT_NEAR(gap_to_agvs(c, st, behind, heading), 0.3, 1e-9);
  // Stopped by a failure it claims its footprint only.
  a.speed = 0;
  EXPECT_GT(gap_to_agvs(c, st, ahead, heading), kBodyMargin);
}

TEST_F(AvoidanceOnALane, AnAgvDoesNotSetOffIntoAResponder) {
  SimState& st = sim.state_for_testing();
  const OpEdge& ed = c.L.lanes.g.edges[e];
  Responder& r = st.responders[0];
  r.pos = c.lane_point(e, from, 0.5 * ed.length, nullptr);  // on the lane, half way
  EXPECT_FALSE(lane_edge_clear_of_responders(c, st, e, from));
  // Every responder far from the edge: it may go.
  for (Responder& o : st.responders) {
    o.pos = c.lane_point(e, from, 0.5 * ed.length, nullptr) + Vec2{0, 40.0};
    ASSERT_GT(distance(o.pos, c.L.lanes.g.nodes[from].pos), ed.length + 3.0);
  }
  EXPECT_TRUE(lane_edge_clear_of_responders(c, st, e, from));
}

// Drives responder 0 along G' toward `goal` for `steps` decisions, each
// physics step checking it never overlaps an AGV.
double drive_toward(Simulation& sim, NodeId goal, int steps) {
  const SimContext& c = sim.context();
  const Vec2 rs{c.s.responders.size.x, c.s.responders.size.y}, as{c.s.fleet.size.x, c.s.fleet.size.y};
  double worst = -1e9;
  for (int k = 0; k < steps && !sim.done(); ++k) {
    std::vector<ResponderAction> act(sim.state().responders.size());
    act[0] = move_toward(c, sim.state(), ResponderId(0), goal);
    sim.step(act, [&] {
      const Responder& r = sim.state().responders[0];
      for (const Agv& a : sim.state().agvs) worst = std::max(worst, rect_penetration(r.pos, rs, r.yaw, a.pos, as, a.yaw));
    });
  }
  return worst;
}

TEST(Avoidance, AResponderStopsShortOfAFailedAgvAndCanStillRepairIt) {
  // A device failure on an AGV at work; the responder drives at it.
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 2, release: [0, 1]}\n"
      "incidents:\n  count: 1\n  types: {device_failure: 1}\n  onset: [8, 8]\n"
      "  severity:\n    device_failure: {alpha: [-5, 5, 5]}\nepisode: {duration: 120}\n")));
  Simulation sim(model);
  sim.reset(2);
  while (!sim.done() && (sim.state().incidents.empty() || sim.state().incidents.front().state != IncidentState::open)) sim.step({});
  ASSERT_FALSE(sim.done());
  const Agv& agv = sim.state().agvs[sim.state().incidents.front().agv];
  ASSERT_TRUE(agv.failed);
  const NodeId goal = responder_node_near(sim.context(), &sim.state(), agv.pos);
  const double worst = drive_toward(sim, goal, 40);
  EXPECT_LE(worst, 1e-3) << "the responder drove into the AGV";
  EXPECT_LT(distance(sim.state().responders[0].pos, agv.pos), sim.context().k.respond_range) << "it got near enough to repair it";
}

TEST_F(AvoidanceOnALane, AResponderOvertakesAFailedAgvInATwoLaneCorridor) {
  const OperationGraph& gp = c.L.gp;
  // G' nodes behind and beyond the lane edge.
  const NodeId u = c.L.lanes.gp_node[from], v = c.L.lanes.gp_node[c.L.lanes.g.edges[e].b];
  const auto other = [&](NodeId n, NodeId not_this) {
    for (auto l = gp.links_begin(n); l != gp.links_end(n); ++l)
      if (l->node != not_this) return l->node;
    return kNoNode;
  };
  const NodeId behind = other(u, v), beyond = other(v, u);
  ASSERT_TRUE(behind.valid() && beyond.valid());
  // The AGV broke down in the responder's lane; the responder comes up behind it.
  stand_agv(sim, c.L.lanes.g.edges[e].b, std::atan2((gp.nodes[v].pos - gp.nodes[u].pos).y, (gp.nodes[v].pos - gp.nodes[u].pos).x));
  SimState& st = sim.state_for_testing();
  st.agvs[0].failed = true;
  Responder& r = st.responders[0];
  r.place = {behind, behind, kNoEdge, 0};
  r.pos = gp.nodes[behind].pos;
  r.speed = 0;
  for (size_t i = 1; i < st.responders.size(); ++i) st.responders[i].pos = r.pos + Vec2{0, 40.0};  // out of it
  const double worst = drive_toward(sim, beyond, 30);
  EXPECT_LE(worst, 1e-3) << "the responder drove into the AGV";
  EXPECT_EQ(sim.state().responders[0].place.from, beyond) << "it did not get past: at (" << sim.state().responders[0].pos.x << ", "
      << sim.state().responders[0].pos.y << "), held " << sim.state().counters.responder_held_seconds << " s; AGV at (" << st.agvs[0].pos.x << ", "
      << st.agvs[0].pos.y << "); from " << gp.nodes[behind].pos.x << "," << gp.nodes[behind].pos.y << " to " << gp.nodes[beyond].pos.x << "," << gp.nodes[beyond].pos.y;
}

}  // namespace
}  // namespace wire::engine
