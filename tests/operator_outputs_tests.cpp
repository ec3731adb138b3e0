#include "apps/operator_outputs.hpp"
#include "config/geodesy.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// ---------------------------------------------------------------------------------------------
// GIS files: GeoJSON layers, GPX 1.1, KML 2.2

namespace {

/// A minimal XML reader for the GPX and KML checks: elements, attributes, text and the five
/// predefined entities; a prolog is skipped. Throws std::runtime_error on anything it does not
/// read (mismatched tags, unquoted attributes, text after the root), so a malformed file fails.
struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<XmlNode> children;
  std::string text;

  std::vector<const XmlNode*> all(const std::string& n) const {
    std::vector<const XmlNode*> out;
    for (const auto& c : children)
      if (c.name == n) out.push_back(&c);
    return out;
  }
  const XmlNode& one(const std::string& n) const {
    const auto v = all(n);
    if (v.size() != 1) throw std::runtime_error(name + ": " + std::to_string(v.size()) + " <" + n + ">");
    return *v.front();
  }
  std::vector<std::string> child_names() const {
    std::vector<std::string> out;
    for (const auto& c : children) out.push_back(c.name);
    return out;
  }
};

class XmlReader {
 public:
  explicit XmlReader(const std::string& text) : s_(text) {}
  XmlNode document() {
    skip_space();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      i_ = s_.find("?>", i_);
      if (i_ == std::string::npos) fail("unterminated prolog");
      i_ += 2;
    }
    skip_space();
    XmlNode root = element();
    skip_space();
    if (i_ != s_.size()) fail("text after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML at " + std::to_string(i_) + ": " + why);
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  std::string name() {
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == ':' ||
                              s_[i_] == '_' || s_[i_] == '-' || s_[i_] == '.'))
      ++i_;
    if (i_ == b) fail("a name expected");
    return s_.substr(b, i_ - b);
  }
  std::string unescape(const std::string& t) const {
    std::string out;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] != '&') {
        out += t[k];
        continue;
      }
      const std::size_t e = t.find(';', k);
      if (e == std::string::npos) fail("unterminated entity");
      const std::string ent = t.substr(k + 1, e - k - 1);
      static const std::map<std::string, char> known = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      const auto it = known.find(ent);
      if (it == known.end()) fail("unknown entity &" + ent + ";");
      out += it->second;
      k = e;
    }
    return out;
  }
  XmlNode element() {
    if (i_ >= s_.size() || s_[i_] != '<') fail("'<' expected");
    ++i_;
    XmlNode n;
    n.name = name();
    for (;;) {
      skip_space();
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return n;
      }
      if (i_ < s_.size() && s_[i_] == '>') {
        ++i_;
        break;
      }
      const std::string a = name();
      if (s_.compare(i_, 2, "=\"") != 0) fail("attribute " + a + " is not =\"...\"");
      i_ += 2;
      const std::size_t e = s_.find('"', i_);
      if (e == std::string::npos) fail("unterminated attribute");
      if (!n.attrs.emplace(a, unescape(s_.substr(i_, e - i_))).second) fail("attribute " + a + " twice");
      i_ = e + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', i_);
      if (lt == std::string::npos) fail("</" + n.name + "> missing");
      n.text += unescape(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != n.name) fail("</" + n.name + "> expected");
        if (i_ >= s_.size() || s_[i_] != '>') fail("'>' expected");
        ++i_;
        return n;
      }
      n.children.push_back(element());
    }
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

XmlNode parse_xml(const std::string& text) { return XmlReader(text).document(); }

bool iso8601_utc_text(const std::string& t) {
  static const std::regex re(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)");
  return std::regex_match(t, re);
}

constexpr double kT0 = 1717221600.0;  // 2024-06-01T06:00:00Z

/// A route of four waypoints with awkward coordinates (7 significant decimals, a negative
/// zero-ish longitude is avoided), dive profiles and a hold, and its goto list (start, one
/// waypoint, the goal itself a little off the last vertex).
std::vector<GeoWaypoint> gis_route() {
  return {{-74.1500000, 39.4500000, kT0, kT0, -1, 0.0},
          {-74.0890114, 39.4298880, kT0 + 25296, kT0 + 29302, 1, 600.0},
          {-73.8100932, 39.3223985, kT0 + 115800, kT0 + 131733, 2, 0.0},
          {-73.3512345, 39.3012345, kT0 + 236723, kT0 + 271621, 0, 0.0}};
}

