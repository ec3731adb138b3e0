#include "geodesy.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace meander {

// Besides GeographicLib's frame, the inverse needs the origin's unit vectors in geocentric
// coordinates and the ellipsoid's quadratic form W = diag(1/a^2, 1/a^2, 1/b^2) applied to them.
struct LocalCartesianMapping::Impl {
  GeographicLib::LocalCartesian frame;
  double e[3];   // east at the origin (geocentric unit vector)
  double n[3];   // north at the origin
  double u[3];   // up (ellipsoid normal) at the origin
  double o[3];   // the origin itself, geocentric metres
  double inv_a2;
  double inv_b2;

  Impl(double lat0, double lon0) : frame(lat0, lon0, 0.0, GeographicLib::Geocentric::WGS84()) {
    const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
    std::vector<double> m(9);
    earth.Forward(lat0, lon0, 0.0, o[0], o[1], o[2], m);
    // m rotates local east/north/up into geocentric: its columns are e, n, u.
    for (int k = 0; k < 3; ++k) {
      e[k] = m[3 * k + 0];
      n[k] = m[3 * k + 1];
      u[k] = m[3 * k + 2];
    }
    const double a = earth.EquatorialRadius();
    const double b = a * (1.0 - earth.Flattening());
    inv_a2 = 1.0 / (a * a);
    inv_b2 = 1.0 / (b * b);
  }

  double w_dot(const double* p, const double* q) const noexcept {
    return (p[0] * q[0] + p[1] * q[1]) * inv_a2 + p[2] * q[2] * inv_b2;
  }

