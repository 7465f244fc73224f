// Metrics: V^f per the paper's Defs. 4 and 8 (a node joins V^f when an
// incident occurs there and leaves it when the incident is handled), rate_f
// at the episode's end, and rate_unresolved.
#include "engine/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/policy/policy.hpp"
#include "engine/sim/simulation.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

// One device failure sure to happen at t = 12 s, with impact.
ModelPtr one_failure() {
  return Model::make(test::parse(test::minimal_scenario(
      "fleet: {count: 3}\noperations: {count: 6, release: [0, 2]}\n"
      "incidents:\n  count: 1\n  types: {device_failure: 1}\n  onset: [12, 12]\n  response_time: 10\n"
      "  severity:\n    device_failure: {alpha: [0, -1, -5], beta: [[0,0,0],[2,0,0],[0,0,0]]}\n")));
}

EpisodeMetrics run(const ModelPtr& model, PolicyKind kind, std::vector<double>* rate_f_over_time = nullptr) {
  Simulation sim(model);
  sim.reset(2);
  HeuristicPolicy p(kind);
  while (!sim.done()) {
    sim.step(p.act(sim));
    if (rate_f_over_time) rate_f_over_time->push_back(sim.metrics().rate_f);
  }
  return sim.metrics();
}

TEST(Metrics, ANodeLeavesVfWhenItsIncidentIsHandled) {
  const ModelPtr model = one_failure();
  const double one_node = 1.0 / model->layout.gp.nodes.size();
  std::vector<double> rate_f;
  const EpisodeMetrics handled = run(model, PolicyKind::greedy, &rate_f);
  ASSERT_EQ(handled.incidents, 1);
  ASSERT_EQ(handled.incidents_resolved, 1);
  // In V^f while open (Def. 4), out once handled (Def. 8).
  EXPECT_NE(std::find(rate_f.begin(), rate_f.end(), one_node), rate_f.end()) << "the node joined V^f";
  EXPECT_DOUBLE_EQ(handled.rate_f, 0.0);
  EXPECT_DOUBLE_EQ(handled.rate_sf, 1.0);
  EXPECT_DOUBLE_EQ(handled.rate_unresolved, 0.0);
  // Left alone, it stays: open at the end counts as failed.
  const EpisodeMetrics idle = run(model, PolicyKind::idle);
  ASSERT_EQ(idle.incidents, 1);
  EXPECT_DOUBLE_EQ(idle.rate_f, one_node);
  EXPECT_DOUBLE_EQ(idle.rate_sf, 0.0);
  EXPECT_DOUBLE_EQ(idle.rate_unresolved, 1.0);
}

TEST(Metrics, NoIncidentsNoLoss) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario("incidents: {count: 0}\n")));
  const EpisodeMetrics m = run(model, PolicyKind::idle);
  EXPECT_DOUBLE_EQ(m.rate_f, 0.0);
  EXPECT_DOUBLE_EQ(m.rate_sf, 1.0);
  EXPECT_DOUBLE_EQ(m.rate_unresolved, 0.0);
}

// An operation not done by the end is missed; it is open as well when its
// deadline lies past the end: the episode stopped before it was due.
TEST(Metrics, OperationsNotYetDueAtTheEndAreOpen) {
  const auto with = [](const char* ops) {
    return run(Model::make(test::parse(test::minimal_scenario(
                   std::string("episode: {duration: 30}\nincidents: {count: 0}\noperations: ") + ops + "\n"))),
               PolicyKind::idle);
  };
  // Released a second before the end, due long after it.
  const EpisodeMetrics late_release = with("{count: 6, release: [29, 29], deadline_slack: [40, 40]}");
  EXPECT_EQ(late_release.ops_done, 0);
  EXPECT_EQ(late_release.ops_missed, 6);
  EXPECT_EQ(late_release.ops_open, 6);
  // Released at once with no time to spare: every deadline has passed by the end.
  const EpisodeMetrics overdue = with("{count: 6, release: [0, 0], deadline_slack: [0.001, 0.001]}");
  EXPECT_EQ(overdue.ops_on_time, 0);
  EXPECT_GT(overdue.ops_missed, 0);
  EXPECT_EQ(overdue.ops_open, 0);
  EXPECT_EQ(overdue.ops_done + overdue.ops_missed, 6);
}

}  // namespace
}  // namespace wire::engine
