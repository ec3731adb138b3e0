#pragma once
/// A gridded ocean forecast as a CurrentField in the planning frame: depth-band averaged once at
/// construction, then bilinear in longitude/latitude and linear in time.

#include "current_field.hpp"
#include "forecast_grid.hpp"
#include "geo_mapping.hpp"
#include "geometry.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// How a GriddedField reads its forecast.
struct GriddedFieldOptions {
  /// Planning time 0 is this UTC instant, seconds since 1970-01-01T00:00:00Z; field time t
  /// (seconds) is the instant epoch_unix_s + t.
  double epoch_unix_s = 0.0;
  /// Outside the forecast's times: false -> FieldStatus::outside_time; true -> the first slice
  /// holds before the forecast and the last one after it.
  bool hold_last_slice = false;
  /// Spacing (metres, > 0) of the precomputed planning-frame -> geographic lookup table.
  double table_spacing_m = 500.0;
  /// Models put their first level at the centre of the top layer (Copernicus: 0.494 m). When the
  /// shallowest level is at most this deep (metres, >= 0), it also stands for the water above
  /// it, so a band may start at the surface; otherwise a band above the shallowest level is
  /// outside the grid's depth range.
  double surface_layer_m = 1.0;
  /// How far above the sea floor (metres, >= 0) a glider turns when its dive profile reaches
  /// deeper than the water: its altimeter triggers the inflection this high off the bottom.
  /// Slocum gliders are typically set to 5-20 m; 10 m is the middle of that range, and a
  /// larger value only makes the planner more conservative near the floor.
  double altimeter_margin_m = 10.0;
  /// Least thickness (metres, >= 0) of water a profile cut by the floor must still leave to fly:
  /// a column where floor - altimeter_margin_m - top_m < min_water_m is land for that profile.
  /// 5 m: a dive needs a few metres to pitch over and build speed before the next inflection,
  /// so with the default margin a profile from the surface needs a column at least 15 m deep
  /// (coastal gliders rarely fly shallower).
  double min_water_m = 5.0;
};

