// Errors about user input: every one names where in which file it comes from.
#pragma once

#include <stdexcept>
#include <string>

namespace wire::engine {

// A place in a user's file. Lines and columns are 1-based; 0 means unknown.
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;
};

// Renders "file:line:col" (omitting what is unknown).
std::string to_string(const SourceLoc& loc);

// Text from a user's files made safe to print: control characters, invisible
// ones (zero-width spaces, byte-order marks) and bidirectional overrides, which
// can make a message read other than it is, become \u{XXXX}; bytes that are
// not UTF-8 become \xNN. Everything else passes unchanged.
std::string printable(const std::string& text);

// Numbers in messages: "%g", and lengths as "%.3g m".
std::string format_number(double v);
std::string format_metres(double v);

// What is legal but self-defeating in a user's file (onsets after the
// episode's end, shelves responders cannot reach, ...): the run goes on.
struct InputWarning {
  SourceLoc loc;
  std::string key;
  std::string message;
};

// Renders "file:line:col: warning: key: message", or with "error" in place
// of "warning" (`as_error`: validate --strict).
std::string to_string(const InputWarning& w, bool as_error = false);

// Bad user input: a scenario, mesh or log that cannot be used. Caught at the CLI
// boundary and printed as "file:line:col: key: message".
class InputError : public std::runtime_error {
 public:
  InputError(SourceLoc loc, std::string key, std::string message);

  const SourceLoc& loc() const { return loc_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  SourceLoc loc_;
  std::string key_;
  std::string message_;
};

}  // namespace wire::engine
