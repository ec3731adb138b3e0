// The daemon's pieces that need no actor runtime: the daemon: config section, analytic forecast
// files, telemetry lines, line framing, status.json and its read-back, the atomic writer, the
// forecast folder watch and the telemetry transports.
#include "apps/daemon_inputs.hpp"
#include "apps/daemon_io.hpp"
#include "apps/plan_outputs.hpp"
#include "apps/report.hpp"
#include "config/daemon_config.hpp"
#include "config/geodesy.hpp"
#include "config/mission_config.hpp"
#include "domain/fields.hpp"
#include "domain/paper_problem.hpp"
#include "domain/planner.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cctype>
#include <random>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace meander;
using namespace meander::daemon;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const char* const kMission =
    "field:   { kind: uniform, u: 0.1, v: 0.0 }\n"
    "vehicle: { speed: 1.0 }\n"
    "domain:  { x: [0, 10], y: [0, 10] }\n"
    "graph:   { spacing: 0.5 }\n"
    "mission: { start: [1, 1], goal: [9, 9] }\n";

std::string with_daemon(const std::string& daemon_body) { return std::string(kMission) + "daemon:\n" + daemon_body; }

/// The ConfigError message parse_daemon_config throws for `text`, or "" when it parses.
std::string daemon_error(const std::string& text) {
  try {
    parse_daemon_config(text, "m.yaml", "/base");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// A fresh empty folder under the system temp folder.
fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("meander_daemon_tests_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

GeoFrame geographic_frame() {
  GeoFrame f;
  f.mapping = std::make_shared<LocalCartesianMapping>(-73.7, 39.3);
  f.epoch_unix_s = parse_utc("2024-06-01T06:00:00Z");
  f.origin_lon_deg = -73.7;
  f.origin_lat_deg = 39.3;
  return f;
}

/// Polls `fds` for up to `ms` and hands the result to `t`, collecting lines until `want` arrived.
std::vector<std::string> pump(TelemetryInput& t, std::size_t want, int ms = 2000) {
  std::vector<std::string> lines, notes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (lines.size() < want && std::chrono::steady_clock::now() < deadline) {
    std::vector<pollfd> fds;
    t.add_fds(fds);
    if (poll(fds.data(), fds.size(), 50) > 0) t.handle(fds, lines, notes);
  }
  return lines;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// daemon: section

TEST_CASE("a daemon section with a FIFO reads with defaults and paths made absolute", "[daemon][config]") {
  const DaemonConfig d = parse_daemon_config(
      with_daemon("  forecast_dir: incoming\n  output_dir: /var/meander\n  telemetry: { fifo: tm.fifo }\n"),
      "m.yaml", "/base");
  CHECK(d.forecast_dir == "/base/incoming");
  CHECK(d.output_dir == "/var/meander");
  CHECK(d.telemetry.kind == TelemetryConfig::Kind::fifo);
  CHECK(d.telemetry.fifo_path == "/base/tm.fifo");
  CHECK(d.heartbeat_s == 10.0);
  CHECK(d.poll_ms == 100);
  CHECK(d.log_path.empty());
  CHECK(d.watch == DaemonConfig::Watch::inotify);
  CHECK(d.forecast_patterns == std::vector<std::string>{"*.nc", "*.field.yaml"});
}

TEST_CASE("a daemon section with a socket binds to loopback unless remote is allowed", "[daemon][config]") {
  const DaemonConfig d = parse_daemon_config(
      with_daemon("  forecast_dir: a\n  output_dir: b\n  telemetry: { socket: { port: 7010 } }\n"
                  "  heartbeat_s: 2.5\n  poll_ms: 20\n  log: logs/daemon.log\n  forecast_watch: poll\n"
                  "  forecast_patterns: \"*.nc\"\n"),
      "m.yaml", "/base");
  CHECK(d.telemetry.kind == TelemetryConfig::Kind::socket);
  CHECK(d.telemetry.port == 7010);
  CHECK(d.telemetry.bind_address == "127.0.0.1");
  CHECK(d.heartbeat_s == 2.5);
  CHECK(d.poll_ms == 20);
  CHECK(d.log_path == "/base/logs/daemon.log");
  CHECK(d.watch == DaemonConfig::Watch::poll);
  CHECK(d.forecast_patterns == std::vector<std::string>{"*.nc"});

  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: b\n"
                                      "  telemetry: { socket: { port: 7010, bind: 0.0.0.0 } }\n")),
             Contains("m.yaml: daemon.telemetry.socket.bind: '0.0.0.0' is not a loopback address") &&
                 Contains("allow_remote: true") && Contains("(line 9)"));
  const DaemonConfig remote = parse_daemon_config(
      with_daemon("  forecast_dir: a\n  output_dir: b\n"
                  "  telemetry: { socket: { port: 7010, bind: 0.0.0.0, allow_remote: true } }\n"),
      "m.yaml", "/base");
  CHECK(remote.telemetry.bind_address == "0.0.0.0");
  CHECK(parse_daemon_config(with_daemon("  forecast_dir: a\n  output_dir: b\n"
                                        "  telemetry: { socket: { port: 0, bind: localhost } }\n"),
                            "m.yaml", "/base")
            .telemetry.bind_address == "127.0.0.1");
}

TEST_CASE("daemon section errors name the key, the reason and the line", "[daemon][config]") {
  const std::string base = "  forecast_dir: a\n  output_dir: b\n  telemetry: { fifo: t }\n";
  CHECK_THAT(daemon_error(kMission), Contains("m.yaml: daemon: required section is missing"));
  CHECK_THAT(daemon_error(with_daemon(base + "  heartbeat: 5\n")),
             Contains("m.yaml: daemon.heartbeat: unknown key (valid keys:") && Contains("heartbeat_s") &&
                 Contains("(line 10)"));
  CHECK_THAT(daemon_error(with_daemon(base + "  heartbeat_s: fast\n")),
             Contains("daemon.heartbeat_s: must be a number (got 'fast') (line 10)"));
  CHECK_THAT(daemon_error(with_daemon(base + "  heartbeat_s: \"5\"\n")), Contains("daemon.heartbeat_s: must be a number"));
  CHECK_THAT(daemon_error(with_daemon(base + "  heartbeat_s: 0\n")), Contains("daemon.heartbeat_s: must be between 0.1 and 3600"));
  CHECK_THAT(daemon_error(with_daemon(base + "  poll_ms: 12.5\n")), Contains("daemon.poll_ms: must be a whole number"));
  CHECK_THAT(daemon_error(with_daemon(base + "  forecast_watch: fanotify\n")),
             Contains("daemon.forecast_watch: must be inotify or poll (got 'fanotify')"));
  CHECK_THAT(daemon_error(with_daemon(base + "  forecast_patterns: [\"a/*.nc\"]\n")),
             Contains("daemon.forecast_patterns: a pattern matches file names"));
  CHECK_THAT(daemon_error(with_daemon("  output_dir: b\n  telemetry: { fifo: t }\n")),
             Contains("daemon.forecast_dir: required key is missing"));
  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: b\n")),
             Contains("daemon.telemetry: required key is missing"));
  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: a\n  telemetry: { fifo: t }\n")),
             Contains("daemon.output_dir: must differ from daemon.forecast_dir"));
  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: b\n"
                                      "  telemetry: { fifo: t, socket: { port: 1 } }\n")),
             Contains("daemon.telemetry: needs exactly one of fifo"));
  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: b\n  telemetry: { socket: { bind: 127.0.0.1 } }\n")),
             Contains("daemon.telemetry.socket.port: required key is missing"));
  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: b\n  telemetry: { socket: { port: 70000 } }\n")),
             Contains("daemon.telemetry.socket.port: must be between 0 and 65535"));
  CHECK_THAT(daemon_error(with_daemon("  forecast_dir: a\n  output_dir: b\n  telemetry: { socket: { port: 1, bind: ground } }\n")),
             Contains("daemon.telemetry.socket.bind: must be an IPv4 address"));
  CHECK_THAT(daemon_error(with_daemon(base + "  poll_ms: 100\n  poll_ms: 200\n")), Contains("daemon.poll_ms: appears more than once"));
  CHECK_THAT(daemon_error(std::string(kMission) + "daemon: [1, 2]\n"), Contains("daemon: must be a map of keys"));
  CHECK_THAT(daemon_error("daemon: {\n"), Contains("m.yaml: YAML syntax error"));
}