/// A ForecastGrid as a time-varying 2-D current field in the planning frame (metres, seconds,
/// m/s), over a rectangle of the planning frame and a depth band.
///
/// Construction (all the work; the grid and the mapping are not referenced afterwards):
/// - Depth: for every (time, lat, lon) the velocity is averaged over the band the glider flies
///   there, of the piecewise-linear profile between depth levels (trapezoids / the flown
///   thickness); a band inside one level interval interpolates; a single depth interpolates
///   linearly at that depth.
/// - The sea floor, to the floor: forecast files mark levels below the sea floor as missing. A
///   column's floor (per time sample) is the deepest valid level above its first NaN level;
///   the true floor lies between that level and the NaN one, and the shallower end is taken
///   (conservative). A glider told to dive deeper than the water turns altimeter_margin_m above
///   the floor, so in a column with floor f the band flown is
///   [top_m, min(bottom_m, f - altimeter_margin_m)], averaged with that band's trapezoid weights:
///   * f - altimeter_margin_m >= bottom_m (the band lies inside the water column), or no level
///     of the column is NaN: the band itself, with the same weights and arithmetic as the
///     whole grid (bit-identical to a field without floors);
///   * otherwise, when f - altimeter_margin_m - top_m < min_water_m (too little water, or
///     the top below the floor or within the margin of it), or the shallowest level is NaN:
///     land for this band (NaN sample), for velocity(), is_land() and the land cells alike;
///   * otherwise the band flown to the floor, [top_m, f - altimeter_margin_m].
///   A NaN level above the floor (missing data) counts as the floor: a column is never
///   averaged across a gap. A bottom_m below the grid's deepest level is accepted: a column
///   with data at every level is averaged over [top_m, deepest level] — the glider flies
///   deeper, where the grid says nothing, and a file cut short of the dive misrepresents it —
///   and a column with a floor as above. Weights are held per floor level (nz + 1 rows of nz,
///   built once), not per column; only the band averages are kept, as float (u, v) pairs:
///   nt * ny * nx * 8 bytes, whatever nz is.
/// - Forecast error (optional): when the grid has u_err_mps and v_err_mps (error standard
///   deviations of the east and north components), they are band-averaged with the same weights
///   and kept as a second array of float (err_e, err_n) pairs, another nt * ny * nx * 8 bytes;
///   without them nothing is stored. The weights are the velocity's, per column: the floor is
///   the velocity's. An error sample is NaN where any level its column's weights need has a NaN
///   or negative error, or where the velocity sample is NaN. A NaN error only affects
///   velocity_and_error(), which then says land; velocity() never reads the errors.
///   The weighted mean of the levels' standard deviations is the band mean's standard
///   deviation when the levels' errors are fully correlated and an upper bound of it otherwise
///   (sd(sum w_k X_k) <= sum w_k sd(X_k) for w_k >= 0): conservative, like the rotation below.
/// - A single-level grid is a surface (or single-depth) current: any valid band is accepted
///   and that level is used as it is.
/// - Position: a lookup table of longitude, latitude and the east direction (cos, sin of
///   GeoMapping::east_to_x_angle_rad) at nodes spaced at most table_spacing_m over the planning
///   bounds plus one node of margin, one GeoMapping::to_geographic call per node. velocity()
///   interpolates it bilinearly and never calls the mapping. Its position error against
///   LocalCartesianMapping is dominated by the parallels' bow in the tangent plane,
///   h^2 tan(lat) / (8 R) for spacing h: measured over 200 km x 200 km at 40N, 4.2 mm at 500 m
///   (1.0 mm at 250 m, 17 mm at 1 km), east direction within 2e-10 rad
///   (tests/gridded_field_tests.cpp); a mapping linear in x, y is reproduced to rounding.
///
/// One velocity() evaluation reads 4 table nodes (4 doubles each) and 16 floats of forecast: the
/// 4 grid corners of the lon/lat cell x the 2 forecast times bracketing t x (u, v), stored as
/// 8 (u, v) pairs, the two lon-neighbours of each pair adjacent in memory. The paper's
/// "3-5 sampling points" per interpolation (Eichhorn & Kremer, section II) are of the same
/// order; here they are one branch-light loop of tens of nanoseconds, far too little work to
/// hand to other threads: parallelism belongs to edges, parameter sets and departures.
/// With only one slice in use (held, or a single forecast time) 8 floats are read.
/// velocity_and_error() reads as many error floats again, from their own array.
///
/// Statuses:
/// - outside_space: (x, y) outside the planning bounds, or its lon/lat outside the grid (a grid
///   that closes around the globe wraps across its seam);
/// - outside_time: epoch + t before the first or after the last forecast time (unless
///   hold_last_slice);
/// - land: any of the 4 corners at either of the 2 bracketing times is NaN, even with weight 0
///   (conservative: an edge never crosses land or missing data);
/// - ok: out = the interpolated (east, north) velocity rotated into planning-frame (x, y).
///
/// velocity_and_error() interpolates the error exactly like the velocity (same cell, weights and
/// statuses, plus land where any needed error corner is NaN) and expresses it in the planning
/// frame conservatively. With the interpolated direction of east (c, s) = (cos a, sin a), the
/// planning components are x = c E - s N and y = s E + c N for east/north errors E, N with
/// standard deviations e, n and any correlation rho in [-1, 1]:
///   sd(x) = sqrt(c^2 e^2 + s^2 n^2 - 2 c s rho e n) <= |c| e + |s| n =: err_x,
///   sd(y) = sqrt(s^2 e^2 + c^2 n^2 + 2 c s rho e n) <= |s| e + |c| n =: err_y,
/// attained by x at rho = -sign(c s) and by y at rho = sign(c s). So err is an upper bound of
/// the rotated components' standard deviations whatever the (unknown) correlation of the
/// forecast's east and north errors, and tight; for a = 0 (mod 90 degrees) it is the exact
/// rotation, e.g. a = 90 degrees swaps the components. See max_error_speed() for |err|.
///
/// Longitudes from the mapping are wrapped into the grid's own range [lon_0, lon_0 + 360), so
/// 0..360 and -180..180 grids both work with either sign of longitude.
///
/// Immutable after construction; every const member is safe to call from many threads at once.
class GriddedField final : public CurrentField {
 public:
  /// Throws std::invalid_argument, naming the offending item, when: an axis is empty, not
  /// finite or not strictly ascending (lon and lat need >= 2 points, lon spans < 360 degrees,
  /// lat within [-90, 90]); u_mps/v_mps do not have nt * nz * ny * nx values; the band is not
  /// finite, has top_m < 0 or top_m > bottom_m, or its top lies outside the grid's depth range
  /// (above the shallowest level, unless that is a surface layer, or below the deepest; the
  /// bottom may lie below the deepest level: see Depth above);
  /// only one of u_err_mps/v_err_mps is non-empty, or they are non-empty without nt * nz * ny * nx
  /// values each;
  /// planning_bounds_m is not valid(); an option is out of range; the lookup table would exceed
  /// 50 million nodes; or the mapping gives a non-finite result at a table node.
  GriddedField(const ForecastGrid& grid, DepthBand band, const GeoMapping& map,
               Rect planning_bounds_m, GriddedFieldOptions opt);

