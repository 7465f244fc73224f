#include "engine/env/incident_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/base/output_file.hpp"
#include "engine/policy/policy.hpp"
#include "engine/base/rng.hpp"

namespace wire::engine {
namespace {

constexpr char kFileMagic[4] = {'W', 'L', 'O', 'G'};
constexpr char kStepMagic[4] = {'S', 'T', 'E', 'P'};
constexpr char kEndMagic[4] = {'D', 'O', 'N', 'E'};
constexpr size_t kMaxLogBytes = size_t{4} << 30;

uint32_t crc32(const void* data, size_t n, uint32_t crc = 0) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

const char* kWords[] = {"<pad>", "<bos>", "<eos>", ";", "AGENT", "KEEP", "FROM", "AGV", "RESPONDER",
                        "AVOID", "FIRE", "BLOCKED", "HURRY", "NONE"};

std::string decimal(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f", std::clamp(v, 0.0, 9.9));
  return buf;
}

[[noreturn]] void bad(const std::string& file, const std::string& what) { throw InputError({file, 0, 0}, "", what); }

}  // namespace

void check_log_vocabulary(const Scenario& s) {
  // Version 1's text has the integers 0..255 and the decimals 0.0..9.9: an
  // AGV id or a distance past them would be written as another (ambiguous text).
  if (s.fleet.count > 256)
    throw InputError(s.fleet.loc.line ? s.fleet.loc : SourceLoc{s.file, 0, 0}, "fleet.count",
                     std::to_string(s.fleet.count) + " AGVs: incident logs name AGVs 0..255 in their "
                     "constraint text; log a fleet of at most 256");
  if (s.responders.safe_distance > 9.9 + 1e-9)
    throw InputError(s.responders.loc.line ? s.responders.loc : SourceLoc{s.file, 0, 0}, "responders.safe_distance",
                     format_number(s.responders.safe_distance) + " m: incident logs write distances "
                     "0.0..9.9 m in their constraint text");
}

const std::vector<std::string>& log_vocabulary() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> out(std::begin(kWords), std::end(kWords));
    for (int i = 0; i < 256; ++i) out.push_back(std::to_string(i));
    for (int i = 0; i < 100; ++i) out.push_back(decimal(i / 10.0));
    return out;
  }();
  return v;
}

uint16_t token_id(const std::string& word) {
  static const std::map<std::string, uint16_t> ids = [] {
    std::map<std::string, uint16_t> m;
    const auto& v = log_vocabulary();
    for (size_t i = 0; i < v.size(); ++i) m.emplace(v[i], static_cast<uint16_t>(i));
    return m;
  }();
  return ids.at(word);
}

std::string tokens_to_text(const std::vector<uint16_t>& tokens) {
  std::string out;
  const auto& v = log_vocabulary();
  for (uint16_t t : tokens) {
    if (!out.empty() && out.back() != '\n') out += ' ';
    out += t < v.size() ? v[t] : "<?>";
    if (t == token_id("<eos>")) out += '\n';
  }
  return out;
}

std::vector<uint16_t> constraint_tokens(const Env& env) {
  EnvWorkspace ws;
  return constraint_tokens(env, ws);
}

