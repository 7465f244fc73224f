#include "engine/base/error.hpp"

#include <cstdint>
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

std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  const auto hex = [&](const char* fmt, unsigned v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, fmt, v);
    out += buf;
  };
  for (size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    // Decode one UTF-8 sequence (shortest form only).
    size_t n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
    uint32_t cp = n == 1 ? b : n == 2 ? (b & 0x1f) : n == 3 ? (b & 0x0f) : (b & 0x07);
    for (size_t k = 1; k < n; ++k) {
      const auto c = i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0;
      if ((c >> 6) != 2) {
        n = 0;
        break;
      }
      cp = (cp << 6) | (c & 0x3f);
    }
    static constexpr uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (n == 0 || cp < kMin[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) {
      hex("\\x%02X", b);
      ++i;
      continue;
    }
    const bool hidden = cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || (cp >= 0x200b && cp <= 0x200f) ||
                        (cp >= 0x2028 && cp <= 0x202e) || (cp >= 0x2060 && cp <= 0x2069) || cp == 0xfeff;
    if (hidden)
      hex("\\u{%04X}", cp);
    else
      out.append(text, i, n);
    i += n;
  }
  return out;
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
