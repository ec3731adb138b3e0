// The map's layers (coastline contours, graticule, UTC ticks, goto markers, dive bands) and the
// scan and scenario pictures.
#include "apps/plot_layers.hpp"
#include "apps/report.hpp"
#include "apps/scan_plot.hpp"
#include "apps/scenario_plot.hpp"
#include "apps/svg_canvas.hpp"
#include "domain/fields.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

using meander::Vec2;
namespace plot = meander::plot;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + 1)) ++n;
  return n;
}

/// Every ring is closed: consecutive points, the last back to the first included, are at most
/// one lattice diagonal apart (marching squares steps one cell at a time).
bool closed_and_connected(const plot::Ring& r, double max_step) {
  if (r.size() < 3) return false;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const auto& a = r[k];
    const auto& b = r[(k + 1) % r.size()];
    if (std::hypot(a.first - b.first, a.second - b.second) > max_step) return false;
  }
  return true;
}

/// Start and end tags balance (a cheap well-formedness check; CTest also runs xmllint on files).
void check_balanced(const std::string& svg) {
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(count(svg, "<svg") == 1);
  CHECK(count(svg, "</svg>") == 1);
  CHECK(count(svg, "<g") == count(svg, "</g>"));
  CHECK(count(svg, "<text") == count(svg, "</text>"));
  CHECK(svg.find("nan") == std::string::npos);
  CHECK(svg.find("inf") == std::string::npos);
}

/// A simple equirectangular mapping about (lon0, lat0): enough to place points on the Earth.
struct PlateCarree final : meander::GeoMapping {
  double lon0 = -74.0, lat0 = 39.0;
  double m_per_deg = 111195.0;
  void to_geographic(double x, double y, double& lon, double& lat) const override {
    lat = lat0 + y / m_per_deg;
    lon = lon0 + x / (m_per_deg * std::cos(lat0 * M_PI / 180.0));
  }
  void to_planar(double lon, double lat, double& x, double& y) const override {
    y = (lat - lat0) * m_per_deg;
    x = (lon - lon0) * m_per_deg * std::cos(lat0 * M_PI / 180.0);
  }
  double east_to_x_angle_rad(double, double) const override { return 0.0; }
};

meander::GeoFrame plate_carree_frame() {
  meander::GeoFrame g;
  g.mapping = std::make_shared<PlateCarree>();
  g.epoch_unix_s = 1717221600.0;  // 2024-06-01T06:00:00Z
  g.lon_min_deg = -74.5;
  g.lon_max_deg = -73.5;
  g.lat_min_deg = 38.8;
  g.lat_max_deg = 39.4;
  g.origin_lon_deg = -74.0;
  g.origin_lat_deg = 39.0;
  return g;
}

}  // namespace

TEST_CASE("the contour of a square of land is one closed ring round exactly its nodes", "[plot][contour]") {
  constexpr int n = 7;
  std::vector<double> mask(n * n, 0.0);
  for (int j = 2; j <= 4; ++j)
    for (int i = 2; i <= 4; ++i) mask[j * n + i] = 1.0;
  const auto rings = plot::contour_rings(mask, n, n, 0.5);
  REQUIRE(rings.size() == 1);
  CHECK(closed_and_connected(rings[0], 1.0 + 1e-9));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      INFO("node " << i << ", " << j);
      CHECK(plot::inside_rings(rings, i, j) == (mask[j * n + i] > 0.5));
    }
  // a straight side lies half way between land and sea nodes
  for (const auto& [u, v] : rings[0]) {
    CHECK(u >= 1.5 - 1e-9);
    CHECK(u <= 4.5 + 1e-9);
    CHECK(v >= 1.5 - 1e-9);
    CHECK(v <= 4.5 + 1e-9);
  }
}

