// `meander daemon`: the onboard loop. One thread polls the signal descriptor, the forecast
// folder watch and the telemetry source, feeds PlannerRuntime, drains its events and writes
// plans and status.json atomically. docs/daemon.md is the operator's description.
#include "actors/runtime.hpp"
#include "apps/commands.hpp"
#include "apps/daemon_inputs.hpp"
#include "apps/daemon_io.hpp"
#include "apps/plan_session.hpp"
#include "apps/report.hpp"
#include "config/daemon_config.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/problem_builder.hpp"
#include "domain/utc_time.hpp"


#include <poll.h>
#include <signal.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace meander::app {

namespace {

namespace fs = std::filesystem;
using daemon::DaemonStatus;
using daemon::Log;
using daemon::now_unix_s;

/// Both configuration halves of one file, validated.
struct Loaded {
  MissionConfig mission;
  DaemonConfig daemon;
};

/// Reads and validates the mission and daemon sections; the reason (naming file and key) on
/// failure.
std::optional<std::string> load_all(const std::string& path, bool create_dirs, Loaded& out) {
  try {
    out.mission = load_mission_config(path);
    out.daemon = load_daemon_config(path);
    prepare_daemon_paths(out.daemon, create_dirs);
  } catch (const ConfigError& e) {
    return std::string(e.what());
  } catch (const std::invalid_argument& e) {  // e.g. an invalid mapping origin
    return path + ": " + e.what();
  }
  return std::nullopt;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Seconds the shutdown may take before the daemon gives up on a clean stop.
constexpr int kStopWatchdogS = 5;

const char* exit_meaning(int code) {
  return code == kExitBadInput ? "bad configuration" : "an input or output cannot be used";
}

/// Tries to take the output folder's lock (`<dir>/.daemon.lock`, flock): the descriptor, or -1
/// with the reason in `why` ("another meander daemon (pid N) is using this output folder", or
/// the system error).
int take_lock(const std::string& dir, std::string& why) {
  const std::string lock_path = (fs::path(dir) / ".daemon.lock").string();
  const int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    why = lock_path + ": " + std::strerror(errno);
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    char buf[32] = {0};
    if (pread(fd, buf, sizeof buf - 1, 0) > 0) holder = std::string(" (pid ") + std::strtok(buf, "\n") + ")";
    close(fd);
    why = dir + ": another meander daemon" + holder + " is using this output folder" +
          (err == EWOULDBLOCK ? std::string() : std::string(": ") + std::strerror(err));
    return -1;
  }
  return fd;
}

/// Reports a fatal error and returns `code`: one line on stderr and the same line in the log
/// (`log` when open, else the file `log_path` when one is configured and can be opened), and
/// status.json in `output_dir` rewritten with `state` (final_status_json: what a restart
/// resumes from is kept) -- only when this process holds the folder's lock (`lock_fd`) or can
/// take it now, so another running daemon's status.json is never touched. `output_dir` ""
/// leaves status.json alone. Called from the main thread, and from the stop watchdog (lines
/// without a rate-limit key only, see daemon::Log).
int report_fatal(Log* log, const std::string& log_path, const std::string& output_dir, int lock_fd,
                 const char* event, const std::string& message, int code, const char* state = "failed") {
  const std::string line =
      message + "; exiting with " + std::to_string(code) + " (" + exit_meaning(code) + ")";
  Log own;
  if (log == nullptr && !log_path.empty()) {
    try {
      own.open(log_path);
      log = &own;
    } catch (const std::exception&) {
      // a log that cannot be opened: stderr only
    }
  }
  // A log on stderr carries the line itself; a log file gets it besides stderr.
  if (log == nullptr || log->to_file()) std::fprintf(stderr, "meander daemon: %s: %s\n", event, line.c_str());
  if (log != nullptr) log->error(event, line);
  auto note = [&](const std::string& text) {
    if (log != nullptr) log->warn("status_not_written", text);
    if (log == nullptr || log->to_file()) std::fprintf(stderr, "meander daemon: status_not_written: %s\n", text.c_str());
  };
  struct stat st {};
  if (output_dir.empty() || stat(output_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return code;
  int fd = lock_fd;
  if (fd < 0) {
    std::string why;
    fd = take_lock(output_dir, why);
    if (fd < 0) {
      note((fs::path(output_dir) / "status.json").string() + " left as it is: " + why);
      return code;
    }
  }
  const std::string path = (fs::path(output_dir) / "status.json").string();
  try {
    write_file_atomic(path, daemon::final_status_json(read_file(path), static_cast<long>(getpid()), state,
                                                      code, message, now_unix_s()));
  } catch (const std::exception& e) {
    note(e.what());
  }
  if (fd != lock_fd) close(fd);
  return code;
}

class Daemon : private SessionListener {
 public:
  Daemon(std::string config_path, Loaded loaded, int signal_fd)
      : config_path_(std::move(config_path)),
        mission_(std::move(loaded.mission)),
        config_(std::move(loaded.daemon)),
        signal_fd_(signal_fd) {}

  /// Runs until SIGTERM/SIGINT. Returns the exit code.
  int run();
  /// report_fatal with what this daemon knows (its log, output folder, lock).
  int fatal(int code, const std::string& message, bool log_open = true, bool touch_status = true) {
    return report_fatal(log_open ? &log_ : nullptr, "", touch_status ? config_.output_dir : std::string(),
                        lock_fd_, "start_failed", message, code);
  }

 private:
  // set-up
  void start_runtime();
  void resume_or_start();
  /// Opens the log, takes the output folder's lock, opens the inputs, spawns the runtime and
  /// resumes; the exit code when it cannot.
  std::optional<int> start();
  std::optional<int> start_locked();
  /// Takes the lock; the reason when another daemon holds it (or it cannot be opened).
  std::optional<std::string> lock_output_dir();
  /// The output folder is a folder: recreated (and locked again) when it vanished; false, with
  /// one log line when the problem starts and one when it ends, when something else is there.
  bool ensure_output_dir();
  /// A write into the output folder failed: logged (rate-limited) and counted in status.json.
  void output_failed(const char* event, const std::string& what);
  /// Seconds between retries of a failed status.json or plan write.
  double retry_s() const { return std::min(config_.heartbeat_s, 1.0); }
  /// Writes the last found plan again when it is not on disk (its write failed, or the folder
  /// was lost), at most every retry_s().
  void retry_plan();
  DaemonStatus::Plan plan_status(const PublishedPlan& pp) const;
  /// Removes `<file>.tmp.<pid>` files an interrupted atomic write (kill -9, power loss) left in
  /// the output folder. Only this daemon writes there (it holds the lock), so any is stale.
  void remove_stale_temporaries();
  /// One turn of the loop: waits for a signal, a forecast or telemetry (at most poll_ms) and
  /// handles what came, then the runtime's events.
  void poll_once();
  /// A bounded, clean stop: the runtime stops (a watchdog ends the process if it hangs) and
  /// plans that finished before it are written.
  void shutdown();
  // inputs
  /// Hands a forecast file to the runtime (or rejects it here: an analytic file that does not
  /// parse, netCDF on a planar mission). True when the runtime got it.
  bool submit_forecast(const std::string& path, const char* why);
  /// Hands netCDF files to the runtime as one forecast (a series joined in time), labelled by
  /// the last (newest) file's name; `alone` marks the retry of a file without its series;
  /// `unit`: how many of the last files are the new file's own forecast (2: a u-file and its
  /// v-file), retried together when the series is rejected.
  void submit_files(std::vector<std::string> files, const std::string& why, bool alone = false,
                    std::size_t unit = 1);
  /// The files a new netCDF file `path` is read with: the current series' files still there
  /// (whole files and u/v pairs, the newest series_max_files - 1 of them) and the new file's
  /// own forecast (the file, or it and its partner from unpaired_), `path` last; `unit` says
  /// how many of the last files that is. False when `path` holds one velocity component whose
  /// partner has not arrived: it is kept in unpaired_ and not submitted.
  bool series_with(const std::string& path, std::vector<std::string>& files, std::size_t& unit);
  /// At start: the next of start_candidates_ (newest first), until the runtime has one.
  void submit_next_start_candidate();
  void handle_line(const std::string& line);
  void send_position(double time, const Vec2& p);
  void send_battery(double time, double wh);
  void reload();
  // outputs
  void drain_events() { session_->drain(*this); }
  // what the daemon does on the session's events (SessionListener)
  void forecast_loaded(const RuntimeEvent& e) override;
  void forecast_rejected(const RuntimeEvent& e) override;
  void fallback_triggered(const RuntimeEvent& e) override;
  void plan(const PublishedPlan& p) override;
  void stamp(const PublishedPlan& p, PublicationStamp& s);
  void sync_energy();
  PlannerRuntime& runtime() { return session_->runtime(); }
  void note_error(const std::string& event, const std::string& message, const std::string& rate_key = "");
  void write_status(bool force);
  void refresh_counters();
  void count(const char* name) { ++status_.daemon_counters[name]; }

  std::string config_path_;
  MissionConfig mission_;
  DaemonConfig config_;
  GeoFrame frame_;
  int signal_fd_;
  Log log_;
  std::unique_ptr<PlanSession> session_;
  std::unique_ptr<daemon::ForecastWatcher> watcher_;
  std::unique_ptr<daemon::TelemetryInput> telemetry_;

  DaemonStatus status_;
  bool dirty_ = true;
  double last_status_write_ = 0.0;
  /// Forecast files handed to the runtime, by label (the file name), until their event says
  /// how they went: the file a restart loads again.
  struct Pending {
    std::vector<std::string> files;  ///< what the runtime reads (a netCDF series; or the one file)
    bool alone = false;              ///< the newest file retried without its series
    std::size_t unit = 1;            ///< the last files that are the new forecast (2: a u/v pair)
  };
  std::map<std::string, Pending> submitted_;  ///< label (newest file name) -> what was sent
  std::map<std::string, daemon::FileStamp> submitted_stamps_;
  std::string last_good_path_;  ///< the (newest) file of the last forecast loaded
  /// The netCDF files of the last forecast loaded, oldest run first: a new file is joined with
  /// them (DaemonConfig::series_max_files). Empty before one, or after an analytic forecast.
  std::vector<std::string> series_;
  /// netCDF files holding one velocity component (a u-file, or a v-file) whose partner of the
  /// same times has not arrived, oldest first: read with it when it does (series_with).
  std::vector<std::string> unpaired_;
  /// At start, the forecast files newer than the resumed one (all of them on a first start),
  /// newest first and not yet tried: while the one being tried (start_trying_, a label) is
  /// rejected, the next is, so a corrupt file that arrived while the daemon was down does not
  /// hide the good one before it. Cleared when one loads, a new file arrives or on SIGHUP.
  std::vector<std::string> start_candidates_;
  std::string start_trying_;
  std::string start_waited_;  ///< the start candidate just kept waiting for its u/v partner
  bool tried_any_start_candidate_ = false;
  bool stop_requested_ = false;
  std::string stop_reason_;
  int lock_fd_ = -1;  ///< output_dir/.daemon.lock, flock'ed while running

  // Output trouble (a full disk, a read-only or vanished folder): retried, never fatal.
  double status_retry_at_ = 0.0;        ///< no status.json attempt before this (after a failure)
  std::uint64_t status_failures_ = 0;   ///< failed status.json writes since the last good one
  bool plan_pending_ = false;           ///< the last found plan is not on disk
  double plan_retry_at_ = 0.0;
  std::uint64_t plan_failures_ = 0;     ///< failed writes of the pending plan
  std::uint64_t last_written_number_ = 0;  ///< plan_number of the last plan on disk
  std::uint64_t republish_number_ = 0;  ///< the number a rewrite keeps (0: a plan never written)
  bool rewriting_ = false;              ///< stamp() is numbering a rewrite
  std::string output_dir_problem_;      ///< what is wrong with the folder, "" when nothing
  std::uint64_t log_failures_seen_ = 0;
};

// ---------------------------------------------------------------------------------------------

void Daemon::start_runtime() {
  frame_ = geo_frame(mission_);
  SessionOutputs outputs;
  outputs.dir = config_.output_dir;
  outputs.stamp = [this](const PublishedPlan& p, PublicationStamp& s) { stamp(p, s); };
  session_ = std::make_unique<PlanSession>(mission_, std::move(outputs));
  status_.geographic = frame_.mapping != nullptr;
  status_.epoch_unix_s = frame_.epoch_unix_s;
}

bool Daemon::submit_forecast(const std::string& path, const char* why) {
  const auto stamp = daemon::stamp_of(path);
  if (!stamp) {
    log_.warn("forecast_skipped", path + ": gone or not a regular file by the time it was read");
    return false;
  }
  const auto prev = submitted_stamps_.find(path);
  if (prev != submitted_stamps_.end() && prev->second == *stamp) return false;  // a second close, same file
  submitted_stamps_[path] = *stamp;
  count("forecast_files");
  const std::string name = fs::path(path).filename().string();
  ForecastSource source;
  source.label = name;
  if (is_analytic_forecast_name(name)) {
    try {
      source.analytic = load_analytic_forecast(path, mission_);
    } catch (const ConfigError& e) {
      status_.last_rejected = DaemonStatus::Rejected{name, e.what(), now_unix_s()};
      count("forecasts_rejected_by_daemon");
      note_error("forecast_rejected", std::string(e.what()) + "; the last good plan stays in place");
      return false;
    }
  } else if (!frame_.mapping) {
    const std::string reason = path + ": a netCDF forecast needs a geographic mission (field kind forecast); " +
                            mission_.source + " is planar and takes analytic forecasts (*.field.yaml)";
    status_.last_rejected = DaemonStatus::Rejected{name, reason, now_unix_s()};
    count("forecasts_rejected_by_daemon");
    note_error("forecast_rejected", reason + "; the last good plan stays in place");
    return false;
  } else {
    // Joined in time with the current forecast's files that are still there (newest kept).
    std::vector<std::string> files;
    std::size_t unit = 1;
    if (!series_with(path, files, unit)) return false;
    submit_files(std::move(files), why, false, unit);
    return true;
  }
  log_.info("forecast_submitted", name + " (" + why + ")");
  submitted_[name] = Pending{{path}, false};
  runtime().load_forecast(std::move(source));
  dirty_ = true;
  return true;
}

bool Daemon::series_with(const std::string& path, std::vector<std::string>& files, std::size_t& unit) {
  const auto keep = static_cast<std::size_t>(std::max(config_.series_max_files, 1) - 1);
  std::vector<std::string> earlier, waiting;
  for (const auto& f : series_)
    if (f != path && fs::exists(f)) earlier.push_back(f);
  auto in = [](const std::vector<std::string>& v, const std::string& f) {
    return std::find(v.begin(), v.end(), f) != v.end();
  };
  for (const auto& f : unpaired_)
    if (f != path && fs::exists(f) && !in(earlier, f)) waiting.push_back(f);
  // Which files pair (a u-file with the v-file of its times) is read from their headers.
  std::vector<std::string> candidates = earlier;
  candidates.insert(candidates.end(), waiting.begin(), waiting.end());
  candidates.push_back(path);
  ForecastReadOptions o;
  o.u_var = mission_.field.forecast.u_var;
  o.v_var = mission_.field.forecast.v_var;
  ForecastSeriesGroups groups;
  try {
    groups = group_forecast_series(candidates, o);
  } catch (const std::exception&) {
    // A file that cannot be read (or two candidates for one partner): the series as it
    // is, one file a forecast, and the runtime's reader says what is wrong.
    if (earlier.size() > keep) earlier.erase(earlier.begin(), earlier.end() - static_cast<std::ptrdiff_t>(keep));
    files = std::move(earlier);
    files.push_back(path);
    unit = 1;
    return true;
  }
  if (in(groups.unpaired, path)) {
    unpaired_.erase(std::remove(unpaired_.begin(), unpaired_.end(), path), unpaired_.end());
    unpaired_.push_back(path);
    constexpr std::size_t kMaxUnpaired = 16;
    if (unpaired_.size() > kMaxUnpaired) unpaired_.erase(unpaired_.begin());
    log_.info("forecast_waiting", fs::path(path).filename().string() +
                                      ": holds one velocity component only (u or v): waiting for the file "
                                      "with the other one for the same times; they will be read together");
    dirty_ = true;
    return false;
  }
  std::vector<std::vector<std::string>> before;  // the current series' whole files and pairs
  std::vector<std::string> own{path};
  for (const auto& g : groups.groups) {
    if (in(g, path)) {
      own = g;  // the new file, or a u-file and its v-file: the new file last (the label)
      std::stable_partition(own.begin(), own.end(), [&](const std::string& f) { return f != path; });
    } else if (std::all_of(g.begin(), g.end(), [&](const std::string& f) { return in(earlier, f); })) {
      before.push_back(g);
    }
  }
  if (before.size() > keep) before.erase(before.begin(), before.end() - static_cast<std::ptrdiff_t>(keep));
  files.clear();
  for (const auto& g : before) files.insert(files.end(), g.begin(), g.end());
  files.insert(files.end(), own.begin(), own.end());
  unit = own.size();
  return true;
}

void Daemon::submit_files(std::vector<std::string> files, const std::string& why, bool alone,
                          std::size_t unit) {
  if (files.empty()) return;
  const std::string name = fs::path(files.back()).filename().string();
  std::string with;
  if (files.size() > 1) {
    with = ", joined with";
    for (std::size_t k = 0; k + 1 < files.size(); ++k)
      with += (k ? ", " : " ") + fs::path(files[k]).filename().string();
  }
  log_.info("forecast_submitted", name + " (" + why + with + ")");
  ForecastSource source;
  source.label = name;
  source.files = files;
  submitted_[name] = Pending{std::move(files), alone, unit};
  runtime().load_forecast(std::move(source));
  dirty_ = true;
}

void Daemon::submit_next_start_candidate() {
  start_trying_.clear();
  while (!start_candidates_.empty()) {
    const std::string path = start_candidates_.front();
    start_candidates_.erase(start_candidates_.begin());
    // The newer one may also be waiting for its u/v partner (unpaired_), rather than rejected.
    const char* why = !tried_any_start_candidate_ ? "newest in the forecast folder at start"
                      : !start_waited_.empty() ? "the next newest at start: the newer one waits for its u/v partner"
                                               : "the next newest at start: the newer one was rejected";
    start_waited_.clear();
    if (submit_forecast(path, why)) {
      start_trying_ = fs::path(path).filename().string();
      tried_any_start_candidate_ = true;
      return;
    }
    if (!unpaired_.empty() && unpaired_.back() == path) start_waited_ = path;
    tried_any_start_candidate_ = true;
  }
}

void Daemon::send_position(double time, const Vec2& p) {
  runtime().position_fix(time, p);
  status_.position = DaemonStatus::Fix{time, p};
  dirty_ = true;
}

void Daemon::send_battery(double time, double wh) {
  runtime().battery_reading(time, wh);
  status_.battery = DaemonStatus::Battery{time, wh};
  dirty_ = true;
}

void Daemon::handle_line(const std::string& line) {
  if (daemon::is_blank(line)) return;
  count("telemetry_lines");
  daemon::TelemetryRecord r;
  if (const auto err = daemon::parse_telemetry_line(line, frame_, r)) {
    count("telemetry_rejected");
    std::string shown = line.size() > 200 ? line.substr(0, 200) + "..." : line;
    note_error("telemetry_rejected", *err + " in line: " + shown, "telemetry");
    return;
  }
  if (r.position) {
    if (status_.position && r.time < status_.position->time) {
      count("telemetry_rejected");
      char buf[160];
      std::snprintf(buf, sizeof buf, "time: %.10g is older than the last position fix (%.10g); skipped",
                    r.time, status_.position->time);
      note_error("telemetry_rejected", buf, "telemetry");
      r.position.reset();
    } else {
      send_position(r.time, *r.position);
      char buf[160];
      std::snprintf(buf, sizeof buf, "t=%.10g x=%.10g y=%.10g", r.time, r.position->x(), r.position->y());
      log_.info("position_fix", buf, "position_fix");
    }
  }
  if (r.battery_wh) {
    send_battery(r.time, *r.battery_wh);
    char buf[96];
    std::snprintf(buf, sizeof buf, "t=%.10g remaining %.4g Wh", r.time, *r.battery_wh);
    log_.info("battery_reading", buf, "battery_reading");
  }
}

// ---------------------------------------------------------------------------------------------

void Daemon::note_error(const std::string& event, const std::string& message, const std::string& rate_key) {
  log_.error(event, message, rate_key);
  status_.last_error = event + ": " + message;
  status_.last_error_unix_s = now_unix_s();
  dirty_ = true;
}

void Daemon::sync_energy() {
  const SessionState& st = session_->state();
  if (!st.has_energy) return;
  status_.has_energy = true;
  status_.energy_remaining_wh = st.energy.remaining_wh;
  status_.energy_needed_wh = st.energy.needed_wh;
  status_.energy_margin_wh = st.energy.margin_wh;
  status_.energy_sufficient = st.energy.sufficient;
}

void Daemon::forecast_loaded(const RuntimeEvent& e) {
  dirty_ = true;
  sync_energy();
  DaemonStatus::Forecast f;
  f.label = e.forecast.label;
  f.version = e.forecast.version;
  f.loaded_unix_s = now_unix_s();
  f.run_unix_s = e.forecast.run_unix_s;
  f.coverage_begin_unix_s = e.forecast.coverage_begin_unix_s;
  f.coverage_end_unix_s = e.forecast.coverage_end_unix_s;
  f.provider = e.forecast.provider;
  f.warnings = e.forecast.warnings;
  if (const auto it = submitted_.find(e.forecast.label); it != submitted_.end()) {
    f.files = it->second.files;
    last_good_path_ = it->second.files.back();
    // A netCDF forecast's files are the series the next file joins; an analytic one has none.
    series_ = is_analytic_forecast_name(e.forecast.label) ? std::vector<std::string>{} : it->second.files;
    for (const auto& file : series_)  // a partner that waited is in the forecast now
      unpaired_.erase(std::remove(unpaired_.begin(), unpaired_.end(), file), unpaired_.end());
    submitted_.erase(it);
  }
  status_.last_forecast = f;
  status_.stale_forecast_h = config_.stale_forecast_h;
  std::string run;
  if (std::isfinite(f.run_unix_s)) {
    char age[64];
    std::snprintf(age, sizeof age, " (%.1f h old)", (f.loaded_unix_s - f.run_unix_s) / 3600.0);
    run = ", run " + iso8601_utc(f.run_unix_s) + age;
  }
  log_.info("forecast_loaded", e.forecast.label + " as version " + std::to_string(e.forecast.version) +
                                   (f.provider.empty() ? std::string() : ", from " + f.provider) + run);
  for (const std::string& w : f.warnings) log_.warn("forecast_warning", e.forecast.label + ": " + w);
  if (std::isfinite(f.run_unix_s) && config_.stale_forecast_h > 0.0) {
    const double age_h = (f.loaded_unix_s - f.run_unix_s) / 3600.0;
    if (age_h > config_.stale_forecast_h) {
      char age[128];
      std::snprintf(age, sizeof age, " is %.1f h old (more than daemon.stale_forecast_h, %g h)", age_h,
                    config_.stale_forecast_h);
      log_.warn("forecast_stale", e.forecast.label + ": its run " + iso8601_utc(f.run_unix_s) + age +
                                      "; planning on it anyway: no newer forecast has arrived");
    }
  }
  if (e.forecast.label == start_trying_) {
    start_candidates_.clear();
    start_trying_.clear();
  }
}

void Daemon::forecast_rejected(const RuntimeEvent& e) {
  dirty_ = true;
  sync_energy();
  Pending pending;
  if (const auto it = submitted_.find(e.forecast.label); it != submitted_.end()) {
    pending = std::move(it->second);
    submitted_.erase(it);
  }
  status_.last_rejected = DaemonStatus::Rejected{e.forecast.label, e.message, now_unix_s()};
  note_error("forecast_rejected", e.forecast.label + ": " + e.message + "; the last good plan stays in place");
  // Joined with earlier files, the new one may still be good alone (another product's grid, an
  // earlier file damaged since): it is tried once by itself before it counts as bad.
  if (pending.files.size() > pending.unit && !pending.alone) {
    log_.info("forecast_series", e.forecast.label + " with " + std::to_string(pending.files.size() - pending.unit) +
                                     " earlier file(s) was rejected: trying it alone");
    // Alone: the new file, or the new file with its u/v partner.
    submit_files(std::vector<std::string>(pending.files.end() - static_cast<std::ptrdiff_t>(pending.unit),
                                          pending.files.end()),
                 "alone, after the series was rejected", true, pending.unit);
    return;
  }
  if (!start_trying_.empty() && e.forecast.label == start_trying_) {
    if (!start_candidates_.empty())
      log_.info("forecast_start", e.forecast.label + " was rejected: trying the next newest forecast file, " +
                                      fs::path(start_candidates_.front()).filename().string());
    submit_next_start_candidate();
  }
}

void Daemon::fallback_triggered(const RuntimeEvent& e) {
  dirty_ = true;
  sync_energy();
  status_.fallback_active = true;
  status_.fallback_goal = e.fallback_goal;
  char buf[200];
  std::snprintf(buf, sizeof buf, "energy left %.4g Wh cannot cover the plan (needs %.4g Wh, margin %.4g Wh); diverting to (%.10g, %.10g)",
                e.energy.remaining_wh, e.energy.needed_wh, e.energy.margin_wh,
                e.fallback_goal.x(), e.fallback_goal.y());
  log_.warn("fallback_triggered", buf);
}

void Daemon::stamp(const PublishedPlan&, PublicationStamp& s) {
  // Numbered across the daemon's whole life (reloads rebuild the session).
  s.plan_number = rewriting_ && republish_number_ > 0 ? republish_number_
                                                     : status_.daemon_counters["plans_written"] + 1;
  s.published_unix_s = now_unix_s();
  s.pid = static_cast<long>(getpid());
}

DaemonStatus::Plan Daemon::plan_status(const PublishedPlan& pp) const {
  const RuntimeEvent& e = pp.event;
  DaemonStatus::Plan p;
  p.published_unix_s = now_unix_s();
  p.status = to_string(e.plan.status);
  p.message = e.plan.message;
  p.forecast_version = e.forecast.version;
  p.forecast_label = e.forecast.label;
  p.forecast_run_unix_s = e.forecast.run_unix_s;
  p.depart_time = e.plan.depart_time;
  p.arrival_min_time = e.plan.arrival.lo;
  p.arrival_max_time = e.plan.arrival.hi;
  p.waypoints = e.plan.path.size();
  p.to_fallback = e.to_fallback;
  p.goal = e.goal;
  p.written = pp.written;
  return p;
}

void Daemon::plan(const PublishedPlan& pp) {
  dirty_ = true;
  sync_energy();
  const RuntimeEvent& e = pp.event;
  const DaemonStatus::Plan p = plan_status(pp);
  if (pp.written) {
    count("plans_written");
    status_.last_good_plan = p;
    last_written_number_ = status_.daemon_counters["plans_written"];
    plan_pending_ = false;
    plan_failures_ = 0;
  } else if (!pp.write_error.empty()) {
    // The previous plan's files stay whole (write_plan_outputs is all or nothing); this one
    // is written by retry_plan once the folder takes it, unless a newer plan comes first.
    output_failed("plan_not_written", pp.write_error + "; the previous plan's files stay in place, retrying");
    plan_pending_ = true;
    republish_number_ = 0;
    plan_retry_at_ = now_unix_s() + retry_s();
    ++plan_failures_;
  }
  status_.last_plan = p;
  // A geographic mission's log speaks UTC (and the travel time in hours); a planar one its units.
  std::string when;
  if (frame_.mapping) {
    when = "departing " + iso8601_utc(frame_.epoch_unix_s + p.depart_time);
    if (std::isfinite(p.arrival_min_time) && std::isfinite(p.arrival_max_time)) {
      char travel[64];
      std::snprintf(travel, sizeof travel, " (%.2f .. %.2f h)", (p.arrival_min_time - p.depart_time) / 3600.0,
                    (p.arrival_max_time - p.depart_time) / 3600.0);
      when += ", arriving " + iso8601_utc(frame_.epoch_unix_s + p.arrival_min_time) + " .. " +
              iso8601_utc(frame_.epoch_unix_s + p.arrival_max_time) + travel;
    }
  } else {
    char t[96];
    std::snprintf(t, sizeof t, "departing %.10g, arrival [%.10g, %.10g]", p.depart_time, p.arrival_min_time,
                  p.arrival_max_time);
    when = t;
  }
  char buf[400];
  std::snprintf(buf, sizeof buf, "%s on forecast version %llu, %s, %zu waypoints%s%s", p.status.c_str(),
                static_cast<unsigned long long>(p.forecast_version), when.c_str(), p.waypoints,
                p.to_fallback ? ", to the fallback goal" : "", p.written ? "; written" : "; files kept");
  // The refinement (issue 14): the refined arrival against the graph route's, and its time.
  const std::string refined =
      e.plan.refinement ? "; refined: " + refinement_text(e.plan, frame_.mapping ? &frame_ : nullptr) : "";
  if (e.plan.status == SearchStatus::found)
    log_.info("plan", (p.written ? "plan " + std::to_string(status_.daemon_counters["plans_written"]) + ": " : std::string()) + buf + refined);
  else
    log_.warn("plan", std::string(buf) + (p.message.empty() ? "" : ": " + p.message));
}

void Daemon::refresh_counters() {
  if (log_.write_failures() != log_failures_seen_) {
    log_failures_seen_ = log_.write_failures();
    status_.daemon_counters["log_write_failures"] = log_failures_seen_;
    status_.last_output_error = "log: " + log_.last_failure();
    status_.last_output_error_unix_s = now_unix_s();
    dirty_ = true;
  }
  const RuntimeCounters c = runtime().counters();
  auto& m = status_.runtime_counters;
  const std::map<std::string, std::uint64_t> now{
      {"forecasts_loaded", c.forecasts_loaded},   {"forecasts_rejected", c.forecasts_rejected},
      {"forecast_version", c.forecast_version},   {"searches_started", c.searches_started},
      {"searches_abandoned", c.searches_abandoned}, {"refinements_abandoned", c.refinements_abandoned},
      {"plans_published", c.plans_published}};
  if (now != m || c.busy != status_.busy) dirty_ = true;
  m = now;
  status_.busy = c.busy;
  if (c.fallback_active && !status_.fallback_active) {
    status_.fallback_active = true;
    dirty_ = true;
  }
  std::string state = status_.state == "stopping" || status_.state == "stopped"
                          ? status_.state
                          : !status_.last_forecast ? (c.busy ? "loading_forecast" : "waiting_for_forecast")
                          : c.busy ? "planning" : "idle";
  if (state != status_.state) dirty_ = true;
  status_.state = state;
}

void Daemon::output_failed(const char* event, const std::string& what) {
  count("output_write_failures");
  const double now = now_unix_s();
  status_.last_output_error = what;
  status_.last_output_error_unix_s = now;
  status_.last_error = std::string(event) + ": " + what;
  status_.last_error_unix_s = now;
  log_.error(event, what, "output_write");
}

void Daemon::write_status(bool force) {
  const double now = now_unix_s();
  if (!force && (now < status_retry_at_ || (!dirty_ && now - last_status_write_ < config_.heartbeat_s))) return;
  try {
    write_file_atomic((fs::path(config_.output_dir) / "status.json").string(),
                      daemon::status_json(status_, now, frame_));
    last_status_write_ = now;
    dirty_ = false;
    status_retry_at_ = 0.0;
    if (status_failures_ > 0)
      log_.info("output_recovered", (fs::path(config_.output_dir) / "status.json").string() + ": written again after " +
                                        std::to_string(status_failures_) + " failed attempt(s)");
    status_failures_ = 0;
  } catch (const std::exception& e) {
    // Retried after retry_s(), not every tick; dirty_ stays set so the retry happens.
    output_failed("status_not_written", e.what());
    ++status_failures_;
    status_retry_at_ = now + retry_s();
  }
}

void Daemon::retry_plan() {
  const double now = now_unix_s();
  if (!plan_pending_ || now < plan_retry_at_) return;
  rewriting_ = true;
  const auto p = session_->rewrite_last_good();
  rewriting_ = false;
  if (!p) {  // no found plan in this session (a reload rebuilt it): nothing to restore
    plan_pending_ = false;
    return;
  }
  dirty_ = true;
  if (!p->written) {
    output_failed("plan_not_written", p->write_error + "; retrying");
    ++plan_failures_;
    plan_retry_at_ = now + retry_s();
    return;
  }
  const bool first_write = republish_number_ == 0;
  count(first_write ? "plans_written" : "plans_rewritten");
  if (first_write) last_written_number_ = status_.daemon_counters["plans_written"];
  DaemonStatus::Plan ps = plan_status(*p);
  ps.published_unix_s = now;
  status_.last_good_plan = ps;
  if (status_.last_plan && status_.last_plan->published_unix_s <= ps.published_unix_s &&
      status_.last_plan->forecast_version == ps.forecast_version && status_.last_plan->depart_time == ps.depart_time)
    status_.last_plan = ps;
  log_.info("output_recovered", "plan " + std::to_string(last_written_number_) + " written to " + config_.output_dir +
                                    (first_write ? "" : " again (the folder had lost it)") + " after " +
                                    std::to_string(plan_failures_) + " failed attempt(s)");
  plan_pending_ = false;
  plan_failures_ = 0;
  republish_number_ = 0;
}

bool Daemon::ensure_output_dir() {
  const std::string& dir = config_.output_dir;
  std::string problem;
  struct stat st {};
  if (stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode))
      problem = dir + ": is not a folder any more (something replaced the output folder); plans and status.json wait until it is one again";
  } else if (errno != ENOENT) {
    problem = dir + ": " + std::strerror(errno);
  } else {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      problem = dir + ": the output folder is gone and cannot be created again: " + ec.message();
    } else {
      std::string why;
      const int fd = take_lock(dir, why);
      if (fd >= 0) {
        const std::string pid_text = std::to_string(getpid()) + "\n";
        if (pwrite(fd, pid_text.data(), pid_text.size(), 0) < 0) { /* the pid is a courtesy */ }
        if (lock_fd_ >= 0) close(lock_fd_);
        lock_fd_ = fd;
        log_.warn("output_dir", dir + ": the output folder was gone; created it again");
      } else {
        log_.error("output_dir", dir + ": the output folder was gone; created it again, but " + why);
      }
      dirty_ = true;  // status.json at once
      if (!plan_pending_ && last_written_number_ > 0) {  // and the plan it held
        plan_pending_ = true;
        republish_number_ = last_written_number_;
        plan_retry_at_ = 0.0;
      }
    }
  }
  if (problem != output_dir_problem_) {
    if (!problem.empty())
      log_.error("output_dir", problem);
    else if (!output_dir_problem_.empty())
      log_.info("output_dir", dir + ": a folder again");
    output_dir_problem_ = problem;
  }
  return problem.empty();
}

