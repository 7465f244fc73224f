#include <string>

#include "engine/scenario/mesh.hpp"
#include "learning/torch_info.hpp"
#include "tools/commands.hpp"

namespace wire::tools {

std::string version_text() {
  const learning::TorchInfo t = learning::torch_info();
  std::string out = std::string("wire ") + WIRE_VERSION + "\n";
  out += "  assimp " + engine::assimp_version() + ", LibTorch " + t.torch_version + "\n";
  out += "  BLAS: " + t.blas + "\n";
  if (!t.blas_library.empty()) out += "  BLAS library: " + t.blas_library + "\n";
  out += "  LibTorch threads: " + std::to_string(t.threads);
  return out;
}

}  // namespace wire::tools