TEST_CASE("contours close at the lattice's edge and keep holes and separate islands apart", "[plot][contour]") {
  SECTION("land along the edge closes beyond it") {
    const std::vector<double> mask{1, 1, 0, 0,  //
                                   1, 1, 0, 0,  //
                                   0, 0, 0, 0};
    const auto rings = plot::contour_rings(mask, 4, 3, 0.5);
    REQUIRE(rings.size() == 1);
    CHECK(closed_and_connected(rings[0], 1.0));
    CHECK(plot::inside_rings(rings, 0, 0));
    CHECK(plot::inside_rings(rings, 1, 1));
    CHECK_FALSE(plot::inside_rings(rings, 2, 0));
    CHECK_FALSE(plot::inside_rings(rings, 0, 2));
  }
  SECTION("two islands, two rings") {
    const std::vector<double> mask{1, 0, 0, 0, 1,  //
                                   0, 0, 0, 0, 0};
    CHECK(plot::contour_rings(mask, 5, 2, 0.5).size() == 2);
  }
  SECTION("a lake is a hole under the even-odd rule") {
    std::vector<double> mask(25, 1.0);
    mask[2 * 5 + 2] = 0.0;
    const auto rings = plot::contour_rings(mask, 5, 5, 0.5);
    CHECK(rings.size() == 2);
    CHECK_FALSE(plot::inside_rings(rings, 2, 2));
    CHECK(plot::inside_rings(rings, 1, 1));
  }
  SECTION("nothing above the level, nothing drawn") {
    CHECK(plot::contour_rings(std::vector<double>(12, 0.0), 4, 3, 0.5).empty());
  }
}

TEST_CASE("planar land rings enclose the grid's land cells and run off the map at its edge", "[plot][contour]") {
  meander::GridGraph g(meander::Rect{0, 10, 0, 5}, 1.0, 8);
  for (std::uint32_t j = 0; j < 2; ++j)
    for (std::uint32_t i = 0; i < 3; ++i) g.set_land_cell(i, j, true);  // the lower left corner
  plot::MapView view;
  view.box = g.domain();
  const auto rings = plot::land_rings(view, nullptr, &g);
  REQUIRE(rings.size() == 1);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 9; ++i) {
      INFO("cell " << i << ", " << j);
      CHECK(plot::inside_rings(rings, i + 0.5, j + 0.5) == g.land_cell(i, j));
    }
  // closed outside the domain: no coastline along the frame
  double u_min = 1e9, v_min = 1e9;
  for (const auto& [u, v] : rings[0]) {
    u_min = std::min(u_min, u);
    v_min = std::min(v_min, v);
  }
  CHECK(u_min < 0.0);
  CHECK(v_min < 0.0);
  plot::MapPanel map;
  map.view = view;
  map.w = 200;
  map.h = 100;
  meander::svg::Canvas c;
  plot::draw_land(c, map, rings);
  CHECK(c.str().find("fill-rule=\"evenodd\"") != std::string::npos);
  CHECK(c.str().find("clip-path=\"url(#map-clip)\"") != std::string::npos);
}

TEST_CASE("graticule labels are degrees and minutes with the hemisphere", "[plot][graticule]") {
  CHECK(plot::dms_label(39.0 + 20.0 / 60.0, true) == "39\u00b020\u2032N");
  CHECK(plot::dms_label(-(74.0 + 10.0 / 60.0), false) == "74\u00b010\u2032W");
  CHECK(plot::dms_label(-33.5, true) == "33\u00b030\u2032S");
  CHECK(plot::dms_label(39.0, true, true) == "39\u00b0N");
  CHECK(plot::dms_label(39.0, true) == "39\u00b000\u2032N");
  CHECK(plot::dms_label(39.999999, true) == "40\u00b000\u2032N");  // minutes carry
  CHECK(plot::dms_label(0.0, false) == "0\u00b000\u2032");
  const plot::GeoTicks t = plot::geo_ticks(38.8, 39.8, 6);
  REQUIRE(t.values.size() >= 3);
  CHECK(t.values.size() <= 6);
  CHECK_FALSE(t.whole_degrees);
  for (const double v : t.values) {
    const double minutes = v * 60.0;
    CHECK(std::abs(minutes - std::round(minutes / 10.0) * 10.0) < 1e-6);  // a 10' step
  }
  CHECK(plot::geo_ticks(-80.0, -60.0, 5).whole_degrees);
}

