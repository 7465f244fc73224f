// SCENARIO_FORMAT v1 → Scenario. Strict: unknown keys, wrong types and values
// out of range are errors at their file:line:col.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/scenario/scenario.hpp"
#include "engine/scenario/scenario_check.hpp"
#include "engine/scenario/yaml_guard.hpp"
#include "engine/scenario/yaml_reader.hpp"

namespace wire::engine {

using yaml::above;
using yaml::at_least;
using yaml::between;
using yaml::Field;
using yaml::Map;

namespace {

// Caps that keep a hostile or mistaken file from exhausting memory or time.
constexpr int kMaxRackEntries = 1000;
constexpr int kMaxShelves = 20000;
constexpr int kMaxObstacles = 10000;
constexpr int kMaxStations = 1000;
constexpr int64_t kMaxGoods = 500'000;
constexpr double kMaxFloorSide = 2000;  // m
constexpr double kMaxCells = 8e6;       // raster cells
constexpr double kMaxYaw = 3600;        // degrees, either way

class Parser {
 public:
  Parser(const std::string& file, Scenario& out) : file_(file), dir_(std::filesystem::path(file).parent_path()), s_(out) {}

  void run(const YAML::Node& root) {
    const Field top{root, "", file_};
    if (!root.IsMap()) top.fail("a scenario must be a mapping of keys (version, name, floor, ...)");
    const Map m(top, {"version", "name", "description", "seed", "floor", "racks", "shelves", "obstacles", "stations",
                      "fleet", "responders", "operations", "incidents", "fire", "episode", "reward", "env"});
    const Field version = m.require("version");
    s_.version = static_cast<int>(yaml::integer(version, 0, 1'000'000));
    if (s_.version != 1)
      version.fail("unsupported version " + std::to_string(s_.version) + "; this wire reads version 1");
    const Field name = m.require("name");
    s_.name = yaml::string(name);
    if (s_.name.empty() || s_.name.size() > 64 ||
        s_.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos)
      name.fail("a name is 1 to 64 characters of [a-z0-9-], got '" + s_.name + "'");
    if (auto f = m.get("description")) s_.description = yaml::string(*f);
    if (auto f = m.get("seed")) s_.seed = yaml::unsigned_integer(*f);
    floor(m.require("floor"));
    if (auto f = m.get("racks")) racks(*f);
    if (auto f = m.get("shelves")) shelves(*f);
    if (auto f = m.get("obstacles")) obstacles(*f);
    stations(m.require("stations"));
    if (auto f = m.get("fleet")) fleet(*f);
    if (auto f = m.get("responders")) responders(*f);
    if (auto f = m.get("operations")) operations(*f);
    if (auto f = m.get("incidents")) incidents(*f);
    else defaults_for_incidents();
    if (auto f = m.get("fire")) fire(*f);
    if (auto f = m.get("episode")) episode(*f);
    if (auto f = m.get("reward")) reward(*f);
    if (auto f = m.get("env")) env(*f);
    cross_checks(m);
  }

 private:
  void floor(const Field& f) {
    const Map m(f, {"size", "raster"});
    const Field size = m.require("size");
    s_.floor.size = yaml::vec2(size, above(0, kMaxFloorSide));
    if (auto r = m.get("raster")) s_.floor.raster = yaml::number(*r, between(0.05, 2.0));
    const double cells = std::ceil(s_.floor.size.x / s_.floor.raster) * std::ceil(s_.floor.size.y / s_.floor.raster);
    if (cells > kMaxCells) {
      const Field& where = m.has("raster") ? *m.get("raster") : size;
      where.fail("the floor at this raster has " + std::to_string(static_cast<long long>(cells)) +
                 " cells, more than the 8,000,000 allowed; use a coarser floor.raster");
    }
  }

