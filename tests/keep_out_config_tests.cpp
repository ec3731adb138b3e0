// graph.keep_out: every form (planar x/y, geographic lon/lat, GeoJSON files), time windows,
// densification along the geodesic, and each error naming its file, key and reason.
#include "config/geodesy.hpp"
#include "config/mission_config.hpp"
#include "config/problem_builder.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using namespace meander;
namespace fs = std::filesystem;

namespace {

constexpr double kJune1 = 1717200000.0;  // 2024-06-01T00:00:00Z

/// A scratch folder holding a mission file and its GeoJSON files.
struct Folder {
  fs::path dir;
  Folder() {
    dir = fs::temp_directory_path() / ("meander_keep_out_config_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
  MissionConfig load(const std::string& yaml) const {
    write("mission.yaml", yaml);
    return load_mission_config((dir / "mission.yaml").string());
  }
  /// The ConfigError loading `yaml` raises (fails the test if none).
  ConfigError error(const std::string& yaml) const {
    try {
      load(yaml);
    } catch (const ConfigError& e) {
      return e;
    }
    FAIL("expected a ConfigError for:\n" << yaml);
    throw std::logic_error("unreachable");
  }
  void require_error(const std::string& yaml, const std::string& key, const std::string& reason) const {
    const ConfigError e = error(yaml);
    INFO("message: " << e.what());
    CHECK(e.file() == (dir / "mission.yaml").string());
    CHECK(e.key() == key);
    CHECK(std::string(e.what()).find(reason) != std::string::npos);
  }
};

std::string planar(const std::string& keep_out, const std::string& mission = "{ start: [1, -3], goal: [9, 3] }") {
  return "field: { kind: uniform, u: 0.1, v: 0 }\n"
         "vehicle: { speed: 0.5 }\n"
         "domain: { x: [0, 10], y: [-4, 4] }\n"
         "graph: { spacing: 0.5, connectivity: 8, keep_out: " + keep_out + " }\n"
         "mission: " + mission + "\n";
}

/// A geographic mission (the forecast file is not read by the parser).
std::string geographic(const std::string& keep_out, const std::string& start = "{ lon: -73.9, lat: 39.5 }",
                       const std::string& goal = "{ lon: -73.1, lat: 39.5 }") {
  return "field: { kind: forecast, files: [forecast.nc] }\n"
         "vehicle: { speed: 0.3 }\n"
         "domain: { lon: [-74, -73], lat: [39, 40] }\n"
         "graph:\n  spacing: 2000\n  keep_out: " + keep_out + "\n"
         "mission: { start: " + start + ", goal: " + goal + ", departure_time: \"2024-06-01T06:00:00Z\" }\n";
}

const char* const kGeoJson = R"({
  "type": "FeatureCollection",
  "features": [
    { "type": "Feature", "properties": { "name": "Wind A" },
      "geometry": { "type": "Polygon",
        "coordinates": [[[-73.6, 39.2], [-73.4, 39.2], [-73.4, 39.4], [-73.6, 39.4], [-73.6, 39.2]]] } },
    { "type": "Feature", "properties": null,
      "geometry": { "type": "MultiPolygon", "coordinates": [
        [[[-73.3, 39.7], [-73.1, 39.7], [-73.1, 39.9], [-73.3, 39.9], [-73.3, 39.7]],
         [[-73.25, 39.75], [-73.15, 39.75], [-73.15, 39.85], [-73.25, 39.85], [-73.25, 39.75]]],
        [[[-73.9, 39.8], [-73.8, 39.8], [-73.8, 39.9], [-73.9, 39.8]]] ] } }
  ]
})";

}  // namespace

