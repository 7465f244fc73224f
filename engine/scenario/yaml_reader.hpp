// Strict, located reading of yaml-cpp nodes into plain values. Internal to the
// engine's .cpp files (it exposes yaml-cpp types).
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/error.hpp"
#include "engine/base/geometry.hpp"

namespace wire::engine::yaml {

// A node with the key path that leads to it ("racks[0].shelf.size").
struct Field {
  YAML::Node node;
  std::string path;
  std::string file;

  SourceLoc loc() const;
  [[noreturn]] void fail(const std::string& message) const;
  Field child(const YAML::Node& n, const std::string& suffix) const { return {n, path + suffix, file}; }
};

// Allowed interval for numbers; open ends exclude the bound.
struct Range {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
};
inline Range at_least(double lo) { return {lo, 1e300, false, false}; }
inline Range above(double lo, double hi = 1e300) { return {lo, hi, true, false}; }
inline Range between(double lo, double hi) { return {lo, hi, false, false}; }

// A mapping whose keys have been checked against the allowed set. A key whose
// value is null counts as absent (its default applies).
class Map {
 public:
  Map(const Field& f, std::initializer_list<const char*> allowed);
  bool has(const std::string& key) const;
  std::optional<Field> get(const std::string& key) const;
  Field require(const std::string& key) const;
  const Field& self() const { return self_; }

 private:
  Field self_;
  struct Entry {
    std::string name;
    YAML::Node key, value;
  };
  std::vector<Entry> entries_;  // in document order
};

double number(const Field& f, Range r);
int64_t integer(const Field& f, int64_t lo, int64_t hi);
uint64_t unsigned_integer(const Field& f);
std::string string(const Field& f);
// A name of [A-Za-z0-9_.-], 1..64 characters.
std::string identifier(const Field& f);
Vec2 vec2(const Field& f, Range r);
Vec3 vec3(const Field& f, Range r);
// [lo, hi] with lo <= hi.
std::array<double, 2> interval(const Field& f, Range r);
std::vector<Field> sequence(const Field& f, size_t max_items);
// Only a few ranges are used; formats "> 0", "between 0 and 1", ...
std::string describe(Range r);

}  // namespace wire::engine::yaml
