#pragma once
/// A "truth" current for closed-loop evaluation (issue 13, truth model (a)): a base field (the
/// forecast the plan used) plus a seeded, stationary Gaussian random error field with a given
/// RMS and spatial and temporal decorrelation scales. docs/error_model.md has the spectrum, the
/// definitions, the bound and the measured cost.
///
/// Pure: no files, clocks or threads. Units are the planning frame's (length, time, velocity).
///
/// The error e(x, y, t) is synthesised by random Fourier features:
///   e(p, t) = sum_i A_i cos(k_i . p - omega_i t + phi_i)
/// with wavevectors k_i, frequencies omega_i, phases phi_i and amplitude vectors A_i drawn once,
/// at construction, from the spec's seed. Two variants:
///
/// - independent (default): u and v are independent, each from `modes` modes with
///   A_i = sigma sqrt(2/N) along its axis, k_i ~ N(0, I/L^2), omega_i ~ N(0, 1/T^2),
///   phi_i ~ U(0, 2 pi). Ensemble covariance, per component,
///     C_uu(dx, dy, tau) = C_vv = sigma^2 exp(-(dx^2 + dy^2) / (2 L^2)) exp(-tau^2 / (2 T^2)),
///   C_uv = 0 at every lag.
/// - divergence_free: e = (-psi_y, psi_x) for a stream function psi with the Gaussian covariance
///   (sigma L)^2 exp(-r^2 / (2 L^2)) exp(-tau^2 / (2 T^2)). `modes` modes, A_i perpendicular to
///   k_i (so div e = 0 exactly, mode by mode). Ensemble covariance:
///     C_uu = sigma^2 (1 - dy^2 / L^2) g,  C_vv = sigma^2 (1 - dx^2 / L^2) g,
///     C_uv = sigma^2 (dx dy / L^2) g,     g = exp(-r^2 / (2 L^2)) exp(-tau^2 / (2 T^2)).
///   So the longitudinal correlation (u along x) is that of the independent variant and the
///   transverse one (u along y) crosses zero at r = L: eddies of radius ~L.
///
/// In both, `component_rms` is sigma, the RMS of each component: E[u^2] = E[v^2] = sigma^2,
/// E|e|^2 = 2 sigma^2 (vector RMS sqrt(2) sigma). Every realisation (not only the ensemble) has
/// space-time mean square exactly sigma^2 per component (amplitudes fixed, and in the
/// divergence-free variant directions drawn in perpendicular pairs).
///
/// Deterministic: the modes come from splitmix64 with Marsaglia's polar method and a logarithm
/// implemented here, and e is evaluated with a cosine implemented here: IEEE + - * / sqrt only,
/// no libm, no std::normal_distribution. The same spec gives bit-identical values on every
/// platform and compiler that does not contract a * b + c into fused multiply-adds (x86-64 with
/// the project's flags does not; see docs/error_model.md).
///
/// Immutable after construction; every const member is safe to call from many threads at once.

#include "current_field.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace meander {

/// Parameters of the random error, in planning-frame units.
struct ErrorFieldSpec {
  double component_rms = 0.0;  ///< sigma: RMS of each velocity component (velocity units, > 0)
  double length_scale = 0.0;   ///< L: spatial decorrelation scale (length units, > 0)
  double time_scale = 0.0;     ///< T: temporal decorrelation scale (time units, > 0; +inf: frozen)
  std::uint64_t seed = 0;      ///< the realisation; same spec and seed, same field
  int modes = 256;             ///< N: Fourier modes per component (independent) or in all (div-free)
  bool divergence_free = false;  ///< e from a stream function (see above)

  /// Throws std::invalid_argument naming the first bad field and why: component_rms and
  /// length_scale must be finite and > 0, time_scale > 0 (finite or +inf), each with a finite
  /// reciprocal; modes in [2, 65536], even when divergence_free (directions come in pairs).
  void validate() const;
};

/// One Fourier mode: adds amplitude * cos(k . p - omega t + phase) to e (for tests and plots).
struct ErrorFieldMode {
  Vec2 k{0.0, 0.0};          ///< wavevector (1 / length)
  double omega = 0.0;        ///< angular frequency (1 / time)
  double phase = 0.0;        ///< rad, in (0, 2 pi)
  Vec2 amplitude{0.0, 0.0};  ///< velocity units
};

/// base + e. Statuses, error information, clearance and depth band are the base's.
class RandomErrorField final : public CurrentField {
 public:
  /// Throws std::invalid_argument for a null base or an invalid spec (ErrorFieldSpec::validate).
  RandomErrorField(std::shared_ptr<const CurrentField> base, const ErrorFieldSpec& spec);

