#include "apps/report.hpp"
#include "domain/fields.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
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