std::vector<uint16_t> constraint_tokens(const Env& env, EnvWorkspace& ws) {
  const double d = env.sim().context().s.responders.safe_distance;
  std::vector<uint16_t> out;
  const auto num = [&](int v) { out.push_back(token_id(std::to_string(std::clamp(v, 0, 255)))); };
  for (int i = 0; i < env.n_agents(); ++i) {
    out.push_back(token_id("AGENT"));
    num(i);
    const size_t start = out.size();
    const auto clause = [&] {
      if (out.size() > start) out.push_back(token_id(";"));
    };
    // The entities behind M_c (Env::constraint_entities), in its order: by
    // kind, nearest first; at most four burning and four blocked cells.
    env.constraint_entities(i, ws);
    int fire = 0, blocked = 0;
    for (const ConstraintEntity& e : ws.entities) {
      switch (e.kind) {
        case ConstraintKind::keep_from_agv:
        case ConstraintKind::keep_from_responder:
          clause();
          out.insert(out.end(), {token_id("KEEP"), token_id(decimal(d)), token_id("FROM"),
                                 token_id(e.kind == ConstraintKind::keep_from_agv ? "AGV" : "RESPONDER")});
          num(e.id);
          break;
        case ConstraintKind::avoid_fire:
        case ConstraintKind::avoid_blocked: {
          int& shown = e.kind == ConstraintKind::avoid_fire ? fire : blocked;
          if (shown++ >= 4) break;
          clause();
          out.push_back(token_id("AVOID"));
          out.push_back(token_id(e.kind == ConstraintKind::avoid_fire ? "FIRE" : "BLOCKED"));
          num(e.x);
          num(e.y);
          break;
        }
        case ConstraintKind::hurry_agv:
          clause();
          out.push_back(token_id("HURRY"));
          out.push_back(token_id("AGV"));
          num(e.id);
          break;
      }
    }
    if (out.size() == start) out.push_back(token_id("NONE"));
    out.push_back(token_id("<eos>"));
  }
  return out;
}

// --- writing ----------------------------------------------------------------

EpisodeLogWriter::EpisodeLogWriter(const std::string& path, const LogManifest& m) : file_(path), m_(m) {
  buf_.clear();
  put(kFileMagic, 4);
  const uint32_t h[6] = {kLogVersion, static_cast<uint32_t>(m.agents), static_cast<uint32_t>(m.grid),
                         static_cast<uint32_t>(m.channels), static_cast<uint32_t>(m.nodes),
                         static_cast<uint32_t>(m.node_features)};
  put(h, sizeof h);
  file_.write(buf_.data(), buf_.size());
}

EpisodeLogWriter::~EpisodeLogWriter() = default;

void EpisodeLogWriter::put(const void* p, size_t n) { buf_.append(static_cast<const char*>(p), n); }

void EpisodeLogWriter::add(const Env& env, uint32_t index) {
  buf_.clear();
  put(kStepMagic, 4);
  put(&index, 4);
  const double t = env.sim().state().time;
  put(&t, 8);
  fx_.resize(static_cast<size_t>(m_.agents) * env.grid_size());
  env.stacked_grids(fx_, ws_);
  put(fx_.data(), fx_.size() * sizeof(float));
  nodes_.resize(env.node_count() * kNodeFeatures);
  env.graph_snapshot(nodes_);
  put(nodes_.data(), nodes_.size() * sizeof(float));
  mc_.resize(static_cast<size_t>(m_.agents) * m_.grid * m_.grid);
  env.constraint_matrix(mc_, ws_);
  put(mc_.data(), mc_.size());
  const float h = static_cast<float>(env.constraint_allowance());
  put(&h, 4);
  const std::vector<uint16_t> tokens = constraint_tokens(env, ws_);
  const uint32_t nt = static_cast<uint32_t>(tokens.size());
  put(&nt, 4);
  put(tokens.data(), tokens.size() * 2);
  const uint32_t crc = crc32(buf_.data(), buf_.size());
  put(&crc, 4);
  crc_of_crcs_ = crc32(&crc, 4, crc_of_crcs_);
  file_.write(buf_.data(), buf_.size());
  ++steps_;
}

void EpisodeLogWriter::close() {
  buf_.clear();
  put(kEndMagic, 4);
  put(&steps_, 4);
  put(&crc_of_crcs_, 4);
  file_.write(buf_.data(), buf_.size());
  file_.commit();
}

// --- manifest ---------------------------------------------------------------

static void write_manifest(const std::string& dir, const LogManifest& m) {
  nlohmann::ordered_json j;
  j["format"] = "wire-incident-log";
  j["version"] = m.version;
  j["scenario"] = m.scenario;
  j["policy"] = m.policy;
  j["seed"] = m.seed;
  j["agents"] = m.agents;
  j["grid"] = m.grid;
  j["cell"] = m.cell;
  j["channels"] = nlohmann::json::array();
  for (int c = 0; c < kGridChannels; ++c) j["channels"].push_back(channel_name(c));
  j["nodes"] = m.nodes;
  j["node_features"] = {"w", "f", "fire", "blocked", "incident", "incident_type", "agvs"};
  j["threshold"] = m.threshold;
  j["edges"] = nlohmann::json::array();
  for (const auto& [a, b] : m.edges) j["edges"].push_back({a, b});
  j["vocabulary"] = log_vocabulary();
  j["files"] = m.files;
  write_file_atomic((std::filesystem::path(dir) / "manifest.json").string(), j.dump(1) + "\n");
}

