// Responders: suppression as the simulation runs it, 60 Hz physics under the
// 4 Hz fire update, against Q(t) = Q0 exp(-n t / tau).
#include "engine/sim/responders.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/policy/policy.hpp"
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

}  // namespace
}  // namespace wire::engine
