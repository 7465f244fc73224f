// Where things stand on the floor: the footprints of shelves, obstacles and
// stations in floor coordinates, from boxes or from placed meshes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/scenario/scenario.hpp"

namespace wire::engine {

enum class SolidKind { shelf, obstacle };

// A static body on the floor.
struct Solid {
  SolidKind kind = SolidKind::shelf;
  int index = 0;                                 // into Scenario::shelves or ::obstacles
  ConvexPolygon hull;                            // footprint (convex hull for meshes)
  std::vector<std::array<Vec2, 3>> triangles;    // a mesh's projected triangles; empty for a box
  double height = 0;
};

// Placement of a mesh: the centre of its bounding-box footprint at `pos`, its
// lowest point on the floor, turned by `yaw_deg` about the vertical.
Vec3 place_mesh_point(const TriMesh& mesh, Vec3 local, Vec2 pos, double yaw_deg);

// Every shelf, then every obstacle.
std::vector<Solid> build_solids(const Scenario& s);

// A station's footprint: its `size`, else a square as wide as an AGV.
ConvexPolygon station_footprint(const Station& st, const FleetDef& fleet);

// "shelf 'A-0-3'", "obstacle 'pillar-1'".
std::string describe_solid(const Scenario& s, const Solid& solid);
const std::string& solid_key(const Scenario& s, const Solid& solid);
const SourceLoc& solid_loc(const Scenario& s, const Solid& solid);

}  // namespace wire::engine
