// Incident logs: per decision step of simulated episodes, what the paper's
// constraint extraction (Alg. 2) learns from: the G' snapshot, the stacked
// local observations F_X, the ground-truth constraint matrix M_c and threshold
// h_c, and the constraint text as tokens. Format: docs/incident-log-format.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/output_file.hpp"
#include "engine/env/env.hpp"

namespace wire::engine {

// Version 2 (written): h_c per step is the episode's remaining allowance
// (Env::constraint_allowance) and the manifest holds G''s edges. Version 1
// (read too): h_c was the constant threshold, and there are no edges.
inline constexpr uint32_t kLogVersion = 2;

// The token vocabulary: fixed words, then integers "0".."255", then
// distances "0.0".."9.9".
const std::vector<std::string>& log_vocabulary();
uint16_t token_id(const std::string& word);  // throws std::out_of_range

// The constraint text of every agent now (tokens, each agent's ending in <eos>).
// Said from the same entities as M_c (Env::constraint_entities).
std::vector<uint16_t> constraint_tokens(const Env& env);
std::vector<uint16_t> constraint_tokens(const Env& env, EnvWorkspace& ws);
std::string tokens_to_text(const std::vector<uint16_t>& tokens);

// What the manifest says about every episode file.
struct LogManifest {
  uint32_t version = kLogVersion;
  std::string scenario, policy;
  uint64_t seed = 0;
  int agents = 0, grid = 0, channels = kGridChannels, nodes = 0, node_features = kNodeFeatures;
  double cell = 1.0, threshold = 0;
  std::vector<std::pair<int, int>> edges;  // G' (version 2; empty in version 1)
  std::vector<std::string> files;
};

struct LogStep {
  uint32_t index = 0;
  double time = 0;
  std::vector<float> fx;        // agents x channels x grid x grid
  std::vector<float> nodes;     // nodes x node_features
  std::vector<uint8_t> mc;      // agents x grid x grid
  float hc = 0;                 // h_c
  std::vector<uint16_t> tokens;
};

// Writes one episode file (to a temporary name; renamed by close()).
class EpisodeLogWriter {
 public:
  EpisodeLogWriter(const std::string& path, const LogManifest& m);
  ~EpisodeLogWriter();
  void add(const Env& env, uint32_t index);
  void close();

 private:
  void put(const void* p, size_t n);
  AtomicFile file_;
  LogManifest m_;
  std::string buf_;
  std::vector<float> fx_, nodes_;
  std::vector<uint8_t> mc_;
  EnvWorkspace ws_;
  uint32_t steps_ = 0, crc_of_crcs_ = 0;
};

// Throws InputError (at the key) when a scenario's logs could not say what
// they see in version 1's vocabulary: more than 256 AGVs, or a
// safe_distance past 9.9 m. generate_logs checks it before writing anything.
void check_log_vocabulary(const Scenario& s);

// Generates logs: `episodes` episodes of the scenario with a policy ("random":
// uniformly among allowed actions; "greedy" or "assign", the heuristics) into
// dir (manifest.json and one file per episode). Returns the manifest written.
LogManifest generate_logs(const ModelPtr& model, const std::string& policy, int episodes, uint64_t seed,
                          const std::string& dir, const std::function<void(int)>& progress = nullptr);

// Reads and checks a log folder: manifest, then every episode file (magic,
// version, shapes, every record's CRC, the footer). Throws InputError naming
// the file and byte offset of the first problem.
struct LogSummary {
  LogManifest manifest;
  int episodes = 0;
  long steps = 0;
  long tokens = 0;
  long constraint_cells = 0;
};
LogSummary check_logs(const std::string& dir);

// One episode file's steps (validated as check_logs does).
std::vector<LogStep> read_episode_log(const std::string& path, const LogManifest& m);
LogManifest read_manifest(const std::string& dir);
// The same from bytes in memory; `path` names them in errors (fuzzing, tests).
std::vector<LogStep> parse_episode_log(const std::string& data, const std::string& path, const LogManifest& m);
LogManifest parse_manifest(const std::string& text, const std::string& path);

}  // namespace wire::engine
