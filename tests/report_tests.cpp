#include "apps/output_writer.hpp"
#include "apps/report.hpp"
#include "domain/fields.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using meander::Vec2;

meander::PlanningProblem tiny_problem() {
  meander::PlanningProblem p;
  p.field = std::make_shared<meander::UniformField>(Vec2{0.1, 0.0});
  p.graph = std::make_shared<meander::GridGraph>(meander::Rect{0, 4, 0, 3}, 1.0, 8);
  p.vehicle_speed = 0.5;
  p.uncertainty = meander::UncertaintyModel(
      meander::ErrorBounds{0.05, 0.05, meander::ErrorMode::relative, 0.05,
                           meander::ErrorMode::relative},
      {});
  p.search.algorithm = meander::Algorithm::rzastar_tve;
  p.start = Vec2{1.0, 0.0};
  p.goal = Vec2{3.0, 2.0};
  p.depart_time = 0.5;
  return p;
}

meander::SearchResult found_result() {
  meander::SearchResult r;
  r.status = meander::SearchStatus::found;
  r.algorithm = meander::Algorithm::rzastar_tve;
  r.depart_time = 0.5;
  r.path = {
      {Vec2{1.0, 0.0}, 1, {0.5, 0.5}},
      {Vec2{2.0, 1.0}, 6, {3.25, 3.5}},
      {Vec2{3.0, 2.0}, 11, {6.0, 6.75}},
  };
  r.arrival = {6.0, 6.75};
  r.counters.rcfc = 12;
  r.counters.cfc = 96;
  r.counters.cmc = 384;
  r.counters.expanded = 5;
  return r;
}

meander::SearchResult no_route_result() {
  meander::SearchResult r;
  r.status = meander::SearchStatus::no_route;
  r.algorithm = meander::Algorithm::rtve;
  r.depart_time = 0.5;
  r.message = "goal not reachable";  // arrival stays {inf, inf}, path empty
  return r;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + 1)) ++n;
  return n;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string temp_dir() {
  const char* base = std::getenv("TMPDIR");
  return std::string(base && *base ? base : "/tmp");
}

}  // namespace

TEST_CASE("route_json parses back with every required key and the result's values", "[report]") {
  const auto problem = tiny_problem();
  const auto result = found_result();
  const auto j = nlohmann::json::parse(meander::route_json(problem, result, 0.125));

  CHECK(j.at("status") == "found");
  CHECK(j.at("algorithm") == "RZA*TVE");
  CHECK(j.at("departure_time").get<double>() == 0.5);
  CHECK(j.at("arrival_time").at("min").get<double>() == 6.0);
  CHECK(j.at("arrival_time").at("max").get<double>() == 6.75);
  CHECK(j.at("travel_time").at("min").get<double>() == 5.5);
  CHECK(j.at("travel_time").at("max").get<double>() == 6.25);
  CHECK(j.at("wall_time_s").get<double>() == 0.125);
  CHECK_FALSE(j.contains("message"));

  const auto& wps = j.at("waypoints");
  REQUIRE(wps.is_array());
  REQUIRE(wps.size() == 3);
  CHECK(wps[1].at("x").get<double>() == 2.0);
  CHECK(wps[1].at("y").get<double>() == 1.0);
  CHECK(wps[1].at("t_min").get<double>() == 3.25);
  CHECK(wps[1].at("t_max").get<double>() == 3.5);
  CHECK(wps[2].at("t_max").get<double>() == 6.75);

  const auto& c = j.at("counters");
  CHECK(c.at("rcfc").get<std::uint64_t>() == 12);
  CHECK(c.at("cfc").get<std::uint64_t>() == 96);
  CHECK(c.at("cmc").get<std::uint64_t>() == 384);
  CHECK(c.at("expanded").get<std::uint64_t>() == 5);
}

namespace {

/// found_result() as a refinement left it: the graph route arrived at [6.2, 7.0] over 5
/// waypoints, the refined one at [6.0, 6.75] over 3.
meander::SearchResult refined_result(double wall_s) {
  meander::SearchResult r = found_result();
  meander::RefinementReport f;
  f.status = "converged";
  f.improved = true;
  f.graph_arrival = {6.2, 7.0};
  f.refined_arrival = r.arrival;
  f.graph_waypoints = 5;
  f.refined_waypoints = 3;
  f.work.rcfc = 40;
  f.work.cmc = 1280;
  f.budget_cmc = 384;
  f.sweeps = 4;
  f.levels = 2;
  f.wall_s = wall_s;
  r.refinement = f;
  return r;
}

}  // namespace

TEST_CASE("route_json reports the refinement: both arrivals, the gain, its work and time",
          "[report]") {
  const auto plain = nlohmann::json::parse(meander::route_json(tiny_problem(), found_result(), 0.0));
  CHECK_FALSE(plain.contains("refinement"));  // no refinement ran: no block

  const auto j = nlohmann::json::parse(meander::route_json(tiny_problem(), refined_result(0.25), 0.5));
  REQUIRE(j.contains("refinement"));
  const auto& f = j.at("refinement");
  CHECK(f.at("status") == "converged");
  CHECK(f.at("improved") == true);
  CHECK(f.at("graph_arrival").at("min").get<double>() == 6.2);
  CHECK(f.at("graph_arrival").at("max").get<double>() == 7.0);
  CHECK(f.at("refined_arrival").at("max").get<double>() == 6.75);
  // of the graph route's worst-case travel time: (7 - 6.75) / (7 - 0.5)
  CHECK(f.at("gain_percent").get<double>() == Approx(100.0 * 0.25 / 6.5));
  CHECK(f.at("graph_waypoints") == 5);
  CHECK(f.at("refined_waypoints") == 3);
  CHECK(f.at("legs_costed") == 40);
  CHECK(f.at("current_model_calls") == 1280);
  CHECK(f.at("budget") == 384);
  CHECK(f.at("sweeps") == 4);
  CHECK(f.at("levels") == 2);
  CHECK(f.at("wall_s").get<double>() == 0.25);
  CHECK(j.at("arrival_time").at("max").get<double>() == 6.75);  // the published route's
  // not measured: null, not a made-up number
  const auto u = nlohmann::json::parse(meander::route_json(tiny_problem(), refined_result(-1.0), 0.5));
  CHECK(u.at("refinement").at("wall_s").is_null());
}

TEST_CASE("refinement_text says how much earlier the refined route is, or that it was kept",
          "[report]") {
  CHECK(meander::refinement_text(found_result()).empty());
  CHECK(meander::refinement_text(refined_result(0.002)) ==
        "arrival 6.75 (worst case; graph route 7.00, 3.8 % earlier; 3 waypoints; 0.002 s)");
  meander::SearchResult kept = refined_result(-1.0);
  kept.refinement->improved = false;
  kept.refinement->refined_arrival = kept.refinement->graph_arrival;
  CHECK(meander::refinement_text(kept) ==
        "kept the graph route (converged, nothing earlier found; 5 waypoints)");
}

TEST_CASE("route_json keeps the documented key order", "[report]") {
  const auto ordered =
      nlohmann::ordered_json::parse(meander::route_json(tiny_problem(), found_result(), 0.0));
  std::vector<std::string> keys;
  for (const auto& item : ordered.items()) keys.push_back(item.key());
  REQUIRE(keys.size() >= 8);
  CHECK(keys[0] == "status");
  CHECK(keys[1] == "algorithm");
  CHECK(keys[2] == "departure_time");
  CHECK(keys[3] == "arrival_time");
}

