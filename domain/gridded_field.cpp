#include "gridded_field.hpp"

#include "utc_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace meander {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegToRad = kPi / 180.0;
/// Mean Earth radius (IUGG); only used to size the finite-difference step.
constexpr double kEarthRadiusM = 6371008.8;
constexpr std::size_t kMaxTableNodes = 50'000'000;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("GriddedField: " + what);
}

void check_axis(const std::vector<double>& v, const char* name, std::size_t min_size) {
  if (v.size() < min_size) {
    std::ostringstream msg;
    msg << name << " needs at least " << min_size << " value(s), has " << v.size();
    fail(msg.str());
  }
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      std::ostringstream msg;
      msg << name << "[" << k << "] is not finite";
      fail(msg.str());
    }
    if (k > 0 && !(v[k] > v[k - 1])) {
      std::ostringstream msg;
      msg << name << " is not strictly ascending at index " << k << " (" << v[k - 1] << ", "
          << v[k] << ")";
      fail(msg.str());
    }
  }
}

double min_interval(const std::vector<double>& v) {
  double d = kInf;
  for (std::size_t k = 1; k < v.size(); ++k) d = std::min(d, v[k] - v[k - 1]);
  return d;
}

/// Throws unless `band` can be flown on levels `d`: its top must lie within the grid's depths
/// (from the surface when the shallowest level is within surface_layer_m of it, down to the
/// deepest level). Its bottom may lie below the deepest level: a glider dives to the floor or to
/// its bottom, and the average covers what the grid holds (see the header).
void check_band_depths(const std::vector<double>& d, DepthBand band, double surface_layer_m) {
  if (d.size() == 1) return;  // a single level is the current at every depth
  const double range_top = d.front() <= surface_layer_m ? std::min(0.0, d.front()) : d.front();
  const double range_bottom = d.back();
  if (band.top_m < range_top || band.top_m > range_bottom) {
    std::ostringstream msg;
    msg << "depth band " << band.top_m << "-" << band.bottom_m
        << " m lies outside the grid's depth range " << range_top << "-" << range_bottom << " m";
    if (d.front() > surface_layer_m && band.top_m < d.front()) {
      msg << " (the shallowest level, " << d.front() << " m, is deeper than surface_layer_m "
          << surface_layer_m << " m)";
    } else if (band.top_m > range_bottom) {
      msg << " (its top lies below the deepest level)";
    }
    fail(msg.str());
  }
}

/// Weight of every depth level in the band average: mean = sum_k w[k] * f[k] for the
/// piecewise-linear profile f, for a band with d.front() or the surface <= top_m <= bottom_m <=
/// d.back() (check_band_depths and the callers clamp). Levels with weight 0 are not needed.
std::vector<double> band_weights(const std::vector<double>& d, DepthBand band) {
  const std::size_t nz = d.size();
  std::vector<double> w(nz, 0.0);
  if (nz == 1) {
    w[0] = 1.0;  // a single level is the current at every depth (surface-only data)
    return w;
  }
  // Position of depth z inside segment k: f(z) = (1 - s) f[k] + s f[k + 1].
  auto segment_of = [&](double z) {
    const auto it = std::upper_bound(d.begin(), d.end(), z);
    const std::size_t k = static_cast<std::size_t>(it - d.begin());
    return std::min(std::max<std::size_t>(k, 1), nz - 1) - 1;
  };
  auto frac = [&](std::size_t k, double z) {
    return std::clamp((z - d[k]) / (d[k + 1] - d[k]), 0.0, 1.0);
  };
  if (band.bottom_m == band.top_m) {
    const double z = band.top_m;
    if (z <= d.front()) {
      w[0] = 1.0;
    } else {
      const std::size_t k = segment_of(z);
      const double s = frac(k, z);
      w[k] += 1.0 - s;
      w[k + 1] += s;
    }
    return w;
  }
  const double width = band.bottom_m - band.top_m;
  // Above the shallowest level the profile is constant (the surface layer).
  const double surface_end = std::min(band.bottom_m, d.front());
  if (surface_end > band.top_m) w[0] += surface_end - band.top_m;
  for (std::size_t k = 0; k + 1 < nz; ++k) {
    const double a = std::max(band.top_m, d[k]);
    const double b = std::min(band.bottom_m, d[k + 1]);
    if (!(b > a)) continue;
    const double sa = frac(k, a);
    const double sb = frac(k, b);
    const double half = 0.5 * (b - a);
    w[k] += half * ((1.0 - sa) + (1.0 - sb));
    w[k + 1] += half * (sa + sb);
  }
  for (double& x : w) x /= width;
  return w;
}