// ---------------------------------------------------------------------------------------------

void Daemon::resume_or_start() {
  const std::string status_path = (fs::path(config_.output_dir) / "status.json").string();
  daemon::ResumeState resume;
  bool resumed = false;
  if (fs::exists(status_path)) {
    if (const auto err = daemon::parse_resume_state(read_file(status_path), frame_, resume)) {
      log_.warn("resume", status_path + ": not resuming from it: " + *err);
    } else {
      resumed = true;
    }
  }
  if (resumed) {
    log_.info("resume", "carrying on from " + status_path);
    if (resume.fallback_active) {
      // The battery decision survives a restart: the goal stays the recovery point.
      runtime().set_goal(resume.fallback_goal);
      status_.fallback_active = true;
      status_.fallback_goal = resume.fallback_goal;
      log_.warn("resume", "the battery fallback was active: the goal stays the fallback point");
    }
    if (resume.battery) send_battery(resume.battery->time, resume.battery->remaining_wh);
    if (resume.position) send_position(resume.position->time, resume.position->position);
  }
  // The forecast: the previous one when it is still there, then anything newer in the folder.
  std::optional<daemon::FileStamp> resumed_stamp;
  std::vector<std::string> resumed_files;
  for (const auto& f : resume.forecast_files) {
    if (!fs::exists(f)) {
      log_.warn("resume", "the last forecast '" + f + "' is gone");
      continue;
    }
    const auto s = daemon::stamp_of(f);
    if (s && (!resumed_stamp || s->mtime.tv_sec > resumed_stamp->mtime.tv_sec ||
              (s->mtime.tv_sec == resumed_stamp->mtime.tv_sec && s->mtime.tv_nsec > resumed_stamp->mtime.tv_nsec)))
      resumed_stamp = s;
    resumed_files.push_back(f);
  }
  // The previous forecast again, as the one series it was (an analytic file is one file).
  if (resumed_files.size() == 1 || (!resumed_files.empty() && is_analytic_forecast_name(fs::path(resumed_files.back()).filename().string()))) {
    submit_forecast(resumed_files.back(), "resumed from status.json");
  } else if (!resumed_files.empty()) {
    for (const auto& f : resumed_files)
      if (const auto st = daemon::stamp_of(f)) submitted_stamps_[f] = *st;
    series_ = resumed_files;  // what a new file joins, should this load fail
    submit_files(resumed_files, "resumed from status.json");
  }
  start_candidates_.clear();
  for (const auto& path : watcher_->newest_first()) {
    const auto s = daemon::stamp_of(path);
    const bool newer = !resumed_stamp || (s && (s->mtime.tv_sec > resumed_stamp->mtime.tv_sec ||
                                               (s->mtime.tv_sec == resumed_stamp->mtime.tv_sec &&
                                                s->mtime.tv_nsec > resumed_stamp->mtime.tv_nsec)));
    if (!newer) break;  // newest first: the rest are older still
    start_candidates_.push_back(path);
  }
  submit_next_start_candidate();
}