  std::optional<MeshRef> mesh(const Field& f) {
    MeshRef ref;
    ref.given = yaml::string(f);
    // SCENARIO_FORMAT's example writes `mesh: optional` for "may be left out".
    if (ref.given == "optional" || ref.given == "none") {
      s_.warnings.push_back({f.loc(), f.path, "'mesh: " + ref.given + "' means no mesh (a box of `size`); leave the key out instead"});
      return std::nullopt;
    }
    ref.loc = f.loc();
    if (ref.given.empty()) f.fail("a mesh path must not be empty");
    const std::filesystem::path p = std::filesystem::path(ref.given).is_absolute() ? std::filesystem::path(ref.given)
                                                                                    : dir_ / ref.given;
    ref.resolved = p.lexically_normal().string();
    if (!is_supported_mesh_extension(ref.resolved))
      f.fail("mesh '" + ref.given + "' has an unsupported format (accepted: .obj, .stl, .dae, .gltf, .glb)");
    std::error_code ec;
    if (!std::filesystem::exists(ref.resolved, ec))
      f.fail("mesh file '" + ref.given + "' not found (looked for " + ref.resolved + ")");
    auto it = meshes_.find(ref.resolved);
    if (it == meshes_.end()) {
      try {
        auto loaded = std::make_shared<TriMesh>(load_mesh(ref.resolved));
        for (const std::string& w : loaded->warnings)
          s_.warnings.push_back({ref.loc, f.path, "mesh '" + ref.given + "': " + w});
        it = meshes_.emplace(ref.resolved, std::move(loaded)).first;
      } catch (const MeshError& e) {
        f.fail("mesh '" + ref.given + "' " + (std::string(e.what()).rfind("cannot", 0) == 0 ? "" : "is unusable: ") +
               e.what());
      }
    }
    ref.mesh = it->second;
    const Vec3 e = ref.mesh->extent();
    if (e.x < 1e-3 || e.y < 1e-3 || e.z < 1e-3)
      f.fail("mesh '" + ref.given + "' is flat or empty (bounds " + dims(e) + " m); a solid needs volume");
    if (e.x > 1000 || e.y > 1000 || e.z > 1000)
      f.fail("mesh '" + ref.given + "' is " + dims(e) + " m; larger than 1 km (wrong units?)");
    return ref;
  }

  static std::string dims(Vec3 v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3g x %.3g x %.3g", v.x, v.y, v.z);
    return buf;
  }

  // `size` must be given without a mesh; with one it defaults to the mesh's
  // bounds and, when given, must agree with them within 5 %.
  Vec3 size_with_mesh(const Map& m, const std::optional<MeshRef>& mesh_ref, yaml::Range r) {
    const auto size = m.get("size");
    if (!mesh_ref) {
      if (!size) m.self().fail("needs 'size' (or a 'mesh' to take it from)");
      return yaml::vec3(*size, r);
    }
    const Vec3 e = mesh_ref->mesh->extent();
    if (!size) return e;
    const Vec3 v = yaml::vec3(*size, r);
    const auto off = [](double a, double b) { return std::abs(a - b) > 0.05 * b; };
    if (off(v.x, e.x) || off(v.y, e.y) || off(v.z, e.z))
      size->fail("size " + dims(v) + " does not match the bounds of mesh '" + mesh_ref->given + "', " + dims(e) +
                 " m, within 5 %");
    return e;
  }

  ShelfType shelf_type(const Map& m) {
    ShelfType t;
    if (auto f = m.get("mesh")) t.mesh = mesh(*f);
    t.size = size_with_mesh(m, t.mesh, above(0, 100));
    if (auto f = m.get("levels")) t.levels = static_cast<int>(yaml::integer(*f, 1, 50));
    if (auto f = m.get("goods_per_level")) t.goods_per_level = static_cast<int>(yaml::integer(*f, 0, 1000));
    if (auto f = m.get("good_mass")) t.good_mass = yaml::number(*f, above(0, 10000));
    if (auto f = m.get("good_value")) t.good_value = yaml::number(*f, between(0, 1e9));
    return t;
  }

  double yaw(const Map& m) {
    if (auto f = m.get("yaw")) return yaml::number(*f, between(-kMaxYaw, kMaxYaw));
    return 0;
  }

  void claim_id(std::map<std::string, SourceLoc>& ids, const Field& f, const std::string& id, const char* what) {
    const auto [it, fresh] = ids.emplace(id, f.loc());
    if (!fresh) f.fail(std::string(what) + " id '" + id + "' is already used at " + to_string(it->second));
  }