TEST_CASE("a missing or unreadable file is named", "[daemon][config]") {
  CHECK_THROWS_WITH(load_daemon_config("/nonexistent/m.yaml"),
                    Contains("/nonexistent/m.yaml: cannot read the configuration"));
}

TEST_CASE("prepare_daemon_paths checks the folders and creates what it may", "[daemon][config]") {
  const fs::path dir = temp_dir("paths");
  fs::create_directories(dir / "fc");
  DaemonConfig d = parse_daemon_config(
      with_daemon("  forecast_dir: fc\n  output_dir: out/deep\n  telemetry: { fifo: pipe/t.fifo }\n"),
      "m.yaml", dir.string());
  prepare_daemon_paths(d, /*create=*/false);
  CHECK_FALSE(fs::exists(dir / "out"));
  prepare_daemon_paths(d, /*create=*/true);
  CHECK(fs::is_directory(dir / "out" / "deep"));
  CHECK(fs::is_directory(dir / "pipe"));

  write_text(dir / "pipe" / "t.fifo", "not a fifo");
  CHECK_THROWS_WITH(prepare_daemon_paths(d), Contains("daemon.telemetry.fifo:") && Contains("is not a FIFO"));
  d.forecast_dir = (dir / "missing").string();
  CHECK_THROWS_WITH(prepare_daemon_paths(d), Contains("m.yaml: daemon.forecast_dir:") && Contains("does not exist"));
  fs::remove_all(dir);
}

TEST_CASE("forecast names: patterns match, temporary and partial names never do", "[daemon][config]") {
  DaemonConfig d;
  CHECK(is_forecast_name(d, "hycom_2024060100.nc"));
  CHECK(is_forecast_name(d, "jet.field.yaml"));
  CHECK_FALSE(is_forecast_name(d, ".hycom.nc"));
  CHECK_FALSE(is_forecast_name(d, "hycom.nc.tmp"));
  CHECK_FALSE(is_forecast_name(d, "hycom.nc.part"));
  CHECK_FALSE(is_forecast_name(d, "hycom.nc~"));
  CHECK_FALSE(is_forecast_name(d, "notes.txt"));
  CHECK_FALSE(is_forecast_name(d, "mission.yaml"));
  CHECK(is_analytic_forecast_name("jet.field.yaml"));
  CHECK_FALSE(is_analytic_forecast_name("hycom.nc"));
}

// ---------------------------------------------------------------------------------------------
// Analytic forecast files