TEST_CASE("planar keep-out zones are read as x/y rings with buffer and windows", "[config][keep_out]") {
  const Folder f;
  const MissionConfig m = f.load(planar(
      "[ { name: farm, x: [4, 6, 6, 4], y: [-1, -1, 1, 1], buffer_m: 0.25 },"
      "  { x: [7, 8, 8], y: [2, 2, 3], closed: [{ from: 10, to: 20 }, { from: 30, to: 40 }] } ]"));
  REQUIRE(m.keep_out.size() == 2);
  CHECK(m.keep_out[0].zone.name == "farm");
  CHECK(m.keep_out[0].key == "graph.keep_out[0]");
  CHECK(m.keep_out[0].zone.buffer == 0.25);
  CHECK(m.keep_out[0].zone.polygons[0].outer.size() == 4);
  CHECK(m.keep_out[0].zone.polygons[0].outer[2] == Vec2(6, 1));
  CHECK(m.keep_out[1].zone.name == "graph.keep_out[1]");
  REQUIRE(m.keep_out[1].zone.closed.size() == 2);
  CHECK(m.keep_out[1].zone.closed[1].from == 30.0);
  CHECK(m.keep_out[1].zone.closed[1].to == 40.0);
  REQUIRE(m.keep_out_set);
  CHECK(m.keep_out_set->zones().size() == 2);
  // The problem carries them.
  const PlanningProblem p = make_problem(m);
  CHECK(p.keep_out == m.keep_out_set);
  CHECK_FALSE(p.keep_out->segment_open({3, 0}, {7, 0}, 0, 0));
  // None given: no set.
  const MissionConfig none = f.load(planar("[]"));
  CHECK(none.keep_out.empty());
  CHECK_FALSE(none.keep_out_set);
  CHECK_FALSE(make_problem(none).keep_out);
}

TEST_CASE("geographic keep-out rings follow the geodesic, densified to 500 m", "[config][keep_out]") {
  const Folder f;
  const MissionConfig m = f.load(geographic(
      "[ { name: lane, lon: [-73.7, -73.3, -73.3, -73.7], lat: [39.3, 39.3, 39.4, 39.4], buffer_m: 500,"
      "    closed: [{ from: \"2024-06-01T12:00:00Z\", to: \"2024-06-02T00:00:00Z\" }] } ]"));
  REQUIRE(m.keep_out.size() == 1);
  const KeepOutZone& z = m.keep_out[0].zone;
  CHECK(z.buffer == 500.0);
  // Windows in field time: seconds after the departure 06:00Z.
  REQUIRE(z.closed.size() == 1);
  CHECK(z.closed[0].from == 6 * 3600.0);
  CHECK(z.closed[0].to == 18 * 3600.0);
  CHECK(m.geo.depart_unix_s == kJune1 + 6 * 3600.0);
  // Every planar edge is at most 500 m, and the ring (34.4 km by 11.1 km) has many of them.
  const auto& ring = z.polygons[0].outer;
  CHECK(ring.size() > 80);
  double longest = 0.0;
  for (std::size_t k = 0; k < ring.size(); ++k)
    longest = std::max(longest, (ring[(k + 1) % ring.size()] - ring[k]).norm());
  CHECK(longest <= 500.0 + 1e-6);
  // The planar polyline follows the geodesic: points every 10 m along each edge's geodesic lie
  // within a millimetre of it.
  const double lon[] = {-73.7, -73.3, -73.3, -73.7}, lat[] = {39.3, 39.3, 39.4, 39.4};
  double worst = 0.0;
  for (int e = 0; e < 4; ++e) {
    for (const auto& [glon, glat] : geodesic_points(lon[e], lat[e], lon[(e + 1) % 4], lat[(e + 1) % 4], 10.0)) {
      double x, y;
      m.geo.mapping->to_planar(glon, glat, x, y);
      double d = 1e300;
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()], p(x, y);
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        d = std::min(d, (p - a - t * (b - a)).norm());
      }
      worst = std::max(worst, d);
    }
  }
  INFO("worst distance of the geodesic from the planar ring: " << worst << " m");
  CHECK(worst < 1e-3);
  // A geodesic east-west edge bows north of the parallel: the southern edge's midpoint lies
  // north of the straight lon/lat line (lat 39.3) by about L^2 tan(lat) / (8 R) = 19 m for
  // L = 34.4 km, which a ring mapped vertex to vertex would miss.
  double x_par, y_par;
  m.geo.mapping->to_planar(-73.5, 39.3, x_par, y_par);
  double best = 1e300, y_mid = 0.0;
  for (const Vec2& p : ring)
    if (std::abs(p.y() - y_par) < 100.0 && std::abs(p.x() - x_par) < best) {
      best = std::abs(p.x() - x_par);
      y_mid = p.y();
    }
  INFO("the southern edge's midpoint lies " << y_mid - y_par << " m north of lat 39.3");
  CHECK(y_mid - y_par > 15.0);
  CHECK(y_mid - y_par < 25.0);
}

