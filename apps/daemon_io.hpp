#pragma once
/// Pure pieces of `meander daemon` (no threads, no sockets, no actor runtime), kept apart so
/// tests can check them: telemetry line parsing, line framing, the status.json document and
/// its reading back on restart, and the daemon's log. docs/daemon.md describes the formats.

#include "config/mission_config.hpp"
#include "config/problem_builder.hpp"
#include "domain/geo_mapping.hpp"

#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace meander::daemon {

// ---------------------------------------------------------------------------------------------
// Telemetry

/// One telemetry line, converted to the planning frame.
struct TelemetryRecord {
  double time = 0.0;                 ///< planning time units after the mission origin
  std::optional<Vec2> position;      ///< planning frame (metres about the origin when geographic)
  std::optional<double> battery_wh;  ///< energy left in the battery, Wh (>= 0)
};

/// Parses one JSON telemetry line: an object with
/// - "time": a UTC ISO 8601 text (geographic missions only) or a number of planning time units
///   after the mission origin (seconds after mission.departure_time for geographic missions);
///   required;
/// - a position, optional: "lon"/"lat" (degrees, geographic missions) or "x"/"y" (planning frame);
/// - "battery_wh", optional, >= 0;
/// and nothing else. At least one of position and battery must be present. Returns the reason
/// when the line cannot be used (naming the key), nothing on success. `frame` is
/// geo_frame(mission): a null mapping means a planar mission. Total: never throws, whatever
/// the line holds (numbers that overflow a double, deep nesting, invalid UTF-8, ...).
std::optional<std::string> parse_telemetry_line(const std::string& line, const GeoFrame& frame,
                                                TelemetryRecord& out);

/// Whether a line holds nothing but white space (skipped without a message).
bool is_blank(const std::string& line);

/// Splits a byte stream into lines ('\n', an optional '\r' before it is dropped). A line longer
/// than `max_line_bytes` is reported once as too long and discarded up to its end.
class LineBuffer {
 public:
  explicit LineBuffer(std::size_t max_line_bytes = 65536) : max_(max_line_bytes) {}
  /// Appends bytes; complete lines are appended to `lines`, and one "too long" note per
  /// oversized line to `errors`.
  void feed(const char* data, std::size_t size, std::vector<std::string>& lines,
            std::vector<std::string>& errors);
  /// The unterminated rest (a writer closed without a final newline); clears it.
  std::string take_rest();
  bool empty() const noexcept { return pending_.empty() && !discarding_; }

 private:
  std::size_t max_;
  std::string pending_;
  bool discarding_ = false;
};

// ---------------------------------------------------------------------------------------------
// status.json

/// Everything status.json reports. Times are wall-clock UTC (unix seconds) unless named
/// `*_time` (planning time units).
struct DaemonStatus {
  long pid = 0;
  std::string state;              ///< starting, waiting_for_forecast, ..., stopping, stopped (failed: final_status_json)
  std::string config_path;
  double started_unix_s = 0.0;
  std::string telemetry;          ///< "fifo /path" or "tcp 127.0.0.1:PORT"

  bool geographic = false;
  double epoch_unix_s = 0.0;      ///< planning time 0 (geographic missions)

  struct Forecast {
    std::string label;
    std::vector<std::string> files;  ///< the files dropped for it (a restart loads them again)
    std::uint64_t version = 0;
    double loaded_unix_s = 0.0;
    /// The rest of the runtime's ForecastId: run (issue) time and the times covered, unix
    /// seconds; NaN when unknown (analytic fields).
    double run_unix_s = std::numeric_limits<double>::quiet_NaN();
    double coverage_begin_unix_s = std::numeric_limits<double>::quiet_NaN();
    double coverage_end_unix_s = std::numeric_limits<double>::quiet_NaN();
    /// Who made it (ForecastId::provider: cleaned, bounded); empty when the files name nobody.
    std::string provider = {};
    std::vector<std::string> warnings = {};  ///< the reader's warnings (ForecastId::warnings)
  };
  std::optional<Forecast> last_forecast;  ///< the last forecast loaded (not rejected)
  /// A forecast whose run (issue) time is older than this, in hours, is stale: status.json's
  /// last_forecast says `stale: true` (daemon.stale_forecast_h; 0: never).
  double stale_forecast_h = 48.0;
  struct Rejected {
    std::string label, message;
    double at_unix_s = 0.0;
  };
  std::optional<Rejected> last_rejected;

  struct Plan {
    double published_unix_s = 0.0;
    std::string status;            ///< found, no_route, invalid_start, ...
    std::string message;
    std::uint64_t forecast_version = 0;
    std::string forecast_label;    ///< the forecast's label (file name), "" when unknown
    /// The forecast's run (issue) time, unix seconds; NaN when unknown. With published_unix_s,
    /// the forecast's age when the plan was made.
    double forecast_run_unix_s = std::numeric_limits<double>::quiet_NaN();
    double depart_time = 0.0;
    double arrival_min_time = 0.0, arrival_max_time = 0.0;  ///< infinite unless found
    std::size_t waypoints = 0;
    bool to_fallback = false;
    Vec2 goal{0.0, 0.0};
    bool written = false;          ///< the route files were written for it
  };
  std::optional<Plan> last_plan;        ///< the last plan event, whatever its status
  std::optional<Plan> last_good_plan;   ///< the last found plan (the one on disk)

