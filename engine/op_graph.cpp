#include "engine/op_graph.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace wire::engine {

void OperationGraph::build_adjacency() {
  offsets_.assign(nodes.size() + 1, 0);
  for (const OpEdge& e : edges) {
    ++offsets_[e.a + 1];
    ++offsets_[e.b + 1];
  }
  for (size_t i = 0; i < nodes.size(); ++i) offsets_[i + 1] += offsets_[i];
  links_.resize(offsets_.back());
  std::vector<int32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (size_t e = 0; e < edges.size(); ++e) {
    links_[fill[edges[e].a]++] = {edges[e].b, static_cast<EdgeId>(e)};
    links_[fill[edges[e].b]++] = {edges[e].a, static_cast<EdgeId>(e)};
  }
}

namespace {

void dijkstra(const OperationGraph& g, NodeId from, NodeId stop_at, const OperationGraph::NodeFilter& node_ok,
              const OperationGraph::EdgeFilter& edge_ok, std::vector<double>& dist, std::vector<NodeId>& prev) {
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
      if ((edge_ok && !edge_ok(l->edge)) || (node_ok && !node_ok(l->node))) continue;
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

std::vector<double> OperationGraph::distances_from(NodeId from, const NodeFilter& node_ok) const {
  std::vector<double> dist;
  std::vector<NodeId> prev;
  dijkstra(*this, from, kNoNode, node_ok, nullptr, dist, prev);
  return dist;
}

std::vector<NodeId> OperationGraph::shortest_path(NodeId from, NodeId to, const NodeFilter& node_ok,
                                                  const EdgeFilter& edge_ok) const {
  if (from == to) return {from};
  std::vector<double> dist;
  std::vector<NodeId> prev;
  dijkstra(*this, from, to, node_ok, edge_ok, dist, prev);
  if (prev[to] == kNoNode) return {};
  std::vector<NodeId> path;
  for (NodeId n = to; n != kNoNode; n = prev[n]) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

int OperationGraph::components() const {
  std::vector<int> seen(nodes.size(), 0);
  int count = 0;
  std::vector<NodeId> stack;
  for (size_t s = 0; s < nodes.size(); ++s) {
    if (seen[s]) continue;
    ++count;
    seen[s] = 1;
    stack.push_back(static_cast<NodeId>(s));
    while (!stack.empty()) {
      const NodeId n = stack.back();
      stack.pop_back();
      for (auto l = links_begin(n); l != links_end(n); ++l)
        if (!seen[l->node]) {
          seen[l->node] = 1;
          stack.push_back(l->node);
        }
    }
  }
  return count;
}

}  // namespace wire::engine