void Daemon::reload() {
  count("reload_requests");
  log_.info("reload", "SIGHUP: re-reading " + config_path_);
  Loaded next;
  if (const auto err = load_all(config_path_, true, next)) {
    note_error("reload_failed", *err + "; keeping the running configuration");
    return;
  }
  // New inputs first: if they cannot be opened, nothing changes.
  std::unique_ptr<daemon::TelemetryInput> telemetry;
  std::unique_ptr<daemon::ForecastWatcher> watcher;
  try {
    if (next.daemon.telemetry != config_.telemetry)
      telemetry = std::make_unique<daemon::TelemetryInput>(next.daemon.telemetry);
    if (next.daemon.forecast_dir != config_.forecast_dir ||
        next.daemon.forecast_patterns != config_.forecast_patterns || next.daemon.watch != config_.watch)
      watcher = std::make_unique<daemon::ForecastWatcher>(next.daemon);
    if (next.daemon.log_path != config_.log_path) {
      Log probe;
      probe.open(next.daemon.log_path);
    }
  } catch (const std::exception& e) {
    note_error("reload_failed", std::string(e.what()) + "; keeping the running configuration");
    return;
  }
  // Plans of the old runtime still in the queue are real plans: write them before switching.
  session_->stop(*this);
  session_.reset();

  const GeoFrame old_frame = frame_;
  const MissionConfig old_mission = mission_;
  mission_ = std::move(next.mission);
  config_ = std::move(next.daemon);
  if (telemetry) telemetry_ = std::move(telemetry);
  if (watcher) watcher_ = std::move(watcher);
  try {
    log_.open(config_.log_path);
  } catch (const std::exception& e) {
    note_error("reload", e.what());
  }
  try {
    start_runtime();
  } catch (const std::invalid_argument& e) {
    note_error("reload_failed", config_path_ + ": " + e.what() + "; back to the previous mission");
    mission_ = old_mission;
    start_runtime();
  }
  count("reloads");
  const std::vector<std::string> series = series_;
  start_candidates_.clear();
  start_trying_.clear();
  submitted_.clear();
  submitted_stamps_.clear();
  status_.fallback_active = false;  // the battery monitor decides afresh on the replayed reading
  status_.has_energy = false;

  // Replay the vehicle's state in the new frame.
  auto convert_time = [&](double t) { return t + old_frame.epoch_unix_s - frame_.epoch_unix_s; };
  const bool same_kind = (old_frame.mapping != nullptr) == (frame_.mapping != nullptr);
  if (!same_kind) {
    log_.warn("reload", "the mission changed between planar and geographic: the last position and battery reading are dropped");
    status_.position.reset();
    status_.battery.reset();
  }
  if (status_.battery) send_battery(convert_time(status_.battery->time), status_.battery->remaining_wh);
  if (status_.position) {
    Vec2 p = status_.position->position;
    if (frame_.mapping && old_frame.mapping) {
      double lon = 0.0, lat = 0.0, x = 0.0, y = 0.0;
      old_frame.mapping->to_geographic(p.x(), p.y(), lon, lat);
      frame_.mapping->to_planar(lon, lat, x, y);
      p = Vec2(x, y);
    }
    send_position(convert_time(status_.position->time), p);
  }
  if (series.size() > 1)
    submit_files(series, "replanning after SIGHUP");
  else if (!last_good_path_.empty())
    submit_forecast(last_good_path_, "replanning after SIGHUP");
  log_.info("reload", "configuration reloaded; runtime rebuilt");
  dirty_ = true;
}

