#include "learning/checkpoint.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/base/output_file.hpp"

namespace wire::learning {
namespace {

nlohmann::json shapes_json(const MultiEnvShapes& s) {
  return {{"envs", s.envs},           {"agents", s.agents},           {"actions", s.actions},
          {"channels", s.channels},   {"grid", s.grid},               {"vector_size", s.vector_size},
          {"state_size", s.state_size}, {"cost_kinds", s.cost_kinds}, {"episode_steps", s.episode_steps}};
}

constexpr char kMagic[] = "WIRE-CHECKPOINT 1\n";
constexpr size_t kMagicLen = sizeof kMagic - 1;

void put_u64(std::string& out, uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }

struct Reader {
  const std::string& buf;
  const std::string& path;
  size_t at = 0;
  uint64_t u64() {
    need(8, "a length");
    uint64_t v;
    std::memcpy(&v, buf.data() + at, 8);
    at += 8;
    return v;
  }
  std::string bytes(uint64_t n, const char* what) {
    need(n, what);
    std::string s = buf.substr(at, n);
    at += n;
    return s;
  }
  void need(uint64_t n, const char* what) {
    if (n > buf.size() - at)
      throw CheckpointError(path + ": truncated (" + std::to_string(buf.size()) + " bytes; " + what + " runs past the end)");
  }
};

std::string shape_text(const MultiEnvShapes& s) {
  std::ostringstream o;
  o << s.agents << " agents x " << s.actions << " actions, vector " << s.vector_size << ", grid " << s.channels
    << "x" << s.grid << "x" << s.grid << ", state " << s.state_size << ", " << s.cost_kinds << " cost kinds";
  return o.str();
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t n, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

const std::string& Checkpoint::section(const std::string& name, const std::string& path) const {
  auto it = sections.find(name);
  if (it == sections.end()) throw CheckpointError(path + ": has no '" + name + "' section");
  return it->second;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  std::string body;
  put_u64(body, c.meta.size());
  put_u64(body, c.sections.size());
  for (const auto& [name, bytes] : c.sections) {
    put_u64(body, name.size());
    body += name;
    put_u64(body, bytes.size());
    body += bytes;
  }
  body += c.meta;
  const uint64_t sum = fnv1a64(body.data(), body.size());
  engine::AtomicFile f(path);
  f.write(kMagic, kMagicLen);
  f.write(body.data(), body.size());
  f.write(&sum, 8);
  f.commit();
}

Checkpoint read_checkpoint(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw CheckpointError(path + ": is a directory, not a checkpoint");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": no such checkpoint (cannot open it)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_checkpoint(ss.str(), path);
}

Checkpoint parse_checkpoint(const std::string& buf, const std::string& path) {
  if (buf.size() < kMagicLen || buf.compare(0, kMagicLen, kMagic) != 0)
    throw CheckpointError(path + ": not a wire checkpoint (bad magic)");
  if (buf.size() < kMagicLen + 8 + 8 + 8) throw CheckpointError(path + ": truncated (" + std::to_string(buf.size()) + " bytes)");
  uint64_t stored;
  std::memcpy(&stored, buf.data() + buf.size() - 8, 8);
  const std::string body = buf.substr(kMagicLen, buf.size() - kMagicLen - 8);
  Reader r{body, path};
  // Structure first (a cut file names what is missing), then the checksum.
  Checkpoint c;
  const uint64_t meta_len = r.u64(), n = r.u64();
  if (n > 64) throw CheckpointError(path + ": corrupted (" + std::to_string(n) + " sections)");
  for (uint64_t k = 0; k < n; ++k) {
    const std::string name = r.bytes(r.u64(), "a section name");
    c.sections[name] = r.bytes(r.u64(), "a section");
  }
  c.meta = r.bytes(meta_len, "the metadata");
  if (r.at != body.size()) throw CheckpointError(path + ": corrupted (trailing bytes)");
  if (fnv1a64(body.data(), body.size()) != stored) throw CheckpointError(path + ": corrupted (checksum mismatch)");
  return c;
}

std::string meta_json(const CheckpointMeta& m) {
  return nlohmann::json{{"kind", m.kind},
                        {"env", m.env_id},
                        {"env_digest", m.env_digest},
                        {"algo", m.algo},
                        {"wire_version", m.version},
                        {"config", m.config},
                        {"seed", m.seed},
                        {"episodes_done", m.episodes_done},
                        {"shapes", shapes_json(m.shapes)}}
      .dump(2);
}

CheckpointMeta parse_meta(const std::string& json, const std::string& path) {
  try {
    const auto j = nlohmann::json::parse(json);
    CheckpointMeta m;
    m.kind = j.at("kind"), m.env_id = j.at("env"), m.env_digest = j.at("env_digest"), m.algo = j.at("algo");
    m.version = j.at("wire_version"), m.config = j.at("config"), m.seed = j.at("seed");
    m.episodes_done = j.at("episodes_done");
    const auto& s = j.at("shapes");
    m.shapes.envs = s.at("envs"), m.shapes.agents = s.at("agents"), m.shapes.actions = s.at("actions");
    m.shapes.channels = s.at("channels"), m.shapes.grid = s.at("grid");
    m.shapes.vector_size = s.at("vector_size"), m.shapes.state_size = s.at("state_size");
    m.shapes.cost_kinds = s.at("cost_kinds"), m.shapes.episode_steps = s.at("episode_steps");
    m.shapes.grid_size = size_t(m.shapes.channels) * m.shapes.grid * m.shapes.grid;
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(path + ": unreadable metadata (" + e.what() + ")");
  }
}

void check_meta(const CheckpointMeta& got, const CheckpointMeta& want, const std::string& path) {
  if (got.env_id != want.env_id || got.env_digest != want.env_digest)
    throw CheckpointError(path + ": checkpoint of '" + got.env_id + "' (digest " + got.env_digest +
                          "), this run is '" + want.env_id + "' (digest " + want.env_digest + ")");
  if (got.seed != want.seed)
    throw CheckpointError(path + ": checkpoint of seed " + std::to_string(got.seed) + ", this run's is " +
                          std::to_string(want.seed));
  if (got.config != want.config)
    throw CheckpointError(path + ": checkpoint trained with another config (its config.yaml; pass it with --config)");
  if (got.algo != want.algo) throw CheckpointError(path + ": checkpoint of " + got.algo + ", this run is " + want.algo);
  const auto& a = got.shapes;
  const auto& b = want.shapes;
  if (a.envs != b.envs)
    throw CheckpointError(path + ": checkpoint of a run with " + std::to_string(a.envs) + " environments, this one has " +
                          std::to_string(b.envs) + " (--envs must match to resume)");
  if (a.agents != b.agents || a.actions != b.actions || a.channels != b.channels || a.grid != b.grid ||
      a.vector_size != b.vector_size || a.state_size != b.state_size || a.cost_kinds != b.cost_kinds)
    throw CheckpointError(path + ": checkpoint of shape " + shape_text(a) + ", this env is " + shape_text(b));
}

}  // namespace wire::learning