TEST_CASE("route_json summarises the problem it solved", "[report]") {
  const auto problem = tiny_problem();
  const auto j = nlohmann::json::parse(meander::route_json(problem, found_result(), 0.0));
  const auto& p = j.at("problem");
  CHECK(p.at("start").at("x").get<double>() == 1.0);
  CHECK(p.at("start").at("y").get<double>() == 0.0);
  CHECK(p.at("goal").at("x").get<double>() == 3.0);
  CHECK(p.at("goal").at("y").get<double>() == 2.0);
  CHECK(p.at("vehicle_speed").get<double>() == 0.5);
  CHECK(p.at("field").get<std::string>() == problem.field->describe());
  CHECK(p.at("grid").at("nx").get<int>() == 5);
  CHECK(p.at("grid").at("ny").get<int>() == 4);
  CHECK(p.at("grid").at("spacing").get<double>() == 1.0);
  CHECK(p.at("grid").at("connectivity").get<int>() == 8);
  const auto& u = p.at("uncertainty");
  CHECK(u.at("description").get<std::string>() == problem.uncertainty.describe());
  CHECK(u.at("current_u").get<double>() == 0.05);
  CHECK(u.at("current_v").get<double>() == 0.05);
  CHECK(u.at("speed").get<double>() == 0.05);
  CHECK(u.at("current_mode") == "relative");
  CHECK(p.at("dphi_max_deg").get<double>() == Approx(30.0));
}

TEST_CASE("route_json names each error mode, forecast included", "[report]") {
  auto problem = tiny_problem();
  problem.uncertainty = meander::UncertaintyModel(
      meander::ErrorBounds{1.0, 1.0, meander::ErrorMode::forecast, 0.02,
                           meander::ErrorMode::absolute},
      {});
  const auto j = nlohmann::json::parse(meander::route_json(problem, found_result(), 0.0));
  const auto& u = j.at("problem").at("uncertainty");
  CHECK(u.at("current_mode") == "forecast");
  CHECK(u.at("speed_mode") == "absolute");
}

TEST_CASE("route_json writes an unreachable arrival as null and keeps the message", "[report]") {
  const auto text = meander::route_json(tiny_problem(), no_route_result(), 0.01);
  CHECK(text.find("inf") == std::string::npos);
  CHECK(text.find("nan") == std::string::npos);
  const auto j = nlohmann::json::parse(text);
  CHECK(j.at("status") == "no_route");
  CHECK(j.at("algorithm") == "RTVE");
  CHECK(j.at("arrival_time").at("min").is_null());
  CHECK(j.at("arrival_time").at("max").is_null());
  CHECK(j.at("travel_time").at("min").is_null());
  CHECK(j.at("waypoints").is_array());
  CHECK(j.at("waypoints").empty());
  CHECK(j.at("message") == "goal not reachable");
}

TEST_CASE("route_json writes a non-finite wall time and waypoint time as null", "[report]") {
  auto result = found_result();
  result.path[1].arrival.hi = std::numeric_limits<double>::quiet_NaN();
  const auto j = nlohmann::json::parse(
      meander::route_json(tiny_problem(), result, std::numeric_limits<double>::infinity()));
  CHECK(j.at("wall_time_s").is_null());
  CHECK(j.at("waypoints")[1].at("t_max").is_null());
  CHECK(j.at("waypoints")[1].at("t_min").get<double>() == 3.25);
}

TEST_CASE("route_json keeps full double precision", "[report]") {
  auto result = found_result();
  result.arrival.lo = 6.123456789012345;
  const auto j = nlohmann::json::parse(meander::route_json(tiny_problem(), result, 0.0));
  CHECK(j.at("arrival_time").at("min").get<double>() == 6.123456789012345);
}

TEST_CASE("route_csv has the header and one row per waypoint", "[report]") {
  const auto csv = meander::route_csv(found_result());
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "index,x,y,t_min,t_max");
  CHECK(lines[1] == "0,1,0,0.5,0.5");
  CHECK(lines[2] == "1,2,1,3.25,3.5");
  CHECK(lines[3] == "2,3,2,6,6.75");
}

TEST_CASE("route_csv writes ten significant digits", "[report]") {
  auto result = found_result();
  result.path.resize(1);
  result.path[0].arrival = {1234.56789012345, 1.0 / 3.0};
  const auto csv = meander::route_csv(result);
  CHECK(csv.find("1234.56789,") != std::string::npos);
  CHECK(csv.find("0.3333333333\n") != std::string::npos);
}

TEST_CASE("route_csv of a result without a path is the header alone", "[report]") {
  CHECK(meander::route_csv(no_route_result()) == "index,x,y,t_min,t_max\n");
}

TEST_CASE("plot_svg of a found route is a complete SVG with the route drawn", "[report]") {
  const auto svg = meander::plot_svg(tiny_problem(), found_result());
  const bool starts = svg.rfind("<svg", 0) == 0 || svg.rfind("<?xml", 0) == 0;
  CHECK(starts);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("</svg>") > svg.size() - 10);
  CHECK(count(svg, "<svg") == 1);
  CHECK(svg.find("id=\"route\"") != std::string::npos);
  CHECK(count(svg, "<polyline") >= 1);
  CHECK(svg.find("id=\"start\"") != std::string::npos);
  CHECK(svg.find("id=\"goal\"") != std::string::npos);
  CHECK(svg.find("RZA*TVE \xE2\x80\x94 found, arrival [6, 6.75]") != std::string::npos);
  CHECK(svg.find("id=\"arrival-band\"") != std::string::npos);
  // self-contained: no scripts, no external references
  CHECK(svg.find("<script") == std::string::npos);
  CHECK(svg.find("href") == std::string::npos);
  CHECK(svg.find("@import") == std::string::npos);
  // every attribute value is finite (inf or nan would make an unrenderable file)
  const std::regex non_finite("=\"[^\"]*(nan|inf)[^\"]*\"", std::regex::icase);
  CHECK_FALSE(std::regex_search(svg, non_finite));
}

TEST_CASE("plot_svg without a route draws no route line and says so", "[report]") {
  const auto svg = meander::plot_svg(tiny_problem(), no_route_result());
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("id=\"route\"") == std::string::npos);
  CHECK(svg.find("<polyline") == std::string::npos);
  CHECK(svg.find("<path") == std::string::npos);
  CHECK(svg.find("no route") != std::string::npos);
  CHECK(svg.find("id=\"start\"") != std::string::npos);
  CHECK(svg.find("id=\"goal\"") != std::string::npos);
  CHECK(svg.find("id=\"arrival-band\"") == std::string::npos);
}

TEST_CASE("plot_svg balances its elements", "[report]") {
  for (const auto& result : {found_result(), no_route_result()}) {
    const auto svg = meander::plot_svg(tiny_problem(), result);
    CHECK(count(svg, "<g") == count(svg, "</g>"));
    CHECK(count(svg, "<text") == count(svg, "</text>"));
    CHECK(count(svg, "<defs>") == count(svg, "</defs>"));
  }
}

TEST_CASE("plot_svg escapes text taken from the result", "[report]") {
  auto result = no_route_result();
  result.message = "start <inside> land & \"blocked\"";
  const auto svg = meander::plot_svg(tiny_problem(), result);
  CHECK(svg.find("<inside>") == std::string::npos);
  CHECK(svg.find("&lt;inside&gt; land &amp; &quot;blocked&quot;") != std::string::npos);
}

