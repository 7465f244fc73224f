// G' from the free floor: free cells for an AGV centre → their skeleton →
// intersections, dead ends, shelf access points and stations as nodes, the
// skeleton's branches as edges (simplified, and checked to stay on free floor).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "engine/layout/layout.hpp"
#include "engine/layout/skeleton.hpp"

namespace wire::engine {
namespace {

constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDy[8] = {1, 1, 0, -1, -1, -1, 0, 1};

// A move between 8-neighbours of a mask; diagonal only where both orthogonal
// cells are in the mask too, so no step cuts a corner of an obstacle.
bool step_ok(const Grid& g, const std::vector<uint8_t>& m, int x, int y, int k) {
  const int nx = x + kDx[k], ny = y + kDy[k];
  if (!g.inside(nx, ny) || !m[g.index(nx, ny)]) return false;
  if (kDx[k] && kDy[k]) return m[g.index(nx, y)] && m[g.index(x, ny)];
  return true;
}

std::vector<int> components(const Grid& g, const std::vector<uint8_t>& m) {
  std::vector<int> lab(m.size(), -1);
  int n = 0;
  std::vector<size_t> stack;
  for (size_t s = 0; s < m.size(); ++s) {
    if (!m[s] || lab[s] >= 0) continue;
    lab[s] = n;
    stack.push_back(s);
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      for (int k = 0; k < 8; ++k) {
        if (!step_ok(g, m, g.cx(i), g.cy(i), k)) continue;
        const size_t j = g.index(g.cx(i) + kDx[k], g.cy(i) + kDy[k]);
        if (lab[j] < 0) {
          lab[j] = n;
          stack.push_back(j);
        }
      }
    }
    ++n;
  }
  return lab;
}

struct UnionFind {
  std::vector<int32_t> p;
  explicit UnionFind(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int32_t find(int32_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

// Where an anchor (station or shelf face) joins the skeleton.
struct Anchor {
  size_t cell;         // the anchor's own cell
  size_t attach;       // skeleton cell it joins at (== cell when on the skeleton)
  Vec2 pos;            // node position when the anchor is off the skeleton
  int station = -1;
  int access = -1;     // index into OperationGraph::access
};

class Builder {
 public:
  Builder(const Scenario& s, const std::vector<Solid>& solids, const OccupancyRaster& r)
      : s_(s), solids_(solids), r_(r), g_(r.grid) {}

  OperationGraph run(std::vector<uint8_t>& main_out) {
    const double h = s_.fleet.half_width();
    const std::vector<uint8_t> free = free_mask(r_, h);
    const std::vector<int> lab = components(g_, free);
    std::vector<size_t> station_cells(s_.stations.size());
    for (size_t i = 0; i < s_.stations.size(); ++i) station_cells[i] = station_cell(i, free, h);
    pick_main(lab, station_cells);
    main_.assign(free.size(), 0);
    for (size_t i = 0; i < free.size(); ++i) main_[i] = free[i] && lab[i] == main_label_;
    depth_.assign(free.size(), 0.f);
    for (size_t i = 0; i < free.size(); ++i)
      if (main_[i]) depth_[i] = r_.clearance[i] - static_cast<float>(h);
    skel_ = skeletonise(g_, main_, depth_);
    nearest_skeleton();
    for (size_t i = 0; i < s_.stations.size(); ++i) {
      Anchor a{station_cells[i], attach_of(station_cells[i]), s_.stations[i].pos, static_cast<int>(i), -1};
      int x, y;
      if (!g_.cell_of(a.pos, x, y) || g_.index(x, y) != a.cell) a.pos = g_.centre(a.cell);
      anchors_.push_back(a);
    }
    shelf_faces(h);
    make_nodes();
    trace_edges();
    spur_edges();
    make_simple();
    finish();
    main_out = main_;
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail_at(const Station& st, const std::string& msg) const { throw InputError(st.loc, st.key, msg); }

  std::string raster_hint() const {
    std::string hint = " (AGV " + format_metres(2 * s_.fleet.half_width()) + " wide, floor.raster " + format_metres(g_.cell);
    if (g_.cell > 0.5 * s_.fleet.half_width()) hint += "; a finer floor.raster may open narrow gaps";
    return hint + ")";
  }

  // The free cell nearest the station's position within its footprint.
  size_t station_cell(size_t si, const std::vector<uint8_t>& free, double h) const {
    const Station& st = s_.stations[si];
    int cx, cy;
    g_.cell_of(st.pos, cx, cy);
    const Aabb2 fb = station_footprint(st, s_.fleet).bounds();
    size_t best = SIZE_MAX;
    double best_d = 1e300;
    const int x0 = std::max(0, static_cast<int>(std::floor(fb.min.x / g_.cell)));
    const int x1 = std::min(g_.nx - 1, static_cast<int>(std::floor(fb.max.x / g_.cell)));
    const int y0 = std::max(0, static_cast<int>(std::floor(fb.min.y / g_.cell)));
    const int y1 = std::min(g_.ny - 1, static_cast<int>(std::floor(fb.max.y / g_.cell)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const size_t i = g_.index(x, y);
        const double d = distance(g_.centre(i), st.pos);
        if (free[i] && d < best_d) {
          best_d = d;
          best = i;
        }
      }
    if (best == SIZE_MAX)
      fail_at(st, "station '" + st.id + "' cannot be reached by an AGV: there is no room for one within its " +
                      "footprint (nearest solid or wall " +
                      format_metres(g_.inside(cx, cy) ? r_.clearance[g_.index(cx, cy)] : 0.0) + " from its centre, " +
                      "an AGV needs " + format_metres(h) + ")" + raster_hint());
    return best;
  }

  void pick_main(const std::vector<int>& lab, const std::vector<size_t>& cells) {
    std::map<int, int> count;
    for (size_t c : cells) ++count[lab[c]];
    int best = -1, best_n = 0;
    for (size_t i = 0; i < cells.size(); ++i) {
      const int l = lab[cells[i]];
      if (count[l] > best_n) {
        best_n = count[l];
        best = l;
      }
    }
    main_label_ = best;
    for (size_t i = 0; i < cells.size(); ++i) {
      if (lab[cells[i]] == main_label_) continue;
      const Station& st = s_.stations[i];
      std::string other;
      for (size_t j = 0; j < cells.size(); ++j)
        if (lab[cells[j]] == main_label_) {
          other = s_.stations[j].id;
          break;
        }
      fail_at(st, "station '" + st.id + "' cannot be reached by an AGV from station '" + other +
                      "': solids close off the floor between them" + raster_hint());
    }
  }

  // Multi-source shortest paths from the skeleton over the main floor.
  void nearest_skeleton() {
    toward_skel_.assign(main_.size(), -1);
    std::vector<double> dist(main_.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    for (size_t i = 0; i < skel_.size(); ++i)
      if (skel_[i]) {
        dist[i] = 0;
        toward_skel_[i] = static_cast<int64_t>(i);
        q.push({0.0, i});
      }
    while (!q.empty()) {
      const auto [d, i] = q.top();
      q.pop();
      if (d > dist[i]) continue;
      for (int k = 0; k < 8; ++k) {
        if (!step_ok(g_, main_, g_.cx(i), g_.cy(i), k)) continue;
        const size_t j = g_.index(g_.cx(i) + kDx[k], g_.cy(i) + kDy[k]);
        const double nd = d + ((kDx[k] && kDy[k]) ? M_SQRT2 : 1.0);
        if (nd < dist[j]) {
          dist[j] = nd;
          toward_skel_[j] = static_cast<int64_t>(i);
          q.push({nd, j});
        }
      }
    }
  }

  size_t attach_of(size_t cell) const {
    size_t c = cell;
    while (!skel_[c]) c = static_cast<size_t>(toward_skel_[c]);
    return c;
  }

  void shelf_faces(double h) {
    out_.shelf_node.assign(s_.shelves.size(), kNoNode);
    const double step = 0.25 * g_.cell;
    const double reach = h + 2 * g_.cell + 0.05;
    for (size_t si = 0; si < s_.shelves.size(); ++si) {
      const Shelf& sh = s_.shelves[si];
      bool any = false;
      for (int fi = 0; fi < kFaces; ++fi) {
        const Face face = static_cast<Face>(fi);
        const auto [centre, n] = s_.shelf_face(static_cast<int>(si), face);
        // Out from the face to the first cell an AGV centre may use; another
        // solid on the way blocks the face.
        size_t approach = SIZE_MAX;
        double t = step;
        for (; t <= reach; t += step) {
          int x, y;
          if (!g_.cell_of(centre + t * n, x, y)) break;
          const size_t c = g_.index(x, y);
          const int32_t own = r_.owner[c];
          if (own >= 0 && !(solids_[own].kind == SolidKind::shelf && solids_[own].index == static_cast<int>(si)))
            break;
          if (main_[c]) {
            approach = c;
            break;
          }
        }
        if (approach == SIZE_MAX) continue;
        // On along the normal to the corridor's centre line.
        size_t attach = SIZE_MAX;
        for (double u = t; u <= t + 40.0; u += step) {
          int x, y;
          if (!g_.cell_of(centre + u * n, x, y) || !main_[g_.index(x, y)]) break;
          const Vec2 p = centre + u * n;
          double best = 1e300;
          for (int k = -1; k < 8; ++k) {
            const int ax = x + (k < 0 ? 0 : kDx[k]), ay = y + (k < 0 ? 0 : kDy[k]);
            if (!g_.inside(ax, ay) || !skel_[g_.index(ax, ay)]) continue;
            const double d = distance(g_.centre(ax, ay), p);
            if (d < best) {
              best = d;
              attach = g_.index(ax, ay);
            }
          }
          if (attach != SIZE_MAX) break;
        }
        ShelfAccess acc;
        acc.shelf = static_cast<int>(si);
        acc.face = face;
        Anchor a;
        if (attach != SIZE_MAX) {
          a = {attach, attach, g_.centre(attach), -1, static_cast<int>(out_.access.size())};
          acc.approach = distance(centre, g_.centre(attach));
        } else {
          a = {approach, attach_of(approach), g_.centre(approach), -1, static_cast<int>(out_.access.size())};
          acc.approach = distance(centre, g_.centre(approach));
        }
        out_.access.push_back(acc);
        anchors_.push_back(a);
        any = true;
      }
      if (!any)
        throw InputError(sh.loc, sh.key,
                         "shelf '" + sh.id + "' has no face an AGV can reach: every side is blocked by another " +
                             "solid or a wall, or opens onto floor cut off from the stations" + raster_hint());
    }
  }

  void make_nodes() {
    const size_t n = skel_.size();
    std::vector<uint8_t> node_px(n, 0);
    size_t nb[8];
    for (size_t i = 0; i < n; ++i)
      if (skel_[i] && skeleton_neighbours(g_, skel_, i, nb) != 2) node_px[i] = 1;
    for (const Anchor& a : anchors_) node_px[a.attach] = 1;
    UnionFind uf(n);
    for (size_t i = 0; i < n; ++i) {
      if (!node_px[i]) continue;
      for (int k = 0; k < 8; ++k) {
        const int x = g_.cx(i) + kDx[k], y = g_.cy(i) + kDy[k];
        if (g_.inside(x, y) && node_px[g_.index(x, y)]) uf.unite(static_cast<int32_t>(i), static_cast<int32_t>(g_.index(x, y)));
      }
    }
    // One node per cluster, placed at the cluster cell nearest its centroid.
    std::map<int32_t, std::vector<size_t>> clusters;
    for (size_t i = 0; i < n; ++i)
      if (node_px[i]) clusters[uf.find(static_cast<int32_t>(i))].push_back(i);
    node_of_px_.assign(n, kNoNode);
    for (const auto& [root, cells] : clusters) {
      Vec2 c{0, 0};
      for (size_t i : cells) c = c + g_.centre(i);
      c = (1.0 / cells.size()) * c;
      size_t rep = cells[0];
      for (size_t i : cells)
        if (distance(g_.centre(i), c) < distance(g_.centre(rep), c)) rep = i;
      OpNode node;
      node.pos = g_.centre(rep);
      for (size_t i : cells) {
        const int deg = skeleton_neighbours(g_, skel_, i, nb);
        if (deg >= 3) node.roles |= kJunction;
        if (deg <= 1 && cells.size() == 1) node.roles |= kDeadEnd;
      }
      const NodeId id = static_cast<NodeId>(out_.nodes.size());
      for (size_t i : cells) node_of_px_[i] = id;
      rep_.push_back(rep);
      out_.nodes.push_back(std::move(node));
    }
    // Anchors off the skeleton get nodes of their own (one per cell).
    std::map<size_t, NodeId> off;
    for (Anchor& a : anchors_) {
      NodeId id;
      if (a.cell == a.attach) {
        id = node_of_px_[a.attach];
      } else if (auto it = off.find(a.cell); it != off.end()) {
        id = it->second;
      } else {
        id = static_cast<NodeId>(out_.nodes.size());
        OpNode node;
        node.pos = a.pos;
        out_.nodes.push_back(std::move(node));
        rep_.push_back(a.cell);
        off.emplace(a.cell, id);
        spurs_.push_back({id, a.cell, a.attach});
      }
      OpNode& node = out_.nodes[id];
      if (a.station >= 0) {
        node.roles |= kStation;
        if (node.station < 0) node.station = a.station;
        if (a.cell != a.attach || node.station == a.station) node.pos = a.pos;
        station_nodes_.push_back({a.station, id});
      }
      if (a.access >= 0) {
        node.roles |= kAccess;
        out_.access[a.access].node = id;
      }
    }
  }

  // Drops points from a polyline while every kept segment stays on free floor.
  std::vector<Vec2> simplify(const std::vector<Vec2>& pts) const {
    if (pts.size() <= 2) return pts;
    const double tol = g_.cell;
    std::vector<uint8_t> keep(pts.size(), 0);
    keep.front() = keep.back() = 1;
    std::vector<std::pair<size_t, size_t>> stack{{0, pts.size() - 1}};
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      if (b <= a + 1) continue;
      double worst = -1;
      size_t at = a + 1;
      const Vec2 d = pts[b] - pts[a];
      const double len = norm(d);
      for (size_t i = a + 1; i < b; ++i) {
        const double dev = len > 0 ? std::abs(cross(d, pts[i] - pts[a])) / len : distance(pts[i], pts[a]);
        if (dev > worst) {
          worst = dev;
          at = i;
        }
      }
      if (worst <= tol && segment_free(pts[a], pts[b])) continue;
      if (worst <= tol) at = (a + b) / 2;
      keep[at] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
    std::vector<Vec2> out;
    for (size_t i = 0; i < pts.size(); ++i)
      if (keep[i]) out.push_back(pts[i]);
    return out;
  }

  bool segment_free(Vec2 a, Vec2 b) const { return segment_on_mask(g_, main_, a, b, 0.25 * g_.cell); }

  void add_edge(NodeId a, NodeId b, std::vector<Vec2> raw) {
    raw.front() = out_.nodes[a].pos;
    raw.back() = out_.nodes[b].pos;
    OpEdge e;
    e.a = a;
    e.b = b;
    e.path = simplify(raw);
    for (size_t i = 1; i < e.path.size(); ++i) e.length += distance(e.path[i - 1], e.path[i]);
    raw_paths_.push_back(std::move(raw));
    out_.edges.push_back(std::move(e));
  }

  void trace_from(size_t start, std::vector<uint8_t>& used) {
    size_t nb[8], nb2[8];
    const NodeId from = node_of_px_[start];
    const int n = skeleton_neighbours(g_, skel_, start, nb);
    for (int k = 0; k < n; ++k) {
      size_t cur = nb[k];
      if (node_of_px_[cur] == from || used[cur]) continue;
      std::vector<Vec2> pts{g_.centre(rep_[from]), g_.centre(start)};
      size_t prev = start;
      while (node_of_px_[cur] == kNoNode) {
        used[cur] = 1;
        pts.push_back(g_.centre(cur));
        const int m = skeleton_neighbours(g_, skel_, cur, nb2);
        size_t next = SIZE_MAX;
        for (int j = 0; j < m; ++j)
          if (nb2[j] != prev && (node_of_px_[nb2[j]] != kNoNode || !used[nb2[j]]) &&
              !(pts.size() <= 3 && node_of_px_[nb2[j]] == from)) {
            next = nb2[j];
            break;
          }
        if (next == SIZE_MAX) break;  // a bump on a cluster: no edge
        prev = cur;
        cur = next;
      }
      const NodeId to = node_of_px_[cur];
      if (to == kNoNode) continue;
      pts.push_back(g_.centre(cur));
      pts.push_back(out_.nodes[to].pos);
      add_edge(from, to, std::move(pts));
    }
  }

  void trace_edges() {
    std::vector<uint8_t> used(skel_.size(), 0);
    for (size_t i = 0; i < skel_.size(); ++i)
      if (node_of_px_[i] != kNoNode) trace_from(i, used);
    // Closed loops with no node on them get one.
    for (size_t i = 0; i < skel_.size(); ++i) {
      if (!skel_[i] || used[i] || node_of_px_[i] != kNoNode) continue;
      OpNode node;
      node.pos = g_.centre(i);
      node.roles = kWaypoint;
      node_of_px_[i] = static_cast<NodeId>(out_.nodes.size());
      rep_.push_back(i);
      out_.nodes.push_back(std::move(node));
      trace_from(i, used);
    }
  }

  void spur_edges() {
    for (const Spur& sp : spurs_) {
      std::vector<Vec2> pts{out_.nodes[sp.node].pos};
      for (size_t c = sp.cell;; c = static_cast<size_t>(toward_skel_[c])) {
        pts.push_back(g_.centre(c));
        if (c == sp.attach) break;
      }
      const NodeId to = node_of_px_[sp.attach];
      pts.push_back(out_.nodes[to].pos);
      add_edge(sp.node, to, std::move(pts));
    }
  }

  // Splits self-loops and parallel edges with waypoints, so G' is a simple graph.
  void make_simple() {
    std::map<std::pair<NodeId, NodeId>, size_t> seen;
    const size_t n = out_.edges.size();
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return out_.edges[a].length < out_.edges[b].length; });
    std::vector<uint8_t> split(n, 0);
    for (size_t e : order) {
      const OpEdge& ed = out_.edges[e];
      const auto key = std::minmax(ed.a, ed.b);
      if (ed.a == ed.b || !seen.emplace(key, e).second) split[e] = 1;
    }
    std::vector<OpEdge> edges;
    std::vector<std::vector<Vec2>> raws;
    std::vector<OpEdge> old = std::move(out_.edges);
    std::vector<std::vector<Vec2>> old_raw = std::move(raw_paths_);
    out_.edges.clear();
    raw_paths_.clear();
    for (size_t e = 0; e < n; ++e) {
      if (!split[e]) {
        out_.edges.push_back(std::move(old[e]));
        raw_paths_.push_back(std::move(old_raw[e]));
        continue;
      }
      const std::vector<Vec2>& raw = old_raw[e];
      const int pieces = old[e].a == old[e].b ? 3 : 2;
      // A loop or duplicate only a few cells long is an artefact of thinning.
      if (raw.size() < static_cast<size_t>(4 * pieces)) continue;
      NodeId prev = old[e].a;
      size_t from = 0;
      for (int k = 1; k <= pieces; ++k) {
        size_t to = raw.size() - 1;
        NodeId next = old[e].b;
        if (k < pieces) {
          to = raw.size() * k / pieces;
          OpNode w;
          w.pos = raw[to];
          w.roles = kWaypoint;
          next = static_cast<NodeId>(out_.nodes.size());
          out_.nodes.push_back(std::move(w));
        }
        add_edge(prev, next, std::vector<Vec2>(raw.begin() + from, raw.begin() + to + 1));
        prev = next;
        from = to;
      }
    }
  }

  void finish() {
    for (const ShelfAccess& acc : out_.access) {
      OpNode& node = out_.nodes[acc.node];
      if (std::find(node.shelves.begin(), node.shelves.end(), acc.shelf) == node.shelves.end())
        node.shelves.push_back(acc.shelf);
    }
    // Primary access: the face closest to its node.
    std::vector<double> best(s_.shelves.size(), 1e300);
    for (const ShelfAccess& acc : out_.access)
      if (acc.approach < best[acc.shelf]) {
        best[acc.shelf] = acc.approach;
        out_.shelf_node[acc.shelf] = acc.node;
      }
    for (size_t si = 0; si < s_.shelves.size(); ++si)
      out_.nodes[out_.shelf_node[si]].w += s_.type_of(s_.shelves[si]).goods();
    out_.station_node.assign(s_.stations.size(), kNoNode);
    for (const auto& [st, node] : station_nodes_) out_.station_node[st] = node;
    for (OpNode& node : out_.nodes) {
      if (node.roles & kStation) {
        node.zone = s_.stations[node.station].id;
      } else if (!node.shelves.empty()) {
        const Shelf& sh = s_.shelves[node.shelves.front()];
        node.zone = sh.rack >= 0 ? s_.racks[sh.rack].id : sh.id;
      } else {
        node.zone = "aisle";
      }
    }
    out_.build_adjacency();
    if (out_.components() != 1) throw std::logic_error("G' is not connected");
  }

  struct Spur {
    NodeId node;
    size_t cell, attach;
  };

  const Scenario& s_;
  const std::vector<Solid>& solids_;
  const OccupancyRaster& r_;
  const Grid& g_;
  int main_label_ = -1;
  std::vector<uint8_t> main_, skel_;
  std::vector<float> depth_;
  std::vector<int64_t> toward_skel_;
  std::vector<Anchor> anchors_;
  std::vector<NodeId> node_of_px_;
  IdVec<NodeId, size_t> rep_;  // a raster cell per node
  std::vector<Spur> spurs_;
  std::vector<std::pair<int, NodeId>> station_nodes_;
  std::vector<std::vector<Vec2>> raw_paths_;
  OperationGraph out_;
};

}  // namespace

OperationGraph build_operation_graph(const Scenario& s, const std::vector<Solid>& solids, const OccupancyRaster& r,
                                     std::vector<uint8_t>& main_free) {
  return Builder(s, solids, r).run(main_free);
}

}  // namespace wire::engine