std::vector<GotoPoint> gis_goto(const std::vector<GeoWaypoint>& r) {
  GeoWaypoint goal = r[3];
  goal.lon_deg = -73.35;
  goal.lat_deg = 39.3;
  return {{r[0], 0, GotoPoint::Role::start},
          {r[2], 2, GotoPoint::Role::waypoint},
          {goal, 3, GotoPoint::Role::goal}};
}

RouteMeta gis_meta() {
  RouteMeta m;
  m.algorithm = "RZA*TVE";
  m.status = "found";
  m.depart_unix_s = kT0;
  m.forecast = "hycom <run 06Z> & more";  // escaped in XML, plain in JSON
  m.dive_bands = {"0-15 m", "0-30 m", "0-60 m"};
  return m;
}

/// "lon,lat" -> (lon, lat).
std::pair<double, double> kml_pair(const std::string& t) {
  const auto comma = t.find(',');
  REQUIRE(comma != std::string::npos);
  return {std::stod(t.substr(0, comma)), std::stod(t.substr(comma + 1))};
}

}  // namespace

TEST_CASE("route.geojson is one LineString feature with flat properties", "[operator][gis]") {
  const auto route = gis_route();
  const auto j = nlohmann::json::parse(geojson_route(route, gis_meta()));
  CHECK(j["type"] == "FeatureCollection");
  CHECK_FALSE(j.contains("crs"));  // RFC 7946: WGS84 only, no crs member
  REQUIRE(j["features"].size() == 1);
  const auto& line = j["features"][0];
  CHECK(line["geometry"]["type"] == "LineString");
  REQUIRE(line["geometry"]["coordinates"].size() == route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    const auto& c = line["geometry"]["coordinates"][i];
    REQUIRE(c.size() == 2);  // [lon, lat], longitude first
    CHECK(std::abs(c[0].get<double>() - route[i].lon_deg) <= 1e-7);
    CHECK(std::abs(c[1].get<double>() - route[i].lat_deg) <= 1e-7);
  }
  const auto& p = line["properties"];
  CHECK(p["status"] == "found");
  CHECK(p["algorithm"] == "RZA*TVE");
  CHECK(p["depart_utc"] == "2024-06-01T06:00:00Z");
  CHECK(p["t_min_utc"] == iso8601_utc(route.back().t_min_unix_s));
  CHECK(p["t_max_utc"] == iso8601_utc(route.back().t_max_unix_s));
  CHECK(p["waypoints"] == 4);
  CHECK(p["forecast"] == "hycom <run 06Z> & more");
  for (const auto& [key, value] : p.items()) {
    CHECK(key.size() <= 10);  // a Shapefile keeps the name as it is
    CHECK_FALSE(value.is_structured());
  }
}

TEST_CASE("route_waypoints.geojson has a Point per route waypoint with its interval, band and hold",
          "[operator][gis]") {
  const auto route = gis_route();
  const auto j = nlohmann::json::parse(geojson_route_waypoints(route, gis_meta()));
  REQUIRE(j["features"].size() == route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    const auto& f = j["features"][i];
    CHECK(f["geometry"]["type"] == "Point");
    CHECK(std::abs(f["geometry"]["coordinates"][0].get<double>() - route[i].lon_deg) <= 1e-7);
    CHECK(std::abs(f["geometry"]["coordinates"][1].get<double>() - route[i].lat_deg) <= 1e-7);
    const auto& p = f["properties"];
    CHECK(p["index"] == i);
    CHECK(p["name"] == "WP" + std::to_string(i));
    CHECK(iso8601_utc_text(p["t_min_utc"]));
    CHECK(p["t_max_utc"] == iso8601_utc(route[i].t_max_unix_s));
    for (const auto& [key, value] : p.items()) {
      CHECK(key.size() <= 10);
      CHECK_FALSE(value.is_structured());
    }
  }
  CHECK(j["features"][0]["properties"]["dive_prof"].is_null());  // no leg into the start
  CHECK(j["features"][0]["properties"]["dive_band"].is_null());
  CHECK(j["features"][1]["properties"]["dive_prof"] == 1);
  CHECK(j["features"][1]["properties"]["dive_band"] == "0-30 m");
  CHECK(j["features"][1]["properties"]["hold_s"] == 600.0);
  CHECK(j["features"][2]["properties"]["hold_s"] == 0.0);
}