TEST_CASE("plot_svg draws land cells of the grid", "[report]") {
  auto problem = tiny_problem();
  auto graph = std::make_shared<meander::GridGraph>(meander::Rect{0, 4, 0, 3}, 1.0, 8);
  graph->set_land_cell(1, 1, true);
  problem.graph = graph;
  const auto svg = meander::plot_svg(problem, found_result());
  CHECK(svg.find("id=\"land\"") != std::string::npos);
  CHECK(meander::plot_svg(tiny_problem(), found_result()).find("id=\"land\"") ==
        std::string::npos);
}

TEST_CASE("plot_svg of the meandering jet stays a reasonable size", "[report]") {
  auto problem = tiny_problem();
  problem.field = std::make_shared<meander::MeanderingJet>();
  problem.graph = std::make_shared<meander::GridGraph>(meander::Rect{0, 10, -4, 4}, 0.25, 16);
  problem.start = Vec2{1.0, -3.0};
  problem.goal = Vec2{9.0, 3.0};
  auto result = found_result();
  result.path = {{Vec2{1.0, -3.0}, 0, {0.5, 0.5}},
                 {Vec2{3.0, -1.0}, 0, {3.0, 3.2}},
                 {Vec2{6.0, 1.0}, 0, {7.0, 7.6}},
                 {Vec2{9.0, 3.0}, 0, {11.0, 12.0}}};
  result.arrival = {11.0, 12.0};
  const auto svg = meander::plot_svg(problem, result);
  CHECK(svg.size() < 1500000);
  CHECK(svg.find("</svg>") != std::string::npos);
  if (const char* out = std::getenv("MEANDER_REPORT_PLOT")) {  // for looking at it
    meander::write_file_atomic(out, svg);
  }
}

TEST_CASE("write_file_atomic writes the content and leaves no temporary file", "[report]") {
  const std::string path = temp_dir() + "/report_tests_" + std::to_string(::getpid()) + ".txt";
  meander::write_file_atomic(path, "first\n");
  meander::write_file_atomic(path, std::string("second\n\0binary", 14));
  CHECK(read_all(path) == std::string("second\n\0binary", 14));
  CHECK_FALSE(std::ifstream(path + ".tmp." + std::to_string(::getpid())).good());
  std::remove(path.c_str());
}

