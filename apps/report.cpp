#include "apps/report.hpp"

#include "apps/coverage_note.hpp"
#include "apps/operator_outputs.hpp"
#include "apps/plot_layers.hpp"
#include "apps/svg_canvas.hpp"
#include "domain/gridded_field.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace meander {

namespace {

using plot::lon_lat;
using plot::utc_text;

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// route.json

// JSON has no inf or nan: an unreachable arrival is null, never a string or a huge number.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// route.json's problem.uncertainty.derived: where data-derived bounds came from (issue 13,
/// docs/uncertainty.md).
Json derivation_json(const BoundsDerivation& d) {
  Json j;
  j["kind"] = d.kind;
  j["statistic"] = d.statistic;
  j["level"] = number(d.level);
  j[d.kind == "ensemble" ? "members" : "pairs"] = d.sources;
  j["samples"] = d.samples;
  if (d.kind == "ensemble") {
    j["median_half_width_u_mps"] = number(d.u_mps);
    j["median_half_width_v_mps"] = number(d.v_mps);
    j["max_half_width_u_mps"] = number(d.u_max_mps);
    j["max_half_width_v_mps"] = number(d.v_max_mps);
    j["land_points"] = d.land_points;
  } else {
    j["current_u_mps"] = number(d.u_mps);
    j["current_v_mps"] = number(d.v_mps);
    j["coverage_target"] = number(d.level);
    j["coverage_u"] = number(d.coverage_u);
    j["coverage_v"] = number(d.coverage_v);
    j["coverage_both"] = number(d.coverage_both);
    j["holdout_pairs"] = d.holdout_pairs;
    j["holdout_samples"] = d.holdout_samples;
    j["holdout_coverage_u"] = number(d.holdout_coverage_u);
    j["holdout_coverage_v"] = number(d.holdout_coverage_v);
    j["holdout_coverage_both"] = number(d.holdout_coverage_both);
  }
  j["text"] = d.text;
  return j;
}

// ---------------------------------------------------------------------------------------------
// Geographic missions

/// The frame to write geographically: a GeoFrame without a mapping cannot place anything on the
/// Earth, so it is treated as absent (planar output) rather than half-filled.
const GeoFrame* usable(const GeoFrame* geo) noexcept { return geo && geo->mapping ? geo : nullptr; }

Json utc_json(const GeoFrame& geo, double t_s) {
  const std::string s = utc_text(geo, t_s);
  return s.empty() ? Json(nullptr) : Json(s);
}

Json point_json(const Vec2& p, const GeoFrame* geo = nullptr) {
  Json j;
  j["x"] = number(p.x());
  j["y"] = number(p.y());
  if (geo) {
    double lon_deg = 0.0, lat_deg = 0.0;
    lon_lat(*geo, p, lon_deg, lat_deg);
    j["lon"] = number(lon_deg);
    j["lat"] = number(lat_deg);
  }
  return j;
}

Json interval_json(double lo, double hi) {
  Json j;
  j["min"] = number(lo);
  j["max"] = number(hi);
  return j;
}

/// route.json's forecast object (the daemon's `daemon.forecast`, `meander plan`'s `forecast`).
Json forecast_json(const ForecastId& f) {
  auto utc = [](double t) { return std::isfinite(t) ? Json(iso8601_utc(t)) : Json(nullptr); };
  Json fc;
  fc["version"] = f.version;
  fc["label"] = f.label;
  fc["files"] = f.files;
  fc["run_utc"] = utc(f.run_unix_s);
  fc["coverage_utc"] = std::isfinite(f.coverage_begin_unix_s)
                           ? Json::array({iso8601_utc(f.coverage_begin_unix_s), iso8601_utc(f.coverage_end_unix_s)})
                           : Json(nullptr);
  fc["provider"] = f.provider.empty() ? Json(nullptr) : Json(f.provider);
  Json attributes = Json::object();
  for (const auto& [name, value] : f.provider_attributes) attributes[name] = value;
  fc["provider_attributes"] = std::move(attributes);
  fc["warnings"] = f.warnings;
  return fc;
}

Json band_json(const DepthBand& b) {
  Json j;
  j["top_m"] = number(b.top_m);
  j["bottom_m"] = number(b.bottom_m);
  j["label"] = depth_band_text(b);
  return j;
}

Json problem_json(const PlanningProblem& problem, const GeoFrame* geo) {
  Json p;
  p["frame"] = geo ? "geographic" : "planar";
  if (geo) {
    Json origin;
    origin["lon"] = number(geo->origin_lon_deg);
    origin["lat"] = number(geo->origin_lat_deg);
    p["origin"] = std::move(origin);
    Json box;
    box["lon_min"] = number(geo->lon_min_deg);
    box["lon_max"] = number(geo->lon_max_deg);
    box["lat_min"] = number(geo->lat_min_deg);
    box["lat_max"] = number(geo->lat_max_deg);
    p["box"] = std::move(box);
  }
  p["start"] = point_json(problem.start, geo);
  p["goal"] = point_json(problem.goal, geo);
  p["depart_time"] = number(problem.depart_time);
  p["vehicle_speed"] = number(problem.vehicle_speed);
  p["field"] = problem.field ? Json(problem.field->describe()) : Json(nullptr);
  if (problem.graph) {
    const GridGraph& g = *problem.graph;
    Json grid;
    grid["nx"] = g.nx();
    grid["ny"] = g.ny();
    grid["spacing"] = number(g.spacing());
    grid["connectivity"] = g.connectivity();
    Json domain;
    domain["x_min"] = number(g.domain().x_min);
    domain["x_max"] = number(g.domain().x_max);
    domain["y_min"] = number(g.domain().y_min);
    domain["y_max"] = number(g.domain().y_max);
    grid["domain"] = std::move(domain);
    grid["has_land"] = g.has_land();
    p["grid"] = std::move(grid);
  } else {
    p["grid"] = nullptr;
  }
  const UncertaintyModel& u = problem.uncertainty;
  const ErrorBounds& b = u.bounds();
  Json unc;
  unc["description"] = u.describe();
  unc["current_u"] = number(b.current_u);
  unc["current_v"] = number(b.current_v);
  unc["current_mode"] = to_string(b.current_mode);
  unc["speed"] = number(b.speed);
  unc["speed_mode"] = to_string(b.speed_mode);
  unc["parameter_sets"] = u.sets().size();
  if (!u.derivation().kind.empty()) unc["derived"] = derivation_json(u.derivation());
  p["uncertainty"] = std::move(unc);
  p["dphi_max_deg"] = number(problem.search.dphi_max_rad * 180.0 / kPi);
  // The depth bands the search could fly, by profile index (the waypoints' dive_profile).
  Json bands = Json::array();
  for (std::size_t k = 0; k < problem.dive_profiles.size(); ++k)
    if (const auto band = problem.dive_profiles[k] ? problem.dive_profiles[k]->depth_band() : std::nullopt) {
      Json e = band_json(*band);
      e["dive_profile"] = k;
      bands.push_back(std::move(e));
    }
  if (bands.empty() && problem.field)
    if (const auto band = problem.field->depth_band()) bands.push_back(band_json(*band));
  if (!bands.empty()) p["dive_bands"] = std::move(bands);
  return p;
}

/// An arrival written as route.json's arrival_time: {min, max} and, geographic, min_utc/max_utc.
Json arrival_json(const Interval& a, const GeoFrame* geo) {
  Json j = interval_json(a.lo, a.hi);
  if (geo) {
    j["min_utc"] = utc_json(*geo, a.lo);
    j["max_utc"] = utc_json(*geo, a.hi);
  }
  return j;
}

Json refinement_json(const RefinementReport& f, double depart, const GeoFrame* geo) {
  Json j;
  j["status"] = f.status;
  j["improved"] = f.improved;
  j["graph_arrival"] = arrival_json(f.graph_arrival, geo);
  j["refined_arrival"] = arrival_json(f.refined_arrival, geo);
  j["gain_percent"] = number(refinement_gain_percent(f, depart));
  j["graph_waypoints"] = f.graph_waypoints;
  j["refined_waypoints"] = f.refined_waypoints;
  j["legs_costed"] = f.work.rcfc;
  j["current_model_calls"] = f.work.cmc;
  j["budget"] = f.budget_cmc;
  j["sweeps"] = f.sweeps;
  j["levels"] = f.levels;
  j["wall_s"] = f.wall_s >= 0.0 ? number(f.wall_s) : Json(nullptr);
  return j;
}

}  // namespace

