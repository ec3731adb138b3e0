#pragma once
/// Uncertainty from data, not guesses (issue 13; docs/uncertainty.md). Two ways to build the
/// robust box Q's current bounds from forecast files instead of a number in the mission:
///
/// - ensemble (`uncertainty.current_mode: ensemble`): per point (lon, lat, depth, time) and
///   component, the half-width of the members' spread about the planning forecast
///   (`field.files`): the envelope max_k |member_k - forecast| or a quantile across the members
///   of |member_k - forecast|. It becomes the grid's error (ForecastGrid::u_err_mps/v_err_mps),
///   planned with the `forecast` error machinery at sigma 1, so nothing in the search changes.
/// - calibrated (`uncertainty.current_mode: calibrated`): past forecast/analysis pairs read over
///   the mission's box and depths; per component the `coverage`-quantile of |forecast -
///   analysis| over every common sea point and time becomes an absolute bound (m/s).
///
/// The numerical core is pure (no files): envelope_half_width, quantile_half_width,
/// empirical_quantile, error_quantile, coverage_fraction, pair_errors. The file layer reads
/// with read_forecast_series (config/netcdf_forecast.hpp) and throws ConfigError naming the
/// mission file, the key (`uncertainty.ensemble.members[2]`) and the file. Part of
/// meander_forecast: no YAML (the keys are parsed in config/mission_config.cpp).

#include "domain/forecast_grid.hpp"
#include "domain/uncertainty.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meander {

struct ForecastReadOptions;  // config/netcdf_forecast.hpp
class GeoMapping;            // domain/geo_mapping.hpp
struct MissionConfig;        // config/mission_config.hpp

/// `uncertainty.ensemble`.
struct EnsembleConfig {
  enum class Statistic { envelope, quantile };
  /// The members, each one file or a series of files (resolved paths), in the order given.
  std::vector<std::vector<std::string>> members;
  Statistic statistic = Statistic::envelope;  ///< `statistic`
  double quantile = 0.9;                      ///< `quantile`, statistic quantile only, in (0, 1]
};

/// One `forecast`/`analysis` pair of `uncertainty.calibration.pairs` (or `holdout`).
struct ForecastPairConfig {
  std::vector<std::string> forecast;  ///< resolved paths (one file or a series)
  std::vector<std::string> analysis;
  std::string key;  ///< where it was given: "uncertainty.calibration.pairs[1]"
};

/// `uncertainty.calibration.window`: calibrate on the error averaged along a track of
/// `length_m` flown in `time_s` (the error a route meets), not on the error at a point. Zero
/// length and time: per point, as without a window.
struct CalibrationWindow {
  double length_m = 0.0;  ///< `length_km` x 1000, >= 0
  double time_s = 0.0;    ///< `time_h` x 3600, >= 0
  bool enabled() const noexcept { return length_m > 0.0 || time_s > 0.0; }
};

/// `uncertainty.calibration.method`: which quantile of the n errors is the bound.
enum class QuantileMethod {
  linear,     ///< type 7 (numpy's default): in sample, the target to within 1/n
  conformal,  ///< split conformal: the ceil((n + 1) q)-th smallest; >= q of a new exchangeable error
};
const char* to_string(QuantileMethod m) noexcept;

/// `uncertainty.calibration.error_model`: calibrate on errors drawn from a stated random error
/// model (domain/error_field.hpp, the truth model of `meander evaluate`) on the forecast's own
/// grid instead of on pair files: `realisations` fields e_k = RandomErrorField(sigma, L, T,
/// seed derived from `seed` and k), sampled at the forecast's sea points (top level) and times,
/// stand in for forecast - analysis.
struct ErrorModelConfig {
  double rms = 0.0;               ///< sigma per component, m/s, > 0
  double length_scale_m = 0.0;    ///< `length_scale_km` x 1000, > 0
  double time_scale_s = 0.0;      ///< `time_scale_h` x 3600, > 0
  int realisations = 10;          ///< calibration fields, 1-1000
  int holdout = 0;                ///< further fields checked against (not calibrated on), 0-1000
  std::uint64_t seed = 1;         ///< 0-2147483647
  bool divergence_free = false;
};