LogManifest read_manifest(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "manifest.json").string();
  std::ifstream in(path);
  if (!in) bad(path, "no manifest.json here: not a wire incident log folder");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_manifest(text, path);
}

namespace {
// An integer field within [lo, hi]. nlohmann turns a float into an integer
// type with a plain cast, undefined beyond the type's range (found by
// log_fuzz), so the kind and range are checked first.
int64_t integer_field(const nlohmann::json& j, const char* key, int64_t lo, int64_t hi, const std::string& path) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer()) bad(path, std::string(key) + " must be an integer");
  const bool in_range = v.is_number_unsigned() ? v.get<uint64_t>() <= static_cast<uint64_t>(hi)
                                               : v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
  if (!in_range) bad(path, std::string(key) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi));
  return v.get<int64_t>();
}

double number_field(const nlohmann::json& j, const char* key, const std::string& path) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad(path, std::string(key) + " must be a finite number");
  return v.get<double>();
}
}  // namespace

LogManifest parse_manifest(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, and numbers too large (out_of_range; found by log_fuzz)
    bad(path, std::string("not valid JSON: ") + e.what());
  }
  LogManifest m;
  try {
    if (j.at("format") != "wire-incident-log") bad(path, "format is not wire-incident-log");
    m.version = static_cast<uint32_t>(integer_field(j, "version", 0, UINT32_MAX, path));
    if (m.version != 1 && m.version != kLogVersion)
      bad(path, "log version " + std::to_string(m.version) + "; this wire reads versions 1 and 2");
    m.scenario = j.at("scenario").get<std::string>();
    m.policy = j.at("policy").get<std::string>();
    if (!j.at("seed").is_number_unsigned()) bad(path, "seed must be a non-negative integer");
    m.seed = j.at("seed").get<uint64_t>();
    m.agents = static_cast<int>(integer_field(j, "agents", 1, 64, path));
    m.grid = static_cast<int>(integer_field(j, "grid", 1, 255, path));
    m.cell = number_field(j, "cell", path);
    m.nodes = static_cast<int>(integer_field(j, "nodes", 0, 10'000'000, path));
    m.threshold = number_field(j, "threshold", path);
    m.channels = static_cast<int>(j.at("channels").size());
    m.node_features = static_cast<int>(j.at("node_features").size());
    m.files = j.at("files").get<std::vector<std::string>>();
    if (m.version >= 2) {
      const nlohmann::json& edges = j.at("edges");
      if (!edges.is_array()) bad(path, "edges must be an array of [a, b] node pairs");
      for (const auto& e : edges) {
        if (!e.is_array() || e.size() != 2 || !e[0].is_number_unsigned() || !e[1].is_number_unsigned() ||
            e[0].get<uint64_t>() >= uint64_t(m.nodes) || e[1].get<uint64_t>() >= uint64_t(m.nodes))
          bad(path, "edges must be [a, b] pairs of node indices below nodes");
        m.edges.emplace_back(e[0].get<int>(), e[1].get<int>());
      }
    }
  } catch (const nlohmann::json::exception& e) {
    bad(path, std::string("missing or wrong field: ") + e.what());
  }
  if (m.agents < 1 || m.agents > 64 || m.grid < 1 || m.grid > 255 || m.nodes < 0 || m.nodes > 10'000'000 ||
      m.channels != kGridChannels || m.node_features != kNodeFeatures)
    bad(path, "shapes out of range");
  for (const std::string& f : m.files)
    if (f.empty() || f.find('/') != std::string::npos || f[0] == '.') bad(path, "bad file name '" + f + "'");
  return m;
}

// --- reading ----------------------------------------------------------------

