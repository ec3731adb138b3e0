#pragma once
/// The problem builder: a parsed mission (MissionConfig, the typed settings of
/// config/mission_config.hpp) -> the PlanningProblem the searches and the runtime take, and the
/// forecast snapshots a mission under way re-plans on. Fields are built through the registry of
/// field sources (config/field_sources.hpp); forecast files through the forecast module
/// (config/forecast_snapshot.hpp). No YAML here.

#include "config/forecast_snapshot.hpp"
#include "config/mission_config.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <memory>
#include <string>
#include <vector>

namespace meander {

/// Builds the current field described by `f`.
std::shared_ptr<const CurrentField> make_field(const FieldConfig& f);

/// Builds the planning problem (field, grid with land, uncertainty, settings) for a mission.
/// The grid's cells whose centre lies in (or on the edge of) a graph.forbidden rectangle are land.
/// A MissionConfig from parse_mission_config always builds; one assembled in code that breaks a
/// domain invariant makes the domain constructors throw std::invalid_argument.
/// For a forecast mission this reads the netCDF files (only the mission's box, depths and
/// times) and throws ForecastError (config/netcdf_forecast.hpp) for files it cannot use, and
/// ConfigError for a mission the forecast does not cover (start or goal outside it or on land,
/// departure outside its times, a dive profile outside its depths).
PlanningProblem make_problem(const MissionConfig& m);

/// Mission `m`'s own snapshot, what make_problem(m) plans on: make_problem(m) is
/// make_problem(m, mission_snapshot(m)). Its `id` names a forecast mission's files, run time,
/// coverage and provider (version 0); an analytic field's id is left empty. Throws
/// as make_problem.
ForecastSnapshot mission_snapshot(const MissionConfig& m);

/// Everything of make_problem but the field, the dive profiles and the graph (all null): the
/// mission's uncertainty, speed, settings, start, goal, departure and keep-out zones. Reads no
/// file.
PlanningProblem mission_settings(const MissionConfig& m);

/// Builds a snapshot for the existing mission `m` (a forecast mission) from the netCDF `files`,
/// read with `m.field.forecast`'s settings (variables, dive profiles, hold_last_slice,
/// table_spacing_m). The field's time origin stays the mission's departure (planning time 0 is
/// `m.geo.depart_unix_s`); the forecast must cover `coverage_time_s` (planning seconds after
/// the departure: the vehicle's latest time) instead of the departure. The goal (and the
/// energy fallback when enabled) must lie in the forecast's water; the start is not checked:
/// the vehicle is elsewhere by now, and a start on land is the search's `invalid_start` status.
/// Throws ForecastError (config/netcdf_forecast.hpp) for a file it cannot use (it names the
/// file and why), ConfigError (file = the forecast files, key = the mission key concerned) for
/// a forecast that does not cover the mission, std::invalid_argument when `m` is not a forecast
/// mission or `files` is empty. `label` empty: the file names.
ForecastSnapshot make_forecast_snapshot(const MissionConfig& m, const std::vector<std::string>& files,
                                        double coverage_time_s, const std::string& label = "");

/// The same for an analytic field (kind meandering_jet, uniform or linear) of a planar mission:
/// the field from `f` (a linear field's bounds become the mission's domain), the mission's grid
/// with its land rectangles. Throws ConfigError (key `field.kind`) for a forecast kind or a
/// geographic mission; std::invalid_argument for field parameters the field rejects.
ForecastSnapshot make_forecast_snapshot(const MissionConfig& m, const FieldConfig& f,
                                        const std::string& label = "");

/// The planning problem of mission `m` on snapshot `s`: make_problem's settings (speed,
/// uncertainty, cost, robust, search, start, goal, departure) with `s`'s field, profiles and
/// graph. make_problem(m) equals make_problem(m, make_forecast_snapshot(m, m.field)) for an
/// analytic mission.
PlanningProblem make_problem(const MissionConfig& m, const ForecastSnapshot& s);

/// The geographic frame of a forecast mission (mapping, UTC epoch, box, origin); for a planar
/// mission the frame's mapping is null.
GeoFrame geo_frame(const MissionConfig& m);

}  // namespace meander
