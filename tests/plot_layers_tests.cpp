// The SVG canvas and the plot layers on their own, outside plot_svg.
#include "apps/plot_layers.hpp"
#include "apps/svg_canvas.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <vector>

namespace {

using meander::Vec2;
namespace plot = meander::plot;
namespace svg = meander::svg;

/// A planar map of [0, 10] x [0, 5] drawn into 200 x 100 pixels at (50, 20).
plot::MapPanel planar_panel() {
  plot::MapPanel map;
  map.view.box = meander::Rect{0.0, 10.0, 0.0, 5.0};
  map.x0 = 50.0;
  map.y0 = 20.0;
  map.w = 200.0;
  map.h = 100.0;
  return map;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("svg numbers are locale-free, short and never negative zero", "[report][svg]") {
  CHECK(svg::px(1.50) == "1.5");
  CHECK(svg::px(2.0) == "2");
  CHECK(svg::px(-0.001) == "0");
  CHECK(svg::fixed(-0.0, 1) == "0.0");
  CHECK(svg::human(12345.678) == "12346");
  CHECK(svg::human(0.000123) == "1.230e-04");
  CHECK(svg::xml_escape("a<b & \"c\"") == "a&lt;b &amp; &quot;c&quot;");
}

TEST_CASE("nice_ticks steps by 1, 2, 2.5 or 5 times a power of ten", "[report][svg]") {
  const svg::Ticks t = svg::nice_ticks(0.0, 1.0, 5);
  CHECK(t.values == std::vector<double>{0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0});
  CHECK(t.decimals == 1);
  CHECK(svg::nice_ticks(0.0, 10.0, 4).values == std::vector<double>{0.0, 2.5, 5.0, 7.5, 10.0});
  CHECK(svg::nice_ticks(0.0, std::numeric_limits<double>::infinity(), 5).values.empty());
}

TEST_CASE("a map panel maps its box onto its pixels, north up", "[report][svg]") {
  const plot::MapPanel map = planar_panel();
  CHECK(map.ax()(0.0) == 50.0);
  CHECK(map.ax()(10.0) == 250.0);
  CHECK(map.ay()(0.0) == 120.0);
  CHECK(map.ay()(5.0) == 20.0);
  CHECK(map.view.aspect() == 0.5);
}

TEST_CASE("the route layer draws on any canvas without the rest of the plot", "[report][svg]") {
  svg::Canvas canvas;
  const std::vector<meander::Waypoint> path{{Vec2{0.0, 0.0}, 0, {0.0, 0.0}},
                                            {Vec2{5.0, 2.5}, 1, {1.0, 2.0}},
                                            {Vec2{10.0, 5.0}, 2, {2.0, 3.0}}};
  plot::draw_route(canvas, planar_panel(), path);
  const std::string s = canvas.str();
  CHECK(s.rfind("<g id=\"route\"", 0) == 0);
  CHECK(count(s, "<polyline points=\"50,120 150,70 250,20\"") == 2);  // casing and line
  CHECK(count(s, "<circle") == 1);                                    // the inner waypoint
}

TEST_CASE("the interval panel says so when there are no intervals", "[report][svg]") {
  svg::Canvas canvas;
  plot::draw_interval_panel(canvas, 72.0, 500.0, 300.0, 220.0, {}, 0.0, nullptr);
  CHECK(canvas.str().find("no route: no arrival intervals") != std::string::npos);
  CHECK(canvas.str().find("arrival-band") == std::string::npos);
}

TEST_CASE("field samples of no field are all no-data on a sized raster", "[report][svg]") {
  const plot::FieldSamples f = plot::sample_field(nullptr, planar_panel().view, 0.0);
  CHECK(f.ncols == 120);
  CHECK(f.nrows == 60);
  CHECK(f.speed.size() == 7200);
  CHECK(f.arrows.empty());
  CHECK_FALSE(f.has_field_land());
  CHECK(f.cmax == 1.0);
}