// ---------------------------------------------------------------------------------------------

int Daemon::run() {
  if (const auto rc = start()) return *rc;
  while (!stop_requested_) {
    try {
      poll_once();
    } catch (const std::exception& e) {
      // Nothing the loop does should throw; should something, the daemon carries on.
      note_error("internal_error", e.what(), "internal_error");
      std::this_thread::sleep_for(std::chrono::milliseconds(config_.poll_ms));
    }
  }
  shutdown();
  return kExitOk;
}

std::optional<std::string> Daemon::lock_output_dir() {
  // One daemon per output folder: a second one would interleave plans and status files.
  const std::string lock_path = (fs::path(config_.output_dir) / ".daemon.lock").string();
  std::string why;
  const int lock_fd = take_lock(config_.output_dir, why);
  if (lock_fd < 0) return why;
  const std::string pid_text = std::to_string(getpid()) + "\n";
  if (ftruncate(lock_fd, 0) != 0 || pwrite(lock_fd, pid_text.data(), pid_text.size(), 0) < 0)
    log_.warn("start", lock_path + ": cannot record the pid: " + std::strerror(errno));
  lock_fd_ = lock_fd;  // held until the process exits
  return std::nullopt;
}

void Daemon::remove_stale_temporaries() {
  std::error_code ec;
  for (fs::directory_iterator it(config_.output_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0 || at + 5 == name.size()) continue;
    if (name.find_first_not_of("0123456789", at + 5) != std::string::npos) continue;
    std::error_code rm;
    if (it->is_regular_file(rm) && fs::remove(it->path(), rm))
      log_.warn("start", it->path().string() + ": removed a temporary file an interrupted write left");
  }
}

