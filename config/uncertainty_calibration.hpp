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
#include <string>
#include <vector>

namespace meander {

struct ForecastReadOptions;  // config/netcdf_forecast.hpp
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

/// `uncertainty.calibration`.
struct CalibrationConfig {
  std::vector<ForecastPairConfig> pairs;    ///< `pairs`, at least one
  std::vector<ForecastPairConfig> holdout;  ///< `holdout`: checked against, not calibrated on
  double coverage = 0.95;                   ///< `coverage`, in (0, 1)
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
struct PairErrors {
  std::vector<double> u, v;
  std::size_t common_times = 0;
};
PairErrors pair_errors(const ForecastGrid& forecast, const ForecastGrid& analysis);

/// Bounds from errors: current_u = error_quantile(e_u, coverage), likewise v, with their
/// in-sample coverage (derivation kind "calibrated"; `sources` and `text` left to the caller).
BoundsDerivation bounds_from_errors(const std::vector<double>& e_u, const std::vector<double>& e_v,
                                    double coverage);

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
PairErrors read_pair_errors(const std::vector<ForecastPairConfig>& pairs, const ForecastReadOptions& o,
                            const std::string& mission_file);

/// uncertainty.current_mode calibrated: the pairs' errors over `o`, bounds at `c.coverage`,
/// their in-sample coverage and, with c.holdout, their coverage on the held-out pairs.
/// Throws as read_pair_errors, and ConfigError (key uncertainty.calibration.pairs) when the
/// pairs share no sea point.
BoundsDerivation calibrate_from_pairs(const CalibrationConfig& c, const ForecastReadOptions& o,
                                      const std::string& mission_file);

/// The parser's hook (end of parse_mission_node): a mission on current_mode calibrated gets
/// calibrate_from_pairs over mission_box_options(m) in m.errors (absolute, m/s) and
/// m.data_uncertainty.derived; any other mission is left alone.
void finish_data_uncertainty(MissionConfig& m);

}  // namespace meander
