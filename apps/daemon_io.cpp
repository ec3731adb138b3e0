// Telemetry parsing, line framing, status.json and the daemon log.
#include "apps/daemon_io.hpp"

#include "apps/coverage_note.hpp"

#include "domain/utc_time.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace meander::daemon {

namespace {

using Json = nlohmann::ordered_json;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// ISO 8601 UTC of a unix time, null when unknown (NaN).
Json utc_or_null(double unix_s) { return std::isfinite(unix_s) ? Json(iso8601_utc(unix_s)) : Json(nullptr); }

Json utc(const GeoFrame& f, double planning_time) {
  if (!f.mapping || !std::isfinite(planning_time)) return nullptr;
  return iso8601_utc(f.epoch_unix_s + planning_time);
}

Json point(const GeoFrame& f, const Vec2& p) {
  Json j;
  j["x"] = number(p.x());
  j["y"] = number(p.y());
  if (f.mapping) {
    double lon = 0.0, lat = 0.0;
    f.mapping->to_geographic(p.x(), p.y(), lon, lat);
    j["lon"] = number(lon);
    j["lat"] = number(lat);
  }
  return j;
}

/// A finite JSON number at `key` of `j`, or the reason it is not one.
std::optional<std::string> get_number(const Json& j, const char* key, double& out) {
  const auto it = j.find(key);
  if (it == j.end()) return std::string(key) + ": missing";
  if (!it->is_number()) return std::string(key) + ": must be a number (got " + it->dump() + ")";
  out = it->get<double>();
  if (!std::isfinite(out)) return std::string(key) + ": must be finite";
  return std::nullopt;
}

/// The plan's coverage against its forecast (coverage_note.hpp), when that forecast is the
/// last one loaded (only its times are known) and covers a finite span of a geographic mission.
std::optional<CoverageNote> plan_coverage_note(const DaemonStatus::Plan& p, const GeoFrame& f,
                                               const std::optional<DaemonStatus::Forecast>& fc) {
  if (!f.mapping || !fc || fc->version != p.forecast_version ||
      !std::isfinite(fc->coverage_begin_unix_s) || !std::isfinite(fc->coverage_end_unix_s))
    return std::nullopt;
  return make_coverage_note(fc->coverage_begin_unix_s, fc->coverage_end_unix_s,
                            f.epoch_unix_s + p.depart_time, f.epoch_unix_s + p.arrival_max_time);
}

Json coverage_json(const std::optional<CoverageNote>& c) {
  if (!c) return nullptr;
  Json j;
  j["forecast_first_utc"] = iso8601_utc(c->forecast_first_unix_s);
  j["forecast_last_utc"] = iso8601_utc(c->forecast_last_unix_s);
  j["route_first_utc"] = iso8601_utc(c->route_first_unix_s);
  j["route_last_utc"] = iso8601_utc(c->route_last_unix_s);
  j["held_before_s"] = number(c->held_before_s);
  j["held_after_s"] = number(c->held_after_s);
  j["leans_on_held_slice"] = c->leans_on_held_slice();
  j["warning"] = c->leans_on_held_slice() ? Json(c->warning()) : Json(nullptr);
  return j;
}

Json plan_json(const DaemonStatus::Plan& p, const GeoFrame& f,
               const std::optional<DaemonStatus::Forecast>& fc) {
  Json j;
  j["published_utc"] = iso8601_utc(p.published_unix_s);
  j["status"] = p.status;
  if (!p.message.empty()) j["message"] = p.message;
  j["forecast_version"] = p.forecast_version;
  j["forecast_label"] = p.forecast_label;
  // The forecast's run and its age when this plan was made (published).
  j["forecast_run_utc"] = utc_or_null(p.forecast_run_unix_s);
  j["forecast_age_h"] = number((p.published_unix_s - p.forecast_run_unix_s) / 3600.0);
  j["departure_time"] = number(p.depart_time);
  if (f.mapping) j["departure_utc"] = utc(f, p.depart_time);
  Json a;
  a["min"] = number(p.arrival_min_time);
  a["max"] = number(p.arrival_max_time);
  if (f.mapping) {
    a["min_utc"] = utc(f, p.arrival_min_time);
    a["max_utc"] = utc(f, p.arrival_max_time);
  }
  j["arrival"] = a;
  j["waypoints"] = p.waypoints;
  j["to_fallback"] = p.to_fallback;
  j["goal"] = point(f, p.goal);
  j["route_files_written"] = p.written;
  j["coverage"] = coverage_json(plan_coverage_note(p, f, fc));
  return j;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Telemetry

bool is_blank(const std::string& line) {
  for (const char c : line)
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return false;
  return true;
}

namespace {

/// parse_telemetry_line's work; may throw whatever the JSON library throws.
std::optional<std::string> read_telemetry_line(const std::string& line, const GeoFrame& frame,
                                               TelemetryRecord& out) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const Json::parse_error& e) {
    return std::string("not JSON: ") + e.what();
  } catch (const Json::out_of_range& e) {  // 1e999, a 400-digit integer: "number overflow"
    return std::string("a number is out of range: ") + e.what();
  }
  if (!j.is_object()) return "not a JSON object (got " + std::string(j.type_name()) + ")";
  static const char* const kKeys[] = {"time", "lon", "lat", "x", "y", "battery_wh"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : kKeys) known = known || it.key() == k;
    if (!known)
      return it.key() + ": unknown key (valid keys: time, lon, lat, x, y, battery_wh)";
  }
  const bool geographic = frame.mapping != nullptr;
  TelemetryRecord r;
  const auto t = j.find("time");
  if (t == j.end()) return std::string("time: missing (UTC text or planning time units)");
  if (t->is_string()) {
    if (!geographic)
      return "time: a UTC time needs a geographic mission; this one is planar, give its time units as a number";
    try {
      r.time = parse_utc(t->get<std::string>()) - frame.epoch_unix_s;
    } catch (const std::invalid_argument& e) {
      return "time: " + std::string(e.what());
    }
  } else if (t->is_number()) {
    r.time = t->get<double>();
    if (!std::isfinite(r.time)) return std::string("time: must be finite");
  } else {
    return "time: must be a UTC text or a number (got " + t->dump() + ")";
  }