std::optional<int> Daemon::start() {
  try {
    log_.open(config_.log_path);
  } catch (const std::exception& e) {
    return fatal(kExitIo, config_path_ + ": daemon.log: " + e.what(), false);
  }
  // Another daemon's status.json is never touched.
  if (const auto why = lock_output_dir()) return fatal(kExitIo, *why, true, false);
  try {
    return start_locked();
  } catch (const std::exception& e) {
    return fatal(kExitIo, std::string("start: ") + e.what());
  }
}

std::optional<int> Daemon::start_locked() {
  remove_stale_temporaries();
  status_.daemon_counters["output_write_failures"] = 0;
  status_.daemon_counters["log_write_failures"] = 0;
  status_.pid = static_cast<long>(getpid());
  std::error_code ec;
  const fs::path abs = fs::absolute(config_path_, ec);
  status_.config_path = ec ? config_path_ : abs.string();
  status_.started_unix_s = now_unix_s();
  status_.state = "starting";
  try {
    telemetry_ = std::make_unique<daemon::TelemetryInput>(config_.telemetry);
    watcher_ = std::make_unique<daemon::ForecastWatcher>(config_);
  } catch (const std::exception& e) {
    return fatal(kExitIo, e.what());
  }
  try {
    start_runtime();
  } catch (const std::invalid_argument& e) {
    return fatal(kExitBadInput, config_path_ + ": " + e.what());
  }
  status_.telemetry = telemetry_->describe();
  log_.info("start", "pid " + std::to_string(status_.pid) + ", config " + config_path_ + ", forecasts from " +
                         config_.forecast_dir + (watcher_->polling() ? " (polled)" : " (inotify)") +
                         ", telemetry " + status_.telemetry + ", output " + config_.output_dir);
  resume_or_start();
  return std::nullopt;
}