TEST_CASE("an analytic forecast file reads like the mission's field section", "[daemon][forecast]") {
  const fs::path dir = temp_dir("analytic");
  const MissionConfig m = parse_mission_config(kMission, "m.yaml");
  write_text(dir / "a.field.yaml", "# a stronger current\nfield: { kind: uniform, u: 0.3, v: -0.1 }\n");
  const FieldConfig f = load_analytic_forecast((dir / "a.field.yaml").string(), m);
  CHECK(f.kind == FieldConfig::Kind::uniform);
  CHECK(f.velocity.x() == 0.3);
  CHECK(f.velocity.y() == -0.1);

  write_text(dir / "b.field.yaml", "field:\n  kind: uniform\n  u: 0.3\n  w: 1\n");
  CHECK_THROWS_WITH(load_analytic_forecast((dir / "b.field.yaml").string(), m),
                    Contains("b.field.yaml: field.w:") && Contains("(line 4)"));
  write_text(dir / "c.field.yaml", "field: { kind: uniform, u: 0.3, v: 0 }\nvehicle: { speed: 2 }\n");
  CHECK_THROWS_WITH(load_analytic_forecast((dir / "c.field.yaml").string(), m),
                    Contains("c.field.yaml: vehicle: unknown key (valid keys: field)"));
  write_text(dir / "d.field.yaml", "field: { kind: forecast, files: [x.nc] }\n");
  CHECK_THROWS_WITH(load_analytic_forecast((dir / "d.field.yaml").string(), m),
                    Contains("d.field.yaml: field.kind: an analytic forecast file cannot be of kind forecast"));
  write_text(dir / "e.field.yaml", "field: { kind: uniform, u: 0.3, v: 0 ");
  CHECK_THROWS_WITH(load_analytic_forecast((dir / "e.field.yaml").string(), m),
                    Contains("e.field.yaml: YAML syntax error"));
  CHECK_THROWS_WITH(load_analytic_forecast((dir / "none.field.yaml").string(), m),
                    Contains("none.field.yaml: cannot read the analytic forecast"));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Telemetry lines

TEST_CASE("planar telemetry lines give planning-frame fixes and battery readings", "[daemon][telemetry]") {
  const GeoFrame planar;
  TelemetryRecord r;
  REQUIRE_FALSE(parse_telemetry_line(R"({"time": 2.5, "x": 3, "y": 4, "battery_wh": 120.5})", planar, r));
  CHECK(r.time == 2.5);
  REQUIRE(r.position);
  CHECK(r.position->x() == 3.0);
  CHECK(r.position->y() == 4.0);
  REQUIRE(r.battery_wh);
  CHECK(*r.battery_wh == 120.5);

  REQUIRE_FALSE(parse_telemetry_line(R"({"time": 3, "battery_wh": 99})", planar, r));
  CHECK_FALSE(r.position);
  REQUIRE_FALSE(parse_telemetry_line(R"({"time": 3, "x": 1, "y": 1})", planar, r));
  CHECK_FALSE(r.battery_wh);
}

TEST_CASE("bad telemetry lines are refused with the key and the reason", "[daemon][telemetry]") {
  const GeoFrame planar;
  const GeoFrame geo = geographic_frame();
  TelemetryRecord r;
  r.time = -7.0;
  auto reason = [&](const std::string& line, const GeoFrame& f) {
    const auto e = parse_telemetry_line(line, f, r);
    return e ? *e : std::string("accepted");
  };
  CHECK_THAT(reason("not json", planar), Contains("not JSON"));
  CHECK_THAT(reason("[1, 2]", planar), Contains("not a JSON object"));
  CHECK_THAT(reason(R"({"x": 1, "y": 2})", planar), Contains("time: missing"));
  CHECK_THAT(reason(R"({"time": "2024-06-01T12:00:00Z", "x": 1, "y": 2})", planar),
             Contains("time: a UTC time needs a geographic mission"));
  CHECK_THAT(reason(R"({"time": true, "x": 1, "y": 2})", planar), Contains("time: must be a UTC text or a number"));
  CHECK_THAT(reason(R"({"time": 1, "x": 1})", planar), Contains("y: missing"));
  CHECK_THAT(reason(R"({"time": 1, "x": "1", "y": 2})", planar), Contains("x: must be a number"));
  CHECK_THAT(reason(R"({"time": 1, "lon": -73, "lat": 39})", planar), Contains("lon: this mission is planar"));
  CHECK_THAT(reason(R"({"time": 1, "battery_wh": -1})", planar), Contains("battery_wh: must be >= 0"));
  CHECK_THAT(reason(R"({"time": 1})", planar), Contains("holds neither a position"));
  CHECK_THAT(reason(R"({"time": 1, "x": 1, "y": 1, "depth": 30})", planar), Contains("depth: unknown key"));
  CHECK_THAT(reason(R"({"time": "yesterday", "lon": -73, "lat": 39})", geo), Contains("time:"));
  CHECK_THAT(reason(R"({"time": 1, "lon": -73, "lat": 95})", geo), Contains("lat: must be within [-90, 90]"));
  CHECK_THAT(reason(R"({"time": 1, "lon": -73, "lat": 39, "x": 0, "y": 0})", geo), Contains("not both"));
  CHECK(r.time == -7.0);  // a refused line leaves the record alone
}

TEST_CASE("geographic telemetry converts lon/lat and UTC to the planning frame", "[daemon][telemetry]") {
  const GeoFrame geo = geographic_frame();
  TelemetryRecord r;
  REQUIRE_FALSE(parse_telemetry_line(R"({"time": "2024-06-01T12:00:00Z", "lon": -73.7, "lat": 39.3})", geo, r));
  CHECK(r.time == 6.0 * 3600.0);
  REQUIRE(r.position);
  CHECK(std::abs(r.position->x()) < 1e-6);
  CHECK(std::abs(r.position->y()) < 1e-6);

  REQUIRE_FALSE(parse_telemetry_line(R"({"time": 60, "lon": 286.3, "lat": 39.4, "battery_wh": 10})", geo, r));
  CHECK(r.time == 60.0);
  double x = 0.0, y = 0.0;
  geo.mapping->to_planar(-73.7, 39.4, x, y);
  CHECK(std::abs(r.position->x() - x) < 1e-6);
  CHECK(std::abs(r.position->y() - y) < 1e-6);
  CHECK(y > 11000.0);  // 0.1 degree north is about 11 km
}

TEST_CASE("LineBuffer frames lines, drops CR and discards an oversized line", "[daemon][telemetry]") {
  LineBuffer b(16);
  std::vector<std::string> lines, errors;
  const std::string part1 = "{\"a\":1}\r\n{\"b\"";
  b.feed(part1.data(), part1.size(), lines, errors);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0] == "{\"a\":1}");
  const std::string part2 = ":2}\n" + std::string(40, 'x') + "\nok\n";
  b.feed(part2.data(), part2.size(), lines, errors);
  REQUIRE(lines.size() == 3);
  CHECK(lines[1] == "{\"b\":2}");
  CHECK(lines[2] == "ok");
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0], Contains("longer than 16 bytes"));
  b.feed("tail", 4, lines, errors);
  CHECK(b.take_rest() == "tail");
  CHECK(b.empty());
}

// ---------------------------------------------------------------------------------------------
// status.json

