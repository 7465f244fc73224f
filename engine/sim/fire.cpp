#include "engine/sim/fire.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sim/cargo.hpp"
#include "engine/sim/trace.hpp"

namespace wire::engine {
namespace {

constexpr double kSigma = 5.670374e-11;  // kW/(m^2 K^4)
constexpr double kKelvin = 273.15;

double good_energy(const SimContext& c, int shelf) { return c.s.type_of(c.s.shelves[shelf]).good_mass * c.k.heat_of_combustion; }

// Effective diameter of a package's footprint (equal area).
double diameter(const FuelPackage& p) { return std::sqrt(16 * p.half.x * p.half.y / M_PI); }

// The point of a package's footprint nearest to q.
Vec2 nearest_on(const FuelPackage& p, Vec2 q) {
  Vec2 l = rotate(q - p.centre, -p.yaw);
  l.x = std::clamp(l.x, -p.half.x, p.half.x);
  l.y = std::clamp(l.y, -p.half.y, p.half.y);
  return p.centre + rotate(l, p.yaw);
}

// Gap between src's footprint and q (0 inside or on it).
double gap_to(const FuelPackage& src, Vec2 q) { return distance(q, nearest_on(src, q)); }

double flame_reach(const FuelPackage& src) { return src.flame; }

// Point-source radiation (Modak): chi_r Q / (4 pi R^2) from the flame's centre,
// which stands D/2 behind src's face toward the target and half its height up.
double point_source(const SimContext& c, const FuelPackage& src, double gap, double z) {
  const double h = gap + 0.5 * diameter(src), dz = src.z0 + 0.5 * flame_reach(src) - z;
  const double r2 = std::max(h * h + dz * dz, 0.01);
  return c.k.radiative_fraction * src.hrr / (4 * M_PI * r2);
}

bool burning(const FuelPackage& p) { return p.cluster >= 0; }

// Fuel a package holds now: its goods and anything extra.
double fuel_now(const SimContext& c, const SimState& st, const FuelPackage& p) {
  if (burning(p)) return std::max(0.0, p.fuel - p.released);
  const double goods = p.shelf >= 0 ? level_goods(c, st, p.shelf, p.level) * good_energy(c, p.shelf) : 0.0;
  return goods + p.extra_fuel;
}

// n goods of a package's shelf are lost, at the shelf's access node.
void lose_goods(const SimContext& c, SimState& st, const FuelPackage& p, int n, int cluster) {
  if (n <= 0) return;
  count_loss(st, c.L.gp.shelf_node[p.shelf], n, n * c.s.type_of(c.s.shelves[p.shelf]).good_value, cluster, p.shelf, -1);
}

// Sets package `pk` burning in `cluster`; false when it has nothing to burn.
bool start_burning(const SimContext& c, SimState& st, size_t pk, int cluster) {
  FuelPackage& p = st.fire.packages[pk];
  const double fuel = fuel_now(c, st, p);
  if (fuel <= 0) return false;
  st.fire.burning_packages += !burning(p);
  p.cluster = cluster;
  p.hrr = p.growth_time = p.released = p.decay_hrr = p.peak_share = 0;
  p.flame = p.height;
  p.fuel = fuel;
  p.ignited_at = st.time;
  p.burnt = 0;
  p.temperature = static_cast<float>(c.k.flame_temperature);
  FireCluster& f = st.fire.clusters[cluster];
  if (p.shelf >= 0 && std::find(f.shelves.begin(), f.shelves.end(), p.shelf) == f.shelves.end()) f.shelves.push_back(p.shelf);
  return true;
}

// Goods a burning package loses: those whose mass has burnt (energy released /
// energy per good), and those the flame covers (share Q_max / Q_peak of them).
void burn_goods(const SimContext& c, SimState& st, PhysicsWorld& world, FuelPackage& p) {
  if (p.shelf < 0) return;
  const int present = level_goods(c, st, p.shelf, p.level);
  const int at_ignition = present + p.burnt;
  // The goods' share of what has burnt (a burning AGV's own fuel is the rest).
  const double goods_released = p.fuel > 0 ? p.released * (p.fuel - p.extra_fuel) / p.fuel : 0.0;
  const int burnt = std::min(at_ignition, static_cast<int>(std::floor(goods_released / good_energy(c, p.shelf) + 1e-9)));
  if (burnt > p.burnt) {
    const int taken = take_level_goods(c, st, world, p.shelf, p.level, burnt - p.burnt);
    p.burnt = burnt;
    const int were_lost = std::min(taken, p.lost_present);
    p.lost_present -= were_lost;
    lose_goods(c, st, p, taken - were_lost, p.cluster);
  }
  const int left = level_goods(c, st, p.shelf, p.level);
  p.lost_present = std::min(p.lost_present, left);
  const int covered = std::clamp(static_cast<int>(std::ceil(p.peak_share * at_ignition - 1e-9)) - p.burnt, 0, left);
  if (covered > p.lost_present) {
    lose_goods(c, st, p, covered - p.lost_present, p.cluster);
    p.lost_present = covered;
  }
}

// Per-cell views of the packages: which cells burn (and in which fire), their
// temperature, the fuel left in them; clusters' totals.
void refresh(const SimContext& c, SimState& st, std::vector<double>& weight) {
  FireField& F = st.fire;
  for (uint32_t i : F.burning) F.cluster[i] = -1;
  F.burning.clear();
  for (FireCluster& f : F.clusters) {
    if (!f.alive) continue;
    f.hrr = 0;
    f.cells = f.packages = 0;
    f.centre = Vec2{0, 0};
  }
  weight.assign(F.clusters.size(), 0.0);
  F.flames.clear();
  for (size_t k = 0; k < F.packages.size(); ++k) {
    const FuelPackage& p = F.packages[k];
    if (!burning(p)) continue;
    F.flames.push_back(static_cast<uint32_t>(k));
    FireCluster& f = F.clusters[p.cluster];
    f.hrr += p.hrr;
    ++f.packages;
    const double w = std::max(p.hrr, 1e-6);
    f.centre = f.centre + w * p.centre;
    weight[p.cluster] += w;
  }
  for (size_t s = 0; s < c.s.shelves.size(); ++s) {
    const auto& cells = c.shelf_cells[s];
    if (cells.empty()) continue;
    const int first = F.shelf_package[s], levels = c.s.type_of(c.s.shelves[s]).levels;
    int cl = -1;
    double T = c.k.ambient, fuel = 0;
    for (int k = 0; k < levels; ++k) {
      const FuelPackage& p = F.packages[first + k];
      if (burning(p) && cl < 0) cl = p.cluster;
      T = std::max<double>(T, p.temperature);
      fuel += fuel_now(c, st, p);
    }
    const float per_cell = static_cast<float>(fuel / cells.size());
    if (cl < 0 && F.temperature[cells[0]] == static_cast<float>(T) && F.fuel[cells[0]] == per_cell) continue;
    for (uint32_t i : cells) {
      F.temperature[i] = static_cast<float>(T);
      F.fuel[i] = per_cell;
      if (cl >= 0) {
        F.cluster[i] = cl;
        F.burning.push_back(i);
      }
    }
    if (cl >= 0) F.clusters[cl].cells += static_cast<int>(cells.size());
  }
  for (size_t k = F.shelf_package.back(); k < F.packages.size(); ++k) {
    const FuelPackage& p = F.packages[k];
    if (p.shelf >= 0) continue;
    F.fuel[p.cell] = static_cast<float>(fuel_now(c, st, p));
    F.temperature[p.cell] = p.temperature;
    if (burning(p)) {
      F.cluster[p.cell] = p.cluster;
      F.burning.push_back(p.cell);
      ++F.clusters[p.cluster].cells;
    }
  }
  F.total_hrr = 0;
  for (size_t k = 0; k < F.clusters.size(); ++k) {
    FireCluster& f = F.clusters[k];
    if (!f.alive) continue;
    if (f.packages == 0) {
      f.alive = false;
      f.hrr = 0;
      continue;
    }
    f.centre = (1.0 / weight[k]) * f.centre;
    F.total_hrr += f.hrr;
  }
  // Where responders cannot go, once per update rather than per query.
  F.node_hot.assign(c.L.gp.nodes.size(), 0);
  if (F.total_hrr > 0 || F.warm)
    for (size_t n = 0; n < c.L.gp.nodes.size(); ++n)
      F.node_hot[n] = temperature_at(c, st, c.L.gp.nodes[n].pos) >= c.k.impassable_temperature;
}

}  // namespace

void count_loss(SimState& st, NodeId node, int n, double value, int cluster, int shelf, int incident) {
  st.counters.loss_value += value;
  st.node_loss[node] += value;
  record(st, {st.time, TraceKind::goods_lost, incident, n, value, cluster, shelf});
}

double flame_height(double Q, double D) { return std::max(0.0, 0.235 * std::pow(std::max(Q, 0.0), 0.4) - 1.02 * D); }

double flame_emissive_power(const SimContext& c) { return kSigma * std::pow(c.k.flame_temperature + kKelvin, 4); }

double package_flux(const SimContext& c, const FuelPackage& src, Vec2 p, double z) {
  if (!burning(src) || src.hrr <= 0) return 0;
  return point_source(c, src, gap_to(src, p), z);
}

double package_flux(const SimContext& c, const FuelPackage& src, const FuelPackage& dst) {
  if (!burning(src) || src.hrr <= 0) return 0;
  const Vec2 near_dst = nearest_on(dst, src.centre);
  const double gap = gap_to(src, nearest_on(dst, nearest_on(src, near_dst)));
  // Flames that reach a package above or beside them touch it.
  if (gap < 0.05 && dst.z0 >= src.z0 && dst.z0 < src.z0 + flame_height(src.hrr, diameter(src))) return flame_emissive_power(c);
  return point_source(c, src, gap, dst.z0 + 0.5 * dst.height);
}

double flux_at(const SimContext& c, const SimState& st, Vec2 p) {
  if (st.fire.total_hrr <= 0) return 0;
  double q = 0;
  for (uint32_t k : st.fire.flames) q += package_flux(c, st.fire.packages[k], p, c.k.target_height);
  return std::min(c.s.fire.spread_scale * q, flame_emissive_power(c));
}

double surface_temperature(const SimContext& c, double q) {
  // Solve convection (T - Ta) + sigma (T^4 - Ta^4) = q by Newton's method from
  // the linearised guess, which lies above the root (the loss is convex).
  const double Ta = c.k.ambient + kKelvin;
  const double loss_a = kSigma * std::pow(Ta, 4);
  double T = Ta + q / (c.k.convection + 4 * kSigma * Ta * Ta * Ta);
  for (int i = 0; i < 30; ++i) {
    const double f = c.k.convection * (T - Ta) + kSigma * std::pow(T, 4) - loss_a - q;
    const double step = f / (c.k.convection + 4 * kSigma * T * T * T);
    T -= step;
    if (std::abs(step) < 1e-6) break;
  }
  return T - kKelvin;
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
    const Shelf& sh = c.s.shelves[s];
    const ShelfType& t = c.s.type_of(sh);
    const auto& tops = c.level_tops[sh.shelf_type];
    const auto& cells = c.shelf_cells[s];
    F.shelf_package.push_back(static_cast<int>(F.packages.size()));
    for (int k = 0; k < t.levels; ++k) {
      FuelPackage p;
      p.shelf = static_cast<int>(s);
      p.level = k;
      p.cell = cells.empty() ? 0 : cells[0];
      p.centre = sh.pos;
      p.half = {0.5 * t.size.x, 0.5 * t.size.y};
      p.yaw = deg_to_rad(sh.yaw);
      p.z0 = tops[k];
      p.height = (k + 1 < t.levels ? tops[k + 1] : t.size.z) - tops[k];
      p.temperature = static_cast<float>(c.k.ambient);
      F.packages.push_back(p);
    }
    if (cells.empty()) continue;
    const double per_cell = st.shelf_goods[s] * good_energy(c, static_cast<int>(s)) / cells.size();
    for (uint32_t i : cells) {
      F.fuel[i] = static_cast<float>(per_cell);
      F.shelf[i] = static_cast<int32_t>(s);
      F.fuel_cells.push_back(i);
    }
  }
  F.shelf_package.push_back(static_cast<int>(F.packages.size()));  // one past the last shelf's
  std::sort(F.fuel_cells.begin(), F.fuel_cells.end());
  F.fuel_initial = F.fuel;
}

