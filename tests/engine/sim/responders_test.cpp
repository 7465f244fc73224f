// Responders: suppression as the simulation runs it, 60 Hz physics under the
// 4 Hz fire update, against Q(t) = Q0 exp(-n t / tau); cargo cleared only
// when delivered to a drop zone.
#include "engine/sim/responders.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "engine/policy/policy.hpp"
#include "engine/sim/fire.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/simulation.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

// One equipment fire at t = 6 s, no spread, nobody else on the floor.
ModelPtr fire_model() {
  return Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 2, release: [0, 1]}\n"
      "incidents:\n  count: 1\n  types: {fire: 1}\n  onset: [6, 6]\n"
      "  severity:\n    fire: {alpha: [-5, 5, 5]}\n"
      "fire: {growth: fast, spread_scale: 0.01}\nepisode: {duration: 120, physics_rate: 60, decision_interval: 1}\n")));
}

// The open fire's HRR after `spraying` responders spray it for one decision
// (60 physics steps, 4 fire updates), beside the HRR it started from.
std::pair<double, double> one_second_of_spray(int spraying) {
  Simulation sim(fire_model());
  sim.reset(3);
  while (!sim.done() && (sim.state().incidents.empty() || sim.state().incidents.front().state != IncidentState::open))
    sim.step({});
  const Incident& inc = sim.state().incidents.front();
  EXPECT_EQ(inc.type, IncidentType::fire);
  // Let it grow a while, then stand the responders beside it.
  for (int i = 0; i < 20; ++i) sim.step({});
  SimState& st = sim.state_for_testing();
  const NodeId near = responder_node_near(sim.context(), st.fire.clusters[inc.cluster].centre);
  std::vector<ResponderAction> act(st.responders.size());
  for (size_t i = 0; i < st.responders.size(); ++i) {
    Responder& r = st.responders[i];
    r.place = {near, near, kNoEdge, 0};
    r.pos = sim.context().L.gp.nodes[near].pos;
    r.speed = 0;
    if (static_cast<int>(i) < spraying) act[i] = {ActionKind::respond, kNoNode};
  }
  for (int i = 0; i < spraying; ++i) EXPECT_TRUE(sim.options(ResponderId(i)).respond.valid()) << "responder " << i << " in range";
  const double q0 = st.fire.clusters[inc.cluster].hrr;
  sim.step(act);
  return {q0, sim.state().fire.clusters[inc.cluster].hrr};
}

TEST(Responders, SuppressionAtTheRealStepRatioIsExpMinusNTOverTau) {
  const double tau = fire_model()->scenario.fire.suppression_tau;
  for (int n : {1, 2, 3}) {
    const auto [q0, q1] = one_second_of_spray(n);
    ASSERT_GT(q0, 10) << "the fire has grown";
    // Each physics step adds its dt for each responder spraying; each fire
    // update decays by exp(-responder-seconds / tau): over the decision's
    // 1 s, exp(-n / tau), not exp(-60 n / tau) as a count of steps would give.
    EXPECT_NEAR(q1, q0 * std::exp(-n * 1.0 / tau), 1e-6 * q0) << n << " responders";
  }
}

// Stands responder r at the responder-reachable node nearest p.
void stand_near(Simulation& sim, int r, Vec2 p) {
  SimState& st = sim.state_for_testing();
  const NodeId n = responder_node_near(sim.context(), p);
  Responder& me = st.responders[r];
  me.place = {n, n, kNoEdge, 0};
  me.pos = sim.context().L.gp.nodes[n].pos;
  me.speed = 0;
}

// Turns responder 0 where it stands, then stands it at the G' nodes
// nearest, until a drop there would put its boxes down on free floor away
// from any drop zone; false when none would.
bool face_free_floor(Simulation& sim) {
  SimState& st = sim.state_for_testing();
  const SimContext& c = sim.context();
  std::vector<NodeId> near;
  for (size_t n = 0; n < c.L.gp.nodes.size(); ++n)
    if (c.L.responder_reachable[NodeId(static_cast<int32_t>(n))]) near.push_back(NodeId(static_cast<int32_t>(n)));
  const Vec2 from = st.responders[0].pos;
  std::stable_sort(near.begin(), near.end(), [&](NodeId x, NodeId y) {
    return distance(c.L.gp.nodes[x].pos, from) < distance(c.L.gp.nodes[y].pos, from);
  });
  for (NodeId n : near) {
    stand_near(sim, 0, c.L.gp.nodes[n].pos);
    for (double yaw : {0.0, 0.5 * M_PI, M_PI, -0.5 * M_PI}) {
      st.responders[0].yaw = yaw;
      const ActionOptions o = sim.options(ResponderId(0));
      if (o.drop && !o.at_drop_zone) return true;
    }
  }
  return false;
}