TEST_CASE("UTC ticks fall on whole hours and read as day and hour", "[plot][utc]") {
  meander::GeoFrame g = plate_carree_frame();
  const auto ticks = plot::utc_ticks(g, 0.0, 3 * 86400.0, 6);
  REQUIRE(!ticks.empty());
  CHECK(ticks.size() <= 6);
  for (const auto& t : ticks) {
    CHECK(std::fmod(g.epoch_unix_s + t.t_s, 3600.0) == 0.0);
    CHECK(t.t_s >= 0.0);
  }
  bool midnight = false;
  for (const auto& t : ticks) midnight = midnight || t.label == "Jun 2 00Z";
  CHECK(midnight);
}

TEST_CASE("a geographic plot.svg has the graticule, scale bar, north arrow and numbered goto waypoints", "[plot][report]") {
  meander::PlanningProblem p;
  p.field = std::make_shared<const meander::UniformField>(Vec2(0.1, 0.05));
  p.graph = std::make_shared<const meander::GridGraph>(meander::Rect{-30000, 30000, -20000, 30000}, 2000.0, 16);
  p.vehicle_speed = 0.5;
  p.start = {-20000, -10000};
  p.goal = {20000, 20000};
  meander::SearchResult r;
  r.status = meander::SearchStatus::found;
  r.algorithm = meander::Algorithm::astar_tve;
  for (int k = 0; k <= 8; ++k) {
    const Vec2 pos = p.start + (p.goal - p.start) * (k / 8.0);
    r.path.push_back({pos, meander::kNoVertex, {k * 8000.0, k * 8000.0}, k == 0 ? -1 : 0});
  }
  r.arrival = r.path.back().arrival;
  const meander::GeoFrame geo = plate_carree_frame();
  const std::vector<Vec2> goto_m{r.path[3].position, r.path[6].position, p.goal};
  const std::string svg = meander::plot_svg(p, r, &geo, &goto_m);
  check_balanced(svg);
  CHECK(svg.find("id=\"graticule\"") != std::string::npos);
  CHECK(svg.find("id=\"scale-bar\"") != std::string::npos);
  CHECK(svg.find(" km</text>") != std::string::npos);
  CHECK(svg.find("id=\"north-arrow\"") != std::string::npos);
  CHECK(svg.find("\u2032N</text>") != std::string::npos);  // 39°00′N ...
  CHECK(svg.find("\u2032W</text>") != std::string::npos);
  CHECK(count(svg, "class=\"goto\"") == 3);
  CHECK(svg.find(">2</text>") != std::string::npos);  // the third goto waypoint: G2
  CHECK(svg.find("goto waypoint") != std::string::npos);
  CHECK(svg.find("id=\"leg-currents\"") != std::string::npos);
  CHECK(svg.find("Z</text>") != std::string::npos);  // UTC ticks on the interval strip
  // the planar plot has none of the geographic furniture
  const std::string planar = meander::plot_svg(p, r, nullptr, &goto_m);
  CHECK(planar.find("id=\"scale-bar\"") == std::string::npos);
  CHECK(planar.find("class=\"goto\"") == std::string::npos);
}

