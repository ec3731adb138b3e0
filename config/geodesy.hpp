#pragma once
/// GeographicLib implementation of the domain's GeoMapping: the planning frame as the WGS84
/// tangent plane at the mission origin. GeographicLib is a private dependency: this header does
/// not include it.

#include "domain/geo_mapping.hpp"

#include <memory>
#include <utility>
#include <vector>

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
/// - Distortion: the orthographic projection keeps tangential lengths about the origin and
///   shrinks radial ones by cos(r / R), r the distance from the origin, so a planar distance
///   between points within r of the origin is short by at most r^2 / (2 R^2) relative:
///   3.1e-5 at 50 km, 2.8e-4 at 150 km. Measured against WGS84 geodesics at 40N
///   (tests/gridded_field_tests.cpp, 4000 random pairs per disc): worst 2.5e-5 within 50 km,
///   1.0e-4 within 100 km, 2.3e-4 within 150 km, 4.0e-4 within 200 km (e.g. a 100 km leg near
///   the edge of a 150 km disc is planned about 23 m short). Positions map exactly both ways,
///   so this only rescales the distance through water the planner believes a leg has, well
///   below the travel-time uncertainty of a forecast current.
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
  /// Direction of east at (x_m, y_m) from +x: maps a central step of 1e-4 degrees east and takes
  /// the angle of the planar displacement (accurate to ~1e-10 rad). About +sin(lat) * (lon - lon0) (positive east of the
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

/// The WGS84 geodesic from (lon1, lat1) to (lon2, lat2), degrees, cut into n = ceil(length /
/// max_step_m) equal pieces (at least 1): the n points from the first up to but excluding the
/// last, as (lon, lat) degrees. Densifying a ring edge with it and joining the points with
/// straight planning-frame segments follows the geodesic within a fraction of a millimetre for
/// max_step_m = 500 within 150 km of the origin (tests/keep_out_config_tests.cpp). Thread-safe.
/// Throws std::invalid_argument for max_step_m <= 0 or non-finite input.
std::vector<std::pair<double, double>> geodesic_points(double lon1_deg, double lat1_deg,
                                                       double lon2_deg, double lat2_deg,
                                                       double max_step_m);

}  // namespace meander