TEST(Responders, ADropOutsideADropZoneKeepsTheIncidentOpen) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 0}\n"
      "responders: {count: 3, carry_capacity: 4}\n"
      "incidents:\n  count: 1\n  types: {shelf_anomaly: 1}\n  onset: [3, 3]\n"
      // Any box in the way, or carried and not yet delivered, has impact.
      "  severity:\n    shelf_anomaly: {alpha: [0, -1, -5], beta: [[0,0,0],[0,5,0],[0,0,0]]}\n")));
  Simulation sim(model);  // the scenario's seed
  for (int i = 0; i < 10; ++i) sim.step({});
  const SimState& st = sim.state();
  const Incident& inc = st.incidents.front();
  ASSERT_EQ(inc.state, IncidentState::open);
  // The boxes in the way, picked up one by one and put down again away from
  // any drop zone: the incident never resolves, and every box is its again.
  std::vector<ResponderAction> act(st.responders.size());
  int moved = 0;
  for (int round = 0; round < 12 && inc.state == IncidentState::open; ++round) {
    BodyId box = kNoBody;
    for (BodyId b : inc.cargo)
      if (cargo_in_the_way(sim.context(), sim.world(), b)) box = b;
    if (!box.valid()) break;
    const BodyState bs = sim.world().state(box);
    stand_near(sim, 0, {bs.pos.x, bs.pos.y});
    const BodyId reach = sim.options(ResponderId(0)).pickup;
    if (std::find(inc.cargo.begin(), inc.cargo.end(), reach) == inc.cargo.end()) continue;  // none of its boxes in reach
    act[0] = {ActionKind::pickup, kNoNode};
    sim.step(act);
    ASSERT_EQ(st.responders[0].carrying, 1);
    EXPECT_EQ(inc.state, IncidentState::open) << "carried, not yet delivered";
    ASSERT_TRUE(face_free_floor(sim));
    act[0] = {ActionKind::drop, kNoNode};
    sim.step(act);
    EXPECT_EQ(inc.state, IncidentState::open) << "dropped where it is no safer";
    EXPECT_TRUE(cargo_in_the_way(sim.context(), sim.world(), inc.cargo.back())) << "the dropped box is the incident's";
    act[0] = {};
    ++moved;
  }
  EXPECT_GT(moved, 0);
  EXPECT_EQ(inc.state, IncidentState::open);
  // Delivered to a drop zone, the boxes are cleared and the incident can end.
  HeuristicPolicy greedy(PolicyKind::greedy);
  while (!sim.done() && inc.state == IncidentState::open) sim.step(greedy.act(sim));
  EXPECT_EQ(inc.state, IncidentState::resolved);
}

