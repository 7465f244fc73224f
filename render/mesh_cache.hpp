// The scenario's meshes in placement frame, prepared once per mesh file. A
// mesh that cannot be drawn (missing, unreadable, empty) becomes a box of the
// body's size with a warning, never a failure of the render.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/scenario/scenario.hpp"
#include "render/triangle_batch.hpp"

namespace wire::render {

class MeshCache {
 public:
  // The mesh to draw for `ref`, or nullptr for a box. `what` names the user
  // of the mesh in the warning ("shelf type 0", "fleet").
  const LocalMesh* get(const std::optional<engine::MeshRef>& ref, const std::string& what);
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::map<std::string, std::unique_ptr<LocalMesh>> meshes_;  // by resolved path; null = unusable
  std::vector<std::string> warnings_;
};

}  // namespace wire::render
