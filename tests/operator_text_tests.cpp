// What a pilot reads (issue 10): route.csv of a geographic plan in lon/lat, UTC, hours and
// dive bands; the dive bands in route.json; the progress lines of long commands on stderr.
#include "apps/progress.hpp"
#include "apps/report.hpp"
#include "config/geodesy.hpp"
#include "domain/fields.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace meander;

namespace {

/// A uniform current averaged over a depth band: what GriddedField reports, without a file.
class BandField final : public CurrentField {
 public:
  BandField(Vec2 c, DepthBand b) : inner_(c), band_(b) {}
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override {
    return inner_.velocity(x, y, t, out);
  }
  double max_speed() const noexcept override { return inner_.max_speed(); }
  double time_scale() const noexcept override { return inner_.time_scale(); }
  std::string describe() const override { return "band field " + depth_band_text(band_); }
  std::optional<DepthBand> depth_band() const noexcept override { return band_; }

 private:
  UniformField inner_;
  DepthBand band_;
};

GeoFrame nj_frame() {
  GeoFrame f;
  f.mapping = std::make_shared<LocalCartesianMapping>(-73.7, 39.3);
  f.epoch_unix_s = 1717221600.0;  // 2024-06-01T06:00:00Z
  f.origin_lon_deg = -73.7;
  f.origin_lat_deg = 39.3;
  f.lon_min_deg = -74.5;
  f.lon_max_deg = -72.9;
  f.lat_min_deg = 38.8;
  f.lat_max_deg = 39.8;
  return f;
}

struct Plan {
  PlanningProblem problem;
  SearchResult result;
};

/// Three bands, a route of three legs in profiles 2, 0, 2 with a hold at the second waypoint.
Plan three_band_plan(const GeoFrame& f) {
  Plan p;
  p.problem.dive_profiles = {std::make_shared<BandField>(Vec2{0.1, 0}, DepthBand{0, 15}),
                             std::make_shared<BandField>(Vec2{0.1, 0}, DepthBand{0, 30}),
                             std::make_shared<BandField>(Vec2{0.1, 0}, DepthBand{0, 60})};
  p.problem.field = p.problem.dive_profiles.front();
  p.problem.graph = std::make_shared<GridGraph>(Rect{-40000, 40000, -30000, 30000}, 2000.0, 16);
  p.problem.vehicle_speed = 0.3;
  Vec2 a, b, c, d;
  f.mapping->to_planar(-74.15, 39.45, a.x(), a.y());
  f.mapping->to_planar(-74.0, 39.4, b.x(), b.y());
  f.mapping->to_planar(-73.6, 39.35, c.x(), c.y());
  f.mapping->to_planar(-73.35, 39.30, d.x(), d.y());
  p.problem.start = a;
  p.problem.goal = d;
  p.result.status = SearchStatus::found;
  p.result.depart_time = 0.0;
  p.result.path = {{a, 0, {0.0, 0.0}, -1},
                   {b, 1, {3600.0, 5400.0}, 2},
                   {c, 2, {36000.0, 43200.0}, 0},
                   {d, 3, {90000.0, 100800.0}, 2}};
  p.result.path[2].hold = 7200.0;
  p.result.arrival = {90000.0, 100800.0};
  return p;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("a geographic route.csv gives lon, lat, the UTC interval, hours, the band and holds",
          "[report][operator]") {
  const GeoFrame f = nj_frame();
  const Plan p = three_band_plan(f);
  const auto rows = lines(route_csv(p.problem, p.result, &f));
  REQUIRE(rows.size() == 5);
  CHECK(rows[0] == "index,lon,lat,utc_min,utc_max,hours_min,hours_max,dive_band,hold_h,x_m,y_m");
  // The start: its own position and the departure, no leg, no band.
  CHECK(rows[1].rfind("0,-74.150000,39.450000,2024-06-01T06:00:00Z,2024-06-01T06:00:00Z,0.000,0.000,,,", 0) == 0);
  CHECK(rows[2].rfind("1,-74.000000,39.400000,2024-06-01T07:00:00Z,2024-06-01T07:30:00Z,1.000,1.500,0-60 m,,", 0) == 0);
  CHECK(rows[3].rfind("2,-73.600000,39.350000,2024-06-01T16:00:00Z,2024-06-01T18:00:00Z,10.000,12.000,0-15 m,2.000,", 0) == 0);
  CHECK(rows[4].rfind("3,-73.350000,39.300000,2024-06-02T07:00:00Z,2024-06-02T10:00:00Z,25.000,28.000,0-60 m,,", 0) == 0);
}

TEST_CASE("a planar route.csv keeps its x, y and time units", "[report][operator]") {
  const GeoFrame f = nj_frame();
  const Plan p = three_band_plan(f);
  CHECK(route_csv(p.problem, p.result, nullptr) == route_csv(p.result));
  GeoFrame no_mapping = f;
  no_mapping.mapping.reset();
  CHECK(route_csv(p.problem, p.result, &no_mapping) == route_csv(p.result));
  CHECK(lines(route_csv(p.result))[0] == "index,x,y,t_min,t_max");
}

TEST_CASE("route.json lists the dive bands and gives each leg its band in metres", "[report][operator]") {
  const GeoFrame f = nj_frame();
  const Plan p = three_band_plan(f);
  const auto j = nlohmann::json::parse(route_json(p.problem, p.result, 0.0, &f));
  const auto& bands = j.at("problem").at("dive_bands");
  REQUIRE(bands.size() == 3);
  CHECK(bands[1].at("top_m") == 0.0);
  CHECK(bands[1].at("bottom_m") == 30.0);
  CHECK(bands[1].at("label") == "0-30 m");
  CHECK(bands[2].at("dive_profile") == 2);
  const auto& wps = j.at("waypoints");
  CHECK_FALSE(wps[0].contains("dive_band"));
  CHECK(wps[1].at("dive_band").at("bottom_m") == 60.0);
  CHECK(wps[2].at("dive_band").at("label") == "0-15 m");
  CHECK(wps[2].at("dive_profile") == 0);

  // One band: every leg still says it; a field without depth says nothing.
  Plan one = p;
  one.problem.dive_profiles.resize(1);
  for (auto& w : one.result.path)
    if (w.profile >= 0) w.profile = 0;
  const auto j1 = nlohmann::json::parse(route_json(one.problem, one.result, 0.0, &f));
  CHECK(j1.at("problem").at("dive_bands").size() == 1);
  CHECK(j1.at("waypoints")[3].at("dive_band").at("label") == "0-15 m");
  CHECK_FALSE(j1.at("waypoints")[3].contains("dive_profile"));
  Plan flat = one;
  flat.problem.dive_profiles.clear();
  flat.problem.field = std::make_shared<UniformField>(Vec2{0.1, 0});
  const auto j0 = nlohmann::json::parse(route_json(flat.problem, flat.result, 0.0, &f));
  CHECK_FALSE(j0.at("problem").contains("dive_bands"));
  CHECK_FALSE(j0.at("waypoints")[3].contains("dive_band"));
}

TEST_CASE("depth_band_text names a band and a single depth", "[report][operator]") {
  CHECK(depth_band_text({0, 15}) == "0-15 m");
  CHECK(depth_band_text({2.5, 100}) == "2.5-100 m");
  CHECK(depth_band_text({20, 20}) == "20 m");
}

namespace {

/// What a Progress wrote to a temporary FILE.
struct Captured {
  std::FILE* f = std::tmpfile();
  ~Captured() { std::fclose(f); }
  std::string text() const {
    std::fflush(f);
    std::rewind(f);
    std::string out;
    char buf[256];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
    return out;
  }
};

}  // namespace

TEST_CASE("--quiet progress writes nothing, whatever the work", "[progress]") {
  Captured c;
  REQUIRE(c.f);
  {
    app::Progress p(app::Progress::Level::quiet, c.f, false);
    p.begin("searching");
    const CancelChecker tick = p.ticker();
    for (int i = 0; i < 100000; ++i) CHECK_FALSE(tick());
    p.note("anything", true);
    p.end("done");
    CHECK(p.ticks() == 100000);
  }
  CHECK(c.text().empty());
}

TEST_CASE("--verbose progress writes each stage as it begins and ends", "[progress]") {
  Captured c;
  REQUIRE(c.f);
  {
    app::Progress p(app::Progress::Level::verbose, c.f, false);
    p.begin("reading the forecast");
    p.begin("searching (RZA*TVE)");  // ends the first
    const CancelChecker tick = p.ticker();
    for (int i = 0; i < 1000; ++i) tick();
    p.end("1,000 vertices expanded");
  }
  const auto l = lines(c.text());
  REQUIRE(l.size() >= 4);
  CHECK(l.front() == "meander: reading the forecast ...");
  CHECK(l[1].rfind("meander: reading the forecast: done in ", 0) == 0);
  CHECK(l[2] == "meander: searching (RZA*TVE) ...");
  CHECK(l.back().rfind("meander: searching (RZA*TVE): done in ", 0) == 0);
  CHECK(l.back().find(" s (1,000 vertices expanded)") != std::string::npos);
}

TEST_CASE("a stage counts its ticks in its own unit", "[progress]") {
  Captured c;
  REQUIRE(c.f);
  {
    app::Progress p(app::Progress::Level::verbose, c.f, true);
    p.begin("searching (RZA*TVE)");
    p.begin("refining the route", "waypoint visits");
    // Past the live line's update interval, so the 256th tick writes its count.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const CancelChecker tick = p.ticker();
    for (int i = 0; i < 256; ++i) tick();
    p.end("12 legs costed, converged");
  }
  const std::string t = c.text();
  CHECK(t.find("meander: refining the route: 256 waypoint visits, ") != std::string::npos);
  CHECK(t.find("vertices expanded") == std::string::npos);
  CHECK(t.find("meander: refining the route: done in ") != std::string::npos);
  CHECK(t.find(" s (12 legs costed, converged)") != std::string::npos);
}

TEST_CASE("a live progress line is rewritten in place and cleared at the end", "[progress]") {
  Captured c;
  REQUIRE(c.f);
  {
    app::Progress p(app::Progress::Level::verbose, c.f, true);
    p.begin("searching");
    p.note("12 vertices expanded", true);
    p.end();
  }
  const std::string t = c.text();
  CHECK(t.find("\rmeander: searching: 12 vertices expanded, ") != std::string::npos);
  CHECK(t.find("\033[K") != std::string::npos);
  // The closing line starts on a cleared line, so no live text is left before it.
  CHECK(t.find("\r\033[Kmeander: searching: done in ") != std::string::npos);
}

TEST_CASE("with_commas groups thousands", "[progress]") {
  CHECK(app::with_commas(0) == "0");
  CHECK(app::with_commas(999) == "999");
  CHECK(app::with_commas(1000) == "1,000");
  CHECK(app::with_commas(48210) == "48,210");
  CHECK(app::with_commas(1234567890ULL) == "1,234,567,890");
}
