// What the systems of an episode need from the scenario and layout: edge
// geometry, reservation conflicts, parking places, cargo slots, fire
// constants. Built once per scenario, inside its Model (model.hpp), and
// constant for every episode.
#pragma once

#include <array>

#include <cmath>
#include <vector>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/lane_index.hpp"
#include "engine/sim/traffic.hpp"

namespace wire::engine {

// Fire and physics constants wire chooses where the paper and format are silent
// (docs/model.md).
struct ModelConstants {
  double ambient = 20;                 // C
  double flame_temperature = 800;      // C of a burning cell
  double heat_of_combustion = 20000;   // kJ/kg of goods
  double agv_fuel = 300000;            // kJ: an AGV on fire (battery, plastics)
  double radiative_fraction = 0.35;    // chi_r
  double convection = 0.015;           // kW/(m^2 K): a heated surface's convective loss
  double surface_capacity = 5.0;       // kJ/(m^2 K): heat capacity of goods' heated surface layer
  double damage_temperature = 150;     // C: goods heated past this are lost (thermal damage)
  double decay_fraction = 0.7;         // a package decays once this share of its fuel is released
  double target_height = 0.5;          // m: height of a floor target (responder, AGV) for flux
  double fire_dt = 0.25;               // s between fire-field updates (growth, decay, fuel)
  int heating_every = 4;               // heating and ignition every this many updates (1 s)
  double extinguished_hrr = 1.0;       // kW: below this a suppressed fire is out
  double impassable_temperature = 200; // C at a node (5 kW/m^2 of radiant heat): responders cannot enter
  double incident_time_limit = 120;    // s an incident may stay open before it has failed
  double agv_accel = 1.0;              // m/s^2
  double responder_accel = 2.0;        // m/s^2
  double responder_slide_speed = 1.0;  // m/s sideways, moving to its lane
  double handling_base = 2.0;          // s per load or unload
  double handling_per_good = 1.0;      // s per unit
  double respond_range = 2.0;          // m: a responder at a device or cargo
  double spray_range = 3.5;            // m from a burning cell
  double pickup_range = 2.0;           // m
  double refill_rate = 20;             // s of extinguishant per s at the depot
  double depot_range = 2.0;            // m
  double blocking_period = 0.5;        // s between fallen-cargo blocking updates
  double dispatch_period = 0.5;        // s between dispatch rounds
  double replan_period = 1.0;          // s between the fleet's planning rounds (RHCR's h)
  double plan_step = 0.5;              // s per step of the traffic plans
  int plan_window = 24;                // steps planned ahead (RHCR's w: 12 s)
};

struct CargoSlot {
  Vec3 centre;  // in the shelf's frame: footprint centre at the origin, z up
};

struct SimContext {
  const Scenario& s;
  const Layout& L;
  ModelConstants k;

  // Edge geometry: cumulative arclength at each path point, of G' (for
  // responders) and of the lane graph (for AGVs).
  IdVec<EdgeId, std::vector<double>> edge_arc, lane_arc;
  double agv_clearance = 0;  // m: centres closer than this may touch
  double agv_half_diagonal = 0, responder_half_diagonal = 0;  // m, of their footprints
  // Reservation conflicts (docs/model.md): nodes within the AGV clearance of a
  // node, and nodes within it of an edge's inner part.
  ReservationConflicts conflicts;
  TrafficMap traffic;        // G' as the fleet's planner sees it (refers to the above)
  LaneIndex lane_index;      // where the lane graph's nodes and edges lie
  std::vector<NodeId> parking;  // one per AGV
  // Responders keep right where AGVs do: per G' edge inside a two-lane
  // corridor, the lane of each way of driving it as a shift from G' at each
  // end ({at a, at b} driving a to b, then {at b, at a} driving b to a; zero
  // elsewhere).
  IdVec<EdgeId, std::array<Vec2, 4>> keep_right;
  IdVec<NodeId, uint8_t> in_two_lanes;  // per G' node: inside a two-lane corridor
  // The shift from G' of a responder `along` metres into edge e from `from`.
  Vec2 keep_right_shift(EdgeId e, NodeId from, double along) const;

  // Cargo: size and slots per shelf type (levels x goods_per_level).
  std::vector<Vec3> cargo_size;
  std::vector<std::vector<CargoSlot>> cargo_slots;
  std::vector<std::vector<double>> level_tops;  // z of each level's board top
  std::vector<std::vector<uint32_t>> shelf_cells;  // raster cells of each shelf

  std::vector<NodeDistances> station_distances;  // G' distances from each station (operations' legs)
  NodeId depot_node = kNoNode;
  std::vector<int> drop_stations;  // drop zones, or the depot when there are none
  double total_goods_value = 0;

  SimContext(const Scenario& s, const Layout& L);
  SimContext(const SimContext&) = delete;  // `traffic` refers into it

  // Position and heading at `along` metres on edge e driven from node `from`.
  Vec2 edge_point(EdgeId e, NodeId from, double along, double* heading = nullptr) const;
  double edge_length(EdgeId e) const { return L.gp.edges[e].length; }
  // The same on the lane graph (AGVs).
  Vec2 lane_point(EdgeId e, NodeId from, double along, double* heading = nullptr) const;
  double lane_length(EdgeId e) const { return L.lanes.g.edges[e].length; }
  EdgeId lane_between(NodeId a, NodeId b) const;
  // How far a fallen box of shelf type `type` blocks G' nodes and edges: an
  // AGV's half-width plus the box's half-diagonal.
  double cargo_reach(int type) const {
    return L.agv_half_width + 0.5 * std::hypot(cargo_size[type].x, cargo_size[type].y);
  }
  EdgeId edge_between(NodeId a, NodeId b) const;
  // Does a rectangle (centre, extent, yaw) overlap a shelf or obstacle by
  // more than `depth`? Exact on the hulls of the solids whose raster cells
  // lie under its bounds: the turned rectangle's bounds, not its circle's
  // (beside a rack, the circle's square takes in the rack's cells).
  bool rect_hits_solid(Vec2 p, Vec2 size, double yaw, double depth) const;
};

}  // namespace wire::engine