  /// Velocity in m/s in the planning frame at (x, y) metres and field time t seconds.
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override;
  /// velocity() and the forecast's error standard deviations in the planning frame (m/s, the
  /// conservative rotation above). Statuses as velocity(), and land where any of the error
  /// corners it needs is NaN. With error data, vel and err are written only when the result is
  /// ok; without (has_error() false), err is 0 (the CurrentField default) and vel as velocity().
  FieldStatus velocity_and_error(double x, double y, double t, Vec2& vel,
                                 Vec2& err) const noexcept override;
  /// An upper bound of |err| from velocity_and_error (m/s): H * A, where H is the largest
  /// hypot(err_e, err_n) over the stored error samples at which the velocity is also valid and
  /// A = max (|cos a| + |sin a|) over the lookup-table nodes. The interpolated error is a convex
  /// combination of samples (|(e, n)| <= H), the interpolated (cos a, sin a) one of nodes
  /// (|c| + |s| <= A), and the rotation matrix [[|c|, |s|], [|s|, |c|]] has norm |c| + |s|; so
  /// |err| <= A H. A is 1 for a mapping whose east is a planning axis and at most sqrt(2) (east
  /// at 45 degrees). 0 without error data.
  double max_error_speed() const noexcept override { return max_error_speed_; }
  /// True when the field holds forecast error data (the grid had u_err_mps and v_err_mps).
  bool has_error() const noexcept { return !err_mps_.empty(); }
  /// Largest |c| over all stored band-averaged samples (m/s). Interpolation is a convex
  /// combination and the interpolated rotation cannot lengthen a vector, so this is a true bound.
  double max_speed() const noexcept override { return max_speed_; }
  /// Smallest interval between forecast times (s); +inf for a single time.
  double time_scale() const noexcept override { return time_scale_; }
  /// 1/20 of the smaller grid spacing, in metres at the grid's centre latitude.
  double gradient_step() const noexcept override { return gradient_step_m_; }
  /// E.g. "gridded forecast 400x400 points, 48 times 2024-06-01T00:00Z..2024-06-03T00:00Z,
  /// band 0-100 m" (lon x lat points; "depth 20 m" for a single-depth band).
  std::string describe() const override;

