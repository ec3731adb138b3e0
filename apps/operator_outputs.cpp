#include "apps/operator_outputs.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <stdexcept>

namespace meander {

namespace {
double round7(double v) { return std::round(v * 1e7) / 1e7; }
}  // namespace

std::string geojson_route(const std::vector<GeoWaypoint>& route, const RouteMeta& meta) {
  using nlohmann::ordered_json;
  ordered_json line_coords = ordered_json::array();
  for (const auto& w : route) line_coords.push_back({round7(w.lon_deg), round7(w.lat_deg)});
  ordered_json features = ordered_json::array();
  ordered_json line;
  line["type"] = "Feature";
  line["geometry"] = {{"type", "LineString"}, {"coordinates", line_coords}};
  line["properties"] = {{"kind", "route"},
                        {"algorithm", meta.algorithm},
                        {"status", meta.status},
                        {"departure", iso8601_utc(meta.depart_unix_s)}};
  if (!route.empty()) {
    line["properties"]["arrival_min"] = iso8601_utc(route.back().t_min_unix_s);
    line["properties"]["arrival_max"] = iso8601_utc(route.back().t_max_unix_s);
  }
  if (route.size() >= 2) features.push_back(line);
  for (std::size_t i = 0; i < route.size(); ++i) {
    const auto& w = route[i];
    ordered_json p;
    p["type"] = "Feature";
    p["geometry"] = {{"type", "Point"}, {"coordinates", {round7(w.lon_deg), round7(w.lat_deg)}}};
    p["properties"] = {{"kind", "waypoint"},
                       {"index", i},
                       {"t_min", iso8601_utc(w.t_min_unix_s)},
                       {"t_max", iso8601_utc(w.t_max_unix_s)}};
    if (w.dive_profile >= 0) p["properties"]["dive_profile"] = w.dive_profile;
    features.push_back(p);
  }
  ordered_json fc;
  fc["type"] = "FeatureCollection";
  fc["features"] = features;
  return fc.dump(1) + "\n";
}

std::string slocum_coordinate(double deg) {
  if (!std::isfinite(deg)) throw std::invalid_argument("slocum coordinate: not finite");
  const double total_min = std::round(std::abs(deg) * 60.0 * 1e4) / 1e4;
  const double whole = std::floor(total_min / 60.0 + 1e-12);
  double minutes = total_min - whole * 60.0;
  if (minutes < 0.0) minutes = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%.4f", deg < 0.0 && total_min > 0.0 ? "-" : "",
                whole * 100.0 + minutes);
  return buf;
}

std::string slocum_goto(const std::vector<GeoWaypoint>& waypoints, const GotoOptions& o,
                        const std::string& comment) {
  if (waypoints.empty()) throw std::invalid_argument("goto file: no waypoints");
  if (waypoints.size() > o.max_waypoints)
    throw std::invalid_argument("goto file: " + std::to_string(waypoints.size()) +
                                " waypoints exceed the cap of " + std::to_string(o.max_waypoints));
  std::ostringstream s;
  s << "behavior_name=goto_list\n";
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) s << "# " << line << "\n";
  char buf[512];
  s << "<start:b_arg>\n";
  std::snprintf(buf, sizeof buf,
                "    b_arg: num_legs_to_run(nodim) %d    # -2 traverse once, -1 loop\n"
                "    b_arg: start_when(enum) %d          # 0 BAW_IMMEDIATELY\n"
                "    b_arg: list_stop_when(enum) %d      # 7 BAW_WHEN_WPT_DIST\n"
                "    b_arg: list_when_wpt_dist(m) %.0f\n"
                "    b_arg: initial_wpt(enum) %d         # 0..N-1, -1 after last achieved, -2 closest\n"
                "    b_arg: num_waypoints(nodim) %zu\n",
                o.num_legs_to_run, o.start_when, o.list_stop_when, o.list_when_wpt_dist_m,
                o.initial_wpt, waypoints.size());
  s << buf << "<end:b_arg>\n<start:waypoints>\n";
  for (const auto& w : waypoints)
    s << slocum_coordinate(w.lon_deg) << " " << slocum_coordinate(w.lat_deg) << "\n";
  s << "<end:waypoints>\n";
  return s.str();
}

std::vector<std::size_t> thin_route(const std::vector<Vec2>& xy, std::size_t max_points,
                                    double tolerance_m) {
  const std::size_t n = xy.size();
  if (n <= 2 || max_points >= n) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  if (max_points < 2) throw std::invalid_argument("thin_route: max_points must be >= 2");
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::size_t kept = 2;
  auto dist_to_segment = [&](std::size_t i, std::size_t a, std::size_t b) {
    const Vec2 ab = xy[b] - xy[a];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((xy[i] - xy[a]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (xy[i] - (xy[a] + t * ab)).norm();
  };
  while (kept < max_points) {
    // The point farthest from the segment of kept points that brackets it.
    double best = -1.0;
    std::size_t best_i = 0;
    std::size_t a = 0;
    for (std::size_t b = 1; b < n; ++b) {
      if (!keep[b]) continue;
      for (std::size_t i = a + 1; i < b; ++i) {
        const double d = dist_to_segment(i, a, b);
        if (d > best) {
          best = d;
          best_i = i;
        }
      }
      a = b;
    }
    if (best <= tolerance_m) break;
    keep[best_i] = true;
    ++kept;
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  return out;
}

std::string moos_points(const std::vector<Vec2>& xy) {
  std::ostringstream s;
  s << "points=";
  char buf[64];
  for (std::size_t i = 0; i < xy.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.1f,%.1f", i ? ":" : "", xy[i].x(), xy[i].y());
    s << buf;
  }
  return s.str();
}

}  // namespace meander
