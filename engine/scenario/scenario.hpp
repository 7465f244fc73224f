// The scenario: one warehouse layout and its episode settings, as plain constant
// data. Parsed strictly from SCENARIO_FORMAT v1 (docs/scenario-format.md).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/error.hpp"
#include "engine/base/geometry.hpp"
#include "engine/scenario/mesh.hpp"

namespace wire::engine {

// A mesh named by the scenario: the path as written, where it resolved to, and
// the mesh itself (shared between every body that uses it).
struct MeshRef {
  std::string given;     // as written in the file
  std::string resolved;  // relative to the scenario file's folder
  SourceLoc loc;
  std::shared_ptr<const TriMesh> mesh;
};

// Everything shelves of one kind share (a rack's `shelf:` block, or a single shelf).
struct ShelfType {
  Vec3 size;  // m: footprint x, y and height (from the mesh when not given)
  int levels = 3;
  int goods_per_level = 4;
  double good_mass = 8;     // kg per unit of goods
  double good_value = 100;  // loss when one unit burns or is destroyed
  std::optional<MeshRef> mesh;

  int goods() const { return levels * goods_per_level; }
};

struct Rack {
  std::string id;
  Vec2 origin;  // centre of shelf (row 0, col 0)
  int rows = 1, cols = 1;
  Vec2 spacing;    // centre to centre, local x then local y
  double yaw = 0;  // degrees
  int shelf_type = 0;
  int first_shelf = 0;  // index into Scenario::shelves; shelves are row-major
  SourceLoc loc;
  std::string key;  // "racks[2]", for messages
};

struct Shelf {
  std::string id;  // rack shelves: "<rack>-<row>-<col>"
  Vec2 pos;        // centre of the footprint
  double yaw = 0;  // degrees
  int shelf_type = 0;
  int rack = -1;  // index into Scenario::racks, -1 for a single shelf
  int row = 0, col = 0;
  SourceLoc loc;
  std::string key;  // "racks[2]" or "shelves[0]", for messages
};

struct Obstacle {
  std::string id;
  Vec2 pos;
  Vec3 size;
  double yaw = 0;
  std::optional<MeshRef> mesh;
  SourceLoc loc;
  std::string key;
};

enum class StationKind { inbound, outbound, depot, charger, drop_zone };
const char* to_string(StationKind kind);

struct Station {
  std::string id;
  StationKind kind = StationKind::inbound;
  Vec2 pos;
  // Extension: the footprint that must stay clear of solids. When not given it
  // is a square as wide as an AGV: the place a docked AGV takes.
  std::optional<Vec2> size;
  SourceLoc loc;
  std::string key;
};

struct FleetDef {
  int count = 10;
  Vec3 size{0.9, 0.7, 0.35};
  double max_speed = 1.5;
  std::optional<MeshRef> mesh;
  SourceLoc loc;

  double half_width() const { return 0.5 * std::min(size.x, size.y); }
};

struct ResponderDef {
  int count = 3;
  Vec3 size{0.8, 0.8, 0.6};
  double max_speed = 2.0;
  double safe_distance = 1.0;  // d in eq. 3.3
  int carry_capacity = 2;      // cargo units per trip
  double extinguishant = 60;   // s of suppression before refilling at the depot
  std::optional<MeshRef> mesh;
  SourceLoc loc;
};

struct OperationsDef {
  int count = 40;
  double inbound_share = 0.5;
  std::array<int, 2> goods{1, 4};
  std::array<double, 2> release{0, 240};
  std::array<double, 2> deadline_slack{1.5, 3.0};
};

enum class IncidentType { device_failure = 0, shelf_anomaly = 1, fire = 2 };
inline constexpr int kIncidentTypes = 3;
const char* to_string(IncidentType type);

// Multinomial logit over severities K = I, II, III (eq. 3.1): level k has
// utility alpha[k] + beta[k] . X with X = [speed, load, environment].
struct SeverityModel {
  std::array<double, 3> alpha{};
  std::array<std::array<double, 3>, 3> beta{};
};

struct IncidentsDef {
  int count = 6;
  std::array<double, kIncidentTypes> weights{1, 1, 1};
  std::array<double, 2> onset{10, 180};
  double response_time = 20;  // CT in eq. 3.4
  std::array<SeverityModel, kIncidentTypes> severity;
};

struct FireDef {
  std::string growth = "fast";  // the class name, or "custom" for a number
  double alpha = 0.04688;       // kW/s^2
  double peak_hrr = 3000;       // kW
  double ignition_temperature = 300;
  double spread_scale = 1.0;
  double suppression_tau = 20;
};

struct EpisodeDef {
  double duration = 300;
  double decision_interval = 1.0;
  double physics_rate = 60;
};

struct RewardDef {
  double alpha = 1.0, beta = 0.5, gamma = 0.8;
  double r_s = 10, r_w = 2;
};

// The learners' view of an episode (docs/env.md), wire's `env:` extension;
// the limits are checked where the scenario is parsed (located errors) and
// wherever an Env is made (check_env_config).
struct EnvConfig {
  int grid = 11;                // n: cells per side of the local grid, centred on the responder (odd)
  double cell = 1.0;            // m per grid cell
  int max_moves = 6;            // move actions: toward up to this many G' neighbours
  int max_incidents = 6;        // open incidents described in the vector part, nearest first
  double unsafe_budget = 0.05;  // h_c: share of an episode's decisions allowed to be unsafe
};
struct EnvLimits {
  static constexpr int grid_min = 3, grid_max = 63;
  static constexpr double cell_min = 0.05, cell_max = 10;
  static constexpr int max_moves_min = 1, max_moves_max = 16;
  static constexpr int max_incidents_max = 64;
};
// Throws InputError naming the first bad field ("env.grid"), at `where`.
void check_env_config(const EnvConfig& c, const SourceLoc& where = {});

struct FloorDef {
  Vec2 size;
  double raster = 0.25;
};

struct Scenario {
  std::string file;  // path as given to the loader
  int version = 1;
  std::string name;
  std::string description;
  uint64_t seed = 0;
  FloorDef floor;
  std::vector<ShelfType> shelf_types;
  std::vector<Rack> racks;
  std::vector<Shelf> shelves;  // rack shelves first (rack by rack), then single shelves
  std::vector<Obstacle> obstacles;
  std::vector<Station> stations;
  FleetDef fleet;
  ResponderDef responders;
  OperationsDef operations;
  IncidentsDef incidents;
  FireDef fire;
  EpisodeDef episode;
  RewardDef reward;
  EnvConfig env;
  std::vector<InputWarning> warnings;  // located, for the CLI to print

  const ShelfType& type_of(const Shelf& s) const { return shelf_types[s.shelf_type]; }
  // A shelf's face on the floor: the middle of that side and its outward normal.
  struct FacePlace {
    Vec2 centre, normal;
  };
  FacePlace shelf_face(int shelf, Face f) const;
  int total_goods() const;
};

// Reads, parses and checks a scenario file; throws InputError naming
// file:line:col and key for anything wrong (syntax, schema, ranges, geometry).
// Reachability is checked when the layout is derived (derive_layout).
Scenario load_scenario(const std::string& path);

// The same from text already in memory; `file` names it in errors and mesh paths
// are resolved against its folder.
Scenario parse_scenario(const std::string& text, const std::string& file);

// Defaults of the severity model (SCENARIO_FORMAT v1).
SeverityModel default_severity(IncidentType type);

}  // namespace wire::engine
