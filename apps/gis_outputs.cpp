// The GIS files of a geographic plan: three single-layer GeoJSON files, GPX 1.1 and KML 2.2.
// Pure text formatting (operator_outputs.hpp); the writers are in operator_writers.cpp.
#include "apps/operator_outputs.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace meander {

const char* to_string(GotoPoint::Role role) noexcept {
  switch (role) {
    case GotoPoint::Role::start: return "start";
    case GotoPoint::Role::waypoint: return "waypoint";
    case GotoPoint::Role::goal: return "goal";
  }
  return "waypoint";
}

namespace {

using nlohmann::ordered_json;

double round7(double v) { return std::round(v * 1e7) / 1e7; }

/// Throws std::invalid_argument naming `what` (e.g. "route waypoint 3") unless the point has a
/// WGS84 position and a finite arrival interval.
void check_point(const GeoWaypoint& w, const std::string& what) {
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("GIS output: " + what + ": " + why);
  };
  if (!(std::isfinite(w.lon_deg) && w.lon_deg >= -180.0 && w.lon_deg <= 180.0))
    fail("longitude " + std::to_string(w.lon_deg) + " is not in [-180, 180]");
  if (!(std::isfinite(w.lat_deg) && w.lat_deg >= -90.0 && w.lat_deg <= 90.0))
    fail("latitude " + std::to_string(w.lat_deg) + " is not in [-90, 90]");
  if (!(std::isfinite(w.t_min_unix_s) && std::isfinite(w.t_max_unix_s)))
    fail("the arrival time is not finite");
  if (w.t_min_unix_s > w.t_max_unix_s) fail("the arrival interval has t_min > t_max");
  if (!(std::isfinite(w.hold_s) && w.hold_s >= 0.0)) fail("the hold is not a time >= 0");
}

void check_route(const std::vector<GeoWaypoint>& route) {
  if (route.size() < 2)
    throw std::invalid_argument("GIS output: a route needs at least 2 waypoints (got " +
                                std::to_string(route.size()) + ")");
  for (std::size_t i = 0; i < route.size(); ++i) check_point(route[i], "route waypoint " + std::to_string(i));
}

void check_goto(const std::vector<GotoPoint>& points) {
  if (points.empty()) throw std::invalid_argument("GIS output: the goto list is empty");
  for (std::size_t i = 0; i < points.size(); ++i) check_point(points[i].at, "goto point " + std::to_string(i));
}

std::string route_name(const RouteMeta& meta) { return "meander " + meta.algorithm + " route"; }

/// "1 (0-30 m)", or "1" when the band is unknown.
std::string profile_text(int profile, const RouteMeta& meta) {
  std::string s = std::to_string(profile);
  if (profile >= 0 && static_cast<std::size_t>(profile) < meta.dive_bands.size() &&
      !meta.dive_bands[profile].empty())
    s += " (" + meta.dive_bands[profile] + ")";
  return s;
}

std::string interval_text(const GeoWaypoint& w) {
  return iso8601_utc(w.t_min_unix_s) + " .. " + iso8601_utc(w.t_max_unix_s);
}

/// What a route waypoint's description says: its arrival interval, dive profile and hold.
std::string waypoint_text(const GeoWaypoint& w, const RouteMeta& meta) {
  std::string s = "arrival " + interval_text(w) + " UTC";
  if (w.dive_profile >= 0) s += "; leg flown in dive profile " + profile_text(w.dive_profile, meta);
  if (w.hold_s > 0.0) s += "; hold " + std::to_string(static_cast<long long>(std::llround(w.hold_s))) + " s";
  return s;
}

/// The goto point's name: "start", then the goto file's index, as initial_wpt counts.
std::string goto_name(const std::vector<GotoPoint>& points, std::size_t k) {
  if (points[k].role == GotoPoint::Role::start) return "start";
  const std::size_t starts = points.front().role == GotoPoint::Role::start ? 1 : 0;
  return "G" + std::to_string(k - starts);
}

std::string goto_text(const std::vector<GotoPoint>& points, std::size_t k) {
  const GotoPoint& p = points[k];
  std::string s;
  switch (p.role) {
    case GotoPoint::Role::start: s = "start (where the glider is; not in the goto file)"; break;
    case GotoPoint::Role::waypoint: s = "goto waypoint"; break;
    case GotoPoint::Role::goal: s = "goal (the mission's own goal; last in the goto file)"; break;
  }
  return s + "; route waypoint WP" + std::to_string(p.route_index) + "; arrival " + interval_text(p.at) + " UTC";
}

std::string route_text(const std::vector<GeoWaypoint>& route, const RouteMeta& meta) {
  std::string s = route_name(meta) + ", status " + meta.status + "; departure " +
                  iso8601_utc(meta.depart_unix_s) + ", arrival " + interval_text(route.back()) +
                  " UTC; " + std::to_string(route.size()) + " waypoints";
  if (!meta.forecast.empty()) s += "; forecast " + meta.forecast;
  return s;
}

