// PlanSession (apps/plan_session.hpp): what follows from the runtime's events, shared by the
// daemon and the scenario runner, checked with a real PlannerRuntime writing into a temporary
// folder. No process, no signal, no timing: every input is followed by wait_idle_and_drain
// (timeouts are only hang guards).
#include "apps/plan_session.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace meander;
using namespace meander::app;
namespace fs = std::filesystem;
using std::chrono::milliseconds;

namespace {

constexpr milliseconds kHangGuard{60000};

MissionConfig jet_mission() {
  return parse_mission_config(
      "field: { kind: meandering_jet }\n"
      "vehicle: { speed: 0.5 }\n"
      "uncertainty: { current: 0.05, speed: 0.05 }\n"
      "domain: { x: [0, 10], y: [-4, 4] }\n"
      "graph: { spacing: 0.5, connectivity: 16 }\n"
      "search: { algorithm: RZA*TVE }\n"
      "mission: { start: [1, -3], goal: [9, 3] }\n"
      "runtime: { threads: 2, slice_expansions: 4 }\n",
      "session_test.yaml");
}

ForecastSource jet(double b0, const std::string& label) {
  ForecastSource s;
  FieldConfig f;
  f.kind = FieldConfig::Kind::meandering_jet;
  f.jet.B0 = b0;
  s.analytic = f;
  s.label = label;
  return s;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("meander_session_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(counter()++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Records what the session told it, in order.
struct Recorder : SessionListener {
  std::vector<std::string> calls;
  std::vector<PublishedPlan> plans;
  void forecast_loaded(const RuntimeEvent& e) override { calls.push_back("loaded " + e.forecast.label); }
  void forecast_rejected(const RuntimeEvent& e) override { calls.push_back("rejected " + e.forecast.label); }
  void fallback_triggered(const RuntimeEvent&) override { calls.push_back("fallback"); }
  void plan(const PublishedPlan& p) override {
    calls.push_back(std::string("plan ") + to_string(p.event.plan.status));
    plans.push_back(p);
  }
};

}  // namespace

TEST_CASE("a session writes each found plan into its folder, route.json last, with the app's block") {
  TempDir dir;
  SessionOutputs out;
  out.dir = dir.path;
  out.stamp = [](const PublishedPlan& p, PublicationStamp& s) {
    s.plan_number = p.written_number;
    s.pid = 99;
  };
  PlanSession session(jet_mission(), out);
  Recorder rec;
  session.runtime().load_forecast(jet(1.2, "jet1.field.yaml"));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));

  REQUIRE(rec.calls == std::vector<std::string>{"loaded jet1.field.yaml", "plan found"});
  REQUIRE(rec.plans.size() == 1);
  const PublishedPlan& p = rec.plans[0];
  CHECK(p.number == 1);
  CHECK(p.written);
  CHECK(p.written_number == 1);
  CHECK(p.write_error.empty());
  CHECK(p.files == std::vector<std::string>{"plot.svg", "route.csv", "route.json"});
  for (const auto& f : p.files) CHECK(fs::file_size(dir.path / f) > 0);
  const auto j = nlohmann::json::parse(slurp(dir.path / "route.json"));
  CHECK(j["status"] == "found");
  CHECK(j["daemon"]["plan_number"] == 1);
  CHECK(j["daemon"]["forecast_label"] == "jet1.field.yaml");  // filled by the session
  CHECK(j["daemon"]["forecast"]["version"] == 1);
  CHECK(j["daemon"]["pid"] == 99);
  // A planar mission writes no operator files.
  CHECK_FALSE(fs::exists(dir.path / "route.geojson"));

  const SessionState& st = session.state();
  REQUIRE(st.forecast);
  CHECK(st.forecast->version == 1);
  CHECK(st.forecast->label == "jet1.field.yaml");
  CHECK(st.forecasts_loaded == 1);
  CHECK(st.plans == 1);
  CHECK(st.plans_written == 1);
  REQUIRE(st.last_good_plan);
  CHECK(st.last_good_plan->number == 1);
}

