// Writing outputs so that nothing is ever left half-written under its final
// name: write a temporary file beside it, flush it to disk, rename it over.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace wire::engine {

// An output that could not be written (unwritable folder, full disk, ...).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `content` to `path` atomically; throws OutputError naming the path.
void write_file_atomic(const std::string& path, const std::string& content);

// Lets `write` produce the file at a temporary path, then renames it to `path`
// (removing the temporary on failure). `write` throws to abort.
void produce_file_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write);

// Creates a folder (and its parents) for outputs; throws OutputError.
void make_output_dir(const std::string& dir);

}  // namespace wire::engine
