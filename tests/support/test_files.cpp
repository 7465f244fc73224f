#include "support/test_files.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

namespace wire::test {

std::string source_dir() { return WIRE_SOURCE_DIR; }
std::string repo_path(const std::string& relative) { return (std::filesystem::path(WIRE_SOURCE_DIR) / relative).string(); }

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(repo_path("scenarios")))
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string scenario_param_name(const std::string& file) {
  std::string name = file.substr(0, file.size() - 5);
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

ScratchDir::ScratchDir() {
  static std::mt19937_64 rng(std::random_device{}());
  path_ = std::filesystem::temp_directory_path() / ("wire-test-" + std::to_string(rng()));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::permissions(path_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
  std::filesystem::remove_all(path_, ec);
}

std::string ScratchDir::write(const std::string& name, const std::string& content) const {
  const auto p = path_ / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

std::string scenario_with(const std::string& body) { return "version: 1\nname: test\n" + body; }

std::string minimal_scenario(const std::string& extra) {
  return scenario_with(R"(floor:
  size: [20, 12]
racks:
  - id: R
    origin: [5, 4]
    rows: 2
    cols: 5
    spacing: [1.3, 3.5]
    shelf: {size: [1.2, 1.0, 2.4]}
stations:
  - {id: in-1, kind: inbound, pos: [1.5, 10.5]}
  - {id: out-1, kind: outbound, pos: [18.5, 1.5]}
  - {id: depot, kind: depot, pos: [1.5, 1.5]}
)" + extra);
}

engine::Scenario parse(const std::string& text, const std::string& file) {
  return engine::parse_scenario(text, file);
}

engine::InputError expect_input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const engine::InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InputError, got: " << e.what();
    return engine::InputError({}, "", "");
  }
  ADD_FAILURE() << "expected an InputError, nothing was thrown";
  return engine::InputError({}, "", "");
}

int line_of(const std::string& text, const std::string& needle) {
  const size_t pos = text.find(needle);
  if (pos == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void Hasher::add(const void* p, size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  for (size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 0x100000001b3ULL;
}

void expect_golden_hash(const std::string& name, uint64_t hash) {
  const std::string path = repo_path("tests/engine/data/golden-hashes.txt");
  std::map<std::string, std::string> stored;
  std::string header;
  {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') {
        header += line + "\n";
        continue;
      }
      std::istringstream ls(line);
      std::string k, v;
      ls >> k >> v;
      stored[k] = v;
    }
  }
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  if (std::getenv("WIRE_UPDATE_GOLDEN")) {
    stored[name] = hex;
    std::ofstream out(path, std::ios::trunc);
    out << header;
    for (const auto& [k, v] : stored) out << k << " " << v << "\n";
    return;
  }
  ASSERT_TRUE(stored.count(name)) << "no golden hash '" << name << "' in " << path << " (run with WIRE_UPDATE_GOLDEN=1)";
  EXPECT_EQ(stored[name], hex) << "the result of '" << name << "' changed; if on purpose, rerun with WIRE_UPDATE_GOLDEN=1";
}

}  // namespace wire::test