  const bool has_lon = j.contains("lon"), has_lat = j.contains("lat");
  const bool has_x = j.contains("x"), has_y = j.contains("y");
  if (has_lon != has_lat) return std::string(has_lon ? "lat" : "lon") + ": missing (lon and lat come together)";
  if (has_x != has_y) return std::string(has_x ? "y" : "x") + ": missing (x and y come together)";
  if (has_lon && has_x) return std::string("lon: give the position as lon/lat or as x/y, not both");
  if (has_lon) {
    if (!geographic) return std::string("lon: this mission is planar; give the position as x, y");
    double lon = 0.0, lat = 0.0;
    if (auto e = get_number(j, "lon", lon)) return e;
    if (auto e = get_number(j, "lat", lat)) return e;
    if (lon < -180.0 || lon > 360.0) return "lon: must be within [-180, 360] degrees (got " + fmt(lon) + ")";
    if (lat < -90.0 || lat > 90.0) return "lat: must be within [-90, 90] degrees (got " + fmt(lat) + ")";
    if (lon > 180.0) lon -= 360.0;
    double x = 0.0, y = 0.0;
    frame.mapping->to_planar(lon, lat, x, y);
    if (!std::isfinite(x) || !std::isfinite(y))
      return "lon: (" + fmt(lon) + ", " + fmt(lat) + ") cannot be mapped to the planning frame";
    r.position = Vec2(x, y);
  } else if (has_x) {
    double x = 0.0, y = 0.0;
    if (auto e = get_number(j, "x", x)) return e;
    if (auto e = get_number(j, "y", y)) return e;
    r.position = Vec2(x, y);
  }
  if (j.contains("battery_wh")) {
    double wh = 0.0;
    if (auto e = get_number(j, "battery_wh", wh)) return e;
    if (wh < 0.0) return "battery_wh: must be >= 0 (got " + fmt(wh) + ")";
    r.battery_wh = wh;
  }
  if (!r.position && !r.battery_wh)
    return std::string("holds neither a position (lon/lat or x/y) nor battery_wh");
  out = r;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> parse_telemetry_line(const std::string& line, const GeoFrame& frame,
                                                TelemetryRecord& out) {
  // Total: a line from outside can never stop the daemon, whatever the JSON library throws.
  try {
    return read_telemetry_line(line, frame, out);
  } catch (const std::exception& e) {
    return std::string("cannot be used: ") + e.what();
  }
}

void LineBuffer::feed(const char* data, std::size_t size, std::vector<std::string>& lines,
                      std::vector<std::string>& errors) {
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (c == '\n') {
      if (!discarding_) {
        if (!pending_.empty() && pending_.back() == '\r') pending_.pop_back();
        lines.push_back(std::move(pending_));
      }
      pending_.clear();
      discarding_ = false;
      continue;
    }
    if (discarding_) continue;
    if (pending_.size() >= max_) {
      errors.push_back("line longer than " + std::to_string(max_) + " bytes; discarded");
      pending_.clear();
      discarding_ = true;
      continue;
    }
    pending_.push_back(c);
  }
}

