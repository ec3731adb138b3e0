// Uncertainty from data (see uncertainty_calibration.hpp, docs/uncertainty.md).
#include "config/uncertainty_calibration.hpp"

#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/number_text.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace meander {

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

/// numpy's _lerp: a + (b - a) t, and b - (b - a)(1 - t) from t = 0.5 on (so that the ends are
/// exact); the same rounding as np.quantile(method="linear").
double lerp(double a, double b, double t) {
  const double d = b - a;
  return t >= 0.5 ? b - d * (1.0 - t) : a + d * t;
}

/// Type 7 on sorted values.
double sorted_quantile(const double* x, std::size_t n, double q) {
  const double h = static_cast<double>(n - 1) * q;
  const double lo = std::floor(h);
  const std::size_t i = static_cast<std::size_t>(lo);
  if (i + 1 >= n) return x[n - 1];
  return lerp(x[i], x[i + 1], h - lo);
}

std::string files_text(const std::vector<std::string>& files) {
  std::string out;
  for (std::size_t i = 0; i < files.size(); ++i) out += (i > 0 ? ", " : "") + files[i];
  return out;
}

/// "0.183" m/s figures of the summaries: three decimals.
std::string mps(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * f);
  return buf;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

std::string axis_difference(const char* what, const std::vector<double>& a, const std::vector<double>& b,
                            const char* unit) {
  if (a.size() != b.size())
    return std::string(what) + " differ: " + std::to_string(a.size()) + " values against " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!close(a[i], b[i]))
      return std::string(what) + " differ at index " + std::to_string(i) + ": " +
             config_text::format_number(a[i]) + unit + " against " + config_text::format_number(b[i]) + unit;
  return {};
}

/// The check shared by the two half-widths.
void check_members(const std::vector<const std::vector<float>*>& members, const std::vector<float>& forecast) {
  if (members.empty()) throw std::invalid_argument("ensemble half-width: no members");
  for (std::size_t k = 0; k < members.size(); ++k)
    if (members[k] == nullptr || members[k]->size() != forecast.size())
      throw std::invalid_argument("ensemble half-width: member " + std::to_string(k) + " has " +
                                  std::to_string(members[k] ? members[k]->size() : 0) +
                                  " values, the forecast " + std::to_string(forecast.size()));
}

/// Sea (point, time) samples of a half-width and their median and largest value.
struct HalfWidthSummary {
  std::size_t samples = 0;
  double median = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};
HalfWidthSummary summarise(const std::vector<float>& w) {
  std::vector<double> sea;
  sea.reserve(w.size());
  for (float x : w)
    if (std::isfinite(x)) sea.push_back(x);
  HalfWidthSummary s;
  s.samples = sea.size();
  if (sea.empty()) return s;
  s.max = *std::max_element(sea.begin(), sea.end());
  s.median = empirical_quantile(std::move(sea), 0.5);
  return s;
}

}  // namespace

const char* to_string(EnsembleConfig::Statistic s) noexcept {
  return s == EnsembleConfig::Statistic::envelope ? "envelope" : "quantile";
}

// --- the numerical core -------------------------------------------------------------------------

double empirical_quantile(std::vector<double> values, double q) {
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must lie in [0, 1]");
  if (values.empty()) throw std::invalid_argument("quantile: no values");
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); }))
    throw std::invalid_argument("quantile: a value is NaN");
  std::sort(values.begin(), values.end());
  return sorted_quantile(values.data(), values.size(), q);
}

double error_quantile(const std::vector<double>& errors, double q) {
  std::vector<double> a(errors.size());
  std::transform(errors.begin(), errors.end(), a.begin(), [](double e) { return std::abs(e); });
  return empirical_quantile(std::move(a), q);
}