TEST_CASE("GeoJSON keep-out files: features, names, multipolygons and holes", "[config][keep_out]") {
  const Folder f;
  f.write("zones.geojson", kGeoJson);
  const MissionConfig m = f.load(geographic("[ { file: zones.geojson, buffer_m: 100 } ]"));
  REQUIRE(m.keep_out.size() == 2);
  CHECK(m.keep_out[0].zone.name == "Wind A");
  CHECK(m.keep_out[1].zone.name == "zones.geojson[1]");
  CHECK(m.keep_out[0].file == (f.dir / "zones.geojson").string());
  CHECK(m.keep_out[0].key == "graph.keep_out[0]");
  CHECK(m.keep_out[1].zone.buffer == 100.0);
  REQUIRE(m.keep_out[1].zone.polygons.size() == 2);
  CHECK(m.keep_out[1].zone.polygons[0].holes.size() == 1);
  CHECK(m.keep_out[1].zone.polygons[1].holes.empty());
  // A point inside the hole is open water; inside the ring it is the zone.
  double x, y;
  m.geo.mapping->to_planar(-73.2, 39.8, x, y);
  CHECK(m.keep_out_set->zone_at({x, y}, 0) == -1);
  m.geo.mapping->to_planar(-73.28, 39.8, x, y);
  CHECK(m.keep_out_set->zone_at({x, y}, 0) == 1);

  // A lone Feature and a bare geometry.
  f.write("one.geojson", R"({"type": "Feature", "properties": {"name": "Lone"}, "geometry":
      {"type": "Polygon", "coordinates": [[[-73.6, 39.2], [-73.4, 39.2], [-73.5, 39.3], [-73.6, 39.2]]]}})");
  f.write("bare.geojson", R"({"type": "Polygon", "coordinates": [[[-73.6, 39.2], [-73.4, 39.2], [-73.5, 39.3], [-73.6, 39.2]]]})");
  const MissionConfig two = f.load(geographic("[ { file: one.geojson }, { file: bare.geojson } ]"));
  REQUIRE(two.keep_out.size() == 2);
  CHECK(two.keep_out[0].zone.name == "Lone");
  CHECK(two.keep_out[1].zone.name == "bare.geojson[0]");
  CHECK(two.keep_out[1].key == "graph.keep_out[1]");
}

TEST_CASE("a start or goal in a zone closed at the departure is an error", "[config][keep_out]") {
  const Folder f;
  const std::string zone = "x: [0, 2, 2, 0], y: [-4, -4, -2, -2]";
  f.require_error(planar("[ { name: range, " + zone + " } ]"), "mission.start",
                  "[1, -3] lies in the keep-out zone 'range' (graph.keep_out[0]), closed at the departure");
  f.require_error(planar("[ { name: range, x: [8, 10, 10, 8], y: [2, 2, 4, 4] } ]"), "mission.goal",
                  "lies in the keep-out zone 'range'");
  // Within the buffer only.
  f.require_error(planar("[ { name: near, x: [1.2, 3, 3, 1.2], y: [-4, -4, -2, -2], buffer_m: 0.5 } ]"),
                  "mission.start", "within its buffer of 0.5");
  // Closed later, or on the boundary: fine.
  CHECK_NOTHROW(f.load(planar("[ { name: later, " + zone + ", closed: [{ from: 5, to: 10 }] } ]")));
  CHECK_NOTHROW(f.load(planar("[ { name: edge, x: [1, 2, 2, 1], y: [-4, -4, -2, -2] } ]")));
  // Geographic: the point as given.
  f.require_error(geographic("[ { name: box, lon: [-74, -73.8, -73.8, -74], lat: [39.4, 39.4, 39.6, 39.6] } ]"),
                  "mission.start", "(lon -73.9, lat 39.5) lies in the keep-out zone 'box'");
  CHECK_NOTHROW(f.load(geographic(
      "[ { name: box, lon: [-74, -73.8, -73.8, -74], lat: [39.4, 39.4, 39.6, 39.6],"
      "    closed: [{ from: \"2024-06-01T07:00:00Z\", to: \"2024-06-01T08:00:00Z\" }] } ]")));
}

