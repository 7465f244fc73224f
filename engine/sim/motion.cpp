#include "engine/sim/motion.hpp"


namespace wire::engine {

Vec2 place_position(const SimContext& c, const GraphPlace& p, double* heading) {
  if (p.at_node()) return c.L.gp.nodes[p.from].pos;
  return c.edge_point(p.edge, p.from, p.along, heading);
}

NodeId nearest_node(const SimContext& c, const GraphPlace& p) {
  if (p.at_node()) return p.from;
  return p.along <= 0.5 * c.edge_length(p.edge) ? p.from : p.to;
}

Vec2 lane_position(const SimContext& c, const GraphPlace& p, double* heading) {
  if (p.at_node()) return c.L.lanes.g.nodes[p.from].pos;
  return c.lane_point(p.edge, p.from, p.along, heading);
}

NodeId agv_gp_node(const SimContext& c, const Agv& a) {
  const GraphPlace& p = a.place;
  const NodeId n = p.at_node() || p.along <= 0.5 * c.lane_length(p.edge) ? p.from : p.to;
  return c.L.lanes.gp_node[n];
}

std::vector<NodeId> plan_route(const SimContext& c, NodeId from, NodeId to, OperationGraph::NodeFilter node_ok,
                               OperationGraph::EdgeFilter edge_ok) {
  return c.L.gp.shortest_path(from, to, node_ok, edge_ok);
}

NodeDistances route_distances(const SimContext& c, NodeId from, OperationGraph::NodeFilter node_ok) {
  return c.L.gp.distances_from(from, node_ok);
}

}  // namespace wire::engine
