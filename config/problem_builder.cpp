// The problem builder (see problem_builder.hpp): moved out of mission_config.cpp.
#include "config/problem_builder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meander {

namespace {

/// The planar mission's grid with its land rectangles.
std::shared_ptr<const GridGraph> planar_graph(const MissionConfig& m) {
  auto graph = std::make_shared<GridGraph>(m.domain, m.spacing, m.connectivity);
  if (!m.forbidden.empty())
    graph->mark_land([&](const Vec2& centre) {
      return std::any_of(m.forbidden.begin(), m.forbidden.end(),
                         [&](const Rect& land) { return land.contains(centre); });
    });
  return graph;
}

}  // namespace

std::shared_ptr<const CurrentField> make_field(const FieldConfig& f) {
  switch (f.kind) {
    case FieldConfig::Kind::meandering_jet:
      return std::make_shared<MeanderingJet>(f.jet);
    case FieldConfig::Kind::uniform:
      return std::make_shared<UniformField>(f.velocity);
    case FieldConfig::Kind::linear:
      return std::make_shared<LinearField>(f.velocity, f.gradient, f.origin, f.bounds);
    case FieldConfig::Kind::forecast:
      throw std::invalid_argument("make_field: a forecast field needs its mission (make_problem)");
  }
  throw std::invalid_argument("make_field: unknown field kind");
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
  if (m.field.kind != FieldConfig::Kind::forecast || !m.geo.enabled || !m.geo.mapping)
    throw std::invalid_argument("make_forecast_snapshot: " + m.source +
                                " is not a forecast mission (field.kind forecast)");
  if (files.empty()) throw std::invalid_argument("make_forecast_snapshot: no forecast files given");
  if (!std::isfinite(coverage_time_s))
    throw std::invalid_argument("make_forecast_snapshot: the coverage time must be finite");
  ForecastUse use;
  use.snapshot = true;
  use.coverage_time_s = coverage_time_s;
  ForecastSnapshot s = read_forecast_snapshot(m, files, use);
  if (!label.empty()) s.id.label = label;
  return s;
}

ForecastSnapshot make_forecast_snapshot(const MissionConfig& m, const FieldConfig& f,
                                        const std::string& label) {
  if (f.kind == FieldConfig::Kind::forecast)
    throw ConfigError(m.source, "field.kind",
                      "an analytic forecast must be meandering_jet, uniform or linear (got forecast)");
  if (m.geo.enabled)
    throw ConfigError(m.source, "field.kind",
                      "a geographic mission takes forecasts from netCDF files, not analytic fields");
  FieldConfig bounded = f;
  bounded.bounds = m.domain;  // as the parser does for the mission's own field
  ForecastSnapshot s;
  s.field = make_field(bounded);
  s.graph = planar_graph(m);
  s.id.label = label.empty() ? std::string(to_string(f.kind)) : label;
  return s;
}

PlanningProblem mission_settings(const MissionConfig& m) {
  PlanningProblem p;
  p.uncertainty = UncertaintyModel(m.errors, m.interior_points);
  p.vehicle_speed = m.vehicle_speed;
  p.cost = m.cost;
  p.robust = m.robust;
  p.search = m.search;
  p.start = m.start;
  p.goal = m.goal;
  p.depart_time = m.departure_time;
  return p;
}

PlanningProblem make_problem(const MissionConfig& m, const ForecastSnapshot& s) {
  if (!s.field || !s.graph)
    throw std::invalid_argument("make_problem: the forecast snapshot has no field or no graph");
  PlanningProblem p = mission_settings(m);
  p.field = s.field;
  p.dive_profiles = s.dive_profiles;
  p.graph = s.graph;
  return p;
}

PlanningProblem make_problem(const MissionConfig& m) {
  if (m.field.kind == FieldConfig::Kind::forecast)
    return make_problem(m, read_forecast_snapshot(m, m.field.forecast.files, ForecastUse{}));
  ForecastSnapshot s;
  s.field = make_field(m.field);
  s.graph = planar_graph(m);
  return make_problem(m, s);
}

}  // namespace meander