TEST_CASE("goto_waypoints.geojson lists the goto points in upload order, the start first",
          "[operator][gis]") {
  const auto route = gis_route();
  const auto points = gis_goto(route);
  const auto j = nlohmann::json::parse(geojson_goto_waypoints(points, gis_meta()));
  REQUIRE(j["features"].size() == 3);
  const auto& start = j["features"][0]["properties"];
  CHECK(start["index"] == 0);
  CHECK(start["role"] == "start");
  CHECK(start["name"] == "start");
  CHECK(start["goto_wpt"].is_null());  // not in the goto file
  CHECK(start["slocum_lon"].is_null());
  const auto& mid = j["features"][1]["properties"];
  CHECK(mid["role"] == "waypoint");
  CHECK(mid["name"] == "G0");
  CHECK(mid["goto_wpt"] == 0);  // as initial_wpt counts
  CHECK(mid["route_idx"] == 2);
  CHECK(mid["slocum_lon"] == slocum_coordinate(route[2].lon_deg));
  CHECK(mid["slocum_lat"] == slocum_coordinate(route[2].lat_deg));
  CHECK(mid["t_max_utc"] == iso8601_utc(route[2].t_max_unix_s));
  const auto& goal = j["features"][2];
  CHECK(goal["properties"]["role"] == "goal");
  CHECK(goal["properties"]["goto_wpt"] == 1);
  CHECK(goal["geometry"]["coordinates"][0] == -73.35);  // the goal's own position
  CHECK(goal["geometry"]["coordinates"][1] == 39.3);
  for (const auto& f : j["features"])
    for (const auto& [key, value] : f["properties"].items()) CHECK(key.size() <= 10);
}

TEST_CASE("route.gpx is GPX 1.1: goto waypoints, the route with t_max times, in schema order",
          "[operator][gis]") {
  const auto route = gis_route();
  const auto points = gis_goto(route);
  RouteMeta meta = gis_meta();
  const XmlNode gpx = parse_xml(gpx_route(route, points, meta));
  CHECK(gpx.name == "gpx");
  CHECK(gpx.attrs.at("version") == "1.1");
  CHECK(gpx.attrs.at("creator") == "meander");
  CHECK(gpx.attrs.at("xmlns") == "http://www.topografix.com/GPX/1/1");
  // gpxType's sequence: metadata, wpt*, rte*
  std::vector<std::string> order = {"metadata"};
  for (std::size_t k = 0; k < points.size(); ++k) order.push_back("wpt");
  order.push_back("rte");
  CHECK(gpx.child_names() == order);
  const XmlNode& md = gpx.one("metadata");
  CHECK(md.child_names() == std::vector<std::string>{"name", "desc", "time", "bounds"});
  CHECK(md.one("name").text == "meander RZA*TVE route");
  CHECK(md.one("desc").text.find("forecast hycom <run 06Z> & more") != std::string::npos);
  CHECK(md.one("time").text == "2024-06-01T06:00:00Z");  // no plan time: the departure
  CHECK(std::stod(md.one("bounds").attrs.at("minlon")) == Approx(-74.15).margin(1e-9));
  CHECK(std::stod(md.one("bounds").attrs.at("maxlat")) == Approx(39.45).margin(1e-9));

  const auto wpts = gpx.all("wpt");
  REQUIRE(wpts.size() == points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const XmlNode& w = *wpts[k];
    CHECK(w.child_names() == std::vector<std::string>{"time", "name", "desc", "type"});
    CHECK(std::abs(std::stod(w.attrs.at("lat")) - points[k].at.lat_deg) <= 1e-7);
    CHECK(std::abs(std::stod(w.attrs.at("lon")) - points[k].at.lon_deg) <= 1e-7);
    CHECK(w.one("time").text == iso8601_utc(points[k].at.t_max_unix_s));
    CHECK(w.one("type").text == to_string(points[k].role));
  }
  CHECK(wpts[0]->one("name").text == "start");
  CHECK(wpts[1]->one("name").text == "G0");

  const XmlNode& rte = gpx.one("rte");
  const auto rtepts = rte.all("rtept");
  REQUIRE(rtepts.size() == route.size());
  CHECK(rte.child_names().front() == "name");
  for (std::size_t i = 0; i < route.size(); ++i) {
    const XmlNode& w = *rtepts[i];
    CHECK(w.child_names() == std::vector<std::string>{"time", "name", "desc"});
    CHECK(std::abs(std::stod(w.attrs.at("lat")) - route[i].lat_deg) <= 1e-7);
    CHECK(std::abs(std::stod(w.attrs.at("lon")) - route[i].lon_deg) <= 1e-7);
    // One time per GPX point: the latest arrival; the interval is in the description.
    CHECK(iso8601_utc_text(w.one("time").text));
    CHECK(w.one("time").text == iso8601_utc(route[i].t_max_unix_s));
    CHECK(w.one("desc").text.find(iso8601_utc(route[i].t_min_unix_s) + " .. " +
                                  iso8601_utc(route[i].t_max_unix_s)) != std::string::npos);
  }
  CHECK(rtepts[1]->one("desc").text.find("dive profile 1 (0-30 m); hold 600 s") != std::string::npos);

  // The daemon's publication time is the file's time; longitude 180 is GPX's -180.
  meta.plan_unix_s = kT0 + 60.0;
  auto east = route;
  east[3].lon_deg = 180.0;
  const XmlNode g2 = parse_xml(gpx_route(east, points, meta));
  CHECK(g2.one("metadata").one("time").text == "2024-06-01T06:01:00Z");
  CHECK(g2.one("rte").all("rtept")[3]->attrs.at("lon") == "-180.0000000");
}