/// The band's level weights for every kind of column, by the column's first missing level m
/// (0..nz; nz: none missing): row m of `rows` (nz weights each) is what a column with its first
/// missing level at m averages with. Columns differ only by m, so this table (nz + 1 rows, built
/// once) replaces weights per column.
/// - m = nz, or a floor deep enough (d[m - 1] - altimeter_margin_m >= bottom_m): the band
///   itself, bottom clamped to the deepest level (`deep`, the same doubles for all such rows);
/// - otherwise the band flown to the floor: [top_m, d[m - 1] - altimeter_margin_m], unless that
///   leaves less than min_water_m below top_m (or m = 0: no water at all), when the row is land:
///   a NaN weight at level 0, so the average is NaN whatever the data.
/// `scan_levels` is how many levels from the top decide a column's row: a column valid on all
/// of them is deep, whatever lies below.
struct ColumnWeights {
  std::size_t nz = 0;
  std::vector<double> rows;           // (nz + 1) x nz
  std::vector<unsigned char> needed;  // per level: some row weighs it (or tests it: NaN)
  std::size_t scan_levels = 0;
};

ColumnWeights column_weights(const std::vector<double>& d, DepthBand band,
                             const GriddedFieldOptions& opt) {
  ColumnWeights c;
  const std::size_t nz = d.size();
  c.nz = nz;
  const double bottom = std::min(band.bottom_m, d.back());
  const std::vector<double> deep = band_weights(d, {band.top_m, bottom});
  std::vector<double> land(nz, 0.0);
  land[0] = kNaN;
  c.rows.reserve((nz + 1) * nz);
  c.scan_levels = nz;
  for (std::size_t m = 0; m <= nz; ++m) {
    const std::vector<double>* row = &deep;
    std::vector<double> flown;
    if (m == 0) {
      row = &land;
    } else if (m < nz) {
      const double floor_m = d[m - 1];  // conservative: the true floor lies in (d[m-1], d[m])
      const double reach_m = floor_m - opt.altimeter_margin_m;
      if (reach_m >= band.bottom_m) {
        c.scan_levels = std::min(c.scan_levels, m);  // levels 0..m-1 valid: deep
      } else if (reach_m - band.top_m < opt.min_water_m) {  // also a top below reach_m
        row = &land;
      } else {
        flown = band_weights(d, {band.top_m, reach_m});
        row = &flown;
      }
    }
    c.rows.insert(c.rows.end(), row->begin(), row->end());
  }
  c.needed.assign(nz, 0);
  for (std::size_t m = 0; m <= nz; ++m)
    for (std::size_t z = 0; z < nz; ++z)
      if (c.rows[m * nz + z] != 0.0) c.needed[z] = 1;  // NaN != 0: the land marker counts
  return c;
}

/// "YYYY-MM-DDTHH:MMZ" for seconds since the Unix epoch, truncated to the minute.
std::string format_utc(double unix_s) {
  if (!std::isfinite(unix_s) || std::abs(unix_s) > 1e14) return "?";
  const std::string full = iso8601_utc(std::floor(unix_s / 60.0) * 60.0);  // ...T12:34:00Z
  return full.substr(0, full.size() - 4) + "Z";
}

}  // namespace

bool GriddedField::Axis::locate(double q, std::size_t& i0, std::size_t& i1,
                                double& w) const noexcept {
  const std::size_t n = values.size();
  if (!(q >= values.front())) return false;  // also rejects NaN
  if (q <= values.back()) {
    if (n == 1) {
      i0 = i1 = 0;
      w = 0.0;
      return true;
    }
    std::size_t k = 0;
    if (uniform) {
      const double f = (q - values.front()) * inv_step;
      k = f >= static_cast<double>(n - 1) ? n - 2 : static_cast<std::size_t>(f);
      // The uniform guess can be one cell off within rounding of a node; the weights below use
      // the true node values, so fix the cell and stay exact.
      if (q < values[k] && k > 0) {
        --k;
      } else if (q > values[k + 1] && k + 2 < n) {
        ++k;
      }
    } else {
      const auto it = std::upper_bound(values.begin(), values.end(), q);
      k = std::min(static_cast<std::size_t>(it - values.begin()), n - 1) - 1;
    }
    i0 = k;
    i1 = k + 1;
    w = std::clamp((q - values[k]) / (values[k + 1] - values[k]), 0.0, 1.0);
    return true;
  }
  if (periodic && q < values.front() + period) {
    i0 = n - 1;
    i1 = 0;
    w = std::clamp((q - values.back()) / (values.front() + period - values.back()), 0.0, 1.0);
    return true;
  }
  return false;
}

