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

// Throws OutputError unless a file can be written at `path` now: its folder
// exists and takes a new file, and `path` is not a folder. Tried by creating
// and removing a temporary file there, so a command checks every output
// before it starts work (nothing written, then a later output failing).
void check_output_file(const std::string& path);

// A folder for outputs, made (with its parents) if missing. One it made is
// removed again by the destructor, if still empty, unless keep() was called:
// a command that fails leaves no empty folder behind. `fresh`: an existing
// folder must be empty (files of an earlier run would mix in); throws
// OutputError otherwise, as for every failure to make or write it.
class OutputDir {
 public:
  explicit OutputDir(std::string dir, bool fresh = false);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  void keep() { keep_ = true; }
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  std::string made_;  // the outermost folder this made ("" when it existed)
  bool keep_ = false;
};

}  // namespace wire::engine