TEST_CASE("with several dive profiles each leg is coloured by its band and the legend lists them", "[plot][report]") {
  meander::PlanningProblem p;
  p.field = std::make_shared<const meander::UniformField>(Vec2(0.1, 0.0));
  p.dive_profiles = {p.field, std::make_shared<const meander::UniformField>(Vec2(0.2, 0.0))};
  p.graph = std::make_shared<const meander::GridGraph>(meander::Rect{0, 10, 0, 10}, 1.0, 8);
  p.vehicle_speed = 1.0;
  p.start = {1, 1};
  p.goal = {9, 9};
  meander::SearchResult r;
  r.status = meander::SearchStatus::found;
  r.path = {{Vec2{1, 1}, meander::kNoVertex, {0, 0}, -1},
            {Vec2{4, 4}, meander::kNoVertex, {4, 4}, 0},
            {Vec2{6, 6}, meander::kNoVertex, {7, 7}, 1},
            {Vec2{9, 9}, meander::kNoVertex, {11, 11}, 1}};
  r.arrival = {11, 11};
  const std::string svg = meander::plot_svg(p, r);
  check_balanced(svg);
  CHECK(count(svg, "class=\"leg\" data-profile=\"0\"") == 1);
  CHECK(count(svg, "class=\"leg\" data-profile=\"1\"") == 1);  // one run of two legs
  CHECK(svg.find("route, by dive band:") != std::string::npos);
  CHECK(svg.find(">profile 0</text>") != std::string::npos);
  CHECK(svg.find(">profile 1</text>") != std::string::npos);
  CHECK(svg.find(plot::profile_colour(1)) != std::string::npos);
}

TEST_CASE("the scan picture marks the optimum and says when there is none", "[plot][scan]") {
  meander::ScanResult r;
  for (int k = 0; k <= 4; ++k) {
    meander::ScanPoint pt;
    pt.depart = k;
    pt.status = k == 4 ? meander::SearchStatus::no_route : meander::SearchStatus::found;
    if (k < 4) {
      const double travel = 10.0 + (k - 2) * (k - 2);
      pt.arrival = {k + travel - 1.0, k + travel};
      pt.travel_time = travel;
    } else {
      pt.arrival = {meander::kInfinity, meander::kInfinity};
    }
    r.curve.push_back(pt);
  }
  r.best = 2;
  meander::ScanSettings s;
  s.window_begin = 0;
  s.window_end = 4;
  const std::string svg = meander::plot_scan_svg(r, s, nullptr, "scan <jet>");
  check_balanced(svg);
  CHECK(svg.find("scan &lt;jet&gt;") != std::string::npos);
  CHECK(svg.find("<g id=\"optimum\">") != std::string::npos);
  CHECK(svg.find("optimum: depart t = 2, travel time [9, 10]") != std::string::npos);
  CHECK(count(svg, "class=\"travel-max\"") == 1);
  CHECK(svg.find("<g id=\"scan-no-route\"") != std::string::npos);
  CHECK(svg.find("4 with a route") != std::string::npos);

  // Geographic: UTC on the departure axis, hours on the travel axis.
  const meander::GeoFrame geo = plate_carree_frame();
  meander::ScanResult rg = r;
  for (auto& pt : rg.curve) {
    pt.depart *= 3600.0;
    pt.arrival.lo *= 3600.0;
    pt.arrival.hi *= 3600.0;
  }
  meander::ScanSettings sg{0.0, 4 * 3600.0};
  const std::string g = meander::plot_scan_svg(rg, sg, &geo, "scan");
  check_balanced(g);
  CHECK(g.find("optimum: depart 2024-06-01T08:00:00Z") != std::string::npos);
  CHECK(g.find("Jun 1 08Z") != std::string::npos);
  CHECK(g.find("travel time (h)") != std::string::npos);

  meander::ScanResult none;
  const std::string e = meander::plot_scan_svg(none, s, nullptr, "empty");
  check_balanced(e);
  CHECK(e.find("no departure in the window has a route") != std::string::npos);
  CHECK(e.find("id=\"optimum\"") == std::string::npos);
}