// Off a drop zone a responder puts its boxes down only on free floor: in a
// row ahead of it beyond what its corners sweep turning, apart, off the
// shelves, away from the AGVs. There they come to rest where they were put.
TEST(Responders, CargoIsPutDownOnlyOnFreeFloorAndStaysThere) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 0}\nresponders: {count: 1, carry_capacity: 4}\nincidents: {count: 0}\n")));
  Simulation sim(model);
  sim.step({});
  SimState& st = sim.state_for_testing();
  const SimContext& c = sim.context();
  std::vector<ResponderAction> act(1);
  // Three boxes picked up before (from no incident).
  const int carried = 3;
  st.responders[0].carrying = carried;
  st.responders[0].carried_types.assign(carried, 0);
  st.responders[0].carried_from.assign(carried, kNone);
  ASSERT_TRUE(face_free_floor(sim));
  Responder& r = st.responders[0];
  // Not against a shelf: its face 0.6 m ahead, the boxes would be in it.
  {
    const Responder keep = r;
    const Shelf& sh = c.s.shelves.front();
    r.pos = sh.pos + Vec2{0, -(0.5 * c.s.type_of(sh).size.y + 0.6)};
    r.yaw = 0.5 * M_PI;
    EXPECT_FALSE(sim.options(ResponderId(0)).drop) << "boxes into a shelf";
    r = keep;
  }
  // Nor beside an AGV.
  {
    Agv& a = st.agvs[AgvId(0)];
    const Vec2 keep = a.pos;
    a.pos = r.pos + rotate({1.0, 0.3}, r.yaw);
    EXPECT_FALSE(sim.options(ResponderId(0)).drop) << "boxes against an AGV";
    a.pos = keep;
  }
  ASSERT_TRUE(sim.options(ResponderId(0)).drop);
  const size_t before = st.floor_cargo.size();
  act[0] = {ActionKind::drop, kNoNode};
  sim.step(act);
  ASSERT_EQ(st.floor_cargo.size(), before + static_cast<size_t>(carried));
  EXPECT_EQ(st.responders[0].carrying, 0);
  std::vector<BodyState> put;
  for (size_t k = before; k < st.floor_cargo.size(); ++k) put.push_back(sim.world().state(st.floor_cargo[k].body));
  // In a row, apart, and out of the responder's way when it turns on the spot.
  const Vec3 box = c.cargo_size[0];
  for (const BodyState& b : put)
    EXPECT_GT(rect_distance({b.pos.x, b.pos.y}, {box.x, box.y}, b.yaw(), st.responders[0].pos, {}, 0), c.responder_half_diagonal);
  for (size_t k = 0; k + 1 < put.size(); ++k)
    EXPECT_GT(rect_distance({put[k].pos.x, put[k].pos.y}, {box.x, box.y}, put[k].yaw(), {put[k + 1].pos.x, put[k + 1].pos.y},
                            {box.x, box.y}, put[k + 1].yaw()),
              0.02)
        << "boxes " << k << " and " << k + 1;
  act[0] = {};
  for (int i = 0; i < 4; ++i) sim.step(act);  // two seconds
  for (size_t k = 0; k < put.size(); ++k) {
    const BodyState now = sim.world().state(st.floor_cargo[before + k].body);
    EXPECT_LT(distance(Vec2{now.pos.x, now.pos.y}, Vec2{put[k].pos.x, put[k].pos.y}), 0.05) << "box " << k << " moved";
    EXPECT_GT(now.pos.z, 0.0) << "box " << k << " under the floor";
    EXPECT_LT(std::hypot(now.lin_vel.x, now.lin_vel.y, now.lin_vel.z), 0.1) << "box " << k << " still moving";
  }
}

// Stands responder 0 at a node from which a neighbour is shut (`closed`, or
// the edge to it blocked by cargo) and asks it to move there; false when no
// such pair exists. The move must not be offered, nor made.
bool try_to_enter(Simulation& sim, const std::function<bool(NodeId)>& closed) {
  const SimContext& c = sim.context();
  for (size_t m = 0; m < c.L.gp.nodes.size(); ++m) {
    const NodeId from(static_cast<int32_t>(m));
    if (!responder_may_enter(c, sim.state(), from)) continue;
    for (auto l = c.L.gp.links_begin(from); l != c.L.gp.links_end(from); ++l) {
      const NodeId to = l->node;
      if (!c.L.responder_reachable[to] || !(closed(to) || sim.state().edge_blocked[l->edge])) continue;
      stand_near(sim, 0, c.L.gp.nodes[from].pos);
      if (sim.state().responders[0].place.from != from) continue;
      const auto moves = sim.options(ResponderId(0)).moves;
      EXPECT_EQ(std::find(moves.begin(), moves.end(), to), moves.end()) << "node " << to << " offered";
      std::vector<ResponderAction> act(sim.state().responders.size());
      act[0] = {ActionKind::move, to};
      const double before = distance(sim.state().responders[0].pos, c.L.gp.nodes[to].pos);
      sim.step(act);
      EXPECT_GE(distance(sim.state().responders[0].pos, c.L.gp.nodes[to].pos), before - 1e-6) << "it did not go in";
      return true;
    }
  }
  return false;
}

TEST(Responders, CannotPassAFallenBox) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 0}\n"
      "incidents:\n  count: 1\n  types: {shelf_anomaly: 1}\n  onset: [3, 3]\n"
      "  severity:\n    shelf_anomaly: {alpha: [0, -1, -5], beta: [[0,0,0],[0,5,0],[0,0,0]]}\n")));
  Simulation sim(model);
  for (int i = 0; i < 10; ++i) sim.step({});
  ASSERT_TRUE(try_to_enter(sim, [&](NodeId n) { return sim.state().node_blocked[n] != 0; })) << "no box on a node";
}

