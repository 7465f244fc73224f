#include "engine/layout/skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>

namespace wire::engine {
namespace {

// N, NE, E, SE, S, SW, W, NW.
constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kDy[8] = {1, 1, 0, -1, -1, -1, 0, 1};

uint8_t at(const Grid& g, const std::vector<uint8_t>& m, int x, int y) {
  return g.inside(x, y) ? m[g.index(x, y)] : 0;
}

bool deletable(const Grid& g, const std::vector<uint8_t>& m, size_t i, int pass) {
  const int x = g.cx(i), y = g.cy(i);
  uint8_t p[8];
  int b = 0;
  for (int k = 0; k < 8; ++k) b += p[k] = at(g, m, x + kDx[k], y + kDy[k]);
  if (b < 2 || b > 6) return false;
  int a = 0;
  for (int k = 0; k < 8; ++k) a += !p[k] && p[(k + 1) % 8];
  if (a != 1) return false;
  // p[0]=N p[2]=E p[4]=S p[6]=W
  return !(pass == 0 ? (p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6]) : (p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6]));
}

// Labels 8-connected components of the skeleton; returns their count.
int label(const Grid& g, const std::vector<uint8_t>& skel, std::vector<int>& lab) {
  lab.assign(skel.size(), -1);
  int n = 0;
  std::vector<size_t> stack;
  for (size_t s = 0; s < skel.size(); ++s) {
    if (!skel[s] || lab[s] >= 0) continue;
    lab[s] = n;
    stack.push_back(s);
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      for (int k = 0; k < 8; ++k) {
        const int x = g.cx(i) + kDx[k], y = g.cy(i) + kDy[k];
        if (!g.inside(x, y)) continue;
        const size_t j = g.index(x, y);
        if (skel[j] && lab[j] < 0) {
          lab[j] = n;
          stack.push_back(j);
        }
      }
    }
    ++n;
  }
  return n;
}

// Joins skeleton pieces that thinning split apart, by shortest paths in the mask.
void reconnect(const Grid& g, const std::vector<uint8_t>& mask, std::vector<uint8_t>& skel) {
  std::vector<int> lab;
  while (label(g, skel, lab) > 1) {
    std::vector<int64_t> parent(skel.size(), -2);
    std::deque<size_t> q;
    for (size_t i = 0; i < skel.size(); ++i)
      if (lab[i] == 0) {
        parent[i] = -1;
        q.push_back(i);
      }
    bool joined = false;
    while (!q.empty() && !joined) {
      const size_t i = q.front();
      q.pop_front();
      for (int k = 0; k < 8 && !joined; ++k) {
        const int x = g.cx(i) + kDx[k], y = g.cy(i) + kDy[k];
        if (!g.inside(x, y)) continue;
        const size_t j = g.index(x, y);
        if (!mask[j] || parent[j] != -2) continue;
        parent[j] = static_cast<int64_t>(i);
        if (skel[j] && lab[j] != 0) {
          for (int64_t c = static_cast<int64_t>(i); c >= 0 && lab[c] != 0; c = parent[c]) skel[c] = 1;
          joined = true;
        }
        q.push_back(j);
      }
    }
    if (!joined) return;  // the mask itself is split; nothing to join through
  }
}

void prune(const Grid& g, std::vector<uint8_t>& skel, const std::vector<float>& depth) {
  size_t nb[8];
  for (int round = 0; round < 3; ++round) {
    bool changed = false;
    std::vector<size_t> ends;
    for (size_t i = 0; i < skel.size(); ++i)
      if (skel[i] && skeleton_neighbours(g, skel, i, nb) == 1) ends.push_back(i);
    for (size_t e : ends) {
      if (!skel[e] || skeleton_neighbours(g, skel, e, nb) != 1) continue;
      std::vector<size_t> path{e};
      size_t prev = e, cur = nb[0];
      double length = distance(g.centre(e), g.centre(cur));
      for (;;) {
        const int n = skeleton_neighbours(g, skel, cur, nb);
        if (n != 2) break;
        const size_t next = nb[0] == prev ? nb[1] : nb[0];
        path.push_back(cur);
        length += distance(g.centre(cur), g.centre(next));
        prev = cur;
        cur = next;
        if (path.size() > skel.size()) break;
      }
      const int deg = skeleton_neighbours(g, skel, cur, nb);
      if (deg < 3) continue;  // a free-standing line: keep it whole
      if (length < 1.5 * depth[cur] + 2 * g.cell) {
        for (size_t i : path) skel[i] = 0;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

}  // namespace

// Zhang-Suen thinning. A cell's fate in a pass depends only on its 8
// neighbours and the pass's parity, and each pass decides on the mask as it
// stood before it, so after a first full sweep only the neighbours of what
// the previous two passes removed can change: the same skeleton as sweeping
// every cell each pass, in time near-linear in cells rather than cells times
// the floor's width (a 2,000 x 1,000 m floor at 0.5 m: 58 s -> seconds).
void zhang_suen_thin(const Grid& g, std::vector<uint8_t>& m) {
  std::vector<size_t> cand, kill, before;  // before: what the pass before this one removed
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i]) cand.push_back(i);
  std::vector<uint32_t> seen(m.size(), 0);
  uint32_t stamp = 0;
  int idle = 0;  // passes in a row that removed nothing
  for (int pass = 0, sweep = 0; idle < 2; pass ^= 1, ++sweep) {
    kill.clear();
    for (size_t i : cand)
      if (m[i] && deletable(g, m, i, pass)) kill.push_back(i);
    for (size_t i : kill) m[i] = 0;
    idle = kill.empty() ? idle + 1 : 0;
    if (sweep == 0) {  // the second pass sweeps every cell too
      before = kill;
      continue;
    }
    // Next: the cells beside what this pass and the one before removed.
    ++stamp;
    cand.clear();
    for (const std::vector<size_t>* removed : {&before, &kill})
      for (size_t i : *removed) {
        const int x = g.cx(i), y = g.cy(i);
        for (int k = 0; k < 8; ++k) {
          const int nx = x + kDx[k], ny = y + kDy[k];
          if (!g.inside(nx, ny)) continue;
          const size_t j = g.index(nx, ny);
          if (m[j] && seen[j] != stamp) {
            seen[j] = stamp;
            cand.push_back(j);
          }
        }
      }
    std::sort(cand.begin(), cand.end());
    before.swap(kill);
  }
}

int skeleton_neighbours(const Grid& g, const std::vector<uint8_t>& skel, size_t i, size_t out[8]) {
  const int x = g.cx(i), y = g.cy(i);
  int n = 0;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (!at(g, skel, nx, ny)) continue;
    if (kDx[k] != 0 && kDy[k] != 0 && (at(g, skel, nx, y) || at(g, skel, x, ny))) continue;
    out[n++] = g.index(nx, ny);
  }
  return n;
}

std::vector<uint8_t> skeletonise(const Grid& g, const std::vector<uint8_t>& mask, const std::vector<float>& depth) {
  std::vector<uint8_t> skel = mask;
  zhang_suen_thin(g, skel);
  if (std::none_of(skel.begin(), skel.end(), [](uint8_t v) { return v; })) {
    size_t best = 0;
    bool any = false;
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i] && (!any || depth[i] > depth[best])) {
        best = i;
        any = true;
      }
    if (any) skel[best] = 1;
  }
  reconnect(g, mask, skel);
  prune(g, skel, depth);
  return skel;
}

}  // namespace wire::engine