TEST_CASE("write_file_atomic names the path when the directory does not exist", "[report]") {
  const std::string path = temp_dir() + "/meander-no-such-dir-" + std::to_string(::getpid()) +
                           "/route.json";
  try {
    meander::write_file_atomic(path, "{}");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("cannot write " + path) != std::string::npos);
    CHECK(what.find("No such file or directory") != std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Geographic missions

namespace {

constexpr double kEarthRadius_m = 6371000.0;
constexpr double kDegToRad = meander::kPi / 180.0;
constexpr double kLon0_deg = -70.0;
constexpr double kLat0_deg = 40.0;
constexpr double kEpoch_unix_s = 1717243200.0;  // 2024-06-01T12:00:00Z

/// Equirectangular planning frame about (lon0, lat0), its axes turned by `east_to_x_rad` from
/// east/north: (x, y) = R(a) (E, N) with E = R cos(lat0) dlon, N = R dlat (radians).
class TestMapping final : public meander::GeoMapping {
 public:
  explicit TestMapping(double east_to_x_rad = 0.0) : a_rad_(east_to_x_rad) {}
  void to_geographic(double x_m, double y_m, double& lon_deg, double& lat_deg) const override {
    const double e_m = x_m * std::cos(a_rad_) + y_m * std::sin(a_rad_);
    const double n_m = -x_m * std::sin(a_rad_) + y_m * std::cos(a_rad_);
    lon_deg = kLon0_deg + e_m / (kEarthRadius_m * std::cos(kLat0_deg * kDegToRad)) / kDegToRad;
    lat_deg = kLat0_deg + n_m / kEarthRadius_m / kDegToRad;
  }
  void to_planar(double lon_deg, double lat_deg, double& x_m, double& y_m) const override {
    const double e_m =
        kEarthRadius_m * std::cos(kLat0_deg * kDegToRad) * (lon_deg - kLon0_deg) * kDegToRad;
    const double n_m = kEarthRadius_m * (lat_deg - kLat0_deg) * kDegToRad;
    x_m = e_m * std::cos(a_rad_) - n_m * std::sin(a_rad_);
    y_m = e_m * std::sin(a_rad_) + n_m * std::cos(a_rad_);
  }
  double east_to_x_angle_rad(double, double) const override { return a_rad_; }

 private:
  double a_rad_;
};

meander::GeoFrame test_frame(double east_to_x_rad = 0.0) {
  meander::GeoFrame f;
  f.mapping = std::make_shared<TestMapping>(east_to_x_rad);
  f.epoch_unix_s = kEpoch_unix_s;
  f.lon_min_deg = -70.3;
  f.lon_max_deg = -69.7;
  f.lat_min_deg = 39.8;
  f.lat_max_deg = 40.2;
  f.origin_lon_deg = kLon0_deg;
  f.origin_lat_deg = kLat0_deg;
  return f;
}

meander::PlanningProblem geo_problem() {
  meander::PlanningProblem p;
  p.field = std::make_shared<meander::UniformField>(Vec2{0.2, 0.1});  // m/s
  p.graph = std::make_shared<meander::GridGraph>(meander::Rect{-20000, 20000, -15000, 15000},
                                                 2000.0, 8);
  p.vehicle_speed = 0.5;  // m/s
  p.search.algorithm = meander::Algorithm::rzastar_tve;
  p.start = Vec2{-16000.0, -10000.0};
  p.goal = Vec2{16000.0, 12000.0};
  p.depart_time = 0.0;
  return p;
}

meander::SearchResult geo_result() {
  meander::SearchResult r;
  r.status = meander::SearchStatus::found;
  r.algorithm = meander::Algorithm::rzastar_tve;
  r.depart_time = 0.0;
  r.path = {
      {Vec2{-16000.0, -10000.0}, 0, {0.0, 0.0}, -1},
      {Vec2{0.0, 2000.0}, 0, {3600.4, 3900.0}, 0},
      {Vec2{16000.0, 12000.0}, 0, {7261.6, 8000.0}, 1},
  };
  r.arrival = {7261.6, 8000.0};
  return r;
}

/// A current of 0.3 m/s turning about the origin, land north of y = 9 km west of x = 0 (the
/// field's own land status), no data beyond 30 km: something worth looking at.
class CoastField final : public meander::CurrentField {
 public:
  meander::FieldStatus velocity(double x, double y, double, Vec2& out) const noexcept override {
    if (std::hypot(x, y) > 30000.0) return meander::FieldStatus::outside_space;
    if (y > 9000.0 && x < 0.0) return meander::FieldStatus::land;
    const double r = std::max(std::hypot(x, y), 1.0);
    const double s = 0.3 * std::min(r / 8000.0, 1.0);
    out = Vec2{-y / r * s, x / r * s};
    return meander::FieldStatus::ok;
  }
  double max_speed() const noexcept override { return 0.3; }
  double time_scale() const noexcept override { return std::numeric_limits<double>::infinity(); }
  std::string describe() const override { return "test vortex with a coast"; }
};

/// The points of every polygon in the group with the given id.
std::vector<std::vector<std::pair<double, double>>> group_polygons(const std::string& svg,
                                                                   const std::string& id) {
  std::vector<std::vector<std::pair<double, double>>> out;
  const std::size_t begin = svg.find("<g id=\"" + id + "\"");
  if (begin == std::string::npos) return out;
  const std::size_t end = svg.find("</g>", begin);
  const std::string group = svg.substr(begin, end - begin);
  const std::regex polygon("<polygon points=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(group.begin(), group.end(), polygon);
       it != std::sregex_iterator(); ++it) {
    std::istringstream in((*it)[1].str());
    std::vector<std::pair<double, double>> pts;
    double x = 0.0, y = 0.0;
    char comma = 0;
    while (in >> x >> comma >> y) pts.emplace_back(x, y);
    out.push_back(pts);
  }
  return out;
}

}  // namespace

TEST_CASE("route_json with a GeoFrame writes lon/lat of the mapping's inverse", "[report][geo]") {
  const auto frame = test_frame();
  const auto result = geo_result();
  const auto j = nlohmann::json::parse(meander::route_json(geo_problem(), result, 0.0, &frame));
  const auto& wps = j.at("waypoints");
  REQUIRE(wps.size() == 3);
  for (std::size_t k = 0; k < wps.size(); ++k) {
    double lon_deg = 0.0, lat_deg = 0.0;
    frame.mapping->to_geographic(result.path[k].position.x(), result.path[k].position.y(),
                                 lon_deg, lat_deg);
    CHECK(wps[k].at("lon").get<double>() == lon_deg);
    CHECK(wps[k].at("lat").get<double>() == lat_deg);
    // x, y stay planning metres and times seconds
    CHECK(wps[k].at("x").get<double>() == result.path[k].position.x());
    CHECK(wps[k].at("t_min").get<double>() == result.path[k].arrival.lo);
  }
  const double m_per_deg_lat = kEarthRadius_m * kDegToRad;  // 111.195 km
  CHECK(wps[0].at("lon").get<double>() ==
        Approx(kLon0_deg - 16000.0 / (m_per_deg_lat * std::cos(kLat0_deg * kDegToRad))));
  CHECK(wps[0].at("lat").get<double>() == Approx(kLat0_deg - 10000.0 / m_per_deg_lat));
  CHECK(wps[1].at("lon").get<double>() == kLon0_deg);
  // the problem's start and goal too
  CHECK(j.at("problem").at("start").at("lon").get<double>() == wps[0].at("lon").get<double>());
  CHECK(j.at("problem").at("goal").at("lat").get<double>() == wps[2].at("lat").get<double>());
}

TEST_CASE("route_json with a GeoFrame writes UTC for the departure and every arrival",
          "[report][geo]") {
  const auto frame = test_frame();
  const auto j =
      nlohmann::json::parse(meander::route_json(geo_problem(), geo_result(), 0.0, &frame));
  CHECK(j.at("departure_time").get<double>() == 0.0);
  CHECK(j.at("departure_utc") == "2024-06-01T12:00:00Z");
  CHECK(j.at("arrival_time").at("min").get<double>() == 7261.6);
  CHECK(j.at("arrival_time").at("min_utc") == "2024-06-01T14:01:02Z");
  CHECK(j.at("arrival_time").at("max_utc") == "2024-06-01T14:13:20Z");
  const auto& wps = j.at("waypoints");
  CHECK(wps[0].at("t_min_utc") == "2024-06-01T12:00:00Z");
  CHECK(wps[1].at("t_min_utc") == "2024-06-01T13:00:00Z");
  CHECK(wps[1].at("t_max_utc") == "2024-06-01T13:05:00Z");
  CHECK(wps[2].at("t_min_utc") == "2024-06-01T14:01:02Z");
  // documented key order inside a waypoint and next to departure_time
  std::vector<std::string> keys;
  const auto ordered =
      nlohmann::ordered_json::parse(meander::route_json(geo_problem(), geo_result(), 0.0, &frame));
  for (const auto& item : ordered.at("waypoints")[1].items()) keys.push_back(item.key());
  CHECK(keys == std::vector<std::string>{"x", "y", "lon", "lat", "t_min", "t_max", "t_min_utc",
                                         "t_max_utc"});
  keys.clear();
  for (const auto& item : ordered.items()) keys.push_back(item.key());
  REQUIRE(keys.size() >= 4);
  CHECK(keys[2] == "departure_time");
  CHECK(keys[3] == "departure_utc");
}

TEST_CASE("route_json and refinement_text with a GeoFrame give the refinement's arrivals in UTC",
          "[report][geo]") {
  const auto frame = test_frame();
  meander::SearchResult r = geo_result();
  meander::RefinementReport f;
  f.status = "budget";
  f.improved = true;
  f.graph_arrival = {7261.6 + 600.0, 8000.0 + 900.0};
  f.refined_arrival = r.arrival;
  f.refined_waypoints = r.path.size();
  r.refinement = f;
  const auto j = nlohmann::json::parse(meander::route_json(geo_problem(), r, 0.0, &frame));
  CHECK(j.at("refinement").at("graph_arrival").at("max_utc") == "2024-06-01T14:28:20Z");
  CHECK(j.at("refinement").at("refined_arrival").at("max_utc") == "2024-06-01T14:13:20Z");
  CHECK(meander::refinement_text(r, &frame) ==
        "arrival 2024-06-01T14:13:20Z, 2.22 h (worst case; graph route 2.47 h, 10.1 % earlier; 3 waypoints)");
}

TEST_CASE("route_json with a GeoFrame writes an unreachable arrival's UTC as null",
          "[report][geo]") {
  const auto frame = test_frame();
  auto result = no_route_result();
  result.depart_time = 0.0;
  const auto text = meander::route_json(geo_problem(), result, 0.0, &frame);
  CHECK(text.find("inf") == std::string::npos);
  const auto j = nlohmann::json::parse(text);
  CHECK(j.at("arrival_time").at("min_utc").is_null());
  CHECK(j.at("arrival_time").at("max_utc").is_null());
  CHECK(j.at("departure_utc") == "2024-06-01T12:00:00Z");
  CHECK(j.at("waypoints").empty());
}

TEST_CASE("route_json says which frame it is in, with the origin and box when geographic",
          "[report][geo]") {
  const auto frame = test_frame();
  const auto geo =
      nlohmann::json::parse(meander::route_json(geo_problem(), geo_result(), 0.0, &frame));
  const auto& p = geo.at("problem");
  CHECK(p.at("frame") == "geographic");
  CHECK(p.at("origin").at("lon").get<double>() == kLon0_deg);
  CHECK(p.at("origin").at("lat").get<double>() == kLat0_deg);
  CHECK(p.at("box").at("lon_min").get<double>() == -70.3);
  CHECK(p.at("box").at("lon_max").get<double>() == -69.7);
  CHECK(p.at("box").at("lat_min").get<double>() == 39.8);
  CHECK(p.at("box").at("lat_max").get<double>() == 40.2);

  const auto planar = nlohmann::json::parse(meander::route_json(geo_problem(), geo_result(), 0.0));
  CHECK(planar.at("problem").at("frame") == "planar");
  CHECK_FALSE(planar.at("problem").contains("origin"));
  CHECK_FALSE(planar.at("problem").contains("box"));
  CHECK_FALSE(planar.at("problem").at("start").contains("lon"));
  CHECK_FALSE(planar.contains("departure_utc"));
  CHECK_FALSE(planar.at("arrival_time").contains("min_utc"));
  CHECK_FALSE(planar.at("waypoints")[1].contains("lon"));
  CHECK_FALSE(planar.at("waypoints")[1].contains("t_min_utc"));

  // a frame without a mapping cannot place anything: written as planar, not half-filled
  meander::GeoFrame no_mapping = frame;
  no_mapping.mapping.reset();
  CHECK(meander::route_json(geo_problem(), geo_result(), 0.0, &no_mapping) ==
        meander::route_json(geo_problem(), geo_result(), 0.0));
}

TEST_CASE("route_json writes dive_profile only when the problem has several", "[report][geo]") {
  const auto frame = test_frame();
  auto problem = geo_problem();
  const auto one = nlohmann::json::parse(meander::route_json(problem, geo_result(), 0.0, &frame));
  for (const auto& wp : one.at("waypoints")) CHECK_FALSE(wp.contains("dive_profile"));

  problem.dive_profiles = {problem.field};
  const auto single =
      nlohmann::json::parse(meander::route_json(problem, geo_result(), 0.0, &frame));
  for (const auto& wp : single.at("waypoints")) CHECK_FALSE(wp.contains("dive_profile"));

  problem.dive_profiles = {problem.field, std::make_shared<meander::UniformField>(Vec2{0, 0})};
  const auto several =
      nlohmann::json::parse(meander::route_json(problem, geo_result(), 0.0, &frame));
  const auto& wps = several.at("waypoints");
  CHECK_FALSE(wps[0].contains("dive_profile"));  // the start: no leg into it
  CHECK(wps[1].at("dive_profile").get<int>() == 0);
  CHECK(wps[2].at("dive_profile").get<int>() == 1);
}

TEST_CASE("plot_svg with a GeoFrame draws a well-formed map in longitude and latitude",
          "[report][geo]") {
  const auto frame = test_frame();
  const auto svg = meander::plot_svg(geo_problem(), geo_result(), &frame);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("</svg>") > svg.size() - 10);
  CHECK(count(svg, "<svg") == 1);
  CHECK(count(svg, "<g") == count(svg, "</g>"));
  CHECK(count(svg, "<text") == count(svg, "</text>"));
  CHECK(svg.find(">longitude</text>") != std::string::npos);
  CHECK(svg.find(">latitude</text>") != std::string::npos);
  CHECK(svg.find("x (east)") == std::string::npos);
  CHECK(svg.find(">70\xC2\xB0" "00\xE2\x80\xB2W</text>") != std::string::npos);  // 70°00′W
  CHECK(svg.find("|c| (m/s) at departure") != std::string::npos);
  CHECK(svg.find("hours after departure") != std::string::npos);
  CHECK(svg.find("(UTC; departure 2024-06-01T12:00:00Z)") != std::string::npos);
  CHECK(svg.find("arrival [2024-06-01T14:01:02Z, 2024-06-01T14:13:20Z]") != std::string::npos);
  CHECK(svg.find("id=\"route\"") != std::string::npos);
  CHECK(svg.find("id=\"start\"") != std::string::npos);
  CHECK(svg.find("id=\"goal\"") != std::string::npos);
  CHECK(svg.find("id=\"grid-boundary\"") != std::string::npos);
  CHECK(svg.find("id=\"land\"") == std::string::npos);  // uniform field, no land cells
  const std::regex non_finite("=\"[^\"]*(nan|inf)[^\"]*\"", std::regex::icase);
  CHECK_FALSE(std::regex_search(svg, non_finite));
  // a frame without a mapping draws the planar plot
  meander::GeoFrame no_mapping = frame;
  no_mapping.mapping.reset();
  CHECK(meander::plot_svg(geo_problem(), geo_result(), &no_mapping) ==
        meander::plot_svg(geo_problem(), geo_result()));
}

TEST_CASE("plot_svg with a GeoFrame keeps the box's true shape at its mid latitude",
          "[report][geo]") {
  const auto frame = test_frame();
  const auto svg = meander::plot_svg(geo_problem(), geo_result(), &frame);
  const std::regex clip(
      "<clipPath id=\"map-clip\"><rect x=\"[^\"]*\" y=\"[^\"]*\" width=\"([^\"]*)\" "
      "height=\"([^\"]*)\"");
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, clip));
  const double w = std::stod(m[1].str()), h = std::stod(m[2].str());
  const double expected = 0.6 * std::cos(40.0 * kDegToRad) / 0.4;
  CHECK(w / h == Approx(expected).epsilon(0.01));
}

