#include "engine/sim/trace.hpp"

#include <cstdio>

namespace wire::engine {
namespace {

const char* kind_name(TraceKind k) {
  switch (k) {
    case TraceKind::onset: return "onset";
    case TraceKind::responders: return "responders";
    case TraceKind::goods_lost: return "goods_lost";
    case TraceKind::failed: return "failed";
    case TraceKind::resolved: return "resolved";
    case TraceKind::cleared: return "cleared";
    case TraceKind::op_blocked: return "op_blocked";
    case TraceKind::op_released: return "op_released";
  }
  return "?";
}

// Appends printf-formatted text to s.
template <class... A>
void add(std::string& s, const char* fmt, A... a) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, fmt, a...);
  s.append(buf, static_cast<size_t>(std::max(0, std::min(n, static_cast<int>(sizeof buf) - 1))));
}

}  // namespace

std::string trace_event_json(const SimContext& c, const SimState& st, const TraceEvent& e, int episode) {
  std::string s;
  add(s, "{\"episode\":%d,\"t\":%.3f,\"event\":\"%s\"", episode, e.time, kind_name(e.kind));
  if (e.incident >= 0) {
    const Incident& inc = st.incidents[static_cast<size_t>(e.incident)];
    add(s, ",\"incident\":%d,\"type\":\"%s\"", e.incident, to_string(inc.type));
    if (e.kind == TraceKind::onset) {
      add(s, ",\"node\":%d,\"severity\":%.4f,\"p\":[%.4f,%.4f,%.4f],\"chain\":%s", inc.node.value(), e.value, e.p[0], e.p[1],
          e.p[2], inc.chain ? "true" : "false");
      if (inc.agv.valid()) add(s, ",\"agv\":%d", inc.agv.value());
      if (inc.shelf >= 0) add(s, ",\"shelf\":\"%s\"", c.s.shelves[static_cast<size_t>(inc.shelf)].id.c_str());
    }
  }
  switch (e.kind) {
    case TraceKind::responders: add(s, ",\"%s\":%d", st.incidents[e.incident].type == IncidentType::fire ? "spraying" : "working", e.count); break;
    case TraceKind::goods_lost:
      add(s, ",\"goods\":%d,\"value\":%.6g,\"fire\":%d", e.count, e.value, e.cluster);
      if (e.where >= 0) add(s, ",\"shelf\":\"%s\"", c.s.shelves[static_cast<size_t>(e.where)].id.c_str());  // else an AGV's load (its incident)
      break;
    case TraceKind::failed: add(s, ",\"cause\":\"%s\"", to_string(e.cause)); break;
    case TraceKind::op_blocked:
    case TraceKind::op_released: add(s, ",\"task\":%d,\"agv\":%d", e.count, e.where); break;
    default: break;
  }
  s += '}';
  return s;
}

std::string trace_step_json(const SimState& st, double reward, int episode) {
  std::string s;
  add(s, "{\"episode\":%d,\"t\":%.3f,\"event\":\"step\",\"reward\":%.6g,\"open\":%d,\"loss\":%.6g,\"ops_done\":%d,\"fires\":[", episode,
      st.time, reward, st.counters.incidents_open, st.counters.loss_value, st.counters.ops_done);
  bool first = true;
  for (size_t k = 0; k < st.fire.clusters.size(); ++k) {
    const FireCluster& f = st.fire.clusters[k];
    if (!f.alive) continue;
    add(s, "%s{\"fire\":%zu,\"hrr\":%.1f,\"packages\":%d}", first ? "" : ",", k, f.hrr, f.packages);
    first = false;
  }
  s += "]}";
  return s;
}

}  // namespace wire::engine
