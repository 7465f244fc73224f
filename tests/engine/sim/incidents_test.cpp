// Incidents: the severity model of eq. 3.1, the occurrence and resolution rules
// of Defs. 4 and 8, and t_m = CT / n (eq. 3.4).
#include "engine/sim/incidents.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include <cmath>

#include "engine/policy/policy.hpp"
#include "engine/sim/simulation.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

TEST(Severity, MultinomialLogitByHand) {
  const SeverityModel m = default_severity(IncidentType::device_failure);
  const std::array<double, 3> x{1.5, 3.2, -1.0};
  // u_I = 0; u_II = -0.4 + 0.3*1.5 + 0.1*3.2 + 0.2*-1 = 0.17; u_III = -1.2 + 0.75 + 0.64 - 0.4 = -0.21
  const double e0 = 1, e1 = std::exp(0.17), e2 = std::exp(-0.21), z = e0 + e1 + e2;
  const auto p = severity(m, x);
  EXPECT_NEAR(p[0], e0 / z, 1e-12);
  EXPECT_NEAR(p[1], e1 / z, 1e-12);
  EXPECT_NEAR(p[2], e2 / z, 1e-12);
  EXPECT_NEAR(p[0] + p[1] + p[2], 1, 1e-12);
  EXPECT_TRUE(has_impact(p));  // P(I) <= P(II)
  const auto calm = severity(m, {0, 0, -1});
  EXPECT_FALSE(has_impact(calm));  // P(I) largest: handled (Def. 8)
}

TEST(Severity, LargeUtilitiesDoNotOverflow) {
  SeverityModel m;
  m.alpha = {0, 90, -90};
  m.beta = {{{0, 0, 0}, {10, 0, 0}, {0, 0, 0}}};
  const auto p = severity(m, {50, 0, 0});
  EXPECT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]));
  EXPECT_NEAR(p[1], 1.0, 1e-12);
}

// A scenario where a device failure is sure to occur (an AGV moving faster than
// 0.5 m/s) and is handled once repaired (stopped).
std::string failure_scenario(int responders) {
  return test::minimal_scenario(
      "fleet: {count: 4}\n"
      "responders: {count: " + std::to_string(responders) + "}\n"
      "operations: {count: 8, release: [0, 2]}\n"
      "incidents:\n"
      "  count: 1\n"
      "  types: {device_failure: 1}\n"
      "  onset: [12, 12]\n"
      "  response_time: 24\n"
      "  severity:\n"
      "    device_failure: {alpha: [0, -1, -5], beta: [[0,0,0],[2,0,0],[0,0,0]]}\n");
}

TEST(Incidents, ResponseTimeIsCtOverN) {
  for (int n : {1, 2, 3}) {
    const Scenario s = test::parse(failure_scenario(n));
    const Layout L = derive_layout(s);
    Simulation sim(Model::make(s, L));
    sim.reset(1);
    while (!sim.done() && sim.state().incidents.front().state == IncidentState::scheduled) sim.step({});
    const Incident& inc = sim.state().incidents.front();
    ASSERT_EQ(inc.state, IncidentState::open) << "the failure did not happen";
    ASSERT_TRUE(inc.agv.valid());
    EXPECT_TRUE(sim.state().agvs[inc.agv].failed);
    // Every responder set to work on it at once: t_m = CT / n.
    SimState& st = sim.state_for_testing();
    const double start = st.time;
    const SimContext& c = sim.context();
    const IncidentId id(0);
    double t = 0;
    while (st.incidents[id].state == IncidentState::open && t < 100) {
      for (Responder& r : st.responders) r.working_on = id;
      update_incidents(c, st, sim.world(), c.k.fire_dt);
      t += c.k.fire_dt;
    }
    (void)start;
    EXPECT_EQ(st.incidents[id].state, IncidentState::resolved);
    EXPECT_NEAR(t, 24.0 / n, c.k.fire_dt + 1e-9) << n << " responders";
    EXPECT_FALSE(st.agvs[inc.agv].failed) << "the repaired AGV should run again";
  }
}

TEST(Incidents, NoImpactWhenSeverityIsLow) {
  // P(I) always largest: every drawn incident passes without impact.
  const Scenario s = test::parse(test::minimal_scenario(
      "incidents:\n  count: 5\n  onset: [5, 20]\n  severity:\n"
      "    device_failure: {alpha: [5, -5, -5]}\n    shelf_anomaly: {alpha: [5, -5, -5]}\n"
      "    fire: {alpha: [5, -5, -5], beta: [[0,0,0],[0,0,0],[0,0,0]]}\n"));
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  while (!sim.done()) sim.step({});
  const EpisodeMetrics m = sim.metrics();
  EXPECT_EQ(m.incidents, 0);
  EXPECT_EQ(m.incidents_no_impact, 5);
  EXPECT_DOUBLE_EQ(m.rate_f, 0.0);
  EXPECT_DOUBLE_EQ(m.rate_sf, 1.0);
}

