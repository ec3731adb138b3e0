#pragma once
/// Operator outputs of `meander plan`: route.json, route.csv and plot.svg.

#include "domain/forecast_id.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <cstdint>
#include <string>

namespace meander {

/// How the daemon published a plan: route.json's "daemon" block.
struct PublicationStamp {
  std::uint64_t plan_number = 0;       ///< 1 for the daemon's first plan written
  double published_unix_s = 0.0;       ///< wall-clock time of publication (UTC seconds)
  /// The forecast the plan ran on (its version, label, files, run time, coverage), written
  /// as forecast_version, forecast_label and the whole `forecast` object.
  ForecastId forecast;
  bool to_fallback = false;            ///< the plan leads to the fallback goal
  long pid = 0;                        ///< the daemon's process id
};

/// route.json: status, algorithm, departure_time, arrival_time {min, max}, waypoints
/// [{x, y, t_min, t_max}], counters {rcfc, cfc, cmc, expanded}, wall_time_s, plus the problem
/// summary (start, goal, vehicle speed, grid, uncertainty). Infinite times are written as null.
///
/// With `geo` (a geographic mission), every waypoint also has lon, lat (WGS84 degrees), t_min_utc
/// and t_max_utc (ISO 8601), the top level departure_utc and arrival_time.min_utc/max_utc, and
/// the problem summary the origin and geographic box; x, y stay planning-frame metres and times
/// seconds after the departure. Waypoints carry "dive_profile" (index) when the leg into them
/// was flown in a dive profile and the problem has several.
///
/// With `publication` (the daemon), route.json ends with a "daemon" object: plan_number,
/// published_utc (ISO 8601), forecast_version, forecast_label, to_fallback, pid.
std::string route_json(const PlanningProblem& problem, const SearchResult& result,
                       double wall_time_s, const GeoFrame* geo = nullptr,
                       const PublicationStamp* publication = nullptr);

/// route.csv: header "index,x,y,t_min,t_max" then one line per waypoint.
std::string route_csv(const SearchResult& result);

/// plot.svg: current speed (colour) and arrows at the departure time over the graph's domain,
/// land cells, the route, start and goal (the paper's Figure 6), and beneath it the arrival
/// intervals [t-, t+] along the route (Figure 9). Valid for every status (no route: no line).
///
/// With `geo`, the map is drawn in longitude/latitude over the mission's geographic box
/// (axes in degrees east/north, aspect true at the box's mid latitude), with land from the
/// field's statuses and the graph's land cells, current arrows at departure and the route; the
/// interval panel labels times in hours after the departure (UTC of the departure in the title).
///
/// The map (docs/maps.md): land as smooth filled coastlines, the current at departure, the
/// route coloured by dive band when the problem has several profiles, the current on each leg
/// when it is flown, and geographically a lon/lat graticule in degrees and minutes, a scale bar,
/// a north arrow and, with `goto_m` (planning metres, upload order, the goal last), the goto
/// waypoints actually uploaded as numbered markers.
std::string plot_svg(const PlanningProblem& problem, const SearchResult& result,
                     const GeoFrame* geo = nullptr, const std::vector<Vec2>* goto_m = nullptr);

/// Writes `content` to `path` atomically (temporary file in the same directory, fsync, rename).
/// Throws std::runtime_error naming the path and the system error.
void write_file_atomic(const std::string& path, const std::string& content);

/// The first half of write_file_atomic: writes `content` to `tmp` and fsyncs it; on failure
/// removes whatever it created and throws std::runtime_error naming `path` (the file it stands
/// for) and the system error. The caller renames `tmp` over `path`.
void write_temporary_file(const std::string& tmp, const std::string& path,
                          const std::string& content);

}  // namespace meander
