#include "engine/scenario/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "engine/base/number_text.hpp"

namespace wire::engine::yaml {
namespace {

std::string shown(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return "'" + s + "'";
}

// Plain (unquoted) scalars only: a quoted "40" is a string, not a number.
const std::string& plain_scalar(const Field& f, const char* what) {
  if (!f.node.IsScalar() || f.node.Tag() == "!") {
    std::string got = f.node.IsScalar() ? "the quoted string " + shown(f.node) : shown(f.node);
    f.fail(std::string("expected ") + what + ", got " + got);
  }
  return f.node.Scalar();
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string fmt_num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

SourceLoc Field::loc() const {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

void Field::fail(const std::string& message) const { throw InputError(loc(), path, message); }

Map::Map(const Field& f, std::initializer_list<const char*> allowed) : self_(f) {
  if (!f.node.IsMap()) f.fail("expected a mapping, got " + shown(f.node));
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const YAML::Node key = it->first;
    const std::string name = key.IsScalar() ? key.Scalar() : std::string();
    const YAML::Mark m = key.Mark();
    const SourceLoc kloc{f.file, m.line + 1, m.column + 1};
    const std::string kpath = f.path.empty() ? name : f.path + "." + name;
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }) == allowed.end()) {
      std::string best;
      size_t best_d = 3;
      std::string list;
      for (const char* a : allowed) {
        list += list.empty() ? a : std::string(", ") + a;
        const size_t d = edit_distance(name, a);
        if (d < best_d) {
          best_d = d;
          best = a;
        }
      }
      std::string msg = "unknown key '" + name + "'";
      if (!best.empty()) msg += "; did you mean '" + best + "'?";
      msg += " (allowed here: " + list + ")";
      throw InputError(kloc, kpath, msg);
    }
    entries_.push_back({name, key, it->second});
  }
}

bool Map::has(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == key && !e.value.IsNull(); });
}

std::optional<Field> Map::get(const std::string& key) const {
  // A key with no value (`shelves:` alone, or `~`) is as if it were absent.
  for (const Entry& e : entries_)
    if (e.name == key && !e.value.IsNull())
      return Field{e.value, self_.path.empty() ? key : self_.path + "." + key, self_.file};
  return std::nullopt;
}

Field Map::require(const std::string& key) const {
  if (auto f = get(key)) return *f;
  const std::string path = self_.path.empty() ? key : self_.path + "." + key;
  for (const Entry& e : entries_)
    if (e.name == key) throw InputError(Field{e.key, path, self_.file}.loc(), path, "required key '" + key + "' has no value");
  throw InputError(self_.loc(), path, "required key '" + key + "' is missing");
}

std::string describe(Range r) {
  const bool has_lo = r.lo > -1e299, has_hi = r.hi < 1e299;
  if (has_lo && has_hi) {
    if (!r.lo_open && !r.hi_open) return "between " + fmt_num(r.lo) + " and " + fmt_num(r.hi);
    return std::string(r.lo_open ? "> " : ">= ") + fmt_num(r.lo) + " and " + (r.hi_open ? "< " : "<= ") + fmt_num(r.hi);
  }
  if (has_lo) return std::string(r.lo_open ? "> " : ">= ") + fmt_num(r.lo);
  if (has_hi) return std::string(r.hi_open ? "< " : "<= ") + fmt_num(r.hi);
  return "finite";
}

double number(const Field& f, Range r) {
  const std::string& s = plain_scalar(f, "a number");
  std::string t = s;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  std::string lower = t;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos)
    f.fail("must be a finite number, got '" + s + "'");
  double v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (res.ec == std::errc::result_out_of_range) f.fail("must be a finite number, got '" + s + "' (out of range)");
  if (res.ec != std::errc() || res.ptr != t.data() + t.size() || t.empty())
    f.fail("expected a number, got " + shown(f.node));
  if (!std::isfinite(v)) f.fail("must be a finite number, got '" + s + "'");
  const bool low = r.lo_open ? !(v > r.lo) : !(v >= r.lo);
  const bool high = r.hi_open ? !(v < r.hi) : !(v <= r.hi);
  if (low || high) f.fail("must be " + describe(r) + ", got " + s);
  return v;
}

int64_t integer(const Field& f, int64_t lo, int64_t hi) {
  const std::string& s = plain_scalar(f, "an integer");
  std::string t = s;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  int64_t v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec == std::errc::result_out_of_range)
    f.fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + s);
  if (res.ec != std::errc() || res.ptr != t.data() + t.size() || t.empty())
    f.fail("expected an integer, got " + shown(f.node));
  if (v < lo || v > hi) f.fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + s);
  return v;
}

uint64_t unsigned_integer(const Field& f) {
  const std::string& s = plain_scalar(f, "a non-negative integer");
  uint64_t v = 0;
  const U64Text r = parse_u64(s, v);
  if (r == U64Text::too_large) f.fail("must be below 2^64, got " + s);
  if (r != U64Text::ok) f.fail("expected a non-negative integer, got " + shown(f.node));
  return v;
}

std::string string(const Field& f) {
  if (!f.node.IsScalar()) f.fail("expected a string, got " + shown(f.node));
  return f.node.Scalar();
}

std::string identifier(const Field& f) {
  const std::string s = string(f);
  const bool ok = !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
  if (!ok) f.fail("an id must be 1 to 64 characters of letters, digits, '_', '-' or '.', got " + shown(f.node));
  return s;
}

std::vector<Field> sequence(const Field& f, size_t max_items) {
  if (!f.node.IsSequence()) f.fail("expected a sequence, got " + shown(f.node));
  if (f.node.size() > max_items)
    f.fail("has " + std::to_string(f.node.size()) + " entries, more than the " + std::to_string(max_items) +
           " allowed");
  std::vector<Field> out;
  out.reserve(f.node.size());
  for (size_t i = 0; i < f.node.size(); ++i) out.push_back(f.child(f.node[i], "[" + std::to_string(i) + "]"));
  return out;
}

static std::vector<double> numbers(const Field& f, size_t n, Range r) {
  if (!f.node.IsSequence() || f.node.size() != n)
    f.fail("expected a sequence of " + std::to_string(n) + " numbers, got " +
           (f.node.IsSequence() ? std::to_string(f.node.size()) + " entries" : shown(f.node)));
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(number(f.child(f.node[i], "[" + std::to_string(i) + "]"), r));
  return out;
}

Vec2 vec2(const Field& f, Range r) {
  const auto v = numbers(f, 2, r);
  return {v[0], v[1]};
}

Vec3 vec3(const Field& f, Range r) {
  const auto v = numbers(f, 3, r);
  return {v[0], v[1], v[2]};
}

std::array<double, 2> interval(const Field& f, Range r) {
  const auto v = numbers(f, 2, r);
  if (v[0] > v[1]) f.fail("expected [low, high] with low <= high, got [" + fmt_num(v[0]) + ", " + fmt_num(v[1]) + "]");
  return {v[0], v[1]};
}

}  // namespace wire::engine::yaml
