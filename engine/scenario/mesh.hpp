// Triangle meshes read with assimp (OBJ, STL, COLLADA, glTF/GLB only).
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/base/geometry.hpp"

namespace wire::engine {

// A mesh in its own frame: metres, z up (COLLADA units honoured; glTF's +y up
// turned to +z up), every node transform baked in.
struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  Vec3 min, max;                      // axis-aligned bounds of the vertices
  std::vector<std::string> warnings;  // e.g. a texture the file names but that is missing

  Vec3 extent() const { return {max.x - min.x, max.y - min.y, max.z - min.z}; }
};

// A mesh file that cannot be used; the message says why (the caller adds where).
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True for the extensions wire accepts (case-insensitive): obj stl dae gltf glb.
bool is_supported_mesh_extension(const std::string& path);

// The assimp version wire was built with ("5.2.5"), for `wire --version`.
std::string assimp_version();

// Reads a mesh. The importer runs in a child process, so a hostile file that
// crashes or hangs assimp becomes a MeshError here, never a crash of wire.
TriMesh load_mesh(const std::string& path);

// The same import in this process; for fuzzing and for callers that already
// isolate themselves.
TriMesh load_mesh_in_process(const std::string& path);

// Imports a mesh from memory; `extension` (e.g. "obj") picks the format.
TriMesh load_mesh_from_memory(const void* data, size_t size, const std::string& extension);

}  // namespace wire::engine