GriddedField::GriddedField(const ForecastGrid& grid, DepthBand band, const GeoMapping& map,
                           Rect planning_bounds_m, GriddedFieldOptions opt)
    : band_(band), bounds_(planning_bounds_m), opt_(opt) {
  check_axis(grid.lon_deg, "lon_deg", 2);
  check_axis(grid.lat_deg, "lat_deg", 2);
  check_axis(grid.depth_m, "depth_m", 1);
  check_axis(grid.time_s, "time_s", 1);
  if (grid.lon_deg.back() - grid.lon_deg.front() >= 360.0 || grid.lon_deg.front() < -180.0 ||
      grid.lon_deg.back() >= 360.0) {
    fail("lon_deg must lie in [-180, 360) and span less than 360 degrees");
  }
  if (grid.lat_deg.front() < -90.0 || grid.lat_deg.back() > 90.0) {
    fail("lat_deg must lie in [-90, 90]");
  }
  const std::size_t nx = grid.nx();
  const std::size_t ny = grid.ny();
  const std::size_t nz = grid.nz();
  const std::size_t nt = grid.nt();
  const std::size_t n3 = nt * nz * ny * nx;
  if (grid.u_mps.size() != n3 || grid.v_mps.size() != n3) {
    std::ostringstream msg;
    msg << "u_mps/v_mps have " << grid.u_mps.size() << "/" << grid.v_mps.size()
        << " values, expected nt*nz*ny*nx = " << nt << "*" << nz << "*" << ny << "*" << nx
        << " = " << n3;
    fail(msg.str());
  }
  const bool with_error = !grid.u_err_mps.empty() || !grid.v_err_mps.empty();
  if (with_error && (grid.u_err_mps.size() != n3 || grid.v_err_mps.size() != n3)) {
    std::ostringstream msg;
    msg << "u_err_mps/v_err_mps have " << grid.u_err_mps.size() << "/" << grid.v_err_mps.size()
        << " values, expected none (no error data) or nt*nz*ny*nx = " << n3 << " each";
    if (grid.u_err_mps.empty() != grid.v_err_mps.empty()) {
      msg << " (give both error variables or neither)";
    }
    fail(msg.str());
  }
  if (!(std::isfinite(band.top_m) && std::isfinite(band.bottom_m) && band.top_m >= 0.0 &&
        band.top_m <= band.bottom_m)) {
    std::ostringstream msg;
    msg << "depth band " << band.top_m << "-" << band.bottom_m
        << " m must be finite with 0 <= top_m <= bottom_m";
    fail(msg.str());
  }
  if (!planning_bounds_m.valid()) fail("planning bounds must be finite with positive extent");
  if (!std::isfinite(opt.epoch_unix_s)) fail("epoch_unix_s must be finite");
  if (!(std::isfinite(opt.table_spacing_m) && opt.table_spacing_m > 0.0)) {
    fail("table_spacing_m must be finite and positive");
  }
  if (!(std::isfinite(opt.surface_layer_m) && opt.surface_layer_m >= 0.0)) {
    fail("surface_layer_m must be finite and non-negative");
  }
  if (!(std::isfinite(opt.altimeter_margin_m) && opt.altimeter_margin_m >= 0.0)) {
    fail("altimeter_margin_m must be finite and non-negative");
  }
  if (!(std::isfinite(opt.min_water_m) && opt.min_water_m >= 0.0)) {
    fail("min_water_m must be finite and non-negative");
  }

  // Axes.
  auto make_axis = [](const std::vector<double>& v) {
    Axis a;
    a.values = v;
    if (v.size() >= 2) {
      const double step = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
      bool uniform = true;
      for (std::size_t k = 1; k < v.size() && uniform; ++k) {
        uniform = std::abs((v[k] - v[k - 1]) - step) <= 1e-9 * step;
      }
      a.uniform = uniform;
      a.inv_step = 1.0 / step;
    }
    return a;
  };
  lon_ = make_axis(grid.lon_deg);
  lat_ = make_axis(grid.lat_deg);
  time_ = make_axis(grid.time_s);
  {
    // A grid whose seam gap is no wider than its widest cell closes around the globe.
    double widest = 0.0;
    for (std::size_t k = 1; k < nx; ++k) {
      widest = std::max(widest, grid.lon_deg[k] - grid.lon_deg[k - 1]);
    }
    const double gap = grid.lon_deg.front() + 360.0 - grid.lon_deg.back();
    lon_.periodic = gap > 0.0 && gap <= widest * (1.0 + 1e-3);
    lon_.period = 360.0;
  }

  // Depth-band average, one time slice at a time, accumulating level planes in double, with
  // each column's weights picked by its floor (column_weights).
  check_band_depths(grid.depth_m, band, opt.surface_layer_m);
  const ColumnWeights cw = column_weights(grid.depth_m, band, opt);
  const std::size_t plane = ny * nx;
  std::vector<double> acc_u(plane);
  std::vector<double> acc_v(plane);
  // Row offset into cw.rows of each column at the current time: from the velocity's first
  // missing level among the cw.scan_levels that decide it (the floor may change with time, so
  // per slice).
  std::vector<std::size_t> row_of(plane);
  auto find_rows = [&](std::size_t t) {
    std::fill(row_of.begin(), row_of.end(), nz * nz);  // none missing: deep
    for (std::size_t z = cw.scan_levels; z-- > 0;) {  // bottom up: the shallowest NaN wins
      const float* u = grid.u_mps.data() + grid.index(t, z, 0, 0);
      const float* v = grid.v_mps.data() + grid.index(t, z, 0, 0);
      for (std::size_t p = 0; p < plane; ++p)
        if (std::isnan(u[p]) || std::isnan(v[p])) row_of[p] = z * nz;
    }
  };
  // Band-averages the pair (a, b) into `out` as float pairs; a sample is NaN, both components
  // together (one test per corner at evaluation), where a level its column's weights need is
  // NaN (or, with `negative_is_missing`, negative), where the column is land for the band, or
  // where the average is not finite as a float. A column deep enough for the band is summed with
  // the same weights, in the same order, as without floors.
  auto band_average = [&](const std::vector<float>& a, const std::vector<float>& b,
                          bool negative_is_missing, std::vector<float>& out) {
    out.assign(nt * plane * 2, 0.0f);
    for (std::size_t t = 0; t < nt; ++t) {
      find_rows(t);
      std::fill(acc_u.begin(), acc_u.end(), 0.0);
      std::fill(acc_v.begin(), acc_v.end(), 0.0);
      for (std::size_t z = 0; z < nz; ++z) {
        if (!cw.needed[z]) continue;  // a level no column needs may be NaN freely
        const float* u = a.data() + grid.index(t, z, 0, 0);
        const float* v = b.data() + grid.index(t, z, 0, 0);
        const double* wz = cw.rows.data() + z;
        for (std::size_t p = 0; p < plane; ++p) {
          const double w = wz[row_of[p]];
          if (w == 0.0) continue;  // a level this column does not need
          acc_u[p] += w * static_cast<double>(u[p]);  // NaN propagates: the band needs it
          acc_v[p] += w * static_cast<double>(v[p]);
          if (negative_is_missing && (u[p] < 0.0f || v[p] < 0.0f)) {
            acc_u[p] = kNaN;  // not a standard deviation
          }
        }
      }
      float* o = out.data() + t * plane * 2;
      for (std::size_t p = 0; p < plane; ++p) {
        const float u = static_cast<float>(acc_u[p]);
        const float v = static_cast<float>(acc_v[p]);
        if (std::isfinite(u) && std::isfinite(v)) {
          o[2 * p] = u;
          o[2 * p + 1] = v;
        } else {
          o[2 * p] = o[2 * p + 1] = std::numeric_limits<float>::quiet_NaN();
        }
      }
    }
  };
  auto max_norm = [](const std::vector<float>& pairs) {
    double m = 0.0;
    for (std::size_t k = 0; k < pairs.size(); k += 2) {
      if (std::isnan(pairs[k])) continue;
      m = std::max(m, std::hypot(static_cast<double>(pairs[k]), static_cast<double>(pairs[k + 1])));
    }
    return m;
  };
  band_average(grid.u_mps, grid.v_mps, false, uv_mps_);
  max_speed_ = max_norm(uv_mps_);
  {
    // Land cells for segment_clear: a corner NaN at any time makes the cell land at all times,
    // a superset of what velocity() answers land at any one time.
    lon_edges_deg_ = grid.lon_deg;
    if (lon_.periodic) lon_edges_deg_.push_back(grid.lon_deg.front() + 360.0);
    const std::size_t ncx = lon_edges_deg_.size() - 1;
    std::vector<unsigned char> corner_land(plane, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      const float* o = uv_mps_.data() + t * plane * 2;
      for (std::size_t p = 0; p < plane; ++p)
        if (std::isnan(o[2 * p])) corner_land[p] = 1;
    }
    land_cells_.assign(ncx * (ny - 1), 0);
    for (std::size_t j = 0; j + 1 < ny; ++j)
      for (std::size_t i = 0; i < ncx; ++i) {
        const std::size_t i1 = (i + 1) % nx;
        const bool land = corner_land[j * nx + i] || corner_land[j * nx + i1] ||
                          corner_land[(j + 1) * nx + i] || corner_land[(j + 1) * nx + i1];
        land_cells_[j * ncx + i] = land ? 1 : 0;
        land_cell_count_ += land ? 1 : 0;
      }
  }
  double max_error_sample = 0.0;
  if (with_error) {
    band_average(grid.u_err_mps, grid.v_err_mps, true, err_mps_);
    // Land in the velocity is land in the error too, so that max_norm sees only the samples
    // velocity_and_error() can use.
    for (std::size_t k = 0; k < uv_mps_.size(); k += 2) {
      if (std::isnan(uv_mps_[k])) {
        err_mps_[k] = err_mps_[k + 1] = std::numeric_limits<float>::quiet_NaN();
      }
    }
    max_error_sample = max_norm(err_mps_);
  }
  time_scale_ = nt > 1 ? min_interval(grid.time_s) : kInf;
  {
    const double lat_c = 0.5 * (grid.lat_deg.front() + grid.lat_deg.back());
    const double dlat_m = min_interval(grid.lat_deg) * kDegToRad * kEarthRadiusM;
    const double dlon_m = min_interval(grid.lon_deg) * kDegToRad * kEarthRadiusM *
                          std::max(std::cos(lat_c * kDegToRad), 1e-6);
    gradient_step_m_ = std::min(dlat_m, dlon_m) / 20.0;
  }

  // Lookup table: nodes spaced at most table_spacing_m, on the bounds' corners, one node of
  // margin on every side.
  const double width = bounds_.x_max - bounds_.x_min;
  const double height = bounds_.y_max - bounds_.y_min;
  const double cells_x = std::max(1.0, std::ceil(width / opt.table_spacing_m));
  const double cells_y = std::max(1.0, std::ceil(height / opt.table_spacing_m));
  if ((cells_x + 3.0) * (cells_y + 3.0) > static_cast<double>(kMaxTableNodes)) {
    std::ostringstream msg;
    msg << "table_spacing_m " << opt.table_spacing_m << " over planning bounds " << width << " x "
        << height << " m needs more than " << kMaxTableNodes << " lookup-table nodes";
    fail(msg.str());
  }
  const double dx = width / cells_x;
  const double dy = height / cells_y;
  table_nx_ = static_cast<std::size_t>(cells_x) + 3;
  table_ny_ = static_cast<std::size_t>(cells_y) + 3;
  table_x0_m_ = bounds_.x_min - dx;
  table_y0_m_ = bounds_.y_min - dy;
  table_inv_dx_ = 1.0 / dx;
  table_inv_dy_ = 1.0 / dy;
  table_.resize(table_nx_ * table_ny_);
  // max (|cos a| + |sin a|) over the nodes: the norm of the conservative error rotation.
  double rotation_gain = 0.0;
  for (std::size_t j = 0; j < table_ny_; ++j) {
    const double y = table_y0_m_ + static_cast<double>(j) * dy;
    for (std::size_t i = 0; i < table_nx_; ++i) {
      const double x = table_x0_m_ + static_cast<double>(i) * dx;
      double lon = kNaN;
      double lat = kNaN;
      map.to_geographic(x, y, lon, lat);
      const double a = map.east_to_x_angle_rad(x, y);
      if (!(std::isfinite(lon) && std::isfinite(lat) && std::isfinite(a))) {
        std::ostringstream msg;
        msg << "the geographic mapping has no finite image of planning point (" << x << ", " << y
            << ") m";
        fail(msg.str());
      }
      // Keep longitude continuous over the table, so that interpolation never averages across
      // the antimeridian; velocity() wraps the interpolated value into the grid's range.
      const TableNode* ref = i > 0 ? &table_[j * table_nx_ + i - 1]
                                   : (j > 0 ? &table_[(j - 1) * table_nx_] : nullptr);
      if (ref != nullptr) lon += 360.0 * std::round((ref->lon_deg - lon) / 360.0);
      table_[j * table_nx_ + i] = TableNode{lon, lat, std::cos(a), std::sin(a)};
      const TableNode& node = table_[j * table_nx_ + i];
      rotation_gain = std::max(rotation_gain, std::abs(node.cos_a) + std::abs(node.sin_a));
    }
  }
  max_error_speed_ = max_error_sample * rotation_gain;
  clearance_piece_m_ = 0.5 * std::min(dx, dy);
}