TEST_CASE("route.kml is KML 2.2: the route line and a folder of goto placemarks with UTC times",
          "[operator][gis]") {
  const auto route = gis_route();
  const auto points = gis_goto(route);
  const XmlNode kml = parse_xml(kml_route(route, points, gis_meta()));
  CHECK(kml.name == "kml");
  CHECK(kml.attrs.at("xmlns") == "http://www.opengis.net/kml/2.2");
  const XmlNode& doc = kml.one("Document");
  CHECK(doc.child_names() == std::vector<std::string>{"name", "description", "Style", "Placemark", "Folder"});
  const XmlNode& line = doc.one("Placemark");
  CHECK(line.child_names() ==
        std::vector<std::string>{"name", "description", "TimeSpan", "styleUrl", "LineString"});
  CHECK(line.one("TimeSpan").one("begin").text == "2024-06-01T06:00:00Z");
  CHECK(line.one("TimeSpan").one("end").text == iso8601_utc(route.back().t_max_unix_s));
  std::istringstream coords(line.one("LineString").one("coordinates").text);
  std::vector<std::string> tuples{std::istream_iterator<std::string>(coords), {}};
  REQUIRE(tuples.size() == route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    const auto [lon, lat] = kml_pair(tuples[i]);
    CHECK(std::abs(lon - route[i].lon_deg) <= 1e-7);
    CHECK(std::abs(lat - route[i].lat_deg) <= 1e-7);
  }
  const XmlNode& folder = doc.one("Folder");
  CHECK(folder.one("name").text == "goto waypoints");
  const auto marks = folder.all("Placemark");
  REQUIRE(marks.size() == points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const XmlNode& m = *marks[k];
    const auto [lon, lat] = kml_pair(m.one("Point").one("coordinates").text);
    CHECK(std::abs(lon - points[k].at.lon_deg) <= 1e-7);
    CHECK(std::abs(lat - points[k].at.lat_deg) <= 1e-7);
    CHECK(iso8601_utc_text(m.one("TimeSpan").one("begin").text));
    CHECK(m.one("TimeSpan").one("end").text == iso8601_utc(points[k].at.t_max_unix_s));
    CHECK(m.one("description").text.find(iso8601_utc(points[k].at.t_max_unix_s) + " UTC") !=
          std::string::npos);
  }
  CHECK(marks[2]->one("name").text == "G1");
  CHECK(doc.one("description").text.find("hycom <run 06Z> & more") != std::string::npos);
}

