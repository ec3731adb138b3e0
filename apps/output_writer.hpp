#pragma once
/// A plan's output files behind one interface and one list: route.json, route.csv, plot.svg and
/// the operator files of a geographic mission (the GIS files route.geojson,
/// route_waypoints.geojson, goto_waypoints.geojson, route.gpx and route.kml, the Slocum goto
/// list, the MOOS-IvP points). Writers are pure (context in, text out); write_plan_outputs is the one function
/// that touches the filesystem. Used by `meander plan`; meant for the daemon and the scenarios.
///
/// Adding a format: a writer file with a factory `make_..._writer()` declared below, and one
/// line in output_writers() (output_writer.cpp).

#include "apps/operator_outputs.hpp"
#include "apps/report.hpp"
#include "config/geodesy.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// What the writers take from a mission's `outputs` section (MissionConfig::outputs; see
/// app::output_settings in apps/plan_outputs.hpp for the conversion).
struct OutputSettings {
  GotoOptions goto_options;                ///< the goto list's b_args and waypoint cap
  std::string goto_file = "goto_l10.ma";   ///< file name of the goto list
  MoosGrid moos_grid = MoosGrid::utm;      ///< local grid of moos_points.txt
};

/// Everything a writer may need about one plan. The referenced problem, result and frame must
/// outlive the context.
struct PlanOutputContext {
  PlanOutputContext(const PlanningProblem& problem_in, const SearchResult& result_in)
      : problem(problem_in), result(result_in) {}

  const PlanningProblem& problem;  ///< the problem summarised in route.json and drawn in plot.svg
  const SearchResult& result;      ///< the plan
  /// The mission's frame; null, or one without a mapping, means a planar mission (no operator
  /// files, planar route.json and plot).
  const GeoFrame* geo = nullptr;
  OutputSettings outputs;
  /// The goal the operator files send the glider to (the route ends at the grid vertex nearest
  /// to it): planning metres, and WGS84 degrees (lon, lat). Unset: problem.goal and its image.
  std::optional<Vec2> goal_m;
  std::optional<Vec2> goal_lonlat_deg;
  /// route.json's wall_time_s; NaN is written as null (the daemon's plans).
  double wall_time_s = std::numeric_limits<double>::quiet_NaN();
  /// The problem's field, dive profiles and graph are the ones the plan was searched on. False
  /// (the daemon, when the forecast has moved on): plot.svg is not drawn and an older one is
  /// removed, as a plot of another field must not pass for this plan's.
  bool field_is_plans = true;
  /// The daemon's block at the end of route.json (plan number, forecast version and label...);
  /// unset for `meander plan`.
  std::optional<PublicationStamp> publication;
  /// `meander plan` on forecast files: the forecast the mission's own plan ran on, route.json's
  /// top-level "forecast" object; unset for analytic fields and for the daemon (its
  /// publication names the forecast).
  std::optional<ForecastId> forecast;

  /// The frame when it can place points on the Earth, else null.
  const GeoFrame* geographic() const noexcept { return geo && geo->mapping ? geo : nullptr; }
};

/// One output file of a plan. Implementations are stateless and thread-safe.
class OutputWriter {
 public:
  virtual ~OutputWriter() = default;
  /// The file's name inside the output folder (may depend on the settings: the goto list).
  virtual std::string file_name(const PlanOutputContext& ctx) const = 0;
  /// Whether this plan has this file (e.g. geographic missions only, found routes only). A file
  /// that does not apply is removed from the folder, so none outlives the plan it belonged to.
  virtual bool applies(const PlanOutputContext& ctx) const = 0;
  /// The file's content; called only when applies(ctx). Pure: no filesystem, no clock.
  virtual std::string render(const PlanOutputContext& ctx) const = 0;
  /// A file of a geographic plan for the pilot (the GIS files, goto list, MOOS points).
  virtual bool operator_file() const noexcept { return false; }
};

/// Every output of a plan, in the order they are listed to the user: route.json, route.csv,
/// plot.svg, route.geojson, route_waypoints.geojson, goto_waypoints.geojson, route.gpx,
/// route.kml, the goto list, moos_points.txt.
const std::vector<std::unique_ptr<const OutputWriter>>& output_writers();

/// What write_plan_outputs did: full paths, in output_writers() order.
struct WrittenOutputs {
  std::vector<std::string> written;  ///< files written (atomically)
  std::vector<std::string> removed;  ///< files of writers that did not apply that existed and were removed
};

/// Writes every applicable output of the plan into `dir` (which must exist), all or nothing:
/// each file is written to `<file>.tmp.<pid>` and fsynced, and only when every one is on disk
/// are the files of the writers that do not apply removed (an older plan's goto list is one
/// upload away from the glider) and the temporaries renamed over the old files, in reverse
/// list order, so route.json, which readers poll, lands last and finds its companions in
/// place. Throws std::runtime_error naming the path and the system error when a file cannot be
/// written; then no temporary is left and the previous plan's files are untouched.
WrittenOutputs write_plan_outputs(const std::filesystem::path& dir, const PlanOutputContext& ctx);

// The writers, one factory per format (listed in output_writers()).
std::unique_ptr<const OutputWriter> make_route_json_writer();  ///< route.json (report_writers.cpp)
std::unique_ptr<const OutputWriter> make_route_csv_writer();   ///< route.csv
std::unique_ptr<const OutputWriter> make_plot_svg_writer();    ///< plot.svg
std::unique_ptr<const OutputWriter> make_geojson_writer();     ///< route.geojson (operator_writers.cpp)
std::unique_ptr<const OutputWriter> make_route_waypoints_geojson_writer();  ///< route_waypoints.geojson
std::unique_ptr<const OutputWriter> make_goto_geojson_writer(); ///< goto_waypoints.geojson
std::unique_ptr<const OutputWriter> make_gpx_writer();         ///< route.gpx
std::unique_ptr<const OutputWriter> make_kml_writer();         ///< route.kml
std::unique_ptr<const OutputWriter> make_slocum_goto_writer(); ///< goto_lNN.ma
std::unique_ptr<const OutputWriter> make_moos_points_writer(); ///< moos_points.txt

}  // namespace meander