bool GriddedField::table_lookup(double x, double y, double& lon_deg, double& lat_deg,
                                double& cos_a, double& sin_a) const noexcept {
  const double fx = (x - table_x0_m_) * table_inv_dx_;
  const double fy = (y - table_y0_m_) * table_inv_dy_;
  if (!(fx >= 0.0 && fy >= 0.0)) return false;
  const std::size_t i = std::min(static_cast<std::size_t>(fx), table_nx_ - 2);
  const std::size_t j = std::min(static_cast<std::size_t>(fy), table_ny_ - 2);
  const double s = std::min(fx - static_cast<double>(i), 1.0);
  const double r = std::min(fy - static_cast<double>(j), 1.0);
  const TableNode& a = table_[j * table_nx_ + i];
  const TableNode& b = table_[j * table_nx_ + i + 1];
  const TableNode& c = table_[(j + 1) * table_nx_ + i];
  const TableNode& d = table_[(j + 1) * table_nx_ + i + 1];
  const double wa = (1.0 - s) * (1.0 - r);
  const double wb = s * (1.0 - r);
  const double wc = (1.0 - s) * r;
  const double wd = s * r;
  lon_deg = wa * a.lon_deg + wb * b.lon_deg + wc * c.lon_deg + wd * d.lon_deg;
  lat_deg = wa * a.lat_deg + wb * b.lat_deg + wc * c.lat_deg + wd * d.lat_deg;
  cos_a = wa * a.cos_a + wb * b.cos_a + wc * c.cos_a + wd * d.cos_a;
  sin_a = wa * a.sin_a + wb * b.sin_a + wc * c.sin_a + wd * d.sin_a;
  return true;
}