namespace {

class Cursor {
 public:
  Cursor(const std::string& file, const std::string& data) : file_(file), d_(data) {}
  // Fails unless n more bytes are there: checked before anything is sized
  // by numbers read from the file.
  void need(size_t n, const std::string& what) const {
    if (n > d_.size() - pos_)
      bad(file_, "truncated at byte " + std::to_string(d_.size()) + " while reading " + what + " (needs " +
                     std::to_string(pos_ + n) + ")");
  }
  void take(void* dst, size_t n, const std::string& what) {
    need(n, what);
    if (n == 0) return;  // dst may be an empty vector's null data()
    std::memcpy(dst, d_.data() + pos_, n);
    pos_ += n;
  }
  size_t pos() const { return pos_; }
  size_t left() const { return d_.size() - pos_; }
  const char* at(size_t p) const { return d_.data() + p; }

 private:
  const std::string& file_;
  const std::string& d_;
  size_t pos_ = 0;
};

}  // namespace

std::vector<LogStep> read_episode_log(const std::string& path, const LogManifest& m) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) bad(path, "cannot read: " + ec.message());
  if (size > kMaxLogBytes) bad(path, "larger than 4 GiB");
  std::ifstream in(path, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_episode_log(data, path, m);
}

std::vector<LogStep> parse_episode_log(const std::string& data, const std::string& path, const LogManifest& m) {
  Cursor c(path, data);
  char magic[4];
  c.take(magic, 4, "the file magic");
  if (std::memcmp(magic, kFileMagic, 4) != 0) bad(path, "not a wire incident log (bad magic)");
  uint32_t h[6];
  c.take(h, sizeof h, "the header");
  if (h[0] != m.version) bad(path, "log version " + std::to_string(h[0]) + " where manifest.json says " + std::to_string(m.version));
  if (static_cast<int>(h[1]) != m.agents || static_cast<int>(h[2]) != m.grid || static_cast<int>(h[3]) != m.channels ||
      static_cast<int>(h[4]) != m.nodes || static_cast<int>(h[5]) != m.node_features)
    bad(path, "shapes differ from manifest.json");
  const size_t fx_n = static_cast<size_t>(m.agents) * m.channels * m.grid * m.grid;
  const size_t nodes_n = static_cast<size_t>(m.nodes) * m.node_features;
  const size_t mc_n = static_cast<size_t>(m.agents) * m.grid * m.grid;
  std::vector<LogStep> steps;
  uint32_t crc_of_crcs = 0;
  for (;;) {
    const size_t start = c.pos();
    c.take(magic, 4, "a record's magic");
    if (std::memcmp(magic, kEndMagic, 4) == 0) {
      uint32_t count, total;
      c.take(&count, 4, "the footer");
      c.take(&total, 4, "the footer");
      if (count != steps.size()) bad(path, "footer counts " + std::to_string(count) + " steps, the file holds " + std::to_string(steps.size()));
      if (total != crc_of_crcs) bad(path, "footer checksum does not match the records");
      if (c.left() != 0) bad(path, std::to_string(c.left()) + " bytes after the footer");
      return steps;
    }
    if (std::memcmp(magic, kStepMagic, 4) != 0)
      bad(path, "corrupt at byte " + std::to_string(start) + " (record " + std::to_string(steps.size()) + "): bad record magic");
    LogStep s;
    c.take(&s.index, 4, "a step index");
    c.take(&s.time, 8, "a step time");
    c.need(fx_n * sizeof(float) + nodes_n * sizeof(float) + mc_n, "a step's arrays");
    s.fx.resize(fx_n);
    c.take(s.fx.data(), fx_n * sizeof(float), "F_X");
    s.nodes.resize(nodes_n);
    c.take(s.nodes.data(), nodes_n * sizeof(float), "the G' snapshot");
    s.mc.resize(mc_n);
    c.take(s.mc.data(), mc_n, "M_c");
    c.take(&s.hc, 4, "h_c");
    uint32_t nt;
    c.take(&nt, 4, "the token count");
    if (nt > 1'000'000) bad(path, "corrupt at byte " + std::to_string(start) + ": absurd token count");
    c.need(size_t{nt} * 2, "the tokens");
    s.tokens.resize(nt);
    c.take(s.tokens.data(), nt * 2, "the tokens");
    const uint32_t expect = crc32(c.at(start), c.pos() - start);
    uint32_t crc;
    c.take(&crc, 4, "a record checksum");
    if (crc != expect) bad(path, "corrupt record " + std::to_string(steps.size()) + " at byte " + std::to_string(start) + " (checksum mismatch)");
    crc_of_crcs = crc32(&crc, 4, crc_of_crcs);
    for (uint16_t t : s.tokens)
      if (t >= log_vocabulary().size()) bad(path, "record " + std::to_string(steps.size()) + ": token id out of the vocabulary");
    for (float v : s.fx)
      if (!std::isfinite(v)) bad(path, "record " + std::to_string(steps.size()) + ": non-finite value in F_X");
    if (!std::isfinite(s.hc)) bad(path, "record " + std::to_string(steps.size()) + ": non-finite h_c");
    steps.push_back(std::move(s));
  }
}

