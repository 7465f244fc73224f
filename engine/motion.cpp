#include "engine/motion.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace wire::engine {

Vec2 place_position(const SimContext& c, const GraphPlace& p, double* heading) {
  if (p.at_node()) return c.L.gp.nodes[p.from].pos;
  return c.edge_point(p.edge, p.from, p.along, heading);
}

NodeId nearest_node(const SimContext& c, const GraphPlace& p) {
  if (p.at_node()) return p.from;
  return p.along <= 0.5 * c.edge_length(p.edge) ? p.from : p.to;
}

namespace {

void dijkstra(const SimContext& c, NodeId from, NodeId stop_at, const std::function<bool(NodeId)>& node_ok,
              const std::function<bool(EdgeId)>& edge_ok, std::vector<double>& dist, std::vector<NodeId>& prev) {
  const OperationGraph& g = c.L.gp;
  dist.assign(g.nodes.size(), std::numeric_limits<double>::infinity());
  prev.assign(g.nodes.size(), kNoNode);
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[from] = 0;
  q.push({0, from});
  while (!q.empty()) {
    const auto [d, n] = q.top();
    q.pop();
    if (d > dist[n]) continue;
    if (n == stop_at) return;
    for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
      if (edge_ok && !edge_ok(l->edge)) continue;
      if (node_ok && !node_ok(l->node)) continue;
      const double nd = d + g.edges[l->edge].length;
      if (nd < dist[l->node] || (nd == dist[l->node] && n < prev[l->node])) {
        dist[l->node] = nd;
        prev[l->node] = n;
        q.push({nd, l->node});
      }
    }
  }
}

}  // namespace

std::vector<NodeId> plan_route(const SimContext& c, NodeId from, NodeId to, const std::function<bool(NodeId)>& node_ok,
                               const std::function<bool(EdgeId)>& edge_ok) {
  if (from == to) return {from};
  std::vector<double> dist;
  std::vector<NodeId> prev;
  dijkstra(c, from, to, node_ok, edge_ok, dist, prev);
  if (prev[to] == kNoNode) return {};
  std::vector<NodeId> path;
  for (NodeId n = to; n != kNoNode; n = prev[n]) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<double> route_distances(const SimContext& c, NodeId from, const std::function<bool(NodeId)>& node_ok) {
  std::vector<double> dist;
  std::vector<NodeId> prev;
  dijkstra(c, from, kNoNode, node_ok, nullptr, dist, prev);
  return dist;
}

}  // namespace wire::engine
