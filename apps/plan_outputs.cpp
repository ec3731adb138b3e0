// Operator files of a geographic plan, shared by `meander plan` and `meander daemon`.
#include "apps/plan_outputs.hpp"

#include "apps/operator_outputs.hpp"
#include "apps/report.hpp"

#include <cstdio>

namespace meander::app {

namespace {

/// The route in WGS84 and UTC.
std::vector<GeoWaypoint> geo_route(const SearchResult& r, const GeoFrame& geo) {
  std::vector<GeoWaypoint> out;
  for (const auto& w : r.path) {
    GeoWaypoint g;
    geo.mapping->to_geographic(w.position.x(), w.position.y(), g.lon_deg, g.lat_deg);
    g.t_min_unix_s = geo.epoch_unix_s + w.arrival.lo;
    g.t_max_unix_s = geo.epoch_unix_s + w.arrival.hi;
    g.dive_profile = w.profile;
    out.push_back(g);
  }
  return out;
}

}  // namespace

/// GeoJSON, the Slocum goto list (thinned to the cap, the start dropped: the glider is there)
/// and the MOOS-IvP points string. Returns the file names written.
std::vector<std::string> write_operator_outputs(const std::filesystem::path& dir,
                                                const MissionConfig& m, const SearchResult& r,
                                                const GeoFrame& geo) {
  const std::vector<GeoWaypoint> route = geo_route(r, geo);
  std::vector<std::string> written;
  if (route.size() < 2) return written;  // start and goal on one vertex: nothing to fly
  const RouteMeta meta{name(r.algorithm), to_string(r.status), geo.epoch_unix_s};
  write_file_atomic((dir / "route.geojson").string(), geojson_route(route, meta));
  written.push_back((dir / "route.geojson").string());

  std::vector<Vec2> xy;
  for (const auto& w : r.path) xy.push_back(w.position);
  const auto keep = thin_route(xy, static_cast<std::size_t>(m.outputs.goto_max_waypoints) + 1);
  std::vector<GeoWaypoint> goto_points;
  std::vector<Vec2> moos;
  for (std::size_t k = 1; k < keep.size(); ++k) {
    goto_points.push_back(route[keep[k]]);
    moos.push_back(xy[keep[k]]);
  }
  // The route ends at the grid vertex nearest the goal (within spacing / sqrt 2); the glider is
  // sent to the goal itself.
  goto_points.back().lon_deg = m.geo.goal_lonlat.x();
  goto_points.back().lat_deg = m.geo.goal_lonlat.y();
  moos.back() = m.goal;
  if (!goto_points.empty()) {
    GotoOptions o;
    o.max_waypoints = static_cast<std::size_t>(m.outputs.goto_max_waypoints);
    o.list_when_wpt_dist_m = m.outputs.goto_wpt_dist_m;
    o.initial_wpt = m.outputs.goto_initial_wpt;
    o.num_legs_to_run = m.outputs.goto_num_legs_to_run;
    const std::string comment =
        std::string("meander ") + name(r.algorithm) + " route, departing " +
        iso8601_utc(geo.epoch_unix_s) + ", arrival " + iso8601_utc(route.back().t_min_unix_s) +
        " .. " + iso8601_utc(route.back().t_max_unix_s) + "\n" + std::to_string(goto_points.size()) +
        " of " + std::to_string(route.size() - 1) + " route waypoints (shape-preserving thinning); the last is the mission goal";
    write_file_atomic((dir / m.outputs.goto_file).string(), slocum_goto(goto_points, o, comment));
    written.push_back((dir / m.outputs.goto_file).string());
  }
  char origin[160];
  std::snprintf(origin, sizeof origin, "// LatOrigin = %.7f, LongOrigin = %.7f\n", geo.origin_lat_deg,
                geo.origin_lon_deg);
  write_file_atomic((dir / "moos_points.txt").string(), std::string(origin) + moos_points(moos) + "\n");
  written.push_back((dir / "moos_points.txt").string());
  return written;
}

}  // namespace meander::app
