// Forecast snapshots from netCDF files (see forecast_snapshot.hpp): moved unchanged out of
// mission_config.cpp's former make_forecast_parts.
#include "config/forecast_snapshot.hpp"

#include "config/number_text.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/uncertainty_calibration.hpp"
#include "domain/gridded_field.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>
#include <utility>

namespace meander {

namespace {

using config_text::format_number;

/// `lon` shifted by whole turns to lie within 180 degrees of `ref` (as the mission parser).
double lon_near(double lon, double ref) { return lon + 360.0 * std::round((ref - lon) / 360.0); }

std::string files_text(const std::vector<std::string>& files) {
  std::string out;
  for (std::size_t i = 0; i < files.size(); ++i) out += (i > 0 ? ", " : "") + files[i];
  return out;
}

}  // namespace

ForecastSnapshot read_forecast_snapshot(const MissionConfig& m, const std::vector<std::string>& in_files,
                                        const ForecastUse& use) {
  const ForecastFieldConfig& fc = m.field.forecast;
  const GeoMissionConfig& g = m.geo;
  // Only the mission's box (the planar rectangle's geographic outline, plus the reader's one
  // cell of margin) and the depths the dive profiles need, down to the deepest bottom plus the
  // altimeter margin (mission_box_options, config/uncertainty_calibration.hpp).
  ForecastReadOptions o = mission_box_options(m);
  o.u_err_var = fc.u_err_var;
  o.v_err_var = fc.v_err_var;
  // The mission's own plan: from the earliest departure a scan may ask for (scan.window is
  // relative to the departure). A snapshot: from the vehicle's latest time on.
  const double from_unix_s = use.snapshot ? g.depart_unix_s + use.coverage_time_s
                                          : g.depart_unix_s + std::min(0.0, m.scan.window_begin);
  o.time_min_s = from_unix_s;
  ForecastGrid grid = read_forecast_series(in_files, o);
  // uncertainty.current_mode ensemble: the members' spread becomes the grid's error.
  const BoundsDerivation derived = apply_data_uncertainty(m, o, in_files, grid);

  const std::string files = files_text(in_files);
  // Errors about the mission's own plan name the mission file; a snapshot's name its files.
  const std::string& error_file = use.snapshot ? files : m.source;
  const std::string forecast_note = use.snapshot ? std::string() : " (forecast " + files + ")";
  const std::string in_files_note = use.snapshot ? std::string() : " in " + files;
  // A departure at (or after) the last forecast time could not leave: the forecast must cover
  // some time after it, unless the last slice is held on purpose, and then not too far out.
  const double need_unix_s = use.snapshot ? g.depart_unix_s + use.coverage_time_s : g.depart_unix_s;
  const bool outside = need_unix_s < grid.time_s.front() || !(need_unix_s < grid.time_s.back());
  // How far outside, against the grid's own ends (the time window keeps the first slice when
  // the departure precedes the file, and the last when it follows it).
  const double outside_s = need_unix_s < grid.time_s.front() ? grid.time_s.front() - need_unix_s
                                                             : need_unix_s - grid.time_s.back();
  const double limit_s = fc.hold_limit_h * 3600.0;
  if (outside && (!fc.hold_last_slice || outside_s > limit_s)) {
    // The time window kept only the slices near the departure: name the files' true span.
    double first = grid.time_s.front(), last = grid.time_s.back();
    try {
      std::tie(first, last) = forecast_series_time_span(in_files, o);
    } catch (const std::exception&) {
      // the grid was read from these files a moment ago; keep its own ends if this fails
    }
    const bool before = need_unix_s < first;
    std::ostringstream where;
    where.precision(1);
    where << std::fixed << (before ? first - need_unix_s : need_unix_s - last) / 3600.0 << " h "
          << (before ? "before its first time " + iso8601_utc(first)
                     : "after its last time " + iso8601_utc(last));
    const std::string span = "[" + iso8601_utc(first) + ", " + iso8601_utc(last) + "]";
    const std::string limit = "field.hold_limit_h = " + format_number(fc.hold_limit_h) + " h";
    std::string why = before ? std::string() : "; a departure needs forecast times after it";
    if (!fc.hold_last_slice)
      why += outside_s > limit_s
                 ? " (field.hold_last_slice: true holds the first and last slices, but only up to " +
                       limit + "; get a forecast that covers the time)"
                 : " (field.hold_last_slice: true holds the first and last slices, up to " + limit + ")";
    else
      why += "; field.hold_last_slice holds a slice at most " + limit +
             ": a slice that old is no forecast (get a forecast that covers the time, or raise "
             "field.hold_limit_h to plan on the stale slice anyway)";
    if (!use.snapshot)
      throw ConfigError(m.source, "mission.departure_time",
                        iso8601_utc(g.depart_unix_s) + " is outside the forecast's times, " +
                            where.str() + ": " + files + " covers " + span + why);
    throw ConfigError(files, "",
                      "does not cover the vehicle's time " + iso8601_utc(need_unix_s) + " (" +
                          format_number(use.coverage_time_s) + " s after the departure), " +
                          where.str() + ": it covers " + span + why);
  }

  // A band from the surface needs a first level near it: say so with the key that sets it.
  // (Depths are often float in the file: 6 digits, "1.0182" rather than "1.01820003986".)
  const auto depth_text = [](double d) {
    std::ostringstream os;
    os.precision(6);
    os << d;
    return os.str();
  };
  if (grid.depth_m.size() > 1 && grid.depth_m.front() > fc.surface_layer_m)
    for (std::size_t i = 0; i < fc.dive_profiles.size(); ++i)
      if (fc.dive_profiles[i].top_m < grid.depth_m.front())
        throw ConfigError(error_file, "field.dive_profiles[" + std::to_string(i) + "]",
                          "starts at " + format_number(fc.dive_profiles[i].top_m) +
                              " m, above the forecast's first depth level " +
                              depth_text(grid.depth_m.front()) +
                              " m, which is deeper than field.surface_layer_m (" +
                              format_number(fc.surface_layer_m) +
                              " m) and so does not stand for the surface: start the band at " +
                              depth_text(grid.depth_m.front()) +
                              " m, or raise field.surface_layer_m to at least that" + forecast_note);

  GriddedFieldOptions go;
  go.epoch_unix_s = g.depart_unix_s;
  go.hold_last_slice = fc.hold_last_slice;
  go.surface_layer_m = fc.surface_layer_m;
  go.table_spacing_m = fc.table_spacing_m;
  go.altimeter_margin_m = fc.altimeter_margin_m;
  go.min_water_m = fc.min_water_m;
  std::vector<std::shared_ptr<const CurrentField>> profiles;
  std::shared_ptr<const GriddedField> first;
  for (std::size_t i = 0; i < fc.dive_profiles.size(); ++i) {
    try {
      auto f = std::make_shared<const GriddedField>(grid, fc.dive_profiles[i], *g.mapping, m.domain, go);
      if (!first) first = f;
      profiles.push_back(std::move(f));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(error_file, "field.dive_profiles[" + std::to_string(i) + "]",
                        std::string(e.what()) + forecast_note);
    }
  }
  ForecastSnapshot out;
  out.field = first;
  out.derived_uncertainty = derived;
  if (profiles.size() > 1) out.dive_profiles = profiles;

  // Water is water in any dive profile (a shallow band may fit where a deep one does not).
  auto land_everywhere = [&](double x, double y) {
    return std::all_of(profiles.begin(), profiles.end(), [&](const auto& f) {
      return static_cast<const GriddedField&>(*f).is_land(x, y);
    });
  };
  // The points a plan must reach (and, for the mission's own plan, leave) must be in the
  // forecast's water.
  std::vector<std::pair<const char*, Vec2>> points;
  if (!use.snapshot) points.emplace_back("mission.start", m.start);
  points.emplace_back("mission.goal", m.goal);
  if (use.snapshot && m.energy.enabled) points.emplace_back("energy.fallback", m.energy.fallback);
  const double check_t = use.snapshot ? use.coverage_time_s : 0.0;
  for (const auto& [key, xy] : points) {
    bool covered = false, water = false;
    for (const auto& f : profiles) {
      Vec2 c;
      const FieldStatus st = f->velocity(xy.x(), xy.y(), check_t, c);
      covered = covered || st != FieldStatus::outside_space;
      water = water || st == FieldStatus::ok;
    }
    if (!covered)
      throw ConfigError(error_file, key, "lies outside the forecast's coverage" + in_files_note);
    if (!water || land_everywhere(xy.x(), xy.y()))
      throw ConfigError(error_file, key,
                        "lies on land (or missing data) in every dive profile of the forecast" +
                            (use.snapshot ? std::string() : " " + files));
  }

  auto graph = std::make_shared<GridGraph>(m.domain, m.spacing, m.connectivity);
  graph->mark_land([&](const Vec2& centre) {
    if (land_everywhere(centre.x(), centre.y())) return true;
    if (g.forbidden_lonlat.empty()) return false;
    double lon, lat;
    g.mapping->to_geographic(centre.x(), centre.y(), lon, lat);
    return std::any_of(g.forbidden_lonlat.begin(), g.forbidden_lonlat.end(),
                       [&](const Rect& r) {
                         return r.contains({lon_near(lon, 0.5 * (r.x_min + r.x_max)), lat});
                       });
  });
  out.graph = std::move(graph);
  out.id.label = files;
  out.id.files = grid.sources;
  out.id.run_unix_s = grid.run_time_s;
  out.id.provider = grid.provider;
  out.id.provider_attributes = grid.provider_attributes;
  out.id.warnings = grid.warnings;
  out.id.coverage_begin_unix_s = grid.time_s.front();
  out.id.coverage_end_unix_s = grid.time_s.back();
  return out;
}


}  // namespace meander
