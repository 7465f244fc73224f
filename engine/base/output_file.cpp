#include "engine/base/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

namespace wire::engine {
namespace {

std::string temp_name(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
}

void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void produce_file_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string tmp = temp_name(path);
  try {
    write(tmp);
    sync_file(tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw OutputError("cannot write " + path + ": " + ec.message());
  }
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(temp_name(path_)) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot write " + path_ + ": " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

void AtomicFile::fail(int err) {
  throw OutputError("cannot write " + path_ + ": " + std::strerror(err));
}

void AtomicFile::write(const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(fd_, p + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail(k < 0 ? errno : ENOSPC);
    done += static_cast<size_t>(k);
  }
}

void AtomicFile::commit() {
  if (::fsync(fd_) != 0) fail(errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail(errno);
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw OutputError("cannot write " + path_ + ": " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.write(content.data(), content.size());
  f.commit();
}

void make_output_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output folder " + dir + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw OutputError("output path " + dir + " is not a folder");
  if (::access(dir.c_str(), W_OK) != 0) throw OutputError("output folder " + dir + " is not writable");
}

void check_output_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw OutputError("cannot write " + path + ": it is a folder");
  const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(parent, ec)) throw OutputError("cannot write " + path + ": folder " + parent.string() + " does not exist");
  std::string probe = (parent / ".wire-probe-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

OutputDir::OutputDir(std::string dir, bool fresh) : dir_(std::move(dir)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The outermost missing folder on the way, so that all of it can go again.
  fs::path missing;
  for (fs::path p = fs::absolute(dir_, ec).lexically_normal(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing = p;
    if (p == p.parent_path()) break;
  }
  if (fresh && missing.empty() && fs::is_directory(dir_, ec) && !fs::is_empty(dir_, ec))
    throw OutputError("output folder " + dir_ + " is not empty (files of an earlier run would mix in); empty it, name another, or pass --force");
  make_output_dir(dir_);
  made_ = missing.string();
}

OutputDir::~OutputDir() {
  if (keep_ || made_.empty()) return;
  // Only folders this made, and only while they hold nothing.
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::path p = fs::absolute(dir_, ec).lexically_normal();; p = p.parent_path()) {
    if (!fs::is_directory(p, ec) || !fs::is_empty(p, ec) || !fs::remove(p, ec)) break;
    if (p == fs::path(made_) || p == p.parent_path()) break;
  }
}

}  // namespace wire::engine
