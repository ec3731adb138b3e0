#include "apps/progress.hpp"

#include <unistd.h>

namespace meander::app {

std::string with_commas(unsigned long long n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

Progress Progress::for_stderr(Level level) noexcept { return Progress(level, stderr, ::isatty(STDERR_FILENO) == 1); }

void Progress::begin(const std::string& stage, const std::string& unit) {
  if (running_) end();
  stage_ = stage;
  unit_ = unit;
  running_ = true;
  shown_ = false;
  ticks_ = 0;
  start_ = Clock::now();
  last_show_s_ = -1e9;
  if (level_ == Level::verbose) {
    std::fprintf(out_, "meander: %s ...\n", stage_.c_str());
    std::fflush(out_);
    shown_ = true;
    last_show_s_ = 0.0;
  }
}

void Progress::tick() {
  ++ticks_;
  if (level_ == Level::quiet || !running_ || (ticks_ & 255u) != 0) return;
  note(with_commas(ticks_) + " " + unit_);
}

void Progress::note(const std::string& detail, bool force) {
  if (level_ == Level::quiet || !running_) return;
  const double t = elapsed_s();
  if (level_ == Level::normal && t < kShowAfter_s && !shown_) return;
  const double interval = live_ ? kLiveInterval_s : kPlainInterval_s;
  if (!(force && shown_) && t - last_show_s_ < interval) return;
  last_show_s_ = t;
  show(detail);
}

void Progress::show(const std::string& detail) {
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.1f s", elapsed_s());
  const std::string text = "meander: " + stage_ + ": " + detail + ", " + secs;
  if (live_) {
    // \r, the text, then clear to the end of the line (the previous text may be longer).
    std::fprintf(out_, "\r%s\033[K", text.c_str());
    line_open_ = true;
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
  shown_ = true;
}

void Progress::clear_line() {
  if (!line_open_) return;
  std::fprintf(out_, "\r\033[K");
  std::fflush(out_);
  line_open_ = false;
}

void Progress::end(const std::string& summary) {
  if (!running_) return;
  running_ = false;
  clear_line();
  if (level_ == Level::quiet) return;
  const double t = elapsed_s();
  if (!shown_ && !(level_ == Level::normal && t >= kShowAfter_s)) return;
  std::fprintf(out_, "meander: %s: done in %.1f s%s%s%s\n", stage_.c_str(), t, summary.empty() ? "" : " (",
               summary.c_str(), summary.empty() ? "" : ")");
  std::fflush(out_);
}

CancelChecker Progress::ticker() {
  return [this] {
    tick();
    return false;
  };
}

}  // namespace meander::app
