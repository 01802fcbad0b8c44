#pragma once
// The daemons' log: one line per event, prefixed with seconds since the process started, so
// that the logs of several robots of one run line up when read side by side.

#include <chrono>
#include <cstdio>
#include <mutex>
#include <ostream>
#include <string_view>

namespace dodge::agent {

class TimedLog {
 public:
  explicit TimedLog(std::ostream& out) : out_(&out), start_(std::chrono::steady_clock::now()) {}

  void line(std::string_view text) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char stamp[24];
    std::snprintf(stamp, sizeof stamp, "[%9.3f] ", t);
    std::lock_guard lock(mutex_);
    *out_ << stamp << text << '\n' << std::flush;
  }

 private:
  std::ostream* out_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace dodge::agent
