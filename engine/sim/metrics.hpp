// The paper's evaluation indices (eqs. 3.18-3.21), exactly as written, plus
// the losses, late operations and constraint violations of an episode.
// V^f follows Defs. 4 and 8: a node joins when an incident occurs there and
// leaves when its incidents are handled; so it is, at any time, the nodes
// with an incident open or failed.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

struct EpisodeMetrics {
  double reward = 0;    // R (eq. 3.18): mean over responders of their episode reward
  double rate_s = 0;    // eq. 3.19: sum n_i / (n_O N), n_O operations per device
  double rate_f = 0;    // eq. 3.20: n_vf / n_V, |V^f| at the end (Defs. 4, 8: in on occurrence, out on success) over |V'|
  double rate_sf = 0;   // eq. 3.21: n'_vf / n_vf, nodes whose incidents were all handled over nodes that had any
  double rate_unresolved = 0;  // incidents not handled over incidents (with impact); 0 when there were none
  double loss = 0;      // value of goods destroyed
  double ops_done = 0, ops_on_time = 0, ops_late = 0, ops_missed = 0;
  // Of the missed, those whose deadline lies past the episode's end: the
  // episode stopped before they were due (operations released late).
  double ops_open = 0;
  double incidents = 0, incidents_resolved = 0, incidents_failed = 0, incidents_no_impact = 0, chain_fires = 0;
  double safe_distance_breaches = 0, safe_distance_seconds = 0;  // eq. 3.3
  double deadline_violations = 0;                                 // eq. 3.2
  double resource_exhaustions = 0;
  double agv_contacts = 0;
  double responder_contacts = 0;
  double agv_static_contacts = 0;  // physics steps x AGVs overlapping a shelf or obstacle
  double responder_held_seconds = 0;
  double agv_held_seconds = 0;
  double agv_wait_share = 0;      // of AGV time on operations, standing waiting for the way
  double agv_longest_stand = 0;   // s: the longest one AGV with work stood waiting (for the way, or its turn at a station) at a time: a jam shows here
  double agv_metres_per_op = 0;   // driven per operation done
  double sim_time = 0;
  double blew_up = 0;
};

EpisodeMetrics compute_metrics(const SimContext& c, const SimState& st);

// (name, value) in a fixed order, for tables, JSON and CSV.
std::vector<std::pair<std::string, double>> metric_list(const EpisodeMetrics& m);

}  // namespace wire::engine