TEST_CASE("bad keep-out input names the key and the reason", "[config][keep_out]") {
  const Folder f;
  const std::string sq = "x: [4, 6, 6, 4], y: [-1, -1, 1, 1]";
  f.require_error(planar("5"), "graph.keep_out", "must be a list of keep-out zones");
  f.require_error(planar("[ { " + sq + ", z: 1 } ]"), "graph.keep_out[0].z", "unknown key");
  f.require_error(planar("[ 3 ]"), "graph.keep_out[0]", "must be a map");
  f.require_error(planar("[ { name: a, x: [4, 6, 6, 4], y: [-1, -1, 1] } ]"), "graph.keep_out[0].y",
                  "must have as many points as x (4, got 3)");
  f.require_error(planar("[ { x: [4, 6], y: [-1, -1] } ]"), "graph.keep_out[0].x", "at least 3");
  f.require_error(planar("[ { x: [4, 6, fast], y: [-1, -1, 1] } ]"), "graph.keep_out[0].x[2]", "must be a number");
  f.require_error(planar("[ { x: [4, 6, 6] } ]"), "graph.keep_out[0].y", "required key is missing");
  f.require_error(planar("[ { " + sq + ", buffer_m: -1 } ]"), "graph.keep_out[0].buffer_m", "must be >= 0");
  f.require_error(planar("[ { " + sq + ", buffer_m: wide } ]"), "graph.keep_out[0].buffer_m", "must be a number");
  f.require_error(planar("[ { " + sq + ", closed: [{ from: 5, to: 5 }] } ]"), "graph.keep_out[0].closed[0]",
                  "must end after it starts");
  f.require_error(planar("[ { " + sq + ", closed: [{ from: 5 }] } ]"), "graph.keep_out[0].closed[0].to",
                  "required key is missing");
  f.require_error(planar("[ { " + sq + ", closed: [{ from: 5, until: 6 }] } ]"),
                  "graph.keep_out[0].closed[0].until", "unknown key");
  f.require_error(planar("[ { " + sq + ", closed: [] } ]"), "graph.keep_out[0].closed", "non-empty list");
  f.require_error(planar("[ { lon: [1, 2, 3], lat: [1, 2, 3] } ]"), "graph.keep_out[0].lon",
                  "a planar mission gives keep-out rings as x/y");
  f.require_error(planar("[ { file: zones.geojson } ]"), "graph.keep_out[0].file", "needs a geographic mission");
  // A ring that closes on itself with fewer than 3 distinct points.
  f.require_error(planar("[ { name: flat, x: [4, 6, 4], y: [0, 1, 0] } ]"), "graph.keep_out[0]",
                  "fewer than 3 points");

  // Geographic missions.
  f.require_error(geographic("[ { x: [1, 2, 3], y: [1, 2, 3] } ]"), "graph.keep_out[0].x",
                  "a geographic mission gives keep-out rings as lon/lat");
  f.require_error(geographic("[ { lon: [-73.5, -73.4, -73.4], lat: [39.3, 39.3, 95] } ]"),
                  "graph.keep_out[0].lat[2]", "must be a latitude");
  f.require_error(geographic("[ { lon: [-73.5, -73.4, 400], lat: [39.3, 39.3, 39.4] } ]"),
                  "graph.keep_out[0].lon[2]", "must be a longitude");
  f.require_error(geographic("[ { lon: [-73.5, -73.4, -73.4], lat: [39.3, 39.3, 39.4],"
                             "    closed: [{ from: tomorrow, to: \"2024-06-02T00:00:00Z\" }] } ]"),
                  "graph.keep_out[0].closed[0].from", "must be a UTC time in ISO 8601");
  f.require_error(geographic("[ { file: zones.geojson, lon: [1, 2, 3] } ]"), "graph.keep_out[0].lon",
                  "give either file or an inline polygon");

  // GeoJSON files: the mission file, the key, then the GeoJSON file, where in it and why.
  const std::string missing = (f.dir / "missing.geojson").string();
  f.require_error(geographic("[ { file: missing.geojson } ]"), "graph.keep_out[0].file",
                  missing + ": no such file");
  auto bad = [&](const std::string& json, const std::string& reason) {
    f.write("bad.geojson", json);
    INFO(json);
    f.require_error(geographic("[ { file: bad.geojson } ]"), "graph.keep_out[0].file",
                    (f.dir / "bad.geojson").string() + ": " + reason);
  };
  bad("{ \"type\": \"FeatureCollection\", ", "is not valid JSON");
  bad("[1, 2]", "the top level: must be a JSON object");
  bad(R"({"type": "LineString", "coordinates": [[-73.5, 39.3], [-73.4, 39.3]]})",
      "type: must be FeatureCollection, Feature, Polygon or MultiPolygon (got 'LineString')");
  bad(R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
        "geometry": {"type": "Point", "coordinates": [-73.5, 39.3]}}]})",
      "features[0].geometry.type: must be Polygon or MultiPolygon (got 'Point')");
  bad(R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": null}]})",
      "features[0].geometry: is missing");
  bad(R"({"type": "FeatureCollection", "features": []})", "features: holds no Feature");
  bad(R"({"type": "Polygon", "coordinates": [[[-73.5, 39.3], [-73.4, 39.3], [-73.4, 39.4], [-73.5, 39.35]]]})",
      "coordinates[0]: a linear ring must be closed");
  bad(R"({"type": "Polygon", "coordinates": [[[-73.5, 39.3], [-73.4, 39.3], [-73.5, 39.3]]]})",
      "coordinates[0]: a linear ring must be a list of at least 4 positions");
  bad(R"({"type": "Polygon", "coordinates": [[[-73.5, 39.3], [186.6, 39.3], [-73.4, 39.4], [-73.5, 39.3]]]})",
      "coordinates[0][1]: longitude must lie in [-180, 180] (got 186.6)");
  bad(R"({"type": "MultiPolygon", "coordinates": [[[[-73.5, 39.3], [-73.4, "x"], [-73.4, 39.4], [-73.5, 39.3]]]]})",
      "coordinates[0][0][1]: a position must be [longitude, latitude]");
}

TEST_CASE("the keep-out example mission loads its GeoJSON lease and its exercise area",
          "[config][keep_out]") {
  const fs::path file = fs::path(__FILE__).parent_path().parent_path() / "config" / "examples" /
                        "nj_shelf_keep_out.yaml";
  const MissionConfig m = load_mission_config(file.string());
  REQUIRE(m.keep_out.size() == 2);
  CHECK(m.keep_out[0].zone.name == "Wind lease (illustrative)");
  CHECK(m.keep_out[0].zone.buffer == 1000.0);
  CHECK(m.keep_out[1].zone.name == "Exercise area");
  REQUIRE(m.keep_out[1].zone.closed.size() == 1);
  CHECK(m.keep_out[1].zone.closed[0].from == -6 * 3600.0);  // midnight, the departure at 06:00Z
  CHECK(m.keep_out[1].zone.closed[0].to == 42 * 3600.0);
}