void Daemon::poll_once() {
  const bool output_ok = ensure_output_dir();
  log_.check();
  std::vector<pollfd> fds;
  fds.push_back(pollfd{signal_fd_, POLLIN, 0});
  if (watcher_->fd() >= 0) fds.push_back(pollfd{watcher_->fd(), POLLIN, 0});
  const std::size_t telemetry_from = fds.size();
  telemetry_->add_fds(fds);
  refresh_counters();
  if (output_ok) {
    write_status(false);
    retry_plan();
  }
  const int rc = poll(fds.data(), fds.size(), config_.poll_ms);
  if (rc < 0 && errno != EINTR) {
    note_error("poll", std::string("poll failed: ") + std::strerror(errno), "poll");
    std::this_thread::sleep_for(std::chrono::milliseconds(config_.poll_ms));
  }
  if (rc > 0 && fds[0].revents & POLLIN) {
    signalfd_siginfo si{};
    while (read(signal_fd_, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
      if (si.ssi_signo == SIGHUP) {
        reload();
      } else {
        stop_reason_ = si.ssi_signo == SIGINT ? "SIGINT" : "SIGTERM";
        log_.info("stop", std::string("signal ") + strsignal(static_cast<int>(si.ssi_signo)) +
                              ": stopping (" + (runtime().counters().busy ? "a search or load is running" : "idle") + ")");
        stop_requested_ = true;
      }
    }
    // No break: telemetry and forecasts already read in this round still reach status.json,
    // so a restart carries on from them.
  }
  std::vector<std::string> files, notes, lines;
  if (watcher_->polling() || (fds.size() > 1 && fds[1].fd == watcher_->fd() && fds[1].revents))
    watcher_->collect(files, notes);
  for (const auto& n : notes) log_.warn("forecast_watch", n, "forecast_watch");
  if (!files.empty()) {
    // A file newer than every start candidate: an older one loaded after it would replace it.
    start_candidates_.clear();
    start_trying_.clear();
  }
  for (const auto& f : files) submit_forecast(f, "new in the forecast folder");
  notes.clear();
  if (rc < 0)
    for (auto& p : fds) p.revents = 0;
  try {
    telemetry_->handle(std::vector<pollfd>(fds.begin() + static_cast<long>(telemetry_from), fds.end()),
                       lines, notes);
  } catch (const std::exception& e) {
    note_error("telemetry", e.what(), "telemetry_io");
  }
  for (const auto& n : notes) note_error("telemetry", n, "telemetry");
  for (const auto& r : telemetry_->take_refusals()) {  // rate-limited apart from bad lines
    count("telemetry_clients_refused");
    log_.warn("telemetry_refused", r, "telemetry_refused");
  }
  for (const auto& l : lines) handle_line(l);
  drain_events();
}

void Daemon::shutdown() {
  status_.state = "stopping";
  write_status(true);
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(m);
    if (!cv.wait_for(lock, std::chrono::seconds(kStopWatchdogS), [&] { return done; })) {
      // The main thread is stuck in the runtime's stop, writing no status.json meanwhile.
      report_fatal(&log_, "", config_.output_dir, lock_fd_, "stop_failed",
                   "the runtime did not stop within " + std::to_string(kStopWatchdogS) + " s after " +
                       (stop_reason_.empty() ? std::string("the stop request") : stop_reason_),
                   kExitIo);
      std::_Exit(kExitIo);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  session_->stop(*this);  // plans that finished before the stop are written, not lost
  {
    std::lock_guard<std::mutex> lock(m);
    done = true;
  }
  cv.notify_all();
  watchdog.join();
  refresh_counters();
  status_.state = "stopped";
  status_.exit = DaemonStatus::Exit{kExitOk, stop_reason_.empty() ? std::string("stopped") : stop_reason_ + ": clean stop",
                                    now_unix_s()};
  write_status(true);
  char buf[96];
  std::snprintf(buf, sizeof buf, "runtime stopped in %.3f s; exiting",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  log_.info("stop", buf);
  session_.reset();
}

}  // namespace

int run_daemon(const DaemonOptions& o) {
  // Signals are blocked before any thread exists (the runtime's scheduler threads inherit the
  // mask), so SIGTERM, SIGINT and SIGHUP arrive only through the signal descriptor.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) {
    std::cerr << "meander daemon: cannot block signals\n";
    return kExitIo;
  }
  signal(SIGPIPE, SIG_IGN);

  Loaded loaded;
  if (const auto err = load_all(o.config_path, !o.check_config, loaded)) {
    if (o.check_config) {
      std::cerr << "meander: " << *err << "\n";
      return kExitBadInput;
    }
    // The log and status.json say why, when the daemon section itself can be read (the error
    // may be in the mission, or in a folder the section names).
    std::string log_path, output_dir;
    try {
      const DaemonConfig d = load_daemon_config(o.config_path);
      log_path = d.log_path;
      output_dir = d.output_dir;
    } catch (const std::exception&) {
      // the daemon section is what is wrong: stderr only
    }
    return report_fatal(nullptr, log_path, output_dir, -1, "start_failed", *err, kExitBadInput);
  }
  if (o.check_config) {
    const DaemonConfig& d = loaded.daemon;
    std::string telemetry = d.telemetry.kind == TelemetryConfig::Kind::fifo
                                ? "fifo " + d.telemetry.fifo_path
                                : "tcp " + d.telemetry.bind_address + ":" + std::to_string(d.telemetry.port);
    std::printf("meander daemon: %s: configuration OK\n", o.config_path.c_str());
    std::printf("  mission      %s\n", loaded.mission.geo.enabled ? "geographic (forecast files)" : "planar");
    std::printf("  forecasts    %s (%s)\n", d.forecast_dir.c_str(),
                d.watch == DaemonConfig::Watch::inotify ? "inotify" : "polled");
    std::printf("  telemetry    %s\n", telemetry.c_str());
    std::printf("  output       %s\n", d.output_dir.c_str());
    std::printf("  log          %s\n", d.log_path.empty() ? "stderr" : d.log_path.c_str());
    return kExitOk;
  }
  const int sfd = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (sfd < 0)
    return report_fatal(nullptr, loaded.daemon.log_path, loaded.daemon.output_dir, -1, "start_failed",
                        std::string("signalfd: ") + std::strerror(errno), kExitIo);
  Daemon d(o.config_path, std::move(loaded), sfd);
  const int rc = d.run();
  close(sfd);
  return rc;
}

}  // namespace meander::app
