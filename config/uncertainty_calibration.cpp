// Uncertainty from data (see uncertainty_calibration.hpp, docs/uncertainty.md).
#include "config/uncertainty_calibration.hpp"

#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/number_text.hpp"
#include "domain/error_field.hpp"
#include "domain/evaluation.hpp"
#include "domain/fields.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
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

const char* to_string(QuantileMethod m) noexcept {
  return m == QuantileMethod::linear ? "linear" : "conformal";
}

double conformal_quantile(std::vector<double> values, double q) {
  if (!(q > 0.0 && q < 1.0)) throw std::invalid_argument("conformal quantile: q must lie in (0, 1)");
  if (values.empty()) throw std::invalid_argument("conformal quantile: no values");
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); }))
    throw std::invalid_argument("conformal quantile: a value is NaN");
  const std::size_t n = values.size();
  // k = ceil((n + 1) q), with a relative 1e-12 off so that (n + 1) q landing on an integer
  // through rounding (19 x 0.95 = 18.05 is fine; 39 x 0.95 = 37.05) is not pushed up one.
  const double kq = static_cast<double>(n + 1) * q;
  const auto k = static_cast<std::size_t>(std::ceil(kq - 1e-12 * kq));
  if (k > n)
    throw std::invalid_argument("conformal quantile: " + std::to_string(n) + " values are too few for q = " +
                                config_text::format_number(q) + " (the ceil((n + 1) q)-th smallest needs n >= " +
                                std::to_string(static_cast<long long>(std::ceil(q / (1.0 - q) - 1e-9))) + ")");
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k - 1), values.end());
  return values[k - 1];
}

double error_quantile(const std::vector<double>& errors, double q, QuantileMethod method) {
  if (method == QuantileMethod::linear) return error_quantile(errors, q);
  std::vector<double> a(errors.size());
  std::transform(errors.begin(), errors.end(), a.begin(), [](double e) { return std::abs(e); });
  return conformal_quantile(std::move(a), q);
}

WindowCells window_cells(const ErrorGrid& g, const CalibrationWindow& w) {
  const auto cells = [](double extent, double step) -> std::size_t {
    if (!(extent > 0.0) || !(step > 0.0)) return 1;
    return static_cast<std::size_t>(std::llround(extent / step)) + 1;
  };
  return {cells(w.length_m, g.dx_m), cells(w.length_m, g.dy_m), cells(w.time_s, g.dt_s)};
}

PairErrors window_errors(const ErrorGrid& g, const CalibrationWindow& w) {
  const std::size_t n = g.nt * g.nz * g.ny * g.nx;
  if (g.u.size() != n || g.v.size() != n) throw std::invalid_argument("window errors: u and v must have nt nz ny nx values");
  PairErrors out;
  out.common_times = g.nt;
  if (!w.enabled()) {
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(g.u[i]) && std::isfinite(g.v[i])) {
        out.u.push_back(g.u[i]);
        out.v.push_back(g.v[i]);
      }
    return out;
  }
  const WindowCells c = window_cells(g, w);
  const auto too_long = [](const char* axis, std::size_t want, std::size_t have, const std::string& what) {
    return std::invalid_argument("the window spans " + std::to_string(want) + " points " + axis + ", the grid has " +
                                 std::to_string(have) + " (" + what + ")");
  };
  if (c.time > g.nt) throw too_long("in time", c.time, g.nt, "time_h is longer than the errors' times");
  if (c.east > g.nx) throw too_long("eastward", c.east, g.nx, "length_km is longer than the grid is wide");
  if (c.north > g.ny) throw too_long("northward", c.north, g.ny, "length_km is longer than the grid is tall");
  // Offsets of the k points of a track along (space, time).
  const auto track = [](std::size_t ns, std::size_t nt) {
    const std::size_t k = std::max(ns, nt);
    std::vector<std::pair<std::size_t, std::size_t>> pts(k);
    for (std::size_t j = 0; j < k; ++j) {
      const double f = k == 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(k - 1);
      pts[j] = {static_cast<std::size_t>(std::llround(f * static_cast<double>(ns - 1))),
                static_cast<std::size_t>(std::llround(f * static_cast<double>(nt - 1)))};
    }
    return pts;
  };
  for (int dir = 0; dir < 2; ++dir) {
    const bool east = dir == 0;
    const std::size_t ns = east ? c.east : c.north;
    const auto pts = track(ns, c.time);
    const double inv = 1.0 / static_cast<double>(pts.size());
    for (std::size_t t = 0; t + c.time <= g.nt; ++t)
      for (std::size_t z = 0; z < g.nz; ++z)
        for (std::size_t y = 0; y + (east ? 1 : ns) <= g.ny; ++y)
          for (std::size_t x = 0; x + (east ? ns : 1) <= g.nx; ++x) {
            double su = 0.0, sv = 0.0;
            bool ok = true;
            for (const auto& p : pts) {
              const std::size_t i = g.index(t + p.second, z, east ? y : y + p.first, east ? x + p.first : x);
              const double eu = g.u[i], ev = g.v[i];
              if (!(std::isfinite(eu) && std::isfinite(ev))) {
                ok = false;
                break;
              }
              su += eu;
              sv += ev;
            }
            if (!ok) continue;
            out.u.push_back(su * inv);
            out.v.push_back(sv * inv);
          }
  }
  return out;
}