  /// Exact clearance of the planning-frame segment a_m -> b_m (metres) against the field's land
  /// cells. A land cell is a lon/lat cell of the grid (between two adjacent longitudes, or
  /// across the seam of a grid closing the globe, and two adjacent latitudes) with any of its 4
  /// corners NaN at any forecast time: wherever velocity() could answer `land` for a point of
  /// the cell at some time, the whole cell is land at every time (conservative; a point on a
  /// land cell's boundary is also land for velocity(), but a segment that only touches it there
  /// is clear). Errors are not consulted: a NaN error over a valid velocity (land for
  /// velocity_and_error() only) does not make a land cell. Computed once at construction, one
  /// byte per cell.
  ///
  /// The segment is clear when it does not enter the interior of any land cell: an exact
  /// supercover test, each cell whose closed rectangle meets the segment's bounding box tested
  /// with exact open-interval clipping, so a segment along a cell edge, through a corner, or
  /// ending on an edge of a land cell is clear. A touch within 1e-9 of a cell's width counts as
  /// touching, not entering (rounding of the lookup table).
  ///
  /// A piece of the segment along a cell edge shared by two land cells (land on both sides,
  /// land for velocity() all along it) is not clear; along an edge with sea or the grid's
  /// outside on one side it is.
  ///
  /// Lon/lat approximation: the path velocity() sees is the lookup table's image of the
  /// straight planning segment, a slightly curved line in lon/lat (bilinear between table
  /// nodes). It is tested as the polyline through the images of points at most half the table
  /// spacing apart (250 m by default). The image departs from that polyline by at most about
  /// the table's own interpolation error, h^2 tan(lat) / (8 R) for table spacing h (the
  /// parallels' bow, see the table above): measured 4.1 mm at 40 N with the default 500 m table
  /// (tests/clearance_tests.cpp), about 7 mm at 60 N; a linear mapping is reproduced to rounding.
  /// The same bound holds against the mapping's true image of the segment (the legs are short:
  /// a straight tangent-plane line bows from the lon/lat chord by L^2 tan(lat) / (8 R), 3.4 m
  /// over L = 14 km, which is why the segment is subdivided rather than mapped end to end). A
  /// cell entered by less than that may be missed: far below the forecast's resolution of the
  /// coast (kilometres) and the glider's navigation error (tens of metres).
  ///
  /// False also when an end point is not finite or lies outside the planning bounds (the field
  /// cannot vouch for the segment). Cells outside the grid are not land (velocity() says
  /// outside_space there, and the edge fails on it). Cost: one table lookup per piece plus a
  /// few cells per piece; no velocity evaluation.
  bool segment_clear(const Vec2& a_m, const Vec2& b_m) const noexcept override;

  /// Whether lon/lat cell (i, j) is a land cell in the sense of segment_clear: i in
  /// [0, land_cells_lon()) (the last is the seam cell of a periodic grid), j in [0, ny - 1).
  /// False outside those ranges.
  bool land_cell(std::size_t i, std::size_t j) const noexcept;
  /// Number of lon/lat cells along longitude: nx - 1, or nx for a grid closing the globe.
  std::size_t land_cells_lon() const noexcept { return lon_edges_deg_.size() - 1; }
  /// Number of land cells.
  std::size_t land_cell_count() const noexcept { return land_cell_count_; }

  /// True when (x_m, y_m) lies in the planning bounds and the grid, and all four corners of its
  /// lon/lat cell are NaN at the first forecast time: for drawing land and masking graph cells.
  /// Outside the planning bounds or the grid it is false (velocity() says outside_space there).
  bool is_land(double x_m, double y_m) const noexcept;

  /// The geographic position velocity() uses for planning point (x_m, y_m): the lookup table's
  /// interpolated longitude (degrees, in [-180, 180)), latitude (degrees) and direction of east
  /// (radians from +x). False, outputs untouched, outside the planning bounds.
  bool table_position(double x_m, double y_m, double& lon_deg, double& lat_deg,
                      double& east_angle_rad) const noexcept;

