#pragma once
/// Ocean-current forecast files (netCDF, CF conventions) turned into `ForecastGrid` values.
/// docs/forecasts.md documents the supported layouts, the discovery rules and every error.
///
/// Thread-safety: netCDF-C is not thread-safe. Every function here takes one process-wide lock
/// around its netCDF calls, so calls from several threads are serialised (safe, not parallel).
/// Nothing else in the process may call netCDF-C concurrently with them.

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "domain/enum_names.hpp"
#include "domain/forecast_grid.hpp"

namespace meander {

/// A forecast file that cannot be used. what() reads "<file>: <item>: <reason>", where the item is
/// a variable ("water_u"), an attribute ("water_u:units"), a dimension ("dimension xi_u") or a
/// global attribute (":bulletin_date"), for example
/// "gom.nc: water_u:units: unsupported velocity unit 'knots' (expected m/s or cm/s)".
/// Errors about the file as a whole (not netCDF, truncated) have an empty item and read
/// "<file>: <reason>".
class ForecastError : public std::runtime_error {
 public:
  ForecastError(std::string file, std::string item, const std::string& reason);
  const std::string& file() const noexcept { return file_; }
  const std::string& item() const noexcept { return item_; }

 private:
  std::string file_;
  std::string item_;
};

/// What to read from a forecast file. Every field is optional.
struct ForecastReadOptions {
  /// Velocity variable names; empty = discover (standard_name, then usual names).
  std::string u_var;
  std::string v_var;
  /// Error standard-deviation variables (same dimensions and units rules as the velocities);
  /// empty = none, and the grid's `u_err_mps`/`v_err_mps` stay empty. Set both or neither.
  std::string u_err_var;
  std::string v_err_var;

  /// Bounding box, degrees. Longitudes in either convention (-180..180 or 0..360); the box runs
  /// east from `lon_min_deg` to `lon_max_deg` (so 350..10 or -10..10 both cross Greenwich). Set
  /// both longitudes or neither, and both latitudes or neither. The reader keeps the grid points
  /// inside the box plus one more on each side (so interpolation covers the whole box). A box
  /// that does not overlap the file is a ForecastError.
  std::optional<double> lon_min_deg;
  std::optional<double> lon_max_deg;
  std::optional<double> lat_min_deg;
  std::optional<double> lat_max_deg;
  /// Keep the depth levels <= depth_max_m (metres, positive down) and the first level below.
  std::optional<double> depth_max_m;
  /// Time window, seconds since 1970-01-01T00:00:00Z. Keeps the slices inside the window plus
  /// one more on each side. A window entirely outside the file keeps the nearest slice, so the
  /// planner reports "forecast does not cover t" as a status instead of failing to load.
  std::optional<double> time_min_s;
  std::optional<double> time_max_s;