int ignite(const SimContext& c, SimState& st, size_t cell, double extra_fuel) {
  FireField& F = st.fire;
  const int32_t s = F.shelf[cell];
  size_t pk;
  if (s >= 0) {
    // The lowest level with goods, where equipment on the floor meets the shelf.
    const int first = F.shelf_package[s], levels = c.s.type_of(c.s.shelves[s]).levels;
    pk = static_cast<size_t>(first);
    for (int k = 0; k < levels; ++k)
      if (level_goods(c, st, s, k) > 0) {
        pk = static_cast<size_t>(first + k);
        break;
      }
    F.packages[pk].extra_fuel += extra_fuel;
  } else {
    FuelPackage p;
    p.cell = static_cast<uint32_t>(cell);
    p.centre = c.L.raster.grid.centre(cell);
    p.half = {0.5 * c.s.fleet.size.x, 0.5 * c.s.fleet.size.y};
    p.height = c.s.fleet.size.z;
    p.extra_fuel = extra_fuel;
    p.temperature = static_cast<float>(c.k.ambient);
    F.packages.push_back(p);
    pk = F.packages.size() - 1;
    if (F.fuel_initial[cell] <= 0) F.fuel_cells.push_back(static_cast<uint32_t>(cell));
    F.fuel_initial[cell] += static_cast<float>(extra_fuel);
  }
  if (burning(F.packages[pk])) return F.packages[pk].cluster;
  FireCluster f;
  f.ignited = st.time;
  f.centre = F.packages[pk].centre;
  f.origin_shelf = s;
  F.clusters.push_back(f);
  const int cl = static_cast<int>(F.clusters.size() - 1);
  if (!start_burning(c, st, pk, cl)) F.clusters[cl].alive = false;  // nothing there to burn
  std::vector<double> weight;
  refresh(c, st, weight);
  return cl;
}