  void add_goods(const Field& f, const ShelfType& t, int64_t shelves) {
    goods_ += t.goods() * shelves;
    if (goods_ > kMaxGoods)
      f.fail("the scenario stores more than " + std::to_string(kMaxGoods) + " units of goods in all");
  }

  void add_shelves(const Field& f, int64_t n) {
    if (static_cast<int64_t>(s_.shelves.size()) + n > kMaxShelves)
      f.fail("the scenario has more than " + std::to_string(kMaxShelves) + " shelves in all");
  }

  void racks(const Field& f) {
    for (const Field& e : yaml::sequence(f, kMaxRackEntries)) {
      const Map m(e, {"id", "origin", "rows", "cols", "spacing", "yaw", "shelf"});
      Rack r;
      const Field idf = m.require("id");
      r.id = yaml::identifier(idf);
      claim_id(shelf_ids_, idf, r.id, "rack");
      r.origin = yaml::vec2(m.require("origin"), between(-1e4, 1e4));
      const Field rows = m.require("rows"), cols = m.require("cols");
      r.rows = static_cast<int>(yaml::integer(rows, 1, kMaxShelves));
      r.cols = static_cast<int>(yaml::integer(cols, 1, kMaxShelves));
      add_shelves(rows, static_cast<int64_t>(r.rows) * r.cols);
      r.spacing = yaml::vec2(m.require("spacing"), above(0, 1000));
      r.yaw = yaw(m);
      r.loc = e.loc();
      r.key = e.path;
      const Field shelf = m.require("shelf");
      const Map sm(shelf, {"size", "levels", "goods_per_level", "good_mass", "good_value", "mesh"});
      s_.shelf_types.push_back(shelf_type(sm));
      r.shelf_type = static_cast<int>(s_.shelf_types.size() - 1);
      add_goods(shelf, s_.shelf_types.back(), static_cast<int64_t>(r.rows) * r.cols);
      r.first_shelf = static_cast<int>(s_.shelves.size());
      const double yaw_rad = deg_to_rad(r.yaw);
      for (int row = 0; row < r.rows; ++row) {
        for (int col = 0; col < r.cols; ++col) {
          Shelf s;
          s.id = r.id + "-" + std::to_string(row) + "-" + std::to_string(col);
          s.pos = r.origin + rotate({col * r.spacing.x, row * r.spacing.y}, yaw_rad);
          s.yaw = r.yaw;
          s.shelf_type = r.shelf_type;
          s.rack = static_cast<int>(s_.racks.size());
          s.row = row;
          s.col = col;
          s.loc = r.loc;
          s.key = r.key;
          claim_id(shelf_ids_, idf, s.id, "shelf");
          s_.shelves.push_back(std::move(s));
        }
      }
      s_.racks.push_back(std::move(r));
    }
  }

  void shelves(const Field& f) {
    for (const Field& e : yaml::sequence(f, kMaxShelves)) {
      const Map m(e, {"id", "pos", "yaw", "size", "levels", "goods_per_level", "good_mass", "good_value", "mesh"});
      add_shelves(e, 1);
      Shelf s;
      const Field idf = m.require("id");
      s.id = yaml::identifier(idf);
      claim_id(shelf_ids_, idf, s.id, "shelf");
      s.pos = yaml::vec2(m.require("pos"), between(-1e4, 1e4));
      s.yaw = yaw(m);
      s_.shelf_types.push_back(shelf_type(m));
      add_goods(e, s_.shelf_types.back(), 1);
      s.shelf_type = static_cast<int>(s_.shelf_types.size() - 1);
      s.loc = e.loc();
      s.key = e.path;
      s_.shelves.push_back(std::move(s));
    }
  }

