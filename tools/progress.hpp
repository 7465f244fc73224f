// A one-line progress display for long jobs (on a terminal), and Ctrl-C that
// ends them cleanly: the job checks interrupted() and writes what it has.
#pragma once

#include <chrono>
#include <string>

namespace wire::tools {

class Progress {
 public:
  Progress(std::string what, long total);
  // `done` units finished; `extra` is appended (e.g. "1234 steps/s").
  void update(long done, const std::string& extra = "");
  void clear();  // erases the line, so a message printed next stands alone
  void finish();

 private:
  std::string what_;
  long total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

// Thrown by a job to stop after Ctrl-C once what is done is written.
struct Interrupted {};

// Installs SIGINT/SIGTERM handlers that only set a flag.
void install_interrupt_handler();
bool interrupted();

}  // namespace wire::tools
