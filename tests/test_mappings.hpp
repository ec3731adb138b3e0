#pragma once
/// Geographic mappings with known answers, shared by the gridded-field and clearance tests.

#include "domain/geo_mapping.hpp"
#include "domain/geometry.hpp"

#include <cmath>

namespace meander::test {

/// x = R cos(lat0) (lon - lon0), y = R (lat - lat0) (radians), axes east and north: linear, so
/// the lookup table reproduces it to rounding, lon/lat of every point are known exactly and a
/// planning-frame segment is a straight lon/lat line.
class EquirectangularMapping final : public GeoMapping {
 public:
  static constexpr double kEarthRadiusM = 6371000.0;
  EquirectangularMapping(double lon0_deg, double lat0_deg)
      : lon0_(lon0_deg),
        lat0_(lat0_deg),
        kx_(kEarthRadiusM * std::cos(lat0_deg * kPi / 180.0) * kPi / 180.0),
        ky_(kEarthRadiusM * kPi / 180.0) {}
  void to_geographic(double x, double y, double& lon, double& lat) const override {
    lon = lon0_ + x / kx_;
    lat = lat0_ + y / ky_;
  }
  void to_planar(double lon, double lat, double& x, double& y) const override {
    x = (lon - lon0_) * kx_;
    y = (lat - lat0_) * ky_;
  }
  double east_to_x_angle_rad(double, double) const override { return 0.0; }
  double kx() const { return kx_; }  ///< metres per degree of longitude
  double ky() const { return ky_; }  ///< metres per degree of latitude

 private:
  double lon0_, lat0_, kx_, ky_;
};

}  // namespace meander::test
