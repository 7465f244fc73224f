#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/sim/cargo.hpp"
#include "engine/scenario/footprint.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/metrics.hpp"
#include "render/gl.hpp"
#include "render/gl_context.hpp"
#include "render/hud_font.hpp"
#include "render/map_image.hpp"
#include "render/mesh_cache.hpp"

namespace wire::render {

using engine::Vec2;
using engine::Vec3;

namespace scene_colours {
Rgba station(engine::StationKind kind) {
  // The layout maps' colours, so a pad reads the same in both.
  const Rgb c = map_colours::station(kind);
  return {c[0], c[1], c[2], 255};
}
Rgba incident(engine::IncidentType type) {
  switch (type) {
    case engine::IncidentType::device_failure: return {236, 40, 40};
    case engine::IncidentType::shelf_anomaly: return {245, 170, 20};
    case engine::IncidentType::fire: return {255, 96, 0};
  }
  return {255, 255, 255};
}
Rgba heat(double t) {
  // Dull red at 100 C through orange to yellow-white above 900 C.
  struct Stop {
    double t;
    double r, g, b;
  };
  static constexpr Stop stops[] = {{100, 110, 20, 0}, {300, 220, 50, 0}, {600, 255, 120, 10}, {900, 255, 210, 80}, {1200, 255, 245, 190}};
  if (t <= stops[0].t) return {110, 20, 0};
  for (size_t i = 1; i < std::size(stops); ++i)
    if (t <= stops[i].t) {
      const double k = (t - stops[i - 1].t) / (stops[i].t - stops[i - 1].t);
      auto mix = [k](double a, double b) { return static_cast<uint8_t>(std::lround(a + k * (b - a))); };
      return {mix(stops[i - 1].r, stops[i].r), mix(stops[i - 1].g, stops[i].g), mix(stops[i - 1].b, stops[i].b)};
    }
  return {255, 245, 190};
}
}  // namespace scene_colours

namespace {

namespace col = scene_colours;

// Heights that keep coplanar floor layers apart (m).
constexpr double kAisleZ = 0.004, kLaneZ = 0.008, kPadZ = 0.012, kFireZ = 0.016, kGraphZ = 0.03;

Rgba shade(Rgba c, double k) {
  auto f = [k](uint8_t v) { return static_cast<uint8_t>(std::clamp(v * k, 0.0, 255.0)); };
  return {f(c.r), f(c.g), f(c.b), c.a};
}
Rgba with_alpha(Rgba c, double a) { return {c.r, c.g, c.b, static_cast<uint8_t>(std::clamp(a, 0.0, 1.0) * 255)}; }

// A vertex buffer holding one batch.
class GpuBuffer {
 public:
  GpuBuffer() { glGenBuffers(1, &vbo_); }
  ~GpuBuffer() { glDeleteBuffers(1, &vbo_); }
  GpuBuffer(const GpuBuffer&) = delete;
  GpuBuffer& operator=(const GpuBuffer&) = delete;

  void upload(const TriangleBatch& b, GLenum usage) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(b.vertex_count() * sizeof(Vertex)), b.vertices().data(), usage);
    count_ = b.vertex_count();
  }
  size_t draw() const {
    if (count_ == 0) return 0;
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glVertexPointer(3, GL_FLOAT, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, pos)));
    glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, colour)));
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(count_));
    return count_ / 3;
  }

 private:
  GLuint vbo_ = 0;
  size_t count_ = 0;
};

uint64_t fnv(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xFF)) * 0x100000001b3ULL;
  return h;
}

}  // namespace

