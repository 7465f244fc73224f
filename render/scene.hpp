// Draws one moment of an episode with OpenGL: floor and aisle markings,
// shelves and their goods, obstacles, AGVs by state, responders with what
// they carry, fallen cargo at its Bullet poses, the fire field, incident
// markers, an optional G' overlay and a HUD. Reads the simulation only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/simulation.hpp"
#include "render/camera.hpp"
#include "render/triangle_batch.hpp"

namespace wire::render {

struct SceneOptions {
  bool graph_overlay = false;
  bool hud = true;
  std::string title;  // the HUD's first line
  bool keep_geometry = false;  // keep a CPU copy of each frame's triangles (benchmarks)
};

// One frame's triangles by how they are drawn (with keep_geometry): back
// faces culled, not culled, blended additively.
struct FrameGeometry {
  std::vector<Vertex> culled, open, blended;
};

// Colours, so tests can look for them.
namespace scene_colours {
inline constexpr Rgba sky{34, 38, 46};
inline constexpr Rgba floor{150, 152, 150};
inline constexpr Rgba aisle{186, 187, 182};
inline constexpr Rgba lane{222, 186, 40};
inline constexpr Rgba shelf{56, 100, 168};  // blue racking: never read as fire
inline constexpr Rgba goods{196, 160, 104};
inline constexpr Rgba obstacle{92, 94, 102};
inline constexpr Rgba agv_moving{0, 190, 210};
inline constexpr Rgba agv_waiting{132, 150, 178};
inline constexpr Rgba agv_failed{226, 36, 36};
inline constexpr Rgba responder{40, 215, 110};  // emergency green: never read as fire
inline constexpr Rgba cargo_fallen{216, 150, 84};
inline constexpr Rgba burnt{46, 40, 36};
inline constexpr Rgba graph_edge{40, 96, 220};
inline constexpr Rgba graph_node{20, 50, 140};
inline constexpr Rgba blocked{230, 30, 80};
Rgba station(engine::StationKind kind);
Rgba incident(engine::IncidentType type);
// The emissive colour of fire at a temperature (C).
Rgba heat(double temperature);
}  // namespace scene_colours

class SceneRenderer {
 public:
  // Needs a current GL context for its whole life; shares the model.
  explicit SceneRenderer(engine::ModelPtr model, const SceneOptions& opt = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws the simulation's state as `cam` sees it into the current
  // width x height framebuffer.
  void draw(const engine::Simulation& sim, const Camera& cam, int width, int height);

  // Meshes drawn as boxes, a missing HUD font: said once each.
  const std::vector<std::string>& warnings() const;
  size_t triangles_drawn() const;  // in the last frame
  const FrameGeometry& last_frame_geometry() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wire::render