ordered_json position(const GeoWaypoint& w) { return {round7(w.lon_deg), round7(w.lat_deg)}; }

std::string feature_collection(ordered_json features) {
  ordered_json fc;
  fc["type"] = "FeatureCollection";
  fc["features"] = std::move(features);
  return fc.dump(1) + "\n";
}

// ---------------------------------------------------------------------------------------------
// XML

std::string xml_escape(const std::string& text) {
  std::string s;
  s.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&apos;"; break;
      default: s += c;
    }
  }
  return s;
}

std::string degrees(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7f", round7(v));
  return std::string(buf) == "-0.0000000" ? "0.0000000" : buf;
}

/// GPX longitudes lie in [-180, 180): 180 is the same meridian as -180.
double gpx_lon(double lon_deg) { return round7(lon_deg) >= 180.0 ? -180.0 : lon_deg; }

std::string element(const char* name, const std::string& text) {
  return std::string("<") + name + ">" + xml_escape(text) + "</" + name + ">";
}

std::string gpx_point(const char* tag, const GeoWaypoint& w, const std::string& name,
                      const std::string& desc, const std::string& type, const char* indent) {
  std::string s = std::string(indent) + "<" + tag + " lat=\"" + degrees(w.lat_deg) + "\" lon=\"" +
                  degrees(gpx_lon(w.lon_deg)) + "\">";
  // wptType's order: ele, time, ..., name, cmt, desc, src, link, sym, type
  s += element("time", iso8601_utc(w.t_max_unix_s));
  s += element("name", name);
  s += element("desc", desc);
  if (!type.empty()) s += element("type", type);
  return s + "</" + tag + ">\n";
}

std::string kml_coordinates(const GeoWaypoint& w) { return degrees(w.lon_deg) + "," + degrees(w.lat_deg); }

std::string kml_span(double begin_unix_s, double end_unix_s) {
  return "<TimeSpan>" + element("begin", iso8601_utc(begin_unix_s)) +
         element("end", iso8601_utc(end_unix_s)) + "</TimeSpan>";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// GeoJSON

std::string geojson_route(const std::vector<GeoWaypoint>& route, const RouteMeta& meta) {
  check_route(route);
  ordered_json coords = ordered_json::array();
  for (const auto& w : route) coords.push_back(position(w));
  ordered_json line;
  line["type"] = "Feature";
  line["geometry"] = {{"type", "LineString"}, {"coordinates", std::move(coords)}};
  // Property names of at most 10 characters: a Shapefile keeps them as they are.
  line["properties"] = {{"name", route_name(meta)},
                        {"status", meta.status},
                        {"algorithm", meta.algorithm},
                        {"depart_utc", iso8601_utc(meta.depart_unix_s)},
                        {"t_min_utc", iso8601_utc(route.back().t_min_unix_s)},
                        {"t_max_utc", iso8601_utc(route.back().t_max_unix_s)},
                        {"waypoints", route.size()},
                        {"forecast", meta.forecast.empty() ? ordered_json(nullptr) : ordered_json(meta.forecast)}};
  return feature_collection(ordered_json::array({std::move(line)}));
}

std::string geojson_route_waypoints(const std::vector<GeoWaypoint>& route, const RouteMeta& meta) {
  check_route(route);
  ordered_json features = ordered_json::array();
  for (std::size_t i = 0; i < route.size(); ++i) {
    const GeoWaypoint& w = route[i];
    const bool banded = w.dive_profile >= 0 && static_cast<std::size_t>(w.dive_profile) < meta.dive_bands.size() &&
                        !meta.dive_bands[w.dive_profile].empty();
    ordered_json f;
    f["type"] = "Feature";
    f["geometry"] = {{"type", "Point"}, {"coordinates", position(w)}};
    f["properties"] = {{"index", i},
                       {"name", "WP" + std::to_string(i)},
                       {"t_min_utc", iso8601_utc(w.t_min_unix_s)},
                       {"t_max_utc", iso8601_utc(w.t_max_unix_s)},
                       {"dive_prof", w.dive_profile >= 0 ? ordered_json(w.dive_profile) : ordered_json(nullptr)},
                       {"dive_band", banded ? ordered_json(meta.dive_bands[w.dive_profile]) : ordered_json(nullptr)},
                       {"hold_s", w.hold_s}};
    features.push_back(std::move(f));
  }
  return feature_collection(std::move(features));
}

std::string geojson_goto_waypoints(const std::vector<GotoPoint>& points, const RouteMeta&) {
  check_goto(points);
  ordered_json features = ordered_json::array();
  const std::size_t starts = points.front().role == GotoPoint::Role::start ? 1 : 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const GotoPoint& p = points[k];
    const bool listed = p.role != GotoPoint::Role::start;
    ordered_json f;
    f["type"] = "Feature";
    f["geometry"] = {{"type", "Point"}, {"coordinates", position(p.at)}};
    f["properties"] = {{"index", k},
                       {"name", goto_name(points, k)},
                       {"role", to_string(p.role)},
                       {"goto_wpt", listed ? ordered_json(k - starts) : ordered_json(nullptr)},
                       {"route_idx", p.route_index},
                       {"t_min_utc", iso8601_utc(p.at.t_min_unix_s)},
                       {"t_max_utc", iso8601_utc(p.at.t_max_unix_s)},
                       {"slocum_lon", listed ? ordered_json(slocum_coordinate(p.at.lon_deg)) : ordered_json(nullptr)},
                       {"slocum_lat", listed ? ordered_json(slocum_coordinate(p.at.lat_deg)) : ordered_json(nullptr)}};
    features.push_back(std::move(f));
  }
  return feature_collection(std::move(features));
}