struct SceneRenderer::Impl {
  engine::ModelPtr model;
  const engine::Scenario& s;  // model->scenario
  const engine::Layout& L;    // model->layout
  SceneOptions opt;
  MeshCache meshes;
  std::vector<std::string> warnings;
  std::unique_ptr<HudFont> font;
  int font_px = 0;
  // Closed solids are drawn with back faces culled (half the triangles never
  // reach the rasteriser); meshes of unknown winding and glows are not.
  GpuBuffer statics, statics_open, goods, lit, emissive, additive;
  uint64_t goods_key = 0;
  bool goods_built = false, statics_built = false;
  TriangleBatch scratch, scratch_open{Shading::lit_two_sided};
  FrameGeometry kept, kept_statics, kept_goods;
  size_t triangles = 0;
  double shelf_top = 0;  // m: the tallest shelf

  Impl(engine::ModelPtr m, const SceneOptions& o) : model(std::move(m)), s(model->scenario), L(model->layout), opt(o) {
    for (const auto& t : s.shelf_types) shelf_top = std::max(shelf_top, t.size.z);
  }

  // --- geometry that never changes ---------------------------------------------------

  void build_statics(const engine::SimContext& ctx) {
    TriangleBatch& b = scratch;
    TriangleBatch& open = scratch_open;
    b.clear();
    open.clear();
    b.floor_rect({0, 0}, s.floor.size, 0, col::floor);
    // The floor AGVs drive on, one rectangle per run of free cells in a row.
    const engine::Grid& g = L.raster.grid;
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx;) {
        if (!L.agv_free[g.index(x, y)]) {
          ++x;
          continue;
        }
        int end = x;
        while (end < g.nx && L.agv_free[g.index(end, y)]) ++end;
        const double inflate = L.agv_half_width;  // free cells are centres; the aisle is wider by the half-width
        b.floor_rect({x * g.cell - inflate, y * g.cell}, {end * g.cell + inflate, (y + 1) * g.cell}, kAisleZ, col::aisle);
        x = end;
      }
    for (const auto& e : L.gp.edges)
      for (size_t k = 1; k < e.path.size(); ++k) b.floor_line(e.path[k - 1], e.path[k], 0.07, kLaneZ, col::lane);
    for (const auto& st : s.stations) {
      const auto fp = engine::station_footprint(st, s.fleet);
      const auto bb = fp.bounds();
      b.floor_rect(bb.min, bb.max, kPadZ, col::station(st.kind));
    }
    for (size_t i = 0; i < s.shelves.size(); ++i) {
      const engine::Shelf& sh = s.shelves[i];
      const engine::ShelfType& t = s.type_of(sh);
      const double yaw = sh.yaw * M_PI / 180;
      if (const LocalMesh* m = meshes.get(t.mesh, "shelf type " + std::to_string(sh.shelf_type))) {
        (m->closed ? b : open).mesh(*m, Placement::yawed({sh.pos.x, sh.pos.y, 0}, yaw), col::shelf);
      } else {
        for (const auto& part : engine::shelf_parts(ctx, sh.shelf_type, true)) {
          const double c = std::cos(yaw), sn = std::sin(yaw);
          const Vec3 at{sh.pos.x + c * part.centre.x - sn * part.centre.y, sh.pos.y + sn * part.centre.x + c * part.centre.y,
                        part.centre.z};
          b.box(Placement::yawed(at, yaw), part.size, col::shelf);
        }
      }
    }
    for (const auto& o : s.obstacles) {
      const double yaw = o.yaw * M_PI / 180;
      if (const LocalMesh* m = meshes.get(o.mesh, "obstacle " + o.id))
        (m->closed ? b : open).mesh(*m, Placement::yawed({o.pos.x, o.pos.y, 0}, yaw), col::obstacle);
      else
        b.box(Placement::yawed({o.pos.x, o.pos.y, 0.5 * o.size.z}, yaw), o.size, col::obstacle, false);
    }
    statics.upload(b, GL_STATIC_DRAW);
    statics_open.upload(open, GL_STATIC_DRAW);
    if (opt.keep_geometry) {
      kept_statics.culled = b.vertices();
      kept_statics.open = open.vertices();
    }
  }

  // Goods on shelves change only when an operation, a fire or an anomaly moves them.
  void update_goods(const engine::Simulation& sim) {
    const engine::SimState& st = sim.state();
    uint64_t key = 0xcbf29ce484222325ULL;
    for (const auto& slots : st.shelf_cargo) {
      key = fnv(key, slots.size());
      for (const auto& sb : slots) key = fnv(fnv(key, static_cast<uint64_t>(sb.slot)), static_cast<uint64_t>(sb.body.value()));
    }
    if (goods_built && key == goods_key) return;
    TriangleBatch& b = scratch;
    b.clear();
    const engine::SimContext& ctx = sim.context();
    for (size_t i = 0; i < st.shelf_cargo.size(); ++i) {
      const int type = s.shelves[i].shelf_type;
      const Rgba c = shade(col::goods, 0.9 + 0.1 * (type % 3));
      const double yaw = engine::deg_to_rad(s.shelves[i].yaw);
      for (const auto& sb : st.shelf_cargo[i]) {
        if (sb.body.valid()) {  // a disturbed shelf's: where Bullet has it
          if (!sim.world().exists(sb.body)) continue;
          const engine::BodyState bs = sim.world().state(sb.body);
          b.box(Placement{bs.pos, bs.rot, {1, 1, 1}}, ctx.cargo_size[type], c, false);
        } else {  // in its slot
          const Vec3 p = engine::cargo_slot_position(ctx, static_cast<int>(i), sb.slot);
          b.box(Placement::yawed(p, yaw), ctx.cargo_size[type], c, false);
        }
      }
    }
    goods.upload(b, GL_STATIC_DRAW);
    if (opt.keep_geometry) kept_goods.culled = b.vertices();
    goods_key = key;
    goods_built = true;
  }

  // --- what moves -----------------------------------------------------------------------

  void body(TriangleBatch& b, const std::optional<engine::MeshRef>& mesh, const char* what, Vec2 pos, double yaw,
            Vec3 size, Rgba c) {
    if (const LocalMesh* m = meshes.get(mesh, what)) {
      const Vec3 k{size.x / m->extent.x, size.y / m->extent.y, size.z / m->extent.z};
      b.mesh(*m, Placement::yawed({pos.x, pos.y, 0}, yaw, k), c);
    } else {
      b.box(Placement::yawed({pos.x, pos.y, 0.5 * size.z}, yaw), size, c);
    }
  }

  void build_lit(const engine::Simulation& sim) {
    const engine::SimState& st = sim.state();
    const engine::SimContext& ctx = sim.context();
    TriangleBatch& b = scratch_open;  // few triangles: drawn without culling, meshes may be open
    b.clear();
    for (const auto& a : st.agvs) {
      const Rgba c = a.failed ? col::agv_failed : (a.moving && a.speed > 0.05 ? col::agv_moving : col::agv_waiting);
      body(b, s.fleet.mesh, "fleet", a.pos, a.yaw, s.fleet.size, c);
      if (a.carrying > 0) {
        const Vec3 load{0.6 * s.fleet.size.x, 0.6 * s.fleet.size.y, 0.12 + 0.05 * std::min(a.carrying, 6)};
        b.box(Placement::yawed({a.pos.x, a.pos.y, s.fleet.size.z + 0.5 * load.z}, a.yaw), load, col::goods);
      }
    }
    for (const auto& r : st.responders) {
      body(b, s.responders.mesh, "responders", r.pos, r.yaw, s.responders.size, col::responder);
      for (size_t k = 0; k < r.carried_types.size(); ++k) {
        const Vec3 sz = ctx.cargo_size[r.carried_types[k]];
        const double z = s.responders.size.z + (k + 0.5) * sz.z;
        b.box(Placement::yawed({r.pos.x, r.pos.y, z}, r.yaw), sz, col::cargo_fallen);
      }
    }
    for (const auto& fc : st.floor_cargo) {
      if (!sim.world().exists(fc.body)) continue;
      const engine::BodyState bs = sim.world().state(fc.body);
      b.box(Placement{bs.pos, bs.rot, {1, 1, 1}}, ctx.cargo_size[fc.type], col::cargo_fallen);
    }
    // Open incidents: a marker above the place and a ring on the floor.
    const double marker_z = shelf_top + 0.9;
    for (const auto& inc : st.incidents) {
      if (!engine::active(inc)) continue;
      const Vec2 p = engine::incident_position(ctx, st, inc);
      const Rgba c = col::incident(inc.type);
      const double r = 0.45, h = 0.6;
      const Vec3 top{p.x, p.y, marker_z + h}, bottom{p.x, p.y, marker_z - h};
      for (int k = 0; k < 4; ++k) {
        const double a0 = k * M_PI / 2, a1 = (k + 1) * M_PI / 2;
        const Vec3 u{p.x + r * std::cos(a0), p.y + r * std::sin(a0), marker_z}, v{p.x + r * std::cos(a1), p.y + r * std::sin(a1), marker_z};
        b.triangle(u, v, top, c);
        b.triangle(v, u, bottom, c);
      }
      for (int k = 0; k < 16; ++k) {
        const double a0 = k * M_PI / 8, a1 = (k + 1) * M_PI / 8, R = 1.1;
        b.floor_line({p.x + R * std::cos(a0), p.y + R * std::sin(a0)}, {p.x + R * std::cos(a1), p.y + R * std::sin(a1)}, 0.14,
                     kGraphZ, c);
      }
    }
    if (opt.graph_overlay) {
      for (size_t e = 0; e < L.gp.edges.size(); ++e) {
        const auto& path = L.gp.edges[e].path;
        const Rgba c = st.edge_blocked.size() > e && st.edge_blocked[e] ? col::blocked : col::graph_edge;
        for (size_t k = 1; k < path.size(); ++k) b.floor_line(path[k - 1], path[k], 0.12, kGraphZ, c);
      }
      for (size_t n = 0; n < L.gp.nodes.size(); ++n) {
        const Vec2 p = L.gp.nodes[n].pos;
        const Rgba c = st.node_blocked.size() > n && st.node_blocked[n] ? col::blocked : col::graph_node;
        b.floor_rect({p.x - 0.18, p.y - 0.18}, {p.x + 0.18, p.y + 0.18}, kGraphZ + 0.002, c);
      }
    }
    lit.upload(b, GL_STREAM_DRAW);
    if (opt.keep_geometry) {
      kept.culled = kept_statics.culled;  // culled
      kept.culled.insert(kept.culled.end(), kept_goods.culled.begin(), kept_goods.culled.end());
      kept.open = kept_statics.open;  // not culled
      kept.open.insert(kept.open.end(), b.vertices().begin(), b.vertices().end());
    }
  }

  // Burning cells glow on the floor; burnt cells turn to char.
  void build_emissive(const engine::Simulation& sim) {
    const engine::SimState& st = sim.state();
    const engine::FireField& f = st.fire;
    const engine::Grid& g = L.raster.grid;
    TriangleBatch& b = scratch;
    b.clear();
    b.set_shading(Shading::emissive);
    for (uint32_t cell : f.fuel_cells) {
      if (f.cluster[cell] >= 0 || f.fuel_initial[cell] <= 0 || f.fuel[cell] > 0.85f * f.fuel_initial[cell]) continue;
      const Vec2 c = g.centre(static_cast<size_t>(cell));
      const double z = f.shelf[cell] >= 0 ? s.type_of(s.shelves[f.shelf[cell]]).size.z + 0.02 : kFireZ;
      b.floor_rect({c.x - 0.5 * g.cell, c.y - 0.5 * g.cell}, {c.x + 0.5 * g.cell, c.y + 0.5 * g.cell}, z, col::burnt);
    }
    for (uint32_t cell : f.burning) {
      const Vec2 c = g.centre(static_cast<size_t>(cell));
      const Rgba h = col::heat(std::max<double>(f.temperature[cell], 600));
      b.floor_rect({c.x - 0.5 * g.cell, c.y - 0.5 * g.cell}, {c.x + 0.5 * g.cell, c.y + 0.5 * g.cell}, kFireZ, h);
    }
    emissive.upload(b, GL_STREAM_DRAW);
    b.set_shading(Shading::lit);
    if (opt.keep_geometry) kept.open.insert(kept.open.end(), b.vertices().begin(), b.vertices().end());
  }

  // Flames over burning cells, a glow around each fire, responders' spray.
  void build_additive(const engine::Simulation& sim) {
    const engine::SimState& st = sim.state();
    const engine::FireField& f = st.fire;
    const engine::Grid& g = L.raster.grid;
    TriangleBatch& b = scratch;
    b.clear();
    b.set_shading(Shading::emissive);
    for (const auto& cl : f.clusters) {
      if (!cl.alive || cl.hrr <= 0) continue;
      // Flame radiation lights the floor: radius grows with sqrt(Q).
      const double R = std::clamp(0.12 * std::sqrt(cl.hrr), 0.8, 12.0);
      // The centre carries the colour, the rim fades out.
      const Rgba c = with_alpha(col::heat(700), 0.35), rim = with_alpha(c, 0);
      const Vec3 o{cl.centre.x, cl.centre.y, kFireZ + 0.004};
      for (int k = 0; k < 24; ++k) {
        const double a0 = k * M_PI / 12, a1 = (k + 1) * M_PI / 12;
        b.triangle(o, {o.x + R * std::cos(a0), o.y + R * std::sin(a0), o.z}, {o.x + R * std::cos(a1), o.y + R * std::sin(a1), o.z},
                   c, rim, rim);
      }
    }
    for (uint32_t cell : f.burning) {
      // Columns on every other cell, faint: additive overlap of neighbours
      // would burn the picture out to white.
      if ((cell % g.nx + cell / g.nx) % 2) continue;
      const Vec2 c = g.centre(static_cast<size_t>(cell));
      const int cl = f.cluster[cell];
      const double q = cl >= 0 && cl < static_cast<int>(f.clusters.size()) ? f.clusters[cl].hrr : 0;
      const double base = f.shelf[cell] >= 0 ? s.type_of(s.shelves[f.shelf[cell]]).size.z : 0.3;
      const double flicker = 0.8 + 0.2 * std::sin(7.0 * st.time + 1.7 * (cell % 97));
      const double h = base + std::clamp(0.4 + 0.0008 * q, 0.4, 2.5) * flicker;
      const Rgba c0 = with_alpha(col::heat(900), 0.3), c1 = with_alpha(col::heat(500), 0.08);
      b.box(Placement::yawed({c.x, c.y, 0.5 * h}, 0), {1.4 * g.cell, 1.4 * g.cell, h}, c0, c1);
    }
    const engine::SimContext& ctx = sim.context();
    for (const auto& r : st.responders) {
      if (!r.spraying || !r.working_on.valid() || r.working_on.index() >= st.incidents.size()) continue;
      const Vec2 to = engine::incident_position(ctx, st, st.incidents[r.working_on]);
      const Vec2 d = to - r.pos;
      const double len = engine::norm(d);
      if (len < 0.1) continue;
      const Vec2 side{-d.y / len * 0.6, d.x / len * 0.6};
      const double z0 = s.responders.size.z, z1 = 0.6;
      const Rgba spray{170, 210, 255, 110};
      b.triangle({r.pos.x, r.pos.y, z0}, {to.x - side.x, to.y - side.y, z1}, {to.x + side.x, to.y + side.y, z1}, spray);
    }
    additive.upload(b, GL_STREAM_DRAW);
    b.set_shading(Shading::lit);
    if (opt.keep_geometry) kept.blended = b.vertices();
  }

  // --- the frame -------------------------------------------------------------------------

  void hud(const engine::Simulation& sim, int width, int height) {
    if (!opt.hud) return;
    const int px = std::max(10, height / 36);
    if (!font || font_px != px) {
      font.reset();
      font_px = px;
      try {
        font = std::make_unique<HudFont>(find_hud_font(), px);
      } catch (const RenderError& e) {
        if (std::find(warnings.begin(), warnings.end(), std::string(e.what()) + "; no HUD") == warnings.end())
          warnings.push_back(std::string(e.what()) + "; no HUD");
        opt.hud = false;
        return;
      }
    }
    const engine::SimState& st = sim.state();
    const engine::EpisodeMetrics m = engine::compute_metrics(sim.context(), st);
    int open = 0;
    for (const auto& inc : st.incidents) open += inc.state == engine::IncidentState::open;
    char l1[128], l2[160], l3[160];
    std::snprintf(l1, sizeof l1, "t %.1f s / %.0f s", st.time, s.episode.duration);
    std::snprintf(l2, sizeof l2, "incidents: %d open, %d handled, %d failed", open, st.counters.incidents_resolved,
                  st.counters.incidents_failed);
    std::snprintf(l3, sizeof l3, "rate_s %.2f   rate_f %.2f   rate_sf %.2f", m.rate_s, m.rate_f, m.rate_sf);
    const std::vector<std::string> lines = {opt.title, l1, l2, l3};

    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, width, height, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    double w = 0;
    for (const auto& l : lines) w = std::max(w, font->width(l));
    const double pad = 0.6 * px, lh = font->line_height();
    glColor4ub(10, 12, 16, 170);
    glBegin(GL_QUADS);
    glVertex2d(pad * 0.5, pad * 0.5), glVertex2d(pad * 1.5 + w + pad, pad * 0.5);
    glVertex2d(pad * 1.5 + w + pad, pad * 1.5 + lh * lines.size()), glVertex2d(pad * 0.5, pad * 1.5 + lh * lines.size());
    glEnd();
    for (size_t i = 0; i < lines.size(); ++i)
      font->draw(pad * 1.5, pad + lh * (i + 0.8), lines[i], i == 0 ? Rgba{255, 214, 90, 255} : Rgba{235, 238, 242, 255});
  }

  void frame(const engine::Simulation& sim, const Camera& cam, int width, int height) {
    if (!statics_built) {
      build_statics(sim.context());
      statics_built = true;
    }
    update_goods(sim);
    glViewport(0, 0, width, height);
    glClearColor(col::sky.r / 255.f, col::sky.g / 255.f, col::sky.b / 255.f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(cam.projection().m.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(cam.view().m.data());
    glDisable(GL_LIGHTING);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    triangles = statics.draw() + goods.draw();
    glDisable(GL_CULL_FACE);
    triangles += statics_open.draw();
    build_lit(sim);
    triangles += lit.draw();
    build_emissive(sim);
    triangles += emissive.draw();
    build_additive(sim);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE);
    glDepthMask(GL_FALSE);
    triangles += additive.draw();
    glDepthMask(GL_TRUE);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    hud(sim, width, height);
  }
};

SceneRenderer::SceneRenderer(engine::ModelPtr model, const SceneOptions& opt)
    : impl_(std::make_unique<Impl>(std::move(model), opt)) {}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::draw(const engine::Simulation& sim, const Camera& cam, int width, int height) {
  impl_->frame(sim, cam, width, height);
  for (const auto& w : impl_->meshes.warnings())
    if (std::find(impl_->warnings.begin(), impl_->warnings.end(), w) == impl_->warnings.end()) impl_->warnings.push_back(w);
}

const std::vector<std::string>& SceneRenderer::warnings() const { return impl_->warnings; }
size_t SceneRenderer::triangles_drawn() const { return impl_->triangles; }
const FrameGeometry& SceneRenderer::last_frame_geometry() const { return impl_->kept; }

}  // namespace wire::render
