#include "engine/layout/graph_io.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace wire::engine {
namespace {

// Six decimals (µm) keep files short and stable.
double r6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;
}

nlohmann::json point(Vec2 p) { return nlohmann::json::array({r6(p.x), r6(p.y)}); }

}  // namespace

std::string roles_string(uint8_t roles) {
  std::string out;
  const std::pair<uint8_t, const char*> names[] = {
      {kStation, "station"}, {kAccess, "access"}, {kJunction, "junction"}, {kDeadEnd, "dead_end"}, {kWaypoint, "waypoint"}};
  for (const auto& [bit, name] : names)
    if (roles & bit) out += (out.empty() ? "" : "+") + std::string(name);
  return out.empty() ? "corridor" : out;
}

LayoutSummary summarise(const Scenario& s, const Layout& L) {
  LayoutSummary m;
  m.shelves = static_cast<int>(s.shelves.size());
  m.goods = s.total_goods();
  m.g_nodes = static_cast<int>(L.g.nodes.size());
  m.g_edges = static_cast<int>(L.g.edges.size());
  m.gp_nodes = static_cast<int>(L.gp.nodes.size());
  m.gp_edges = static_cast<int>(L.gp.edges.size());
  return m;
}

std::string graph_json(const Scenario& s, const Layout& L) {
  using nlohmann::json;
  json j;
  j["format"] = "wire-graph";
  j["version"] = 1;
  j["scenario"] = s.name;
  j["floor"] = point(s.floor.size);
  j["raster"] = r6(s.floor.raster);
  j["agv_half_width"] = r6(L.agv_half_width);
  json nodes = json::array();
  for (size_t i = 0; i < L.gp.nodes.size(); ++i) {
    const OpNode& n = L.gp.nodes[i];
    json shelves = json::array();
    for (int sh : n.shelves) shelves.push_back(s.shelves[sh].id);
    json node = {{"id", i},
                 {"pos", point(n.pos)},
                 {"roles", roles_string(n.roles)},
                 {"zone", n.zone},
                 {"w", r6(n.w)},
                 {"f", r6(n.f)},
                 {"shelves", shelves},
                 {"responder_reachable", L.responder_reachable.empty() ? true : bool(L.responder_reachable[i])}};
    if (n.station >= 0) node["station"] = s.stations[n.station].id;
    nodes.push_back(std::move(node));
  }
  json edges = json::array();
  for (size_t i = 0; i < L.gp.edges.size(); ++i) {
    const OpEdge& e = L.gp.edges[i];
    json path = json::array();
    for (Vec2 p : e.path) path.push_back(point(p));
    edges.push_back({{"id", i}, {"a", e.a.value()}, {"b", e.b.value()}, {"length", r6(e.length)}, {"path", path}});
  }
  json access = json::array();
  for (const ShelfAccess& a : L.gp.access)
    access.push_back({{"shelf", s.shelves[a.shelf].id}, {"face", face_name(a.face)}, {"node", a.node.value()},
                      {"approach", r6(a.approach)}});
  j["operation_graph"] = {{"nodes", nodes}, {"edges", edges}, {"access", access}};
  json gn = json::array(), ge = json::array();
  for (size_t i = 0; i < L.g.nodes.size(); ++i) {
    const PhysNode& n = L.g.nodes[i];
    const bool shelf = n.kind == PhysNode::Kind::shelf;
    gn.push_back({{"id", i},
                  {"kind", shelf ? "shelf" : to_string(s.stations[n.index].kind)},
                  {"ref", shelf ? s.shelves[n.index].id : s.stations[n.index].id},
                  {"pos", point(n.pos)},
                  {"w", r6(n.w)},
                  {"node", n.op_node.value()}});
  }
  for (const PhysEdge& e : L.g.edges) ge.push_back({{"a", e.a}, {"b", e.b}, {"d", r6(e.d)}});
  j["physical_graph"] = {{"nodes", gn}, {"edges", ge}};
  return j.dump(1) + "\n";
}

std::string graph_dot(const Scenario& s, const Layout& L) {
  std::ostringstream o;
  char buf[256];
  o << "// G' of scenario " << s.name << ": node positions in points at 36 pt/m; draw with neato -n -Tsvg\n";
  o << "graph operation_graph {\n";
  o << "  graph [splines=false, overlap=true, outputorder=edgesfirst];\n";
  o << "  node [shape=circle, width=0.12, height=0.12, fixedsize=true, fontsize=6, style=filled];\n";
  for (size_t i = 0; i < L.gp.nodes.size(); ++i) {
    const OpNode& n = L.gp.nodes[i];
    const char* colour = (n.roles & kStation) ? "#d04040" : (n.roles & kAccess) ? "#30a0a0" : "#2050b0";
    std::snprintf(buf, sizeof buf, "  n%zu [pos=\"%.2f,%.2f!\", fillcolor=\"%s\", xlabel=\"%zu\", tooltip=\"%s %s w=%g\"];\n",
                  i, n.pos.x * 36, n.pos.y * 36, colour, i, roles_string(n.roles).c_str(), n.zone.c_str(), n.w);
    o << buf;
  }
  for (const OpEdge& e : L.gp.edges) {
    std::snprintf(buf, sizeof buf, "  n%d -- n%d [len=%.3f, tooltip=\"%.2f m\"];\n", e.a.value(), e.b.value(), e.length, e.length);
    o << buf;
  }
  o << "}\n";
  return o.str();
}

}  // namespace wire::engine