  /// The base's status; where the base is ok, base + e, unless (x, y, t) lies beyond the error's
  /// coverage (|x| > coverage_x(), |y| > coverage_y(): outside_space; |t| > coverage_t():
  /// outside_time; not finite: likewise), where the phases would lose their accuracy. The
  /// coverage is 3e5 / max |k_x| etc.: about 1e5 L and 1e5 T for N = 256 (never below 5e4 over
  /// 2000 seeds; docs/error_model.md), far beyond any mission. `out` is written only when the
  /// result is ok.
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override;
  /// velocity(), with the base's error standard deviation (the forecast's own error estimate,
  /// not sigma): the truth does not know more about the forecast's error than the forecast.
  FieldStatus velocity_and_error(double x, double y, double t, Vec2& vel,
                                 Vec2& err) const noexcept override;
  double max_error_speed() const noexcept override { return base_->max_error_speed(); }
  /// The base's velocity_gradient (analytic or finite differences, its evaluations counted as it
  /// counts them) plus e's analytic gradient, computed alongside and not counted separately.
  FieldStatus velocity_gradient(double x, double y, double t, Vec2& vel, FlowGradient& grad,
                                unsigned long long& evaluations) const noexcept override;
  /// base max_speed + error_speed_bound().
  double max_speed() const noexcept override { return max_speed_; }
  /// min(base time_scale, T).
  double time_scale() const noexcept override;
  bool segment_clear(const Vec2& a, const Vec2& b) const noexcept override {
    return base_->segment_clear(a, b);
  }
  double gradient_step() const noexcept override { return base_->gradient_step(); }
  /// "<base> + random error (sigma=0.1 per component, L=20000, T=86400, seed 7, 256 modes,
  /// independent u and v)" ("divergence-free" for the other variant).
  std::string describe() const override;
  std::optional<DepthBand> depth_band() const noexcept override { return base_->depth_band(); }

  /// e(x, y, t) alone, wherever the base is (NaN, NaN beyond the error's coverage).
  Vec2 error_at(double x, double y, double t) const noexcept;
  /// e and its spatial gradient (NaN beyond the coverage).
  void error_gradient(double x, double y, double t, Vec2& e, FlowGradient& grad) const noexcept;
  /// sup |e| over the plane and all times: max |sum_i s_i A_i| over s_i in [-1, 1], i.e. the
  /// largest vertex of the zonotope of the amplitudes (exact for incommensurate modes, which
  /// random ones are), plus a relative 1e-9 for rounding. 2 sigma sqrt(N) for independent u
  /// and v, about (2 / pi) 2 sigma sqrt(N) for the divergence-free variant.
  double error_speed_bound() const noexcept { return error_bound_; }

  double coverage_x() const noexcept { return x_limit_; }
  double coverage_y() const noexcept { return y_limit_; }
  double coverage_t() const noexcept { return t_limit_; }
  const ErrorFieldSpec& spec() const noexcept { return spec_; }
  const CurrentField& base() const noexcept { return *base_; }
  /// The realisation's modes, in generation order (a copy).
  std::vector<ErrorFieldMode> modes() const;

 private:
  std::shared_ptr<const CurrentField> base_;
  ErrorFieldSpec spec_;
  // Modes, structure of arrays, padded with zero modes to a multiple of 4.
  std::vector<double> kx_, ky_, om_, ph_, ax_, ay_;
  std::size_t count_ = 0;  // real modes (without padding)
  double error_bound_ = 0.0;
  double max_speed_ = 0.0;
  double x_limit_ = 0.0, y_limit_ = 0.0, t_limit_ = 0.0;
};

/// The seed of dive profile `profile`'s error when profiles get independent errors: `seed`
/// itself for profile 0, a splitmix64 mix of seed and profile otherwise.
std::uint64_t error_seed_for_profile(std::uint64_t seed, std::size_t profile) noexcept;

/// Whether the dive profiles' truth fields share one error realisation or have independent ones.
enum class ProfileErrors {
  same,         ///< every profile gets e from spec.seed (a depth-independent forecast error)
  independent,  ///< profile p gets e from error_seed_for_profile(spec.seed, p)
};

/// Wraps each profile field (one per depth band) as RandomErrorField(field, spec with the
/// profile's seed). Throws std::invalid_argument for a null field or an invalid spec.
std::vector<std::shared_ptr<const CurrentField>> with_random_error(
    const std::vector<std::shared_ptr<const CurrentField>>& profiles, const ErrorFieldSpec& spec,
    ProfileErrors mode);

namespace error_field_detail {
/// The deterministic cosine e is evaluated with (|error| <= 3e-16 for |a| <= 1.6e6, the range
/// the coverage keeps phases in; exposed for tests).
double deterministic_cos(double a) noexcept;
/// The deterministic natural logarithm used to draw the modes (x > 0 finite; for tests).
double deterministic_log(double x) noexcept;
}  // namespace error_field_detail

}  // namespace meander