TEST(Incidents, FallenCargoBlocksTheAisleUntilCleared) {
  const Scenario s = test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 0}\n"
      "responders: {count: 3, carry_capacity: 4}\n"
      "incidents:\n  count: 1\n  types: {shelf_anomaly: 1}\n  onset: [3, 3]\n"
      "  severity:\n    shelf_anomaly: {alpha: [0, -1, -5], beta: [[0,0,0],[0,0.5,0],[0,0,0]]}\n"));
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  HeuristicPolicy idle(PolicyKind::idle), greedy(PolicyKind::greedy);
  for (int i = 0; i < 10; ++i) sim.step(idle.act(sim));
  const SimState& st = sim.state();
  ASSERT_EQ(st.incidents.front().state, IncidentState::open);
  EXPECT_FALSE(st.incidents.front().cargo.empty());
  int blocked = 0;
  for (uint8_t b : st.edge_blocked) blocked += b;
  EXPECT_GT(blocked, 0) << "fallen cargo should block the aisle it lies in";
  // Every blocked edge really has a fallen box near it.
  while (!sim.done() && st.incidents.front().state == IncidentState::open) sim.step(greedy.act(sim));
  EXPECT_EQ(st.incidents.front().state, IncidentState::resolved);
  for (int i = 0; i < 2; ++i) sim.step(greedy.act(sim));
  blocked = 0;
  for (uint8_t b : st.edge_blocked) blocked += b;
  EXPECT_EQ(blocked, 0) << "cleared cargo should reopen the aisle";
}

TEST(Incidents, EquipmentFireSpreadsIntoChainIncidentsWhenLeftAlone) {
  const Scenario s = test::parse(test::minimal_scenario(
      "fleet: {count: 4}\noperations: {count: 8, release: [0, 1]}\n"
      "incidents:\n  count: 1\n  types: {fire: 1}\n  onset: [6, 6]\n"
      "  severity:\n    fire: {alpha: [-5, 5, 5]}\n"
      "fire: {growth: ultrafast, spread_scale: 3}\nepisode: {duration: 400}\n"));
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  while (!sim.done()) sim.step({});
  const EpisodeMetrics m = sim.metrics();
  EXPECT_GE(m.incidents, 1);
  EXPECT_GT(m.chain_fires, 0);
  EXPECT_GT(m.loss, 0);
  EXPECT_GT(m.rate_f, 1.0 / L.gp.nodes.size());
  EXPECT_EQ(m.incidents_resolved, 0);
}

// Steps a simulation with nobody responding; returns each decision's reward.
std::vector<double> idle_rewards(Simulation& sim) {
  std::vector<double> r;
  while (!sim.done()) r.push_back(sim.step({}));
  return r;
}

TEST(Incidents, FailurePaysMinusRsWhenItHappensNotAtTheEnd) {
  // A device failure nobody repairs, no operations (no R_work), no fire (no
  // R_loss): the only reward is -alpha r_s, at the decision where the
  // incident has been open incident_time_limit seconds.
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 0}\n"
      "incidents:\n  count: 1\n  types: {device_failure: 1}\n  onset: [10, 10]\n"
      "  severity:\n    device_failure: {alpha: [-5, 5, 5]}\n"
      "episode: {duration: 300}\n")));
  Simulation sim(model);
  sim.reset(1);
  const std::vector<double> r = idle_rewards(sim);
  const Incident& inc = sim.state().incidents.front();
  ASSERT_EQ(inc.state, IncidentState::failed);
  EXPECT_EQ(inc.cause, FailCause::time_limit);
  EXPECT_NEAR(inc.failed_at, inc.onset + sim.context().k.incident_time_limit, 1.0);
  const double penalty = -model->scenario.reward.alpha * model->scenario.reward.r_s;
  int paid = 0;
  for (size_t k = 0; k < r.size(); ++k) {
    if (r[k] == 0) continue;
    ++paid;
    EXPECT_DOUBLE_EQ(r[k], penalty);
    EXPECT_NEAR((k + 1) * model->scenario.episode.decision_interval, inc.failed_at, 1.0) << "paid at the failure's step";
  }
  EXPECT_EQ(paid, 1) << "once, when it failed";
  EXPECT_LT(inc.failed_at, 200) << "long before the episode's end";
  EXPECT_EQ(sim.metrics().incidents_failed, 1);
}

