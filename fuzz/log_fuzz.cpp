// Any bytes as an incident log: a manifest (text starting with '{') or an
// episode file of a small fixed shape. Reading either succeeds or throws
// InputError; anything else (a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/env/incident_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    if (!bytes.empty() && bytes[0] == '{') {
      (void)wire::engine::parse_manifest(bytes, "manifest.json");
    } else {
      // The shapes fuzz/corpus/log/episode-*.seed are written with; the
      // version their header says (1 or 2: both are read).
      wire::engine::LogManifest m;
      m.version = bytes.size() > 4 && bytes[4] == 2 ? 2 : 1;
      m.agents = 1;
      m.grid = 2;
      m.nodes = 2;
      (void)wire::engine::parse_episode_log(bytes, "episode.wlog", m);
    }
  } catch (const wire::engine::InputError&) {
  }
  return 0;
}
