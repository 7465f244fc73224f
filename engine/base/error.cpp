#include "engine/base/error.hpp"

#include <cstdio>

namespace wire::engine {

std::string to_string(const SourceLoc& loc) {
  std::string out = loc.file.empty() ? std::string("<input>") : loc.file;
  if (loc.line > 0) {
    out += ':' + std::to_string(loc.line);
    if (loc.column > 0) out += ':' + std::to_string(loc.column);
  }
  return out;
}

std::string to_string(const InputWarning& w, bool as_error) {
  return to_string(w.loc) + (as_error ? ": error: " : ": warning: ") + (w.key.empty() ? "" : w.key + ": ") + w.message;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string format_metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

static std::string compose(const SourceLoc& loc, const std::string& key, const std::string& message) {
  std::string out = to_string(loc) + ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

InputError::InputError(SourceLoc loc, std::string key, std::string message)
    : std::runtime_error(compose(loc, key, message)),
      loc_(std::move(loc)),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace wire::engine