std::string LineBuffer::take_rest() {
  std::string rest = discarding_ ? std::string() : std::move(pending_);
  pending_.clear();
  discarding_ = false;
  if (!rest.empty() && rest.back() == '\r') rest.pop_back();
  return rest;
}

// ---------------------------------------------------------------------------------------------
// status.json

std::string status_json(const DaemonStatus& s, double now, const GeoFrame& f) {
  Json j;
  j["pid"] = s.pid;
  j["state"] = s.state;
  j["updated_utc"] = iso8601_utc(now);
  j["updated_unix_s"] = now;
  j["started_utc"] = iso8601_utc(s.started_unix_s);
  j["config"] = s.config_path;
  j["frame"] = f.mapping ? "geographic" : "planar";
  if (f.mapping) j["epoch_utc"] = iso8601_utc(f.epoch_unix_s);
  j["telemetry"] = s.telemetry;

  if (s.last_forecast) {
    Json fc;
    fc["label"] = s.last_forecast->label;
    fc["files"] = s.last_forecast->files;
    fc["version"] = s.last_forecast->version;
    fc["loaded_utc"] = iso8601_utc(s.last_forecast->loaded_unix_s);
    fc["provider"] = s.last_forecast->provider.empty() ? Json(nullptr) : Json(s.last_forecast->provider);
    fc["run_utc"] = utc_or_null(s.last_forecast->run_unix_s);
    // Age of the run now (not at loading): a forecast goes stale while the daemon waits.
    const double run = s.last_forecast->run_unix_s;
    const double age_h = std::isfinite(run) ? (now - run) / 3600.0 : std::numeric_limits<double>::quiet_NaN();
    fc["age_h"] = number(age_h);
    fc["stale"] = std::isfinite(age_h) && s.stale_forecast_h > 0.0 && age_h > s.stale_forecast_h;
    if (std::isfinite(s.last_forecast->coverage_begin_unix_s))
      fc["coverage_utc"] = Json::array({iso8601_utc(s.last_forecast->coverage_begin_unix_s),
                                        iso8601_utc(s.last_forecast->coverage_end_unix_s)});
    else
      fc["coverage_utc"] = nullptr;
    fc["warnings"] = s.last_forecast->warnings;
    j["last_forecast"] = fc;
  } else {
    j["last_forecast"] = nullptr;
  }
  if (s.last_rejected) {
    Json r;
    r["label"] = s.last_rejected->label;
    r["message"] = s.last_rejected->message;
    r["at_utc"] = iso8601_utc(s.last_rejected->at_unix_s);
    j["last_rejected_forecast"] = r;
  } else {
    j["last_rejected_forecast"] = nullptr;
  }
  j["last_plan"] = s.last_plan ? plan_json(*s.last_plan, f, s.last_forecast) : Json(nullptr);
  j["last_good_plan"] = s.last_good_plan ? plan_json(*s.last_good_plan, f, s.last_forecast) : Json(nullptr);
  // The plan on disk leaning on a held forecast slice, in one line for a glance at the file.
  {
    const auto c = s.last_good_plan ? plan_coverage_note(*s.last_good_plan, f, s.last_forecast)
                                    : std::optional<CoverageNote>();
    j["coverage_warning"] = c && c->leans_on_held_slice() ? Json(c->warning()) : Json(nullptr);
  }
  j["plan_age_s"] = s.last_good_plan ? Json(now - s.last_good_plan->published_unix_s) : Json(nullptr);

  if (s.position) {
    Json p = point(f, s.position->position);
    p["time"] = number(s.position->time);
    if (f.mapping) p["time_utc"] = utc(f, s.position->time);
    j["position"] = p;
  } else {
    j["position"] = nullptr;
  }
  if (s.battery) {
    Json b;
    b["time"] = number(s.battery->time);
    if (f.mapping) b["time_utc"] = utc(f, s.battery->time);
    b["remaining_wh"] = number(s.battery->remaining_wh);
    j["battery"] = b;
  } else {
    j["battery"] = nullptr;
  }
  j["battery_margin_wh"] = s.has_energy ? number(s.energy_margin_wh) : Json(nullptr);
  if (s.has_energy) {
    Json e;
    e["remaining_wh"] = number(s.energy_remaining_wh);
    e["needed_wh"] = number(s.energy_needed_wh);
    e["margin_wh"] = number(s.energy_margin_wh);
    e["sufficient"] = s.energy_sufficient;
    j["energy"] = e;
  } else {
    j["energy"] = nullptr;
  }
  j["fallback_active"] = s.fallback_active;
  j["fallback_goal"] = s.fallback_active ? point(f, s.fallback_goal) : Json(nullptr);

  Json c = Json::object();
  for (const auto& [k, v] : s.runtime_counters) c[k] = v;
  c["busy"] = s.busy;
  j["counters"] = c;
  Json dc = Json::object();
  for (const auto& [k, v] : s.daemon_counters) dc[k] = v;
  j["daemon_counters"] = dc;
  if (s.last_error) {
    Json e;
    e["message"] = *s.last_error;
    e["at_utc"] = iso8601_utc(s.last_error_unix_s);
    j["last_error"] = e;
  } else {
    j["last_error"] = nullptr;
  }
  if (s.last_output_error) {
    Json e;
    e["message"] = *s.last_output_error;
    e["at_utc"] = iso8601_utc(s.last_output_error_unix_s);
    j["last_output_error"] = e;
  } else {
    j["last_output_error"] = nullptr;
  }
  if (s.exit) {
    Json e;
    e["code"] = s.exit->code;
    e["reason"] = s.exit->reason;
    e["at_utc"] = iso8601_utc(s.exit->at_unix_s);
    j["exit"] = e;
  } else {
    j["exit"] = nullptr;
  }
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string final_status_json(const std::string& previous, long pid, const std::string& state,
                              int exit_code, const std::string& reason, double now) {
  Json j;
  try {
    j = Json::parse(previous);
  } catch (const std::exception&) {
    j = nullptr;
  }
  if (!j.is_object()) j = Json::object();
  j["pid"] = pid;
  j["state"] = state;
  j["updated_utc"] = iso8601_utc(now);
  j["updated_unix_s"] = now;
  // A stopped daemon searches nothing: readers waiting for "busy": false are not kept waiting.
  if (const auto c = j.find("counters"); c != j.end() && c->is_object()) (*c)["busy"] = false;
  Json e;
  e["code"] = exit_code;
  e["reason"] = reason;
  e["at_utc"] = iso8601_utc(now);
  j["exit"] = e;
  if (state == "failed") {
    Json le;
    le["message"] = reason;
    le["at_utc"] = iso8601_utc(now);
    j["last_error"] = le;
  }
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

namespace {

/// parse_resume_state's work; may throw whatever the JSON library throws.
std::optional<std::string> read_resume_state(const std::string& text, const GeoFrame& f,
                                             ResumeState& out) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    return std::string("not JSON: ") + e.what();
  } catch (const Json::out_of_range& e) {
    return std::string("a number is out of range: ") + e.what();
  }
  if (!j.is_object()) return std::string("not a JSON object");
  ResumeState r;
  const bool geographic = f.mapping != nullptr;
  if (const auto it = j.find("frame"); it == j.end() || !it->is_string() ||
                                         it->get<std::string>() != (geographic ? "geographic" : "planar"))
    return std::string("frame: written for a ") +
           (it != j.end() && it->is_string() ? it->get<std::string>() : std::string("unknown")) +
           " mission, this one is " + (geographic ? "geographic" : "planar");

  // A planning time: from its UTC text when geographic (the epoch may have moved), else plain.
  auto read_time = [&](const Json& o, double& t) -> std::optional<std::string> {
    if (geographic) {
      const auto u = o.find("time_utc");
      if (u == o.end() || !u->is_string()) return std::string("time_utc: missing");
      try {
        t = parse_utc(u->get<std::string>()) - f.epoch_unix_s;
      } catch (const std::invalid_argument& e) {
        return std::string("time_utc: ") + e.what();
      }
      return std::nullopt;
    }
    return get_number(o, "time", t);
  };
  auto read_point = [&](const Json& o, Vec2& p) -> std::optional<std::string> {
    if (geographic) {
      double lon = 0.0, lat = 0.0;
      if (auto e = get_number(o, "lon", lon)) return e;
      if (auto e = get_number(o, "lat", lat)) return e;
      double x = 0.0, y = 0.0;
      f.mapping->to_planar(lon, lat, x, y);
      if (!std::isfinite(x) || !std::isfinite(y)) return std::string("lon/lat: cannot be mapped");
      p = Vec2(x, y);
      return std::nullopt;
    }
    double x = 0.0, y = 0.0;
    if (auto e = get_number(o, "x", x)) return e;
    if (auto e = get_number(o, "y", y)) return e;
    p = Vec2(x, y);
    return std::nullopt;
  };

  if (const auto fc = j.find("last_forecast"); fc != j.end() && fc->is_object()) {
    const auto files = fc->find("files");
    if (files == fc->end() || !files->is_array()) return std::string("last_forecast.files: missing");
    for (const auto& x : *files) {
      if (!x.is_string()) return std::string("last_forecast.files: must be file names");
      r.forecast_files.push_back(x.get<std::string>());
    }
  }
  if (const auto p = j.find("position"); p != j.end() && p->is_object()) {
    DaemonStatus::Fix fix;
    if (auto e = read_time(*p, fix.time)) return "position." + *e;
    if (auto e = read_point(*p, fix.position)) return "position." + *e;
    r.position = fix;
  }
  if (const auto b = j.find("battery"); b != j.end() && b->is_object()) {
    DaemonStatus::Battery bat;
    if (auto e = read_time(*b, bat.time)) return "battery." + *e;
    if (auto e = get_number(*b, "remaining_wh", bat.remaining_wh)) return "battery." + *e;
    r.battery = bat;
  }
  if (const auto fa = j.find("fallback_active"); fa != j.end() && fa->is_boolean() && fa->get<bool>()) {
    const auto g = j.find("fallback_goal");
    if (g == j.end() || !g->is_object()) return std::string("fallback_goal: missing while fallback_active");
    if (auto e = read_point(*g, r.fallback_goal)) return "fallback_goal." + *e;
    r.fallback_active = true;
  }
  out = std::move(r);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> parse_resume_state(const std::string& text, const GeoFrame& f,
                                              ResumeState& out) {
  // Total: a damaged status.json is logged and the daemon starts fresh; it never stops a start.
  try {
    return read_resume_state(text, f, out);
  } catch (const std::exception& e) {
    return std::string("cannot be used: ") + e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Log

double now_unix_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Log::~Log() {
  if (to_file()) ::close(fd_);
}

void Log::open(const std::string& path) {
  int fd = 2;
  if (!path.empty()) {
    fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(path + ": cannot open the log file: " + std::strerror(errno));
  }
  if (to_file()) ::close(fd_);
  fd_ = fd;
  path_ = path;
}

void Log::check() {
  if (!to_file()) return;
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || st.st_nlink > 0) return;
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return;  // the folder is gone too: the writes go on to the old file, tried again
  ::close(fd_);
  fd_ = fd;
}

void Log::info(const std::string& e, const std::string& t, const std::string& k) { write("INFO", e, t, k); }
void Log::warn(const std::string& e, const std::string& t, const std::string& k) { write("WARN", e, t, k); }
void Log::error(const std::string& e, const std::string& t, const std::string& k) { write("ERROR", e, t, k); }

namespace {

/// Writes all of `line` to `fd`; the errno of the failure, 0 on success.
int write_all(int fd, const std::string& line) {
  const char* p = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void Log::write(const char* level, const std::string& event, const std::string& text,
                const std::string& rate_key) {
  const double now = now_unix_s();
  std::string suffix;
  if (!rate_key.empty()) {
    Window& w = windows_[rate_key];
    if (now - w.start_s >= 60.0) {
      if (w.suppressed > 0) suffix = " (" + std::to_string(w.suppressed) + " similar messages suppressed)";
      w = Window{now, 0, 0};
    }
    if (w.count >= burst_) {
      ++w.suppressed;
      return;
    }
    ++w.count;
  }
  const std::string line = iso8601_utc(now) + " meander-daemon[" + std::to_string(static_cast<long>(getpid())) +
                           "] " + level + " " + event + ": " + text + suffix + "\n";
  const int fd = fd_ >= 0 ? fd_ : 2;
  const int err = write_all(fd, line);
  if (err == 0) return;
  ++failures_;
  last_failure_ = (fd == 2 ? std::string("stderr") : path_) + ": " + std::strerror(err);
  if (fd != 2 && now - last_stderr_note_s_ >= 60.0) {
    // The operator still hears of it, and of this line, on stderr.
    last_stderr_note_s_ = now;
    write_all(2, iso8601_utc(now) + " meander-daemon[" + std::to_string(static_cast<long>(getpid())) +
                     "] ERROR log_not_written: " + last_failure_ + " (" + std::to_string(failures_) +
                     " line(s) lost so far; this one follows)\n" + line);
  }
}

}  // namespace meander::daemon
