#include "apps/operator_outputs.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace meander;

TEST_CASE("ISO 8601 times are UTC and independent of the time zone", "[operator]") {
  CHECK(iso8601_utc(0.0) == "1970-01-01T00:00:00Z");
  CHECK(iso8601_utc(946684800.0) == "2000-01-01T00:00:00Z");
  CHECK(iso8601_utc(1717243200.4) == "2024-06-01T12:00:00Z");
  CHECK(iso8601_utc(951782400.0) == "2000-02-29T00:00:00Z");  // leap day
  CHECK(iso8601_utc(-1.0) == "1969-12-31T23:59:59Z");
}

TEST_CASE("Slocum coordinates are degrees x 100 plus decimal minutes, signed", "[operator]") {
  CHECK(slocum_coordinate(-74.25) == "-7415.0000");
  CHECK(slocum_coordinate(39.5) == "3930.0000");
  CHECK(slocum_coordinate(40.0) == "4000.0000");
  CHECK(slocum_coordinate(-0.5) == "-30.0000");
  CHECK(slocum_coordinate(-73.123456) == "-7307.4074");
  // 59.99999 minutes rounds up to the next whole degree, never "3959.99999" or "3960.0000".
  CHECK(slocum_coordinate(39.0 + 59.999999 / 60.0) == "4000.0000");
  CHECK(slocum_coordinate(0.0) == "0.0000");
  CHECK_THROWS_AS(slocum_coordinate(std::nan("")), std::invalid_argument);
}

TEST_CASE("the goto file lists longitude first inside the waypoint block", "[operator]") {
  const std::vector<GeoWaypoint> w = {{-74.25, 39.5, 0, 0, -1}, {-73.5, 39.75, 10, 12, 2}};
  GotoOptions o;
  const std::string text = slocum_goto(w, o, "meander route\nsecond line");
  CHECK(text.rfind("behavior_name=goto_list\n", 0) == 0);
  CHECK(text.find("# meander route\n# second line\n") != std::string::npos);
  CHECK(text.find("<start:b_arg>") < text.find("<end:b_arg>"));
  CHECK(text.find("b_arg: num_waypoints(nodim) 2") != std::string::npos);
  CHECK(text.find("b_arg: list_when_wpt_dist(m) 100") != std::string::npos);
  CHECK(text.find("<start:waypoints>\n-7415.0000 3930.0000\n-7330.0000 3945.0000\n<end:waypoints>") !=
        std::string::npos);
  o.max_waypoints = 1;
  CHECK_THROWS_AS(slocum_goto(w, o, ""), std::invalid_argument);
  CHECK_THROWS_AS(slocum_goto({}, GotoOptions{}, ""), std::invalid_argument);
}

TEST_CASE("thinning keeps the ends and the corners of a route", "[operator]") {
  // An L-shaped route sampled every metre: the corner is the one point that matters.
  std::vector<Vec2> xy;
  for (int i = 0; i <= 50; ++i) xy.push_back({double(i), 0.0});
  for (int i = 1; i <= 50; ++i) xy.push_back({50.0, double(i)});
  const auto three = thin_route(xy, 3);
  REQUIRE(three.size() == 3);
  CHECK(three[0] == 0);
  CHECK(three[1] == 50);
  CHECK(three[2] == xy.size() - 1);
  // With a tolerance, a straight run collapses to its ends even under a generous cap.
  std::vector<Vec2> straight;
  for (int i = 0; i < 20; ++i) straight.push_back({double(i), 0.001 * (i % 2)});
  CHECK(thin_route(straight, 8, 0.01).size() == 2);
  CHECK(thin_route(straight, 100).size() == 20);
  CHECK_THROWS_AS(thin_route(xy, 1), std::invalid_argument);
}

TEST_CASE("thinning with a clearance predicate keeps only clear shortcuts, or says it cannot",
          "[operator][clearance]") {
  // The L of above with "land" inside the corner: a shortcut is clear only when it stays on
  // the two arms' side, i.e. when both ends are on the same arm (corner point 50 on both).
  std::vector<Vec2> xy;
  for (int i = 0; i <= 50; ++i) xy.push_back({double(i), 0.0});
  for (int i = 1; i <= 50; ++i) xy.push_back({50.0, double(i)});
  const std::size_t n = xy.size();
  auto same_arm = [&](std::size_t i, std::size_t j) { return j <= 50 || i >= 50; };
  // Without the predicate the cap of 2 cuts the corner; with it 2 points cannot be clear.
  CHECK(thin_route(xy, 2).size() == 2);
  CHECK_THROWS_AS(thin_route(xy, 2, 0.0, same_arm), std::runtime_error);
  const auto three = thin_route(xy, 3, 0.0, same_arm);
  CHECK(three == std::vector<std::size_t>{0, 50, n - 1});
  // A predicate allowing no shortcut longer than 10 legs: every kept shortcut obeys it; when
  // the greedy splits would exceed the cap, the fewest clear points are taken.
  auto short_hops = [](std::size_t i, std::size_t j) { return j - i <= 10; };
  for (std::size_t cap : {11u, 12u, 20u, 40u}) {
    const auto keep = thin_route(xy, cap, 0.0, short_hops);
    REQUIRE(keep.size() <= cap);
    CHECK(keep.front() == 0);
    CHECK(keep.back() == n - 1);
    for (std::size_t k = 1; k < keep.size(); ++k) CHECK(keep[k] - keep[k - 1] <= 10);
  }
  CHECK_THROWS_AS(thin_route(xy, 10, 0.0, short_hops), std::runtime_error);  // needs 11
  // An always-true predicate is the plain thinning.
  auto any = [](std::size_t, std::size_t) { return true; };
  for (std::size_t cap : {2u, 3u, 5u, 8u}) CHECK(thin_route(xy, cap, 0.0, any) == thin_route(xy, cap));
}

TEST_CASE("GeoJSON is a FeatureCollection of the route line and its waypoints", "[operator]") {
  const std::vector<GeoWaypoint> w = {{-74.25, 39.5, 1e9, 1e9, -1},
                                      {-74.0, 39.6, 1e9 + 3600, 1e9 + 4000, 3}};
  const auto j = nlohmann::json::parse(geojson_route(w, {"RZA*TVE", "found", 1e9}));
  CHECK(j["type"] == "FeatureCollection");
  REQUIRE(j["features"].size() == 3);
  const auto& line = j["features"][0];
  CHECK(line["geometry"]["type"] == "LineString");
  CHECK(line["geometry"]["coordinates"][0][0] == -74.25);  // longitude first (RFC 7946)
  CHECK(line["geometry"]["coordinates"][0][1] == 39.5);
  CHECK(line["properties"]["algorithm"] == "RZA*TVE");
  CHECK(line["properties"]["arrival_max"] == iso8601_utc(1e9 + 4000));
  const auto& p = j["features"][2];
  CHECK(p["geometry"]["type"] == "Point");
  CHECK(p["properties"]["t_min"] == iso8601_utc(1e9 + 3600));
  CHECK(p["properties"]["dive_profile"] == 3);
  CHECK_FALSE(j["features"][1]["properties"].contains("dive_profile"));
}

TEST_CASE("the MOOS points string joins local metres", "[operator]") {
  CHECK(moos_points({{0, 0}, {120.26, -35.04}}) == "points=0.0,0.0:120.3,-35.0");
  CHECK(moos_points({}) == "points=");
}