namespace {

DaemonStatus sample_status() {
  DaemonStatus s;
  s.pid = 4242;
  s.state = "idle";
  s.config_path = "/etc/meander/mission.yaml";
  s.started_unix_s = 1717221600.0;
  s.telemetry = "fifo /run/meander/telemetry";
  s.last_forecast = DaemonStatus::Forecast{"hycom.nc", {"/data/fc/hycom.nc"}, 3, 1717221700.0};
  DaemonStatus::Plan p;
  p.published_unix_s = 1717221800.0;
  p.status = "found";
  p.forecast_version = 3;
  p.forecast_label = "hycom.nc";
  p.depart_time = 3600.0;
  p.arrival_min_time = 7200.0;
  p.arrival_max_time = 9000.0;
  p.waypoints = 12;
  p.goal = Vec2(1000.0, 2000.0);
  p.written = true;
  s.last_plan = p;
  s.last_good_plan = p;
  s.position = DaemonStatus::Fix{3600.0, Vec2(-500.0, 250.0)};
  s.battery = DaemonStatus::Battery{3600.0, 480.0};
  s.has_energy = true;
  s.energy_remaining_wh = 480.0;
  s.energy_needed_wh = 30.0;
  s.energy_margin_wh = 350.0;
  s.energy_sufficient = true;
  s.runtime_counters = {{"plans_published", 5}, {"searches_abandoned", 2}};
  s.daemon_counters = {{"plans_written", 5}};
  return s;
}

}  // namespace

TEST_CASE("status.json names the forecast's provider and the run's age when the plan was made",
          "[daemon][status]") {
  const GeoFrame geo = geographic_frame();
  DaemonStatus s = sample_status();
  s.last_forecast->run_unix_s = 1717200000.0;  // 2024-06-01T00:00:00Z
  s.last_forecast->provider = "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)";
  s.last_forecast->warnings = {"the files of this series name 2 different providers"};
  s.last_plan->forecast_run_unix_s = 1717200000.0;
  s.last_plan->published_unix_s = 1717200000.0 + 7.5 * 3600.0;
  const auto j = nlohmann::json::parse(status_json(s, 1717200000.0 + 9.0 * 3600.0, geo));
  CHECK(j["last_forecast"]["provider"] == "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)");
  CHECK(j["last_forecast"]["run_utc"] == "2024-06-01T00:00:00Z");
  CHECK(j["last_forecast"]["age_h"].get<double>() == Approx(9.0));  // now
  CHECK(j["last_forecast"]["warnings"][0] == "the files of this series name 2 different providers");
  CHECK(j["last_plan"]["forecast_run_utc"] == "2024-06-01T00:00:00Z");
  CHECK(j["last_plan"]["forecast_age_h"].get<double>() == Approx(7.5));  // when the plan was made
}

TEST_CASE("status.json reports forecast, plan, age, battery margin and counters", "[daemon][status]") {
  const GeoFrame geo = geographic_frame();
  DaemonStatus s = sample_status();
  const auto j = nlohmann::json::parse(status_json(s, 1717221830.0, geo));
  CHECK(j["pid"] == 4242);
  CHECK(j["state"] == "idle");
  CHECK(j["frame"] == "geographic");
  CHECK(j["last_forecast"]["label"] == "hycom.nc");
  CHECK(j["last_forecast"]["version"] == 3);
  CHECK(j["last_forecast"]["files"][0] == "/data/fc/hycom.nc");
  CHECK(j["last_forecast"]["run_utc"].is_null());  // the sample's run time is unknown
  CHECK(j["last_forecast"]["coverage_utc"].is_null());
  s.last_forecast->run_unix_s = 1717200000.0;
  s.last_forecast->coverage_begin_unix_s = 1717200000.0;
  s.last_forecast->coverage_end_unix_s = 1717200000.0 + 86400.0;
  const auto with_run = nlohmann::json::parse(status_json(s, 1717221830.0, geo));
  CHECK(with_run["last_forecast"]["run_utc"] == "2024-06-01T00:00:00Z");
  CHECK(with_run["last_forecast"]["coverage_utc"][0] == "2024-06-01T00:00:00Z");
  CHECK(with_run["last_forecast"]["coverage_utc"][1] == "2024-06-02T00:00:00Z");
  CHECK(j["last_forecast"]["provider"].is_null());  // the sample's files name nobody
  CHECK(j["last_forecast"]["warnings"].empty());
  CHECK(j["last_plan"]["forecast_run_utc"].is_null());
  CHECK(j["last_plan"]["forecast_age_h"].is_null());
  CHECK(j["last_plan"]["status"] == "found");
  CHECK(j["last_plan"]["forecast_version"] == 3);
  CHECK(j["last_plan"]["forecast_label"] == "hycom.nc");
  CHECK(j["last_plan"]["departure_utc"] == "2024-06-01T07:00:00Z");
  CHECK(j["last_plan"]["arrival"]["min_utc"] == "2024-06-01T08:00:00Z");
  CHECK(j["last_plan"]["arrival"]["max_utc"] == "2024-06-01T08:30:00Z");
  CHECK(j["last_plan"]["to_fallback"] == false);
  CHECK(j["plan_age_s"].get<double>() == 30.0);
  CHECK(j["battery_margin_wh"].get<double>() == 350.0);
  CHECK(j["energy"]["needed_wh"].get<double>() == 30.0);
  CHECK(j["counters"]["plans_published"] == 5);
  CHECK(j["counters"]["searches_abandoned"] == 2);
  CHECK(j["daemon_counters"]["plans_written"] == 5);
  CHECK(j["position"]["time_utc"] == "2024-06-01T07:00:00Z");
  CHECK(j["position"].contains("lon"));
  CHECK(j["last_error"].is_null());
  CHECK(j["fallback_active"] == false);

  s.last_error = "forecast_rejected: bad.nc: not netCDF";
  s.last_good_plan.reset();
  s.has_energy = false;
  const auto k = nlohmann::json::parse(status_json(s, 1717221830.0, GeoFrame{}));
  CHECK(k["frame"] == "planar");
  CHECK(k["plan_age_s"].is_null());
  CHECK(k["battery_margin_wh"].is_null());
  CHECK(k["last_error"]["message"] == "forecast_rejected: bad.nc: not netCDF");
  CHECK_FALSE(k["last_plan"].contains("departure_utc"));
}