void step_fire(const SimContext& c, SimState& st, PhysicsWorld& world, double dt, SimScratch& scratch) {
  std::vector<size_t>& ignited = scratch.ignited;
  ignited.clear();
  FireField& F = st.fire;
  const FireDef& fd = c.s.fire;
  if (F.total_hrr <= 0 && !F.warm && F.burning_packages == 0) return;

  // 1. Each burning package: t-squared growth to its peak, decay for want of
  //    fuel once decay_fraction of it is released (linear in time: Q falls as
  //    the square root of the fuel left), or exp(-n t / tau) under suppression.
  // Put out and wet: half-way from ambient to the lower of damage and
  // ignition temperature, so that what is left on it is saved.
  const double cooled = c.k.ambient + 0.5 * (std::min(fd.ignition_temperature, c.k.damage_temperature) - c.k.ambient);
  const double tail = 1 - c.k.decay_fraction;
  for (FuelPackage& p : F.packages) {
    if (!burning(p)) continue;
    const FireCluster& f = F.clusters[p.cluster];
    const double left = std::max(0.0, p.fuel - p.released);
    if (f.spray_seconds > 0) {
      p.hrr *= std::exp(-f.spray_seconds / fd.suppression_tau);
      p.growth_time = std::sqrt(p.hrr / fd.alpha);  // regrowth starts from the Q reached
      if (p.decay_hrr > 0) p.decay_hrr = p.hrr / std::max(std::sqrt(left / (tail * p.fuel)), 1e-9);
    } else if (p.decay_hrr == 0) {
      p.growth_time += dt;
      p.hrr = std::min(fd.alpha * p.growth_time * p.growth_time, fd.peak_hrr);
    } else {
      p.hrr = p.decay_hrr * std::sqrt(left / (tail * p.fuel));
    }
    p.flame = std::max(flame_height(p.hrr, diameter(p)), p.height);
    p.released = std::min(p.fuel, p.released + p.hrr * dt);
    if (p.decay_hrr == 0 && p.released >= c.k.decay_fraction * p.fuel) p.decay_hrr = std::max(p.hrr, 1e-9);
    p.peak_share = std::max(p.peak_share, p.hrr / fd.peak_hrr);
    burn_goods(c, st, world, p);
    const bool spent = p.released >= p.fuel;
    if (spent || (f.spray_seconds > 0 && p.hrr < c.k.extinguished_hrr)) {
      // Burnt out, or put out and wet (below damage and ignition).
      p.extra_fuel = spent || p.fuel <= 0 ? 0.0 : p.extra_fuel * (1 - p.released / p.fuel);
      F.clusters[p.cluster].put_out = !spent;
      p.cluster = -1;
      --F.burning_packages;
      p.hrr = 0;
      p.temperature = static_cast<float>(spent ? c.k.ambient : cooled);
    }
  }

  // 2. Heating and ignition, every heating_every-th update (surfaces change
  //    over tens of seconds): each package not burning takes in the flux of
  //    every flame (capped at a flame's emissive power) and loses heat by
  //    convection and re-radiation; past damage_temperature its goods are
  //    lost, past ignition_temperature it burns, in the fire that heats it most.
  if (++F.updates % c.k.heating_every == 0) {
    const double heat_dt = dt * c.k.heating_every, ef = flame_emissive_power(c);
    const double Ta = c.k.ambient, loss_a = kSigma * std::pow(Ta + kKelvin, 4);
    std::vector<uint32_t>& flames = scratch.flames;
    flames.clear();
    for (size_t k = 0; k < F.packages.size(); ++k)
      if (burning(F.packages[k]) && F.packages[k].hrr > 0) flames.push_back(static_cast<uint32_t>(k));
    bool warm = false;
    for (size_t k = 0; k < F.packages.size(); ++k) {
      FuelPackage& p = F.packages[k];
      if (burning(p)) continue;
      double q = 0, most = 0;
      int by = -1;
      for (uint32_t b : flames) {
        const double qb = package_flux(c, F.packages[b], p);
        q += qb;
        if (qb > most) {
          most = qb;
          by = F.packages[b].cluster;
        }
      }
      q = std::min(fd.spread_scale * q, ef);
      double T = p.temperature;
      if (q == 0 && T == Ta) continue;
      T += heat_dt * (q - c.k.convection * (T - Ta) - (kSigma * std::pow(T + kKelvin, 4) - loss_a)) / c.k.surface_capacity;
      if (std::abs(T - Ta) < 0.05) T = Ta;
      p.temperature = static_cast<float>(T);
      warm |= T > Ta + 1;
      if (p.shelf >= 0 && T >= c.k.damage_temperature) {
        const int present = level_goods(c, st, p.shelf, p.level);
        lose_goods(c, st, p, present - p.lost_present, by);
        p.lost_present = std::max(p.lost_present, present);
      }
      if (T >= fd.ignition_temperature && by >= 0) {
        // A shelf burns as one fire: a level joins the fire already on its shelf.
        if (p.shelf >= 0)
          for (int j = F.shelf_package[p.shelf]; j < F.shelf_package[p.shelf + 1]; ++j)
            if (burning(F.packages[j])) by = F.packages[j].cluster;
        if (start_burning(c, st, k, by)) ignited.push_back(p.cell);
      }
    }
    F.warm = warm;
  }
  for (FireCluster& f : F.clusters) f.spray_seconds = 0;
  refresh(c, st, scratch.weight);
}

double temperature_at(const SimContext& c, const SimState& st, Vec2 p) {
  const Grid& g = c.L.raster.grid;
  int x, y;
  if (g.cell_of(p, x, y)) {
    const size_t i = g.index(x, y);
    if (st.fire.cluster[i] >= 0) return c.k.flame_temperature;
    if (st.fire.fuel_initial[i] > 0) return st.fire.temperature[i];
  }
  if (st.fire.total_hrr <= 0) return c.k.ambient;
  return surface_temperature(c, flux_at(c, st, p));
}

}  // namespace wire::engine