  struct Fix {
    double time = 0.0;
    Vec2 position{0.0, 0.0};
  };
  std::optional<Fix> position;
  struct Battery {
    double time = 0.0;
    double remaining_wh = 0.0;
  };
  std::optional<Battery> battery;
  bool has_energy = false;
  double energy_remaining_wh = 0.0, energy_needed_wh = 0.0, energy_margin_wh = 0.0;
  bool energy_sufficient = false;
  bool fallback_active = false;
  Vec2 fallback_goal{0.0, 0.0};

  /// PlannerRuntime::counters(), copied field by field.
  std::map<std::string, std::uint64_t> runtime_counters;
  bool busy = false;
  /// The daemon's own: telemetry_lines, telemetry_rejected, forecast_files, plans_written, reloads.
  std::map<std::string, std::uint64_t> daemon_counters;

  std::optional<std::string> last_error;
  double last_error_unix_s = 0.0;
  /// The last output (a plan file, status.json, the log) that could not be written:
  /// "<path>: <errno text>" and when. Counted in daemon_counters output_write_failures and
  /// log_write_failures.
  std::optional<std::string> last_output_error;
  double last_output_error_unix_s = 0.0;

  /// Why the daemon is not running (state stopped or failed): the exit code it left with and
  /// the reason; unset while it runs.
  struct Exit {
    int code = 0;
    std::string reason;
    double at_unix_s = 0.0;
  };
  std::optional<Exit> exit;
};

/// The status.json text (one JSON object; docs/daemon.md lists the keys). `now_unix_s` dates
/// it and gives plan_age_s (now minus the last found plan's publication; null before one).
/// For geographic missions planning times are also written as UTC (`*_utc`) and positions as
/// lon/lat.
std::string status_json(const DaemonStatus& s, double now_unix_s, const GeoFrame& frame);

/// status.json for a daemon that is not running, written over the previous file's text
/// `previous` without losing what a restart resumes from: when `previous` is a JSON object its
/// keys are kept and `pid`, `state`, `updated_utc`, `updated_unix_s`, `exit` ({code, reason,
/// at_utc}) and, when `state` is "failed", `last_error` (message: the reason) are replaced; otherwise (no file, a
/// damaged one) a document with just those keys. For a fatal error at start (state "failed")
/// and the stop watchdog. Total: never throws for any `previous`.
std::string final_status_json(const std::string& previous, long pid, const std::string& state,
                              int exit_code, const std::string& reason, double now_unix_s);

/// What a restart carries on from: the previous status.json, read back.
struct ResumeState {
  std::vector<std::string> forecast_files;   ///< the last loaded forecast's files
  std::optional<DaemonStatus::Fix> position;  ///< planning frame of the current mission
  std::optional<DaemonStatus::Battery> battery;
  bool fallback_active = false;
  Vec2 fallback_goal{0.0, 0.0};               ///< planning frame, when fallback_active
};

/// Reads a status.json written by status_json. Geographic positions and times are read from
/// their lon/lat and UTC fields and converted with `frame`, so a restart with a moved mission
/// origin still resumes at the right place. Returns the reason when the text cannot be used.
/// Total: never throws, whatever the file holds.
std::optional<std::string> parse_resume_state(const std::string& json_text, const GeoFrame& frame,
                                              ResumeState& out);

// ---------------------------------------------------------------------------------------------
// Log

/// Timestamped log lines "2024-06-01T12:00:00Z meander-daemon[pid] LEVEL event: text" to a
/// file (appended; reopen() after rotation) or stderr. Messages with a rate-limit key are
/// limited to `burst` per minute per key; the number suppressed is reported with the next one
/// let through. Each line is one write(2) on an O_APPEND descriptor, unbuffered: a line that
/// cannot be written (a full disk, EIO) is counted, never kept to come out later, and never
/// throws; while the log file fails, a note goes to stderr (at most one a minute). Not
/// thread-safe, except that lines without a rate-limit key may be written from another thread
/// (the stop watchdog) while the main thread logs.
class Log {
 public:
  Log() = default;
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;
  /// Opens `path` for appending ("" : stderr). Throws std::runtime_error naming the file.
  void open(const std::string& path);
  void reopen() { open(path_); }
  /// Reopens the file when it was deleted under the daemon (its folder removed, say): lines
  /// written to an unlinked file reach nobody. Quiet when the reopen fails (tried again on the
  /// next call). Cheap (one fstat); call it every heartbeat.
  void check();
  void info(const std::string& event, const std::string& text, const std::string& rate_key = "");
  void warn(const std::string& event, const std::string& text, const std::string& rate_key = "");
  void error(const std::string& event, const std::string& text, const std::string& rate_key = "");
  void set_burst(int per_minute) { burst_ = per_minute; }
  const std::string& path() const noexcept { return path_; }
  /// Whether lines go to a file rather than stderr.
  bool to_file() const noexcept { return fd_ >= 0 && fd_ != 2; }
  /// Lines that could not be written since open() was first called, and the last reason
  /// ("<path>: <errno text>"; "" before a failure).
  std::uint64_t write_failures() const noexcept { return failures_; }
  const std::string& last_failure() const noexcept { return last_failure_; }

 private:
  void write(const char* level, const std::string& event, const std::string& text,
             const std::string& rate_key);
  std::string path_;
  int fd_ = -1;  ///< the file, 2 for stderr, -1 before open (stderr)
  int burst_ = 10;
  struct Window {
    double start_s = 0.0;
    int count = 0;
    int suppressed = 0;
  };
  std::map<std::string, Window> windows_;
  std::uint64_t failures_ = 0;
  std::string last_failure_;
  double last_stderr_note_s_ = -1e300;
};

/// Wall-clock now, seconds since 1970-01-01T00:00:00Z.
double now_unix_s();

}  // namespace meander::daemon