TEST_CASE("a restart reads back forecast, position, battery and the fallback from status.json", "[daemon][status]") {
  const GeoFrame geo = geographic_frame();
  DaemonStatus s = sample_status();
  s.fallback_active = true;
  s.fallback_goal = Vec2(-2000.0, 100.0);
  ResumeState r;
  REQUIRE_FALSE(parse_resume_state(status_json(s, 1717221830.0, geo), geo, r));
  CHECK(r.forecast_files == std::vector<std::string>{"/data/fc/hycom.nc"});
  REQUIRE(r.position);
  CHECK(r.position->time == 3600.0);
  CHECK(std::abs(r.position->position.x() + 500.0) < 1e-3);
  CHECK(std::abs(r.position->position.y() - 250.0) < 1e-3);
  REQUIRE(r.battery);
  CHECK(r.battery->remaining_wh == 480.0);
  CHECK(r.fallback_active);
  CHECK(std::abs(r.fallback_goal.x() + 2000.0) < 1e-3);

  // A moved epoch: the UTC instants stay, planning times shift.
  GeoFrame later = geo;
  later.epoch_unix_s += 1800.0;
  REQUIRE_FALSE(parse_resume_state(status_json(s, 1717221830.0, geo), later, r));
  CHECK(r.position->time == 1800.0);

  CHECK_THAT(*parse_resume_state(status_json(s, 1717221830.0, geo), GeoFrame{}, r),
             Contains("written for a geographic mission, this one is planar"));
  CHECK_THAT(*parse_resume_state("{\"frame\": ", geo, r), Contains("not JSON"));
}

// ---------------------------------------------------------------------------------------------
// Outside data never throws: telemetry lines and status.json as properties over random inputs

namespace {

/// Numbers a JSON library may choke on: overflowing exponents, huge integers, negative zero.
const std::vector<std::string>& hostile_numbers() {
  static const std::vector<std::string> n = {
      "1e999", "-1e400", "1e-999", std::string(400, '9'), "-" + std::string(300, '7'),
      "18446744073709551616", "-9223372036854775809", "0.0000000000000000000000001e-330",
      "-0", "1E+308", "2e308", "NaN", "Infinity", "0x10", "1.", ".5", "01", "+1"};
  return n;
}

/// A random mutation of `base`: a number replaced by a hostile one, a byte changed, inserted
/// or dropped, a cut, deep nesting, invalid UTF-8 or a stray escape.
std::string mutate(const std::string& base, std::mt19937& rng) {
  std::string s = base;
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng)); };
  const int rounds = 1 + static_cast<int>(pick(3));
  for (int k = 0; k < rounds && !s.empty(); ++k) {
    switch (pick(8)) {
      case 0: {  // replace the digits run at a random place with a hostile number
        std::size_t i = pick(s.size());
        while (i < s.size() && !std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
        std::size_t j = i;
        while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == 'e' || s[j] == '-')) ++j;
        if (i < s.size()) s.replace(i, j - i, hostile_numbers()[pick(hostile_numbers().size())]);
        break;
      }
      case 1: s[pick(s.size())] = static_cast<char>(pick(256)); break;
      case 2: s.insert(pick(s.size() + 1), 1, static_cast<char>(pick(256))); break;
      case 3: s.erase(pick(s.size()), 1); break;
      case 4: s.resize(pick(s.size() + 1)); break;
      case 5: s = std::string(200 + pick(2000), '[') + s; break;
      case 6: s.insert(pick(s.size() + 1), "\xff\xfe\xc3"); break;
      default: s.insert(pick(s.size() + 1), "\"\\ud800\\u0000\":"); break;
    }
  }
  return s;
}

}  // namespace

TEST_CASE("no telemetry line makes the parser throw: 20000 random hostile lines", "[daemon][telemetry][property]") {
  const GeoFrame planar;
  const GeoFrame geo = geographic_frame();
  // The lines that killed the daemon (issue 12): a reason, never an exception.
  for (const char* line : {R"({"time": 2, "x": 1e999, "y": 0})", R"({"time": 1e999, "x": 1, "y": 0})",
                           R"({"time": 2, "battery_wh": -1e400})"}) {
    TelemetryRecord r;
    std::optional<std::string> why;
    REQUIRE_NOTHROW(why = parse_telemetry_line(line, planar, r));
    REQUIRE(why);
    CHECK_THAT(*why, Contains("out of range"));
  }
  const std::string huge = R"({"time": )" + std::string(400, '9') + R"(, "x": 1, "y": 2})";
  TelemetryRecord r0;
  CHECK_NOTHROW(parse_telemetry_line(huge, planar, r0));

  const std::vector<std::string> seeds = {
      R"({"time": 2.5, "x": 3, "y": 4, "battery_wh": 120.5})",
      R"({"time": "2024-06-01T09:00:00Z", "lon": -74.0, "lat": 39.42, "battery_wh": 800})",
      R"({"time": 3, "battery_wh": 99})", R"({"time": 7200, "lon": -73.5, "lat": 39.5})"};
  std::mt19937 rng(20261215);
  std::size_t accepted = 0, refused = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::string line = mutate(seeds[static_cast<std::size_t>(i) % seeds.size()], rng);
    for (const GeoFrame* f : {&planar, &geo}) {
      TelemetryRecord r;
      std::optional<std::string> why;
      INFO(line);
      REQUIRE_NOTHROW(why = parse_telemetry_line(line, *f, r));
      if (why) {
        ++refused;
        CHECK_FALSE(why->empty());
      } else {
        ++accepted;  // whatever is accepted is finite and in range
        CHECK(std::isfinite(r.time));
        if (r.position) CHECK((std::isfinite(r.position->x()) && std::isfinite(r.position->y())));
        if (r.battery_wh) CHECK((std::isfinite(*r.battery_wh) && *r.battery_wh >= 0.0));
      }
    }
  }
  CHECK(refused > 0);
  CHECK(accepted > 0);  // the mutations leave some lines valid: the property is not vacuous
}

TEST_CASE("no status.json makes the restart reader throw: 5000 random damaged files", "[daemon][status][property]") {
  const GeoFrame geo = geographic_frame();
  DaemonStatus s = sample_status();
  s.fallback_active = true;
  s.fallback_goal = Vec2(-2000.0, 100.0);
  const std::string good = status_json(s, 1717221830.0, geo);
  ResumeState r;
  // The file that stopped every restart (issue 12): an overflowing number.
  std::string overflow = good;
  overflow.replace(overflow.find("480"), 3, "1e999");
  std::optional<std::string> why;
  REQUIRE_NOTHROW(why = parse_resume_state(overflow, geo, r));
  REQUIRE(why);
  CHECK_THAT(*why, Contains("out of range"));

  std::mt19937 rng(7);
  std::size_t refused = 0;
  for (int i = 0; i < 5000; ++i) {
    const std::string text = mutate(good, rng);
    ResumeState out;
    INFO(text.substr(0, 200));
    REQUIRE_NOTHROW(why = parse_resume_state(text, geo, out));
    if (why) ++refused;
  }
  CHECK(refused > 0);
}

