#include "engine/sim/lane_index.hpp"

#include <algorithm>
#include <cmath>

namespace wire::engine {

LaneIndex::LaneIndex(const OperationGraph& g, double cell) : cell_(cell) {
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  const auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (const OpNode& n : g.nodes) grow(n.pos);
  for (const OpEdge& e : g.edges)
    for (const Vec2& p : e.path) grow(p);
  if (lo.x > hi.x) return;  // no nodes
  origin_ = lo;
  nx_ = std::max(1, static_cast<int>(std::floor((hi.x - lo.x) / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::floor((hi.y - lo.y) / cell_)) + 1);
  node_cells_.resize(size_t(nx_) * size_t(ny_));
  edge_cells_.resize(node_cells_.size());
  for (size_t n = 0; n < g.nodes.size(); ++n)
    node_cells_[size_t(cell_y(g.nodes[n].pos.y)) * size_t(nx_) + size_t(cell_x(g.nodes[n].pos.x))].push_back(NodeId(n));
  for (size_t e = 0; e < g.edges.size(); ++e) {
    Vec2 a{1e300, 1e300}, b{-1e300, -1e300};
    for (const Vec2& p : g.edges[e].path) a = {std::min(a.x, p.x), std::min(a.y, p.y)}, b = {std::max(b.x, p.x), std::max(b.y, p.y)};
    // A hair wider: callers sample a path up to 1e-9 m past its end.
    a = a - Vec2{1e-6, 1e-6}, b = b + Vec2{1e-6, 1e-6};
    for (int y = cell_y(a.y); y <= cell_y(b.y); ++y)
      for (int x = cell_x(a.x); x <= cell_x(b.x); ++x) edge_cells_[size_t(y) * size_t(nx_) + size_t(x)].push_back(EdgeId(e));
  }
}

int LaneIndex::cell_x(double x) const { return std::clamp(static_cast<int>(std::floor((x - origin_.x) / cell_)), 0, nx_ - 1); }
int LaneIndex::cell_y(double y) const { return std::clamp(static_cast<int>(std::floor((y - origin_.y) / cell_)), 0, ny_ - 1); }

void LaneIndex::query(Vec2 lo, Vec2 hi, double reach, std::vector<NodeId>& nodes, std::vector<EdgeId>& edges) const {
  nodes.clear();
  edges.clear();
  if (nx_ == 0) return;
  // Cells clamp to the grid: what lies off it lies in its border cells.
  for (int y = cell_y(lo.y - reach); y <= cell_y(hi.y + reach); ++y)
    for (int x = cell_x(lo.x - reach); x <= cell_x(hi.x + reach); ++x) {
      const size_t c = size_t(y) * size_t(nx_) + size_t(x);
      nodes.insert(nodes.end(), node_cells_[c].begin(), node_cells_[c].end());
      edges.insert(edges.end(), edge_cells_[c].begin(), edge_cells_[c].end());
    }
  // A node lies in one cell; an edge may span several.
  std::sort(nodes.begin(), nodes.end());
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
}

}  // namespace wire::engine
