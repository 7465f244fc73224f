// An episode's timeline for `wire simulate --trace` (docs/model.md, "Trace"):
// the systems record events as they happen (only while tracing is on, so an
// untraced step records and allocates nothing); the caller drains them after
// each decision and writes them, with one line per decision, as JSON lines.
#pragma once

#include <string>
#include <vector>

#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

inline void record(SimState& st, const TraceEvent& e) {
  if (st.trace.on) st.trace.events.push_back(e);
}

// One JSON object (no newline) for an event, or for the decision just taken
// (its reward, open incidents, loss, operations done, every fire's HRR).
std::string trace_event_json(const SimContext& c, const SimState& st, const TraceEvent& e, int episode);
std::string trace_step_json(const SimState& st, double reward, int episode);

}  // namespace wire::engine