// ---------------------------------------------------------------------------------------------
// GPX 1.1

std::string gpx_route(const std::vector<GeoWaypoint>& route, const std::vector<GotoPoint>& points,
                      const RouteMeta& meta) {
  check_route(route);
  check_goto(points);
  double lat_min = 90.0, lat_max = -90.0, lon_min = 180.0, lon_max = -180.0;
  auto extend = [&](const GeoWaypoint& w) {
    lat_min = std::min(lat_min, w.lat_deg);
    lat_max = std::max(lat_max, w.lat_deg);
    lon_min = std::min(lon_min, gpx_lon(w.lon_deg));
    lon_max = std::max(lon_max, gpx_lon(w.lon_deg));
  };
  for (const auto& w : route) extend(w);
  for (const auto& p : points) extend(p.at);
  const double plan_s = std::isfinite(meta.plan_unix_s) ? meta.plan_unix_s : meta.depart_unix_s;

  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<gpx version=\"1.1\" creator=\"meander\" xmlns=\"http://www.topografix.com/GPX/1/1\""
    << " xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\""
    << " xsi:schemaLocation=\"http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd\">\n";
  // metadataType's order: name, desc, author, copyright, link, time, keywords, bounds
  s << " <metadata>" << element("name", route_name(meta))
    << element("desc", route_text(route, meta) +
                           ". Route points: <time> is the latest arrival (t_max), <desc> the whole "
                           "interval. Waypoints: the goto list in upload order, the start first.")
    << element("time", iso8601_utc(plan_s)) << "<bounds minlat=\"" << degrees(lat_min)
    << "\" minlon=\"" << degrees(lon_min) << "\" maxlat=\"" << degrees(lat_max) << "\" maxlon=\""
    << degrees(lon_max) << "\"/></metadata>\n";
  for (std::size_t k = 0; k < points.size(); ++k)
    s << gpx_point("wpt", points[k].at, goto_name(points, k), goto_text(points, k),
                   to_string(points[k].role), " ");
  // rteType's order: name, cmt, desc, src, link, number, type, extensions, rtept
  s << " <rte>" << element("name", route_name(meta)) << element("desc", route_text(route, meta))
    << element("type", "glider route") << "\n";
  for (std::size_t i = 0; i < route.size(); ++i)
    s << gpx_point("rtept", route[i], "WP" + std::to_string(i), waypoint_text(route[i], meta), "", "  ");
  s << " </rte>\n</gpx>\n";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// KML 2.2

std::string kml_route(const std::vector<GeoWaypoint>& route, const std::vector<GotoPoint>& points,
                      const RouteMeta& meta) {
  check_route(route);
  check_goto(points);
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n"
    << " " << element("name", route_name(meta)) << "\n"
    << " " << element("description", route_text(route, meta)) << "\n"
    << " <Style id=\"route\"><LineStyle><color>ff0000ff</color><width>3</width></LineStyle></Style>\n";
  // Feature's order: name, ..., description, TimePrimitive, styleUrl, ..., then the geometry
  s << " <Placemark>" << element("name", route_name(meta)) << element("description", route_text(route, meta))
    << kml_span(meta.depart_unix_s, route.back().t_max_unix_s) << "<styleUrl>#route</styleUrl>"
    << "<LineString><tessellate>1</tessellate><coordinates>";
  for (std::size_t i = 0; i < route.size(); ++i) s << (i ? " " : "") << kml_coordinates(route[i]);
  s << "</coordinates></LineString></Placemark>\n";
  s << " <Folder>" << element("name", "goto waypoints")
    << element("description", "The goto list in upload order, the start (not in the goto file) first.")
    << "\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    const GeoWaypoint& w = points[k].at;
    s << "  <Placemark>" << element("name", goto_name(points, k)) << element("description", goto_text(points, k))
      << kml_span(w.t_min_unix_s, w.t_max_unix_s) << "<Point><coordinates>" << kml_coordinates(w)
      << "</coordinates></Point></Placemark>\n";
  }
  s << " </Folder>\n</Document>\n</kml>\n";
  return s.str();
}

}  // namespace meander
