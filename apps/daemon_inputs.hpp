#pragma once
/// The daemon's inputs as file descriptors for one poll() loop: the forecast folder watch
/// (inotify, or a directory poll) and the telemetry source (a FIFO or a TCP listening socket
/// with its clients). Single-threaded: every member is called from the daemon's main loop.

#include "apps/daemon_io.hpp"
#include "config/daemon_config.hpp"

#include <poll.h>
#include <sys/types.h>

#include <ctime>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace meander::daemon {

/// A file's identity for "is this one new": modification time and size.
struct FileStamp {
  std::timespec mtime{};
  off_t size = 0;
  bool operator==(const FileStamp& o) const {
    return mtime.tv_sec == o.mtime.tv_sec && mtime.tv_nsec == o.mtime.tv_nsec && size == o.size;
  }
  bool operator!=(const FileStamp& o) const { return !(*this == o); }
};
/// The stamp of a regular file, nothing when it is absent or not a regular file.
std::optional<FileStamp> stamp_of(const std::string& path);

/// Watches DaemonConfig::forecast_dir for forecast files (is_forecast_name) that are renamed
/// into it or closed after writing. With inotify unavailable (or forecast_watch: poll) it scans
/// the folder on every tick and reports a file once its stamp has held still for one tick.
class ForecastWatcher {
 public:
  /// Throws std::runtime_error naming the folder when it cannot be watched or listed.
  explicit ForecastWatcher(const DaemonConfig& d);
  ~ForecastWatcher();
  ForecastWatcher(const ForecastWatcher&) = delete;
  ForecastWatcher& operator=(const ForecastWatcher&) = delete;

  /// The inotify descriptor to poll for input, -1 when polling the folder.
  int fd() const noexcept { return fd_; }
  bool polling() const noexcept { return fd_ < 0; }
  /// Reads pending notifications (inotify) or scans the folder (poll mode; call every tick).
  /// Appends the full paths of new forecast files in arrival order, and notes worth logging.
  void collect(std::vector<std::string>& files, std::vector<std::string>& notes);
  /// The newest forecast file in the folder (latest mtime, then greatest name), if any.
  std::optional<std::string> newest() const;
  /// Every forecast file in the folder, newest first (the order of newest()); empty when the
  /// folder cannot be listed.
  std::vector<std::string> newest_first() const;

 private:
  void scan(std::vector<std::string>& files);
  DaemonConfig config_;
  int fd_ = -1;
  std::map<std::string, FileStamp> seen_;     ///< poll mode: stamps from the last scan
  std::map<std::string, FileStamp> reported_; ///< poll mode: stamps already reported
};

/// Telemetry lines from a FIFO (reopened when its writer closes) or a TCP socket bound to the
/// configured address (several clients, each with its own line buffer).
class TelemetryInput {
 public:
  /// Creates the FIFO (mode 0600) when absent, or binds and listens. Throws std::runtime_error
  /// naming the path or address and the system error.
  explicit TelemetryInput(const TelemetryConfig& t);
  ~TelemetryInput();
  TelemetryInput(const TelemetryInput&) = delete;
  TelemetryInput& operator=(const TelemetryInput&) = delete;

  /// "fifo /path" or "tcp 127.0.0.1:PORT" (the port actually bound).
  std::string describe() const;
  int bound_port() const noexcept { return port_; }
  /// Appends one pollfd (POLLIN) per descriptor to watch.
  void add_fds(std::vector<pollfd>& out) const;
  /// Handles whatever poll() reported for the descriptors this input owns (others are ignored):
  /// reads, frames lines, accepts and drops clients. Appends complete lines and notes. Call it
  /// every round, even when poll() reported nothing: a FIFO that could not be reopened is
  /// retried here.
  void handle(const std::vector<pollfd>& ready, std::vector<std::string>& lines,
              std::vector<std::string>& notes);
  /// TCP clients refused because `max_clients` were connected, since construction; and the
  /// refusal messages since the last call (handle() keeps them apart from `notes`, so that
  /// they are logged and rate-limited on their own).
  std::uint64_t refused() const noexcept { return refused_; }
  std::vector<std::string> take_refusals() { return std::move(refusals_); }

 private:
  void open_fifo();
  void read_from(int fd, LineBuffer& buffer, bool& eof, std::vector<std::string>& lines,
                 std::vector<std::string>& notes);
  TelemetryConfig config_;
  int fd_ = -1;  ///< the FIFO, or the listening socket
  int port_ = 0;
  LineBuffer fifo_buffer_;
  struct Client {
    LineBuffer buffer;
    std::string peer;
  };
  std::map<int, Client> clients_;
  std::uint64_t refused_ = 0;
  std::vector<std::string> refusals_;
};

}  // namespace meander::daemon
