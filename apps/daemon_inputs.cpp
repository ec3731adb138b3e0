// Forecast folder watch and telemetry transports for the daemon's poll() loop.
#include "apps/daemon_inputs.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/inotify.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace meander::daemon {

namespace {

std::string sys_error(const std::string& what) { return what + ": " + std::strerror(errno); }

bool later(const FileStamp& a, const std::string& an, const FileStamp& b, const std::string& bn) {
  if (a.mtime.tv_sec != b.mtime.tv_sec) return a.mtime.tv_sec > b.mtime.tv_sec;
  if (a.mtime.tv_nsec != b.mtime.tv_nsec) return a.mtime.tv_nsec > b.mtime.tv_nsec;
  return an > bn;
}

/// Regular files in `dir` that are forecast names, with their stamps.
std::map<std::string, FileStamp> list_forecasts(const DaemonConfig& d) {
  std::map<std::string, FileStamp> out;
  DIR* dir = opendir(d.forecast_dir.c_str());
  if (dir == nullptr) throw std::runtime_error(sys_error("cannot list the forecast folder '" + d.forecast_dir + "'"));
  while (const dirent* e = readdir(dir)) {
    const std::string name = e->d_name;
    if (!is_forecast_name(d, name)) continue;
    const std::string path = d.forecast_dir + "/" + name;
    if (const auto s = stamp_of(path)) out[path] = *s;
  }
  closedir(dir);
  return out;
}

}  // namespace

std::optional<FileStamp> stamp_of(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  FileStamp s;
  s.mtime = st.st_mtim;
  s.size = st.st_size;
  return s;
}

// ---------------------------------------------------------------------------------------------

ForecastWatcher::ForecastWatcher(const DaemonConfig& d) : config_(d) {
  if (d.watch == DaemonConfig::Watch::inotify) {
    fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (fd_ >= 0 &&
        inotify_add_watch(fd_, d.forecast_dir.c_str(),
                          IN_MOVED_TO | IN_CLOSE_WRITE | IN_DELETE_SELF | IN_MOVE_SELF | IN_ONLYDIR) < 0) {
      const std::string e = sys_error("cannot watch the forecast folder '" + d.forecast_dir + "'");
      close(fd_);
      fd_ = -1;
      throw std::runtime_error(e);
    }
  }
  if (fd_ < 0) {
    // Poll mode (asked for, or inotify_init1 failed): what is there now is not new.
    seen_ = list_forecasts(d);
    reported_ = seen_;
  }
}

ForecastWatcher::~ForecastWatcher() {
  if (fd_ >= 0) close(fd_);
}

void ForecastWatcher::scan(std::vector<std::string>& files) {
  std::map<std::string, FileStamp> now;
  try {
    now = list_forecasts(config_);
  } catch (const std::runtime_error&) {
    return;  // the folder is gone for now; reported by the caller's next attempt
  }
  for (const auto& [path, stamp] : now) {
    const auto prev = seen_.find(path);
    const bool steady = prev != seen_.end() && prev->second == stamp;
    const auto rep = reported_.find(path);
    if (steady && (rep == reported_.end() || rep->second != stamp)) {
      files.push_back(path);
      reported_[path] = stamp;
    }
  }
  seen_ = std::move(now);
}

void ForecastWatcher::collect(std::vector<std::string>& files, std::vector<std::string>& notes) {
  if (fd_ < 0) {
    scan(files);
    return;
  }
  alignas(inotify_event) char buf[16384];
  for (;;) {
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN) notes.push_back(sys_error("reading inotify events"));
      return;
    }
    if (n == 0) return;
    for (ssize_t off = 0; off < n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buf + off);
      off += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
      if (e->mask & IN_Q_OVERFLOW) {
        notes.push_back("inotify queue overflowed; taking the newest forecast file");
        if (const auto f = newest()) files.push_back(*f);
        continue;
      }
      if (e->mask & (IN_DELETE_SELF | IN_MOVE_SELF | IN_IGNORED)) {
        notes.push_back("the forecast folder '" + config_.forecast_dir +
                        "' was moved or removed; polling it from now on");
        close(fd_);
        fd_ = -1;
        seen_.clear();
        reported_.clear();
        return;
      }
      if (e->len == 0 || !(e->mask & (IN_MOVED_TO | IN_CLOSE_WRITE))) continue;
      const std::string name = e->name;
      if (is_forecast_name(config_, name)) files.push_back(config_.forecast_dir + "/" + name);
    }
  }
}

std::optional<std::string> ForecastWatcher::newest() const {
  const std::vector<std::string> all = newest_first();
  if (all.empty()) return std::nullopt;
  return all.front();
}

std::vector<std::string> ForecastWatcher::newest_first() const {
  std::map<std::string, FileStamp> all;
  try {
    all = list_forecasts(config_);
  } catch (const std::runtime_error&) {
    return {};
  }
  std::vector<std::pair<std::string, FileStamp>> files(all.begin(), all.end());
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return later(a.second, a.first, b.second, b.first); });
  std::vector<std::string> out;
  out.reserve(files.size());
  for (auto& f : files) out.push_back(std::move(f.first));
  return out;
}

// ---------------------------------------------------------------------------------------------

