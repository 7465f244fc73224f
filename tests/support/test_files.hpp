// Helpers for tests: scratch folders, scenario text, expecting located errors.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/error.hpp"
#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"

namespace wire::test {

// The repository's root and test data folders.
std::string source_dir();
std::string repo_path(const std::string& relative);

// The shipped scenario files (names in scenarios/, sorted), and a test
// parameter's name for one ("layout-a-3x6.yaml" -> "layout_a_3x6").
std::vector<std::string> shipped_scenarios();
std::string scenario_param_name(const std::string& file);

// A fresh folder under the system temp dir, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Writes `content` to `name` inside the folder; returns the full path.
  std::string write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

// A small valid scenario: a 20 x 12 m floor, one rack of 2 x 5 shelves with an
// aisle, and the three stations a scenario needs. `extra` is appended, so it
// may add top-level keys (not repeat them).
std::string minimal_scenario(const std::string& extra = "");

// The same with `body` replacing everything after `name:` (to control every key).
std::string scenario_with(const std::string& body);

// Parses text as a scenario file inside a scratch folder (meshes resolve there).
engine::Scenario parse(const std::string& text, const std::string& file = "test.yaml");

// Runs f and returns the InputError it throws; fails the test when it throws
// nothing or something else.
engine::InputError expect_input_error(const std::function<void()>& f);

// A file's bytes (empty when it cannot be read).
std::string slurp(const std::string& path);

// FNV-1a over bytes, for hashing trajectories bit for bit.
class Hasher {
 public:
  void add(const void* p, size_t n);
  template <class T>
  void add(const T& v) { add(&v, sizeof v); }
  template <class T>
  void add_all(const std::vector<T>& v) { add(v.data(), v.size() * sizeof(T)); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

// Compares `hash` with the one stored under `name` in
// tests/engine/data/golden-hashes.txt (a changed result fails); with
// WIRE_UPDATE_GOLDEN=1 in the environment it stores it instead.
void expect_golden_hash(const std::string& name, uint64_t hash);

// Line (1-based) of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle);

}  // namespace wire::test