double refinement_gain_percent(const RefinementReport& f, double depart) {
  const double graph_travel = f.graph_arrival.hi - depart;
  const double gain = f.graph_arrival.hi - f.refined_arrival.hi;
  if (!(std::isfinite(graph_travel) && std::isfinite(gain)) || graph_travel <= 0.0)
    return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * gain / graph_travel;
}

std::string refinement_text(const SearchResult& r, const GeoFrame* geo_in) {
  if (!r.refinement) return "";
  const GeoFrame* geo = usable(geo_in);
  const RefinementReport& f = *r.refinement;
  char buf[256];
  auto when = [&](double t) {
    if (!std::isfinite(t)) return std::string("-");
    if (geo) {
      std::snprintf(buf, sizeof buf, "%.2f h", (t - r.depart_time) / 3600.0);
      return std::string(buf);
    }
    std::snprintf(buf, sizeof buf, "%.2f", t);
    return std::string(buf);
  };
  std::string wall;
  if (f.wall_s >= 0.0) {
    std::snprintf(buf, sizeof buf, "; %.3f s", f.wall_s);
    wall = buf;
  }
  std::string out;
  if (f.improved) {
    out = "arrival ";
    if (geo) out += utc_text(*geo, f.refined_arrival.hi) + ", ";
    out += when(f.refined_arrival.hi);
    const bool robust = f.refined_arrival.lo != f.refined_arrival.hi;
    std::snprintf(buf, sizeof buf, " (%sgraph route %s, %.1f %% earlier; %zu waypoints", robust ? "worst case; " : "",
                  when(f.graph_arrival.hi).c_str(), refinement_gain_percent(f, r.depart_time),
                  f.refined_waypoints);
    out += buf;
  } else {
    std::snprintf(buf, sizeof buf, "kept the graph route (%s, nothing earlier found; %zu waypoints",
                  f.status, f.graph_waypoints);
    out = buf;
  }
  return out + wall + ")";
}