bool GriddedField::locate_space(double x, double y, std::size_t& i0, std::size_t& i1, double& wi,
                                std::size_t& j0, std::size_t& j1, double& wj, double& cos_a,
                                double& sin_a) const noexcept {
  if (!(x >= bounds_.x_min && x <= bounds_.x_max && y >= bounds_.y_min && y <= bounds_.y_max)) {
    return false;
  }
  double lon = 0.0;
  double lat = 0.0;
  if (!table_lookup(x, y, lon, lat, cos_a, sin_a)) return false;
  // Into the grid's own convention: [lon_0, lon_0 + 360). (floor, not fmod: fmod alone cost
  // more than the rest of an evaluation.)
  const double lon0 = lon_.values.front();
  double r = lon - lon0;
  if (r < 0.0 || r >= 360.0) {
    r -= 360.0 * std::floor(r / 360.0);
    if (!(r < 360.0)) r = 0.0;  // rounding just below a multiple of 360
  }
  return lon_.locate(lon0 + r, i0, i1, wi) && lat_.locate(lat, j0, j1, wj);
}

// velocity() keeps its own copy of these steps (its code is unchanged by the error support).
bool GriddedField::locate_time(double t, std::size_t& k0, std::size_t& k1,
                               double& wt) const noexcept {
  const double unix_s = opt_.epoch_unix_s + t;
  if (!(unix_s >= time_.values.front())) {
    if (!opt_.hold_last_slice || std::isnan(unix_s)) return false;
    k0 = k1 = 0;
  } else if (unix_s > time_.values.back()) {
    if (!opt_.hold_last_slice) return false;
    k0 = k1 = time_.values.size() - 1;
  } else {
    time_.locate(unix_s, k0, k1, wt);
  }
  return true;
}

