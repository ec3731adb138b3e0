#pragma once
/// The operating domain Q of the robust planner (equations (1)-(3), section III.D of the paper):
/// current components u, v and vehicle speed through water, each with an error bound.

#include "enum_names.hpp"
#include "geometry.hpp"

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace meander {

/// How an error bound is expressed.
enum class ErrorMode : unsigned char {
  relative,  ///< a fraction of the local value: du = sigma * |u|, dV = sigma * V
  absolute,  ///< in velocity units: du = sigma
  forecast,  ///< currents only: sigma times the forecast's own error standard deviation at the
             ///< point and time (CurrentField::velocity_and_error), du = sigma * err_u(x, t)
};
/// "relative", "absolute" or "forecast": the values of the mission file's `current_mode` and
/// `speed_mode` keys, and what route.json writes.
const char* to_string(ErrorMode m) noexcept;
template <>
std::optional<ErrorMode> from_string<ErrorMode>(std::string_view text) noexcept;

/// Error bounds ("error variances" in the paper's words) of the three uncertain parameters.
/// All values are >= 0; zero means the parameter is known exactly.
struct ErrorBounds {
  double current_u = 0.0;  ///< bound on u (fraction or velocity units, per `current_mode`)
  double current_v = 0.0;  ///< bound on v
  ErrorMode current_mode = ErrorMode::relative;
  double speed = 0.0;      ///< bound on vehicle speed through water (fraction or velocity units)
  ErrorMode speed_mode = ErrorMode::relative;
};

/// Where bounds derived from data came from (`uncertainty.current_mode` ensemble or calibrated,
/// docs/uncertainty.md). For summaries and route.json only: the search never reads it. `kind`
/// empty: the mission gave its bounds itself.
struct BoundsDerivation {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string kind;         ///< "ensemble" or "calibrated"; empty: none
  std::string statistic;    ///< "envelope" or "quantile"
  /// The quantile across the members (ensemble quantile), or the coverage target (calibrated);
  /// 1 for the envelope.
  double level = 0.0;
  std::size_t sources = 0;  ///< ensemble members, or calibration pairs
  /// Calibrated: error samples per component (sea points x common times over the pairs).
  /// Ensemble: the (point, time) samples that got a half-width.
  std::size_t samples = 0;
  /// Calibrated: the bounds current_u, current_v (m/s). Ensemble: the median half-width.
  double u_mps = kNaN, v_mps = kNaN;
  double u_max_mps = kNaN, v_max_mps = kNaN;  ///< ensemble: the largest half-width
  /// Calibrated: the fraction of the calibration samples inside the bound, per component and
  /// both at once (in-sample: the target to within 1/samples).
  double coverage_u = kNaN, coverage_v = kNaN, coverage_both = kNaN;
  std::size_t holdout_pairs = 0, holdout_samples = 0;  ///< calibrated: held-out pairs given
  /// Calibrated with held-out pairs: the same fractions on their errors (out of sample).
  double holdout_coverage_u = kNaN, holdout_coverage_v = kNaN, holdout_coverage_both = kNaN;
  std::size_t land_points = 0;  ///< ensemble: sea points of the forecast missing in a member (made land)
  std::string text;         ///< one line for summaries ("calibrated from 3 pairs ...")
};

/// A point of Q in normalised coordinates: each component in [-1, 1], -1/+1 being the lower/upper
/// bound of that parameter and 0 its nominal value. The corners of Q have all components +-1.
struct ParameterPoint {
  double s_u = 0.0;
  double s_v = 0.0;
  double s_speed = 0.0;
};

/// One parameter set turned into the affine perturbation applied to the nominal values:
/// u' = u + a_u |u| + b_u + e_u err_u, v' = v + a_v |v| + b_v + e_v err_v,
/// V' = V * speed_factor + speed_offset, where err is the forecast's error standard deviation.
struct Perturbation {
  double a_u = 0.0, b_u = 0.0, e_u = 0.0;
  double a_v = 0.0, b_v = 0.0, e_v = 0.0;
  double speed_factor = 1.0, speed_offset = 0.0;

  Vec2 current(const Vec2& c) const noexcept {
    return {c.x() + a_u * std::abs(c.x()) + b_u, c.y() + a_v * std::abs(c.y()) + b_v};
  }
  Vec2 current(const Vec2& c, const Vec2& err) const noexcept {
    return {c.x() + a_u * std::abs(c.x()) + b_u + e_u * err.x(),
            c.y() + a_v * std::abs(c.y()) + b_v + e_v * err.y()};
  }
  /// True when the perturbation needs the forecast's error at each sample.
  bool uses_forecast_error() const noexcept { return e_u != 0.0 || e_v != 0.0; }
  double speed(double nominal) const noexcept { return nominal * speed_factor + speed_offset; }
  bool is_nominal() const noexcept {
    return a_u == 0.0 && b_u == 0.0 && e_u == 0.0 && a_v == 0.0 && b_v == 0.0 && e_v == 0.0 &&
           speed_factor == 1.0 && speed_offset == 0.0;
  }
};

/// The set of parameter combinations every robust edge is costed with: the eight corners of Q
/// plus optional interior points. Combinations that coincide (a zero bound makes its +- corners
/// equal) are evaluated once, so zero error everywhere leaves the single nominal set and the
/// robust searches reduce exactly to their nominal forms.
class UncertaintyModel {
 public:
  /// The nominal model: one parameter set, no perturbation.
  UncertaintyModel();
  /// Throws std::invalid_argument for negative or non-finite bounds, relative speed bounds >= 1,
  /// or interior points outside [-1, 1]^3.
  UncertaintyModel(const ErrorBounds& bounds, const std::vector<ParameterPoint>& interior_points);

  const ErrorBounds& bounds() const noexcept { return bounds_; }
  /// Distinct perturbations, corners first (nominal model: exactly one, the identity).
  const std::vector<Perturbation>& sets() const noexcept { return sets_; }
  bool is_nominal() const noexcept { return sets_.size() == 1 && sets_[0].is_nominal(); }

  /// The largest vehicle speed any set can give for nominal speed `speed`.
  double max_speed(double speed) const noexcept;
  /// The smallest vehicle speed any set can give.
  double min_speed(double speed) const noexcept;
  /// An upper bound of |c'| over all sets when |c| <= `current_bound` and the forecast error
  /// |err| <= `error_bound`.
  double max_current(double current_bound, double error_bound = 0.0) const noexcept;

  std::string describe() const;

  /// Where the bounds came from when derived from data (describe() appends its text).
  const BoundsDerivation& derivation() const noexcept { return derivation_; }
  void set_derivation(BoundsDerivation d) { derivation_ = std::move(d); }

 private:
  ErrorBounds bounds_;
  std::vector<Perturbation> sets_;
  BoundsDerivation derivation_;
};

}  // namespace meander
