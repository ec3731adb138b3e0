#pragma once
/// Operator outputs of `meander plan`: route.json, route.csv and plot.svg.

#include "domain/forecast_id.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <cstdint>
#include <optional>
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
/// was flown in a dive profile and the problem has several, and "dive_band" {top_m, bottom_m,
/// label} when the leg's field has a depth band (leg_band); problem.dive_bands lists the bands
/// the search could fly, with their dive_profile index.
///
/// When the search was refined (result.refinement, docs/algorithms.md "Continuous refinement"),
/// a "refinement" object: status (converged, budget, cancelled, skipped), improved,
/// graph_arrival and refined_arrival (as arrival_time: {min, max} and, geographic, min_utc and
/// max_utc), gain_percent (of the graph route's worst-case travel time), graph_waypoints,
/// refined_waypoints, legs_costed, current_model_calls, budget (current-model calls; 0: none),
/// sweeps, levels and wall_s (seconds spent refining, null when the caller did not measure
/// it). The top-level arrival, waypoints and wall_time_s are the published (refined) route's
/// and the whole plan's.
///
/// With `publication` (the daemon), route.json ends with a "daemon" object: plan_number,
/// published_utc (ISO 8601), forecast_version, forecast_label, the `forecast` object,
/// to_fallback, pid. Without it, `forecast` (`meander plan` on forecast files) is written as a
/// top-level "forecast" object. The forecast object: version, label, files, run_utc,
/// coverage_utc [first, last], provider (null when the files name none), provider_attributes
/// {name: value}, warnings [...].
std::string route_json(const PlanningProblem& problem, const SearchResult& result,
                       double wall_time_s, const GeoFrame* geo = nullptr,
                       const PublicationStamp* publication = nullptr,
                       const ForecastId* forecast = nullptr);

/// The refinement's gain in percent of the graph route's worst-case travel time:
/// 100 (graph.hi - refined.hi) / (graph.hi - depart); NaN when either is not finite.
double refinement_gain_percent(const RefinementReport& f, double depart);

/// One line on the refinement for summaries and logs ("" without a report): "arrival 9.69
/// (graph route 10.23, 5.3 % earlier; 21 waypoints; 0.002 s)", the worst-case arrival in time
/// units (geographic: its UTC and hours after the departure), or "kept the graph route (...)"
/// when it did not improve. The wall time appears only when it was measured.
std::string refinement_text(const SearchResult& r, const GeoFrame* geo = nullptr);

/// route.csv of a planar mission: header "index,x,y,t_min,t_max" then one line per waypoint.
std::string route_csv(const SearchResult& result);

/// route.csv: with a usable `geo` (a geographic mission) what a pilot reads, header
/// "index,lon,lat,utc_min,utc_max,hours_min,hours_max,dive_band,hold_h,x_m,y_m": WGS84 degrees
/// (6 decimals), the arrival interval in ISO 8601 UTC and in hours after the departure, the
/// depth band of the leg into the waypoint ("0-15 m"; empty for the start), the hold before
/// the next leg in hours (empty: none) and the planning-frame metres. Without: route_csv(result).
std::string route_csv(const PlanningProblem& problem, const SearchResult& result, const GeoFrame* geo);

/// The depth band of the leg into waypoint `w`: its dive profile's band, or the field's when
/// the problem has one profile; nullopt for the start and for fields without depth.
std::optional<DepthBand> leg_band(const PlanningProblem& problem, const Waypoint& w);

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
