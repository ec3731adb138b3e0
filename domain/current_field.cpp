#include "current_field.hpp"

#include <locale>
#include <sstream>

namespace meander {

std::string depth_band_text(const DepthBand& b) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  if (b.top_m == b.bottom_m)
    s << b.top_m << " m";
  else
    s << b.top_m << "-" << b.bottom_m << " m";
  return s.str();
}

const char* to_string(FieldStatus s) noexcept {
  switch (s) {
    case FieldStatus::ok: return "ok";
    case FieldStatus::outside_space: return "outside_space";
    case FieldStatus::outside_time: return "outside_time";
    case FieldStatus::land: return "land";
  }
  return "unknown";
}

template <>
std::optional<FieldStatus> from_string<FieldStatus>(std::string_view text) noexcept {
  for (auto s : {FieldStatus::ok, FieldStatus::outside_space, FieldStatus::outside_time,
                 FieldStatus::land})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

FieldStatus CurrentField::velocity_gradient(double x, double y, double t, Vec2& vel,
                                            FlowGradient& grad,
                                            unsigned long long& evaluations) const noexcept {
  const double h = gradient_step();
  Vec2 xp, xm, yp, ym;
  FieldStatus s = velocity(x, y, t, vel);
  ++evaluations;
  if (s != FieldStatus::ok) return s;
  // Central differences; a sample that fails (coast, edge of coverage) falls back to a one-sided
  // difference so that a valid point always gets a gradient.
  evaluations += 4;
  const bool ok_xp = velocity(x + h, y, t, xp) == FieldStatus::ok;
  const bool ok_xm = velocity(x - h, y, t, xm) == FieldStatus::ok;
  const bool ok_yp = velocity(x, y + h, t, yp) == FieldStatus::ok;
  const bool ok_ym = velocity(x, y - h, t, ym) == FieldStatus::ok;
  auto diff = [&](bool okp, const Vec2& p, bool okm, const Vec2& m) -> Vec2 {
    if (okp && okm) return (p - m) / (2.0 * h);
    if (okp) return (p - vel) / h;
    if (okm) return (vel - m) / h;
    return Vec2::Zero();
  };
  const Vec2 dx = diff(ok_xp, xp, ok_xm, xm);
  const Vec2 dy = diff(ok_yp, yp, ok_ym, ym);
  grad.u_x = dx.x();
  grad.v_x = dx.y();
  grad.u_y = dy.x();
  grad.v_y = dy.y();
  return FieldStatus::ok;
}

}  // namespace meander
