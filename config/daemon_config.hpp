#pragma once
/// The `daemon:` section of a mission file: what `meander daemon` watches, reads and writes.
/// docs/daemon.md documents every key. The mission sections themselves are read by
/// load_mission_config (config/mission_config.hpp), which accepts `daemon:` without reading it.

#include "config/mission_config.hpp"
#include "domain/enum_names.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meander {

/// Where telemetry lines come from: a named pipe or a TCP listening socket.
struct TelemetryConfig {
  enum class Kind { fifo, socket };  ///< to_string: the YAML key ("fifo", "socket")
  Kind kind = Kind::fifo;
  std::string fifo_path;         ///< kind fifo: absolute path (created as a FIFO when absent)
  std::string bind_address = "127.0.0.1";  ///< kind socket: IPv4 address to listen on
  int port = 0;                  ///< kind socket: 0 = any free port (reported in status.json)
  bool allow_remote = false;     ///< kind socket: permit a non-loopback bind_address
  int max_clients = 8;           ///< kind socket: simultaneous connections (1..64)
  bool operator==(const TelemetryConfig& o) const {
    return kind == o.kind && fifo_path == o.fifo_path && bind_address == o.bind_address &&
           port == o.port && allow_remote == o.allow_remote && max_clients == o.max_clients;
  }
  bool operator!=(const TelemetryConfig& o) const { return !(*this == o); }
};

/// The daemon section, with every path made absolute against the config file's folder.
struct DaemonConfig {
  std::string source;            ///< the config file, as given
  std::string forecast_dir;      ///< watched for forecast files renamed (or closed) into it
  std::string output_dir;        ///< route.json, operator files and status.json go here
  /// Globs (fnmatch, no path separators) a forecast file's name must match; default
  /// {"*.nc", "*.field.yaml"}. Dotfiles and names ending .tmp, .part, .partial, ~ never match.
  std::vector<std::string> forecast_patterns{"*.nc", "*.field.yaml"};
  enum class Watch { inotify, poll };  ///< to_string: the YAML value of daemon.forecast_watch
  Watch watch = Watch::inotify;  ///< forecast_watch: inotify, or poll the directory
  TelemetryConfig telemetry;
  double heartbeat_s = 10.0;     ///< status.json rewritten at least this often (0.1 .. 3600 s)
  int poll_ms = 100;             ///< main-loop wake-up: event drain, directory poll (10 .. 5000)
  /// netCDF forecasts: a new file is joined in time with up to this many files of the current
  /// forecast, newest first (read_forecast_series: a newer run replaces the overlap); 1: each
  /// file alone (1 .. 64).
  int series_max_files = 8;
  /// Hours after its run (issue) time a forecast counts as stale: a warning in the log when it
  /// loads and `stale` in status.json (0: never; 0 .. 8760).
  double stale_forecast_h = 48.0;
  std::string log_path;          ///< empty: stderr; otherwise an absolute file path (appended)
};

/// Reads the `daemon:` section of the YAML mission file at `path`. Throws ConfigError
/// ("<file>: daemon.<key>: <reason> (line N)") for a missing section, unknown keys, wrong types,
/// values out of range, a non-loopback socket address without `allow_remote: true`, and for
/// unreadable files or YAML syntax errors ("<file>: <reason>").
DaemonConfig load_daemon_config(const std::string& path);

/// The same for YAML text; relative paths are resolved against `base_dir`.
DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& source_name,
                                 const std::string& base_dir);

/// Checks what the daemon needs from the file system before it starts: forecast_dir exists
/// and is a readable directory; output_dir, the log file's folder and the FIFO's folder exist
/// or can be created (with `create` they are created, else only the nearest existing ancestor
/// is checked for being a writable directory); a FIFO path is absent (it will be created) or a
/// FIFO. Throws ConfigError naming the key and the reason.
void prepare_daemon_paths(const DaemonConfig& d, bool create = true);

/// Whether `name` (a file name, no folder) is a forecast file for `d`: it matches one of the
/// patterns and is not a temporary or partial name (leading '.', or ending .tmp, .part,
/// .partial, .swp or ~).
bool is_forecast_name(const DaemonConfig& d, const std::string& name);

/// Whether a forecast file is an "analytic forecast" (name ends in .yaml or .yml) rather than
/// netCDF.
bool is_analytic_forecast_name(const std::string& name);

/// Reads an analytic forecast: a YAML file whose only top-level key is `field`, a map as in the
/// mission's `field` section with kind meandering_jet, uniform or linear (a linear field covers
/// the mission's domain). Only for planar missions. Throws ConfigError naming the file, the key
/// and the reason (the mission parser's messages and line numbers).
FieldConfig load_analytic_forecast(const std::string& path, const MissionConfig& mission);

/// "fifo" or "socket" (the keys of daemon.telemetry).
const char* to_string(TelemetryConfig::Kind k) noexcept;
template <>
std::optional<TelemetryConfig::Kind> from_string<TelemetryConfig::Kind>(std::string_view text) noexcept;
/// "inotify" or "poll" (the values of daemon.forecast_watch).
const char* to_string(DaemonConfig::Watch w) noexcept;
template <>
std::optional<DaemonConfig::Watch> from_string<DaemonConfig::Watch>(std::string_view text) noexcept;

}  // namespace meander