/// `uncertainty.calibration`.
struct CalibrationConfig {
  std::vector<ForecastPairConfig> pairs;    ///< `pairs`, at least one (or error_model)
  std::vector<ForecastPairConfig> holdout;  ///< `holdout`: checked against, not calibrated on
  double coverage = 0.95;                   ///< `coverage`, in (0, 1)
  CalibrationWindow window;                 ///< `window`: none by default (per point)
  QuantileMethod method = QuantileMethod::linear;  ///< `method`
  std::optional<ErrorModelConfig> error_model;     ///< `error_model` instead of `pairs`
};

/// The data-derived modes of a mission (MissionConfig::data_uncertainty).
struct DataUncertaintyConfig {
  enum class Source { none, ensemble, calibrated };
  Source source = Source::none;
  EnsembleConfig ensemble;        ///< source ensemble
  CalibrationConfig calibration;  ///< source calibrated
  /// source calibrated: what the parser derived (the bounds are in MissionConfig::errors).
  BoundsDerivation derived;
};

/// "envelope" or "quantile".
const char* to_string(EnsembleConfig::Statistic s) noexcept;

// --- the numerical core (pure) ----------------------------------------------------------------

/// The q-quantile of `values` (q in [0, 1]) by Hyndman and Fan's type 7, numpy's default
/// ("linear"): sorted x, h = (n - 1) q, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
/// NaN values are not allowed. Throws std::invalid_argument for an empty list, a NaN value or q
/// outside [0, 1].
double empirical_quantile(std::vector<double> values, double q);

/// The q-quantile (type 7) of |errors|: the bound a fraction q of the errors lies within.
double error_quantile(const std::vector<double>& errors, double q);

/// Error samples per component (forecast - analysis, or averaged along windows).
struct PairErrors {
  std::vector<double> u, v;
  std::size_t common_times = 0;
};

/// The split-conformal q-quantile of `values`: the k-th smallest with k = ceil((n + 1) q) (Vovk;
/// Lei et al. 2018). For n exchangeable values and one more, the new one is at or below it with
/// probability >= q. Throws std::invalid_argument for an empty list, a NaN, q outside (0, 1), or
/// k > n (too few values for q: n must be at least ceil(q / (1 - q))).
double conformal_quantile(std::vector<double> values, double q);

/// The bound of |errors| by `method` (error_quantile, or conformal_quantile of |errors|).
double error_quantile(const std::vector<double>& errors, double q, QuantileMethod method);

/// Errors on a regular grid (forecast - analysis, or a model's), NaN where missing (land, a gap):
/// index ((t nz + z) ny + y) nx + x, spacings in metres and seconds.
struct ErrorGrid {
  std::size_t nt = 0, nz = 0, ny = 0, nx = 0;
  double dx_m = 0.0, dy_m = 0.0, dt_s = 0.0;
  std::vector<double> u, v;
  std::size_t index(std::size_t t, std::size_t z, std::size_t y, std::size_t x) const noexcept {
    return ((t * nz + z) * ny + y) * nx + x;
  }
};

/// The grid points a window spans: round(L / dx) + 1 eastward, round(L / dy) + 1 northward,
/// round(T / dt) + 1 in time (1 each without a window; a zero spacing counts as 1 point).
struct WindowCells {
  std::size_t east = 1, north = 1, time = 1;
};
WindowCells window_cells(const ErrorGrid& g, const CalibrationWindow& w);