FieldStatus GriddedField::velocity(double x, double y, double t, Vec2& out) const noexcept {
  std::size_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  double wi = 0.0, wj = 0.0, cos_a = 1.0, sin_a = 0.0;
  if (!locate_space(x, y, i0, i1, wi, j0, j1, wj, cos_a, sin_a)) return FieldStatus::outside_space;

  const double unix_s = opt_.epoch_unix_s + t;
  std::size_t k0 = 0, k1 = 0;
  double wt = 0.0;
  if (!(unix_s >= time_.values.front())) {
    if (!opt_.hold_last_slice || std::isnan(unix_s)) return FieldStatus::outside_time;
    k0 = k1 = 0;
  } else if (unix_s > time_.values.back()) {
    if (!opt_.hold_last_slice) return FieldStatus::outside_time;
    k0 = k1 = time_.values.size() - 1;
  } else {
    time_.locate(unix_s, k0, k1, wt);
  }

  const std::size_t nx = lon_.values.size();
  const std::size_t plane = lat_.values.size() * nx;
  const std::size_t offsets[4] = {j0 * nx + i0, j0 * nx + i1, j1 * nx + i0, j1 * nx + i1};
  const double wc[4] = {(1.0 - wj) * (1.0 - wi), (1.0 - wj) * wi, wj * (1.0 - wi), wj * wi};
  const std::size_t slices[2] = {k0, k1};
  const double ws[2] = {1.0 - wt, wt};
  const int n_slices = k1 == k0 ? 1 : 2;
  double east = 0.0;
  double north = 0.0;
  for (int s = 0; s < n_slices; ++s) {
    const float* base = uv_mps_.data() + slices[s] * plane * 2;
    // With one slice its weight is 1 (hold, or a single forecast time).
    const double weight_t = n_slices == 1 ? 1.0 : ws[s];
    for (int c = 0; c < 4; ++c) {
      const float* p = base + offsets[c] * 2;
      if (std::isnan(p[0])) return FieldStatus::land;
      east += weight_t * wc[c] * static_cast<double>(p[0]);
      north += weight_t * wc[c] * static_cast<double>(p[1]);
    }
  }
  out = Vec2(east * cos_a - north * sin_a, east * sin_a + north * cos_a);
  return FieldStatus::ok;
}

FieldStatus GriddedField::velocity_and_error(double x, double y, double t, Vec2& vel,
                                             Vec2& err) const noexcept {
  if (err_mps_.empty()) {
    err = Vec2::Zero();
    return velocity(x, y, t, vel);
  }
  // The same steps as velocity(), reading the error pairs alongside; kept separate so that
  // velocity() does no work for the errors.
  std::size_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  double wi = 0.0, wj = 0.0, cos_a = 1.0, sin_a = 0.0;
  if (!locate_space(x, y, i0, i1, wi, j0, j1, wj, cos_a, sin_a)) return FieldStatus::outside_space;
  std::size_t k0 = 0, k1 = 0;
  double wt = 0.0;
  if (!locate_time(t, k0, k1, wt)) return FieldStatus::outside_time;

  const std::size_t nx = lon_.values.size();
  const std::size_t plane = lat_.values.size() * nx;
  const std::size_t offsets[4] = {j0 * nx + i0, j0 * nx + i1, j1 * nx + i0, j1 * nx + i1};
  const double wc[4] = {(1.0 - wj) * (1.0 - wi), (1.0 - wj) * wi, wj * (1.0 - wi), wj * wi};
  const std::size_t slices[2] = {k0, k1};
  const double ws[2] = {1.0 - wt, wt};
  const int n_slices = k1 == k0 ? 1 : 2;
  double east = 0.0, north = 0.0, err_e = 0.0, err_n = 0.0;
  for (int s = 0; s < n_slices; ++s) {
    const std::size_t base = slices[s] * plane * 2;
    const double weight_t = n_slices == 1 ? 1.0 : ws[s];
    for (int c = 0; c < 4; ++c) {
      const float* p = uv_mps_.data() + base + offsets[c] * 2;
      const float* q = err_mps_.data() + base + offsets[c] * 2;
      if (std::isnan(p[0]) || std::isnan(q[0])) return FieldStatus::land;
      const double wgt = weight_t * wc[c];
      east += wgt * static_cast<double>(p[0]);
      north += wgt * static_cast<double>(p[1]);
      err_e += wgt * static_cast<double>(q[0]);
      err_n += wgt * static_cast<double>(q[1]);
    }
  }
  vel = Vec2(east * cos_a - north * sin_a, east * sin_a + north * cos_a);
  // Conservative rotation of standard deviations (see the class comment).
  const double ac = std::abs(cos_a);
  const double as = std::abs(sin_a);
  err = Vec2(ac * err_e + as * err_n, as * err_e + ac * err_n);
  return FieldStatus::ok;
}

