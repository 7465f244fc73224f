#include "engine/sim/metrics.hpp"

namespace wire::engine {

EpisodeMetrics compute_metrics(const SimContext& c, const SimState& st) {
  EpisodeMetrics m;
  const EpisodeCounters& k = st.counters;
  m.reward = k.reward;  // the team reward: every responder receives the same
  // n_O is the number of operations per device, so that sum n_i / (n_O N) is
  // the share of all operations completed (the paper reports 92.7%, which the
  // total count in place of n_O would cap at 1/N).
  const double total = static_cast<double>(st.tasks.size());
  m.rate_s = total > 0 ? k.ops_done / total : 1.0;
  // V^f now (Defs. 4, 8): nodes with an incident open or failed.
  IdVec<NodeId, uint8_t> in_vf(c.L.gp.nodes.size(), 0);
  int unresolved = 0;
  for (const Incident& inc : st.incidents)
    if (inc.state == IncidentState::open || inc.state == IncidentState::failed) {
      in_vf[inc.node] = 1;
      ++unresolved;
    }
  int n_vf_now = 0, n_vf_ever = 0, n_vf_done = 0;
  for (size_t n = 0; n < st.vf_ever.size(); ++n) {
    n_vf_now += in_vf[n];
    if (!st.vf_ever[n]) continue;
    ++n_vf_ever;
    if (!in_vf[n]) ++n_vf_done;
  }
  m.rate_f = c.L.gp.nodes.empty() ? 0.0 : static_cast<double>(n_vf_now) / c.L.gp.nodes.size();
  m.rate_sf = n_vf_ever > 0 ? static_cast<double>(n_vf_done) / n_vf_ever : 1.0;
  m.loss = k.loss_value;
  m.ops_done = k.ops_done;
  m.ops_on_time = k.ops_on_time;
  m.ops_late = k.ops_late;
  m.ops_missed = k.ops_missed;
  m.ops_open = k.ops_open;
  for (const Incident& inc : st.incidents)
    if (inc.state == IncidentState::open || inc.state == IncidentState::resolved || inc.state == IncidentState::failed)
      ++m.incidents;
  m.rate_unresolved = m.incidents > 0 ? unresolved / m.incidents : 0.0;
  m.incidents_resolved = k.incidents_resolved;
  m.incidents_failed = k.incidents_failed;
  m.incidents_no_impact = k.incidents_no_impact;
  m.chain_fires = k.chain_fires;
  m.safe_distance_breaches = k.safe_distance_breaches;
  m.safe_distance_seconds = k.safe_distance_seconds;
  m.deadline_violations = k.deadline_violations;
  m.resource_exhaustions = k.resource_exhaustions;
  m.agv_contacts = k.agv_contacts;
  m.responder_contacts = k.responder_contacts;
  m.agv_static_contacts = k.agv_static_contacts;
  m.responder_held_seconds = k.responder_held_seconds;
  m.agv_held_seconds = k.agv_held_seconds;
  m.agv_wait_share = k.agv_task_seconds > 0 ? k.agv_wait_seconds / k.agv_task_seconds : 0;
  m.agv_longest_stand = k.agv_longest_stand;
  m.agv_metres_per_op = k.ops_done > 0 ? k.agv_metres / k.ops_done : 0;
  m.sim_time = st.time;
  m.blew_up = st.blew_up ? 1 : 0;
  return m;
}

std::vector<std::pair<std::string, double>> metric_list(const EpisodeMetrics& m) {
  return {{"reward", m.reward},
          {"rate_s", m.rate_s},
          {"rate_f", m.rate_f},
          {"rate_sf", m.rate_sf},
          {"rate_unresolved", m.rate_unresolved},
          {"loss", m.loss},
          {"ops_done", m.ops_done},
          {"ops_on_time", m.ops_on_time},
          {"ops_late", m.ops_late},
          {"ops_missed", m.ops_missed},
          {"ops_open", m.ops_open},
          {"incidents", m.incidents},
          {"incidents_resolved", m.incidents_resolved},
          {"incidents_failed", m.incidents_failed},
          {"incidents_no_impact", m.incidents_no_impact},
          {"chain_fires", m.chain_fires},
          {"safe_distance_breaches", m.safe_distance_breaches},
          {"safe_distance_seconds", m.safe_distance_seconds},
          {"deadline_violations", m.deadline_violations},
          {"resource_exhaustions", m.resource_exhaustions},
          {"agv_contacts", m.agv_contacts},
          {"responder_contacts", m.responder_contacts},
          {"agv_static_contacts", m.agv_static_contacts},
          {"responder_held_seconds", m.responder_held_seconds},
          {"agv_held_seconds", m.agv_held_seconds},
          {"agv_wait_share", m.agv_wait_share},
          {"agv_longest_stand", m.agv_longest_stand},
          {"agv_metres_per_op", m.agv_metres_per_op},
          {"sim_time", m.sim_time},
          {"blew_up", m.blew_up}};
}

}  // namespace wire::engine
