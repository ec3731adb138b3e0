#pragma once
/// Planning frame <-> geographic coordinates: the one seam between planar planning and the
/// geographic forecast grids. Pure interface; the GeographicLib implementation lives in
/// config/geodesy.hpp so that the domain never links a geodesy library.

#include <memory>

namespace meander {

/// Planning frame <-> geographic coordinates.
///
/// The planning frame is local east/north metres about an origin: x grows (roughly) east,
/// y (roughly) north, both in metres. Geographic coordinates are WGS84 longitude and latitude
/// in degrees. How the plane is laid on the Earth (tangent plane, equirectangular, ...) is the
/// implementation's business; it states its own distortion.
///
/// Contract:
/// - `to_geographic` and `to_planar` are inverses of each other wherever both are defined.
/// - A point the mapping cannot represent gives NaN outputs (no exceptions).
/// - Implementations are immutable after construction; every member is safe to call from many
///   threads at once.
class GeoMapping {
 public:
  virtual ~GeoMapping() = default;

  /// Planning-frame point (x_m, y_m) in metres -> longitude and latitude in degrees.
  /// The longitude is in [-180, 180]; consumers map it into their grid's convention.
  virtual void to_geographic(double x_m, double y_m, double& lon_deg, double& lat_deg) const = 0;

  /// Longitude and latitude in degrees -> planning-frame point in metres.
  virtual void to_planar(double lon_deg, double lat_deg, double& x_m, double& y_m) const = 0;

  /// Direction of geographic east at planning-frame point (x_m, y_m), in radians counter-clockwise
  /// from the planning frame's +x axis: the meridian convergence of the local frame at that
  /// point. A velocity (east, north) becomes (x, y) by rotating it by this angle:
  /// x = e cos(a) - n sin(a), y = e sin(a) + n cos(a). Zero everywhere for a frame whose axes are
  /// east and north; about sin(lat) * (lon - lon0) for a tangent plane about (lon0, lat0).
  virtual double east_to_x_angle_rad(double x_m, double y_m) const = 0;
};

/// How a geographic mission's planning frame sits on the Earth and in time: everything an
/// output writer needs to turn planning metres and seconds into WGS84 and UTC.
struct GeoFrame {
  std::shared_ptr<const GeoMapping> mapping;  ///< planning metres <-> WGS84 degrees
  double epoch_unix_s = 0.0;    ///< planning time 0 (s) is this UTC instant (the departure)
  double lon_min_deg = 0.0;     ///< the mission's geographic box, WGS84 degrees
  double lon_max_deg = 0.0;
  double lat_min_deg = 0.0;
  double lat_max_deg = 0.0;
  double origin_lon_deg = 0.0;  ///< the planning frame's origin (MOOS LatOrigin/LongOrigin)
  double origin_lat_deg = 0.0;
};

}  // namespace meander
