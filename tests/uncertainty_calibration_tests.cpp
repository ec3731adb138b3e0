// Uncertainty from data (issue 13): the pure core (quantiles, envelopes, pair errors), the
// ensemble and calibrated modes on files python3-netcdf4 writes independently
// (tests/data/write_uncertainty_data.py: known perturbations and Gaussian errors, numpy's own
// figures in expected.json and expected_ensemble.nc), held-out coverage with binomial
// tolerances, every error case and the mission keys.
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/problem_builder.hpp"
#include "config/uncertainty_calibration.hpp"
#include "domain/evaluation.hpp"
#include "domain/gridded_field.hpp"

#include <netcdf.h>
#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

using namespace meander;
namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const float kNaNf = std::numeric_limits<float>::quiet_NaN();

// --- fixtures ----------------------------------------------------------------------------------

/// This run's scratch directory with the python-written files; empty when python3 with netCDF4
/// and numpy is missing (the file tests then warn and skip).
const fs::path& data_dir() {
  struct Dir {
    fs::path path;
    Dir() {
      const std::string python = MEANDER_TEST_PYTHON;
      if (python.empty()) return;
      const fs::path d = fs::temp_directory_path() / ("meander_uncertainty_tests_" + std::to_string(::getpid()));
      const std::string cmd = python + " " + MEANDER_UNCERTAINTY_WRITER + " " + d.string() + " > /dev/null";
      if (std::system(cmd.c_str()) == 0) path = d;
    }
    ~Dir() {
      std::error_code ec;
      if (!path.empty()) fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

#define REQUIRE_DATA()                                                                          \
  if (data_dir().empty()) {                                                                     \
    WARN("python3 with netCDF4 and numpy not found: file tests of the data-derived modes skipped"); \
    return;                                                                                     \
  }

std::string file(const std::string& name) { return (data_dir() / name).string(); }

nlohmann::json expected() {
  std::ifstream in(data_dir() / "expected.json");
  return nlohmann::json::parse(in);
}

std::vector<double> expected_array(const char* var) {
  int nc = -1, id = -1;
  REQUIRE(nc_open(file("expected_ensemble.nc").c_str(), NC_NOWRITE, &nc) == NC_NOERR);
  REQUIRE(nc_inq_varid(nc, var, &id) == NC_NOERR);
  int ndims = 0;
  int dims[NC_MAX_VAR_DIMS];
  REQUIRE(nc_inq_var(nc, id, nullptr, nullptr, &ndims, dims, nullptr) == NC_NOERR);
  std::size_t n = 1;
  for (int d = 0; d < ndims; ++d) {
    std::size_t len = 0;
    REQUIRE(nc_inq_dimlen(nc, dims[d], &len) == NC_NOERR);
    n *= len;
  }
  std::vector<double> out(n);
  REQUIRE(nc_get_var_double(nc, id, out.data()) == NC_NOERR);
  nc_close(nc);
  return out;
}

EnsembleConfig members(int n, EnsembleConfig::Statistic s = EnsembleConfig::Statistic::envelope, double q = 0.9) {
  EnsembleConfig e;
  for (int k = 1; k <= n; ++k) e.members.push_back({file((k < 10 ? "member0" : "member") + std::to_string(k) + ".nc")});
  e.statistic = s;
  e.quantile = q;
  return e;
}

std::vector<ForecastPairConfig> pairs(const std::string& stem, int n) {
  std::vector<ForecastPairConfig> out;
  for (int i = 1; i <= n; ++i)
    out.push_back({{file(stem + std::to_string(i) + "_forecast.nc")},
                   {file(stem + std::to_string(i) + "_analysis.nc")},
                   "uncertainty.calibration." + std::string(stem == "pair" ? "pairs" : "holdout") + "[" +
                       std::to_string(i - 1) + "]"});
  return out;
}

/// The binomial tolerance of a coverage: `sigmas` standard deviations of a fraction of n
/// independent samples that each fall inside with probability p.
double binomial_tolerance(double p, double n, double sigmas = 4.0) { return sigmas * std::sqrt(p * (1.0 - p) / n); }

template <class F>
ConfigError config_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError");
  return ConfigError("", "", "");
}

/// A forecast mission over the python files' grid planning on forecast.nc, with `uncertainty`.
std::string mission_yaml(const std::string& uncertainty, const std::string& field_extra = "") {
  return "field:\n"
         "  kind: forecast\n"
         "  files: [forecast.nc]\n" +
         field_extra +
         "vehicle: { speed: 0.5 }\n"
         "uncertainty: " +
         uncertainty +
         "\n"
         "domain:  { lon: [-73.9, -73.1], lat: [39.1, 39.65] }\n"
         "graph:   { spacing: 4000, connectivity: 16 }\n"
         "search:  { algorithm: RA*TVE }\n"
         "mission:\n"
         "  start: { lon: -73.8, lat: 39.3 }\n"
         "  goal:  { lon: -73.2, lat: 39.5 }\n"
         "  departure_time: \"2024-06-01T02:00:00Z\"\n";
}

MissionConfig parse(const std::string& yaml) {
  return parse_mission_config(yaml, (data_dir() / "mission.yaml").string());
}

const char* const kEnsemble8 =
    "{ current_mode: ensemble, ensemble: { members: [member01.nc, member02.nc, member03.nc, member04.nc, "
    "member05.nc, member06.nc, member07.nc, member08.nc] } }";
const char* const kCalibrated =
    "{ current_mode: calibrated, calibration: { coverage: 0.95, pairs: ["
    "{forecast: pair1_forecast.nc, analysis: pair1_analysis.nc}, "
    "{forecast: pair2_forecast.nc, analysis: pair2_analysis.nc}, "
    "{forecast: pair3_forecast.nc, analysis: pair3_analysis.nc}], holdout: ["
    "{forecast: holdout1_forecast.nc, analysis: holdout1_analysis.nc}, "
    "{forecast: holdout2_forecast.nc, analysis: holdout2_analysis.nc}] } }";

ForecastGrid small_grid(std::vector<double> times, std::vector<float> u, std::vector<float> v) {
  ForecastGrid g;
  g.lon_deg = {0.0, 1.0};
  g.lat_deg = {0.0};
  g.depth_m = {0.0};
  g.time_s = std::move(times);
  g.u_mps = std::move(u);
  g.v_mps = std::move(v);
  return g;
}

}  // namespace

// --- the pure core -------------------------------------------------------------------------------

TEST_CASE("empirical_quantile is Hyndman-Fan type 7, numpy's default", "[uncertainty][quantile]") {
  // numpy: np.quantile([4, 1, 3, 2], q) -> 1.0, 1.75, 2.5, 3.85, 4.0
  CHECK(empirical_quantile({4, 1, 3, 2}, 0.0) == 1.0);
  CHECK(empirical_quantile({4, 1, 3, 2}, 0.25) == 1.75);
  CHECK(empirical_quantile({4, 1, 3, 2}, 0.5) == 2.5);
  CHECK(empirical_quantile({4, 1, 3, 2}, 0.95) == Approx(3.85).epsilon(1e-15));
  CHECK(empirical_quantile({4, 1, 3, 2}, 1.0) == 4.0);
  CHECK(empirical_quantile({7}, 0.3) == 7.0);
  // np.quantile(range(11), 0.9) == 9.0 exactly; np.quantile([0, 10], 0.1) == 1.0
  CHECK(empirical_quantile({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9) == 9.0);
  CHECK(empirical_quantile({10, 0}, 0.1) == 1.0);
  CHECK_THROWS_AS(empirical_quantile({}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(empirical_quantile({1, kNaN}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(empirical_quantile({1}, 1.5), std::invalid_argument);
  CHECK_THROWS_AS(empirical_quantile({1}, -0.1), std::invalid_argument);
  // error_quantile takes |e|; coverage counts |e| <= bound.
  CHECK(error_quantile({-4, 1, -3, 2}, 0.95) == Approx(3.85).epsilon(1e-15));
  CHECK(coverage_fraction({-4, 1, -3, 2}, 3.0) == 0.75);
  CHECK(std::isnan(coverage_fraction({}, 1.0)));
  CHECK(joint_coverage_fraction({0.1, 0.5, -0.1}, {0.1, 0.1, -0.5}, 0.2, 0.2) == Approx(1.0 / 3.0));
}

TEST_CASE("envelope and quantile half-widths per point, NaN where any member is missing",
          "[uncertainty][ensemble]") {
  const std::vector<float> f{1.0f, 0.0f, kNaNf, 2.0f};
  const std::vector<std::vector<float>> m{{1.5f, -0.25f, 1.0f, 2.0f}, {0.25f, 0.5f, 1.0f, kNaNf}, {1.0f, 0.0f, 1.0f, 2.5f}};
  const auto env = envelope_half_width(m, f);
  CHECK(env[0] == 0.75f);
  CHECK(env[1] == 0.5f);
  CHECK(std::isnan(env[2]));  // the forecast is missing
  CHECK(std::isnan(env[3]));  // a member is missing
  const std::vector<const std::vector<float>*> p{&m[0], &m[1], &m[2]};
  const auto q1 = quantile_half_width(p, f, 1.0);
  CHECK(q1[0] == env[0]);
  CHECK(q1[1] == env[1]);
  // |d| at point 0: 0.5, 0.75, 0 -> sorted 0, 0.5, 0.75; type 7 q = 0.5: 0.5; q = 0.75: 0.625
  CHECK(quantile_half_width(p, f, 0.5)[0] == 0.5f);
  CHECK(quantile_half_width(p, f, 0.75)[0] == 0.625f);
  CHECK_THROWS_AS(envelope_half_width(std::vector<std::vector<float>>{}, f), std::invalid_argument);
  CHECK_THROWS_AS(envelope_half_width(std::vector<std::vector<float>>{{1.0f}}, f), std::invalid_argument);
  CHECK_THROWS_AS(quantile_half_width(p, f, 0.0), std::invalid_argument);
}

TEST_CASE("pair errors: forecast - analysis at common times and sea points only", "[uncertainty][pairs]") {
  // forecast at t = 0, 3600, 7200; analysis at 3600, 7200, 10800: two common times.
  const ForecastGrid f = small_grid({0, 3600, 7200}, {1, 1, 2, 2, 3, kNaNf}, {0, 0, 0, 0, 0, 0});
  const ForecastGrid a = small_grid({3600, 7200, 10800}, {1.5f, 1.75f, 2.5f, 0, 9, 9}, {0.25f, 0, 0, 0, 0, 0});
  const PairErrors e = pair_errors(f, a);
  CHECK(e.common_times == 2);
  REQUIRE(e.u.size() == 3);  // (t 3600: both points), (t 7200: the first; the second is land)
  CHECK(e.u[0] == 0.5);
  CHECK(e.u[1] == 0.25);
  CHECK(e.u[2] == 0.5);
  CHECK(e.v[0] == -0.25);
  ForecastGrid shifted = a;
  shifted.lon_deg = {0.0, 1.5};
  CHECK_THROWS_WITH(pair_errors(f, shifted), Catch::Contains("longitudes differ at index 1"));
  CHECK(pair_errors(f, small_grid({20000}, {1, 1}, {0, 0})).common_times == 0);
  const BoundsDerivation d = bounds_from_errors({-4, 1, -3, 2}, {0.1, 0.2, 0.3, 0.4}, 0.95);
  CHECK(d.u_mps == Approx(3.85));
  CHECK(d.coverage_u == 0.75);  // 4 > 3.85: in sample, q to within 1/n
  CHECK_THROWS_AS(bounds_from_errors({1}, {1}, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(bounds_from_errors({1}, {1}, 0.0), std::invalid_argument);
}

TEST_CASE("the conformal quantile is the ceil((n + 1) q)-th smallest value", "[uncertainty][quantile][window]") {
  std::vector<double> x;
  for (int i = 1; i <= 19; ++i) x.push_back(20 - i);  // 19 .. 1
  CHECK(conformal_quantile(x, 0.95) == 19.0);          // k = ceil(20 x 0.95) = 19: the largest
  CHECK(conformal_quantile(x, 0.5) == 10.0);           // k = 10
  x.pop_back();                                        // 18 values: k = ceil(18.05) = 19 > 18
  CHECK_THROWS_WITH(conformal_quantile(x, 0.95), Catch::Contains("too few for q = 0.95") && Catch::Contains("n >= 19"));
  std::vector<double> y;
  for (int i = 1; i <= 39; ++i) y.push_back(i);
  CHECK(conformal_quantile(y, 0.95) == 38.0);          // k = 40 x 0.95 = 38 exactly, not 39
  CHECK(conformal_quantile(y, 0.9) == 36.0);           // k = 36
  CHECK(error_quantile({-3, 1, -2}, 0.5, QuantileMethod::conformal) == 2.0);
  CHECK(error_quantile({-4, 1, -3, 2}, 0.95, QuantileMethod::linear) == Approx(3.85).epsilon(1e-15));
  CHECK_THROWS_AS(conformal_quantile({}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(conformal_quantile({1, kNaN}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(conformal_quantile({1}, 1.0), std::invalid_argument);
  // Its promise: a new exchangeable value lies at or below it with probability >= q. With 19
  // calibration values and q = 0.95 that is exactly 19/20; type 7 (the 0.95-quantile between the
  // 18th and 19th value) gives less, 18.1/20 in expectation. 20000 repetitions: +- 0.6 %.
  StudyRng rng(7);
  int conformal_in = 0, linear_in = 0;
  const int reps = 20000;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> cal(19);
    for (double& v : cal) v = rng.uniform(0.0, 1.0);
    const double next = rng.uniform(0.0, 1.0);
    conformal_in += next <= conformal_quantile(cal, 0.95);
    linear_in += next <= empirical_quantile(cal, 0.95);
  }
  CHECK(static_cast<double>(conformal_in) / reps == Approx(0.95).margin(0.006));
  CHECK(static_cast<double>(linear_in) / reps == Approx(18.1 / 20.0).margin(0.006));
  const BoundsDerivation d = bounds_from_errors({-1, 2, -3}, {1, 1, 1}, 0.5, QuantileMethod::conformal);
  CHECK(d.u_mps == 2.0);
  CHECK(d.statistic == "conformal quantile");
}

namespace {

/// nt x 1 x ny x nx errors u = x + 10 y + 100 t, v = -u, on a 1 km, 1 h grid.
ErrorGrid linear_grid(std::size_t nt, std::size_t ny, std::size_t nx) {
  ErrorGrid g;
  g.nt = nt;
  g.nz = 1;
  g.ny = ny;
  g.nx = nx;
  g.dx_m = g.dy_m = 1000.0;
  g.dt_s = 3600.0;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x) {
        g.u.push_back(static_cast<double>(x + 10 * y + 100 * t));
        g.v.push_back(-g.u.back());
      }
  return g;
}

}  // namespace

TEST_CASE("window errors are means along space-time tracks, eastward then northward", "[uncertainty][window]") {
  ErrorGrid g = linear_grid(3, 3, 4);
  CalibrationWindow w;
  w.length_m = 2000.0;  // 3 points
  w.time_s = 7200.0;    // 3 times
  const WindowCells c = window_cells(g, w);
  CHECK(c.east == 3);
  CHECK(c.north == 3);
  CHECK(c.time == 3);
  const PairErrors e = window_errors(g, w);
  // Eastward tracks start at t 0, y 0..2, x 0..1 (6); northward at t 0, y 0, x 0..3 (4).
  REQUIRE(e.u.size() == 10);
  // Eastward from (x, y): points (x + j, y, t j), mean x + 1 + 10 y + 100.
  CHECK(e.u[0] == Approx(101.0));
  CHECK(e.u[1] == Approx(102.0));
  CHECK(e.u[2] == Approx(111.0));
  // Northward from x: points (x, j, t j), mean x + 10 + 100.
  CHECK(e.u[6] == Approx(110.0));
  CHECK(e.u[9] == Approx(113.0));
  CHECK(e.v[9] == Approx(-113.0));
  // A missing value drops every track through it and no other: (x 1, y 1, t 1) lies on the
  // eastward track from (x 0, y 1) and on the northward one from x 1.
  g.u[g.index(1, 0, 1, 1)] = kNaN;
  const PairErrors m = window_errors(g, w);
  CHECK(m.u.size() == 8);
  // A window longer in time than the times, or wider than the grid: named.
  w.time_s = 3 * 3600.0;
  CHECK_THROWS_WITH(window_errors(g, w), Catch::Contains("4 points in time, the grid has 3"));
  w.time_s = 0.0;
  w.length_m = 5000.0;
  CHECK_THROWS_WITH(window_errors(g, w), Catch::Contains("6 points eastward, the grid has 4"));
  // Space only (time 0): a track of 3 points at one time, means x + 1 + 10 y + 100 t.
  w.length_m = 2000.0;
  const PairErrors s = window_errors(linear_grid(2, 3, 4), w);
  CHECK(s.u.size() == 2 * (3 * 2 + 1 * 4));
  CHECK(s.u[0] == Approx(1.0));
  // No window: every finite value, unchanged.
  const PairErrors none = window_errors(g, CalibrationWindow{});
  CHECK(none.u.size() == 3 * 3 * 4 - 1);
  CHECK(none.u[0] == 0.0);
}

TEST_CASE("window errors of a random error model have the variance of the track mean",
          "[uncertainty][window][model]") {
  // A Gaussian error field (sigma 1, L 4 km, T 4 h) on a 1 km, 1 h grid of 40 x 40 points and
  // 24 h, averaged along tracks of 12 km in 12 h (13 points): the variance of a track mean is
  // sigma^2 / k^2 sum_ij exp(-d_ij^2 / (2 L^2) - tau_ij^2 / (2 T^2)), 0.45 here, against 1
  // at a point. 24 fields; the estimate of a variance from correlated windows scatters by a few %.
  ErrorModelConfig mc;
  mc.rms = 1.0;
  mc.length_scale_m = 4000.0;
  mc.time_scale_s = 4.0 * 3600.0;
  const std::size_t n = 40, nt = 24;
  std::vector<double> x, y, times;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      x.push_back(1000.0 * static_cast<double>(i));
      y.push_back(1000.0 * static_cast<double>(j));
    }
  for (std::size_t t = 0; t < nt; ++t) times.push_back(3600.0 * static_cast<double>(t));
  const std::vector<char> sea(n * n * nt, 1);
  CalibrationWindow w;
  w.length_m = 12000.0;
  w.time_s = 12.0 * 3600.0;
  double sum2 = 0.0, point2 = 0.0;
  std::size_t count = 0, points = 0;
  for (std::size_t k = 0; k < 24; ++k) {
    const ErrorGrid g = model_error_grid(mc, error_model_seed(5, k), x, y, n, n, times, sea, 1000.0, 1000.0, 3600.0);
    for (double e : window_errors(g, w).u) {
      sum2 += e * e;
      ++count;
    }
    for (double e : window_errors(g, CalibrationWindow{}).u) {
      point2 += e * e;
      ++points;
    }
  }
  double theory = 0.0;
  const int k = 13;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      const double d = 1000.0 * (a - b), tau = 3600.0 * (a - b);
      theory += std::exp(-d * d / (2 * 4000.0 * 4000.0) - tau * tau / (2 * 14400.0 * 14400.0));
    }
  theory /= k * k;
  const double windowed = sum2 / static_cast<double>(count), at_point = point2 / static_cast<double>(points);
  INFO("windowed variance " << windowed << ", theory " << theory << ", at a point " << at_point);
  CHECK(at_point == Approx(1.0).epsilon(0.1));
  CHECK(windowed == Approx(theory).epsilon(0.2));
  CHECK(theory < 0.5);
  // Calibration and truths never share a field: the derivation differs from derive_seed's
  // (c = 0) for the same numbers.
  CHECK(error_model_seed(1, 0) != derive_seed(1, 0, 0));
  CHECK(error_model_seed(1, 0) != error_model_seed(1, 1));
}

// --- the ensemble on python-written files -------------------------------------------------------

TEST_CASE("ensemble envelope equals the largest perturbation the python writer made, at every point",
          "[uncertainty][ensemble][files]") {
  REQUIRE_DATA();
  ForecastGrid g = read_forecast(file("forecast.nc"));
  const std::vector<float> u_before = g.u_mps;
  const BoundsDerivation d = apply_ensemble(members(8), ForecastReadOptions{}, "forecast.nc", "mission.yaml", g);
  const std::vector<double> env_u = expected_array("env_u"), env_v = expected_array("env_v");
  REQUIRE(env_u.size() == g.u_err_mps.size());
  std::size_t nan = 0, mismatched = 0;
  for (std::size_t i = 0; i < env_u.size(); ++i) {
    if (std::isnan(env_u[i])) {
      ++nan;
      mismatched += !(std::isnan(g.u_err_mps[i]) && std::isnan(g.u_mps[i]));
      continue;
    }
    // exactly: numpy's float64 max of |float32 member - float32 forecast|, rounded to float
    mismatched += g.u_err_mps[i] != static_cast<float>(env_u[i]) || g.v_err_mps[i] != static_cast<float>(env_v[i]);
    mismatched += g.u_mps[i] != u_before[i];  // the forecast itself is unchanged
  }
  CHECK(mismatched == 0);
  // Island 2 x 2 columns plus member03's missing column, 49 times x 5 depths each.
  CHECK(nan == 5 * 245);
  CHECK(d.land_points == 245);
  CHECK(d.kind == "ensemble");
  CHECK(d.statistic == "envelope");
  CHECK(d.sources == 8);
  CHECK(d.samples == env_u.size() - nan);
  CHECK(d.text.find("ensemble of 8 members (envelope") != std::string::npos);
  // 8 members, |N(0, 0.04)|: the envelope's median is near 0.04 * 1.86 (the 8-sample max of a
  // half-normal); a loose sanity check of the units, not of the statistic.
  CHECK(d.u_mps > 0.05);
  CHECK(d.u_mps < 0.1);
}

TEST_CASE("ensemble quantile equals numpy's quantile across the members", "[uncertainty][ensemble][files]") {
  REQUIRE_DATA();
  ForecastGrid g = read_forecast(file("forecast.nc"));
  apply_ensemble(members(8, EnsembleConfig::Statistic::quantile, 0.9), ForecastReadOptions{}, "forecast.nc",
                 "mission.yaml", g);
  const std::vector<double> q_u = expected_array("q90_u"), q_v = expected_array("q90_v");
  std::size_t mismatched = 0;
  for (std::size_t i = 0; i < q_u.size(); ++i) {
    if (std::isnan(q_u[i])) {
      mismatched += !std::isnan(g.u_err_mps[i]);
      continue;
    }
    mismatched += std::abs(g.u_err_mps[i] - q_u[i]) > 1e-7 * q_u[i] + 1e-12;
    mismatched += std::abs(g.v_err_mps[i] - q_v[i]) > 1e-7 * q_v[i] + 1e-12;
  }
  CHECK(mismatched == 0);
}

TEST_CASE("ensemble envelope covers a held-out truth K/(K+1) of the time", "[uncertainty][ensemble][files][coverage]") {
  REQUIRE_DATA();
  // Members and truth are iid draws about the forecast, so the truth's deviation is inside the
  // largest of K member deviations with probability K/(K+1) (exchangeability), independently
  // at every point: a binomial fraction.
  for (int k : {4, 8}) {
    ForecastGrid g = read_forecast(file("forecast.nc"));
    apply_ensemble(members(k), ForecastReadOptions{}, "forecast.nc", "mission.yaml", g);
    const ForecastGrid t = read_forecast(file("truth01.nc"));
    for (int c = 0; c < 2; ++c) {
      const auto& w = c == 0 ? g.u_err_mps : g.v_err_mps;
      const auto& f = c == 0 ? g.u_mps : g.v_mps;
      const auto& truth = c == 0 ? t.u_mps : t.v_mps;
      std::size_t n = 0, in = 0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        if (std::isnan(w[i])) continue;
        ++n;
        in += std::abs(static_cast<double>(truth[i]) - f[i]) <= w[i];
      }
      const double p = static_cast<double>(k) / (k + 1.0);
      const double achieved = static_cast<double>(in) / static_cast<double>(n);
      INFO(k << " members, component " << c << ": coverage " << achieved << " of " << n << ", expected " << p);
      CHECK(std::abs(achieved - p) <= binomial_tolerance(p, static_cast<double>(n)));
    }
  }
}

TEST_CASE("ensemble errors name the key and both files", "[uncertainty][ensemble][files][errors]") {
  REQUIRE_DATA();
  const ForecastGrid g0 = read_forecast(file("forecast.nc"));
  SECTION("a member on another grid") {
    EnsembleConfig e = members(2);
    e.members[1] = {file("member_bad_grid.nc")};
    ForecastGrid g = g0;
    const ConfigError x = config_error([&] { apply_ensemble(e, {}, file("forecast.nc"), "mission.yaml", g); });
    CHECK(x.file() == "mission.yaml");
    CHECK(x.key() == "uncertainty.ensemble.members[1]");
    CHECK_THAT(x.what(), Catch::Contains("member_bad_grid.nc is not on the forecast's grid: latitudes differ") &&
                             Catch::Contains("forecast.nc"));
  }
  SECTION("a member that is not a forecast") {
    EnsembleConfig e = members(3);
    e.members[2] = {file("not_a_forecast.nc")};
    ForecastGrid g = g0;
    const ConfigError x = config_error([&] { apply_ensemble(e, {}, "forecast.nc", "mission.yaml", g); });
    CHECK(x.key() == "uncertainty.ensemble.members[2]");
    CHECK_THAT(x.what(), Catch::Contains("not_a_forecast.nc") && Catch::Contains("(an ensemble member)"));
  }
  SECTION("a member that does not exist") {
    EnsembleConfig e = members(1);
    e.members[0] = {file("member99.nc")};
    ForecastGrid g = g0;
    const ConfigError x = config_error([&] { apply_ensemble(e, {}, "forecast.nc", "mission.yaml", g); });
    CHECK(x.key() == "uncertainty.ensemble.members[0]");
    CHECK_THAT(x.what(), Catch::Contains("member99.nc"));
  }
  SECTION("members with other times than the forecast's") {
    EnsembleConfig e = members(1);
    e.members[0] = {file("pair1_forecast.nc")};
    ForecastGrid g = g0;
    const ConfigError x = config_error([&] { apply_ensemble(e, {}, "forecast.nc", "mission.yaml", g); });
    CHECK_THAT(x.what(), Catch::Contains("times differ: 49 against 25"));
  }
  SECTION("no members") {
    ForecastGrid g = g0;
    CHECK_THROWS_AS(apply_ensemble(EnsembleConfig{}, {}, "forecast.nc", "mission.yaml", g), std::invalid_argument);
  }
}

// --- calibration on python-written pairs --------------------------------------------------------

TEST_CASE("calibrated bounds are numpy's quantiles of |forecast - analysis|", "[uncertainty][pairs][files]") {
  REQUIRE_DATA();
  const nlohmann::json x = expected();
  const PairErrors e = read_pair_errors(pairs("pair", 3), {}, "mission.yaml");
  CHECK(e.u.size() == x["calibration"]["samples"].get<std::size_t>());
  CHECK(e.common_times == 3 * 19);
  for (const auto& [q, name] : {std::pair{0.95, "q95"}, std::pair{0.9, "q90"}}) {
    CalibrationConfig c;
    c.pairs = pairs("pair", 3);
    c.coverage = q;
    const BoundsDerivation d = calibrate_from_pairs(c, {}, "mission.yaml");
    INFO(name << ": u " << d.u_mps << ", v " << d.v_mps);
    CHECK(d.u_mps == Approx(x["calibration"][name]["u"].get<double>()).epsilon(1e-13));
    CHECK(d.v_mps == Approx(x["calibration"][name]["v"].get<double>()).epsilon(1e-13));
    // In sample, type 7 leaves floor((n - 1) q) + 1 of n samples at or below the bound: q
    // to within 1/n.
    const double n = static_cast<double>(d.samples);
    CHECK(std::abs(d.coverage_u - q) <= 1.0 / n);
    CHECK(std::abs(d.coverage_v - q) <= 1.0 / n);
    CHECK(d.sources == 3);
    CHECK(d.samples == e.u.size());
  }
}

TEST_CASE("calibrated bounds reach their coverage on held-out pairs", "[uncertainty][pairs][files][coverage]") {
  REQUIRE_DATA();
  const nlohmann::json x = expected();
  for (const auto& [q, name] : {std::pair{0.95, "q95"}, std::pair{0.9, "q90"}}) {
    CalibrationConfig c;
    c.pairs = pairs("pair", 3);
    c.holdout = pairs("holdout", 2);
    c.coverage = q;
    const BoundsDerivation d = calibrate_from_pairs(c, {}, "mission.yaml");
    const double n_cal = static_cast<double>(d.samples), n_hold = static_cast<double>(d.holdout_samples);
    CHECK(d.holdout_pairs == 2);
    CHECK(d.holdout_samples == x["holdout"]["samples"].get<std::size_t>());
    // The achieved fraction varies with the held-out sample (q(1-q)/n_hold) and with the
    // calibration quantile's own sampling error (about q(1-q)/n_cal in coverage): 4 sigma.
    const double tol = 4.0 * std::sqrt(q * (1.0 - q) * (1.0 / n_cal + 1.0 / n_hold));
    INFO(name << ": held-out coverage u " << d.holdout_coverage_u << ", v " << d.holdout_coverage_v << ", tol " << tol);
    CHECK(std::abs(d.holdout_coverage_u - q) <= tol);
    CHECK(std::abs(d.holdout_coverage_v - q) <= tol);
    // Independent u and v errors: both at once about q^2.
    CHECK(std::abs(d.holdout_coverage_both - q * q) <= 4.0 * std::sqrt(q * q * (1 - q * q) * (1.0 / n_cal + 1.0 / n_hold)) * 1.5);
    // and the same fractions numpy counted with its own bounds (one sample either way at most)
    CHECK(std::abs(d.holdout_coverage_u - x["holdout"][name]["coverage_u"].get<double>()) <= 1.0 / n_hold);
    CHECK(std::abs(d.holdout_coverage_v - x["holdout"][name]["coverage_v"].get<double>()) <= 1.0 / n_hold);
    CHECK(d.text.find("held out 2 pairs") != std::string::npos);
  }
}

TEST_CASE("a window calibrates on the pairs' errors averaged along tracks", "[uncertainty][pairs][files][window]") {
  REQUIRE_DATA();
  // The python pairs' errors are iid N(0, 0.1) per point and hour. A window of 15 km in 3 h on
  // their 1/12 degree grid (7.2 km east, 9.3 km north) spans 3 points east, 3 north (rounded) and
  // 4 hours: 4 distinct points per track, so the track mean is N(0, 0.1 / 2) and the 95 % bound
  // 1.96 x 0.05 = 0.098 m/s, half the per-point bound.
  CalibrationConfig c;
  c.pairs = pairs("pair", 3);
  c.holdout = pairs("holdout", 2);
  c.window.length_m = 15000.0;
  c.window.time_s = 3.0 * 3600.0;
  c.method = QuantileMethod::conformal;
  const BoundsDerivation d = calibrate_from_pairs(c, {}, "mission.yaml");
  INFO(d.text);
  CHECK(d.u_mps == Approx(0.098).margin(0.006));
  CHECK(d.v_mps == Approx(0.098).margin(0.006));
  CHECK(d.statistic == "conformal quantile");
  CHECK_THAT(d.text, Catch::Contains("averaged along tracks of 15 km in 3 h") && Catch::Contains(" windows)"));
  // Held out: the target within the binomial tolerance of the (correlated: overlapping tracks
  // share points, so 4 sigma of the independent count, doubled) windows.
  const double tol = 8.0 * std::sqrt(0.95 * 0.05 / static_cast<double>(d.holdout_samples));
  CHECK(std::abs(d.holdout_coverage_u - 0.95) <= tol);
  CHECK(std::abs(d.holdout_coverage_v - 0.95) <= tol);
  // A window longer than the pairs' 19 common hours is an error naming the key and the pair.
  c.window.time_s = 30.0 * 3600.0;
  const ConfigError x = config_error([&] { calibrate_from_pairs(c, {}, "mission.yaml"); });
  CHECK(x.key() == "uncertainty.calibration.window");
  CHECK_THAT(x.what(), Catch::Contains("31 points in time, the grid has 19") &&
                           Catch::Contains("uncertainty.calibration.pairs[0]"));
}

TEST_CASE("pair error grids need evenly spaced axes for a window", "[uncertainty][window]") {
  ForecastGrid f = small_grid({0, 3600, 7200}, {1, 1, 2, 2, 3, 3}, {0, 0, 0, 0, 0, 0});
  f.lon_deg = {0.0, 1.0};
  const ErrorGrid g = pair_error_grid(f, f, true);
  CHECK(g.nt == 3);
  CHECK(g.dt_s == 3600.0);
  CHECK(g.dx_m == Approx(111194.9).epsilon(1e-5));  // 1 degree at the equator, R = 6371 km
  CHECK(g.u[0] == 0.0);
  const ForecastGrid uneven = small_grid({0, 3600, 9000}, {1, 1, 2, 2, 3, 3}, {0, 0, 0, 0, 0, 0});
  CHECK_THROWS_WITH(pair_error_grid(uneven, uneven, true), Catch::Contains("evenly spaced common times"));
  CHECK_NOTHROW(pair_error_grid(uneven, uneven, false));
}

TEST_CASE("calibration errors name the pair and its files", "[uncertainty][pairs][files][errors]") {
  REQUIRE_DATA();
  CalibrationConfig c;
  c.pairs = pairs("pair", 2);
  SECTION("a pair without common times") {
    c.pairs[1].forecast = {file("pair1_forecast.nc")};  // 2024-05-21 00-24Z; the analysis from 16Z on the 22nd
    c.pairs[1].analysis = {file("analysis_no_common.nc")};
    const ConfigError x = config_error([&] { calibrate_from_pairs(c, {}, "mission.yaml"); });
    CHECK(x.key() == "uncertainty.calibration.pairs[1]");
    CHECK_THAT(x.what(), Catch::Contains("pair1_forecast.nc and the analysis") &&
                             Catch::Contains("analysis_no_common.nc share no time"));
  }
  SECTION("a pair on two grids") {
    c.pairs[0].analysis = {file("member_bad_grid.nc")};
    const ConfigError x = config_error([&] { calibrate_from_pairs(c, {}, "mission.yaml"); });
    CHECK(x.key() == "uncertainty.calibration.pairs[0]");
    CHECK_THAT(x.what(), Catch::Contains("are not on the same grid: latitudes differ"));
  }
  SECTION("an analysis that is not a forecast") {
    c.pairs[0].analysis = {file("not_a_forecast.nc")};
    const ConfigError x = config_error([&] { calibrate_from_pairs(c, {}, "mission.yaml"); });
    CHECK(x.key() == "uncertainty.calibration.pairs[0].analysis");
    CHECK_THAT(x.what(), Catch::Contains("not_a_forecast.nc"));
  }
  SECTION("coverage outside (0, 1)") {
    for (double q : {0.0, 1.0, 95.0, -0.5}) {
      c.coverage = q;
      const ConfigError x = config_error([&] { calibrate_from_pairs(c, {}, "mission.yaml"); });
      CHECK(x.key() == "uncertainty.calibration.coverage");
    }
  }
  SECTION("no pairs") {
    c.pairs.clear();
    CHECK(config_error([&] { calibrate_from_pairs(c, {}, "mission.yaml"); }).key() == "uncertainty.calibration.pairs");
  }
}

// --- the mission keys ------------------------------------------------------------------------------

TEST_CASE("a mission on current_mode ensemble plans with the members' envelope as its error",
          "[uncertainty][mission][files]") {
  REQUIRE_DATA();
  const MissionConfig m = parse(mission_yaml(kEnsemble8));
  CHECK(m.data_uncertainty.source == DataUncertaintyConfig::Source::ensemble);
  CHECK(m.data_uncertainty.ensemble.members.size() == 8);
  CHECK(m.errors.current_mode == ErrorMode::forecast);
  CHECK(m.errors.current_u == 1.0);
  CHECK(m.errors.current_v == 1.0);
  const PlanningProblem p = make_problem(m);
  const BoundsDerivation& d = p.uncertainty.derivation();
  CHECK(d.kind == "ensemble");
  CHECK(d.sources == 8);
  CHECK(p.uncertainty.describe().find("uncertainty from an ensemble of 8 members") != std::string::npos);
  // The field carries the half-width as its error.
  Vec2 vel, err;
  REQUIRE(p.field->velocity_and_error(0.0, 0.0, 0.0, vel, err) == FieldStatus::ok);
  CHECK(err.norm() > 0.0);
  CHECK(err.norm() < 0.5);
  // current multiplies the half-width (an inflation for a small ensemble), current_v overrides it.
  const MissionConfig scaled = parse(mission_yaml(
      "{ current_mode: ensemble, current: 1.5, current_v: 2, ensemble: { members: [member01.nc, member02.nc] } }"));
  CHECK(scaled.errors.current_u == 1.5);
  CHECK(scaled.errors.current_v == 2.0);
  CHECK(make_problem(scaled).uncertainty.describe().rfind("current u +-1.5, v +-2 (x forecast error)", 0) == 0);
  // Without the members the same mission has no error at all.
  const MissionConfig plain = parse(mission_yaml("{ current: 0.1, current_mode: absolute }"));
  REQUIRE(make_problem(plain).field->velocity_and_error(0.0, 0.0, 0.0, vel, err) == FieldStatus::ok);
  CHECK(err.norm() == 0.0);
  // A snapshot of the same files carries the derivation too (a mission under way).
  const ForecastSnapshot s = make_forecast_snapshot(m, m.field.forecast.files, 3600.0);
  CHECK(s.derived_uncertainty.kind == "ensemble");
  CHECK(make_problem(m, s).uncertainty.derivation().kind == "ensemble");
}

TEST_CASE("a mission on current_mode calibrated gets absolute bounds from its pairs", "[uncertainty][mission][files]") {
  REQUIRE_DATA();
  const MissionConfig m = parse(mission_yaml(kCalibrated));
  const BoundsDerivation& d = m.data_uncertainty.derived;
  CHECK(m.errors.current_mode == ErrorMode::absolute);
  CHECK(m.errors.current_u == d.u_mps);
  CHECK(m.errors.current_v == d.v_mps);
  // Over the mission's box only: fewer samples than the whole files give.
  CHECK(d.samples > 1000);
  CHECK(d.samples < expected()["calibration"]["samples"].get<std::size_t>());
  CHECK(d.u_mps == Approx(0.196).margin(0.01));  // 1.96 sigma of N(0, 0.1)
  CHECK(d.holdout_pairs == 2);
  const PlanningProblem p = mission_settings(m);
  CHECK(p.uncertainty.derivation().kind == "calibrated");
  CHECK(p.uncertainty.describe().find("uncertainty calibrated from 3 pairs (") != std::string::npos);
  CHECK(p.uncertainty.describe().find(" at 95.0 % (in-sample coverage u ") != std::string::npos);
}

TEST_CASE("the data-derived uncertainty keys are checked strictly", "[uncertainty][mission][errors]") {
  REQUIRE_DATA();
  const auto error = [&](const std::string& unc, const std::string& key, const std::string& reason,
                         const std::string& field_extra = "") {
    const ConfigError x = config_error([&] { parse(mission_yaml(unc, field_extra)); });
    INFO(x.what());
    CHECK(x.key() == key);
    CHECK_THAT(x.what(), Catch::Contains(reason));
  };
  error("{ current_mode: ensemble }", "uncertainty.ensemble", "required key is missing");
  error("{ current_mode: ensemble, ensemble: { members: [] } }", "uncertainty.ensemble.members",
        "must be a non-empty list of member files");
  error("{ current_mode: ensemble, ensemble: { members: [member01.nc], statistic: max } }",
        "uncertainty.ensemble.statistic", "must be envelope or quantile (got 'max')");
  error("{ current_mode: ensemble, ensemble: { members: [member01.nc], quantile: 0.9 } }",
        "uncertainty.ensemble.quantile", "only means something with statistic: quantile");
  error("{ current_mode: ensemble, ensemble: { members: [member01.nc], statistic: quantile, quantile: 90 } }",
        "uncertainty.ensemble.quantile", "must lie in (0, 1]");
  error("{ current_mode: ensemble, ensemble: { members: [member01.nc], colour: red } }",
        "uncertainty.ensemble.colour", "unknown key");
  error("{ current_mode: calibrated, current_u: 0.1, calibration: { pairs: [{forecast: pair1_forecast.nc, "
        "analysis: pair1_analysis.nc}] } }",
        "uncertainty.current_u", "is derived from the forecast/analysis pairs with current_mode calibrated; remove it");
  error("{ current_mode: ensemble, current: 20, ensemble: { members: [member01.nc] } }", "uncertainty.current",
        "20 standard deviations of the forecast's error is no box");
  error("{ current_mode: ensemble, ensemble: { members: [member01.nc] } }", "uncertainty.current_mode",
        "drop field.u_err_var and field.v_err_var", "  u_err_var: ue\n  v_err_var: ve\n");
  error("{ current_mode: absolute, current: 0.1, ensemble: { members: [member01.nc] } }", "uncertainty.ensemble",
        "only means something with current_mode: ensemble");
  error("{ current_mode: calibrated }", "uncertainty.calibration", "required key is missing");
  error("{ current_mode: calibrated, calibration: { pairs: [] } }", "uncertainty.calibration.pairs",
        "must be a non-empty list of {forecast: FILE, analysis: FILE} pairs");
  error("{ current_mode: calibrated, calibration: { pairs: [{forecast: pair1_forecast.nc}] } }",
        "uncertainty.calibration.pairs[0].analysis", "required key is missing");
  error("{ current_mode: calibrated, calibration: { pairs: [{forecast: a.nc, analysis: b.nc, truth: c.nc}] } }",
        "uncertainty.calibration.pairs[0].truth", "unknown key (a pair is {forecast, analysis})");
  error("{ current_mode: calibrated, calibration: { coverage: 95, pairs: [{forecast: pair1_forecast.nc, "
        "analysis: pair1_analysis.nc}] } }",
        "uncertainty.calibration.coverage", "must lie in (0, 1) (the fraction of errors the bound covers: 0.95) (got 95); 0.95 for 95 %?");
  error("{ current_mode: calibrated, calibration: { coverage: 1, pairs: [{forecast: pair1_forecast.nc, "
        "analysis: pair1_analysis.nc}] } }",
        "uncertainty.calibration.coverage", "must lie in (0, 1)");
  // The files are read when the mission is parsed: their errors name the mission and the key.
  error("{ current_mode: calibrated, calibration: { pairs: [{forecast: pair1_forecast.nc, "
        "analysis: analysis_no_common.nc}] } }",
        "uncertainty.calibration.pairs[0]", "share no time");
  error("{ current_mode: calibrated, calibration: { pairs: [{forecast: pair1_forecast.nc, "
        "analysis: missing.nc}] } }",
        "uncertainty.calibration.pairs[0].analysis", "missing.nc");
  // ... and an ensemble's when the forecast is read.
  const MissionConfig m = parse(mission_yaml("{ current_mode: ensemble, ensemble: { members: [member01.nc, "
                                             "not_a_forecast.nc] } }"));
  const ConfigError x = config_error([&] { make_problem(m); });
  CHECK(x.file() == (data_dir() / "mission.yaml").string());
  CHECK(x.key() == "uncertainty.ensemble.members[1]");
  CHECK_THAT(x.what(), Catch::Contains("not_a_forecast.nc"));
}

TEST_CASE("a mission calibrates on an error model with a window", "[uncertainty][mission][files][model]") {
  REQUIRE_DATA();
  const std::string model =
      "{ current_mode: calibrated, calibration: { coverage: 0.95, method: conformal, window: { length_km: 20, "
      "time_h: 6 }, error_model: { rms: 0.05, length_scale_km: 10, time_scale_h: 6, realisations: 4, holdout: 2, "
      "seed: 3 } } }";
  const MissionConfig m = parse(mission_yaml(model));
  const BoundsDerivation& d = m.data_uncertainty.derived;
  INFO(d.text);
  CHECK(m.errors.current_mode == ErrorMode::absolute);
  CHECK(m.errors.current_u == d.u_mps);
  CHECK(d.sources == 4);
  CHECK(d.holdout_pairs == 2);
  // Averaged along 20 km in 6 h, a 10 km / 6 h error is smaller than at a point (1.96 sigma).
  CHECK(d.u_mps < 1.96 * 0.05);
  CHECK(d.u_mps > 0.3 * 0.05);
  CHECK_THAT(d.text, Catch::Contains("4 error-model fields (sigma 0.050 m/s, L 10 km, T 6 h, seed 3)") &&
                         Catch::Contains("conformal quantile of the error averaged along tracks of 20 km in 6 h"));
  // Per point the bound is about 1.96 sigma.
  const MissionConfig p = parse(mission_yaml(
      "{ current_mode: calibrated, calibration: { error_model: { rms: 0.05, length_scale_km: 10, time_scale_h: 6, "
      "realisations: 8 } } }"));
  CHECK(p.errors.current_u == Approx(1.96 * 0.05).epsilon(0.15));
  // Parsed again, the same mission gets the same bounds (kept, not recomputed differently).
  CHECK(parse(mission_yaml(model)).errors.current_u == m.errors.current_u);
}

TEST_CASE("the calibration window, method and error model keys are checked strictly",
          "[uncertainty][mission][errors][window]") {
  REQUIRE_DATA();
  const std::string pair = "pairs: [{forecast: pair1_forecast.nc, analysis: pair1_analysis.nc}]";
  const auto error = [&](const std::string& calibration, const std::string& key, const std::string& reason) {
    const ConfigError x =
        config_error([&] { parse(mission_yaml("{ current_mode: calibrated, calibration: " + calibration + " }")); });
    INFO(x.what());
    CHECK(x.file() == (data_dir() / "mission.yaml").string());
    CHECK(x.key() == key);
    CHECK_THAT(x.what(), Catch::Contains(reason));
  };
  error("{ " + pair + ", window: { length_km: 10, time_h: 2, depth_m: 5 } }", "uncertainty.calibration.window.depth_m",
        "unknown key");
  error("{ " + pair + ", window: { length_km: -1, time_h: 2 } }", "uncertainty.calibration.window.length_km",
        "must be >= 0");
  error("{ " + pair + ", window: { length_km: 10 } }", "uncertainty.calibration.window.time_h", "required key is missing");
  error("{ " + pair + ", window: 10 }", "uncertainty.calibration.window", "must be {length_km: L, time_h: T}");
  error("{ " + pair + ", method: median }", "uncertainty.calibration.method", "must be linear");
  error("{ " + pair + ", window: { length_km: 500, time_h: 1 } }", "uncertainty.calibration.window",
        "points eastward, the grid has");
  error("{ coverage: 0.95 }", "uncertainty.calibration", "needs pairs");
  error("{ " + pair + ", error_model: { rms: 0.1, length_scale_km: 10, time_scale_h: 6 } }", "uncertainty.calibration",
        "not both");
  error("{ error_model: { rms: 0.1, length_scale_km: 10, time_scale_h: 6 }, holdout: [] }",
        "uncertainty.calibration.holdout", "only means something with pairs");
  error("{ error_model: { rms: 10, length_scale_km: 10, time_scale_h: 6 } }", "uncertainty.calibration.error_model.rms",
        "given in cm/s?");
  error("{ error_model: { rms: 0.1, time_scale_h: 6 } }", "uncertainty.calibration.error_model.length_scale_km",
        "required key is missing");
  error("{ error_model: { rms: 0.1, length_scale_km: 10, time_scale_h: 0 } }",
        "uncertainty.calibration.error_model.time_scale_h", "must be > 0");
  error("{ error_model: { rms: 0.1, length_scale_km: 10, time_scale_h: 6, realisations: 2.5 } }",
        "uncertainty.calibration.error_model.realisations", "whole number");
  error("{ error_model: { rms: 0.1, length_scale_km: 10, time_scale_h: 6, sigma: 1 } }",
        "uncertainty.calibration.error_model.sigma", "unknown key");
  // Too few windows for a conformal 99.9 % bound.
  error("{ error_model: { rms: 0.1, length_scale_km: 10, time_scale_h: 6, realisations: 1 }, coverage: 0.9999, "
        "method: conformal, window: { length_km: 20, time_h: 40 } }",
        "uncertainty.calibration.method", "too few");
}

TEST_CASE("current_mode ensemble or calibrated needs a forecast mission", "[uncertainty][mission][errors]") {
  const std::string yaml =
      "field: { kind: uniform, u: 0.1, v: 0 }\n"
      "vehicle: { speed: 0.5 }\n"
      "uncertainty: { current_mode: ensemble, ensemble: { members: [m.nc] } }\n"
      "domain: { x: [0, 10], y: [0, 10] }\n"
      "graph: { spacing: 1 }\n"
      "mission: { start: [1, 1], goal: [9, 9] }\n";
  const ConfigError x = config_error([&] { parse_mission_config(yaml, "planar.yaml"); });
  CHECK(x.key() == "uncertainty.current_mode");
  CHECK_THAT(x.what(), Catch::Contains("ensemble needs a forecast mission (field.kind forecast)"));
}

TEST_CASE("docs/config.md documents the data-derived uncertainty keys", "[uncertainty][docs]") {
  std::ifstream in(fs::path(MEANDER_SOURCE_DIR) / "docs" / "config.md");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"uncertainty.ensemble", "uncertainty.ensemble.members", "uncertainty.ensemble.statistic",
                          "uncertainty.ensemble.quantile", "uncertainty.calibration",
                          "uncertainty.calibration.pairs", "uncertainty.calibration.coverage",
                          "uncertainty.calibration.holdout", "uncertainty.calibration.window",
                          "uncertainty.calibration.method", "uncertainty.calibration.error_model"}) {
    INFO(key);
    CHECK(text.find(std::string("`") + key + "`") != std::string::npos);
  }
  CHECK(fs::exists(fs::path(MEANDER_SOURCE_DIR) / "docs" / "uncertainty.md"));
}