bool GriddedField::is_land(double x_m, double y_m) const noexcept {
  std::size_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  double wi = 0.0, wj = 0.0, cos_a = 1.0, sin_a = 0.0;
  if (!locate_space(x_m, y_m, i0, i1, wi, j0, j1, wj, cos_a, sin_a)) return false;
  const std::size_t nx = lon_.values.size();
  const std::size_t offsets[4] = {j0 * nx + i0, j0 * nx + i1, j1 * nx + i0, j1 * nx + i1};
  for (std::size_t off : offsets) {
    if (!std::isnan(uv_mps_[off * 2])) return false;
  }
  return true;
}

bool GriddedField::land_cell(std::size_t i, std::size_t j) const noexcept {
  const std::size_t ncx = land_cells_lon();
  if (i >= ncx || j + 1 >= lat_.values.size()) return false;
  return land_cells_[j * ncx + i] != 0;
}

namespace {

/// Whether the segment p + s (q - p), s in [0, 1], meets the open rectangle (x0, x1) x (y0, y1)
/// shrunk by a relative margin on every side: exact clipping with open intervals.
/// Relative to a cell's size: a touch of a cell within this is not an entry, and a piece within
/// this of a cell edge runs along it (rounding of the lookup table).
constexpr double kEdgeTouch = 1e-9;

bool enters_open_cell(double px, double py, double qx, double qy, double x0, double x1, double y0,
                      double y1) noexcept {
  constexpr double kTouch = kEdgeTouch;
  const double ex = kTouch * (x1 - x0);
  const double ey = kTouch * (y1 - y0);
  x0 += ex;
  x1 -= ex;
  y0 += ey;
  y1 -= ey;
  double lo = -kInf;
  double hi = kInf;
  auto clip = [&](double p, double d, double a, double b) {
    if (d == 0.0) return p > a && p < b;
    double t1 = (a - p) / d;
    double t2 = (b - p) / d;
    if (t1 > t2) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
    return true;
  };
  if (!clip(px, qx - px, x0, x1) || !clip(py, qy - py, y0, y1)) return false;
  // The open parameter interval (lo, hi) meets [0, 1].
  return lo < hi && lo < 1.0 && hi > 0.0;
}

/// Cells [first, last] of the axis `edges` (cell k between edges[k] and edges[k + 1]) whose
/// closed extent meets [lo, hi]; false when none does.
bool cell_range(const std::vector<double>& edges, double lo, double hi, std::size_t& first,
                std::size_t& last) noexcept {
  const std::size_t cells = edges.size() - 1;
  if (!(hi >= edges.front() && lo <= edges.back())) return false;
  auto cell_of = [&](double q) {
    const auto it = std::upper_bound(edges.begin(), edges.end(), q);
    const std::size_t k = static_cast<std::size_t>(it - edges.begin());
    return std::min(k == 0 ? 0 : k - 1, cells - 1);
  };
  first = cell_of(lo);
  last = cell_of(hi);
  return true;
}

}  // namespace

bool GriddedField::lonlat_piece_clear(double p_lon, double p_lat, double q_lon,
                                      double q_lat) const noexcept {
  std::size_t j_first = 0, j_last = 0;
  if (!cell_range(lat_.values, std::min(p_lat, q_lat), std::max(p_lat, q_lat), j_first, j_last)) {
    return true;
  }
  const std::size_t ncx = land_cells_lon();
  // The piece's longitudes are continuous; the grid's cells may be met at its own longitude or
  // one turn of the globe away.
  for (const double shift : {0.0, -360.0, 360.0}) {
    const double a = p_lon + shift;
    const double b = q_lon + shift;
    std::size_t i_first = 0, i_last = 0;
    if (!cell_range(lon_edges_deg_, std::min(a, b), std::max(a, b), i_first, i_last)) continue;
    for (std::size_t j = j_first; j <= j_last; ++j)
      for (std::size_t i = i_first; i <= i_last; ++i) {
        if (land_cells_[j * ncx + i] == 0) continue;
        if (enters_open_cell(a, p_lat, b, q_lat, lon_edges_deg_[i], lon_edges_deg_[i + 1],
                             lat_.values[j], lat_.values[j + 1])) {
          return false;
        }
      }
    // A piece along a cell edge with land on both sides enters no interior but runs through
    // land all the same (velocity() says land on it): not clear.
    auto land_at = [&](std::size_t i, std::size_t j) { return land_cells_[j * ncx + i] != 0; };
    for (std::size_t e = i_first; e <= i_last + 1; ++e) {  // meridian lon_edges_deg_[e]
      const double tol = kEdgeTouch * (lon_edges_deg_[std::min(e + 1, ncx)] -
                                       lon_edges_deg_[std::min(e + 1, ncx) - 1]);
      if (!(std::abs(a - lon_edges_deg_[e]) <= tol && std::abs(b - lon_edges_deg_[e]) <= tol)) {
        continue;
      }
      const bool wraps = lon_.periodic;
      const bool has_w = e > 0 || wraps, has_e = e < ncx || wraps;
      if (!(has_w && has_e)) continue;
      const std::size_t west = e > 0 ? e - 1 : ncx - 1, east = e < ncx ? e : 0;
      for (std::size_t j = j_first; j <= j_last; ++j) {
        const double lo = std::max(std::min(p_lat, q_lat), lat_.values[j]);
        const double hi = std::min(std::max(p_lat, q_lat), lat_.values[j + 1]);
        if (hi - lo > kEdgeTouch * (lat_.values[j + 1] - lat_.values[j]) && land_at(west, j) &&
            land_at(east, j)) {
          return false;
        }
      }
    }
    for (std::size_t e = j_first; e <= j_last + 1 && e < lat_.values.size(); ++e) {  // parallel
      const std::size_t ny_cells = lat_.values.size() - 1;
      if (e == 0 || e >= ny_cells) continue;  // the grid's outer edge: one side is no cell
      const double tol = kEdgeTouch * (lat_.values[e + 1] - lat_.values[e]);
      if (!(std::abs(p_lat - lat_.values[e]) <= tol && std::abs(q_lat - lat_.values[e]) <= tol)) {
        continue;
      }
      for (std::size_t i = i_first; i <= i_last; ++i) {
        const double lo = std::max(std::min(a, b), lon_edges_deg_[i]);
        const double hi = std::min(std::max(a, b), lon_edges_deg_[i + 1]);
        if (hi - lo > kEdgeTouch * (lon_edges_deg_[i + 1] - lon_edges_deg_[i]) &&
            land_at(i, e - 1) && land_at(i, e)) {
          return false;
        }
      }
    }
  }
  return true;
}