/// The errors a route meets: the mean of e along every straight track of the window's length
/// flown in the window's time, eastward and northward from every grid point and time at every
/// depth. A track of n space and m time points visits k = max(n, m) points, the j-th at
/// space offset round(j (n - 1) / (k - 1)) and time offset round(j (m - 1) / (k - 1)) (a line in
/// space-time). Tracks that leave the grid or touch a missing value are dropped; u and v are
/// averaged along the same track. No window: the grid's own finite values. The eastward tracks
/// come first, then the northward. Throws std::invalid_argument when the window spans more
/// points than the grid has (naming the axis and both sizes).
PairErrors window_errors(const ErrorGrid& g, const CalibrationWindow& w);

/// forecast - analysis on the forecast's grid at the times the two share (within 1 s): the
/// grid form of pair_errors. Spacings from the mean longitude / latitude step (spherical Earth,
/// R = 6371 km, at the grid's middle latitude) and the mean time step. Throws
/// std::invalid_argument as pair_errors, and, with `regular`, when an axis is not evenly spaced
/// (a step more than 1 % off the mean) or the common times are not.
ErrorGrid pair_error_grid(const ForecastGrid& forecast, const ForecastGrid& analysis, bool regular);

/// The errors of a model realisation on a grid: e(x[i], y[i], t) for every plane point i
/// (x, y planar metres of the grid's (lat, lon) points, row-major ny x nx) and time, one level,
/// NaN where `sea[t * ny * nx + i]` is false. Spacings as given.
ErrorGrid model_error_grid(const ErrorModelConfig& c, std::uint64_t seed, const std::vector<double>& x,
                           const std::vector<double>& y, std::size_t ny, std::size_t nx,
                           const std::vector<double>& times, const std::vector<char>& sea, double dx_m,
                           double dy_m, double dt_s);

/// The seed of the error model's k-th field (k < realisations: calibration; then the held-out
/// ones): derive_seed(seed, k, 0, 0x63616c) (domain/evaluation.hpp), a derivation no truth of
/// `meander evaluate` uses (those have c = 0), so the two never share a field.
std::uint64_t error_model_seed(std::uint64_t seed, std::size_t k) noexcept;

/// The fraction of `errors` with |e| <= bound (NaN for an empty list).
double coverage_fraction(const std::vector<double>& errors, double bound);

/// The fraction of the pairs with |e_u| <= bound_u and |e_v| <= bound_v (the box holds both).
double joint_coverage_fraction(const std::vector<double>& e_u, const std::vector<double>& e_v,
                               double bound_u, double bound_v);

/// Per point, max_k |members[k][i] - forecast[i]| (computed in double, stored as float). NaN
/// where the forecast or any member is NaN. Throws std::invalid_argument for no members or a
/// member of another size.
std::vector<float> envelope_half_width(const std::vector<const std::vector<float>*>& members,
                                       const std::vector<float>& forecast);
std::vector<float> envelope_half_width(const std::vector<std::vector<float>>& members,
                                       const std::vector<float>& forecast);

/// Per point, the q-quantile (type 7) across the members of |members[k][i] - forecast[i]|; NaN
/// where the forecast or any member is NaN. q = 1 is the envelope. Throws as
/// envelope_half_width, and for q outside (0, 1].
std::vector<float> quantile_half_width(const std::vector<const std::vector<float>*>& members,
                                       const std::vector<float>& forecast, double q);

/// Why two grids are not the same grid (longitudes, latitudes, depths and, when `with_times`,
/// times; coordinates equal within 1e-9 relative), empty when they are.
std::string grid_difference(const ForecastGrid& a, const ForecastGrid& b, bool with_times);

/// Errors e = forecast - analysis (u and v) at every time the two share (within 1 s), depth,
/// latitude and longitude where all four velocities are finite. The grids must agree in
/// longitude, latitude and depth (std::invalid_argument with grid_difference otherwise).
PairErrors pair_errors(const ForecastGrid& forecast, const ForecastGrid& analysis);