TEST_CASE("a final status.json keeps what a restart resumes from and says why the daemon is not running", "[daemon][status]") {
  const GeoFrame geo = geographic_frame();
  DaemonStatus s = sample_status();
  s.state = "idle";
  s.busy = true;
  const std::string previous = status_json(s, 1717221830.0, geo);
  const std::string text = final_status_json(previous, 4243, "failed", 2, "m.yaml: vehicle.sped: unknown key", 1717222000.0);
  const auto j = nlohmann::json::parse(text);
  CHECK(j["pid"] == 4243);
  CHECK(j["state"] == "failed");
  CHECK(j["updated_unix_s"] == 1717222000.0);
  CHECK(j["exit"]["code"] == 2);
  CHECK(j["exit"]["reason"] == "m.yaml: vehicle.sped: unknown key");
  CHECK(j["last_error"]["message"] == "m.yaml: vehicle.sped: unknown key");
  CHECK(j["counters"]["busy"] == false);
  // What a restart reads back is untouched.
  ResumeState before, after;
  REQUIRE_FALSE(parse_resume_state(previous, geo, before));
  REQUIRE_FALSE(parse_resume_state(text, geo, after));
  CHECK(after.forecast_files == before.forecast_files);
  REQUIRE(after.position);
  CHECK(after.position->position.x() == Approx(before.position->position.x()));
  CHECK(j["last_forecast"] == nlohmann::json::parse(previous)["last_forecast"]);

  // A stop keeps last_error; no file or a damaged one gives the short document.
  const auto stopped = nlohmann::json::parse(final_status_json(previous, 1, "stopped", 0, "SIGTERM", 1.0));
  CHECK(stopped["last_error"] == nlohmann::json::parse(previous)["last_error"]);
  for (const std::string& damaged : {std::string(), std::string("{\"pid\": 1e999"), std::string("[1, 2]"),
                                    previous.substr(0, previous.size() / 2), std::string("\xff\xfe{")}) {
    std::string t;
    REQUIRE_NOTHROW(t = final_status_json(damaged, 7, "failed", 1, "reason \xff", 2.0));
    const auto d = nlohmann::json::parse(t);
    CHECK(d["state"] == "failed");
    CHECK(d["exit"]["code"] == 1);
  }
}

