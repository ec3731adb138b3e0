#pragma once
/// ROMS output (curvilinear, Arakawa-C staggered, terrain-following s-coordinates) turned into the
/// regular lon/lat, z-level `ForecastGrid` the rest of Meander flies (docs/forecasts.md, ROMS).
/// Part of target meander_forecast. `read_forecast` (config/netcdf_forecast.hpp) dispatches here
/// when a file has the variables `lat_rho`, `lon_rho` and `s_rho`; everything below is reached
/// through it, except the pure pieces (no netCDF), which are public so they can be tested.
///
/// Steps, each documented at its function:
///  1. the rho-point box: the cells of the curvilinear grid that overlap the mission box;
///  2. u (eta_u, xi_u) and v (eta_v, xi_v) averaged to rho points and rotated by `angle` from
///     (xi, eta) to (east, north) (`destagger_rotate`);
///  3. per column, s-levels to depths (`roms_z`, Vtransform 1 or 2) and linear interpolation to a
///     fixed set of depths (`interpolate_column`), NaN below the column's floor;
///  4. bilinear resampling of the quadrilateral cells onto a regular lon/lat grid at about the
///     ROMS spacing (`CurvilinearResampler`), NaN outside the grid and in cells touching land.
///
/// Thread-safety: the pure functions are reentrant. `read_roms_forecast` and `roms_time_span`
/// make netCDF calls on a file the caller opened and must be called with netCDF's process-wide
/// lock held (config/netcdf_forecast.cpp holds it).

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "config/netcdf_forecast.hpp"
#include "domain/forecast_grid.hpp"