double coverage_fraction(const std::vector<double>& errors, double bound) {
  if (errors.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto in = std::count_if(errors.begin(), errors.end(), [&](double e) { return std::abs(e) <= bound; });
  return static_cast<double>(in) / static_cast<double>(errors.size());
}

double joint_coverage_fraction(const std::vector<double>& e_u, const std::vector<double>& e_v, double bound_u,
                               double bound_v) {
  if (e_u.size() != e_v.size()) throw std::invalid_argument("joint coverage: u and v differ in length");
  if (e_u.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::size_t in = 0;
  for (std::size_t i = 0; i < e_u.size(); ++i) in += std::abs(e_u[i]) <= bound_u && std::abs(e_v[i]) <= bound_v;
  return static_cast<double>(in) / static_cast<double>(e_u.size());
}

std::vector<float> envelope_half_width(const std::vector<const std::vector<float>*>& members,
                                       const std::vector<float>& forecast) {
  check_members(members, forecast);
  std::vector<float> out(forecast.size());
  for (std::size_t i = 0; i < forecast.size(); ++i) {
    const double f = forecast[i];
    double w = std::isnan(f) ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    for (const auto* m : members) {
      const double d = std::abs(static_cast<double>((*m)[i]) - f);
      w = std::isnan(d) ? d : std::max(w, d);  // NaN stays NaN
      if (std::isnan(w)) break;
    }
    out[i] = static_cast<float>(w);
  }
  return out;
}

std::vector<float> envelope_half_width(const std::vector<std::vector<float>>& members,
                                       const std::vector<float>& forecast) {
  std::vector<const std::vector<float>*> p;
  for (const auto& m : members) p.push_back(&m);
  return envelope_half_width(p, forecast);
}

std::vector<float> quantile_half_width(const std::vector<const std::vector<float>*>& members,
                                       const std::vector<float>& forecast, double q) {
  check_members(members, forecast);
  if (!(q > 0.0 && q <= 1.0)) throw std::invalid_argument("ensemble half-width: the quantile must lie in (0, 1]");
  std::vector<float> out(forecast.size());
  std::vector<double> d(members.size());
  for (std::size_t i = 0; i < forecast.size(); ++i) {
    const double f = forecast[i];
    bool missing = std::isnan(f);
    for (std::size_t k = 0; k < members.size() && !missing; ++k) {
      d[k] = std::abs(static_cast<double>((*members[k])[i]) - f);
      missing = std::isnan(d[k]);
    }
    if (missing) {
      out[i] = kNaNf;
      continue;
    }
    std::sort(d.begin(), d.end());
    out[i] = static_cast<float>(sorted_quantile(d.data(), d.size(), q));
  }
  return out;
}

std::string grid_difference(const ForecastGrid& a, const ForecastGrid& b, bool with_times) {
  if (auto d = axis_difference("longitudes", a.lon_deg, b.lon_deg, " deg"); !d.empty()) return d;
  if (auto d = axis_difference("latitudes", a.lat_deg, b.lat_deg, " deg"); !d.empty()) return d;
  if (auto d = axis_difference("depths", a.depth_m, b.depth_m, " m"); !d.empty()) return d;
  if (!with_times) return {};
  if (a.time_s.size() != b.time_s.size())
    return "times differ: " + std::to_string(a.time_s.size()) + " against " + std::to_string(b.time_s.size()) +
           (a.time_s.empty() || b.time_s.empty()
                ? std::string()
                : " ([" + iso8601_utc(a.time_s.front()) + ", " + iso8601_utc(a.time_s.back()) + "] against [" +
                      iso8601_utc(b.time_s.front()) + ", " + iso8601_utc(b.time_s.back()) + "])");
  for (std::size_t i = 0; i < a.time_s.size(); ++i)
    if (std::abs(a.time_s[i] - b.time_s[i]) > 1.0)
      return "times differ at index " + std::to_string(i) + ": " + iso8601_utc(a.time_s[i]) + " against " +
             iso8601_utc(b.time_s[i]);
  return {};
}

PairErrors pair_errors(const ForecastGrid& f, const ForecastGrid& a) {
  if (const std::string d = grid_difference(f, a, false); !d.empty()) throw std::invalid_argument(d);
  PairErrors out;
  const std::size_t plane = f.nz() * f.ny() * f.nx();
  std::size_t j = 0;
  for (std::size_t i = 0; i < f.nt(); ++i) {
    while (j < a.nt() && a.time_s[j] < f.time_s[i] - 1.0) ++j;
    if (j >= a.nt()) break;
    if (std::abs(a.time_s[j] - f.time_s[i]) > 1.0) continue;
    ++out.common_times;
    const std::size_t fi = f.index(i, 0, 0, 0), ai = a.index(j, 0, 0, 0);
    for (std::size_t p = 0; p < plane; ++p) {
      const double fu = f.u_mps[fi + p], fv = f.v_mps[fi + p];
      const double au = a.u_mps[ai + p], av = a.v_mps[ai + p];
      if (!(std::isfinite(fu) && std::isfinite(fv) && std::isfinite(au) && std::isfinite(av))) continue;
      out.u.push_back(fu - au);
      out.v.push_back(fv - av);
    }
  }
  return out;
}

BoundsDerivation bounds_from_errors(const std::vector<double>& e_u, const std::vector<double>& e_v,
                                    double coverage) {
  if (!(coverage > 0.0 && coverage < 1.0)) throw std::invalid_argument("calibration: the coverage must lie in (0, 1)");
  BoundsDerivation d;
  d.kind = "calibrated";
  d.statistic = "quantile";
  d.level = coverage;
  d.samples = e_u.size();
  d.u_mps = error_quantile(e_u, coverage);
  d.v_mps = error_quantile(e_v, coverage);
  d.coverage_u = coverage_fraction(e_u, d.u_mps);
  d.coverage_v = coverage_fraction(e_v, d.v_mps);
  d.coverage_both = joint_coverage_fraction(e_u, e_v, d.u_mps, d.v_mps);
  return d;
}

// --- the file layer -----------------------------------------------------------------------------

BoundsDerivation apply_ensemble(const EnsembleConfig& e, const ForecastReadOptions& o,
                                const std::string& forecast_files, const std::string& mission_file,
                                ForecastGrid& grid) {
  if (e.members.empty()) throw std::invalid_argument("apply_ensemble: no ensemble members");
  ForecastReadOptions mo = o;
  mo.u_err_var.clear();  // a member's own error variables mean nothing here
  mo.v_err_var.clear();
  std::vector<ForecastGrid> members;
  members.reserve(e.members.size());
  for (std::size_t k = 0; k < e.members.size(); ++k) {
    const std::string key = "uncertainty.ensemble.members[" + std::to_string(k) + "]";
    const std::string files = files_text(e.members[k]);
    try {
      members.push_back(read_forecast_series(e.members[k], mo));
    } catch (const ForecastError& ex) {
      throw ConfigError(mission_file, key, std::string(ex.what()) + " (an ensemble member)");
    } catch (const std::invalid_argument& ex) {
      throw ConfigError(mission_file, key, files + ": " + ex.what());
    }
    if (const std::string d = grid_difference(grid, members.back(), true); !d.empty())
      throw ConfigError(mission_file, key,
                        files + " is not on the forecast's grid: " + d + " (forecast " + forecast_files +
                            " against member " + files +
                            "; a member must have the planning forecast's longitudes, latitudes, "
                            "depths and times within the mission's box and times)");
  }
  std::vector<const std::vector<float>*> mu, mv;
  for (const auto& m : members) {
    mu.push_back(&m.u_mps);
    mv.push_back(&m.v_mps);
  }
  const bool envelope = e.statistic == EnsembleConfig::Statistic::envelope;
  grid.u_err_mps = envelope ? envelope_half_width(mu, grid.u_mps) : quantile_half_width(mu, grid.u_mps, e.quantile);
  grid.v_err_mps = envelope ? envelope_half_width(mv, grid.v_mps) : quantile_half_width(mv, grid.v_mps, e.quantile);
  // A point missing in a member has no half-width: it is land, like the forecast's own gaps.
  BoundsDerivation d;
  for (std::size_t i = 0; i < grid.u_mps.size(); ++i) {
    const bool sea = std::isfinite(grid.u_mps[i]) && std::isfinite(grid.v_mps[i]);
    if (sea && std::isfinite(grid.u_err_mps[i]) && std::isfinite(grid.v_err_mps[i])) continue;
    if (sea) ++d.land_points;
    grid.u_mps[i] = grid.v_mps[i] = grid.u_err_mps[i] = grid.v_err_mps[i] = kNaNf;
  }
  const HalfWidthSummary su = summarise(grid.u_err_mps), sv = summarise(grid.v_err_mps);
  d.kind = "ensemble";
  d.statistic = to_string(e.statistic);
  d.level = envelope ? 1.0 : e.quantile;
  d.sources = members.size();
  d.samples = su.samples;
  d.u_mps = su.median;
  d.v_mps = sv.median;
  d.u_max_mps = su.max;
  d.v_max_mps = sv.max;
  d.text = "uncertainty from an ensemble of " + std::to_string(d.sources) + " members (" +
           (envelope ? std::string("envelope") : "quantile " + config_text::format_number(e.quantile)) +
           " of |member - forecast| per point): median half-width u " + mps(d.u_mps) + " m/s, v " +
           mps(d.v_mps) + " m/s (largest " + mps(d.u_max_mps) + ", " + mps(d.v_max_mps) + ") over " +
           std::to_string(d.samples) + " samples";
  if (d.land_points > 0)
    d.text += "; " + std::to_string(d.land_points) + " samples missing in a member made land";
  return d;
}

BoundsDerivation apply_data_uncertainty(const MissionConfig& m, const ForecastReadOptions& o,
                                        const std::vector<std::string>& forecast_files, ForecastGrid& grid) {
  if (m.data_uncertainty.source != DataUncertaintyConfig::Source::ensemble) return {};
  return apply_ensemble(m.data_uncertainty.ensemble, o, files_text(forecast_files), m.source, grid);
}

ForecastReadOptions mission_box_options(const MissionConfig& m) {
  if (!m.geo.enabled || !m.geo.mapping)
    throw std::invalid_argument("mission_box_options: " + m.source + " is not a forecast mission");
  const ForecastFieldConfig& fc = m.field.forecast;
  const GeoMissionConfig& g = m.geo;
  ForecastReadOptions o;
  o.u_var = fc.u_var;
  o.v_var = fc.v_var;
  // The lon/lat box and the planning rectangle's corners (read_forecast_snapshot reads with
  // these options too). Down to the deepest bottom plus the altimeter margin (and the reader's
  // one level below): a column valid that deep is deep enough for every profile, whatever lies
  // below; a shallower read could not tell a floor within the margin of a bottom from deep water.
  const auto lon_near = [](double lon, double ref) { return lon + 360.0 * std::round((ref - lon) / 360.0); };
  double lon_lo = g.lon_min_deg, lon_hi = g.lon_max_deg, lat_lo = g.lat_min_deg, lat_hi = g.lat_max_deg;
  for (double x : {m.domain.x_min, m.domain.x_max})
    for (double y : {m.domain.y_min, m.domain.y_max}) {
      double lon, lat;
      g.mapping->to_geographic(x, y, lon, lat);
      lon = lon_near(lon, 0.5 * (g.lon_min_deg + g.lon_max_deg));
      lon_lo = std::min(lon_lo, lon);
      lon_hi = std::max(lon_hi, lon);
      lat_lo = std::min(lat_lo, lat);
      lat_hi = std::max(lat_hi, lat);
    }
  o.lon_min_deg = lon_lo;
  o.lon_max_deg = lon_hi;
  o.lat_min_deg = lat_lo;
  o.lat_max_deg = lat_hi;
  double depth_max = 0.0;
  for (const auto& b : fc.dive_profiles) depth_max = std::max(depth_max, b.bottom_m);
  o.depth_max_m = depth_max + fc.altimeter_margin_m;
  return o;
}

PairErrors read_pair_errors(const std::vector<ForecastPairConfig>& pairs, const ForecastReadOptions& o,
                            const std::string& mission_file) {
  PairErrors all;
  for (const auto& p : pairs) {
    const auto read = [&](const std::vector<std::string>& files, const char* which) {
      try {
        return read_forecast_series(files, o);
      } catch (const ForecastError& ex) {
        throw ConfigError(mission_file, p.key + "." + which, ex.what());
      } catch (const std::invalid_argument& ex) {
        throw ConfigError(mission_file, p.key + "." + which, files_text(files) + ": " + ex.what());
      }
    };
    const ForecastGrid f = read(p.forecast, "forecast");
    const ForecastGrid a = read(p.analysis, "analysis");
    const std::string ff = files_text(p.forecast), af = files_text(p.analysis);
    PairErrors e;
    try {
      e = pair_errors(f, a);
    } catch (const std::invalid_argument& ex) {
      throw ConfigError(mission_file, p.key,
                        "the forecast " + ff + " and the analysis " + af + " are not on the same grid: " + ex.what());
    }
    if (e.common_times == 0)
      throw ConfigError(mission_file, p.key,
                        "the forecast " + ff + " and the analysis " + af + " share no time (forecast [" +
                            iso8601_utc(f.time_s.front()) + ", " + iso8601_utc(f.time_s.back()) + "], analysis [" +
                            iso8601_utc(a.time_s.front()) + ", " + iso8601_utc(a.time_s.back()) +
                            "]; an analysis is the truth at the forecast's own times)");
    if (e.u.empty())
      throw ConfigError(mission_file, p.key,
                        "the forecast " + ff + " and the analysis " + af +
                            " share no sea point with data at their common times in the mission's box");
    all.u.insert(all.u.end(), e.u.begin(), e.u.end());
    all.v.insert(all.v.end(), e.v.begin(), e.v.end());
    all.common_times += e.common_times;
  }
  return all;
}

BoundsDerivation calibrate_from_pairs(const CalibrationConfig& c, const ForecastReadOptions& o,
                                      const std::string& mission_file) {
  if (c.pairs.empty())
    throw ConfigError(mission_file, "uncertainty.calibration.pairs", "needs at least one forecast/analysis pair");
  if (!(c.coverage > 0.0 && c.coverage < 1.0))
    throw ConfigError(mission_file, "uncertainty.calibration.coverage",
                      "must lie in (0, 1)" + config_text::got(c.coverage));
  const PairErrors e = read_pair_errors(c.pairs, o, mission_file);
  BoundsDerivation d = bounds_from_errors(e.u, e.v, c.coverage);
  d.sources = c.pairs.size();
  d.text = "uncertainty calibrated from " + std::to_string(d.sources) + (d.sources == 1 ? " pair (" : " pairs (") +
           std::to_string(d.samples) + " samples): current_u " + mps(d.u_mps) + " m/s, current_v " +
           mps(d.v_mps) + " m/s at " + percent(c.coverage) + " (in-sample coverage u " + percent(d.coverage_u) +
           ", v " + percent(d.coverage_v) + ", both " + percent(d.coverage_both) + ")";
  if (!c.holdout.empty()) {
    const PairErrors h = read_pair_errors(c.holdout, o, mission_file);
    d.holdout_pairs = c.holdout.size();
    d.holdout_samples = h.u.size();
    d.holdout_coverage_u = coverage_fraction(h.u, d.u_mps);
    d.holdout_coverage_v = coverage_fraction(h.v, d.v_mps);
    d.holdout_coverage_both = joint_coverage_fraction(h.u, h.v, d.u_mps, d.v_mps);
    d.text += "; held out " + std::to_string(d.holdout_pairs) + (d.holdout_pairs == 1 ? " pair (" : " pairs (") +
              std::to_string(d.holdout_samples) + " samples): coverage u " + percent(d.holdout_coverage_u) +
              ", v " + percent(d.holdout_coverage_v) + ", both " + percent(d.holdout_coverage_both);
  }
  return d;
}

void finish_data_uncertainty(MissionConfig& m) {
  if (m.data_uncertainty.source != DataUncertaintyConfig::Source::calibrated) return;
  const BoundsDerivation d = calibrate_from_pairs(m.data_uncertainty.calibration, mission_box_options(m), m.source);
  m.errors.current_mode = ErrorMode::absolute;
  m.errors.current_u = d.u_mps;
  m.errors.current_v = d.v_mps;
  m.data_uncertainty.derived = d;
}

}  // namespace meander