// ---------------------------------------------------------------------------------------------

std::string route_json(const PlanningProblem& problem, const SearchResult& result,
                       double wall_time_s, const GeoFrame* geo_in,
                       const PublicationStamp* publication, const ForecastId* forecast) {
  const GeoFrame* geo = usable(geo_in);
  // The profile index means something only when there was a choice of depth bands.
  const bool several_profiles = problem.dive_profiles.size() > 1;
  Json j;
  j["status"] = to_string(result.status);
  j["algorithm"] = name(result.algorithm);
  j["departure_time"] = number(result.depart_time);
  if (geo) j["departure_utc"] = utc_json(*geo, result.depart_time);
  j["arrival_time"] = interval_json(result.arrival.lo, result.arrival.hi);
  if (geo) {
    j["arrival_time"]["min_utc"] = utc_json(*geo, result.arrival.lo);
    j["arrival_time"]["max_utc"] = utc_json(*geo, result.arrival.hi);
  }
  // inf - finite stays inf and becomes null; inf - inf would be nan, also null
  j["travel_time"] =
      interval_json(result.arrival.lo - result.depart_time, result.arrival.hi - result.depart_time);
  if (!result.message.empty()) j["message"] = result.message;
  if (!result.no_route_kind.empty()) j["no_route_reason"] = result.no_route_kind;
  Json waypoints = Json::array();
  for (const Waypoint& w : result.path) {
    Json wp;
    wp["x"] = number(w.position.x());
    wp["y"] = number(w.position.y());
    if (geo) {
      double lon_deg = 0.0, lat_deg = 0.0;
      lon_lat(*geo, w.position, lon_deg, lat_deg);
      wp["lon"] = number(lon_deg);
      wp["lat"] = number(lat_deg);
    }
    wp["t_min"] = number(w.arrival.lo);
    wp["t_max"] = number(w.arrival.hi);
    if (geo) {
      wp["t_min_utc"] = utc_json(*geo, w.arrival.lo);
      wp["t_max_utc"] = utc_json(*geo, w.arrival.hi);
    }
    if (several_profiles && w.profile >= 0) wp["dive_profile"] = w.profile;
    if (const auto b = leg_band(problem, w)) wp["dive_band"] = band_json(*b);
    if (w.hold > 0.0) wp["hold_time"] = number(w.hold);  // held here before the next leg
    waypoints.push_back(std::move(wp));
  }
  j["waypoints"] = std::move(waypoints);
  Json counters;
  counters["rcfc"] = result.counters.rcfc;
  counters["cfc"] = result.counters.cfc;
  counters["cmc"] = result.counters.cmc;
  counters["expanded"] = result.counters.expanded;
  j["counters"] = std::move(counters);
  j["wall_time_s"] = number(wall_time_s);
  if (result.refinement) j["refinement"] = refinement_json(*result.refinement, result.depart_time, geo);
  j["problem"] = problem_json(problem, geo);
  // Forecast missions: how far the plan leans on a slice held outside the forecast's times.
  if (const auto c = plan_coverage(problem, result, geo)) {
    Json cov;
    cov["forecast_first_utc"] = iso8601_utc(c->forecast_first_unix_s);
    cov["forecast_last_utc"] = iso8601_utc(c->forecast_last_unix_s);
    cov["route_first_utc"] = iso8601_utc(c->route_first_unix_s);
    cov["route_last_utc"] = iso8601_utc(c->route_last_unix_s);
    cov["held_before_s"] = number(c->held_before_s);
    cov["held_after_s"] = number(c->held_after_s);
    cov["leans_on_held_slice"] = c->leans_on_held_slice();
    cov["warning"] = c->leans_on_held_slice() ? Json(c->warning()) : Json(nullptr);
    j["coverage"] = std::move(cov);
  }
  if (forecast && !publication) j["forecast"] = forecast_json(*forecast);
  if (publication) {
    Json d;
    d["plan_number"] = publication->plan_number;
    d["published_utc"] = iso8601_utc(publication->published_unix_s);
    const ForecastId& f = publication->forecast;
    d["forecast_version"] = f.version;
    d["forecast_label"] = f.label;
    d["forecast"] = forecast_json(f);
    d["to_fallback"] = publication->to_fallback;
    d["pid"] = publication->pid;
    j["daemon"] = std::move(d);
  }
  // replace: a field description with invalid UTF-8 must not make the report throw
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::optional<DepthBand> leg_band(const PlanningProblem& problem, const Waypoint& w) {
  if (w.profile < 0) return std::nullopt;  // the start: no leg into it
  const auto k = static_cast<std::size_t>(w.profile);
  const CurrentField* f = problem.dive_profiles.empty() ? problem.field.get()
                          : k < problem.dive_profiles.size() ? problem.dive_profiles[k].get()
                                                             : nullptr;
  return f ? f->depth_band() : std::nullopt;
}

std::string route_csv(const SearchResult& result) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  // 10 significant digits: sub-millimetre over 1000 km and readable; not a bit-exact round trip
  out.precision(10);
  out << "index,x,y,t_min,t_max\n";
  std::size_t index = 0;
  for (const Waypoint& w : result.path) {
    out << index++ << ',' << w.position.x() << ',' << w.position.y() << ',' << w.arrival.lo << ','
        << w.arrival.hi << '\n';
  }
  return out.str();
}