TEST_CASE("plot_svg with a GeoFrame points current arrows in geographic directions",
          "[report][geo]") {
  // The planning frame is turned 30 degrees from east; a current along it is due east in the
  // planning frame's own terms R(30 deg) (1, 0) and must be drawn pointing right (east).
  const double a_rad = 30.0 * kDegToRad;
  const auto frame = test_frame(a_rad);
  auto problem = geo_problem();
  problem.field =
      std::make_shared<meander::UniformField>(Vec2{0.3 * std::cos(a_rad), 0.3 * std::sin(a_rad)});
  const auto arrows = group_polygons(meander::plot_svg(problem, geo_result(), &frame), "arrows");
  REQUIRE(arrows.size() > 10);
  for (const auto& pts : arrows) {
    REQUIRE(pts.size() == 7);
    const double tail_x = 0.5 * (pts[0].first + pts[6].first);
    const double tail_y = 0.5 * (pts[0].second + pts[6].second);
    const double dx = pts[3].first - tail_x, dy = pts[3].second - tail_y;
    CHECK(dx > 5.0);
    CHECK(std::abs(dy) < 0.02 * dx + 0.02);
  }
  // due north in the planning frame's terms R(30 deg) (0, 1): drawn pointing up (SVG y down)
  problem.field = std::make_shared<meander::UniformField>(
      Vec2{-0.3 * std::sin(a_rad), 0.3 * std::cos(a_rad)});
  for (const auto& pts :
       group_polygons(meander::plot_svg(problem, geo_result(), &frame), "arrows")) {
    const double tail_x = 0.5 * (pts[0].first + pts[6].first);
    const double tail_y = 0.5 * (pts[0].second + pts[6].second);
    CHECK(pts[3].second - tail_y < -5.0);
    CHECK(std::abs(pts[3].first - tail_x) < 0.02);
  }
}

TEST_CASE("plot_svg with a GeoFrame draws land from the field and from the grid",
          "[report][geo]") {
  const auto frame = test_frame();
  auto problem = geo_problem();
  problem.field = std::make_shared<CoastField>();
  const auto field_land = meander::plot_svg(problem, geo_result(), &frame);
  CHECK(field_land.find("id=\"land\"") != std::string::npos);
  CHECK(field_land.find("</svg>") > field_land.size() - 10);

  problem = geo_problem();  // uniform field: only the grid's land
  auto graph = std::make_shared<meander::GridGraph>(meander::Rect{-20000, 20000, -15000, 15000},
                                                    2000.0, 8);
  graph->set_land_cell(3, 3, true);
  graph->set_land_cell(4, 3, true);
  problem.graph = graph;
  const auto svg = meander::plot_svg(problem, geo_result(), &frame);
  const std::size_t land = svg.find("id=\"land\"");
  REQUIRE(land != std::string::npos);
  // two neighbouring cells: one smooth coastline ring, filled
  const std::string group = svg.substr(land, svg.find("id=\"grid-boundary\"", land) - land);
  CHECK(count(group, "<path d=") == 1);
  CHECK(count(group, "Z\"") == 1);
}

