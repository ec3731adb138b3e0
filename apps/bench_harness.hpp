#pragma once
/// The timing harness the `meander bench` commands share (apps only: the domain has no clock).
/// Wall times are steady-clock seconds; a benchmark reports the best of N runs.

#include <algorithm>
#include <chrono>

namespace meander::app {

using BenchClock = std::chrono::steady_clock;

/// Seconds from `t0` to now.
inline double seconds_since(BenchClock::time_point t0) {
  return std::chrono::duration<double>(BenchClock::now() - t0).count();
}

/// The least of the wall times added to it (seconds); `measured()` is false until one is.
struct BestTime {
  double s = 1e300;
  void add(double seconds) { s = std::min(s, seconds); }
  bool measured() const { return s < 1e300; }
};

/// Runs `run()` `reps` times (at least once) and returns the best wall time in seconds.
template <class F>
double best_of(int reps, F&& run) {
  BestTime best;
  for (int i = 0; i < std::max(1, reps); ++i) {
    const auto t0 = BenchClock::now();
    run();
    best.add(seconds_since(t0));
  }
  return best.s;
}

}  // namespace meander::app
