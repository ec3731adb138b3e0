// The problem builder (see problem_builder.hpp): moved out of mission_config.cpp.
#include "config/problem_builder.hpp"

#include "config/field_sources.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meander {

std::shared_ptr<const CurrentField> make_field(const FieldConfig& f) {
  const FieldSource* source = find_field_source(f.kind);
  if (source == nullptr) throw std::invalid_argument("make_field: unknown field kind");
  if (source->make_field == nullptr)
    throw std::invalid_argument("make_field: a " + std::string(source->name) +
                                " field needs its mission (make_problem)");
  return source->make_field(f);
}

GeoFrame geo_frame(const MissionConfig& m) {
  GeoFrame f;
  if (!m.geo.enabled) return f;
  f.mapping = m.geo.mapping;
  f.epoch_unix_s = m.geo.depart_unix_s;
  f.lon_min_deg = m.geo.lon_min_deg;
  f.lon_max_deg = m.geo.lon_max_deg;
  f.lat_min_deg = m.geo.lat_min_deg;
  f.lat_max_deg = m.geo.lat_max_deg;
  f.origin_lon_deg = m.geo.origin_lon_deg;
  f.origin_lat_deg = m.geo.origin_lat_deg;
  return f;
}

ForecastSnapshot make_forecast_snapshot(const MissionConfig& m, const std::vector<std::string>& files,
                                        double coverage_time_s, const std::string& label) {
  const FieldSource* source = find_field_source(m.field.kind);
  if (source == nullptr || source->file_snapshot == nullptr || !m.geo.enabled || !m.geo.mapping)
    throw std::invalid_argument("make_forecast_snapshot: " + m.source +
                                " is not a forecast mission (field.kind forecast)");
  if (files.empty()) throw std::invalid_argument("make_forecast_snapshot: no forecast files given");
  if (!std::isfinite(coverage_time_s))
    throw std::invalid_argument("make_forecast_snapshot: the coverage time must be finite");
  ForecastUse use;
  use.snapshot = true;
  use.coverage_time_s = coverage_time_s;
  ForecastSnapshot s = source->file_snapshot(m, files, use);
  if (!label.empty()) s.id.label = label;
  return s;
}

ForecastSnapshot make_forecast_snapshot(const MissionConfig& m, const FieldConfig& f,
                                        const std::string& label) {
  const FieldSource* source = find_field_source(f.kind);
  if (source != nullptr && source->geographic)
    throw ConfigError(m.source, "field.kind",
                      "an analytic forecast must be " + field_source_names(" or ", false) + " (got " +
                          source->name + ")");
  if (m.geo.enabled)
    throw ConfigError(m.source, "field.kind",
                      "a geographic mission takes forecasts from netCDF files, not analytic fields");
  FieldConfig bounded = f;
  bounded.bounds = m.domain;  // as the parser does for the mission's own field
  if (source == nullptr) make_field(bounded);  // throws: unknown field kind
  ForecastSnapshot s = source->mission_snapshot(m, bounded);
  s.id.label = label.empty() ? std::string(to_string(f.kind)) : label;
  return s;
}

PlanningProblem mission_settings(const MissionConfig& m) {
  PlanningProblem p;
  p.uncertainty = UncertaintyModel(m.errors, m.interior_points);
  p.uncertainty.set_derivation(m.data_uncertainty.derived);  // calibrated: what the pairs gave
  p.vehicle_speed = m.vehicle_speed;
  p.cost = m.cost;
  p.robust = m.robust;
  p.search = m.search;
  p.refine = m.refine;
  p.start = m.start;
  p.goal = m.goal;
  p.depart_time = m.departure_time;
  p.keep_out = m.keep_out_set;
  p.geo = geo_frame(m);
  return p;
}

PlanningProblem make_problem(const MissionConfig& m, const ForecastSnapshot& s) {
  if (!s.field || !s.graph)
    throw std::invalid_argument("make_problem: the forecast snapshot has no field or no graph");
  PlanningProblem p = mission_settings(m);
  p.field = s.field;
  p.dive_profiles = s.dive_profiles;
  p.graph = s.graph;
  if (!s.derived_uncertainty.kind.empty()) p.uncertainty.set_derivation(s.derived_uncertainty);  // ensemble
  return p;
}

ForecastSnapshot mission_snapshot(const MissionConfig& m) {
  const FieldSource* source = find_field_source(m.field.kind);
  if (source == nullptr) make_field(m.field);  // throws: unknown field kind
  return source->mission_snapshot(m, m.field);
}

PlanningProblem make_problem(const MissionConfig& m) { return make_problem(m, mission_snapshot(m)); }

}  // namespace meander