TEST_CASE("plot_svg with a GeoFrame copes with no route, no grid and no box", "[report][geo]") {
  auto frame = test_frame();
  auto problem = geo_problem();
  const auto no_route = meander::plot_svg(problem, no_route_result(), &frame);
  CHECK(no_route.find("</svg>") > no_route.size() - 10);
  CHECK(no_route.find("id=\"route\"") == std::string::npos);
  CHECK(no_route.find("no route") != std::string::npos);
  // no box: the planar domain's outline mapped to degrees is drawn instead
  frame.lon_min_deg = frame.lon_max_deg = frame.lat_min_deg = frame.lat_max_deg = 0.0;
  problem.graph.reset();
  const auto svg = meander::plot_svg(problem, geo_result(), &frame);
  CHECK(svg.find("</svg>") > svg.size() - 10);
  CHECK(svg.find("longitude") != std::string::npos);
  CHECK(svg.find(">70\xC2\xB0" "00\xE2\x80\xB2W</text>") != std::string::npos);
  CHECK(svg.find("id=\"grid-boundary\"") == std::string::npos);
  const std::regex non_finite("=\"[^\"]*(nan|inf)[^\"]*\"", std::regex::icase);
  CHECK_FALSE(std::regex_search(svg, non_finite));
  CHECK_FALSE(std::regex_search(no_route, non_finite));
}

TEST_CASE("plot_svg with a GeoFrame: the map to look at", "[report][geo]") {
  const auto frame = test_frame();
  auto problem = geo_problem();
  problem.field = std::make_shared<CoastField>();
  auto graph = std::make_shared<meander::GridGraph>(meander::Rect{-20000, 20000, -15000, 15000},
                                                    2000.0, 8);
  graph->mark_land([](const Vec2& c) { return c.y() > 9000.0 && c.x() < 0.0; });
  graph->set_land_cell(14, 4, true);  // an island the field does not know about
  graph->set_land_cell(15, 4, true);
  graph->set_land_cell(15, 5, true);
  problem.graph = graph;
  auto result = geo_result();
  result.path = {{Vec2{-16000.0, -10000.0}, 0, {0.0, 0.0}, -1},
                 {Vec2{-8000.0, -12000.0}, 0, {1600.0, 1700.0}, 0},
                 {Vec2{4000.0, -8000.0}, 0, {4200.0, 4600.0}, 0},
                 {Vec2{14000.0, 2000.0}, 0, {7300.0, 8200.0}, 1},
                 {Vec2{16000.0, 12000.0}, 0, {9400.0, 10900.0}, 1}};
  result.arrival = {9400.0, 10900.0};
  const auto svg = meander::plot_svg(problem, result, &frame);
  CHECK(svg.find("</svg>") > svg.size() - 10);
  CHECK(svg.size() < 1500000);
  if (const char* out = std::getenv("MEANDER_REPORT_GEO_PLOT")) {  // for looking at it
    meander::write_file_atomic(out, svg);
  }
}

// ---------------------------------------------------------------------------------------------
// Output writers

