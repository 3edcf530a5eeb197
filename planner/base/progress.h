#pragma once
// A progress line on stderr: done/total, rate, ETA; rewritten in place on a terminal.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace rcap::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::string tool) : tool_(std::move(tool)), tty_(isatty(2)) {}
  /// Prints a progress line. Off a terminal (CI logs) lines are throttled to one per 10 s unless
  /// `force` (milestones such as a finished trajectory).
  void Print(const std::string& text, bool force = false) {
    const auto now = std::chrono::steady_clock::now();
    if (!tty_ && !force && std::chrono::duration<double>(now - last_).count() < 10.0) return;
    last_ = now;
    std::fprintf(stderr, tty_ ? "\r\033[K[%s] %s" : "[%s] %s\n", tool_.c_str(), text.c_str());
    std::fflush(stderr);
  }
  void Done() {
    if (tty_) std::fprintf(stderr, "\n");
  }
  static std::string Eta(double seconds) {
    char buf[32];
    if (!(seconds >= 0) || seconds > 1e7) return "?";
    std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(seconds) / 60, static_cast<int>(seconds) % 60);
    return buf;
  }

 private:
  std::string tool_;
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace rcap::cli
