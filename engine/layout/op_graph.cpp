#include "engine/layout/op_graph.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace wire::engine {

void OperationGraph::build_adjacency() {
  offsets_.assign(nodes.size() + 1, 0);
  for (const OpEdge& e : edges) {
    ++offsets_[e.a.index() + 1];
    ++offsets_[e.b.index() + 1];
  }
  for (size_t i = 0; i < nodes.size(); ++i) offsets_[i + 1] += offsets_[i];
  links_.resize(offsets_.back());
  std::vector<int32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (size_t e = 0; e < edges.size(); ++e) {
    links_[fill[edges[e].a.index()]++] = {edges[e].b, EdgeId(e)};
    links_[fill[edges[e].b.index()]++] = {edges[e].a, EdgeId(e)};
  }
}

namespace {

using Item = std::pair<double, NodeId>;

void dijkstra(const OperationGraph& g, NodeId from, OperationGraph::StepFilter step_ok,
              NodeDistances& dist, IdVec<NodeId, NodeId>& prev, std::vector<Item>& heap,
              OperationGraph::Settled settled = nullptr) {
  dist.assign(g.nodes.size(), std::numeric_limits<double>::infinity());
  prev.assign(g.nodes.size(), kNoNode);
  heap.clear();
  const auto cmp = std::greater<Item>();
  const auto push = [&](Item it) {
    heap.push_back(it);
    std::push_heap(heap.begin(), heap.end(), cmp);
  };
  dist[from] = 0;
  push({0, from});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    const auto [d, n] = heap.back();
    heap.pop_back();
    if (d > dist[n]) continue;
    if (settled && settled(n, d)) return;
    for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
      if (step_ok && !step_ok(n, *l)) continue;
      const double nd = d + g.edges[l->edge].length;
      if (nd < dist[l->node] || (nd == dist[l->node] && n < prev[l->node])) {
        dist[l->node] = nd;
        prev[l->node] = n;
        push({nd, l->node});
      }
    }
  }
}

// The same toward one node, ordered by distance so far plus the straight
// line on (A*: a path's length is never shorter than its chord), stopping
// there; on a large floor it looks at a fraction of the graph.
void shortest_to(const OperationGraph& g, NodeId from, NodeId to, OperationGraph::StepFilter step_ok,
                 SearchScratch& scratch) {
  NodeDistances& dist = scratch.dist;
  IdVec<NodeId, NodeId>& prev = scratch.prev;
  std::vector<Item>& heap = scratch.heap;
  std::vector<NodeId>& touched = scratch.touched;
  // Undo only what the last path search wrote (a full reset per search was
  // a tenth of the 3,200-shelf hall's time); anything else starts afresh.
  const double inf = std::numeric_limits<double>::infinity();
  if (dist.size() == g.nodes.size() && prev.size() == g.nodes.size() && !touched.empty()) {
    for (NodeId n : touched) dist[n] = inf, prev[n] = kNoNode;
  } else {
    dist.assign(g.nodes.size(), inf);
    prev.assign(g.nodes.size(), kNoNode);
  }
  touched.clear();
  heap.clear();
  const Vec2 goal = g.nodes[to].pos;
  const auto h = [&](NodeId n) { return distance(g.nodes[n].pos, goal); };
  const auto cmp = std::greater<Item>();
  const auto push = [&](Item it) {
    heap.push_back(it);
    std::push_heap(heap.begin(), heap.end(), cmp);
  };
  dist[from] = 0;
  touched.push_back(from);
  push({h(from), from});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    const auto [f, n] = heap.back();
    heap.pop_back();
    if (f > dist[n] + h(n)) continue;  // a shorter way here came since
    if (n == to) return;
    for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
      if (step_ok && !step_ok(n, *l)) continue;
      const double nd = dist[n] + g.edges[l->edge].length;
      if (nd < dist[l->node] || (nd == dist[l->node] && n < prev[l->node])) {
        if (dist[l->node] == inf) touched.push_back(l->node);
        dist[l->node] = nd;
        prev[l->node] = n;
        push({nd + h(l->node), l->node});
      }
    }
  }
}

}  // namespace

void OperationGraph::distances_by(NodeId from, NodeDistances& out, SearchScratch& scratch, StepFilter step_ok,
                                  Settled settled) const {
  dijkstra(*this, from, step_ok, out, scratch.prev, scratch.heap, settled);
  scratch.touched.clear();  // `out` may be scratch.dist: the next path search starts afresh
}

void OperationGraph::distances_from(NodeId from, NodeDistances& out, SearchScratch& scratch,
                                    NodeFilter node_ok) const {
  const auto ok = [&](NodeId, const Link& l) { return !node_ok || node_ok(l.node); };
  distances_by(from, out, scratch, ok);
}

NodeDistances OperationGraph::distances_from(NodeId from, NodeFilter node_ok) const {
  NodeDistances dist;
  SearchScratch scratch;
  distances_from(from, dist, scratch, node_ok);
  return dist;
}

void OperationGraph::shortest_path(NodeId from, NodeId to, std::vector<NodeId>& path, SearchScratch& scratch,
                                   NodeFilter node_ok, EdgeFilter edge_ok) const {
  const auto ok = [&](NodeId, const Link& l) { return (!edge_ok || edge_ok(l.edge)) && (!node_ok || node_ok(l.node)); };
  shortest_path_by(from, to, path, scratch, ok);
}

void OperationGraph::shortest_path_by(NodeId from, NodeId to, std::vector<NodeId>& path, SearchScratch& scratch,
                                      StepFilter step_ok) const {
  path.clear();
  if (from == to) {
    path.push_back(from);
    return;
  }
  IdVec<NodeId, NodeId>& prev = scratch.prev;
  shortest_to(*this, from, to, step_ok, scratch);
  if (prev[to] == kNoNode) return;
  for (NodeId n = to; n != kNoNode; n = prev[n]) path.push_back(n);
  std::reverse(path.begin(), path.end());
}

std::vector<NodeId> OperationGraph::shortest_path(NodeId from, NodeId to, NodeFilter node_ok, EdgeFilter edge_ok) const {
  std::vector<NodeId> path;
  SearchScratch scratch;
  shortest_path(from, to, path, scratch, node_ok, edge_ok);
  return path;
}

int OperationGraph::components() const {
  IdVec<NodeId, int> seen(nodes.size(), 0);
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