namespace {

/// The mean step of an axis, and (with `regular`) a check that every step is within 1 % of it.
double mean_step(const std::vector<double>& a, const char* what, bool regular) {
  if (a.size() < 2) return 0.0;
  const double mean = (a.back() - a.front()) / static_cast<double>(a.size() - 1);
  if (regular)
    for (std::size_t i = 1; i < a.size(); ++i)
      if (std::abs((a[i] - a[i - 1]) - mean) > 0.01 * std::abs(mean))
        throw std::invalid_argument(std::string("a window needs evenly spaced ") + what + ": step " +
                                    std::to_string(i - 1) + " is " + config_text::format_number(a[i] - a[i - 1]) +
                                    " against a mean of " + config_text::format_number(mean));
  return std::abs(mean);
}

constexpr double kEarthRadiusM = 6371000.0;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

ErrorGrid pair_error_grid(const ForecastGrid& f, const ForecastGrid& a, bool regular) {
  if (const std::string d = grid_difference(f, a, false); !d.empty()) throw std::invalid_argument(d);
  ErrorGrid g;
  g.nz = f.nz();
  g.ny = f.ny();
  g.nx = f.nx();
  const std::size_t plane = g.nz * g.ny * g.nx;
  std::vector<double> times;
  std::size_t j = 0;
  for (std::size_t i = 0; i < f.nt(); ++i) {
    while (j < a.nt() && a.time_s[j] < f.time_s[i] - 1.0) ++j;
    if (j >= a.nt()) break;
    if (std::abs(a.time_s[j] - f.time_s[i]) > 1.0) continue;
    times.push_back(f.time_s[i]);
    const std::size_t fi = f.index(i, 0, 0, 0), ai = a.index(j, 0, 0, 0);
    for (std::size_t p = 0; p < plane; ++p) {
      const double fu = f.u_mps[fi + p], fv = f.v_mps[fi + p];
      const double au = a.u_mps[ai + p], av = a.v_mps[ai + p];
      const bool ok = std::isfinite(fu) && std::isfinite(fv) && std::isfinite(au) && std::isfinite(av);
      g.u.push_back(ok ? fu - au : std::numeric_limits<double>::quiet_NaN());
      g.v.push_back(ok ? fv - av : std::numeric_limits<double>::quiet_NaN());
    }
  }
  g.nt = times.size();
  const double lat_mid = f.lat_deg.empty() ? 0.0 : 0.5 * (f.lat_deg.front() + f.lat_deg.back());
  g.dx_m = mean_step(f.lon_deg, "longitudes", regular) * kDegToRad * kEarthRadiusM * std::cos(lat_mid * kDegToRad);
  g.dy_m = mean_step(f.lat_deg, "latitudes", regular) * kDegToRad * kEarthRadiusM;
  g.dt_s = mean_step(times, "common times", regular);
  return g;
}

std::uint64_t error_model_seed(std::uint64_t seed, std::size_t k) noexcept {
  return derive_seed(seed, k, 0, 0x63616cULL);
}

ErrorGrid model_error_grid(const ErrorModelConfig& c, std::uint64_t seed, const std::vector<double>& x,
                           const std::vector<double>& y, std::size_t ny, std::size_t nx,
                           const std::vector<double>& times, const std::vector<char>& sea, double dx_m,
                           double dy_m, double dt_s) {
  const std::size_t plane = ny * nx;
  if (x.size() != plane || y.size() != plane || sea.size() != plane * times.size())
    throw std::invalid_argument("model error grid: x, y need ny nx values and sea nt ny nx");
  ErrorFieldSpec spec;
  spec.component_rms = c.rms;
  spec.length_scale = c.length_scale_m;
  spec.time_scale = c.time_scale_s;
  spec.seed = seed;
  spec.divergence_free = c.divergence_free;
  const RandomErrorField e(std::make_shared<UniformField>(Vec2(0.0, 0.0)), spec);
  ErrorGrid g;
  g.nt = times.size();
  g.nz = 1;
  g.ny = ny;
  g.nx = nx;
  g.dx_m = dx_m;
  g.dy_m = dy_m;
  g.dt_s = dt_s;
  g.u.assign(g.nt * plane, std::numeric_limits<double>::quiet_NaN());
  g.v = g.u;
  for (std::size_t t = 0; t < g.nt; ++t)
    for (std::size_t i = 0; i < plane; ++i) {
      if (!sea[t * plane + i]) continue;
      const Vec2 d = e.error_at(x[i], y[i], times[t]);
      g.u[t * plane + i] = d.x();
      g.v[t * plane + i] = d.y();
    }
  return g;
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
                                    double coverage, QuantileMethod method) {
  if (!(coverage > 0.0 && coverage < 1.0)) throw std::invalid_argument("calibration: the coverage must lie in (0, 1)");
  BoundsDerivation d;
  d.kind = "calibrated";
  d.statistic = method == QuantileMethod::linear ? "quantile" : "conformal quantile";
  d.level = coverage;
  d.samples = e_u.size();
  d.u_mps = error_quantile(e_u, coverage, method);
  d.v_mps = error_quantile(e_v, coverage, method);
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
                            const std::string& mission_file, const CalibrationWindow& window) {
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
    if (window.enabled() && e.common_times > 0 && !e.u.empty()) {
      try {
        e = window_errors(pair_error_grid(f, a, true), window);
      } catch (const std::invalid_argument& ex) {
        throw ConfigError(mission_file, "uncertainty.calibration.window",
                          std::string(ex.what()) + " (the pair " + p.key + ": " + ff + " against " + af + ")");
      }
      if (e.u.empty())
        throw ConfigError(mission_file, "uncertainty.calibration.window",
                          "no track of the window lies in water with data in the pair " + p.key + " (" + ff +
                              " against " + af + "): shorten length_km or time_h");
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

namespace {

/// "; averaged along tracks of 40 km in 40 h" for the summaries.
std::string window_text(const CalibrationWindow& w) {
  if (!w.enabled()) return "";
  return " of the error averaged along tracks of " + config_text::format_number(w.length_m / 1000.0) + " km in " +
         config_text::format_number(w.time_s / 3600.0) + " h";
}

/// The bounds, their in-sample coverage and, with held-out errors, theirs; the summary text.
BoundsDerivation derive(const CalibrationConfig& c, const PairErrors& e, const PairErrors* h, std::size_t sources,
                        const std::string& from, std::size_t holdout_sources, const std::string& holdout_unit,
                        const std::string& mission_file) {
  BoundsDerivation d;
  try {
    d = bounds_from_errors(e.u, e.v, c.coverage, c.method);
  } catch (const std::invalid_argument& ex) {
    throw ConfigError(mission_file, "uncertainty.calibration.method", ex.what());
  }
  d.sources = sources;
  d.text = "uncertainty calibrated from " + from + " (" + std::to_string(d.samples) +
           (c.window.enabled() ? " windows" : " samples") + "): current_u " + mps(d.u_mps) + " m/s, current_v " +
           mps(d.v_mps) + " m/s at " + percent(c.coverage) +
           (c.method == QuantileMethod::conformal || c.window.enabled()
                ? std::string(c.method == QuantileMethod::conformal ? ", conformal quantile" : ", quantile") +
                      window_text(c.window)
                : std::string()) +
           " (in-sample coverage u " + percent(d.coverage_u) + ", v " + percent(d.coverage_v) + ", both " +
           percent(d.coverage_both) + ")";
  if (h != nullptr) {
    d.holdout_pairs = holdout_sources;
    d.holdout_samples = h->u.size();
    d.holdout_coverage_u = coverage_fraction(h->u, d.u_mps);
    d.holdout_coverage_v = coverage_fraction(h->v, d.v_mps);
    d.holdout_coverage_both = joint_coverage_fraction(h->u, h->v, d.u_mps, d.v_mps);
    d.text += "; held out " + std::to_string(holdout_sources) + " " + holdout_unit + (holdout_sources == 1 ? "" : "s") +
              " (" + std::to_string(d.holdout_samples) + (c.window.enabled() ? " windows" : " samples") + "): coverage u " + percent(d.holdout_coverage_u) + ", v " +
              percent(d.holdout_coverage_v) + ", both " + percent(d.holdout_coverage_both);
  }
  return d;
}

void check_common(const CalibrationConfig& c, const std::string& mission_file) {
  if (!(c.coverage > 0.0 && c.coverage < 1.0))
    throw ConfigError(mission_file, "uncertainty.calibration.coverage",
                      "must lie in (0, 1)" + config_text::got(c.coverage));
  if (!(c.window.length_m >= 0.0 && c.window.time_s >= 0.0 && std::isfinite(c.window.length_m) &&
        std::isfinite(c.window.time_s)))
    throw ConfigError(mission_file, "uncertainty.calibration.window", "length_km and time_h must be finite and >= 0");
}

}  // namespace

BoundsDerivation calibrate_from_pairs(const CalibrationConfig& c, const ForecastReadOptions& o,
                                      const std::string& mission_file) {
  if (c.pairs.empty())
    throw ConfigError(mission_file, "uncertainty.calibration.pairs", "needs at least one forecast/analysis pair");
  check_common(c, mission_file);
  const PairErrors e = read_pair_errors(c.pairs, o, mission_file, c.window);
  PairErrors h;
  if (!c.holdout.empty()) h = read_pair_errors(c.holdout, o, mission_file, c.window);
  const std::size_t n = c.pairs.size();
  return derive(c, e, c.holdout.empty() ? nullptr : &h, n, std::to_string(n) + (n == 1 ? " pair" : " pairs"),
                c.holdout.size(), "pair", mission_file);
}

BoundsDerivation calibrate_from_error_model(const CalibrationConfig& c, const ForecastGrid& grid,
                                            const GeoMapping& mapping, const std::string& mission_file) {
  if (!c.error_model) throw std::invalid_argument("calibrate_from_error_model: no error_model");
  check_common(c, mission_file);
  const ErrorModelConfig& m = *c.error_model;
  const std::string key = "uncertainty.calibration.error_model";
  if (!(m.rms > 0.0 && m.length_scale_m > 0.0 && m.time_scale_s > 0.0))
    throw ConfigError(mission_file, key, "rms, length_scale_km and time_scale_h must be > 0");
  if (m.realisations < 1) throw ConfigError(mission_file, key + ".realisations", "must be >= 1");
  const std::size_t ny = grid.ny(), nx = grid.nx(), nt = grid.nt(), plane = ny * nx;
  std::vector<double> x(plane), y(plane);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) mapping.to_planar(grid.lon_deg[i], grid.lat_deg[j], x[j * nx + i], y[j * nx + i]);
  // Sea: the forecast's top level has data (the truths add their error in water only).
  std::vector<char> sea(nt * plane, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t p = 0; p < plane; ++p) {
      const std::size_t g = grid.index(t, 0, 0, 0) + p;
      sea[t * plane + p] = std::isfinite(grid.u_mps[g]) && std::isfinite(grid.v_mps[g]);
    }
  // Spacings from the planar positions of the grid's middle row and column, and the times.
  const auto dist = [&](std::size_t a, std::size_t b) { return std::hypot(x[a] - x[b], y[a] - y[b]); };
  const double dx = nx > 1 ? dist((ny / 2) * nx + nx - 1, (ny / 2) * nx) / static_cast<double>(nx - 1) : 0.0;
  const double dy = ny > 1 ? dist((ny - 1) * nx + nx / 2, nx / 2) / static_cast<double>(ny - 1) : 0.0;
  double dt = 0.0;
  try {
    dt = mean_step(grid.time_s, "forecast times", c.window.enabled());
    if (c.window.enabled()) {
      (void)mean_step(grid.lon_deg, "longitudes", true);
      (void)mean_step(grid.lat_deg, "latitudes", true);
    }
  } catch (const std::invalid_argument& ex) {
    throw ConfigError(mission_file, "uncertainty.calibration.window", ex.what());
  }
  // Times from the grid's first: the model is stationary, and its phases stay accurate only
  // within about 5e4 T of t = 0 (docs/error_model.md), less than 2024 in seconds for a short T.
  std::vector<double> times(grid.time_s);
  for (double& t : times) t -= grid.time_s.empty() ? 0.0 : grid.time_s.front();
  const auto errors = [&](std::size_t first, std::size_t count) {
    PairErrors all;
    for (std::size_t k = first; k < first + count; ++k) {
      const ErrorGrid g = model_error_grid(m, error_model_seed(m.seed, k), x, y, ny, nx, times, sea, dx, dy, dt);
      PairErrors e;
      try {
        e = window_errors(g, c.window);
      } catch (const std::invalid_argument& ex) {
        throw ConfigError(mission_file, "uncertainty.calibration.window",
                          std::string(ex.what()) + " (the forecast's grid in the mission's box)");
      }
      all.u.insert(all.u.end(), e.u.begin(), e.u.end());
      all.v.insert(all.v.end(), e.v.begin(), e.v.end());
      all.common_times += e.common_times;
    }
    if (all.u.empty())
      throw ConfigError(mission_file, c.window.enabled() ? "uncertainty.calibration.window" : key,
                        "no sample in water in the forecast's grid over the mission's box" +
                            std::string(c.window.enabled() ? ": shorten length_km or time_h" : ""));
    return all;
  };
  const PairErrors e = errors(0, static_cast<std::size_t>(m.realisations));
  PairErrors h;
  if (m.holdout > 0) h = errors(static_cast<std::size_t>(m.realisations), static_cast<std::size_t>(m.holdout));
  const std::string from = std::to_string(m.realisations) + " error-model field" + (m.realisations == 1 ? "" : "s") +
                           " (sigma " + mps(m.rms) + " m/s, L " + config_text::format_number(m.length_scale_m / 1000.0) +
                           " km, T " + config_text::format_number(m.time_scale_s / 3600.0) + " h, seed " +
                           std::to_string(m.seed) + ")";
  return derive(c, e, m.holdout > 0 ? &h : nullptr, static_cast<std::size_t>(m.realisations), from,
                static_cast<std::size_t>(m.holdout), "field", mission_file);
}

namespace {

/// A calibration is a pure function of the mission's calibration keys, its box, its forecast
/// files' contents and the files named; the same mission parsed again (each run of a study parses
/// its scenario) gets the stored result instead of reading every pair again. Keyed by that text.
std::string calibration_key(const MissionConfig& m, const ForecastReadOptions& o) {
  const CalibrationConfig& c = m.data_uncertainty.calibration;
  std::string k;
  const auto num = [&](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g;", v);
    k += buf;
  };
  // Each file with its size and modification time, so that a file rewritten under the same
  // name (a daemon reloading its mission) is read again.
  const auto stamp = [&](const std::vector<std::string>& names) {
    for (const std::string& f : names) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(f, ec);
      const auto when = std::filesystem::last_write_time(f, ec);
      k += f + "@" + std::to_string(ec ? 0 : size) + "@" +
           std::to_string(ec ? 0 : static_cast<long long>(when.time_since_epoch().count())) + "|";
    }
  };
  const auto files = [&](const std::vector<ForecastPairConfig>& ps) {
    for (const auto& p : ps) {
      stamp(p.forecast);
      stamp(p.analysis);
      k += p.key + ";";
    }
    k += "/";
  };
  files(c.pairs);
  files(c.holdout);
  num(c.coverage);
  num(c.window.length_m);
  num(c.window.time_s);
  k += to_string(c.method);
  if (c.error_model) {
    const ErrorModelConfig& e = *c.error_model;
    k += "model;";
    stamp(m.field.forecast.files);
    for (double v : {e.rms, e.length_scale_m, e.time_scale_s, static_cast<double>(e.realisations),
                     static_cast<double>(e.holdout), static_cast<double>(e.seed), e.divergence_free ? 1.0 : 0.0})
      num(v);
  }
  for (const auto& v : {o.lon_min_deg, o.lon_max_deg, o.lat_min_deg, o.lat_max_deg, o.depth_max_m}) num(v.value_or(-1e300));
  k += o.u_var + ";" + o.v_var + ";" + m.source;
  return k;
}

}  // namespace

void finish_data_uncertainty(MissionConfig& m) {
  if (m.data_uncertainty.source != DataUncertaintyConfig::Source::calibrated) return;
  const ForecastReadOptions o = mission_box_options(m);
  const CalibrationConfig& c = m.data_uncertainty.calibration;
  static std::mutex mutex;
  static std::map<std::string, BoundsDerivation> done;
  const std::string key = calibration_key(m, o);
  BoundsDerivation d;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = done.find(key);
    if (it != done.end()) d = it->second;
  }
  if (d.kind.empty()) {
    if (c.error_model) {
      ForecastGrid g;
      try {
        g = read_forecast_series(m.field.forecast.files, o);
      } catch (const ForecastError& ex) {
        throw ConfigError(m.source, "field.files", ex.what());
      }
      d = calibrate_from_error_model(c, g, *m.geo.mapping, m.source);
    } else {
      d = calibrate_from_pairs(c, o, m.source);
    }
    std::lock_guard<std::mutex> lock(mutex);
    done.emplace(key, d);
  }
  m.errors.current_mode = ErrorMode::absolute;
  m.errors.current_u = d.u_mps;
  m.errors.current_v = d.v_mps;
  m.data_uncertainty.derived = d;
}

}  // namespace meander
