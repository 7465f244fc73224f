#include "engine/scenario/footprint.hpp"

namespace wire::engine {

Vec3 place_mesh_point(const TriMesh& mesh, Vec3 local, Vec2 pos, double yaw_deg) {
  const Vec2 centre{0.5 * (mesh.min.x + mesh.max.x), 0.5 * (mesh.min.y + mesh.max.y)};
  const Vec2 p = pos + rotate(Vec2{local.x, local.y} - centre, deg_to_rad(yaw_deg));
  return {p.x, p.y, local.z - mesh.min.z};
}

namespace {

Solid make_solid(SolidKind kind, int index, Vec2 pos, Vec3 size, double yaw_deg, const std::optional<MeshRef>& mesh) {
  Solid solid;
  solid.kind = kind;
  solid.index = index;
  solid.height = size.z;
  if (!mesh) {
    solid.hull = oriented_rect(pos, {size.x, size.y}, deg_to_rad(yaw_deg));
    return solid;
  }
  const TriMesh& m = *mesh->mesh;
  std::vector<Vec2> placed;
  placed.reserve(m.vertices.size());
  for (const Vec3& v : m.vertices) {
    const Vec3 w = place_mesh_point(m, v, pos, yaw_deg);
    placed.push_back({w.x, w.y});
  }
  solid.triangles.reserve(m.triangles.size());
  for (const auto& t : m.triangles) solid.triangles.push_back({placed[t[0]], placed[t[1]], placed[t[2]]});
  solid.hull = convex_hull(std::move(placed));
  return solid;
}

}  // namespace

std::vector<Solid> build_solids(const Scenario& s) {
  std::vector<Solid> solids;
  solids.reserve(s.shelves.size() + s.obstacles.size());
  for (size_t i = 0; i < s.shelves.size(); ++i) {
    const Shelf& sh = s.shelves[i];
    const ShelfType& t = s.type_of(sh);
    solids.push_back(make_solid(SolidKind::shelf, static_cast<int>(i), sh.pos, t.size, sh.yaw, t.mesh));
  }
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    solids.push_back(make_solid(SolidKind::obstacle, static_cast<int>(i), o.pos, o.size, o.yaw, o.mesh));
  }
  return solids;
}

ConvexPolygon station_footprint(const Station& st, const FleetDef& fleet) {
  const double w = 2 * fleet.half_width();
  return oriented_rect(st.pos, st.size.value_or(Vec2{w, w}), 0);
}

std::string describe_solid(const Scenario& s, const Solid& solid) {
  return solid.kind == SolidKind::shelf ? "shelf '" + s.shelves[solid.index].id + "'"
                                        : "obstacle '" + s.obstacles[solid.index].id + "'";
}

const std::string& solid_key(const Scenario& s, const Solid& solid) {
  return solid.kind == SolidKind::shelf ? s.shelves[solid.index].key : s.obstacles[solid.index].key;
}

const SourceLoc& solid_loc(const Scenario& s, const Solid& solid) {
  return solid.kind == SolidKind::shelf ? s.shelves[solid.index].loc : s.obstacles[solid.index].loc;
}

}  // namespace wire::engine
