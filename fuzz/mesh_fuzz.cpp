// Any bytes as a mesh in one of the accepted formats (the first byte picks
// which): the import succeeds or throws MeshError, or std::bad_alloc when a
// hostile count asks for more memory than allowed. wire's load_mesh runs the
// import in a memory-capped child, where that becomes a MeshError; here the
// same cap is set on this process. Built without ASan (tools/fuzz), whose
// operator new aborts on a huge request instead of throwing.
#include <cstddef>
#include <cstdint>
#include <new>

#include <sys/resource.h>

#include "engine/mesh.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  rlimit mem{3ull << 30, 3ull << 30};
  ::setrlimit(RLIMIT_AS, &mem);
  return 0;
}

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
