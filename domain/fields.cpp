#include "fields.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace meander {

namespace {

void require_finite(double v, const char* what) {
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string("meandering jet: ") + what + " must be finite");
}

// tanh and sech^2 from one exponential: for a = |eta|, e = exp(-2a),
// tanh(a) = (1 - e) / (1 + e), sech^2(a) = 4 e / (1 + e)^2.
inline void tanh_sech2(double eta, double& th, double& sech2) noexcept {
  const double e = std::exp(-2.0 * std::abs(eta));
  const double inv = 1.0 / (1.0 + e);
  th = std::copysign((1.0 - e) * inv, eta);
  sech2 = 4.0 * e * inv * inv;
}

}  // namespace

MeanderingJet::MeanderingJet(const MeanderingJetParams& p) : p_(p) {
  require_finite(p.B0, "B0");
  require_finite(p.epsilon, "epsilon");
  require_finite(p.omega, "omega");
  require_finite(p.theta, "theta");
  require_finite(p.k, "k");
  require_finite(p.c, "c");
  // Bound on |c| (see the header): with b = k B sin, D^2 = 1 + b^2 and r = D_x / D,
  // |c|^2 = sech^4(eta) [1 - 2 eta (b/D) r + eta^2 r^2] <= (sech^2(eta) (1 + |eta| R))^2 where
  // |r| <= R = k^2 |B|max / 2. Maximise the 1-D bound over eta on a fine grid; the function is
  // smooth with a single maximum, so a small relative margin covers the grid spacing.
  const double b_max = std::abs(p.B0) + std::abs(p.epsilon);
  const double R = p.k * p.k * b_max / 2.0;
  double best = 1.0;
  for (int i = 0; i <= 40000; ++i) {
    const double eta = i * 1e-3;
    double th, s2;
    tanh_sech2(eta, th, s2);
    best = std::max(best, s2 * (1.0 + eta * R));
  }
  max_speed_ = best * (1.0 + 1e-3);
}

double MeanderingJet::stream_function(double x, double y, double t) const noexcept {
  const double B = p_.B0 + p_.epsilon * std::cos(p_.omega * t + p_.theta);
  const double kx = p_.k * (x - p_.c * t);
  const double s = std::sin(kx);
  return 1.0 - std::tanh((y - B * std::cos(kx)) / std::sqrt(1.0 + p_.k * p_.k * B * B * s * s));
}

FieldStatus MeanderingJet::velocity(double x, double y, double t, Vec2& out) const noexcept {
  const double B = p_.B0 + p_.epsilon * std::cos(p_.omega * t + p_.theta);
  const double kx = p_.k * (x - p_.c * t);
  const double s = std::sin(kx), c = std::cos(kx);
  const double kB = p_.k * B;
  const double D2 = 1.0 + kB * kB * s * s;
  const double invD = 1.0 / std::sqrt(D2);
  const double N = y - B * c;
  const double eta = N * invD;
  double th, sech2;
  tanh_sech2(eta, th, sech2);
  // eta_x = N_x / D - N D_x / D^2 with N_x = k B s and D_x = k^3 B^2 s c / D.
  const double Nx = kB * s;
  const double Dx_over_D = p_.k * kB * kB * s * c / D2;
  const double eta_x = Nx * invD - eta * Dx_over_D;
  out.x() = sech2 * invD;     // u = -dphi/dy = sech^2(eta) eta_y, eta_y = 1/D
  out.y() = -sech2 * eta_x;   // v =  dphi/dx = -sech^2(eta) eta_x
  return FieldStatus::ok;
}