TEST_CASE("a plan's route.json and plot describe the forecast it ran on, not a newer one of the same name") {
  TempDir dir;
  SessionOutputs out;
  out.dir = dir.path;
  PlanSession session(jet_mission(), out);
  Recorder rec;
  session.runtime().load_forecast(jet(1.2, "jet.field.yaml"));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  const std::string first = slurp(dir.path / "route.json");
  CHECK(first.find("B0=1.2") != std::string::npos);

  session.runtime().load_forecast(jet(0.8, "jet.field.yaml"));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  const std::string second = slurp(dir.path / "route.json");
  CHECK(second.find("B0=0.8") != std::string::npos);
  CHECK(second.find("B0=1.2") == std::string::npos);
  REQUIRE(rec.plans.size() == 2);
  CHECK(rec.plans[1].event.forecast.version == 2);
  CHECK(rec.plans[1].event.snapshot->id.version == 2);
}

TEST_CASE("a rejected forecast and a plan that finds no route leave the last good plan's files") {
  TempDir dir;
  SessionOutputs out;
  out.dir = dir.path;
  PlanSession session(jet_mission(), out);
  Recorder rec;
  session.runtime().load_forecast(jet(1.2, "good"));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  const std::string good = slurp(dir.path / "route.json");

  ForecastSource bad;
  bad.files = {"/nonexistent/forecast.nc"};  // a planar mission takes no netCDF file
  bad.label = "bad.nc";
  session.runtime().load_forecast(bad);
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  CHECK(rec.calls.back() == "rejected bad.nc");
  REQUIRE(session.state().last_rejected);
  CHECK_FALSE(session.state().last_rejected->message.empty());
  CHECK(session.state().forecasts_rejected == 1);
  CHECK(session.state().forecast->label == "good");  // the current forecast is still the good one
  CHECK(slurp(dir.path / "route.json") == good);

  // A fix outside the domain: the search says invalid_start; nothing is written or removed.
  session.runtime().position_fix(1.0, Vec2(-50.0, 0.0));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  REQUIRE(rec.plans.size() == 2);
  CHECK(rec.plans[1].event.plan.status == SearchStatus::invalid_start);
  CHECK_FALSE(rec.plans[1].written);
  CHECK(rec.plans[1].write_error.empty());
  CHECK(slurp(dir.path / "route.json") == good);
  CHECK(fs::exists(dir.path / "plot.svg"));
  CHECK(session.state().last_plan->number == 2);
  CHECK(session.state().last_good_plan->number == 1);
  CHECK(session.state().plans_written == 1);
}

TEST_CASE("a session without a folder writes nothing and still reports every plan") {
  PlanSession session(jet_mission(), SessionOutputs{});
  Recorder rec;
  session.runtime().load_forecast(jet(1.2, "j"));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  REQUIRE(rec.plans.size() == 1);
  CHECK(rec.plans[0].event.plan.status == SearchStatus::found);
  CHECK_FALSE(rec.plans[0].written);
  CHECK(rec.plans[0].files.empty());
  CHECK(session.state().plans_written == 0);
  REQUIRE(session.state().last_good_plan);
}

TEST_CASE("a plan that cannot be written is reported and the session goes on") {
  TempDir dir;
  SessionOutputs out;
  out.dir = dir.path / "missing" / "folder";  // never created: every write fails
  PlanSession session(jet_mission(), out);
  Recorder rec;
  session.runtime().load_forecast(jet(1.2, "j"));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  REQUIRE(rec.plans.size() == 1);
  CHECK_FALSE(rec.plans[0].written);
  CHECK_FALSE(rec.plans[0].write_error.empty());
  CHECK(session.state().plans_written == 0);
  // The next input is still handled.
  session.runtime().position_fix(1.0, Vec2(2.0, -2.5));
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  CHECK(rec.plans.size() == 2);
}

TEST_CASE("stopping a session hands over the events already queued") {
  PlanSession session(jet_mission(), SessionOutputs{});
  Recorder rec;
  session.runtime().load_forecast(jet(1.2, "j"));
  REQUIRE(session.runtime().wait_idle(kHangGuard));
  session.stop(rec);  // not drained before: stop() drains
  CHECK(rec.calls == std::vector<std::string>{"loaded j", "plan found"});
}