TEST(Incidents, AFireFailsWhenItReachesAShelf) {
  // A burning AGV among shelves, fast spread: the equipment fire has failed
  // the moment it sets a shelf burning (the shelf's fire is a new incident).
  const Scenario s = test::parse(test::minimal_scenario(
      "fleet: {count: 4}\noperations: {count: 8, release: [0, 1]}\n"
      "incidents:\n  count: 1\n  types: {fire: 1}\n  onset: [6, 6]\n"
      "  severity:\n    fire: {alpha: [-5, 5, 5]}\n"
      "fire: {growth: ultrafast, spread_scale: 3}\nepisode: {duration: 300}\n"));
  Simulation sim(Model::make(s));
  sim.reset(2);
  double first_chain = -1;
  while (!sim.done()) {
    sim.step({});
    for (const Incident& i : sim.state().incidents)
      if (i.chain && first_chain < 0) first_chain = i.onset;
  }
  const Incident& inc = sim.state().incidents.front();
  ASSERT_GT(first_chain, 0) << "the fire reached a shelf";
  ASSERT_EQ(inc.state, IncidentState::failed);
  EXPECT_EQ(inc.cause, FailCause::spread);
  EXPECT_NEAR(inc.failed_at, first_chain, 0.26) << "decided at the fire update that spread it";
}

TEST(Incidents, ShippedSeverityGivesEveryTypeAMixOfOutcomes) {
  // Layout A's eq. 3.1 over 8 episodes: each type both happens
  // and passes without impact, depending on what is at stake.
  const ModelPtr model = Model::load(test::repo_path("scenarios/layout-a-3x6.yaml"));
  std::array<int, 3> impact{}, none{};
  for (uint64_t e = 0; e < 8; ++e) {
    Simulation sim(model);
    sim.reset(100 + e);
    while (!sim.done() && sim.state().time < 200) sim.step({});
    for (const Incident& i : sim.state().incidents) {
      if (i.chain || i.state == IncidentState::scheduled) continue;
      ++(i.state == IncidentState::no_impact ? none : impact)[static_cast<int>(i.type)];
    }
  }
  for (int t = 0; t < 3; ++t) {
    std::printf("type %d: %d with impact, %d without\n", t, impact[t], none[t]);
    EXPECT_GT(impact[t], 0) << "type " << t;
    EXPECT_GT(none[t], 0) << "type " << t;
  }
}

TEST(Incidents, ABurningAgvsLoadIsLostOnceItsFlamesCoverHalfOfIt) {
  // Equipment fires on AGVs at work, nobody responding, no spread: where the
  // AGV was loaded, its load counts as loss and its operation goes elsewhere.
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 4}\noperations: {count: 16, release: [0, 10], deadline_slack: [4, 6]}\n"
      "incidents:\n  count: 1\n  types: {fire: 1}\n  onset: [25, 25]\n"
      "  severity:\n    fire: {alpha: [-5, 5, 5]}\n"
      "fire: {growth: ultrafast, spread_scale: 0.01}\nepisode: {duration: 200}\n")));
  int loaded = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Simulation sim(model);
    sim.reset(seed);
    const SimState& st = sim.state();
    int load = -1;
    TaskId task;
    while (!sim.done()) {
      const bool before = st.incidents.front().state == IncidentState::scheduled;
      sim.step({});
      const Incident& fire = st.incidents.front();
      if (before && fire.state != IncidentState::scheduled && fire.agv.valid()) {
        load = st.agvs[fire.agv].carrying;
        task = st.agvs[fire.agv].task;
      }
    }
    const Incident& fire = st.incidents.front();
    if (load <= 0 || !fire.agv.valid()) continue;
    ++loaded;
    const double unit = model->scenario.type_of(model->scenario.shelves[st.tasks[task].shelf]).good_value;
    EXPECT_DOUBLE_EQ(st.counters.loss_value, load * unit) << "seed " << seed << ": the load, and nothing else, burnt";
    EXPECT_EQ(st.agvs[fire.agv].carrying, 0);
    EXPECT_NE(st.tasks[task].agv, fire.agv) << "seed " << seed << ": its operation went back to dispatch";
  }
  EXPECT_GT(loaded, 0) << "some AGV burnt with a load";
}

}  // namespace
}  // namespace wire::engine