FieldStatus MeanderingJet::velocity_gradient(double x, double y, double t, Vec2& vel,
                                             FlowGradient& g,
                                             unsigned long long& evaluations) const noexcept {
  ++evaluations;
  const double k = p_.k;
  const double B = p_.B0 + p_.epsilon * std::cos(p_.omega * t + p_.theta);
  const double kx = k * (x - p_.c * t);
  const double s = std::sin(kx), c = std::cos(kx);
  const double kB = k * B;
  const double D2 = 1.0 + kB * kB * s * s;
  const double D = std::sqrt(D2);
  const double invD = 1.0 / D;
  const double N = y - B * c;
  const double eta = N * invD;
  double th, sech2;
  tanh_sech2(eta, th, sech2);
  const double Nx = kB * s;
  const double Nxx = k * kB * c;
  const double Dx = k * kB * kB * s * c * invD;
  // (D D_x)_x = D_x^2 + D D_xx = k^4 B^2 (c^2 - s^2)
  const double Dxx = (k * k * kB * kB * (c * c - s * s) - Dx * Dx) * invD;
  const double eta_x = Nx * invD - N * Dx * invD * invD;
  const double eta_y = invD;
  const double eta_xx = Nxx * invD - 2.0 * Nx * Dx * invD * invD - N * Dxx * invD * invD +
                        2.0 * N * Dx * Dx * invD * invD * invD;
  const double eta_xy = -Dx * invD * invD;  // d/dy of eta_x (N_y = 1)
  // d(sech^2)/d eta = -2 sech^2 tanh
  const double ds2 = -2.0 * sech2 * th;
  vel.x() = sech2 * eta_y;
  vel.y() = -sech2 * eta_x;
  // u = sech^2 / D: u_x = ds2 eta_x / D - sech^2 D_x / D^2, u_y = ds2 eta_y / D
  g.u_x = ds2 * eta_x * invD - sech2 * Dx * invD * invD;
  g.u_y = ds2 * eta_y * invD;
  // v = -sech^2 eta_x: v_x = -(ds2 eta_x^2 + sech^2 eta_xx), v_y = -(ds2 eta_y eta_x + sech^2 eta_xy)
  g.v_x = -(ds2 * eta_x * eta_x + sech2 * eta_xx);
  g.v_y = -(ds2 * eta_y * eta_x + sech2 * eta_xy);
  return FieldStatus::ok;
}

double MeanderingJet::time_scale() const noexcept {
  const double f = std::max(std::abs(p_.omega), std::abs(p_.k * p_.c));
  return f > 0.0 ? 1.0 / f : std::numeric_limits<double>::infinity();
}

std::string MeanderingJet::describe() const {
  std::ostringstream o;
  o << "meandering jet (B0=" << p_.B0 << ", epsilon=" << p_.epsilon << ", omega=" << p_.omega
    << ", theta=" << p_.theta << ", k=" << p_.k << ", c=" << p_.c << ")";
  return o.str();
}

UniformField::UniformField(Vec2 velocity) : c_(velocity) {
  if (!c_.allFinite()) throw std::invalid_argument("uniform field: velocity must be finite");
}

FieldStatus UniformField::velocity(double, double, double, Vec2& out) const noexcept {
  out = c_;
  return FieldStatus::ok;
}

FieldStatus UniformField::velocity_gradient(double, double, double, Vec2& vel, FlowGradient& grad,
                                            unsigned long long& evaluations) const noexcept {
  ++evaluations;
  vel = c_;
  grad = FlowGradient{};
  return FieldStatus::ok;
}

std::string UniformField::describe() const {
  std::ostringstream o;
  o << "uniform current (u=" << c_.x() << ", v=" << c_.y() << ")";
  return o.str();
}

LinearField::LinearField(Vec2 c0, const Eigen::Matrix2d& A, Vec2 p0, Rect bounds)
    : c0_(c0), A_(A), p0_(p0), bounds_(bounds) {
  if (!c0_.allFinite() || !A_.allFinite() || !p0_.allFinite())
    throw std::invalid_argument("linear field: parameters must be finite");
  if (!bounds_.valid()) throw std::invalid_argument("linear field: invalid bounds");
  // |c| is convex in p, so its maximum over the rectangle is at a corner.
  max_speed_ = 0.0;
  for (double x : {bounds_.x_min, bounds_.x_max})
    for (double y : {bounds_.y_min, bounds_.y_max})
      max_speed_ = std::max(max_speed_, (c0_ + A_ * (Vec2{x, y} - p0_)).norm());
}

FieldStatus LinearField::velocity(double x, double y, double, Vec2& out) const noexcept {
  if (!bounds_.contains({x, y})) return FieldStatus::outside_space;
  out = c0_ + A_ * (Vec2{x, y} - p0_);
  return FieldStatus::ok;
}

FieldStatus LinearField::velocity_gradient(double x, double y, double t, Vec2& vel,
                                           FlowGradient& grad,
                                           unsigned long long& evaluations) const noexcept {
  ++evaluations;
  if (velocity(x, y, t, vel) != FieldStatus::ok) return FieldStatus::outside_space;
  grad = FlowGradient{A_(0, 0), A_(0, 1), A_(1, 0), A_(1, 1)};
  return FieldStatus::ok;
}

std::string LinearField::describe() const {
  std::ostringstream o;
  o << "linear current (c0=(" << c0_.x() << ", " << c0_.y() << "), A=[[" << A_(0, 0) << ", "
    << A_(0, 1) << "], [" << A_(1, 0) << ", " << A_(1, 1) << "]], p0=(" << p0_.x() << ", "
    << p0_.y() << "))";
  return o.str();
}

}  // namespace meander