TEST_CASE("a geographic plan to the battery fallback sends the goto list and MOOS points to the fallback") {
  TempDir dir;
  // A uniform 0.1 m/s eastward current over [-74, -73] x [39, 40], hourly for two days.
  const fs::path nc = dir.path / "uniform.nc";
  SyntheticForecastSpec spec;
  spec.layout = SyntheticForecastSpec::Layout::hycom;
  spec.lon0_deg = -74.0;
  spec.lon1_deg = -73.0;
  spec.lat0_deg = 39.0;
  spec.lat1_deg = 40.0;
  spec.nlon = 21;
  spec.nlat = 21;
  spec.depths_m = {0.0, 10.0};
  spec.ntimes = 48;
  spec.start_hours = (1717200000.0 - 946684800.0) / 3600.0;  // 2024-06-01T00Z
  spec.velocity_mps = [](double, double, double, double) { return std::pair<double, double>{0.1, 0.0}; };
  write_synthetic_forecast(nc.string(), spec);
  const fs::path out_dir = dir.path / "out";
  fs::create_directories(out_dir);
  const MissionConfig m = parse_mission_config(
      "field: { kind: forecast, files: [" + nc.string() + "] }\n"
      "vehicle: { speed: 0.3 }\n"
      "domain: { lon: [-73.95, -73.05], lat: [39.2, 39.8] }\n"
      "graph: { spacing: 4000, connectivity: 16 }\n"
      "search: { algorithm: A*TVE }\n"
      "mission: { start: { lon: -73.8, lat: 39.5 }, goal: { lon: -73.2, lat: 39.6 }, "
      "departure_time: \"2024-06-01T02:00:00Z\" }\n"
      "energy: { reserve_wh: 100, fallback: { lon: -73.7, lat: 39.3 } }\n"
      "runtime: { threads: 2 }\n",
      (dir.path / "m.yaml").string());
  SessionOutputs out;
  out.dir = out_dir;
  PlanSession session(m, out);
  Recorder rec;
  ForecastSource src;
  src.files = {nc.string()};
  session.runtime().load_forecast(src);
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  REQUIRE(rec.plans.size() == 1);
  REQUIRE(rec.plans[0].written);
  const std::string to_goal = slurp(out_dir / "goto_l10.ma");
  CHECK(to_goal.find("-7312.0000 3936.0000\n<end:waypoints>") != std::string::npos);  // the goal

  // Too little energy for the plan: the monitor diverts to the fallback, which is planned.
  session.runtime().battery_reading(0.0, 100.5);
  REQUIRE(session.wait_idle_and_drain(rec, kHangGuard));
  REQUIRE(session.state().fallbacks == 1);
  REQUIRE(rec.plans.size() >= 2);
  const PublishedPlan& last = rec.plans.back();
  REQUIRE(last.event.to_fallback);
  REQUIRE(last.written);
  const std::string to_fallback = slurp(out_dir / "goto_l10.ma");
  // Its last waypoint is energy.fallback as given (-73.7, 39.3 = -7342.0000 3918.0000).
  CHECK(to_fallback.find("-7342.0000 3918.0000\n<end:waypoints>") != std::string::npos);
  CHECK(to_fallback.find("-7312.0000 3936.0000") == std::string::npos);
  const std::string moos = slurp(out_dir / "moos_points.txt");
  char last_point[64];
  double fallback_x = 0.0, fallback_y = 0.0;  // MOOS's UTM grid (outputs.moos_grid's default)
  MoosUtmGrid(m.geo.origin_lon_deg, m.geo.origin_lat_deg).to_local(-73.7, 39.3, fallback_x, fallback_y);
  std::snprintf(last_point, sizeof last_point, "%.1f,%.1f", fallback_x, fallback_y);
  // The points line ends with it (after ':', or right after "points=" when the refined route
  // in this uniform current is one straight leg from the start).
  INFO(moos << " / " << last_point);
  const auto line = moos.find("points=");
  REQUIRE(line != std::string::npos);
  const std::string points = moos.substr(line, moos.find('\n', line) - line);
  REQUIRE(points.size() >= std::strlen(last_point));
  CHECK(points.compare(points.size() - std::strlen(last_point), std::string::npos, last_point) == 0);
  const char before = points[points.size() - std::strlen(last_point) - 1];
  CHECK((before == ':' || before == '='));
}
