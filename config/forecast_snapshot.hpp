#pragma once
/// The forecast module's snapshot building: a forecast mission's netCDF files -> fields (one
/// per dive profile) and the mission's land-masked grid. Reads only the mission's box, depths and
/// times (read_forecast_series, config/netcdf_forecast.hpp). Part of target meander_forecast,
/// which has no YAML: it takes the typed mission (config/mission_config.hpp) and throws
/// ConfigError for a forecast that does not cover it. Most callers want the problem builder's
/// make_forecast_snapshot / make_problem (config/problem_builder.hpp) instead.

#include "domain/current_field.hpp"
#include "domain/forecast_id.hpp"
#include "domain/grid_graph.hpp"
#include "domain/uncertainty.hpp"

#include <memory>
#include <string>
#include <vector>

namespace meander {

struct MissionConfig;  // config/mission_config.hpp

/// A forecast for a mission that is already under way: what a new forecast changes in its
/// PlanningProblem. Immutable once built; share it through shared_ptr<const ForecastSnapshot>.
struct ForecastSnapshot {
  /// The field (with dive profiles: the first profile's). Never null.
  std::shared_ptr<const CurrentField> field;
  /// One field per dive profile when the mission has more than one, else empty
  /// (PlanningProblem::dive_profiles).
  std::vector<std::shared_ptr<const CurrentField>> dive_profiles;
  /// The mission's grid, masked with this forecast's land (and graph.forbidden). Never null.
  std::shared_ptr<const GridGraph> graph;
  /// Which forecast this is. make_forecast_snapshot fills everything but `version` (0), which
  /// the runtime's ingestion sets when it accepts the snapshot.
  ForecastId id;
  /// uncertainty.current_mode ensemble: the members' half-width this snapshot's error holds
  /// (config/uncertainty_calibration.hpp); kind empty otherwise.
  BoundsDerivation derived_uncertainty;
};

/// What a forecast snapshot is built for: the mission's own first plan (`snapshot` false:
/// the departure must be covered, start and goal checked, errors name the mission file) or a
/// new forecast for a mission under way (`snapshot` true: the vehicle's latest time
/// `coverage_time_s`, planning seconds after the departure, must be covered, the goal and the
/// energy fallback checked, errors name the files).
struct ForecastUse {
  bool snapshot = false;
  double coverage_time_s = 0.0;  ///< snapshot only: planning seconds after the departure
};

/// The forecast mission `m`'s fields from the netCDF `files` (read with m.field.forecast's
/// variables, dive profiles, hold_last_slice and table_spacing_m; time origin the departure) and
/// its grid with the forecast's land (a cell is land when it is land in every dive profile) and
/// graph.forbidden masked. `id` gets label (the file names), files, run time, coverage,
/// provider (with its attributes) and the reader's warnings.
/// Requires a geographic mission (m.geo.mapping set) and non-empty `files`. Throws ForecastError
/// for a file it cannot use, ConfigError for a forecast that does not cover the mission (see
/// ForecastUse for which file and keys the messages name).
ForecastSnapshot read_forecast_snapshot(const MissionConfig& m, const std::vector<std::string>& files,
                                        const ForecastUse& use);

}  // namespace meander
