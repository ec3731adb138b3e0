#pragma once
/// GeographicLib implementation of the domain's GeoMapping: the planning frame as the WGS84
/// tangent plane at the mission origin; and MOOS-IvP's UTM local grid (MoosUtmGrid), which
/// moos_points.txt is written in. GeographicLib is a private dependency: this header does not
/// include it.

#include "domain/geo_mapping.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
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

/// The local grid moos_points.txt is written in (`outputs.moos_grid`, docs/gis.md).
enum class MoosGrid {
  utm,      ///< MOOS-IvP's own: UTM easting/northing minus the origin's (MoosUtmGrid)
  tangent,  ///< Meander's planning frame (LocalCartesianMapping), which MOOS-IvP does not use
};
/// "utm", "tangent".
const char* to_string(MoosGrid grid) noexcept;
/// The grid named `text` ("utm", "tangent"), else nullopt.
std::optional<MoosGrid> parse_moos_grid(std::string_view text) noexcept;

/// MOOS-IvP's local grid about LatOrigin/LongOrigin as CMOOSGeodesy::LatLong2LocalUTM computes
/// it (pNodeReporter's NAV_X/NAV_Y and pMarineViewer in MOOS-IvP's default USE_UTM build, so
/// what pHelmIvP's waypoint `points=` are flown in): x = easting - origin easting, y = northing
/// - origin northing, metres, WGS84 UTM in the ORIGIN's zone and hemisphere for every point,
/// as MOOSGeodesy's default PROJ backend (`+proj=utm +zone=<origin's> [+south]`) does. The
/// zone is the standard one of the origin (6-degree zones with the Norway and Svalbard
/// exceptions, as MOOS's LLtoUTM picks it). UTM by GeographicLib::UTMUPS (about 5 nm).
///
/// - y runs along the grid north of the origin's zone, not true north: at the NJ shelf
///   origin (-73.7, 39.3) the grid is turned 0.82 degree (the meridian convergence) from the
///   tangent plane, which puts the example's goal, 30 km east, 434 m from its tangent-plane
///   position.
/// - A point in another zone than the origin keeps the origin's zone (PROJ does; MOOSGeodesy's
///   plain fallback backend switches to the point's zone and jumps by hundreds of km there).
/// - A point on the other side of the equator keeps the origin's hemisphere: its northing is
///   continued across the equator (no 10 000 km jump).
///
/// Immutable; safe to call from many threads at once.
class MoosUtmGrid {
 public:
  /// Origin in degrees, as MOOS's LatOrigin/LongOrigin. Throws std::invalid_argument unless
  /// both are finite and lat is in [-80, 84] (UTM's range, which MOOSGeodesy's Initialise
  /// also demands). Any longitude convention (286.3 is -73.7).
  MoosUtmGrid(double origin_lon_deg, double origin_lat_deg);

  /// Local metres of a WGS84 point (x grid east, y grid north). Throws std::invalid_argument
  /// naming the point when it is not finite, or lies too far from the origin's zone for UTM
  /// (easting outside [0, 1000] km: about 500 km or more from the zone's central meridian).
  void to_local(double lon_deg, double lat_deg, double& x_m, double& y_m) const;

  int zone() const noexcept { return zone_; }          ///< 1..60
  bool north() const noexcept { return north_; }       ///< the origin's hemisphere
  std::string zone_text() const;                       ///< "18N", "56S"
  double origin_easting_m() const noexcept { return origin_easting_m_; }   ///< in zone()
  double origin_northing_m() const noexcept { return origin_northing_m_; } ///< false northing included

 private:
  int zone_ = 0;
  bool north_ = true;
  double origin_easting_m_ = 0.0;
  double origin_northing_m_ = 0.0;
};

}  // namespace meander
