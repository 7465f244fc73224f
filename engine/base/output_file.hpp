// Writing outputs so that nothing is ever left half-written under its final
// name: write a temporary file beside it, flush it to disk, rename it over.
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace wire::engine {

// An output that could not be written (unwritable folder, full disk, ...).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file written under a temporary name beside `path` and renamed over it by
// commit(), after fsync; dropped without commit() (an error, an exception),
// the temporary is removed and nothing appears under `path`. Every writer of
// outputs goes through this one class.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws OutputError
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Writes all n bytes (short writes and EINTR retried); throws OutputError.
  void write(const void* data, size_t n);
  void commit();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(int err);
  std::string path_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
};

// Writes `content` to `path` atomically; throws OutputError naming the path.
void write_file_atomic(const std::string& path, const std::string& content);

// Lets `write` produce the file at a temporary path, then renames it to `path`
// (removing the temporary on failure). `write` throws to abort.
void produce_file_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write);

// Creates a folder (and its parents) for outputs; throws OutputError.
void make_output_dir(const std::string& dir);

}  // namespace wire::engine
