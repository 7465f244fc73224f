#include "tools/progress.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace wire::tools {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() { return g_interrupted.load(); }

Progress::Progress(std::string what, long total)
    : what_(std::move(what)), total_(total), tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(long done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  if (!tty_ || (now - last_ < std::chrono::milliseconds(200) && done < total_)) return;
  last_ = now;
  const double el = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? el * (total_ - done) / done : 0;
  const int width = 24, fill = total_ > 0 ? static_cast<int>(width * done / total_) : 0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %ld/%ld  %s  ETA %.0fs   ", what_.c_str(), fill,
               "########################", width - fill, "", done, total_, extra.c_str(), eta);
  std::fflush(stderr);
}

void Progress::clear() {
  if (tty_) std::fprintf(stderr, "\r\033[2K");
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace wire::tools
