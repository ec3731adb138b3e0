#pragma once
/// Planar geometry shared by the whole domain library.
///
/// All positions are in the planning frame: dimensionless units for the analytic benchmark fields,
/// local east/north metres for real missions. x grows east, y grows north, angles are radians
/// counter-clockwise from +x.

#include <Eigen/Core>

#include <cmath>

namespace meander {

using Vec2 = Eigen::Vector2d;

/// Axis-aligned rectangle [x_min, x_max] x [y_min, y_max] in planning-frame units.
struct Rect {
  double x_min = 0.0;
  double x_max = 0.0;
  double y_min = 0.0;
  double y_max = 0.0;

  /// True when the rectangle has finite bounds and positive extent in both axes.
  bool valid() const noexcept {
    return std::isfinite(x_min) && std::isfinite(x_max) && std::isfinite(y_min) &&
           std::isfinite(y_max) && x_max > x_min && y_max > y_min;
  }
  /// Closed containment test.
  bool contains(const Vec2& p) const noexcept {
    return p.x() >= x_min && p.x() <= x_max && p.y() >= y_min && p.y() <= y_max;
  }
};

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
inline double wrap_angle_rad(double a) noexcept {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// 2-D cross product a.x*b.y - a.y*b.x.
inline double cross(const Vec2& a, const Vec2& b) noexcept { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace meander