  void obstacles(const Field& f) {
    for (const Field& e : yaml::sequence(f, kMaxObstacles)) {
      const Map m(e, {"id", "pos", "size", "yaw", "mesh"});
      Obstacle o;
      const Field idf = m.require("id");
      o.id = yaml::identifier(idf);
      claim_id(obstacle_ids_, idf, o.id, "obstacle");
      o.pos = yaml::vec2(m.require("pos"), between(-1e4, 1e4));
      o.yaw = yaw(m);
      if (auto mf = m.get("mesh")) o.mesh = mesh(*mf);
      o.size = size_with_mesh(m, o.mesh, above(0, 1000));
      o.loc = e.loc();
      o.key = e.path;
      s_.obstacles.push_back(std::move(o));
    }
  }

  void stations(const Field& f) {
    const auto entries = yaml::sequence(f, kMaxStations);
    for (const Field& e : entries) {
      const Map m(e, {"id", "kind", "pos", "size"});
      Station st;
      const Field idf = m.require("id");
      st.id = yaml::identifier(idf);
      claim_id(station_ids_, idf, st.id, "station");
      const Field kind = m.require("kind");
      const std::string k = yaml::string(kind);
      if (k == "inbound") st.kind = StationKind::inbound;
      else if (k == "outbound") st.kind = StationKind::outbound;
      else if (k == "depot") st.kind = StationKind::depot;
      else if (k == "charger") st.kind = StationKind::charger;
      else if (k == "drop_zone") st.kind = StationKind::drop_zone;
      else kind.fail("unknown station kind '" + k + "' (expected inbound, outbound, depot, charger or drop_zone)");
      st.pos = yaml::vec2(m.require("pos"), between(-1e4, 1e4));
      if (auto sz = m.get("size")) st.size = yaml::vec2(*sz, above(0, 100));
      st.loc = e.loc();
      st.key = e.path;
      s_.stations.push_back(std::move(st));
    }
    for (StationKind need : {StationKind::inbound, StationKind::outbound, StationKind::depot}) {
      if (std::none_of(s_.stations.begin(), s_.stations.end(), [&](const Station& s) { return s.kind == need; }))
        f.fail(std::string("needs at least one station of kind '") + to_string(need) +
               "' (a scenario needs inbound, outbound and depot stations)");
    }
  }

  void fleet(const Field& f) {
    const Map m(f, {"count", "size", "max_speed", "mesh"});
    FleetDef& d = s_.fleet;
    d.loc = f.loc();
    if (auto c = m.get("count")) d.count = static_cast<int>(yaml::integer(*c, 0, 1000));
    if (auto mf = m.get("mesh")) d.mesh = mesh(*mf);
    if (m.has("size") || d.mesh) d.size = size_with_mesh(m, d.mesh, above(0, 20));
    if (auto v = m.get("max_speed")) d.max_speed = yaml::number(*v, above(0, 20));
  }

  void responders(const Field& f) {
    const Map m(f, {"count", "size", "max_speed", "safe_distance", "carry_capacity", "extinguishant", "mesh"});
    ResponderDef& d = s_.responders;
    d.loc = f.loc();
    if (auto c = m.get("count")) d.count = static_cast<int>(yaml::integer(*c, 1, 64));
    if (auto mf = m.get("mesh")) d.mesh = mesh(*mf);
    if (m.has("size") || d.mesh) d.size = size_with_mesh(m, d.mesh, above(0, 20));
    if (auto v = m.get("max_speed")) d.max_speed = yaml::number(*v, above(0, 20));
    if (auto v = m.get("safe_distance")) d.safe_distance = yaml::number(*v, between(0, 100));
    if (auto v = m.get("carry_capacity")) d.carry_capacity = static_cast<int>(yaml::integer(*v, 1, 1000));
    if (auto v = m.get("extinguishant")) d.extinguishant = yaml::number(*v, above(0, 1e6));
  }

