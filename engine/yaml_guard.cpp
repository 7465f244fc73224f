#include "engine/yaml_guard.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "engine/error.hpp"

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
  GuardError(YAML::Mark mark, std::string msg) : mark(mark), msg(std::move(msg)) {}
  YAML::Mark mark;
  std::string msg;
};

// Walks the parser's events: tracks depth, the size every alias expands to, and
// the keys of each mapping.
class Guard : public YAML::EventHandler {
 public:
  explicit Guard(const YamlLimits& limits) : limits_(limits) {}

  int documents = 0;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents > 1) throw GuardError(mark, "more than one YAML document; a scenario is one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, "~", true); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchor_sizes_.find(anchor);
    const size_t size = it == anchor_sizes_.end() ? 1 : it->second;
    if (++aliases_ > 10'000) throw GuardError(mark, "more than 10,000 aliases");
    add_nodes(mark, size);
    key_or_value(mark, nullptr);
    count_child(size);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, value, true);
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
    bool is_map;
    bool expect_key = true;
    YAML::anchor_t anchor;
    size_t nodes = 1;
    std::unordered_set<std::string> keys;
  };

  void add_nodes(const YAML::Mark& mark, size_t n) {
    total_ += n;
    if (total_ > limits_.max_nodes)
      throw GuardError(mark, "the document expands to more than " + std::to_string(limits_.max_nodes) +
                                 " nodes (alias expansion bomb?)");
  }

  // Registers a node in its parent mapping as key or value; `key` is null when
  // the node is not a plain scalar.
  void key_or_value(const YAML::Mark& mark, const std::string* key) {
    if (stack_.empty() || !stack_.back().is_map) return;
    Frame& f = stack_.back();
    if (f.expect_key) {
      if (!key) throw GuardError(mark, "complex (non-scalar) mapping keys are not supported");
      if (!f.keys.insert(*key).second) throw GuardError(mark, "duplicate key '" + *key + "'");
    }
    f.expect_key = !f.expect_key;
  }

  void count_child(size_t n) {
    if (!stack_.empty()) stack_.back().nodes += n;
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& value, bool scalar) {
    add_nodes(mark, 1);
    key_or_value(mark, scalar ? &value : nullptr);
    if (anchor) anchor_sizes_[anchor] = 1;
    count_child(1);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    add_nodes(mark, 1);
    key_or_value(mark, nullptr);
    if (static_cast<int>(stack_.size()) >= limits_.max_depth)
      throw GuardError(mark, "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    stack_.push_back(Frame{is_map, true, anchor, 1, {}});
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
};

}  // namespace

void guard_yaml(const std::string& text, const std::string& file, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes)
    throw InputError({file, 0, 0}, "",
                     "file is " + std::to_string(text.size() >> 10) + " KiB, more than the " +
                         std::to_string(limits.max_bytes >> 10) + " KiB a scenario may have");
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
    throw InputError(at(file, e.mark), "", e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(at(file, e.mark), "", "YAML syntax error: " + e.msg);
  }
  if (guard.documents == 0)
    throw InputError({file, 1, 1}, "", "file holds no YAML document; expected a scenario");
}

}  // namespace wire::engine
