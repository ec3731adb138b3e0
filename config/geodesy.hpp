#pragma once
/// GeographicLib implementation of the domain's GeoMapping: the planning frame as the WGS84
/// tangent plane at the mission origin. GeographicLib is a private dependency: this header does
/// not include it.

#include "domain/geo_mapping.hpp"

#include <memory>

namespace meander {

/// The planning frame as the plane tangent to the WGS84 ellipsoid at an origin: x east and
/// y north at the origin, metres, the plane's z axis along the origin's ellipsoid normal.
///
/// - `to_planar(lon, lat)` places the ellipsoid point (height 0) with
///   GeographicLib::LocalCartesian and drops z, i.e. it projects the point orthographically along
///   the origin's normal onto the tangent plane. The dropped z is the curvature drop, about
///   -d^2 / (2 R): -196 m at 50 km, -1.77 km at 150 km.
/// - `to_geographic(x, y)` is its exact inverse: it intersects the line through (x, y, 0) along
///   the origin's normal with the ellipsoid (the intersection nearer the plane) and converts that
///   point back. Round trips agree to better than 1e-9 degrees.
/// - Distortion: the orthographic projection keeps tangential distances about the origin and
///   shrinks radial ones by cos(r / R), r the distance from the origin. Measured against WGS84
///   geodesics (tests/gridded_field_tests.cpp): planar distances are shorter by at most 1.1e-5
///   (relative) for points within 50 km of the origin and 1.0e-4 within 150 km, i.e. about
///   0.5 m in 50 km and 15 m in 150 km; for a route planner on a grid of a few hundred metres
///   that is below the discretisation error, and it only rescales the vehicle's distance
///   through water, not where the forecast is sampled (positions map exactly).
/// - Points farther from the origin than the ellipsoid's limb (thousands of km) have no image:
///   `to_geographic` gives NaN.
///
/// Immutable after construction; copies share the (immutable) GeographicLib state; every member
/// is safe to call from many threads at once.
class LocalCartesianMapping final : public GeoMapping {
 public:
  /// Origin of the planning frame in degrees. Throws std::invalid_argument unless both are
  /// finite and |lat| < 90 (at a pole east and north are undefined).
  LocalCartesianMapping(double origin_lon_deg, double origin_lat_deg);

  void to_geographic(double x_m, double y_m, double& lon_deg, double& lat_deg) const override;
  void to_planar(double lon_deg, double lat_deg, double& x_m, double& y_m) const override;
  /// Direction of east at (x_m, y_m) from +x: maps a step of 1e-6 degrees east and takes the
  /// angle of the planar displacement. About +sin(lat) * (lon - lon0) (positive east of the
  /// origin in the northern hemisphere); NaN where `to_geographic` is NaN.
  double east_to_x_angle_rad(double x_m, double y_m) const override;

  double origin_lon_deg() const noexcept { return origin_lon_deg_; }
  double origin_lat_deg() const noexcept { return origin_lat_deg_; }

 private:
  struct Impl;
  double origin_lon_deg_;
  double origin_lat_deg_;
  std::shared_ptr<const Impl> impl_;
};

/// WGS84 geodesic (shortest-path) distance in metres between two points given in degrees
/// (GeographicLib::Geodesic, accurate to nanometres). Thread-safe.
double geodesic_distance_m(double lon1_deg, double lat1_deg, double lon2_deg, double lat2_deg);

}  // namespace meander