  /// Memory for one block of packed values while a variable is read, bytes (besides the float
  /// grid returned); 0 = 32 MiB. The reader reads one row of the file's time chunks per block
  /// when it fits (one slice for contiguous storage), else splits each row into blocks and sizes the variable's chunk cache to hold
  /// the row (up to 256 MiB), so no chunk is decompressed twice either way.
  std::size_t read_block_bytes = 0;
};

/// Reads one forecast file into a grid normalised to the `ForecastGrid` conventions.
///
/// Discovers the velocity variables and their coordinates whatever their names and dimension
/// order, unpacks (scale_factor, add_offset), turns _FillValue/missing_value/valid_* and NaN into
/// NaN, converts units to m/s and times to unix seconds, flips descending axes, and reads only
/// the hyperslab the options ask for, in blocks aligned to the file's chunks, in the file's own
/// packed type.
/// Throws ForecastError for anything it cannot read or does not support (see docs/forecasts.md)
/// and std::invalid_argument for inconsistent options (a NaN bound, min > max, half a box).
ForecastGrid read_forecast(const std::string& path, const ForecastReadOptions& options = {});

/// Reads files of one series and joins them in time.
///
/// Order: every file's forecast run time is taken from, first found, a variable with
/// standard_name `forecast_reference_time` (its latest value), the `time_origin` attribute of a
/// HYCOM `tau` variable, or the global attributes `forecast_reference_time`, `bulletin_date`
/// (Copernicus) or `time_origin`. When every file has a run time the files are ordered by it
/// (ties keep list order); otherwise by list order (later in the list = newer run).
/// Joining: a newer run replaces every older slice whose time lies within the newer file's first
/// and last time; older slices outside that span are kept. `sources` lists the files that
/// contribute a slice, oldest run first.
/// Split files: a file holding only the eastward velocity (found as read_forecast finds it) is
/// paired with the file holding only the northward velocity for the same times (1 s) and run
/// (when both say), and the pair is read as one forecast (`sources` lists both, u-file first);
/// its u_err_var is read from the u-file, v_err_var from the v-file. A pair joins in time as one
/// file does, at the list position of its later file.
/// Provider: `provider` and `provider_attributes` are the newest contributing file's
/// (config/forecast_provider.hpp; read_forecast fills them too); files that name different
/// providers add a line to `warnings` (not an error).
/// Throws ForecastError when the grids differ in longitude, latitude, depth or error variables
/// (naming both files), when a file holding one component has no partner (naming it and the
/// missing component; and the other component's file that does not fit, and why), when two
/// files fit one partner, and when the files of a pair differ in their grid (naming both);
/// std::invalid_argument for an empty list.
ForecastGrid read_forecast_series(const std::vector<std::string>& paths,
                                  const ForecastReadOptions& options = {});

/// How read_forecast_series would group `paths`, from their headers and time axes only (no
/// velocity is read; the box and time window of `options` are not used, the variable names are).
struct ForecastSeriesGroups {
  /// One file holding both components, or a u-file and then its v-file; in list order of each
  /// group's last file.
  std::vector<std::vector<std::string>> groups;
  /// Files holding one component whose partner is not among `paths`, in list order.
  std::vector<std::string> unpaired;
};
/// Throws ForecastError for a file that cannot be read and for two files fitting one partner
/// (as read_forecast_series); a file without partner is listed in `unpaired`, not an error.
/// For the daemon, which keeps a u-file until its v-file arrives.
ForecastSeriesGroups group_forecast_series(const std::vector<std::string>& paths,
                                           const ForecastReadOptions& options = {});

/// The first and last time (seconds since 1970-01-01T00:00:00Z) the series of `paths` covers
/// as a whole, whatever options.time_min_s/time_max_s say: the earliest first time and the
/// latest last time over the files (joining never removes a file's ends). Reads only the
/// velocity variables' time coordinates (found with options.u_var/v_var as read_forecast_series
/// does: the eastward velocity's, else, in a file holding only the northward velocity, its);
/// a file without a time axis counts as time 0. For messages that must name a file's true
/// coverage when a time window kept only part of it. Throws ForecastError as read_forecast.
std::pair<double, double> forecast_series_time_span(const std::vector<std::string>& paths,
                                                    const ForecastReadOptions& options = {});

/// Parses CF time units "<unit> since <reference>".
///
/// Units: seconds (s, sec, secs, second), minutes (min, mins, minute), hours (h, hr, hrs, hour),
/// days (d, day), weeks and milliseconds; months and years are rejected (no fixed length).
/// Reference: "YYYY-MM-DD", optionally followed by " " or "T" and "hh[:mm[:ss[.fff]]]", then an
/// optional zone "Z", "UTC", "GMT", "+hh", "+hh:mm" or "+hhmm" (east of UTC positive).
/// Calendar: "standard"/"gregorian" (Julian before 1582-10-15, as CF defines them),
/// "proleptic_gregorian", "julian" (Julian throughout), or empty; every other calendar (noleap,
/// 365_day, all_leap, 366_day, 360_day, none) is rejected because its dates cannot be mapped to
/// UTC.
/// Returns (seconds per unit, reference epoch in seconds since 1970-01-01T00:00:00Z).
/// Throws std::invalid_argument with the reason.
std::pair<double, double> parse_cf_time_units(const std::string& units,
                                              const std::string& calendar = "standard");

/// A deterministic synthetic forecast for examples and tests.
struct SyntheticForecastSpec {
  /// hycom: netCDF classic (64-bit offset), dims (time, depth, lat, lon), `water_u`/`water_v`
  ///   short with scale_factor 0.001f, _FillValue and missing_value -30000, units "m/s".
  /// copernicus: netCDF-4 (deflated), dims (time, depth, latitude, longitude), `uo`/`vo` float
  ///   with _FillValue 1e20f, units "m s-1", global attribute `bulletin_date`.
  enum class Layout { hycom, copernicus };
  Layout layout = Layout::hycom;
  /// Regular grid: lon0..lon1 in nlon points and lat0..lat1 in nlat points (either direction;
  /// descending values are written as given), degrees.
  double lon0_deg = 0.0;
  double lon1_deg = 1.0;
  double lat0_deg = 0.0;
  double lat1_deg = 1.0;
  int nlon = 2;
  int nlat = 2;
  /// Depth levels, metres positive down; empty = no depth dimension (surface-only variables).
  std::vector<double> depths_m{0.0};
  int ntimes = 1;                                              ///< >= 1
  double dt_hours = 1.0;                                       ///< time step, hours
  std::string time_units = "hours since 2000-01-01 00:00:00";  ///< CF units of the time axis
  double start_hours = 0.0;                                    ///< first time, in `time_units`
  /// Velocity (u, v) in m/s at (lon_deg, lat_deg, depth_m, unix seconds). Required. NaN (e.g.
  /// below the sea floor) is written as the fill value.
  std::function<std::pair<double, double>(double, double, double, double)> velocity_mps;
  /// Land mask (written as fill values); empty = all water.
  std::function<bool(double, double)> is_land;
  /// Run time for `bulletin_date` (copernicus) or the `tau:time_origin` attribute (hycom),
  /// "YYYY-MM-DD hh:mm:ss"; empty = none written.
  std::string run_time;
  /// More global text attributes (name, value), written after the layout's own (which include
  /// `title` "meander synthetic forecast"; a `title` here replaces it), e.g. a provider's
  /// `institution`, `source` and `experiment`.
  std::vector<std::pair<std::string, std::string>> global_attributes;
};

/// Writes `spec` to `path` (overwriting it) with netCDF-C. Values outside the packed range of
/// the hycom layout are clamped. Throws std::invalid_argument for an inconsistent spec and
/// ForecastError when the file cannot be written.
void write_synthetic_forecast(const std::string& path, const SyntheticForecastSpec& spec);

/// "hycom" or "copernicus" (`meander forecast synth --layout`).
const char* to_string(SyntheticForecastSpec::Layout l) noexcept;
template <>
std::optional<SyntheticForecastSpec::Layout> from_string<SyntheticForecastSpec::Layout>(std::string_view text) noexcept;

}  // namespace meander
