#include "render/mesh_cache.hpp"

namespace wire::render {

const LocalMesh* MeshCache::get(const std::optional<engine::MeshRef>& ref, const std::string& what) {
  if (!ref) return nullptr;
  auto it = meshes_.find(ref->resolved);
  if (it != meshes_.end()) return it->second.get();
  auto local = std::make_unique<LocalMesh>();
  std::string why;
  try {
    // The scenario loader has read it already; a reference made elsewhere
    // (or a file changed since) is read here, in the isolated importer.
    engine::TriMesh loaded;
    const engine::TriMesh* m = ref->mesh.get();
    if (!m) m = &(loaded = engine::load_mesh(ref->resolved));
    if (!make_local_mesh(*m, *local)) why = "has no drawable triangles";
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (!why.empty()) {
    warnings_.push_back(what + ": mesh '" + (ref->given.empty() ? ref->resolved : ref->given) + "' " + why +
                        "; drawn as a box");
    local.reset();
  }
  return meshes_.emplace(ref->resolved, std::move(local)).first->second.get();
}

}  // namespace wire::render