std::string route_csv(const PlanningProblem& problem, const SearchResult& result, const GeoFrame* geo_in) {
  const GeoFrame* geo = usable(geo_in);
  if (!geo) return route_csv(result);
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "index,lon,lat,utc_min,utc_max,hours_min,hours_max,dive_band,hold_h,x_m,y_m\n";
  auto fixed = [&](double v, int digits) {
    if (!std::isfinite(v)) return std::string();
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return std::string(buf);
  };
  std::size_t index = 0;
  for (const Waypoint& w : result.path) {
    double lon = 0.0, lat = 0.0;
    lon_lat(*geo, w.position, lon, lat);
    const auto band = leg_band(problem, w);
    // Hours after the departure; lon/lat to 1e-6 degree (0.1 m); x, y to the millimetre.
    out << index++ << ',' << fixed(lon, 6) << ',' << fixed(lat, 6) << ',' << utc_text(*geo, w.arrival.lo) << ','
        << utc_text(*geo, w.arrival.hi) << ',' << fixed((w.arrival.lo - result.depart_time) / 3600.0, 3) << ','
        << fixed((w.arrival.hi - result.depart_time) / 3600.0, 3) << ','
        << (band ? depth_band_text(*band) : std::string()) << ',' << (w.hold > 0.0 ? fixed(w.hold / 3600.0, 3) : "")
        << ',' << fixed(w.position.x(), 3) << ',' << fixed(w.position.y(), 3) << '\n';
  }
  return out.str();
}