  void operations(const Field& f) {
    const Map m(f, {"count", "inbound_share", "goods", "release", "deadline_slack"});
    OperationsDef& d = s_.operations;
    if (auto v = m.get("count")) d.count = static_cast<int>(yaml::integer(*v, 0, 100000));
    if (auto v = m.get("inbound_share")) d.inbound_share = yaml::number(*v, between(0, 1));
    if (auto v = m.get("goods")) {
      const auto g = yaml::interval(*v, between(1, 1000));
      if (g[0] != std::floor(g[0]) || g[1] != std::floor(g[1])) v->fail("goods are whole units: expected integers");
      d.goods = {static_cast<int>(g[0]), static_cast<int>(g[1])};
    }
    if (auto v = m.get("release")) {
      d.release = yaml::interval(*v, between(0, 1e7));
      release_at_ = {v->loc(), v->path};
    }
    if (auto v = m.get("deadline_slack")) d.deadline_slack = yaml::interval(*v, above(0, 1000));
  }

  SeverityModel severity_model(const Field& f, IncidentType type) {
    const Map m(f, {"alpha", "beta"});
    SeverityModel sm = default_severity(type);
    if (auto a = m.get("alpha")) {
      const Vec3 v = yaml::vec3(*a, between(-100, 100));
      sm.alpha = {v.x, v.y, v.z};
    }
    if (auto b = m.get("beta")) {
      const auto rows = yaml::sequence(*b, 3);
      if (rows.size() != 3) b->fail("expected 3 rows (severity I, II, III) of 3 numbers (speed, load, environment)");
      for (int k = 0; k < 3; ++k) {
        const Vec3 v = yaml::vec3(rows[k], between(-100, 100));
        sm.beta[k] = {v.x, v.y, v.z};
      }
    }
    return sm;
  }

  void defaults_for_incidents() {
    for (int t = 0; t < kIncidentTypes; ++t) s_.incidents.severity[t] = default_severity(static_cast<IncidentType>(t));
  }

  void incidents(const Field& f) {
    defaults_for_incidents();
    const Map m(f, {"count", "types", "onset", "response_time", "severity"});
    IncidentsDef& d = s_.incidents;
    if (auto v = m.get("count")) d.count = static_cast<int>(yaml::integer(*v, 0, 10000));
    if (auto v = m.get("types")) {
      // Naming the types replaces the default mix: an absent type gets weight 0.
      const Map tm(*v, {"device_failure", "shelf_anomaly", "fire"});
      const char* names[] = {"device_failure", "shelf_anomaly", "fire"};
      for (int t = 0; t < kIncidentTypes; ++t) {
        auto w = tm.get(names[t]);
        d.weights[t] = w ? yaml::number(*w, between(0, 1e6)) : 0.0;
      }
      if (d.weights[0] + d.weights[1] + d.weights[2] <= 0 && d.count > 0)
        v->fail("at least one incident type needs a weight > 0");
      types_at_ = {v->loc(), v->path};
    }
    if (auto v = m.get("onset")) {
      d.onset = yaml::interval(*v, between(0, 1e7));
      onset_at_ = {v->loc(), v->path};
    }
    if (auto v = m.get("response_time")) d.response_time = yaml::number(*v, above(0, 1e6));
    if (auto v = m.get("severity")) {
      const Map sm(*v, {"device_failure", "shelf_anomaly", "fire"});
      const char* names[] = {"device_failure", "shelf_anomaly", "fire"};
      for (int t = 0; t < kIncidentTypes; ++t)
        if (auto e = sm.get(names[t])) d.severity[t] = severity_model(*e, static_cast<IncidentType>(t));
    }
  }

  void fire(const Field& f) {
    const Map m(f, {"growth", "peak_hrr", "ignition_temperature", "spread_scale", "suppression_tau"});
    FireDef& d = s_.fire;
    if (auto g = m.get("growth")) {
      const std::string v = g->node.IsScalar() ? g->node.Scalar() : "";
      static const std::pair<const char*, double> classes[] = {
          {"slow", 0.00293}, {"medium", 0.01172}, {"fast", 0.04688}, {"ultrafast", 0.1876}};
      bool named = false;
      for (const auto& [name, alpha] : classes) {
        if (v == name) {
          d.growth = name;
          d.alpha = alpha;
          named = true;
        }
      }
      if (!named) {
        if (!g->node.IsScalar() || v.empty() || !(std::isdigit(static_cast<unsigned char>(v[0])) || v[0] == '.'))
          g->fail("expected slow, medium, fast, ultrafast or a number (alpha in kW/s^2), got '" + v + "'");
        d.growth = "custom";
        d.alpha = yaml::number(*g, above(0, 100));
      }
    }
    if (auto v = m.get("peak_hrr")) d.peak_hrr = yaml::number(*v, above(0, 1e6));
    if (auto v = m.get("ignition_temperature")) d.ignition_temperature = yaml::number(*v, above(20, 3000));
    if (auto v = m.get("spread_scale")) d.spread_scale = yaml::number(*v, between(0, 1000));
    if (auto v = m.get("suppression_tau")) d.suppression_tau = yaml::number(*v, above(0, 1e6));
  }

