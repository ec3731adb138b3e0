#pragma once
/// The interface every ocean-current model implements: analytic test functions, gridded forecasts.

#include "enum_names.hpp"
#include "geometry.hpp"

#include <optional>
#include <string>

namespace meander {

/// Outcome of one current-model evaluation. Anything but `ok` makes an edge through the point
/// infeasible: a planner never extrapolates silently.
enum class FieldStatus : unsigned char {
  ok,             ///< velocity is valid
  outside_space,  ///< the point lies outside the field's spatial coverage
  outside_time,   ///< the time lies outside the field's temporal coverage
  land,           ///< the point is land or missing data
};
/// The snake_case name: "ok", "outside_space", "outside_time" or "land".
const char* to_string(FieldStatus s) noexcept;
template <>
std::optional<FieldStatus> from_string<FieldStatus>(std::string_view text) noexcept;

/// Spatial velocity gradient in planning-frame units (1/time): du/dx, du/dy, dv/dx, dv/dy.
struct FlowGradient {
  double u_x = 0.0;
  double u_y = 0.0;
  double v_x = 0.0;
  double v_y = 0.0;
};

/// The depth band a glider's saw-tooth dives sweep, metres positive down:
/// 0 <= top_m <= bottom_m (top_m == bottom_m selects a single depth).
struct DepthBand {
  double top_m = 0.0;
  double bottom_m = 0.0;
};

/// "0-15 m", or "20 m" for a single depth.
std::string depth_band_text(const DepthBand& b);

/// A time-varying 2-D current field c(x, y, t) = (u, v).
///
/// Contract:
/// - Units are the planning frame's: position in length units, time in time units, velocity in
///   length per time (dimensionless for the benchmark, m and s for real missions).
/// - Implementations are immutable after construction and every const member is safe to call
///   from many threads at once.
/// - `velocity` never throws; anything it cannot answer is a status.
class CurrentField {
 public:
  virtual ~CurrentField() = default;

  /// Velocity at (x, y) and time t, written to `out` only when the result is `ok`.
  virtual FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept = 0;

  /// Velocity and the forecast's error standard deviation of each component (velocity units),
  /// for robust planning with `ErrorMode::forecast`. Fields without error information (the
  /// default) report zero error.
  virtual FieldStatus velocity_and_error(double x, double y, double t, Vec2& vel,
                                         Vec2& err) const noexcept {
    err = Vec2::Zero();
    return velocity(x, y, t, vel);
  }

  /// An upper bound of |err| over the coverage (velocity units); 0 without error information.
  virtual double max_error_speed() const noexcept { return 0.0; }

  /// Velocity and its spatial gradient. The default uses central differences with step
  /// `gradient_step()` (five velocity evaluations); analytic fields override it.
  /// `evaluations` is incremented by the number of current-model evaluations made.
  virtual FieldStatus velocity_gradient(double x, double y, double t, Vec2& vel, FlowGradient& grad,
                                        unsigned long long& evaluations) const noexcept;

  /// An upper bound of |c| over the field's whole coverage (length per time). Used by the
  /// admissible A* heuristic, so it must never be an underestimate.
  virtual double max_speed() const noexcept = 0;

  /// The time over which the field changes appreciably (time units; +inf when steady). Robust
  /// costing spaces additional start times as a fraction of it (equation (5) of the paper).
  virtual double time_scale() const noexcept = 0;

  /// Exact clearance: true when the straight planning-frame segment a -> b (length units) does
  /// not enter the interior of any cell where the field would answer `land`, false when it does
  /// (or, for fields that cannot vouch for a segment, e.g. one leaving their coverage, false).
  /// Touching a land cell's boundary without entering its interior is clear. Sampling the
  /// field along the segment (wfunc's RK4 stages) can miss a corner of land between samples;
  /// this cannot. The default, for fields without land (the analytic ones), is always clear.
  /// EdgeCostModel makes an edge infeasible in every profile whose field says it is not clear.
  virtual bool segment_clear(const Vec2& a, const Vec2& b) const noexcept {
    (void)a;
    (void)b;
    return true;
  }

  /// Finite-difference step used by the default gradient (length units).
  virtual double gradient_step() const noexcept { return 1e-4; }

  /// One-line human description for logs and reports.
  virtual std::string describe() const = 0;
  /// The depth band the field's currents are averaged over (a dive profile), for operator
  /// outputs; nullopt for a field without depth (the analytic ones).
  virtual std::optional<DepthBand> depth_band() const noexcept { return std::nullopt; }
};

}  // namespace meander