/// Bounds from errors: current_u = error_quantile(e_u, coverage), likewise v, with their
/// in-sample coverage (derivation kind "calibrated"; `sources` and `text` left to the caller).
BoundsDerivation bounds_from_errors(const std::vector<double>& e_u, const std::vector<double>& e_v,
                                    double coverage, QuantileMethod method = QuantileMethod::linear);

// --- the file layer ---------------------------------------------------------------------------

/// uncertainty.current_mode ensemble: reads every member with the options `o` the planning
/// forecast `grid` was read with (its error variables ignored), requires each member's grid to
/// equal the forecast's (longitude, latitude, depth, time), and sets grid.u_err_mps/v_err_mps
/// to the half-width. A point where any member is missing becomes land (velocity NaN too).
/// Returns the derivation (kind "ensemble", median and largest half-widths). Throws ConfigError
/// (file `mission_file`, key `uncertainty.ensemble.members[k]`) for a member it cannot read or
/// whose grid differs, naming both files; std::invalid_argument for an empty member list.
BoundsDerivation apply_ensemble(const EnsembleConfig& e, const ForecastReadOptions& o,
                                const std::string& forecast_files, const std::string& mission_file,
                                ForecastGrid& grid);

/// The ensemble hook of read_forecast_snapshot (config/forecast_snapshot.cpp): apply_ensemble
/// for a mission on current_mode ensemble, else nothing (an empty derivation).
BoundsDerivation apply_data_uncertainty(const MissionConfig& m, const ForecastReadOptions& o,
                                        const std::vector<std::string>& forecast_files,
                                        ForecastGrid& grid);

/// The read options of a forecast mission's own files without a time window: the box (the
/// planning rectangle's outline plus the reader's margin), the depths down to the deepest dive
/// profile plus the altimeter margin, the velocity variable overrides; as
/// read_forecast_snapshot reads `field.files`.
ForecastReadOptions mission_box_options(const MissionConfig& m);

/// The errors of pairs read with `o` (analyses too: same variables, box and depths), joined.
/// Throws ConfigError (file `mission_file`, key pair.key + ".forecast"/".analysis", or
/// pair.key when the grids differ or no time is shared).
/// With a window (c.window.enabled()), each pair's errors are window_errors of its
/// pair_error_grid (regular axes required; ConfigError key uncertainty.calibration.window).
PairErrors read_pair_errors(const std::vector<ForecastPairConfig>& pairs, const ForecastReadOptions& o,
                            const std::string& mission_file, const CalibrationWindow& window = {});

/// uncertainty.current_mode calibrated: the pairs' errors over `o`, bounds at `c.coverage`,
/// their in-sample coverage and, with c.holdout, their coverage on the held-out pairs.
/// Throws as read_pair_errors, and ConfigError (key uncertainty.calibration.pairs) when the
/// pairs share no sea point.
BoundsDerivation calibrate_from_pairs(const CalibrationConfig& c, const ForecastReadOptions& o,
                                      const std::string& mission_file);

/// uncertainty.calibration.error_model: `realisations` fields of the model sampled on `grid`'s
/// sea points (top level) and times, at the planar positions `mapping` gives the grid's points,
/// windowed (c.window) and bounded at c.coverage by c.method; `holdout` more fields give the
/// held-out coverage. Throws ConfigError (file `mission_file`) for bad values, a window longer
/// than the grid, or no sample in water.
BoundsDerivation calibrate_from_error_model(const CalibrationConfig& c, const ForecastGrid& grid,
                                            const GeoMapping& mapping, const std::string& mission_file);

/// The parser's hook (end of parse_mission_node): a mission on current_mode calibrated gets
/// calibrate_from_pairs (or calibrate_from_error_model on its forecast read over the box) over
/// mission_box_options(m) in m.errors (absolute, m/s) and m.data_uncertainty.derived; any other
/// mission is left alone. The result is kept per process, keyed by the calibration keys, the
/// box and the file names: a mission parsed again (every run of a study) does not recalibrate.
void finish_data_uncertainty(MissionConfig& m);

}  // namespace meander