namespace meander::roms {

/// True when the open netCDF file `ncid` has variables `lat_rho`, `lon_rho` and `s_rho` (the
/// ROMS layout). Makes only inquiry calls and never throws.
bool is_roms_layout(int ncid) noexcept;

/// Reads the open ROMS file `ncid` (named `path` in errors) with the same options, subsetting
/// and output conventions as `read_forecast`: only the rho-point box covering the options' box
/// (plus one cell for de-staggering), the s-levels the depth limit needs and the time slices of
/// the window are read. `u_var`/`v_var` override the names `u` and `v`; error variables are not
/// supported for ROMS (a ForecastError). Throws ForecastError "<file>: <variable>: <reason>" for
/// a malformed file.
ForecastGrid read_roms_forecast(int ncid, const std::string& path, const ForecastReadOptions& options);

/// The first and last `ocean_time` of the open ROMS file (unix seconds), for
/// `forecast_series_time_span`. Throws ForecastError as read_roms_forecast.
std::pair<double, double> roms_time_span(int ncid, const std::string& path, const ForecastReadOptions& options);

/// The height z (metres, positive up, 0 at mean sea level, so negative in the water) of the
/// s-level with s-coordinate `s` (in [-1, 0]) and stretching `cs` = C(s) (`Cs_r`) in a column
/// of bathymetry `h_m` (> 0, positive down) under the free surface `zeta_m`, with critical depth
/// `hc_m`. ROMS wiki "Vertical S-coordinate" (https://www.myroms.org/wiki/Vertical_S-coordinate),
/// as coded in COAWST Tools/mfiles/rutgers/utility/set_depth.m:
///   Vtransform 1: S = hc*s + (h - hc)*C,       z = S + zeta*(1 + S/h);
///   Vtransform 2: S = (hc*s + h*C)/(hc + h),   z = zeta + (zeta + h)*S.
/// Returns NaN for another vtransform or a non-positive h.
double roms_z(int vtransform, double s, double cs, double h_m, double zeta_m, double hc_m) noexcept;

/// (east, north) = the grid vector (u_xi, v_eta) rotated by `angle_rad` (the angle from east to
/// the xi axis, counter-clockwise): east = u cos a - v sin a, north = u sin a + v cos a.
std::pair<double, double> rotate_to_east_north(double u_xi, double v_eta, double angle_rad) noexcept;

/// De-staggers one level: `u` is ny x (nx-1) (the u-points between rho columns i and i+1), `v`
/// is (ny-1) x nx, both row-major (xi fastest); `angle_rad` and `water` (mask_rho != 0) are
/// ny x nx. Writes east and north at the ny x nx rho points: interior points take the mean of
/// their two faces, the first and last column (row) the one face they have (as ROMSTOOLS'
/// uv2rho and rotate_vector_roms.py do), then the rotation above. A NaN face next to land counts
/// as 0 (the no-normal-flow wall ROMS imposes there); a rho point on land, or with a NaN face
/// between two water points, is NaN in both components.
void destagger_rotate(std::size_t ny, std::size_t nx, const std::vector<double>& u,
                      const std::vector<double>& v, const std::vector<double>& angle_rad,
                      const std::vector<unsigned char>& water, std::vector<double>& east,
                      std::vector<double>& north);

/// Linear interpolation of one column's values `value` at depths `depth_m` (metres below the
/// surface, ascending, one per s-level from the top) to `target_m`. Targets above the top level
/// take the top value, targets between the deepest level and `floor_m` the deepest value, targets
/// below `floor_m` (and every target if the column has no valid value) NaN. A NaN value at one
/// level makes the targets it touches NaN.
void interpolate_column(const std::vector<double>& depth_m, const std::vector<double>& value,
                        double floor_m, const std::vector<double>& target_m, std::vector<double>& out);

/// The fixed depths (metres, positive down) ROMS columns are interpolated to: 0, 2, 5, 10, 15,
/// 20, 25, 30, 40, 50, 60, 75, 100, 125, 150, 200, 250, 300, 400, 500, 600, 750, 1000, 1250,
/// 1500, 2000, 2500, 3000, 4000, 5000, 6000, 8000, 11000 (a reader keeps those down to the
/// deepest floor in the box, and to the depth limit plus one level).
const std::vector<double>& standard_depths_m();

/// Bilinear resampling from a curvilinear grid of ny x nx points (row-major, xi fastest) onto a
/// regular lon/lat grid. Each target point is located by rasterising every quadrilateral cell
/// (corners (j,i), (j,i+1), (j+1,i+1), (j+1,i)) over the target points inside its lon/lat bounding
/// box (the regular target grid is its own bucket index, so the cost is one pass over the cells
/// plus the targets), then inverting the cell's bilinear map by Newton's method in a local
/// equirectangular metric. A target in no cell is outside (NaN).
class CurvilinearResampler {
 public:
  /// `lon_deg`/`lat_deg`: the source points (ny x nx, finite, longitudes continuous: no seam);
  /// `target_lon_deg`/`target_lat_deg`: ascending regular axes in the same longitude convention.
  CurvilinearResampler(std::size_t ny, std::size_t nx, const std::vector<double>& lon_deg,
                       const std::vector<double>& lat_deg, std::vector<double> target_lon_deg,
                       std::vector<double> target_lat_deg);

  /// `src` (ny x nx) resampled to the target (target_lat.size() x target_lon.size(), lon
  /// fastest): bilinear in the containing cell; NaN when the target lies in no cell or any of the
  /// cell's 4 corners is NaN (land is never interpolated into water).
  void resample(const std::vector<double>& src, std::vector<double>& out) const;

  /// How many targets lie inside some cell.
  std::size_t inside_count() const noexcept;
  /// The (s, t) cell coordinates in [0, 1]^2 found for target (jt, it), and its cell's corner
  /// (j, i); false when outside. For tests.
  bool locate(std::size_t jt, std::size_t it, std::size_t& j, std::size_t& i, double& s,
              double& t) const noexcept;

 private:
  struct Hit {
    std::size_t cell = static_cast<std::size_t>(-1);  ///< j * nx + i of the cell's first corner
    double s = 0.0;                                    ///< along xi, 0 at i, 1 at i+1
    double t = 0.0;                                    ///< along eta, 0 at j, 1 at j+1
  };
  std::size_t ny_, nx_;
  std::vector<double> tlon_, tlat_;
  std::vector<Hit> hits_;
};

}  // namespace meander::roms