TEST_CASE("the scenario picture has the planned and the flown track and lists the events", "[plot][scenario]") {
  meander::ScenarioPlotData d;
  d.title = "drift & recover";
  d.domain = meander::Rect{0, 10, -4, 4};
  const meander::UniformField field(Vec2(0.3, 0.0));
  d.field = &field;
  d.field_label = "true |c| at start";
  d.start = {1, -3};
  d.goal = {9, 3};
  d.fallback = Vec2{5, -3.5};
  d.plans.push_back({0.0, {Vec2{1, -3}, Vec2{5, 0}, Vec2{9, 3}}, false, 1});
  d.plans.push_back({3.0, {Vec2{3, -2}, Vec2{5, -3.5}}, true, 2});
  d.flown = {{0, Vec2{1, -3}, false}, {2, Vec2{2, -2.5}, false}, {3, Vec2{3, -2}, false},
             {4, Vec2{3.5, -2.2}, true}, {6, Vec2{5, -3.5}, false}};
  d.events = {{3.0, Vec2{3, -2}, "forecast", "forecast v2 loaded"},
              {3.0, Vec2{3, -2}, "fallback", "battery margin -4.2 Wh: to the fallback"},
              {6.0, Vec2{5, -3.5}, "end", "end: fallback"}};
  const std::string svg = meander::plot_scenario_svg(d);
  check_balanced(svg);
  CHECK(svg.find("drift &amp; recover") != std::string::npos);
  CHECK(count(svg, "class=\"flown\"") == 2);  // the fix's jump splits the track
  CHECK(count(svg, "class=\"jump\"") == 1);
  CHECK(count(svg, "class=\"plan\"") == 1);
  CHECK(count(svg, "class=\"plan-last\"") == 1);
  CHECK(svg.find("id=\"fallback\"") != std::string::npos);
  CHECK(count(svg, "class=\"event\"") == 3);
  CHECK(svg.find("forecast v2 loaded") != std::string::npos);
  CHECK(svg.find("t=6  end: fallback") != std::string::npos);
  CHECK(svg.find("id=\"start\"") != std::string::npos);
  CHECK(svg.find("id=\"goal\"") != std::string::npos);
}

TEST_CASE("the glider's nominal position moves along the route with time", "[plot][multiples]") {
  const std::vector<meander::Waypoint> path{{Vec2{0, 0}, meander::kNoVertex, {0, 0}, -1},
                                            {Vec2{10, 0}, meander::kNoVertex, {9, 11}, 0},
                                            {Vec2{10, 10}, meander::kNoVertex, {18, 22}, 0}};
  Vec2 p;
  REQUIRE(plot::position_at(path, -5.0, p));
  CHECK(p == Vec2(0, 0));
  REQUIRE(plot::position_at(path, 5.0, p));
  CHECK(p.x() == Approx(5.0));
  CHECK(p.y() == Approx(0.0));
  REQUIRE(plot::position_at(path, 15.0, p));
  CHECK(p.x() == Approx(10.0));
  CHECK(p.y() == Approx(5.0));
  REQUIRE(plot::position_at(path, 99.0, p));
  CHECK(p == Vec2(10, 10));
  CHECK_FALSE(plot::position_at({}, 0.0, p));
}

TEST_CASE("plot.svg of a found route shows the field at four times over the trip", "[plot][multiples]") {
  meander::PlanningProblem p;
  p.field = std::make_shared<const meander::UniformField>(Vec2(0.1, 0.0));
  p.graph = std::make_shared<const meander::GridGraph>(meander::Rect{0, 10, 0, 10}, 1.0, 8);
  p.vehicle_speed = 1.0;
  p.start = {1, 1};
  p.goal = {9, 9};
  meander::SearchResult r;
  r.status = meander::SearchStatus::found;
  r.path = {{Vec2{1, 1}, meander::kNoVertex, {0, 0}, -1}, {Vec2{9, 9}, meander::kNoVertex, {12, 12}, 0}};
  r.arrival = {12, 12};
  const std::string svg = meander::plot_svg(p, r);
  check_balanced(svg);
  CHECK(count(svg, "<g class=\"snapshot\"") == 4);
  CHECK(count(svg, "class=\"glider\"") == 4);
  CHECK(svg.find(">t = 12</text>") != std::string::npos);
  meander::SearchResult none;
  none.status = meander::SearchStatus::no_route;
  CHECK(meander::plot_svg(p, none).find("small-multiples") == std::string::npos);
}
