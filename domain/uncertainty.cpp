#include "uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace meander {

namespace {

void check_bound(double v, const char* what) {
  if (!(std::isfinite(v) && v >= 0.0))
    throw std::invalid_argument(std::string("uncertainty: ") + what +
                                " must be a finite number >= 0");
}

Perturbation to_perturbation(const ErrorBounds& b, const ParameterPoint& q) {
  Perturbation p;
  if (b.current_mode == ErrorMode::relative) {
    p.a_u = q.s_u * b.current_u;
    p.a_v = q.s_v * b.current_v;
  } else if (b.current_mode == ErrorMode::absolute) {
    p.b_u = q.s_u * b.current_u;
    p.b_v = q.s_v * b.current_v;
  } else {
    p.e_u = q.s_u * b.current_u;
    p.e_v = q.s_v * b.current_v;
  }
  if (b.speed_mode == ErrorMode::relative)
    p.speed_factor = 1.0 + q.s_speed * b.speed;
  else
    p.speed_offset = q.s_speed * b.speed;
  // Normalise signed zeros so that equal perturbations compare equal.
  for (double* v : {&p.a_u, &p.b_u, &p.e_u, &p.a_v, &p.b_v, &p.e_v, &p.speed_offset})
    if (*v == 0.0) *v = 0.0;
  return p;
}

bool same(const Perturbation& a, const Perturbation& b) {
  return a.a_u == b.a_u && a.b_u == b.b_u && a.e_u == b.e_u && a.a_v == b.a_v &&
         a.b_v == b.b_v && a.e_v == b.e_v &&
         a.speed_factor == b.speed_factor && a.speed_offset == b.speed_offset;
}

}  // namespace

const char* to_string(ErrorMode m) noexcept {
  switch (m) {
    case ErrorMode::relative: return "relative";
    case ErrorMode::absolute: return "absolute";
    case ErrorMode::forecast: return "forecast";
  }
  return "unknown";
}

template <>
std::optional<ErrorMode> from_string<ErrorMode>(std::string_view text) noexcept {
  for (auto m : {ErrorMode::relative, ErrorMode::absolute, ErrorMode::forecast})
    if (text == to_string(m)) return m;
  return std::nullopt;
}

UncertaintyModel::UncertaintyModel() : sets_{Perturbation{}} {}

UncertaintyModel::UncertaintyModel(const ErrorBounds& bounds,
                                   const std::vector<ParameterPoint>& interior_points)
    : bounds_(bounds) {
  check_bound(bounds.current_u, "current_u");
  check_bound(bounds.current_v, "current_v");
  check_bound(bounds.speed, "speed");
  if (bounds.speed_mode == ErrorMode::forecast)
    throw std::invalid_argument("uncertainty: the speed error cannot come from the forecast");
  if (bounds.speed_mode == ErrorMode::relative && bounds.speed >= 1.0)
    throw std::invalid_argument("uncertainty: a relative speed bound must be < 1");
  std::vector<ParameterPoint> points;
  // Corner order: s_u, s_v, s_speed each -1 then +1 (the paper's q_v[0..7]).
  for (double su : {-1.0, 1.0})
    for (double sv : {-1.0, 1.0})
      for (double ss : {-1.0, 1.0}) points.push_back({su, sv, ss});
  for (const auto& q : interior_points) {
    for (double v : {q.s_u, q.s_v, q.s_speed})
      if (!(std::isfinite(v) && v >= -1.0 && v <= 1.0))
        throw std::invalid_argument(
            "uncertainty: interior point components must lie in [-1, 1]");
    points.push_back(q);
  }
  for (const auto& q : points) {
    const Perturbation p = to_perturbation(bounds, q);
    if (std::none_of(sets_.begin(), sets_.end(), [&](const Perturbation& o) { return same(o, p); }))
      sets_.push_back(p);
  }
}

double UncertaintyModel::max_speed(double speed) const noexcept {
  double m = 0.0;
  for (const auto& p : sets_) m = std::max(m, p.speed(speed));
  return m;
}

double UncertaintyModel::min_speed(double speed) const noexcept {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : sets_) m = std::min(m, p.speed(speed));
  return m;
}

double UncertaintyModel::max_current(double current_bound, double error_bound) const noexcept {
  // |u'| <= |u| (1 + |a_u|) + |b_u| + |e_u| |err_u|, likewise v; so
  // |c'| <= |c| (1 + max a) + |(b_u, b_v)| + max|e| |err|.
  double a = 0.0, b = 0.0, e = 0.0;
  for (const auto& p : sets_) {
    a = std::max({a, std::abs(p.a_u), std::abs(p.a_v)});
    b = std::max(b, std::hypot(p.b_u, p.b_v));
    e = std::max({e, std::abs(p.e_u), std::abs(p.e_v)});
  }
  return current_bound * (1.0 + a) + b + e * error_bound;
}

std::string UncertaintyModel::describe() const {
  if (is_nominal())
    return derivation_.text.empty() ? "nominal (no uncertainty)" : "nominal (no uncertainty); " + derivation_.text;
  std::ostringstream o;
  auto mode = [](ErrorMode m) {
    return m == ErrorMode::relative ? "relative" : m == ErrorMode::absolute ? "absolute" : "x forecast error";
  };
  o << "current u +-" << bounds_.current_u << ", v +-" << bounds_.current_v << " ("
    << mode(bounds_.current_mode) << "), speed +-" << bounds_.speed << " ("
    << mode(bounds_.speed_mode) << "); " << sets_.size() << " parameter sets";
  if (!derivation_.text.empty()) o << "; " << derivation_.text;
  return o.str();
}

}  // namespace meander