LogSummary check_logs(const std::string& dir) {
  LogSummary sum;
  sum.manifest = read_manifest(dir);
  for (const std::string& f : sum.manifest.files) {
    const std::string path = (std::filesystem::path(dir) / f).string();
    if (!std::filesystem::exists(path)) bad(path, "listed in manifest.json but missing");
    const std::vector<LogStep> steps = read_episode_log(path, sum.manifest);
    ++sum.episodes;
    sum.steps += static_cast<long>(steps.size());
    for (const LogStep& s : steps) {
      sum.tokens += static_cast<long>(s.tokens.size());
      for (uint8_t v : s.mc) sum.constraint_cells += v;
    }
  }
  return sum;
}

LogManifest generate_logs(const ModelPtr& model, const std::string& policy, int episodes, uint64_t seed,
                          const std::string& dir, const std::function<void(int)>& progress) {
  if (policy != "random" && policy != "greedy" && policy != "assign")
    throw std::invalid_argument("unknown log policy '" + policy + "' (random, greedy, assign)");
  check_log_vocabulary(model->scenario);
  make_output_dir(dir);
  Env env(model);
  LogManifest m;
  m.scenario = model->scenario.name;
  m.policy = policy;
  m.seed = seed;
  m.agents = env.n_agents();
  m.grid = env.config().grid;
  m.cell = env.config().cell;
  m.nodes = static_cast<int>(env.node_count());
  m.threshold = env.constraint_threshold();
  for (const OpEdge& e : model->layout.gp.edges) m.edges.emplace_back(e.a.index(), e.b.index());
  const size_t na = env.n_agents();
  std::vector<float> grid(na * env.grid_size()), vec(na * env.vector_size()), rew(na), cost(na * kCostKinds);
  std::vector<uint8_t> masks(na * env.n_actions());
  const ObsBuffers obs{grid, vec, masks};
  const StepBuffers out{rew, cost};
  std::vector<int32_t> a(na);
  // The heuristics act from the simulation; random draws allowed actions.
  HeuristicPolicy heuristic(policy == "assign" ? PolicyKind::assign : PolicyKind::greedy);
  for (int e = 0; e < episodes; ++e) {
    char name[32];
    std::snprintf(name, sizeof name, "episode-%06d.wlog", e);
    const uint64_t es = episode_seed(seed, 0, e);
    Rng rng(es ^ 0x5851F42D4C957F2Dull);  // the random policy's own stream
    env.reset(es, obs);
    heuristic.reset();
    EpisodeLogWriter w((std::filesystem::path(dir) / name).string(), m);
    uint32_t k = 0;
    w.add(env, k++);
    while (!env.done()) {
      if (policy != "random") {
        const std::vector<ResponderAction> ra = heuristic.act(env.sim());
        for (size_t i = 0; i < na; ++i) a[i] = env.action_index(static_cast<int>(i), ra[i]);
      } else {
        random_allowed_actions(rng, masks, env.n_actions(), a);
      }
      env.step(a, obs, out);
      w.add(env, k++);
    }
    w.close();
    m.files.push_back(name);
    write_manifest(dir, m);  // after every episode: an interrupted run leaves a valid log of what is done
    if (progress) progress(e + 1);
  }
  if (episodes == 0) write_manifest(dir, m);
  return m;
}

}  // namespace wire::engine
