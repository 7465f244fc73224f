#include "engine/sim/fire.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sim/cargo.hpp"

namespace wire::engine {
namespace {

double fuel_per_good(const SimContext& c, int shelf) {
  const ShelfType& t = c.s.type_of(c.s.shelves[shelf]);
  return t.good_mass * c.k.heat_of_combustion;
}

double cluster_radius(const SimContext& c, const FireCluster& f) {
  const double cell = c.L.raster.grid.cell;
  return std::sqrt(std::max(1, f.cells) * cell * cell / M_PI);
}

// Joins cell to a burning neighbour's cluster, or starts a new one.
int join_or_start(const SimContext& c, SimState& st, size_t cell) {
  const Grid& g = c.L.raster.grid;
  FireField& F = st.fire;
  const int x = g.cx(cell), y = g.cy(cell);
  int cl = -1;
  for (int dy = -1; dy <= 1 && cl < 0; ++dy)
    for (int dx = -1; dx <= 1 && cl < 0; ++dx) {
      if ((dx || dy) && g.inside(x + dx, y + dy)) {
        const int32_t k = F.cluster[g.index(x + dx, y + dy)];
        if (k >= 0 && F.clusters[k].alive) cl = k;
      }
    }
  if (cl < 0) {
    FireCluster f;
    f.ignited = st.time;
    f.centre = g.centre(cell);
    F.clusters.push_back(f);
    cl = static_cast<int>(F.clusters.size() - 1);
  }
  F.cluster[cell] = cl;
  F.temperature[cell] = static_cast<float>(c.k.flame_temperature);
  F.burning.push_back(static_cast<uint32_t>(cell));
  ++F.clusters[cl].cells;
  return cl;
}

}  // namespace

double radiant_flux(const SimContext& c, const FireCluster& f, Vec2 p) {
  if (!f.alive || f.hrr <= 0) return 0;
  const double cell = c.L.raster.grid.cell;
  const double r = std::max(distance(p, f.centre) - cluster_radius(c, f), 0.5 * cell);
  return c.s.fire.spread_scale * c.k.radiative_fraction * f.hrr / (4 * M_PI * r * r);
}

void init_fire(const SimContext& c, SimState& st) {
  FireField& F = st.fire;
  const size_t n = c.L.raster.grid.size();
  F = FireField{};
  F.fuel.assign(n, 0.f);
  F.temperature.assign(n, static_cast<float>(c.k.ambient));
  F.cluster.assign(n, -1);
  F.shelf.assign(n, -1);
  for (size_t s = 0; s < c.s.shelves.size(); ++s) {
    const auto& cells = c.shelf_cells[s];
    if (cells.empty()) continue;
    const double per_cell = st.shelf_goods[s] * fuel_per_good(c, static_cast<int>(s)) / cells.size();
    for (uint32_t i : cells) {
      F.fuel[i] = static_cast<float>(per_cell);
      F.shelf[i] = static_cast<int32_t>(s);
      F.fuel_cells.push_back(i);
    }
  }
  std::sort(F.fuel_cells.begin(), F.fuel_cells.end());
  F.fuel_initial = F.fuel;
}

int ignite(const SimContext& c, SimState& st, size_t cell, double extra_fuel) {
  FireField& F = st.fire;
  if (extra_fuel > 0) {
    if (F.fuel[cell] <= 0 && F.shelf[cell] < 0) F.fuel_cells.push_back(static_cast<uint32_t>(cell));
    F.fuel[cell] += static_cast<float>(extra_fuel);
    F.fuel_initial[cell] += static_cast<float>(extra_fuel);
  }
  if (F.cluster[cell] >= 0) return F.cluster[cell];
  return join_or_start(c, st, cell);
}

void step_fire(const SimContext& c, SimState& st, PhysicsWorld& world, double dt, SimScratch& scratch) {
  std::vector<size_t>& ignited = scratch.ignited;
  ignited.clear();
  FireField& F = st.fire;
  const Grid& g = c.L.raster.grid;
  const FireDef& fd = c.s.fire;
  const size_t nk = F.clusters.size();

  // 1. Each cluster's heat release: t-squared growth, or decay under suppression.
  bool any_alive = false;
  for (FireCluster& f : F.clusters) {
    if (!f.alive) continue;
    any_alive = true;
    if (f.spray_seconds > 0) {
      // Q' = -n Q / tau while n responders spray: exp(-(responder-seconds) / tau).
      f.hrr *= std::exp(-f.spray_seconds / fd.suppression_tau);
      f.growth_time = std::sqrt(f.hrr / fd.alpha);  // regrowth starts from the Q reached
    } else {
      f.growth_time += dt;
      f.hrr = std::min(fd.alpha * f.growth_time * f.growth_time, fd.peak_hrr);
    }
  }
  if (!any_alive && !F.warm) return;

  // 2. Burning cells share their cluster's heat release and use up fuel; burnt
  //    goods come off their shelf (w_i) and their value is loss at the node (f(t)).
  // The simulation's scratch (a step allocates nothing once warm).
  std::vector<int>& count = scratch.count;
  std::vector<uint32_t>& still = scratch.still;
  std::vector<Vec2>& sum = scratch.sum;
  std::vector<double>& reach2 = scratch.reach2;
  count.assign(nk, 0);
  for (uint32_t i : F.burning) ++count[F.cluster[i]];
  still.clear();
  const double cooled = c.k.ambient + 0.5 * (fd.ignition_temperature - c.k.ambient);
  for (uint32_t i : F.burning) {
    const int32_t k = F.cluster[i];
    const FireCluster& f = F.clusters[k];
    if (f.spray_seconds > 0 && f.hrr < c.k.extinguished_hrr) {
      F.cluster[i] = -1;  // put out, and wet: well below ignition
      F.temperature[i] = static_cast<float>(cooled);
      continue;
    }
    const double use = std::min<double>(F.fuel[i], f.hrr * dt / count[k]);
    F.fuel[i] -= static_cast<float>(use);
    const int32_t s = F.shelf[i];
    if (s >= 0 && use > 0) {
      double shelf_fuel = 0;
      for (uint32_t j : c.shelf_cells[s]) shelf_fuel += F.fuel[j];
      const int left = static_cast<int>(std::ceil(shelf_fuel / fuel_per_good(c, s) - 1e-6));
      if (left < st.shelf_goods[s]) {
        const int burnt = take_shelf_goods(st, world, s, st.shelf_goods[s] - left);
        const double value = burnt * c.s.type_of(c.s.shelves[s]).good_value;
        st.counters.loss_value += value;
        st.node_loss[c.L.gp.shelf_node[s]] += value;
      }
    }
    if (F.fuel[i] <= 0) {
      F.cluster[i] = -1;  // burnt out
      continue;
    }
    still.push_back(i);
  }
  F.burning.swap(still);

  // Clusters: cells left and their centre; none left means the fire is over.
  sum.assign(nk, Vec2{0, 0});
  std::fill(count.begin(), count.end(), 0);
  for (uint32_t i : F.burning) {
    ++count[F.cluster[i]];
    sum[F.cluster[i]] = sum[F.cluster[i]] + g.centre(i);
  }
  F.total_hrr = 0;
  for (size_t k = 0; k < nk; ++k) {
    FireCluster& f = F.clusters[k];
    if (!f.alive) continue;
    f.cells = count[k];
    if (f.cells == 0) {
      f.alive = false;
      f.hrr = 0;
      continue;
    }
    f.centre = (1.0 / f.cells) * sum[k];
    F.total_hrr += f.hrr;
  }

  // 3. Fuel cells follow the radiant heat they receive; hot enough, they
  //    ignite. Temperatures change slowly (tau 8 s): every heating_every-th
  //    update is enough. A cluster's reach: where its flux falls below
  //    0.1 kW/m^2 (2.5 K).
  if (++F.updates % c.k.heating_every != 0) {
    for (FireCluster& f : F.clusters) f.spray_seconds = 0;
    return;
  }
  const double heat_dt = dt * c.k.heating_every;
  const double h = c.k.heat_transfer, relax = 1 - std::exp(-heat_dt / c.k.heating_tau);
  reach2.assign(nk, -1.0);
  for (size_t k = 0; k < nk; ++k) {
    const FireCluster& f = F.clusters[k];
    if (!f.alive || f.hrr <= 0) continue;
    const double r = std::sqrt(fd.spread_scale * c.k.radiative_fraction * f.hrr / (4 * M_PI * 0.1)) + cluster_radius(c, f);
    reach2[k] = r * r;
  }
  bool warm = false;
  for (uint32_t i : F.fuel_cells) {
    if (F.cluster[i] >= 0) continue;
    double q = 0;
    const Vec2 p = g.centre(i);
    for (size_t k = 0; k < nk; ++k) {
      if (reach2[k] < 0) continue;
      const Vec2 d = p - F.clusters[k].centre;
      if (dot(d, d) <= reach2[k]) q += radiant_flux(c, F.clusters[k], p);
    }
    float& T = F.temperature[i];
    if (q == 0 && T == static_cast<float>(c.k.ambient)) continue;
    const double target = c.k.ambient + q / h;
    T = static_cast<float>(T + (target - T) * relax);
    if (std::abs(T - c.k.ambient) < 0.05) T = static_cast<float>(c.k.ambient);
    warm |= T > c.k.ambient + 1;
    if (T >= fd.ignition_temperature && F.fuel[i] > 0) {
      join_or_start(c, st, i);
      ignited.push_back(i);
    }
  }
  F.warm = warm;
  for (FireCluster& f : F.clusters) f.spray_seconds = 0;
}

double temperature_at(const SimContext& c, const SimState& st, Vec2 p) {
  const Grid& g = c.L.raster.grid;
  int x, y;
  if (g.cell_of(p, x, y)) {
    const size_t i = g.index(x, y);
    if (st.fire.cluster[i] >= 0) return c.k.flame_temperature;
    if (st.fire.fuel_initial[i] > 0) return st.fire.temperature[i];
  }
  double q = 0;
  for (const FireCluster& f : st.fire.clusters)
    if (f.alive) q += radiant_flux(c, f, p);
  return c.k.ambient + q / c.k.heat_transfer;
}

}  // namespace wire::engine
