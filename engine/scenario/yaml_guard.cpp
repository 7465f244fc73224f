#include "engine/scenario/yaml_guard.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "engine/base/error.hpp"

namespace wire::engine {
namespace {

SourceLoc at(const std::string& file, const YAML::Mark& m) { return {file, m.line + 1, m.column + 1}; }

// Finds the first byte that is not UTF-8 text YAML allows; returns false and
// sets line/column (1-based) when there is one.
bool valid_text(const std::string& s, int& line, int& col, std::string& why) {
  line = 1;
  col = 1;
  size_t i = 0;
  if (s.size() >= 3 && s.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      ++line;
      col = 1;
      ++i;
      continue;
    }
    if (c < 0x80) {
      if (c == 0) {
        why = "binary data (a NUL byte); a scenario must be UTF-8 text";
        return false;
      }
      if (c < 0x20 && c != '\t' && c != '\r') {
        why = "control character 0x" + std::string(1, "0123456789abcdef"[c >> 4]) + "0123456789abcdef"[c & 15] +
              " is not allowed in YAML text";
        return false;
      }
      ++i;
      ++col;
      continue;
    }
    int n = c >= 0xF0 && c <= 0xF4 ? 3 : c >= 0xE0 ? 2 : c >= 0xC2 && c < 0xE0 ? 1 : -1;
    if (c >= 0xF5) n = -1;
    bool ok = n > 0 && i + n < s.size();
    for (int k = 1; ok && k <= n; ++k) ok = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (!ok) {
      why = "invalid UTF-8 (binary data?); a scenario must be UTF-8 text";
      return false;
    }
    i += n + 1;
    ++col;
  }
  return true;
}

class GuardError : public std::exception {
 public:
  GuardError(YAML::Mark mark, std::string key, std::string msg) : mark(mark), key(std::move(key)), msg(std::move(msg)) {}
  YAML::Mark mark;
  std::string key;
  std::string msg;
};

// Walks the parser's events: tracks depth, the key path of each node, the size
// every alias expands to, and the keys of each mapping.
class Guard : public YAML::EventHandler {
 public:
  explicit Guard(const YamlLimits& limits) : limits_(limits) {}

  int documents = 0;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents > 1) throw GuardError(mark, "", "more than one YAML document; a scenario is one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchor_sizes_.find(anchor);
    const size_t size = it == anchor_sizes_.end() ? 1 : it->second;
    const std::string path = enter(mark, nullptr);
    if (++aliases_ > 10'000) throw GuardError(mark, path, "more than 10,000 aliases");
    add_nodes(mark, path, size);
    count_child(size);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool is_map = false;
    YAML::anchor_t anchor = 0;
    std::string path;
    bool expect_key = true;
    std::string key;   // the key whose value comes next (maps)
    size_t index = 0;  // the next item's index (sequences)
    size_t nodes = 1;
    std::unordered_set<std::string> keys;
  };

  static std::string join(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }

  // Registers a node starting here with its parent and returns its key path;
  // `scalar` is the node's text when it is a plain scalar.
  std::string enter(const YAML::Mark& mark, const std::string* scalar) {
    if (stack_.empty()) return "";
    Frame& f = stack_.back();
    if (!f.is_map) return f.path + "[" + std::to_string(f.index++) + "]";
    if (f.expect_key) {
      f.expect_key = false;
      if (!scalar) throw GuardError(mark, f.path, "complex (non-scalar) mapping keys are not supported");
      f.key = *scalar;
      if (!f.keys.insert(*scalar).second) throw GuardError(mark, join(f.path, *scalar), "duplicate key '" + *scalar + "'");
      return join(f.path, *scalar);
    }
    f.expect_key = true;
    return join(f.path, f.key);
  }

  void add_nodes(const YAML::Mark& mark, const std::string& path, size_t n) {
    total_ += n;
    if (total_ > limits_.max_nodes)
      throw GuardError(mark, path,
                       "the document expands to more than " + std::to_string(limits_.max_nodes) +
                           " nodes (alias expansion bomb?)");
  }

  void count_child(size_t n) {
    if (!stack_.empty()) stack_.back().nodes += n;
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* value) {
    const std::string path = enter(mark, value ? value : &null_key_);
    add_nodes(mark, path, 1);
    if (anchor) anchor_sizes_[anchor] = 1;
    count_child(1);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    std::string path = enter(mark, nullptr);
    add_nodes(mark, path, 1);
    if (static_cast<int>(stack_.size()) >= limits_.max_depth)
      throw GuardError(mark, path, "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    Frame f;
    f.is_map = is_map;
    f.anchor = anchor;
    f.path = std::move(path);
    stack_.push_back(std::move(f));
  }

  void close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.anchor) anchor_sizes_[f.anchor] = f.nodes;
    count_child(f.nodes);
  }

  const YamlLimits& limits_;
  std::vector<Frame> stack_;
  std::unordered_map<YAML::anchor_t, size_t> anchor_sizes_;
  size_t total_ = 0;
  size_t aliases_ = 0;
  const std::string null_key_ = "~";
};

}  // namespace

void check_scenario_size(uint64_t bytes, const std::string& file, const YamlLimits& limits) {
  if (bytes <= limits.max_bytes) return;
  // Bytes, not KiB: 4 MiB and one byte is over the limit too.
  throw InputError({file, 0, 0}, "",
                   "file is " + std::to_string(bytes) + " bytes, more than the " + std::to_string(limits.max_bytes) +
                       " (" + std::to_string(limits.max_bytes >> 20) + " MiB) a scenario may have");
}

void guard_yaml(const std::string& text, const std::string& file, const YamlLimits& limits) {
  check_scenario_size(text.size(), file, limits);
  int line = 0, col = 0;
  std::string why;
  if (!valid_text(text, line, col, why)) throw InputError({file, line, col}, "", why);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError({file, 1, 1}, "", "file is empty; expected a scenario (see docs/scenario-format.md)");
  std::istringstream in(text);
  Guard guard(limits);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(guard)) {
    }
  } catch (const GuardError& e) {
    throw InputError(at(file, e.mark), e.key, e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(at(file, e.mark), "", "YAML syntax error: " + e.msg);
  }
  if (guard.documents == 0)
    throw InputError({file, 1, 1}, "", "file holds no YAML document; expected a scenario");
}

}  // namespace wire::engine