TEST_CASE("the GIS writers refuse a route they cannot place, naming the point", "[operator][gis]") {
  const auto route = gis_route();
  const auto points = gis_goto(route);
  const RouteMeta meta = gis_meta();
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message([&] { geojson_route({route[0]}, meta); }) ==
        "GIS output: a route needs at least 2 waypoints (got 1)");
  auto bad = route;
  bad[2].lat_deg = 91.0;
  CHECK(message([&] { gpx_route(bad, points, meta); }).find("route waypoint 2: latitude 91") !=
        std::string::npos);
  bad = route;
  bad[1].lon_deg = std::nan("");
  CHECK(message([&] { kml_route(bad, points, meta); }).find("route waypoint 1: longitude") !=
        std::string::npos);
  bad = route;
  bad[3].t_min_unix_s = bad[3].t_max_unix_s + 1.0;
  CHECK(message([&] { geojson_route_waypoints(bad, meta); }) ==
        "GIS output: route waypoint 3: the arrival interval has t_min > t_max");
  auto bad_goto = points;
  bad_goto[1].at.t_max_unix_s = std::numeric_limits<double>::infinity();
  CHECK(message([&] { geojson_goto_waypoints(bad_goto, meta); }) ==
        "GIS output: goto point 1: the arrival time is not finite");
  CHECK(message([&] { kml_route(route, {}, meta); }) == "GIS output: the goto list is empty");
}

TEST_CASE("the test XML reader rejects malformed XML", "[operator][gis]") {
  CHECK_NOTHROW(parse_xml("<?xml version=\"1.0\"?>\n<a x=\"1\"><b>t &amp; u</b><c/></a>\n"));
  CHECK(parse_xml("<a><b>t &amp; u</b></a>").one("b").text == "t & u");
  CHECK_THROWS(parse_xml("<a><b></a></b>"));
  CHECK_THROWS(parse_xml("<a x=1></a>"));
  CHECK_THROWS(parse_xml("<a>&nbsp;</a>"));
  CHECK_THROWS(parse_xml("<a></a><b></b>"));
}

TEST_CASE("the MOOS points string joins local metres", "[operator]") {
  CHECK(moos_points({{0, 0}, {120.26, -35.04}}) == "points=0.0,0.0:120.3,-35.0");
  CHECK(moos_points({}) == "points=");
}

// --- MOOS-IvP's UTM local grid (issue 10, item 9) ---------------------------------------------
// Expected UTM numbers from PROJ 9.1.1, an implementation independent of GeographicLib and the
// library MOOSGeodesy's default backend calls (`+proj=utm +zone=<origin's> [+south]`):
//   printf -- '-73.7 39.3\n-73.35 39.30\n' |
//     gdaltransform -s_srs EPSG:4326 -t_srs EPSG:32618 -output_xy
// (EPSG:326NN is WGS84 UTM zone NN north, 327NN south; GDAL 3.6.2.)

namespace {

/// (x, y) of (lon, lat) in MOOS's UTM grid about (lon0, lat0).
Vec2 moos_utm(double lon0, double lat0, double lon, double lat) {
  const meander::MoosUtmGrid grid(lon0, lat0);
  double x = 0.0, y = 0.0;
  grid.to_local(lon, lat, x, y);
  return {x, y};
}

}  // namespace

TEST_CASE("MOOS's UTM grid about the NJ shelf origin matches PROJ's UTM zone 18N", "[operator][moos]") {
  const meander::MoosUtmGrid grid(-73.7, 39.3);
  CHECK(grid.zone() == 18);
  CHECK(grid.north());
  CHECK(grid.zone_text() == "18N");
  CHECK(grid.origin_easting_m() == Approx(612094.2950).margin(1e-3));
  CHECK(grid.origin_northing_m() == Approx(4350874.2923).margin(1e-3));
  // The goal of config/examples/nj_shelf_*.yaml: E 642275.0192, N 4351366.5157.
  const Vec2 goal = moos_utm(-73.7, 39.3, -73.35, 39.30);
  CHECK(goal.x() == Approx(642275.0192 - 612094.2950).margin(1e-3));
  CHECK(goal.y() == Approx(4351366.5157 - 4350874.2923).margin(1e-3));
  // The origin itself is (0, 0); any longitude convention.
  CHECK(moos_utm(-73.7, 39.3, -73.7, 39.3).norm() < 1e-9);
  CHECK((moos_utm(286.3, 39.3, 286.65, 39.30) - goal).norm() < 1e-6);
}

