// Any bytes as a checkpoint file: the container (magic, sections, checksum),
// its metadata, and a replay section of a small fixed shape. Reading succeeds
// or throws CheckpointError / std::runtime_error; anything else (a crash, a
// sanitizer report) is a bug. The networks' reader (LibTorch tensors) is not
// built here: it checks every size against the run's before copying.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "learning/checkpoint.hpp"
#include "learning/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wire::learning;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const Checkpoint c = parse_checkpoint(bytes, "last");
    (void)parse_meta(c.meta, "last");
    auto it = c.sections.find("replay");
    if (it != c.sections.end()) {
      // The shape fuzz/corpus/checkpoint/*.seed are written with: mpe:spread, 2 envs, 64 rows.
      MultiEnvShapes s;
      s.envs = 2, s.agents = 3, s.actions = 5, s.vector_size = 18, s.state_size = 54, s.cost_kinds = 1;
      Replay r(s, 64);
      std::istringstream in(it->second);
      r.load(in);
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