TEST(Responders, CannotEnterTheFire) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 2, release: [0, 1]}\n"
      "incidents:\n  count: 1\n  types: {fire: 1}\n  onset: [6, 6]\n"
      "  severity:\n    fire: {alpha: [-5, 5, 5]}\n"
      "fire: {growth: ultrafast}\nepisode: {duration: 200}\n")));
  Simulation sim(model);
  for (int i = 0; i < 90; ++i) sim.step({});
  const auto hot = [&](NodeId n) {
    return temperature_at(sim.context(), sim.state(), sim.context().L.gp.nodes[n].pos) >= sim.context().k.impassable_temperature;
  };
  ASSERT_TRUE(try_to_enter(sim, hot)) << "no node hot enough beside a cool one";
}

TEST(Responders, AFireDisabledAgvIsClearedAndItsOperationGoesToAnother) {
  // An equipment fire on an AGV at work; greedy responders. Over a few seeds
  // some burning AGV had an operation whose goods it had not yet loaded.
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 4}\noperations: {count: 12, release: [0, 20], deadline_slack: [4, 6]}\n"
      "incidents:\n  count: 1\n  types: {fire: 1}\n  onset: [15, 15]\n"
      "  severity:\n    fire: {alpha: [-5, 5, 5]}\n"
      "fire: {spread_scale: 0.01}\nepisode: {duration: 300}\n")));
  int handed_over = 0, repaired = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    Simulation sim(model);
    sim.reset(seed);
    HeuristicPolicy greedy(PolicyKind::greedy);
    const SimState& st = sim.state();
    std::vector<std::pair<TaskId, int>> before(st.agvs.size());  // each AGV's task and load just before the fire
    TaskId unloaded = kNone;
    AgvId taken_by;  // the first AGV the unloaded operation went to after the fire
    bool taken_by_failed = false;  // ... and whether that AGV was still stopped then
    while (!sim.done()) {
      const bool waiting = st.incidents.front().state == IncidentState::scheduled;
      if (waiting)
        for (size_t i = 0; i < st.agvs.size(); ++i) before[i] = {st.agvs[AgvId(static_cast<int32_t>(i))].task, st.agvs[AgvId(static_cast<int32_t>(i))].carrying};
      sim.step(greedy.act(sim));
      const Incident& fire = st.incidents.front();
      if (waiting && fire.state != IncidentState::scheduled && fire.agv.valid()) {
        const auto [task, load] = before[static_cast<size_t>(fire.agv.value())];
        if (task.valid() && load == 0 && st.agvs[fire.agv].carrying == 0) unloaded = task;
        EXPECT_FALSE(st.agvs[fire.agv].task.valid() && st.agvs[fire.agv].carrying == 0) << "seed " << seed << ": it gave its task up";
      }
      if (unloaded.valid() && !taken_by.valid() && st.tasks[unloaded].agv.valid()) {
        taken_by = st.tasks[unloaded].agv;
        taken_by_failed = st.agvs[taken_by].failed;
      }
    }
    const Incident& fire = st.incidents.front();
    if (fire.type != IncidentType::fire || !fire.agv.valid()) continue;
    if (unloaded.valid()) {
      // It went back to dispatch, and to an AGV that could drive: another one,
      // or the burnt one once repaired.
      EXPECT_FALSE(taken_by_failed) << "seed " << seed;
      handed_over += taken_by.valid() && taken_by != fire.agv;
    }
    // The fire's end left a device failure at the burnt AGV to clear.
    const auto repair = std::find_if(st.incidents.begin(), st.incidents.end(), [&](const Incident& i) {
      return i.type == IncidentType::device_failure && i.agv == fire.agv && i.chain;
    });
    if (fire.state == IncidentState::resolved || fire.cleared) {
      ASSERT_NE(repair, st.incidents.end()) << "seed " << seed;
      if (repair->state == IncidentState::resolved || repair->cleared) {
        ++repaired;
        EXPECT_FALSE(st.agvs[fire.agv].failed) << "seed " << seed << ": repaired, it drives again";
      }
    }
  }
  EXPECT_GT(handed_over, 0) << "another AGV took an operation over";
  EXPECT_GT(repaired, 0) << "a burnt AGV was cleared";
}

}  // namespace
}  // namespace wire::engine