  // Height z above the tangent plane of the ellipsoid point below (x, y): the point
  // P = o + x e + y n + z u lies on the ellipsoid, P^T W P = 1. With d = x e + y n, and because
  // o^T W o = 1 and o^T W e = o^T W n = 0 (e and n are tangent at o), this is
  //   A z^2 + 2 B z + C = 0,  A = u^T W u,  B = (o + d)^T W u,  C = d^T W d,
  // solved without cancellation for the root nearer the plane.
  double drop_m(double x, double y) const noexcept {
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = x * e[k] + y * n[k];
    double od[3];
    for (int k = 0; k < 3; ++k) od[k] = o[k] + d[k];
    const double qa = w_dot(u, u);
    const double qb = w_dot(od, u);
    const double qc = w_dot(d, d);
    const double disc = qb * qb - qa * qc;
    if (!(disc >= 0.0) || !(qb > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return -qc / (qb + std::sqrt(disc));
  }
};

LocalCartesianMapping::LocalCartesianMapping(double origin_lon_deg, double origin_lat_deg)
    : origin_lon_deg_(origin_lon_deg), origin_lat_deg_(origin_lat_deg) {
  if (!(std::isfinite(origin_lon_deg) && std::isfinite(origin_lat_deg) &&
        std::abs(origin_lat_deg) < 90.0)) {
    std::ostringstream msg;
    msg << "LocalCartesianMapping: origin (lon " << origin_lon_deg << " deg, lat " << origin_lat_deg
        << " deg) must be finite with |lat| < 90";
    throw std::invalid_argument(msg.str());
  }
  impl_ = std::make_shared<const Impl>(origin_lat_deg, origin_lon_deg);
}

void LocalCartesianMapping::to_geographic(double x_m, double y_m, double& lon_deg,
                                          double& lat_deg) const {
  const double z = impl_->drop_m(x_m, y_m);
  if (!(std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(z))) {
    lon_deg = lat_deg = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  double h = 0.0;
  impl_->frame.Reverse(x_m, y_m, z, lat_deg, lon_deg, h);
}

void LocalCartesianMapping::to_planar(double lon_deg, double lat_deg, double& x_m,
                                      double& y_m) const {
  double z = 0.0;
  impl_->frame.Forward(lat_deg, lon_deg, 0.0, x_m, y_m, z);
}

double LocalCartesianMapping::east_to_x_angle_rad(double x_m, double y_m) const {
  // A finite step east, rather than the analytic convergence, so the angle is that of this
  // very projection (including the orthographic drop) wherever the point lies. 1e-4 degrees
  // (about 8 m): Forward is accurate to ~1e-9 m, so a 1e-6-degree step (8 cm) left 1e-8 rad of
  // rounding noise; a central difference has no first-order truncation error, and the
  // second-order one is ~(step / R)^2, far below that.
  constexpr double kStepDeg = 1e-4;
  double lon = 0.0;
  double lat = 0.0;
  to_geographic(x_m, y_m, lon, lat);
  if (!(std::isfinite(lon) && std::isfinite(lat))) return std::numeric_limits<double>::quiet_NaN();
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = 0.0;
  double y1 = 0.0;
  // Central step, so the angle belongs to (x_m, y_m) itself and not to a point east of it.
  to_planar(lon - 0.5 * kStepDeg, lat, x0, y0);
  to_planar(lon + 0.5 * kStepDeg, lat, x1, y1);
  return std::atan2(y1 - y0, x1 - x0);
}

double geodesic_distance_m(double lon1_deg, double lat1_deg, double lon2_deg, double lat2_deg) {
  double s12 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(lat1_deg, lon1_deg, lat2_deg, lon2_deg, s12);
  return s12;
}

std::vector<std::pair<double, double>> geodesic_points(double lon1_deg, double lat1_deg,
                                                       double lon2_deg, double lat2_deg,
                                                       double max_step_m) {
  if (!(std::isfinite(lon1_deg) && std::isfinite(lat1_deg) && std::isfinite(lon2_deg) &&
        std::isfinite(lat2_deg) && std::isfinite(max_step_m) && max_step_m > 0.0))
    throw std::invalid_argument("geodesic_points: needs finite points and a step > 0");
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  const GeographicLib::GeodesicLine line = g.InverseLine(lat1_deg, lon1_deg, lat2_deg, lon2_deg);
  const double length = line.Distance();
  const int n = std::max(1, static_cast<int>(std::ceil(length / max_step_m - 1e-12)));
  std::vector<std::pair<double, double>> out;
  out.emplace_back(lon1_deg, lat1_deg);
  for (int k = 1; k < n; ++k) {
    double lat = 0.0, lon = 0.0;
    line.Position(length * k / n, lat, lon);
    out.emplace_back(lon, lat);
  }
  return out;
}

const char* to_string(MoosGrid grid) noexcept {
  switch (grid) {
    case MoosGrid::utm:
      return "utm";
    case MoosGrid::tangent:
      return "tangent";
  }
  return "?";
}

std::optional<MoosGrid> parse_moos_grid(std::string_view text) noexcept {
  if (text == "utm") return MoosGrid::utm;
  if (text == "tangent") return MoosGrid::tangent;
  return std::nullopt;
}

MoosUtmGrid::MoosUtmGrid(double origin_lon_deg, double origin_lat_deg) {
  if (!(std::isfinite(origin_lon_deg) && std::isfinite(origin_lat_deg) && origin_lat_deg >= -80.0 &&
        origin_lat_deg <= 84.0)) {
    std::ostringstream msg;
    msg << "MOOS UTM grid: origin (lon " << origin_lon_deg << " deg, lat " << origin_lat_deg
        << " deg) must be finite with lat in [-80, 84] (UTM's range)";
    throw std::invalid_argument(msg.str());
  }
  // The standard zone (MOOS's LLtoUTM applies the same Norway/Svalbard rules). At lat 84 the
  // standard rules would pick UPS: the UTM pseudo-zone keeps UTM there.
  zone_ = GeographicLib::UTMUPS::StandardZone(origin_lat_deg, origin_lon_deg,
                                              GeographicLib::UTMUPS::UTM);
  GeographicLib::UTMUPS::Forward(origin_lat_deg, origin_lon_deg, zone_, north_, origin_easting_m_,
                                 origin_northing_m_, zone_);
}

std::string MoosUtmGrid::zone_text() const {
  return std::to_string(zone_) + (north_ ? "N" : "S");
}

void MoosUtmGrid::to_local(double lon_deg, double lat_deg, double& x_m, double& y_m) const {
  auto fail = [&](const std::string& why) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "MOOS UTM grid (zone " << zone_text() << "): point (lon " << lon_deg << ", lat " << lat_deg
        << ") " << why;
    throw std::invalid_argument(msg.str());
  };
  if (!(std::isfinite(lon_deg) && std::isfinite(lat_deg) && std::abs(lat_deg) <= 90.0))
    fail("is not a finite WGS84 position");
  int zone = 0;
  bool north = true;
  double e = 0.0, n = 0.0;
  try {
    GeographicLib::UTMUPS::Forward(lat_deg, lon_deg, zone, north, e, n, zone_);
  } catch (const GeographicLib::GeographicErr& err) {
    fail(std::string("cannot be placed in the origin's zone: ") + err.what());
  }
  // Continue the origin hemisphere's northing across the equator, as PROJ's fixed
  // `+proj=utm [+south]` does.
  if (north != north_) n += north_ ? -GeographicLib::UTMUPS::UTMShift() : GeographicLib::UTMUPS::UTMShift();
  x_m = e - origin_easting_m_;
  y_m = n - origin_northing_m_;
}

}  // namespace meander
