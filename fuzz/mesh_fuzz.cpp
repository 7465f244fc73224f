// Any bytes as a mesh in one of the accepted formats (the first byte picks
// which): the import succeeds or throws MeshError, or std::bad_alloc when a
// hostile count asks for more memory than the sanitizer allows (wire's
// load_mesh runs the import in a memory-limited child, where that becomes a
// MeshError too).
#include <cstddef>
#include <cstdint>
#include <new>

#include "engine/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  static const char* kFormats[] = {"obj", "stl", "dae", "gltf", "glb"};
  try {
    (void)wire::engine::load_mesh_from_memory(data + 1, size - 1, kFormats[data[0] % 5]);
  } catch (const wire::engine::MeshError&) {
  } catch (const std::bad_alloc&) {
  }
  return 0;
}