TEST_CASE("MOOS's UTM grid keeps the origin's zone and hemisphere for every point", "[operator][moos]") {
  // Origin in zone 18, point in zone 19 (-71.5): PROJ's zone 18 numbers (EPSG:32618), not the
  // point's own zone (which MOOSGeodesy's plain backend would switch to: E 290374.0856).
  Vec2 p = moos_utm(-72.5, 41.0, -71.5, 41.2);
  CHECK(p.x() == Approx(793488.2289 - 710263.2417).margin(1e-3));
  CHECK(p.y() == Approx(4566867.8415 - 4541767.5862).margin(1e-3));
  // Origin south of the equator (zone 37S, EPSG:32737), point north of it: the northing goes on
  // past 10 000 km as PROJ's +south does.
  CHECK(meander::MoosUtmGrid(36.8, -0.5).zone_text() == "37S");
  p = moos_utm(36.8, -0.5, 36.9, 0.3);
  CHECK(p.x() == Approx(266273.0736 - 255143.7693).margin(1e-3));
  CHECK(p.y() == Approx(10033181.4516 - 9944693.9249).margin(1e-3));
  // ... and the other way round (zone 37N: the point's northing continues below 0).
  const Vec2 back = moos_utm(36.9, 0.3, 36.8, -0.5);
  CHECK(meander::MoosUtmGrid(36.9, 0.3).zone_text() == "37N");
  CHECK(back.x() == Approx(-p.x()).margin(1e-3));
  CHECK(back.y() == Approx(-p.y()).margin(1e-3));
  // Norway's exception: 5 E at 60 N is zone 32 (EPSG:32632), not 31.
  CHECK(meander::MoosUtmGrid(5.0, 60.0).zone() == 32);
  p = moos_utm(5.0, 60.0, 5.5, 60.2);
  CHECK(p.x() == Approx(306018.7180 - 276979.9264).margin(1e-3));
  CHECK(p.y() == Approx(6678828.8233 - 6658157.2024).margin(1e-3));
}

TEST_CASE("MOOS's UTM grid refuses origins and points UTM cannot hold", "[operator][moos]") {
  CHECK_THROWS_AS(meander::MoosUtmGrid(0.0, 84.5), std::invalid_argument);
  CHECK_THROWS_AS(meander::MoosUtmGrid(0.0, -80.5), std::invalid_argument);
  CHECK_THROWS_AS(meander::MoosUtmGrid(std::nan(""), 40.0), std::invalid_argument);
  CHECK_NOTHROW(meander::MoosUtmGrid(0.0, 84.0));
  const meander::MoosUtmGrid grid(-73.7, 39.3);
  double x = 0.0, y = 0.0;
  // 15 degrees west of zone 18's central meridian: easting below 0.
  CHECK_THROWS_WITH(grid.to_local(-90.0, 39.3, x, y),
                    Catch::StartsWith("MOOS UTM grid (zone 18N): point (lon -90, lat 39.3) cannot be placed"));
  CHECK_THROWS_AS(grid.to_local(-73.0, std::nan(""), x, y), std::invalid_argument);
}

TEST_CASE("on the NJ shelf the goal lies 434 m apart in MOOS's grid and the tangent plane",
          "[operator][moos]") {
  // The measured difference docs/gis.md quotes: the origin is the domain's centre of
  // config/examples/nj_shelf_hycom.yaml (-73.7, 39.3), the goal (-73.35, 39.30).
  const meander::LocalCartesianMapping tangent(-73.7, 39.3);
  double tx = 0.0, ty = 0.0;
  tangent.to_planar(-73.35, 39.30, tx, ty);
  const Vec2 utm = moos_utm(-73.7, 39.3, -73.35, 39.30);
  CHECK(tx == Approx(30190.604).margin(1e-2));
  CHECK(ty == Approx(58.405).margin(1e-2));
  CHECK((utm - Vec2(tx, ty)).norm() == Approx(433.93).margin(0.01));
  // Almost all of it is the grid's turn (the meridian convergence at the origin, 0.82 deg):
  // the lengths differ by only 0.0004 (UTM's scale there, 0.99986, against the tangent plane's).
  const double turn_deg = (std::atan2(ty, tx) - std::atan2(utm.y(), utm.x())) * 180.0 / std::acos(-1.0);
  CHECK(turn_deg == Approx(-0.82).margin(0.01));
  CHECK(utm.norm() / std::hypot(tx, ty) == Approx(1.0).margin(5e-4));
}

TEST_CASE("outputs.moos_grid names round-trip", "[operator][moos]") {
  for (const auto g : {meander::MoosGrid::utm, meander::MoosGrid::tangent})
    CHECK(meander::parse_moos_grid(meander::to_string(g)) == g);
  CHECK_FALSE(meander::parse_moos_grid("UTM").has_value());
  CHECK_FALSE(meander::parse_moos_grid("").has_value());
}