namespace {

std::vector<std::string> file_names(const meander::PlanOutputContext& ctx) {
  std::vector<std::string> names;
  for (const auto& w : meander::output_writers()) names.push_back(w->file_name(ctx));
  return names;
}

std::vector<std::string> applying(const meander::PlanOutputContext& ctx) {
  std::vector<std::string> names;
  for (const auto& w : meander::output_writers())
    if (w->applies(ctx)) names.push_back(w->file_name(ctx));
  return names;
}

const meander::OutputWriter& writer(const meander::PlanOutputContext& ctx, const std::string& file) {
  for (const auto& w : meander::output_writers())
    if (w->file_name(ctx) == file) return *w;
  throw std::logic_error("no writer for " + file);
}

/// A fresh empty folder under TMPDIR.
std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::path(temp_dir()) /
                   ("meander-writers-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("output_writers lists every plan output once, route.json first", "[report][writers]") {
  const auto problem = tiny_problem();
  const auto result = found_result();
  meander::PlanOutputContext ctx(problem, result);
  ctx.outputs.goto_file = "goto_l42.ma";
  CHECK(file_names(ctx) == std::vector<std::string>{"route.json", "route.csv", "plot.svg",
                                                    "route.geojson", "route_waypoints.geojson",
                                                    "goto_waypoints.geojson", "route.gpx",
                                                    "route.kml", "goto_l42.ma",
                                                    "moos_points.txt"});
  std::vector<std::string> operator_files;
  for (const auto& w : meander::output_writers())
    if (w->operator_file()) operator_files.push_back(w->file_name(ctx));
  CHECK(operator_files == std::vector<std::string>{"route.geojson", "route_waypoints.geojson",
                                                   "goto_waypoints.geojson", "route.gpx",
                                                   "route.kml", "goto_l42.ma", "moos_points.txt"});
}

TEST_CASE("a planar plan has route.json, route.csv and plot.svg only", "[report][writers]") {
  const auto problem = tiny_problem();
  const auto result = found_result();
  meander::PlanOutputContext ctx(problem, result);
  ctx.wall_time_s = 0.25;
  CHECK(applying(ctx) == std::vector<std::string>{"route.json", "route.csv", "plot.svg"});
  CHECK(writer(ctx, "route.json").render(ctx) == meander::route_json(problem, result, 0.25));
  CHECK(writer(ctx, "route.csv").render(ctx) == meander::route_csv(result));
  CHECK(writer(ctx, "plot.svg").render(ctx) == meander::plot_svg(problem, result));
  meander::GeoFrame no_mapping = test_frame();
  no_mapping.mapping.reset();
  ctx.geo = &no_mapping;  // a frame that cannot place anything is planar
  CHECK(applying(ctx) == std::vector<std::string>{"route.json", "route.csv", "plot.svg"});
}

TEST_CASE("a geographic plan has the operator files only when a route was found", "[report][writers]") {
  const auto problem = geo_problem();
  const auto frame = test_frame();
  const auto found = geo_result();
  meander::PlanOutputContext ctx(problem, found);
  ctx.geo = &frame;
  CHECK(applying(ctx).size() == 10);
  CHECK(writer(ctx, "route.json").render(ctx) ==
        meander::route_json(problem, found, ctx.wall_time_s, &frame));
  const std::string moos = writer(ctx, "moos_points.txt").render(ctx);
  // MOOS-IvP's own UTM grid by default, ending at the goal; the tangent plane on request.
  CHECK(moos.rfind("// LatOrigin = 40.0000000, LongOrigin = -70.0000000\n// grid: utm (", 0) == 0);
  double goal_lon = 0.0, goal_lat = 0.0, goal_x = 0.0, goal_y = 0.0;
  frame.mapping->to_geographic(16000.0, 12000.0, goal_lon, goal_lat);
  meander::MoosUtmGrid(-70.0, 40.0).to_local(goal_lon, goal_lat, goal_x, goal_y);
  char goal_text[64];
  std::snprintf(goal_text, sizeof goal_text, ":%.1f,%.1f\n", goal_x, goal_y);
  CHECK(moos.find(goal_text) != std::string::npos);
  ctx.outputs.moos_grid = meander::MoosGrid::tangent;
  CHECK(writer(ctx, "moos_points.txt").render(ctx).find(":16000.0,12000.0\n") != std::string::npos);
  ctx.outputs.moos_grid = meander::MoosGrid::utm;
  const std::string goto_list = writer(ctx, "goto_l10.ma").render(ctx);
  CHECK(goto_list.rfind("behavior_name=goto_list\n", 0) == 0);
  CHECK(goto_list.find("num_waypoints(nodim) 2\n") != std::string::npos);  // the start dropped
  // The GIS files: one geometry type per GeoJSON file, the route's waypoints, the goto list
  // with the start (2 goto points + the start), and GPX/KML with the same counts.
  const auto line = nlohmann::json::parse(writer(ctx, "route.geojson").render(ctx));
  REQUIRE(line["features"].size() == 1);
  CHECK(line["features"][0]["geometry"]["type"] == "LineString");
  CHECK(line["features"][0]["geometry"]["coordinates"].size() == found.path.size());
  CHECK(line["features"][0]["properties"]["t_max_utc"] == "2024-06-01T14:13:20Z");
  const auto points = nlohmann::json::parse(writer(ctx, "route_waypoints.geojson").render(ctx));
  CHECK(points["features"].size() == found.path.size());
  const auto gotos = nlohmann::json::parse(writer(ctx, "goto_waypoints.geojson").render(ctx));
  REQUIRE(gotos["features"].size() == 3);
  CHECK(gotos["features"][0]["properties"]["role"] == "start");
  CHECK(gotos["features"][2]["properties"]["role"] == "goal");
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  const std::string gpx = writer(ctx, "route.gpx").render(ctx);
  CHECK(count(gpx, "<rtept ") == found.path.size());
  CHECK(count(gpx, "<wpt ") == 3);
  CHECK(count(writer(ctx, "route.kml").render(ctx), "<Point>") == 3);
  CHECK(gpx.find("<metadata><name>meander RZA*TVE route</name>") != std::string::npos);
  CHECK(gpx.find("<time>2024-06-01T12:00:00Z</time><bounds") != std::string::npos);  // the departure
  // The daemon's plans: the GPX time is the publication, the forecast its label.
  meander::PublicationStamp stamp;
  stamp.published_unix_s = kEpoch_unix_s + 90.0;
  stamp.forecast.label = "hycom_2024060100.nc";
  ctx.publication = stamp;
  const std::string published = writer(ctx, "route.gpx").render(ctx);
  CHECK(published.find("<time>2024-06-01T12:01:30Z</time><bounds") != std::string::npos);
  CHECK(published.find("; forecast hycom_2024060100.nc") != std::string::npos);
  CHECK(nlohmann::json::parse(writer(ctx, "route.geojson").render(ctx))["features"][0]["properties"]["forecast"] ==
        "hycom_2024060100.nc");
  ctx.publication.reset();

  const auto none = no_route_result();
  meander::PlanOutputContext no_route(problem, none);
  no_route.geo = &frame;
  CHECK(applying(no_route) == std::vector<std::string>{"route.json", "route.csv", "plot.svg"});
}

TEST_CASE("the goto list and MOOS points send the glider to the context's goal", "[report][writers]") {
  const auto problem = geo_problem();
  const auto frame = test_frame();
  const auto found = geo_result();
  meander::PlanOutputContext ctx(problem, found);
  ctx.geo = &frame;
  ctx.goal_m = Vec2{16100.0, 12100.0};
  ctx.goal_lonlat_deg = Vec2{-69.5, 40.5};
  ctx.outputs.moos_grid = meander::MoosGrid::tangent;  // the planning metres, as given
  CHECK(writer(ctx, "moos_points.txt").render(ctx).find(":16100.0,12100.0\n") != std::string::npos);
  CHECK(writer(ctx, "goto_l10.ma").render(ctx).find("-6930.0000 4030.0000\n<end:waypoints>") !=
        std::string::npos);
}

TEST_CASE("a goto list of a plan that holds warns that the glider must hold by hand",
          "[report][writers]") {
  const auto problem = geo_problem();
  const auto frame = test_frame();
  auto held = geo_result();
  meander::PlanOutputContext plain(problem, held);
  plain.geo = &frame;
  CHECK(writer(plain, "goto_l10.ma").render(plain).find("WARNING") == std::string::npos);
  held.path[1].hold = 5400.0;
  meander::PlanOutputContext ctx(problem, held);
  ctx.geo = &frame;
  const std::string text = writer(ctx, "goto_l10.ma").render(ctx);
  INFO(text);
  CHECK(text.find("# WARNING: this plan HOLDS 1.50 h at route waypoint 1 (lon ") != std::string::npos);
  CHECK(text.find("hold (loiter) there by hand") != std::string::npos);
}

TEST_CASE("route.json with a publication stamp ends with the daemon's block", "[report][writers]") {
  const auto problem = geo_problem();
  const auto frame = test_frame();
  const auto found = geo_result();
  meander::PlanOutputContext ctx(problem, found);
  ctx.geo = &frame;
  meander::PublicationStamp stamp;
  stamp.plan_number = 3;
  stamp.published_unix_s = kEpoch_unix_s + 60.0;
  stamp.forecast.version = 2;
  stamp.forecast.label = "hycom.nc";
  stamp.forecast.files = {"/data/hycom.nc"};
  stamp.forecast.run_unix_s = kEpoch_unix_s;
  stamp.forecast.coverage_begin_unix_s = kEpoch_unix_s;
  stamp.forecast.coverage_end_unix_s = kEpoch_unix_s + 3600.0;
  stamp.forecast.provider = "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)";
  stamp.forecast.provider_attributes = {{"institution", "Naval Oceanographic Office"}, {"experiment", "93.0"}};
  stamp.to_fallback = true;
  stamp.pid = 4242;
  ctx.publication = stamp;
  // The bytes the daemon wrote by re-parsing route_json and appending its block.
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(meander::route_json(problem, found, ctx.wall_time_s, &frame));
  nlohmann::ordered_json d;
  d["plan_number"] = std::uint64_t{3};
  d["published_utc"] = "2024-06-01T12:01:00Z";
  d["forecast_version"] = std::uint64_t{2};
  d["forecast_label"] = "hycom.nc";
  nlohmann::ordered_json fc;
  fc["version"] = std::uint64_t{2};
  fc["label"] = "hycom.nc";
  fc["files"] = {"/data/hycom.nc"};
  fc["run_utc"] = "2024-06-01T12:00:00Z";
  fc["coverage_utc"] = {"2024-06-01T12:00:00Z", "2024-06-01T13:00:00Z"};
  fc["provider"] = "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)";
  fc["provider_attributes"] = {{"institution", "Naval Oceanographic Office"}, {"experiment", "93.0"}};
  fc["warnings"] = nlohmann::ordered_json::array();
  d["forecast"] = fc;
  d["to_fallback"] = true;
  d["pid"] = 4242L;
  j["daemon"] = d;
  CHECK(writer(ctx, "route.json").render(ctx) == j.dump(2) + "\n");
}

TEST_CASE("route.json of meander plan names its forecast: provider, run, warnings", "[report][writers]") {
  const auto problem = geo_problem();
  const auto frame = test_frame();
  const auto found = geo_result();
  meander::PlanOutputContext ctx(problem, found);
  ctx.geo = &frame;
  CHECK_FALSE(nlohmann::json::parse(writer(ctx, "route.json").render(ctx)).contains("forecast"));
  meander::ForecastId f;
  f.label = "a.nc, b.nc";
  f.files = {"a.nc", "b.nc"};
  f.run_unix_s = kEpoch_unix_s;
  f.warnings = {"the files of this series name 2 different providers"};
  ctx.forecast = f;
  const auto j = nlohmann::json::parse(writer(ctx, "route.json").render(ctx));
  REQUIRE(j.contains("forecast"));
  CHECK(j["forecast"]["files"] == nlohmann::json({"a.nc", "b.nc"}));
  CHECK(j["forecast"]["run_utc"] == "2024-06-01T12:00:00Z");
  CHECK(j["forecast"]["provider"].is_null());  // the files name nobody
  CHECK(j["forecast"]["provider_attributes"].empty());
  CHECK(j["forecast"]["warnings"][0] == "the files of this series name 2 different providers");
  CHECK_FALSE(j.contains("daemon"));
}

TEST_CASE("write_plan_outputs writes what applies and removes what does not", "[report][writers]") {
  const auto dir = fresh_dir("plan");
  const auto problem = geo_problem();
  const auto frame = test_frame();
  const auto found = geo_result();
  meander::PlanOutputContext ctx(problem, found);
  ctx.geo = &frame;
  const auto first = meander::write_plan_outputs(dir, ctx);
  REQUIRE(first.written.size() == 10);
  CHECK(first.written.front() == (dir / "route.json").string());
  CHECK(first.removed.empty());
  for (const auto& w : meander::output_writers())
    CHECK(read_all((dir / w->file_name(ctx)).string()) == w->render(ctx));

  // No route: the operator files of the earlier plan go.
  const auto none = no_route_result();
  meander::PlanOutputContext no_route(problem, none);
  no_route.geo = &frame;
  const auto second = meander::write_plan_outputs(dir, no_route);
  CHECK(second.written == std::vector<std::string>{(dir / "route.json").string(),
                                                   (dir / "route.csv").string(),
                                                   (dir / "plot.svg").string()});
  CHECK(second.removed == std::vector<std::string>{(dir / "route.geojson").string(),
                                                   (dir / "route_waypoints.geojson").string(),
                                                   (dir / "goto_waypoints.geojson").string(),
                                                   (dir / "route.gpx").string(),
                                                   (dir / "route.kml").string(),
                                                   (dir / "goto_l10.ma").string(),
                                                   (dir / "moos_points.txt").string()});
  CHECK_FALSE(std::filesystem::exists(dir / "goto_l10.ma"));
  CHECK_FALSE(std::filesystem::exists(dir / "route.gpx"));

  // A plot of another field must not pass for this plan's.
  no_route.field_is_plans = false;
  const auto third = meander::write_plan_outputs(dir, no_route);
  CHECK(third.removed == std::vector<std::string>{(dir / "plot.svg").string()});
  CHECK(third.written.size() == 2);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  CHECK(files == 2);  // route.json, route.csv: no temporary left
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Honest coverage (issue 10): route.json's coverage block and the terminal summary's warning.

#include "apps/coverage_note.hpp"
#include "domain/gridded_field.hpp"

namespace {

/// A gridded forecast over the test frame's box with two slices, an hour before and after the
/// epoch, holding its first and last slices outside them.
std::shared_ptr<const meander::GriddedField> held_forecast(const meander::GeoFrame& frame) {
  meander::ForecastGrid g;
  g.lon_deg = {-70.4, -69.6};
  g.lat_deg = {39.7, 40.3};
  g.depth_m = {0.0};
  g.time_s = {kEpoch_unix_s - 3600.0, kEpoch_unix_s + 3600.0};
  g.u_mps.assign(8, 0.1f);
  g.v_mps.assign(8, 0.0f);
  meander::GriddedFieldOptions o;
  o.epoch_unix_s = kEpoch_unix_s;
  o.hold_last_slice = true;
  return std::make_shared<const meander::GriddedField>(
      g, meander::DepthBand{0.0, 0.0}, *frame.mapping, meander::Rect{-20000, 20000, -15000, 15000}, o);
}

}  // namespace

TEST_CASE("route_json's coverage block says how far the route leans on a held last slice",
          "[report][geo][coverage]") {
  const meander::GeoFrame frame = test_frame();
  meander::PlanningProblem p = geo_problem();
  p.field = held_forecast(frame);
  const meander::SearchResult r = geo_result();  // arrives 7261.6 .. 8000 s after the epoch
  const auto j = nlohmann::json::parse(meander::route_json(p, r, 0.1, &frame));
  REQUIRE(j.contains("coverage"));
  const auto& c = j["coverage"];
  CHECK(c["forecast_first_utc"] == "2024-06-01T11:00:00Z");
  CHECK(c["forecast_last_utc"] == "2024-06-01T13:00:00Z");
  CHECK(c["route_first_utc"] == "2024-06-01T12:00:00Z");
  CHECK(c["held_before_s"].get<double>() == 0.0);
  CHECK(c["held_after_s"].get<double>() == Approx(8000.0 - 3600.0));
  CHECK(c["leans_on_held_slice"] == true);
  const std::string w = c["warning"].get<std::string>();
  CHECK(w.rfind("WARNING: the route leans on the forecast's last slice held 1.2 h past its end "
                "(2024-06-01T13:00:00Z)", 0) == 0);

  // The terminal summary's line is the same.
  meander::PlanOutputContext ctx(p, r);
  ctx.geo = &frame;
  const auto line = meander::coverage_warning(ctx);
  REQUIRE(line.has_value());
  CHECK(*line == w);
}

TEST_CASE("a route inside the forecast's times has a quiet coverage block, an analytic field none",
          "[report][geo][coverage]") {
  const meander::GeoFrame frame = test_frame();
  meander::PlanningProblem p = geo_problem();
  p.field = held_forecast(frame);
  meander::SearchResult r = geo_result();
  for (auto& w : r.path) w.arrival = {w.arrival.lo / 4.0, w.arrival.hi / 4.0};  // within the hour
  r.arrival = r.path.back().arrival;
  auto j = nlohmann::json::parse(meander::route_json(p, r, 0.1, &frame));
  CHECK(j["coverage"]["leans_on_held_slice"] == false);
  CHECK(j["coverage"]["held_after_s"].get<double>() == 0.0);
  CHECK(j["coverage"]["warning"].is_null());
  meander::PlanOutputContext ctx(p, r);
  ctx.geo = &frame;
  CHECK_FALSE(meander::coverage_warning(ctx).has_value());

  // A departure before the forecast leans on its first slice.
  const meander::CoverageNote before =
      meander::make_coverage_note(kEpoch_unix_s, kEpoch_unix_s + 7200.0, kEpoch_unix_s - 3.0 * 3600.0,
                                  kEpoch_unix_s + 3600.0);
  CHECK(before.held_before_s == Approx(3.0 * 3600.0));
  CHECK(before.warning().find("first slice held 3.0 h before its start (2024-06-01T12:00:00Z)") !=
        std::string::npos);
  // No route (an infinite arrival): only the departure counts.
  CHECK(meander::make_coverage_note(kEpoch_unix_s, kEpoch_unix_s + 7200.0, kEpoch_unix_s,
                                    std::numeric_limits<double>::infinity())
            .held_after_s == 0.0);

  p.field = std::make_shared<meander::UniformField>(Vec2{0.2, 0.1});
  j = nlohmann::json::parse(meander::route_json(p, r, 0.1, &frame));
  CHECK_FALSE(j.contains("coverage"));
  meander::PlanOutputContext planar(p, r);
  CHECK_FALSE(meander::coverage_warning(planar).has_value());
}
