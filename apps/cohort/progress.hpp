#pragma once
// Progress of a long run on the terminal: steps, simulated time, steps per second and the time
// left, redrawn in place on stderr. Shown only when both stdout and stderr are terminals, not
// with --quiet, and only once the run has taken longer than about a second
// ($COHORT_PROGRESS_AFTER seconds, for the tests). The library knows nothing of it: the CLI's
// step loop calls update() after each Simulation::step().

#include <chrono>
#include <cstdint>

namespace cohort::cli {

class Progress {
 public:
  // total_steps and duration (s) are what the run will take unless it stops early.
  Progress(std::int64_t total_steps, double duration, bool quiet);
  ~Progress();  // clears the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // After each step: cheap (a clock read) until the next redraw is due.
  void update(std::int64_t step, double t);
  // Clears the progress line (if one was drawn); idempotent.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_ = false;
  bool drawn_ = false;
  std::int64_t total_steps_ = 0;
  double duration_ = 0.0;
  double after_ = 1.0;  // s of wall time before the first draw
  Clock::time_point start_;
  Clock::time_point next_;  // next redraw
  std::size_t last_length_ = 0;
};

}  // namespace cohort::cli
