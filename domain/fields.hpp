#pragma once
/// Analytic current fields: the paper's meandering jet and fixtures with known answers.

#include "current_field.hpp"

#include <limits>

namespace meander {

/// Parameters of the meandering jet, equations (6)-(8) of Eichhorn & Kremer. Dimensionless.
struct MeanderingJetParams {
  double B0 = 1.2;               ///< mean meander amplitude
  double epsilon = 0.3;          ///< amplitude of the oscillation of B
  double omega = 0.4;            ///< angular frequency of the oscillation of B
  double theta = 1.5707963267948966;  ///< phase of the oscillation of B (rad)
  double k = 0.84;               ///< wave number of the meander
  double c = 0.12;               ///< phase speed of the meander (eastward)
};

/// Stream function phi = 1 - tanh((y - B(t) cos(k(x - ct))) / sqrt(1 + k^2 B(t)^2 sin^2(k(x - ct)))),
/// B(t) = B0 + epsilon cos(omega t + theta), u = -dphi/dy, v = dphi/dx.
/// Velocities and gradients are analytic, so the field is exactly divergence-free.
/// Defined on the whole plane for all times.
class MeanderingJet final : public CurrentField {
 public:
  /// Throws std::invalid_argument when a parameter is not finite (any finite amplitude, sign
  /// included, defines a valid jet).
  explicit MeanderingJet(const MeanderingJetParams& p = {});

  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override;
  FieldStatus velocity_gradient(double x, double y, double t, Vec2& vel, FlowGradient& grad,
                                unsigned long long& evaluations) const noexcept override;
  /// A rigorous upper bound of |c| over the plane and all times, derived analytically in the
  /// .cpp (about 1.1 for the default parameters, whose true peak is 1).
  double max_speed() const noexcept override { return max_speed_; }
  /// 1 / max(omega, k c): the faster of the amplitude oscillation and the meander's phase drift.
  double time_scale() const noexcept override;
  std::string describe() const override;

  const MeanderingJetParams& params() const noexcept { return p_; }

  /// The stream function itself (for tests of the velocity definition).
  double stream_function(double x, double y, double t) const noexcept;

 private:
  MeanderingJetParams p_;
  double max_speed_;
};

/// A steady uniform current (u, v). Defined everywhere.
class UniformField final : public CurrentField {
 public:
  explicit UniformField(Vec2 velocity);
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override;
  FieldStatus velocity_gradient(double x, double y, double t, Vec2& vel, FlowGradient& grad,
                                unsigned long long& evaluations) const noexcept override;
  double max_speed() const noexcept override { return c_.norm(); }
  double time_scale() const noexcept override { return std::numeric_limits<double>::infinity(); }
  std::string describe() const override;

 private:
  Vec2 c_;
};

/// A steady linear field c(p) = c0 + A (p - p0), e.g. a shear u = s y with A = [[0, s], [0, 0]].
/// Its max_speed is computed over `bounds`, outside which it reports `outside_space`.
class LinearField final : public CurrentField {
 public:
  LinearField(Vec2 c0, const Eigen::Matrix2d& A, Vec2 p0, Rect bounds);
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override;
  FieldStatus velocity_gradient(double x, double y, double t, Vec2& vel, FlowGradient& grad,
                                unsigned long long& evaluations) const noexcept override;
  double max_speed() const noexcept override { return max_speed_; }
  double time_scale() const noexcept override { return std::numeric_limits<double>::infinity(); }
  std::string describe() const override;

 private:
  Vec2 c0_;
  Eigen::Matrix2d A_;
  Vec2 p0_;
  Rect bounds_;
  double max_speed_;
};

}  // namespace meander
