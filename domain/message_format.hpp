#pragma once
/// Positions, times and lengths in messages, in the user's frame: lon/lat, ISO 8601 UTC and
/// km/h for a geographic mission, planning units otherwise. The search's messages (invalid
/// start or goal, why there is no route) go through it, so a pilot reads the frame the mission
/// was written in.

#include "geo_mapping.hpp"
#include "geometry.hpp"

#include <string>

namespace meander {

struct MessageFormat {
  /// The mission's geographic frame; null (or one without a mapping): planning units.
  const GeoFrame* geo = nullptr;

  bool geographic() const noexcept { return geo != nullptr && geo->mapping != nullptr; }
  /// "(lon -74.15000, lat 39.45000)", or "(x, y)" in planning units.
  std::string point(const Vec2& p) const;
  /// Planning time t: "2024-06-01T06:00:00Z", or the number.
  std::string time(double t) const;
  /// A length: "12.3 km" / "850 m", or the number.
  std::string length(double d) const;
  /// A duration: "5.25 h", or the number.
  std::string duration(double d) const;
  /// A speed: "0.3 m/s", or the number.
  std::string speed(double v) const;
};

}  // namespace meander