  /// The planning-frame rectangle the field answers for (metres).
  Rect planning_bounds() const noexcept { return bounds_; }
  /// First and last forecast time, seconds since 1970-01-01T00:00:00Z.
  double first_time_unix_s() const noexcept { return time_.values.front(); }
  double last_time_unix_s() const noexcept { return time_.values.back(); }
  /// The band this field averages over (metres).
  DepthBand band() const noexcept { return band_; }
  std::optional<DepthBand> depth_band() const noexcept override { return band_; }
  /// Bytes held by the field: band-averaged samples (and errors, when present), lookup table and
  /// axes.
  std::size_t stored_bytes() const noexcept;

 private:
  /// A strictly ascending axis with an O(1) path when it is uniform within 1e-9 relative.
  struct Axis {
    std::vector<double> values;
    bool uniform = false;
    double inv_step = 0.0;
    /// Wraps past the last value to the first + period (a longitude axis closing the globe).
    bool periodic = false;
    double period = 0.0;
    /// Cell (i0, i1) and weight w in [0, 1] of i1 for q; false when q is outside the axis.
    bool locate(double q, std::size_t& i0, std::size_t& i1, double& w) const noexcept;
  };
  /// One lookup-table node: geographic position (lon unwrapped to be continuous over the
  /// table) and the direction of east in the planning frame.
  struct TableNode {
    double lon_deg;
    double lat_deg;
    double cos_a;
    double sin_a;
  };

  bool table_lookup(double x, double y, double& lon_deg, double& lat_deg, double& cos_a,
                    double& sin_a) const noexcept;
  bool locate_space(double x, double y, std::size_t& i0, std::size_t& i1, double& wi,
                    std::size_t& j0, std::size_t& j1, double& wj, double& cos_a,
                    double& sin_a) const noexcept;

  /// Whether the lon/lat segment p -> q (degrees, longitude in the grid's range or shifted by
  /// a multiple of 360 as it comes) enters the interior of a land cell.
  bool lonlat_piece_clear(double p_lon, double p_lat, double q_lon, double q_lat) const noexcept;

  /// The time slices bracketing field time t and the weight of k1; false when outside_time.
  bool locate_time(double t, std::size_t& k0, std::size_t& k1, double& wt) const noexcept;

  Axis lon_;
  Axis lat_;
  Axis time_;
  DepthBand band_;
  Rect bounds_;
  GriddedFieldOptions opt_;
  /// Band-averaged (u, v) pairs, m/s, laid out [time][lat][lon][component]; NaN = land/missing.
  std::vector<float> uv_mps_;
  /// Band-averaged error standard deviations (err_e, err_n), m/s, laid out like uv_mps_; empty
  /// without error data. A separate array, so that velocity() reads no more memory than before.
  std::vector<float> err_mps_;
  /// Cell edges along longitude: the grid's longitudes, plus lon_0 + 360 for a grid closing the
  /// globe (the seam cell); cell i lies between lon_edges_deg_[i] and lon_edges_deg_[i + 1].
  std::vector<double> lon_edges_deg_;
  /// Land cells, row-major [j][i] over (ny - 1) x land_cells_lon(); 1 = land (segment_clear).
  std::vector<unsigned char> land_cells_;
  std::size_t land_cell_count_ = 0;
  /// Longest piece segment_clear maps as a straight lon/lat line (metres): half the table spacing.
  double clearance_piece_m_ = 0.0;
  /// Lookup table, row-major [j][i], node (i, j) at (x0 + i dx, y0 + j dy).
  std::vector<TableNode> table_;
  std::size_t table_nx_ = 0;
  std::size_t table_ny_ = 0;
  double table_x0_m_ = 0.0;
  double table_y0_m_ = 0.0;
  double table_inv_dx_ = 0.0;
  double table_inv_dy_ = 0.0;
  double max_speed_ = 0.0;
  double max_error_speed_ = 0.0;
  double time_scale_ = 0.0;
  double gradient_step_m_ = 0.0;
};

}  // namespace meander