  void episode(const Field& f) {
    const Map m(f, {"duration", "decision_interval", "physics_rate"});
    EpisodeDef& d = s_.episode;
    if (auto v = m.get("duration")) {
      d.duration = yaml::number(*v, above(0, 1e6));
      duration_at_ = {v->loc(), v->path};
    }
    if (auto v = m.get("physics_rate")) d.physics_rate = yaml::number(*v, between(10, 1000));
    if (auto v = m.get("decision_interval")) {
      d.decision_interval = yaml::number(*v, above(0, 1e6));
      if (d.decision_interval * d.physics_rate < 1 - 1e-9)
        v->fail("must be at least one physics step (1/physics_rate = " + std::to_string(1 / d.physics_rate) + " s)");
      if (d.decision_interval > d.duration) v->fail("must not be longer than episode.duration");
    }
    if (d.duration * d.physics_rate > 1e9)
      f.fail("duration x physics_rate is more than 10^9 physics steps per episode");
  }

  void reward(const Field& f) {
    const Map m(f, {"alpha", "beta", "gamma", "r_s", "r_w"});
    RewardDef& d = s_.reward;
    if (auto v = m.get("alpha")) d.alpha = yaml::number(*v, between(0, 1));
    if (auto v = m.get("beta")) d.beta = yaml::number(*v, between(0, 1));
    if (auto v = m.get("gamma")) d.gamma = yaml::number(*v, between(0, 1));
    if (auto v = m.get("r_s")) d.r_s = yaml::number(*v, between(0, 1e6));
    if (auto v = m.get("r_w")) d.r_w = yaml::number(*v, between(0, 1e6));
  }

  void env(const Field& f) {
    using L = EnvLimits;
    const Map m(f, {"grid", "cell", "max_moves", "max_incidents", "unsafe_budget"});
    EnvConfig& d = s_.env;
    if (auto v = m.get("grid")) {
      d.grid = static_cast<int>(yaml::integer(*v, L::grid_min, L::grid_max));
      if (d.grid % 2 == 0) v->fail("must be odd, so that the grid has a centre cell, got " + std::to_string(d.grid));
    }
    if (auto v = m.get("cell")) d.cell = yaml::number(*v, between(L::cell_min, L::cell_max));
    if (auto v = m.get("max_moves")) d.max_moves = static_cast<int>(yaml::integer(*v, L::max_moves_min, L::max_moves_max));
    if (auto v = m.get("max_incidents")) d.max_incidents = static_cast<int>(yaml::integer(*v, 0, L::max_incidents_max));
    if (auto v = m.get("unsafe_budget")) d.unsafe_budget = yaml::number(*v, between(0, 1));
    check_env_config(d, f.loc());  // one rule: the same check as an Env made in code
  }

  void cross_checks(const Map& m) {
    if (s_.operations.count > 0 && s_.fleet.count == 0) {
      const Field where = m.get("fleet") ? *m.get("fleet") : m.self();
      where.fail("operations.count is " + std::to_string(s_.operations.count) + " but the fleet has no AGVs");
    }
    if (s_.incidents.count > 0 && s_.shelves.empty() && s_.fleet.count == 0)
      m.self().fail("incidents need shelves or AGVs to happen at");
    self_defeating(m);
  }

  // A key and where it is, for warnings about keys that may be left out.
  struct At {
    SourceLoc loc;
    std::string key;
  };

