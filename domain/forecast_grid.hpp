#pragma once
/// A gridded ocean-current forecast as plain data: what the netCDF reader produces and the
/// gridded current field consumes. Pure C++: no netCDF types.

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace meander {

/// How a file stores one velocity variable: what `meander bench forecast FILE` reports to tell
/// a well chunked download from a badly chunked one. Pure data (no netCDF types).
struct VariableStorage {
  struct Dimension {
    std::string name;
    std::string axis;        ///< "longitude", "latitude", "depth", "time", or "" (unknown)
    std::size_t length = 0;  ///< points in the file
    std::size_t chunk = 0;   ///< chunk length along it; 0: not chunked (contiguous storage)
    std::size_t kept = 0;    ///< points the read kept; 0: not recorded
    std::size_t chunks_touched = 0;  ///< chunks the kept points lie in; 0: not recorded
  };
  std::string name;                ///< the variable's name in the file
  std::string type;                ///< its stored type: "short", "float", ...
  std::vector<Dimension> dims;     ///< in the variable's dimension order
  bool chunked = false;            ///< false: contiguous (always so in netCDF classic files)
  int deflate_level = 0;           ///< 0: not compressed
  bool shuffle = false;
};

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
  /// Who made the forecast, from the newest contributing file's global attributes
  /// (config/forecast_provider.hpp: one cleaned line of at most 160 bytes, empty when the file
  /// names nobody) and the cleaned attributes it was made from (name, value).
  std::string provider;
  std::vector<std::pair<std::string, std::string>> provider_attributes;
  /// What the reader noticed that deserves a warning but is no error (files of one series
  /// naming different providers); one cleaned line each.
  std::vector<std::string> warnings;
  /// How the file stores the velocity variables (eastward, northward) and what the read kept
  /// of them; of the newest contributing file for a series.
  std::vector<VariableStorage> velocity_storage;

  std::size_t nx() const noexcept { return lon_deg.size(); }
  std::size_t ny() const noexcept { return lat_deg.size(); }
  std::size_t nz() const noexcept { return depth_m.size(); }
  std::size_t nt() const noexcept { return time_s.size(); }
  std::size_t index(std::size_t t, std::size_t z, std::size_t j, std::size_t i) const noexcept {
    return ((t * nz() + z) * ny() + j) * nx() + i;
  }
};

}  // namespace meander