TEST_CASE("the log counts lines it cannot write and never throws", "[daemon][log]") {
  Log log;
  log.open("/dev/full");  // every write: ENOSPC
  CHECK(log.to_file());
  CHECK(log.write_failures() == 0);
  for (int i = 0; i < 3; ++i) REQUIRE_NOTHROW(log.info("plan", "one line"));
  CHECK(log.write_failures() == 3);
  CHECK_THAT(log.last_failure(), Contains("/dev/full") && Contains(std::strerror(ENOSPC)));

  // A log file deleted under the daemon is opened again by check().
  const fs::path dir = temp_dir("log_check");
  const fs::path path = dir / "daemon.log";
  Log file_log;
  file_log.open(path.string());
  file_log.info("start", "first");
  fs::remove(path);
  file_log.check();
  file_log.info("start", "second");
  const std::string text = read_text(path);
  CHECK_THAT(text, Contains("INFO start: second"));
  CHECK(text.find("first") == std::string::npos);
  CHECK(file_log.write_failures() == 0);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Atomic writer

TEST_CASE("write_file_atomic replaces the whole file and leaves no temporary behind", "[daemon][atomic]") {
  const fs::path dir = temp_dir("atomic");
  const fs::path target = dir / "route.json";
  write_file_atomic(target.string(), std::string(100000, 'a'));
  write_file_atomic(target.string(), "short\n");
  CHECK(read_text(target) == "short\n");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    CHECK(e.path().filename() == "route.json");
  }
  CHECK(entries == 1);
  CHECK_THROWS_WITH(write_file_atomic((dir / "missing" / "x.json").string(), "x"), Contains("missing/x.json"));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Inputs

TEST_CASE("the forecast watch reports files renamed in and ignores temporary names", "[daemon][inputs]") {
  for (const auto watch : {DaemonConfig::Watch::inotify, DaemonConfig::Watch::poll}) {
    const fs::path dir = temp_dir(watch == DaemonConfig::Watch::poll ? "watch_poll" : "watch_inotify");
    write_text(dir / "old.nc", "already there");
    DaemonConfig d;
    d.forecast_dir = dir.string();
    d.watch = watch;
    ForecastWatcher w(d);
    CHECK(w.polling() == (watch == DaemonConfig::Watch::poll));
    CHECK(w.newest() == (dir / "old.nc").string());

    write_text(dir / ".new.nc.tmp", "partial");
    write_text(dir / "notes.txt", "not a forecast");
    std::vector<std::string> files, notes;
    for (int i = 0; i < 3; ++i) w.collect(files, notes);  // poll mode needs two steady scans
    CHECK(files.empty());
    fs::rename(dir / ".new.nc.tmp", dir / "new.nc");
    for (int i = 0; i < 3 && files.empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      w.collect(files, notes);
    }
    REQUIRE(files.size() == 1);
    CHECK(files[0] == (dir / "new.nc").string());
    CHECK(notes.empty());
    fs::remove_all(dir);
  }
}

TEST_CASE("FIFO telemetry reads lines from successive writers", "[daemon][inputs]") {
  const fs::path dir = temp_dir("fifo");
  TelemetryConfig t;
  t.kind = TelemetryConfig::Kind::fifo;
  t.fifo_path = (dir / "telemetry").string();
  TelemetryInput in(t);
  CHECK(in.describe() == "fifo " + t.fifo_path);
  for (int writer = 0; writer < 2; ++writer) {
    const int w = open(t.fifo_path.c_str(), O_WRONLY | O_NONBLOCK);
    REQUIRE(w >= 0);
    const std::string text = "{\"n\": " + std::to_string(writer) + "}\nno newline at close";
    REQUIRE(write(w, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
    close(w);
    const auto lines = pump(in, 2);
    REQUIRE(lines.size() == 2);
    CHECK(lines[0] == "{\"n\": " + std::to_string(writer) + "}");
    CHECK(lines[1] == "no newline at close");
  }
  fs::remove_all(dir);
}

TEST_CASE("FIFO telemetry loses no line and no writer sees EPIPE: 3000 writers one after another", "[daemon][inputs][property]") {
  const fs::path dir = temp_dir("fifo_burst");
  TelemetryConfig t;
  t.kind = TelemetryConfig::Kind::fifo;
  t.fifo_path = (dir / "telemetry").string();
  TelemetryInput in(t);
  signal(SIGPIPE, SIG_IGN);  // as the daemon does: a lost reader shows as EPIPE, counted below
  constexpr int kWriters = 3000;
  std::atomic<int> epipe{0}, failed_open{0};
  std::thread writers([&] {
    for (int i = 0; i < kWriters; ++i) {
      const int w = open(t.fifo_path.c_str(), O_WRONLY | O_CLOEXEC);  // blocks until a reader exists
      if (w < 0) {
        ++failed_open;
        continue;
      }
      const std::string line = "{\"n\": " + std::to_string(i) + "}\n";
      if (write(w, line.data(), line.size()) < 0 && errno == EPIPE) ++epipe;
      close(w);
    }
  });
  std::vector<std::string> lines, notes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (static_cast<int>(lines.size()) < kWriters && std::chrono::steady_clock::now() < deadline) {
    std::vector<pollfd> fds;
    in.add_fds(fds);
    if (poll(fds.data(), fds.size(), 50) > 0) in.handle(fds, lines, notes);
  }
  writers.join();
  CHECK(epipe == 0);
  CHECK(failed_open == 0);
  REQUIRE(lines.size() == static_cast<std::size_t>(kWriters));
  for (int i = 0; i < kWriters; ++i) CHECK(lines[static_cast<std::size_t>(i)] == "{\"n\": " + std::to_string(i) + "}");
  fs::remove_all(dir);
}

TEST_CASE("socket telemetry loses no line from 1000 short clients one after another", "[daemon][inputs][property]") {
  TelemetryConfig t;
  t.kind = TelemetryConfig::Kind::socket;
  t.bind_address = "127.0.0.1";
  t.port = 0;  // any free port
  t.max_clients = 2;
  TelemetryInput in(t);
  const int port = in.bound_port();
  REQUIRE(port > 0);
  constexpr int kClients = 1000;
  std::atomic<int> failed{0};
  std::atomic<bool> give_up{false};
  std::thread clients([&] {
    for (int i = 0; i < kClients && !give_up; ++i) {
      const int c = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
      timeval limit{5, 0};  // a failing run ends instead of hanging in connect()
      if (c >= 0) setsockopt(c, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(port));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      const std::string line = "{\"n\": " + std::to_string(i) + "}\n";
      if (c < 0 || connect(c, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
          send(c, line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size()))
        ++failed;
      if (c >= 0) close(c);
    }
  });
  std::vector<std::string> lines, notes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (static_cast<int>(lines.size()) < kClients && std::chrono::steady_clock::now() < deadline) {
    std::vector<pollfd> fds;
    in.add_fds(fds);
    if (poll(fds.data(), fds.size(), 50) > 0) in.handle(fds, lines, notes);
  }
  give_up = true;
  clients.join();
  CHECK(failed == 0);
  CHECK(lines.size() == static_cast<std::size_t>(kClients));  // every line, in any order
  std::sort(lines.begin(), lines.end());
  CHECK(std::adjacent_find(lines.begin(), lines.end()) == lines.end());
  CHECK(in.refused() == 0);  // closed clients never count against max_clients
}

TEST_CASE("socket telemetry listens on loopback and serves several clients", "[daemon][inputs]") {
  TelemetryConfig t;
  t.kind = TelemetryConfig::Kind::socket;
  t.port = 0;
  TelemetryInput in(t);
  REQUIRE(in.bound_port() > 0);
  CHECK(in.describe() == "tcp 127.0.0.1:" + std::to_string(in.bound_port()));
  auto connect_client = [&] {
    const int c = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(in.bound_port()));
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    REQUIRE(connect(c, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    return c;
  };
  const int c1 = connect_client();
  const int c2 = connect_client();
  REQUIRE(write(c1, "one\ntw", 6) == 6);
  REQUIRE(write(c2, "three\n", 6) == 6);
  REQUIRE(write(c1, "o\n", 2) == 2);
  auto lines = pump(in, 3);
  std::sort(lines.begin(), lines.end());
  CHECK(lines == std::vector<std::string>{"one", "three", "two"});
  close(c1);
  close(c2);
}

TEST_CASE("status.json says when the plan on disk leans on a held forecast slice", "[daemon][status]") {
  const GeoFrame geo = geographic_frame();  // epoch 2024-06-01T06:00:00Z
  DaemonStatus s = sample_status();         // departs 07:00Z, arrives 08:00Z .. 08:30Z
  s.last_forecast->coverage_begin_unix_s = geo.epoch_unix_s;
  s.last_forecast->coverage_end_unix_s = geo.epoch_unix_s + 12 * 3600.0;  // to 18:00Z: inside
  const auto inside = nlohmann::json::parse(status_json(s, 1717221830.0, geo));
  CHECK(inside["coverage_warning"].is_null());
  CHECK(inside["last_good_plan"]["coverage"]["leans_on_held_slice"] == false);
  CHECK(inside["last_good_plan"]["coverage"]["held_after_s"].get<double>() == 0.0);

  s.last_forecast->coverage_end_unix_s = geo.epoch_unix_s + 7200.0;  // ends 08:00Z: 30 min held
  const auto held = nlohmann::json::parse(status_json(s, 1717221830.0, geo));
  CHECK(held["last_good_plan"]["coverage"]["forecast_last_utc"] == "2024-06-01T08:00:00Z");
  CHECK(held["last_good_plan"]["coverage"]["route_last_utc"] == "2024-06-01T08:30:00Z");
  CHECK(held["last_good_plan"]["coverage"]["held_after_s"].get<double>() == 1800.0);
  CHECK(held["last_good_plan"]["coverage"]["leans_on_held_slice"] == true);
  REQUIRE(held["coverage_warning"].is_string());
  CHECK(held["coverage_warning"].get<std::string>().find("held 0.5 h past its end (2024-06-01T08:00:00Z)") !=
        std::string::npos);

  // A plan made on an older forecast than the current one: its coverage is not known.
  s.last_good_plan->forecast_version = 2;
  s.last_plan->forecast_version = 2;
  const auto older = nlohmann::json::parse(status_json(s, 1717221830.0, geo));
  CHECK(older["last_good_plan"]["coverage"].is_null());
  CHECK(older["coverage_warning"].is_null());
}

// ---------------------------------------------------------------------------------------------
// meander plan's solve_measured (apps/plan_outputs.hpp): solve()'s route, the refinement timed

namespace {

void require_same_route(const SearchResult& a, const SearchResult& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.arrival.lo == b.arrival.lo);
  CHECK(a.arrival.hi == b.arrival.hi);
  CHECK(a.message == b.message);
  REQUIRE(a.path.size() == b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    CHECK(a.path[i].position.x() == b.path[i].position.x());
    CHECK(a.path[i].position.y() == b.path[i].position.y());
    CHECK(a.path[i].arrival.hi == b.path[i].arrival.hi);
    CHECK(a.path[i].hold == b.path[i].hold);
  }
  REQUIRE(a.refinement.has_value() == b.refinement.has_value());
  if (a.refinement) {
    CHECK(a.refinement->refined_arrival.hi == b.refinement->refined_arrival.hi);
    CHECK(a.refinement->work.cmc == b.refinement->work.cmc);
  }
}

}  // namespace

TEST_CASE("solve_measured gives solve()'s refined route and measures the refinement alone",
          "[plan][refine]") {
  PaperProblemOptions o;
  o.spacing = 0.5;
  o.variance = 0.05;
  const PlanningProblem p = paper_problem(o);
  const SearchResult want = solve(p);
  REQUIRE(want.refinement.has_value());
  REQUIRE(want.refinement->improved);
  CHECK(want.refinement->wall_s < 0.0);  // the domain has no clock
  // The hook meander plan's progress uses: once, with the graph route, before refining.
  int calls = 0;
  double graph_hi = 0.0;
  const SearchResult got = app::solve_measured(p, {}, [&](const SearchResult& g) {
    ++calls;
    graph_hi = g.arrival.hi;
    CHECK_FALSE(g.refinement.has_value());
  });
  require_same_route(got, want);
  CHECK(got.refinement->wall_s >= 0.0);
  CHECK(calls == 1);
  CHECK(graph_hi == got.refinement->graph_arrival.hi);

  PlanningProblem off = p;
  off.refine.enabled = false;
  const SearchResult graph = app::solve_measured(off, {}, [&](const SearchResult&) { ++calls; });
  CHECK_FALSE(graph.refinement.has_value());
  require_same_route(graph, solve(off));
  CHECK(calls == 1);  // no refinement, no refining stage
}

TEST_CASE("solve_measured refines a route found only without the Zermelo cone as solve() does",
          "[plan][refine]") {
  // A cone of 1 degree keeps almost no edge: only the wide search finds a route.
  PlanningProblem z;
  z.field = std::make_shared<UniformField>(Vec2(0.0, 0.0));
  z.graph = std::make_shared<GridGraph>(Rect{0.0, 10.0, 0.0, 5.0}, 0.5, 16);
  z.vehicle_speed = 1.0;
  z.search.algorithm = Algorithm::zastar_tve;
  z.search.dphi_max_rad = 1.0 * kPi / 180.0;
  z.start = Vec2(1.0, 1.0);
  z.goal = Vec2(9.0, 4.0);
  const SearchResult want = solve(z);
  INFO(want.message);
  REQUIRE(want.status == SearchStatus::found);
  REQUIRE(want.message.rfind("found only without the Zermelo cone", 0) == 0);
  REQUIRE(want.refinement.has_value());
  PlanningProblem used;
  const SearchResult graph = solve_graph(z, {}, &used);
  CHECK(used.search.dphi_max_rad == kPi);
  CHECK_FALSE(graph.refinement.has_value());
  require_same_route(app::solve_measured(z), want);
}

TEST_CASE("solve_graph gives the automatic holds for a route found only by holding",
          "[plan][refine]") {
  // Still water, but a keep-out ring closed for the first 2 h walls the start in (it lies in
  // the ring's hole): only holding finds a route.
  PlanningProblem p;
  p.field = std::make_shared<UniformField>(Vec2(0.0, 0.0));
  p.graph = std::make_shared<GridGraph>(Rect{0.0, 10000.0, 0.0, 5000.0}, 500.0, 16);
  p.vehicle_speed = 1.0;
  p.search.algorithm = Algorithm::astar_tve;
  p.start = Vec2(1000.0, 2500.0);
  p.goal = Vec2(9000.0, 2500.0);
  KeepOutZone ring;
  ring.name = "ring";
  ring.closed.push_back({0.0, 7200.0});
  ring.polygons.push_back({{{400.0, 1900.0}, {1600.0, 1900.0}, {1600.0, 3100.0}, {400.0, 3100.0}},
                           {{{700.0, 2200.0}, {1300.0, 2200.0}, {1300.0, 2800.0}, {700.0, 2800.0}}}});
  p.keep_out = std::make_shared<KeepOutSet>(std::vector<KeepOutZone>{ring});
  PlanningProblem used;
  const SearchResult r = solve_graph(p, {}, &used);
  INFO(r.message);
  REQUIRE(r.status == SearchStatus::found);
  REQUIRE(r.message.rfind("found only by holding", 0) == 0);
  const auto holds = automatic_holds(p);
  REQUIRE(holds.has_value());
  CHECK(used.cost.max_hold == holds->max_hold);
  CHECK(used.cost.hold_step == holds->hold_step);
  require_same_route(app::solve_measured(p), solve(p));
  // No fallback: the problem itself.
  PlanningProblem open = p;
  open.keep_out = nullptr;
  PlanningProblem used_open;
  REQUIRE(solve_graph(open, {}, &used_open).status == SearchStatus::found);
  CHECK(used_open.cost.max_hold == 0.0);
}