bool GriddedField::segment_clear(const Vec2& a_m, const Vec2& b_m) const noexcept {
  if (!(bounds_.contains(a_m) && bounds_.contains(b_m))) return false;
  if (land_cell_count_ == 0) return true;
  double cos_a = 1.0, sin_a = 0.0;
  double p_lon = 0.0, p_lat = 0.0;
  if (!table_lookup(a_m.x(), a_m.y(), p_lon, p_lat, cos_a, sin_a)) return false;
  // One shift for the whole segment: the table's longitudes are continuous, so the pieces stay
  // continuous and the first point lands in [lon_0, lon_0 + 360).
  const double lon0 = lon_.values.front();
  const double shift = -360.0 * std::floor((p_lon - lon0) / 360.0);
  p_lon += shift;
  const double length_m = (b_m - a_m).norm();
  const double pieces = std::min(std::ceil(length_m / clearance_piece_m_), 1e6);
  const int n = std::max(1, static_cast<int>(pieces));
  for (int k = 1; k <= n; ++k) {
    const Vec2 q = k == n ? b_m : Vec2(a_m + (b_m - a_m) * (static_cast<double>(k) / n));
    double q_lon = 0.0, q_lat = 0.0;
    if (!table_lookup(q.x(), q.y(), q_lon, q_lat, cos_a, sin_a)) return false;
    q_lon += shift;
    if (!lonlat_piece_clear(p_lon, p_lat, q_lon, q_lat)) return false;
    p_lon = q_lon;
    p_lat = q_lat;
  }
  return true;
}

bool GriddedField::table_position(double x_m, double y_m, double& lon_deg, double& lat_deg,
                                  double& east_angle_rad) const noexcept {
  if (!(x_m >= bounds_.x_min && x_m <= bounds_.x_max && y_m >= bounds_.y_min &&
        y_m <= bounds_.y_max)) {
    return false;
  }
  double lon = 0.0, lat = 0.0, cos_a = 1.0, sin_a = 0.0;
  if (!table_lookup(x_m, y_m, lon, lat, cos_a, sin_a)) return false;
  lon = std::fmod(lon + 180.0, 360.0);
  if (lon < 0.0) lon += 360.0;
  lon_deg = lon - 180.0;
  lat_deg = lat;
  east_angle_rad = std::atan2(sin_a, cos_a);
  return true;
}

std::size_t GriddedField::stored_bytes() const noexcept {
  return sizeof(*this) + (uv_mps_.capacity() + err_mps_.capacity()) * sizeof(float) +
         land_cells_.capacity() + lon_edges_deg_.capacity() * sizeof(double) +
         table_.capacity() * sizeof(TableNode) +
         (lon_.values.capacity() + lat_.values.capacity() + time_.values.capacity()) *
             sizeof(double);
}

std::string GriddedField::describe() const {
  std::ostringstream s;
  const std::size_t nt = time_.values.size();
  s << "gridded forecast " << lon_.values.size() << "x" << lat_.values.size() << " points, " << nt
    << (nt == 1 ? " time " : " times ") << format_utc(time_.values.front());
  if (nt > 1) s << ".." << format_utc(time_.values.back());
  s << (band_.top_m == band_.bottom_m ? ", depth " : ", band ") << depth_band_text(band_);
  if (opt_.hold_last_slice) s << ", holding first/last slice";
  return s.str();
}

}  // namespace meander