  // Legal but self-defeating: warnings (validate --strict makes them errors).
  void self_defeating(const Map& m) {
    const double end = s_.episode.duration;
    const At file{m.self().loc(), ""};
    const At& duration = duration_at_.loc.line ? duration_at_ : file;
    const auto warn = [&](const At& at, const std::string& msg) { s_.warnings.push_back({at.loc, at.key, msg}); };
    // The share of a uniform draw from [a, b] that falls after the episode's end.
    const auto late_share = [&](const std::array<double, 2>& w) {
      if (w[0] >= end) return 1.0;
      return w[1] > end ? (w[1] - end) / (w[1] - w[0]) : 0.0;
    };
    // Draws from a window reaching past the end: what is lost, at the window's key
    // (at episode.duration when the window is left at its default).
    const auto past_end = [&](int count, const std::array<double, 2>& w, const At& given, const std::string& what,
                              const std::string& all_lost, const std::string& some_lost) {
      const double p = late_share(w);
      if (count == 0 || p <= 0) return;
      warn(given.loc.line ? given : duration,
           what + " [" + format_number(w[0]) + ", " + format_number(w[1]) + "] s but episodes end at " +
               format_number(end) + " s: " +
               (p >= 1 ? all_lost : "about " + format_number(std::round(100 * p)) + " % of them " + some_lost));
    };
    const IncidentsDef& inc = s_.incidents;
    past_end(inc.count, inc.onset, onset_at_, "incident onsets are drawn from",
             "none of the " + std::to_string(inc.count) + " incidents can happen", "never happen");
    const OperationsDef& op = s_.operations;
    past_end(op.count, op.release, release_at_, "operations are released from",
             "none of the " + std::to_string(op.count) + " can be done", "can never be done");
    if (inc.count == 0) return;
    // Incident types that find nothing to strike: device failures strike AGVs,
    // shelf anomalies stocked shelves, fires an AGV or else a stocked shelf.
    const bool agvs = s_.fleet.count > 0;
    const bool stock = goods_ > 0 || (op.count > 0 && op.inbound_share > 0);
    const auto section = m.get("incidents");
    const At types = types_at_.loc.line ? types_at_ : section ? At{section->loc(), "incidents"} : file;
    const char* names[] = {"device_failure", "shelf_anomaly", "fire"};
    const bool can[] = {agvs, stock, agvs || stock};
    const char* why[] = {"they strike AGVs and the fleet has none", "no shelf ever holds goods",
                         "there is no AGV and no shelf ever holds goods"};
    for (int k = 0; k < kIncidentTypes; ++k)
      if (inc.weights[k] > 0 && !can[k]) warn(types, std::string(names[k]) + " incidents can never happen: " + why[k]);
  }

  std::string file_;
  std::filesystem::path dir_;
  Scenario& s_;
  std::map<std::string, std::shared_ptr<const TriMesh>> meshes_;
  std::map<std::string, SourceLoc> shelf_ids_, obstacle_ids_, station_ids_;
  int64_t goods_ = 0;
  At release_at_, onset_at_, types_at_, duration_at_;  // where these keys are, when given
};

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file) {
  guard_yaml(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({file, e.mark.line + 1, e.mark.column + 1}, "", "YAML syntax error: " + e.msg);
  }
  Scenario s;
  s.file = file;
  Parser(file, s).run(root);
  check_scenario_geometry(s);
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    // exists() is false for a link that leads nowhere too: say which.
    if (ec && ec != std::errc::no_such_file_or_directory) throw InputError({path, 0, 0}, "", "cannot be opened: " + ec.message());
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec)))
      throw InputError({path, 0, 0}, "", "is a symbolic link to '" + std::filesystem::read_symlink(path, ec).string() + "', which does not exist");
    throw InputError({path, 0, 0}, "", "no such file");
  }
  if (std::filesystem::is_directory(path, ec)) throw InputError({path, 0, 0}, "", "is a directory, not a scenario file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError({path, 0, 0}, "", "is not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError({path, 0, 0}, "", "cannot read: " + ec.message());
  check_scenario_size(size, path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot open for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parse_scenario(buf.str(), path);
}

}  // namespace wire::engine
