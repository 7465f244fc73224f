// Any bytes as a mesh file in one of the accepted formats (the first byte
// picks which), in a folder with files its references may name. By default through wire's own load_mesh, which runs assimp in a
// memory-capped child process: whatever the file, the answer is a mesh or a
// MeshError, never a crash of wire. With WIRE_FUZZ_IN_PROCESS=1 assimp runs in
// this process instead (coverage-guided, for hunting inputs that crash
// assimp itself; such inputs go to tests/engine/data/hostile/).
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>

#include "engine/scenario/mesh.hpp"

namespace {
bool in_process() {
  static const bool v = std::getenv("WIRE_FUZZ_IN_PROCESS") != nullptr;
  return v;
}

void put(const std::string& path, const std::string& bytes) {
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
}

const std::string& folder() {
  static const std::string dir = [] {
    const std::string top = "/tmp/wire-mesh-fuzz-" + std::to_string(::getpid());
    ::mkdir(top.c_str(), 0700);
    const std::string d = top + "/assets";
    ::mkdir(d.c_str(), 0700);
    std::string buffer(60, '\0');
    for (size_t i = 0; i < buffer.size(); ++i) buffer[i] = static_cast<char>(i * 37);
    put(d + "/b.bin", buffer);
    put(d + "/m.mtl", "newmtl a\nKd 1 0 0\nmap_Kd t.png\n");
    put(top + "/outside.bin", buffer);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (in_process()) {
    rlimit mem{3ull << 30, 3ull << 30};
    ::setrlimit(RLIMIT_AS, &mem);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  static const char* kFormats[] = {"obj", "stl", "dae", "gltf", "glb"};
  const std::string ext = kFormats[data[0] % 5];
  try {
    if (in_process()) {
      (void)wire::engine::load_mesh_from_memory(data + 1, size - 1, ext);
    } else {
      // In a folder of its own, beside files a reference may name: a buffer
      // and a material library inside, a file one level up (refused).
      const std::string dir = folder();
      const std::string path = dir + "/mesh." + ext;
      if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
        (void)wire::engine::load_mesh(path);
      }
    }
  } catch (const wire::engine::MeshError&) {
  } catch (const std::bad_alloc&) {
  }
  return 0;
}
