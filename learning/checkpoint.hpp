// Checkpoint files: named sections of bytes behind a JSON metadata block,
// with an FNV-1a-64 checksum over both, written atomically (temporary file,
// fsync, rename). Reading checks the magic, sizes and checksum before any
// byte is trusted; every failure is one CheckpointError line.
//
//   "WIRE-CHECKPOINT 1\n" u64 meta_len u64 n_sections
//   { u64 name_len, name, u64 len, bytes } x n   meta   u64 checksum
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "learning/multi_env.hpp"

namespace wire::learning {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  std::string meta;                              // JSON text
  std::map<std::string, std::string> sections;  // e.g. "agent", "replay", "trainer"
  const std::string& section(const std::string& name, const std::string& path) const;  // throws
};

uint64_t fnv1a64(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull);

// The checkpoint in `bytes` (read from `name`); throws CheckpointError.
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& name);

// What a checkpoint holds beside its bytes: checked against the run that loads it.
struct CheckpointMeta {
  std::string kind, env_id, env_digest, algo, version, config;
  uint64_t seed = 0;
  int episodes_done = 0;
  MultiEnvShapes shapes;
};
std::string meta_json(const CheckpointMeta& m);
CheckpointMeta parse_meta(const std::string& json, const std::string& path);  // throws CheckpointError
// Throws CheckpointError "path: checkpoint of ..., this run is ..." on a mismatch.
void check_meta(const CheckpointMeta& got, const CheckpointMeta& want, const std::string& path);

// Throws engine::OutputError when the file cannot be written.
void write_checkpoint(const std::string& path, const Checkpoint& c);
// Throws CheckpointError "path: ..." for a missing, short, corrupted or foreign file.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace wire::learning
