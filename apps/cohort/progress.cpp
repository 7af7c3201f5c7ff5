#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cohort::cli {
namespace {

// Columns of the terminal on stderr (80 when it cannot say).
int terminal_width() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 80;
}

std::string duration_text(double s) {
  char buffer[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) {
    std::snprintf(buffer, sizeof buffer, s < 10 ? "%.1f s" : "%.0f s", s);
  } else if (s < 3600) {
    std::snprintf(buffer, sizeof buffer, "%d min %02d s", static_cast<int>(s) / 60,
                  static_cast<int>(s) % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%d h %02d min", static_cast<int>(s) / 3600,
                  static_cast<int>(s) % 3600 / 60);
  }
  return buffer;
}

std::string rate_text(double per_second) {
  char buffer[32];
  if (per_second >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.1fM", per_second / 1e6);
  } else if (per_second >= 1e4) {
    std::snprintf(buffer, sizeof buffer, "%.0fk", per_second / 1e3);
  } else if (per_second >= 1e3) {
    std::snprintf(buffer, sizeof buffer, "%.1fk", per_second / 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.0f", per_second);
  }
  return buffer;
}

// "step 1200/12000 (10%)  t 60.0/600 s  8.5k steps/s  ETA 1 min 02 s", cut to `width` - 1.
std::string progress_line(std::int64_t step, std::int64_t total, double t, double duration,
                          double rate, int width) {
  char head[96];
  const double percent = total > 0 ? 100.0 * static_cast<double>(step) / total : 0.0;
  std::snprintf(head, sizeof head, "step %lld/%lld (%.0f%%)  t %.1f/%g s  ",
                static_cast<long long>(step), static_cast<long long>(total), percent, t, duration);
  std::string text = head;
  text += rate_text(rate) + " steps/s  ETA ";
  text += rate > 0 ? duration_text(static_cast<double>(total - step) / rate) : "?";
  const auto room = static_cast<std::size_t>(width > 1 ? width - 1 : 1);
  if (text.size() > room) text.resize(room);  // a wrapped line could not be redrawn in place
  return text;
}

}  // namespace

Progress::Progress(std::int64_t total_steps, double duration, bool quiet)
    : enabled_(!quiet && isatty(STDOUT_FILENO) != 0 && isatty(STDERR_FILENO) != 0),
      total_steps_(total_steps),
      duration_(duration),
      start_(Clock::now()) {
  if (const char* after = std::getenv("COHORT_PROGRESS_AFTER")) {
    char* end = nullptr;
    const double v = std::strtod(after, &end);
    if (end != after && std::isfinite(v) && v >= 0) after_ = v;
  }
  next_ =
      start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(after_));
}

Progress::~Progress() { finish(); }

void Progress::update(std::int64_t step, double t) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  if (now < next_) return;
  next_ = now + std::chrono::milliseconds(100);  // at most ten redraws a second
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(step) / elapsed : 0.0;
  std::string text = progress_line(step, total_steps_, t, duration_, rate, terminal_width());
  const std::size_t length = text.size();
  if (length < last_length_) text.append(last_length_ - length, ' ');  // cover the old line
  last_length_ = length;
  std::fputc('\r', stderr);
  std::fputs(text.c_str(), stderr);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (!drawn_) return;
  std::fputc('\r', stderr);
  std::fputs(std::string(last_length_, ' ').c_str(), stderr);
  std::fputc('\r', stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace cohort::cli