TelemetryInput::TelemetryInput(const TelemetryConfig& t) : config_(t) {
  if (t.kind == TelemetryConfig::Kind::fifo) {
    struct stat st {};
    if (stat(t.fifo_path.c_str(), &st) != 0) {
      if (mkfifo(t.fifo_path.c_str(), 0600) != 0 && errno != EEXIST)
        throw std::runtime_error(sys_error("cannot create the telemetry FIFO '" + t.fifo_path + "'"));
    } else if (!S_ISFIFO(st.st_mode)) {
      throw std::runtime_error("the telemetry path '" + t.fifo_path + "' exists and is not a FIFO");
    }
    open_fifo();
    return;
  }
  fd_ = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(sys_error("cannot create the telemetry socket"));
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(t.port));
  const std::string where = t.bind_address + ":" + std::to_string(t.port);
  if (inet_pton(AF_INET, t.bind_address.c_str(), &a.sin_addr) != 1) {
    close(fd_);
    throw std::runtime_error("telemetry socket: '" + t.bind_address + "' is not an IPv4 address");
  }
  // A deep accept queue: a burst of short clients waits in the kernel (as many as the system
  // allows), rather than having its connections dropped and retried seconds later.
  if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd_, SOMAXCONN) != 0) {
    const std::string e = sys_error("cannot listen for telemetry on " + where);
    close(fd_);
    throw std::runtime_error(e);
  }
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

TelemetryInput::~TelemetryInput() {
  for (const auto& [fd, c] : clients_) close(fd);
  if (fd_ >= 0) close(fd_);
}

void TelemetryInput::open_fifo() {
  // O_NONBLOCK: opening for reading does not wait for a writer, and reads never block.
  fd_ = open(config_.fifo_path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(sys_error("cannot open the telemetry FIFO '" + config_.fifo_path + "'"));
}

std::string TelemetryInput::describe() const {
  if (config_.kind == TelemetryConfig::Kind::fifo) return "fifo " + config_.fifo_path;
  return "tcp " + config_.bind_address + ":" + std::to_string(port_);
}

void TelemetryInput::add_fds(std::vector<pollfd>& out) const {
  if (fd_ >= 0) out.push_back(pollfd{fd_, POLLIN, 0});
  for (const auto& [fd, c] : clients_) out.push_back(pollfd{fd, POLLIN, 0});
}

void TelemetryInput::read_from(int fd, LineBuffer& buffer, bool& eof, std::vector<std::string>& lines,
                               std::vector<std::string>& notes) {
  eof = false;
  char buf[65536];
  // A bounded amount per wake-up, so one chatty writer cannot starve the loop.
  for (int round = 0; round < 4; ++round) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) {
      buffer.feed(buf, static_cast<std::size_t>(n), lines, notes);
      continue;
    }
    if (n == 0) {
      eof = true;
    } else if (errno == EINTR) {
      continue;
    } else if (errno != EAGAIN && errno != EWOULDBLOCK) {
      notes.push_back(sys_error("telemetry read error"));
      eof = true;
    }
    break;
  }
  if (eof) {
    std::string rest = buffer.take_rest();
    if (!rest.empty()) lines.push_back(std::move(rest));  // a last line without its newline
  }
}

void TelemetryInput::handle(const std::vector<pollfd>& ready, std::vector<std::string>& lines,
                            std::vector<std::string>& notes) {
  if (fd_ < 0 && config_.kind == TelemetryConfig::Kind::fifo) {
    try {
      open_fifo();  // an earlier reopen failed: try again every round
    } catch (const std::runtime_error& e) {
      notes.push_back(e.what());
      return;
    }
  }
  for (const pollfd& p : ready) {
    if (p.revents == 0) continue;
    if (p.fd == fd_ && config_.kind == TelemetryConfig::Kind::fifo) {
      bool eof = false;
      read_from(fd_, fifo_buffer_, eof, lines, notes);
      if (eof) {
        // Every writer has closed: poll() would report POLLHUP for ever on this descriptor, so
        // it is replaced, the new one opened before the old one is closed: the FIFO never has
        // no reader, so a writer that opened it meanwhile never sees EPIPE, and what it wrote
        // stays in the pipe for the new descriptor (a new descriptor sees POLLHUP only after a
        // writer that came after it has gone).
        const int old = fd_;
        fd_ = -1;
        try {
          open_fifo();
        } catch (const std::runtime_error& e) {
          notes.push_back(e.what());
        }
        close(old);
      }
    } else if (p.fd == fd_) {
      for (;;) {
        sockaddr_in peer{};
        socklen_t len = sizeof peer;
        const int c = accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (c < 0) {
          if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
            notes.push_back(sys_error("telemetry accept"));
          break;
        }
        char text[INET_ADDRSTRLEN] = "?";
        inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
        const std::string name = std::string(text) + ":" + std::to_string(ntohs(peer.sin_port));
        if (static_cast<int>(clients_.size()) >= config_.max_clients) {
          // Clients count while connected only: read what the others sent and drop those that
          // have closed (a burst of short connections is often all closed by now).
          for (auto it = clients_.begin(); it != clients_.end();) {
            bool eof = false;
            read_from(it->first, it->second.buffer, eof, lines, notes);
            if (eof) {
              close(it->first);
              it = clients_.erase(it);
            } else {
              ++it;
            }
          }
        }
        if (static_cast<int>(clients_.size()) >= config_.max_clients) {
          ++refused_;
          refusals_.push_back("telemetry client " + name + " refused: already " +
                              std::to_string(clients_.size()) + " clients connected (max_clients)");
          close(c);
          continue;
        }
        clients_[c].peer = name;
      }
    } else if (const auto it = clients_.find(p.fd); it != clients_.end()) {
      bool eof = false;
      read_from(p.fd, it->second.buffer, eof, lines, notes);
      if (eof || (p.revents & (POLLERR | POLLNVAL))) {
        close(p.fd);
        clients_.erase(it);
      }
    }
  }
}

}  // namespace meander::daemon
