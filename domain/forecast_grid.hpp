#pragma once
/// A gridded ocean-current forecast as plain data: what the netCDF reader produces and the
/// gridded current field consumes. Pure C++: no netCDF types.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace meander {

/// Velocities on a regular longitude/latitude grid, at depth levels and forecast times.
///
/// Conventions (the reader normalises every file to them):
/// - `lon_deg` strictly ascending, in [-180, 360) and spanning less than 360 degrees; the
///   reader keeps the file's own range (0..360 or -180..180) and consumers map longitudes.
/// - `lat_deg` strictly ascending, in [-90, 90].
/// - `depth_m` strictly ascending, metres positive down; a single level for surface-only data.
/// - `time_s` strictly ascending, seconds since 1970-01-01T00:00:00Z (UTC).
/// - `u_mps`, `v_mps`: eastward and northward velocity in m/s, float, laid out
///   [time][depth][lat][lon] (lon fastest). NaN marks land or missing data (fill values,
///   missing_value, out-of-range values after unpacking).
/// - `u_err_mps`, `v_err_mps`: optional error standard deviations in m/s, same layout, or empty.
struct ForecastGrid {
  std::vector<double> lon_deg;
  std::vector<double> lat_deg;
  std::vector<double> depth_m;
  std::vector<double> time_s;
  std::vector<float> u_mps;
  std::vector<float> v_mps;
  std::vector<float> u_err_mps;
  std::vector<float> v_err_mps;
  std::vector<std::string> sources;  ///< files the data came from, oldest run first
  /// The newest contributing file's forecast run (issue) time, seconds since
  /// 1970-01-01T00:00:00Z; NaN when no file says (read_forecast_series sets it).
  double run_time_s = std::numeric_limits<double>::quiet_NaN();

  std::size_t nx() const noexcept { return lon_deg.size(); }
  std::size_t ny() const noexcept { return lat_deg.size(); }
  std::size_t nz() const noexcept { return depth_m.size(); }
  std::size_t nt() const noexcept { return time_s.size(); }
  std::size_t index(std::size_t t, std::size_t z, std::size_t j, std::size_t i) const noexcept {
    return ((t * nz() + z) * ny() + j) * nx() + i;
  }
};

}  // namespace meander