std::string plot_svg(const PlanningProblem& problem, const SearchResult& result,
                     const GeoFrame* geo_in, const std::vector<Vec2>* goto_m) {
  using svg::human;
  const GeoFrame* geo = usable(geo_in);
  plot::MapPanel map;
  map.view = plot::plan_view(problem, result, geo);
  const double aspect = map.view.aspect();

  // Layout (pixels). The map keeps the domain's aspect ratio.
  constexpr double kMarginLeft = 72.0;
  constexpr double kMaxMapW = 760.0;
  constexpr double kMaxMapH = 600.0;
  const double kSideW = geo ? 185.0 : 170.0;  // colour bar and legend
  double map_w = std::min(kMaxMapW, kMaxMapH / aspect);
  double map_h = map_w * aspect;
  if (map_h < 60.0) map_h = 60.0;  // a very long thin domain: keep a visible strip
  const double width = std::max(kMarginLeft + map_w + kSideW, 640.0);

  // Geographic missions: times are seconds after the frame's epoch, shown as UTC and hours.
  auto utc = [geo](double t_s) {
    const std::string s = plot::utc_text(*geo, t_s);
    return s.empty() ? std::string("?") : s;
  };
  // a no-break space keeps a value and its unit on one line when the summary wraps
  const std::string nbsp = "\u00a0";
  auto hours = [&nbsp](double dt_s) { return human(dt_s / 3600.0) + nbsp + "h"; };

  // Header: title, one summary line, then wrapped detail lines (field, uncertainty, message).
  const bool has_route = !result.path.empty();
  const double t = problem.depart_time;
  std::string title = std::string(name(result.algorithm)) + " \u2014 " + to_string(result.status);
  if (has_route && result.arrival.finite()) {
    if (geo) {
      title += ", arrival [" + utc(result.arrival.lo) + ", " + utc(result.arrival.hi) + "]";
    } else {
      title += ", arrival [" + human(result.arrival.lo) + ", " + human(result.arrival.hi) + "]";
    }
  } else {
    title += ", no route";
  }
  std::string summary =
      geo ? "current speed and direction at departure " + utc(t)
          : "current speed |c| and direction at departure t = " + human(t);
  if (has_route && result.arrival.finite()) {
    const double lo = result.arrival.lo - result.depart_time;
    const double hi = result.arrival.hi - result.depart_time;
    summary += geo ? "; travel time [" + hours(lo) + ", " + hours(hi) + "]"
                   : "; travel time [" + human(lo) + ", " + human(hi) + "]";
  }
  summary += "; vehicle speed " + human(problem.vehicle_speed);
  if (geo) summary += nbsp + "m/s";
  const std::size_t wrap_chars = static_cast<std::size_t>((width - kMarginLeft - 20.0) / 6.0);
  std::vector<plot::TextLine> details;  // text, colour
  {
    const auto lines =
        svg::wrap(summary, static_cast<std::size_t>(0.9 * static_cast<double>(wrap_chars)));
    summary = lines.empty() ? std::string() : lines.front();
    for (std::size_t k = 1; k < lines.size(); ++k) details.emplace_back(lines[k], "#333333");
  }
  for (const auto& l : svg::wrap(problem.field ? "field: " + problem.field->describe()
                                               : std::string("no current field"),
                                 wrap_chars))
    details.emplace_back(l, "#555555");
  if (traits(result.algorithm).robust && !problem.uncertainty.is_nominal())
    for (const auto& l : svg::wrap("uncertainty: " + problem.uncertainty.describe(), wrap_chars))
      details.emplace_back(l, "#555555");
  if (!result.message.empty())
    for (const auto& l : svg::wrap(result.message, wrap_chars)) details.emplace_back(l, "#a61b1b");
  if (details.size() > 6) details.resize(6);
  map.x0 = kMarginLeft;
  map.y0 = 66.0 + 15.0 * static_cast<double>(details.size()) + 12.0;
  map.w = map_w;
  map.h = map_h;
  // Small multiples: the current at four times over the trip, between the map and the strip.
  std::vector<double> snap_times;
  std::vector<std::string> snap_labels;
  const double trip_end = has_route && result.arrival.finite() ? 0.5 * (result.arrival.lo + result.arrival.hi)
                                                               : result.depart_time;
  if (has_route && problem.field && trip_end > result.depart_time) {
    for (int k = 0; k < 4; ++k) {
      const double ts = result.depart_time + (trip_end - result.depart_time) * k / 3.0;
      snap_times.push_back(ts);
      if (geo) {
        std::string u = plot::utc_text(*geo, ts);
        if (u.size() >= 16) u = u.substr(5, 11) + "Z";
        snap_labels.push_back(u + " (+" + human((ts - result.depart_time) / 3600.0) + nbsp + "h)");
      } else {
        snap_labels.push_back("t = " + human(ts));
      }
    }
  }
  const double snaps_w = width - 90.0 - kMarginLeft;
  const double snaps_h = snap_times.empty() ? 0.0 : snaps_w / 4.0 * (map.h / map.w);  // gaps aside
  const double snaps_top = map.y1() + 78.0;
  const double panel_top = snap_times.empty() ? map.y1() + 78.0 : snaps_top + snaps_h + 60.0;
  const double panel_h = 220.0;
  const double height = panel_top + panel_h + 56.0;

  plot::FieldSamples field = plot::sample_field(problem.field.get(), map.view, t);
  // Land as smooth coastlines; the current's arrows are not drawn on it.
  const std::vector<plot::Ring> land =
      plot::land_rings(map.view, geo ? problem.field.get() : nullptr, problem.graph.get());
  field.arrows.erase(std::remove_if(field.arrows.begin(), field.arrows.end(),
                                    [&land](const plot::FieldSamples::Arrow& a) {
                                      return plot::inside_rings(land, a.u, a.v);
                                    }),
                     field.arrows.end());

  svg::Canvas svg;
  plot::begin_document(svg, width, height, map);
  // Title: "ALGORITHM — status, arrival [t-, t+]". Two UTC instants make it long: shrink the
  // font rather than run past the right edge (bold sans is about 0.6 em a character).
  double title_size = 17.0;
  if (geo) {
    const double chars = static_cast<double>(title.size());
    title_size = std::clamp((width - map.x0 - 10.0) / (0.6 * chars), 12.0, 17.0);
  }
  plot::draw_title(svg, map.x0, title, title_size, summary, details);

  // Map panel: field, land, graticule, zones, route and what rides on it, markers, furniture.
  plot::draw_speed(svg, map, field);
  plot::draw_land(svg, map, land);
  if (geo) {
    plot::draw_graticule(svg, map);
    // The planning grid's outline: where routes can go inside the geographic box.
    if (problem.graph) plot::draw_grid_boundary(svg, map, *problem.graph);
  }
  plot::draw_arrows(svg, map, field);
  const bool keep_out = problem.keep_out && !problem.keep_out->empty();
  if (keep_out) plot::draw_keep_out(svg, map, *problem.keep_out, geo, false);
  plot::LegendItems legend;
  legend.geographic = geo != nullptr;
  legend.planning_grid = geo && problem.graph;
  legend.keep_out = keep_out;
  // Several dive profiles: each leg in its profile's colour, the bands in the legend.
  std::vector<std::string> leg_colours;
  if (has_route && problem.dive_profiles.size() > 1) {
    std::vector<bool> flown(problem.dive_profiles.size(), false);
    for (const Waypoint& w : result.path)
      if (w.profile >= 0 && static_cast<std::size_t>(w.profile) < flown.size()) flown[w.profile] = true;
    for (std::size_t k = 0; k < problem.dive_profiles.size(); ++k) {
      leg_colours.emplace_back(plot::profile_colour(k));
      if (!flown[k]) continue;
      std::string label = "profile " + std::to_string(k);
      if (const auto* g = dynamic_cast<const GriddedField*>(problem.dive_profiles[k].get())) {
        const DepthBand b = g->band();
        label = b.top_m == b.bottom_m ? "dive " + human(b.top_m) + nbsp + "m"
                                      : "dive " + human(b.top_m) + "\u2013" + human(b.bottom_m) + nbsp + "m";
      }
      legend.dive_bands.emplace_back(label, leg_colours.back());
    }
  }
  if (has_route) plot::draw_route(svg, map, result.path, leg_colours.empty() ? nullptr : &leg_colours);
  if (has_route) {
    std::vector<const CurrentField*> fields;
    for (const auto& f : problem.dive_profiles) fields.push_back(f.get());
    if (fields.empty()) fields.push_back(problem.field.get());
    plot::draw_leg_currents(svg, map, result.path, fields, field.cmax);
    legend.leg_currents = result.path.size() >= 2 && fields.front() != nullptr;
  }
  plot::draw_start_goal(svg, map, problem.start, problem.goal);
  if (geo && has_route && goto_m && !goto_m->empty()) {
    plot::draw_goto_markers(svg, map, *goto_m);
    legend.goto_points = true;
  }
  if (keep_out) plot::draw_keep_out_labels(svg, map, *problem.keep_out, geo);  // over the route
  plot::draw_map_axes(svg, map);
  if (geo) plot::draw_scale_and_north(svg, map);
  const double bar_bottom =
      geo ? plot::draw_colour_bar(svg, map, field.cmax, "|c| (m/s) at departure", -12)
          : plot::draw_colour_bar(svg, map, field.cmax, "|c| at t = " + human(t), -2);
  plot::draw_legend(svg, map.x1() + 22, bar_bottom + 30, legend);

  if (!snap_times.empty()) {
    svg.text(kMarginLeft, snaps_top - 24,
             "the current over the trip (white dot: the glider at its nominal time; colours as above)", "start",
             13.0, " font-weight=\"bold\"");
    plot::draw_small_multiples(svg, map, kMarginLeft, snaps_top, snaps_w, problem.field.get(), land,
                               result.path, snap_times, snap_labels, field.cmax);
  }
  // Arrival intervals along the route (Figure 9)
  plot::draw_interval_panel(svg, kMarginLeft, width - 90.0, panel_top, panel_h, result.path,
                            result.depart_time, geo);
  plot::end_document(svg);
  return svg.str();
}

void write_temporary_file(const std::string& tmp, const std::string& path,
                          const std::string& content) {
  auto fail = [&](int err, bool created) {
    if (created) ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(errno, false);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // 0 would loop for ever: report it as an I/O error
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      fail(err, true);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail(err, true);
  }
  if (::close(fd) != 0) fail(errno, true);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  write_temporary_file(tmp, path, content);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  }
  // Make the rename itself durable; a failure here leaves a complete file, so it is not an error.
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace meander
