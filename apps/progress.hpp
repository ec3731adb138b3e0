#pragma once
/// Progress of long commands (`meander plan`, `meander scan`) on stderr: what a pilot sees
/// while a search runs. Stdout keeps the results; stderr gets, for work that lasts over about
/// a second, a live line on a terminal ("\r  searching: 48,210 vertices expanded, 3.2 s") or,
/// when stderr is not a terminal, a plain line every few seconds; `--quiet` prints none of it,
/// `--verbose` every stage as it begins and ends with its time. No CAF, no domain state: the
/// search reports through the CancelChecker it polls before every expansion.

#include "domain/search.hpp"

#include <chrono>
#include <cstdio>
#include <string>

namespace meander::app {

class Progress {
 public:
  enum class Level { quiet, normal, verbose };
  using Clock = std::chrono::steady_clock;

  /// `live`: rewrite one line in place (true when `out` is a terminal, see for_stderr()).
  Progress(Level level, std::FILE* out, bool live) noexcept : level_(level), out_(out), live_(live) {}
  /// Progress on stderr, live when stderr is a terminal.
  static Progress for_stderr(Level level) noexcept;
  ~Progress() { clear_line(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// A stage begins ("reading the forecast", "searching (RZA*TVE)"); ends the previous one.
  /// `unit` names what tick() counts ("vertices expanded"; the refinement's "waypoint visits").
  void begin(const std::string& stage, const std::string& unit = "vertices expanded");
  /// Counts one expansion of the running stage and, rate limited, shows the count. Cheap:
  /// the clock is read once every 256 calls.
  void tick();
  /// Shows `detail` for the running stage (rate limited like tick(); `force` shows it now when
  /// the stage has been shown at all).
  void note(const std::string& detail, bool force = false);
  /// Ends the running stage: the live line is cleared; a stage that was shown (it lasted over
  /// the threshold, or --verbose) gets a closing line "stage: done in 3.2 s (summary)".
  void end(const std::string& summary = "");
  /// A CancelChecker that never cancels and ticks this progress: give it to solve() or
  /// scan_departures(). The Progress must outlive the search.
  CancelChecker ticker();

  /// Seconds a stage runs before it is shown at the normal level.
  static constexpr double kShowAfter_s = 1.0;
  /// Least interval between two updates: on a terminal, and when writing plain lines.
  static constexpr double kLiveInterval_s = 0.25;
  static constexpr double kPlainInterval_s = 5.0;

  unsigned long long ticks() const noexcept { return ticks_; }

 private:
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void show(const std::string& detail);
  void clear_line();

  Level level_;
  std::FILE* out_;
  bool live_;
  std::string stage_;
  std::string unit_ = "vertices expanded";
  bool running_ = false;
  bool shown_ = false;        ///< the stage has written something
  bool line_open_ = false;    ///< a live line is on the terminal without its newline
  Clock::time_point start_{};
  double last_show_s_ = -1e9;
  unsigned long long ticks_ = 0;
};

/// "48,210": thousands separated by commas.
std::string with_commas(unsigned long long n);

}  // namespace meander::app
