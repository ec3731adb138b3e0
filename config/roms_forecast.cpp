#include "config/roms_forecast.hpp"

#include <netcdf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace meander::roms {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
// Metres per degree of latitude on the mean Earth sphere (IUGG R1 = 6371008.8 m); only used to
// pick a target spacing and a local metric, never for positions.
constexpr double kMetresPerDegree = 6371008.8 * kPi / 180.0;
// As the regular reader: no ocean current comes near this (an undeclared fill or wrong units).
constexpr double kMaxPlausibleMps = 20.0;
// The largest regular grid a box may resample to (points per level and time).
constexpr std::size_t kMaxTargetPoints = 4'000'000;

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string lower_trim(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// The open file; every failure is a ForecastError naming the file.
struct Nc {
  int id;
  const std::string& path;

  [[noreturn]] void fail(const std::string& item, const std::string& reason) const {
    throw ForecastError(path, item, reason);
  }
  void check(int status, const std::string& item, const std::string& doing) const {
    if (status != NC_NOERR) fail(item, doing + ": " + nc_strerror(status));
  }
};

struct Var {
  int id = -1;
  std::string name;
  nc_type type = NC_NAT;
  std::vector<std::string> dim_names;
  std::vector<std::size_t> shape;
};

bool is_numeric(nc_type t) { return t >= NC_BYTE && t <= NC_UINT64 && t != NC_CHAR; }

std::optional<Var> find_var(const Nc& f, const std::string& name) {
  int varid = -1;
  if (name.empty() || nc_inq_varid(f.id, name.c_str(), &varid) != NC_NOERR) return std::nullopt;
  Var v;
  v.id = varid;
  v.name = name;
  int ndims = 0;
  f.check(nc_inq_var(f.id, varid, nullptr, &v.type, &ndims, nullptr, nullptr), name,
          "cannot inquire variable");
  std::vector<int> dims(static_cast<std::size_t>(ndims));
  if (ndims > 0) f.check(nc_inq_vardimid(f.id, varid, dims.data()), name, "dimensions");
  for (int d : dims) {
    char dn[NC_MAX_NAME + 1] = {};
    std::size_t len = 0;
    f.check(nc_inq_dim(f.id, d, dn, &len), name, "cannot inquire a dimension");
    v.dim_names.push_back(dn);
    v.shape.push_back(len);
  }
  if (!is_numeric(v.type)) f.fail(name, "is not numeric");
  return v;
}

Var need_var(const Nc& f, const std::string& name, const std::string& why) {
  auto v = find_var(f, name);
  if (!v) f.fail(name, "variable not found; a ROMS file needs it " + why);
  return *v;
}

std::string shape_text(const Var& v) {
  std::string s = "(";
  for (std::size_t k = 0; k < v.shape.size(); ++k)
    s += (k ? ", " : "") + v.dim_names[k] + "=" + std::to_string(v.shape[k]);
  return s + ")";
}

void need_shape(const Nc& f, const Var& v, const std::vector<std::size_t>& shape,
                const std::string& expected) {
  if (v.shape != shape) f.fail(v.name, "has dimensions " + shape_text(v) + "; expected " + expected);
}

std::optional<std::string> text_att(const Nc& f, int varid, const std::string& owner, const char* att) {
  nc_type t = NC_NAT;
  std::size_t len = 0;
  if (nc_inq_att(f.id, varid, att, &t, &len) != NC_NOERR) return std::nullopt;
  if (t != NC_CHAR) f.fail(owner + ":" + att, "must be text");
  std::string s(len, '\0');
  if (len > 0) f.check(nc_get_att_text(f.id, varid, att, s.data()), owner + ":" + att, "cannot read");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::optional<std::vector<double>> num_att(const Nc& f, int varid, const std::string& owner,
                                           const char* att) {
  nc_type t = NC_NAT;
  std::size_t len = 0;
  if (nc_inq_att(f.id, varid, att, &t, &len) != NC_NOERR) return std::nullopt;
  if (!is_numeric(t)) f.fail(owner + ":" + att, "must be numeric");
  if (len == 0) f.fail(owner + ":" + att, "is empty");
  std::vector<double> x(len);
  f.check(nc_get_att_double(f.id, varid, att, x.data()), owner + ":" + att, "cannot read");
  return x;
}

/// How raw values become physical ones (CF packing and fill rules, as the regular reader).
struct Unpack {
  std::vector<double> missing;
  double scale = 1.0, offset = 0.0;
  double valid_min = -std::numeric_limits<double>::infinity();
  double valid_max = std::numeric_limits<double>::infinity();
};

double default_fill(nc_type t) {
  switch (t) {
    case NC_SHORT: return NC_FILL_SHORT;
    case NC_INT: return NC_FILL_INT;
    case NC_FLOAT: return static_cast<double>(NC_FILL_FLOAT);
    case NC_DOUBLE: return NC_FILL_DOUBLE;
    case NC_USHORT: return NC_FILL_USHORT;
    case NC_UINT: return NC_FILL_UINT;
    default: return kNaN;
  }
}

Unpack unpack_of(const Nc& f, const Var& v) {
  Unpack u;
  const auto fill = num_att(f, v.id, v.name, "_FillValue");
  if (fill) u.missing.push_back(fill->front());
  else if (!std::isnan(default_fill(v.type))) u.missing.push_back(default_fill(v.type));
  if (const auto mv = num_att(f, v.id, v.name, "missing_value"))
    u.missing.insert(u.missing.end(), mv->begin(), mv->end());
  if (const auto s = num_att(f, v.id, v.name, "scale_factor")) {
    u.scale = s->front();
    if (!std::isfinite(u.scale) || u.scale == 0.0) f.fail(v.name + ":scale_factor", "must be finite and non-zero");
  }
  if (const auto o = num_att(f, v.id, v.name, "add_offset")) {
    u.offset = o->front();
    if (!std::isfinite(u.offset)) f.fail(v.name + ":add_offset", "must be finite");
  }
  if (const auto r = num_att(f, v.id, v.name, "valid_range")) {
    if (r->size() != 2) f.fail(v.name + ":valid_range", "must have two values");
    u.valid_min = (*r)[0];
    u.valid_max = (*r)[1];
  }
  if (const auto r = num_att(f, v.id, v.name, "valid_min")) u.valid_min = r->front();
  if (const auto r = num_att(f, v.id, v.name, "valid_max")) u.valid_max = r->front();
  return u;
}

/// A hyperslab as physical doubles, NaN where missing.
std::vector<double> read_slab(const Nc& f, const Var& v, const std::vector<std::size_t>& start,
                              const std::vector<std::size_t>& count) {
  std::size_t n = 1;
  for (std::size_t c : count) n *= c;
  std::vector<double> x(n);
  if (n == 0) return x;
  f.check(nc_get_vara_double(f.id, v.id, start.data(), count.data(), x.data()), v.name, "cannot read");
  const Unpack u = unpack_of(f, v);
  for (double& p : x) {
    bool miss = std::isnan(p) || p < u.valid_min || p > u.valid_max;
    for (double m : u.missing) miss = miss || p == m;
    p = miss ? kNaN : p * u.scale + u.offset;
  }
  return x;
}

std::vector<double> read_all(const Nc& f, const Var& v) {
  return read_slab(f, v, std::vector<std::size_t>(v.shape.size(), 0), v.shape);
}

/// A scalar parameter: a 0-D (or one-element) variable, else a global attribute of that name.
double scalar_param(const Nc& f, const std::string& name, const std::string& why) {
  if (const auto v = find_var(f, name)) {
    std::size_t n = 1;
    for (std::size_t c : v->shape) n *= c;
    if (n != 1) f.fail(name, "has " + std::to_string(n) + " values; expected a scalar");
    const double x = read_all(f, *v).front();
    if (!std::isfinite(x)) f.fail(name, "is not a finite number");
    return x;
  }
  if (const auto a = num_att(f, NC_GLOBAL, "", name.c_str())) {
    if (!std::isfinite(a->front())) f.fail(":" + name, "is not a finite number");
    return a->front();
  }
  f.fail(name, "not found (neither a variable nor a global attribute); a ROMS file needs it " + why);
}

double velocity_scale(const std::string& units) {
  const std::string u = lower_trim(units);
  for (const char* m : {"m/s", "m s-1", "m.s-1", "m s^-1", "m/sec", "meter second-1", "meters second-1",
                        "metre second-1", "metres second-1", "meter/second", "meters/second",
                        "meter s-1", "meters s-1", "meters per second", "meter per second"})
    if (u == m) return 1.0;
  for (const char* c : {"cm/s", "cm s-1", "centimeter second-1", "centimeters second-1",
                        "centimetre second-1", "centimetres second-1"})
    if (u == c) return 0.01;
  return 0.0;
}

/// Indices of the time slices the window keeps: inside it plus one each side; the nearest slice
/// when the window misses the file (as the regular reader).
std::pair<std::size_t, std::size_t> select_times(const std::vector<double>& t,
                                                 const ForecastReadOptions& o) {
  const std::size_t n = t.size();
  const double lo = o.time_min_s.value_or(-std::numeric_limits<double>::infinity());
  const double hi = o.time_max_s.value_or(std::numeric_limits<double>::infinity());
  if (hi < t.front()) return {0, 0};
  if (lo > t.back()) return {n - 1, n - 1};
  std::size_t a = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), lo) - t.begin());
  std::size_t b = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), hi) - t.begin());
  // [a, b) inside; widen by one each side
  if (a > 0) --a;
  if (b < n) ++b;
  if (b == 0) b = 1;
  return {a, b - 1};
}

struct TimeAxis {
  Var var;
  std::vector<double> unix_s;
};

TimeAxis read_time(const Nc& f, const Var& u) {
  const std::string& dim = u.dim_names.front();
  auto tv = find_var(f, dim);
  if (!tv) f.fail(u.name, "its first dimension '" + dim + "' has no coordinate variable '" + dim + "'");
  if (tv->shape.size() != 1) f.fail(tv->name, "has dimensions " + shape_text(*tv) + "; expected (" + dim + ")");
  const auto units = text_att(f, tv->id, tv->name, "units");
  if (!units) f.fail(tv->name + ":units", "missing; expected e.g. 'seconds since 2024-01-01 00:00:00'");
  const std::string calendar = text_att(f, tv->id, tv->name, "calendar").value_or("standard");
  std::pair<double, double> su;
  try {
    su = parse_cf_time_units(*units, calendar);
  } catch (const std::invalid_argument& e) {
    const bool cal = std::string(e.what()).find("calendar") != std::string::npos;
    f.fail(tv->name + (cal ? ":calendar" : ":units"), e.what());
  }
  TimeAxis ta{*tv, read_all(f, *tv)};
  for (std::size_t k = 0; k < ta.unix_s.size(); ++k) {
    double& x = ta.unix_s[k];
    if (!std::isfinite(x)) f.fail(tv->name, "time value " + std::to_string(k) + " is missing or not finite");
    x = su.second + x * su.first;
    if (k > 0 && !(x > ta.unix_s[k - 1])) f.fail(tv->name, "times are not strictly ascending at index " + std::to_string(k));
  }
  if (ta.unix_s.empty()) f.fail(tv->name, "dimension '" + dim + "' is empty");
  return ta;
}

/// The core of de-staggering on a block of rho points. `u` has nx+1 faces per row (face i is the
/// western face of rho column i, face i+1 its eastern); `u_face_exists[i]` false at the grid's
/// own edges, where the rho point takes its one face. `v` likewise with ny+1 rows of faces.
void destagger_block(std::size_t ny, std::size_t nx, const std::vector<double>& u,
                     const std::vector<unsigned char>& u_exists, const std::vector<double>& v,
                     const std::vector<unsigned char>& v_exists, const std::vector<double>& angle,
                     const std::vector<unsigned char>& water_padded, std::vector<double>& east,
                     std::vector<double>& north) {
  east.assign(ny * nx, kNaN);
  north.assign(ny * nx, kNaN);
  // water_padded is (ny + 2) x (nx + 2): the block with its neighbours all round.
  auto water_at = [&](std::ptrdiff_t j, std::ptrdiff_t i) {
    return water_padded[static_cast<std::size_t>(j + 1) * (nx + 2) + static_cast<std::size_t>(i + 1)] != 0;
  };
  // A face value: NaN next to land is the closed wall (0); NaN between two water points, missing.
  auto face = [](double x, bool wall) { return std::isnan(x) && wall ? 0.0 : x; };
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t p = j * nx + i;
      const auto jj = static_cast<std::ptrdiff_t>(j), ii = static_cast<std::ptrdiff_t>(i);
      if (!water_at(jj, ii)) continue;
      const bool uw = u_exists[i], ue = u_exists[i + 1];
      const bool vs = v_exists[j], vn = v_exists[j + 1];
      const double fw = face(u[j * (nx + 1) + i], !water_at(jj, ii - 1));
      const double fe = face(u[j * (nx + 1) + i + 1], !water_at(jj, ii + 1));
      const double fs = face(v[j * nx + i], !water_at(jj - 1, ii));
      const double fn = face(v[(j + 1) * nx + i], !water_at(jj + 1, ii));
      const double uxi = uw && ue ? 0.5 * (fw + fe) : (uw ? fw : fe);
      const double veta = vs && vn ? 0.5 * (fs + fn) : (vs ? fs : fn);
      if (std::isnan(uxi) || std::isnan(veta) || std::isnan(angle[p])) continue;
      const auto en = rotate_to_east_north(uxi, veta, angle[p]);
      east[p] = en.first;
      north[p] = en.second;
    }
  }
}

struct Box {
  double lon_lo, lon_hi, lat_lo, lat_hi;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Pure pieces
// ---------------------------------------------------------------------------------------------

double roms_z(int vtransform, double s, double cs, double h, double zeta, double hc) noexcept {
  if (!(h > 0.0)) return kNaN;
  if (vtransform == 1) {
    const double s0 = hc * s + (h - hc) * cs;
    return s0 + zeta * (1.0 + s0 / h);
  }
  if (vtransform == 2) {
    const double s0 = (hc * s + h * cs) / (hc + h);
    return zeta + (zeta + h) * s0;
  }
  return kNaN;
}

std::pair<double, double> rotate_to_east_north(double u, double v, double a) noexcept {
  const double c = std::cos(a), s = std::sin(a);
  return {u * c - v * s, u * s + v * c};
}

void destagger_rotate(std::size_t ny, std::size_t nx, const std::vector<double>& u,
                      const std::vector<double>& v, const std::vector<double>& angle_rad,
                      const std::vector<unsigned char>& water, std::vector<double>& east,
                      std::vector<double>& north) {
  if (ny < 2 || nx < 2 || u.size() != ny * (nx - 1) || v.size() != (ny - 1) * nx ||
      angle_rad.size() != ny * nx || water.size() != ny * nx)
    throw std::invalid_argument("destagger_rotate: inconsistent sizes");
  std::vector<double> pu(ny * (nx + 1), kNaN), pv((ny + 1) * nx, kNaN);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) pu[j * (nx + 1) + i + 1] = u[j * (nx - 1) + i];
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) pv[(j + 1) * nx + i] = v[j * nx + i];
  std::vector<unsigned char> ue(nx + 1, 1), ve(ny + 1, 1);
  ue.front() = ue.back() = 0;
  ve.front() = ve.back() = 0;
  std::vector<unsigned char> wp((ny + 2) * (nx + 2), 0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) wp[(j + 1) * (nx + 2) + i + 1] = water[j * nx + i];
  destagger_block(ny, nx, pu, ue, pv, ve, angle_rad, wp, east, north);
}

void interpolate_column(const std::vector<double>& d, const std::vector<double>& val, double floor_m,
                        const std::vector<double>& target, std::vector<double>& out) {
  out.assign(target.size(), kNaN);
  const std::size_t n = d.size();
  if (n == 0 || !(floor_m >= 0.0)) return;
  for (std::size_t k = 0; k < target.size(); ++k) {
    const double z = target[k];
    if (z > floor_m + 1e-9) continue;
    if (z <= d.front()) {
      out[k] = val.front();
    } else if (z >= d.back()) {
      out[k] = val.back();
    } else {
      const std::size_t b = static_cast<std::size_t>(std::upper_bound(d.begin(), d.end(), z) - d.begin());
      const std::size_t a = b - 1;
      const double w = (z - d[a]) / (d[b] - d[a]);
      out[k] = val[a] + w * (val[b] - val[a]);  // NaN at either level stays NaN
    }
  }
}

const std::vector<double>& standard_depths_m() {
  static const std::vector<double> levels{0,    2,    5,    10,   15,   20,   25,   30,   40,
                                          50,   60,   75,   100,  125,  150,  200,  250,  300,
                                          400,  500,  600,  750,  1000, 1250, 1500, 2000, 2500,
                                          3000, 4000, 5000, 6000, 8000, 11000};
  return levels;
}

CurvilinearResampler::CurvilinearResampler(std::size_t ny, std::size_t nx,
                                           const std::vector<double>& lon,
                                           const std::vector<double>& lat,
                                           std::vector<double> tlon, std::vector<double> tlat)
    : ny_(ny), nx_(nx), tlon_(std::move(tlon)), tlat_(std::move(tlat)) {
  if (lon.size() != ny * nx || lat.size() != ny * nx)
    throw std::invalid_argument("CurvilinearResampler: inconsistent sizes");
  hits_.assign(tlon_.size() * tlat_.size(), Hit{});
  if (ny < 2 || nx < 2) return;
  for (std::size_t j = 0; j + 1 < ny; ++j) {
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const std::size_t c[4] = {j * nx + i, j * nx + i + 1, (j + 1) * nx + i, (j + 1) * nx + i + 1};
      double lo_x = lon[c[0]], hi_x = lo_x, lo_y = lat[c[0]], hi_y = lo_y;
      for (std::size_t q : c) {
        lo_x = std::min(lo_x, lon[q]);
        hi_x = std::max(hi_x, lon[q]);
        lo_y = std::min(lo_y, lat[q]);
        hi_y = std::max(hi_y, lat[q]);
      }
      if (!(std::isfinite(lo_x) && std::isfinite(hi_x) && std::isfinite(lo_y) && std::isfinite(hi_y))) continue;
      const double eps = 1e-9;
      const auto i0 = std::lower_bound(tlon_.begin(), tlon_.end(), lo_x - eps) - tlon_.begin();
      const auto i1 = std::upper_bound(tlon_.begin(), tlon_.end(), hi_x + eps) - tlon_.begin();
      const auto j0 = std::lower_bound(tlat_.begin(), tlat_.end(), lo_y - eps) - tlat_.begin();
      const auto j1 = std::upper_bound(tlat_.begin(), tlat_.end(), hi_y + eps) - tlat_.begin();
      if (i0 >= i1 || j0 >= j1) continue;
      // Local metric: degrees of longitude shrunk by cos(latitude) about the cell's first corner.
      const double k = std::cos(lat[c[0]] * kPi / 180.0);
      const double x00 = 0, y00 = 0;
      const double x10 = (lon[c[1]] - lon[c[0]]) * k, y10 = lat[c[1]] - lat[c[0]];
      const double x01 = (lon[c[2]] - lon[c[0]]) * k, y01 = lat[c[2]] - lat[c[0]];
      const double x11 = (lon[c[3]] - lon[c[0]]) * k, y11 = lat[c[3]] - lat[c[0]];
      const double ax = x10 - x00, ay = y10 - y00, bx = x01 - x00, by = y01 - y00;
      const double cx = x11 - x10 - x01 + x00, cy = y11 - y10 - y01 + y00;
      const double scale = std::max({std::abs(ax), std::abs(ay), std::abs(bx), std::abs(by), 1e-300});
      for (auto jt = j0; jt < j1; ++jt) {
        for (auto it = i0; it < i1; ++it) {
          Hit& h = hits_[static_cast<std::size_t>(jt) * tlon_.size() + static_cast<std::size_t>(it)];
          if (h.cell != static_cast<std::size_t>(-1)) continue;
          const double px = (tlon_[static_cast<std::size_t>(it)] - lon[c[0]]) * k;
          const double py = tlat_[static_cast<std::size_t>(jt)] - lat[c[0]];
          double s = 0.5, t = 0.5;
          bool ok = false;
          for (int iter = 0; iter < 40; ++iter) {
            const double fx = ax * s + bx * t + cx * s * t - px;
            const double fy = ay * s + by * t + cy * s * t - py;
            const double j11 = ax + cx * t, j12 = bx + cx * s, j21 = ay + cy * t, j22 = by + cy * s;
            const double det = j11 * j22 - j12 * j21;
            if (!(std::abs(det) > 1e-14 * scale * scale)) break;
            const double ds = (fx * j22 - fy * j12) / det;
            const double dt = (j11 * fy - j21 * fx) / det;
            s -= ds;
            t -= dt;
            if (std::abs(ds) < 1e-13 && std::abs(dt) < 1e-13) {
              ok = true;
              break;
            }
          }
          const double tol = 1e-9;
          if (!ok || !(s >= -tol && s <= 1 + tol && t >= -tol && t <= 1 + tol)) continue;
          h.cell = c[0];
          h.s = std::clamp(s, 0.0, 1.0);
          h.t = std::clamp(t, 0.0, 1.0);
        }
      }
    }
  }
}

void CurvilinearResampler::resample(const std::vector<double>& src, std::vector<double>& out) const {
  if (src.size() != ny_ * nx_) throw std::invalid_argument("CurvilinearResampler::resample: wrong size");
  out.assign(hits_.size(), kNaN);
  for (std::size_t p = 0; p < hits_.size(); ++p) {
    const Hit& h = hits_[p];
    if (h.cell == static_cast<std::size_t>(-1)) continue;
    const double a = src[h.cell], b = src[h.cell + 1], c = src[h.cell + nx_], d = src[h.cell + nx_ + 1];
    if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) continue;
    out[p] = (1 - h.s) * (1 - h.t) * a + h.s * (1 - h.t) * b + (1 - h.s) * h.t * c + h.s * h.t * d;
  }
}

std::size_t CurvilinearResampler::inside_count() const noexcept {
  return static_cast<std::size_t>(std::count_if(hits_.begin(), hits_.end(), [](const Hit& h) {
    return h.cell != static_cast<std::size_t>(-1);
  }));
}

bool CurvilinearResampler::locate(std::size_t jt, std::size_t it, std::size_t& j, std::size_t& i,
                                  double& s, double& t) const noexcept {
  if (jt >= tlat_.size() || it >= tlon_.size()) return false;
  const Hit& h = hits_[jt * tlon_.size() + it];
  if (h.cell == static_cast<std::size_t>(-1)) return false;
  j = h.cell / nx_;
  i = h.cell % nx_;
  s = h.s;
  t = h.t;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

bool is_roms_layout(int ncid) noexcept {
  for (const char* name : {"lat_rho", "lon_rho", "s_rho"}) {
    int id = -1;
    if (nc_inq_varid(ncid, name, &id) != NC_NOERR) return false;
  }
  return true;
}

namespace {

/// What every ROMS read needs to know about the file before the data.
struct Layout {
  std::size_t M = 0, L = 0, N = 0;  // eta_rho, xi_rho, s_rho
  Var lon, lat, u, v;
  TimeAxis time;
};

Layout analyse(const Nc& f, const ForecastReadOptions& o) {
  Layout lay;
  lay.lon = need_var(f, "lon_rho", "for the positions of the rho points");
  lay.lat = need_var(f, "lat_rho", "for the positions of the rho points");
  if (lay.lon.shape.size() != 2) f.fail("lon_rho", "has dimensions " + shape_text(lay.lon) + "; expected (eta_rho, xi_rho)");
  lay.M = lay.lon.shape[0];
  lay.L = lay.lon.shape[1];
  if (lay.M < 2 || lay.L < 2) f.fail("lon_rho", "has dimensions " + shape_text(lay.lon) + "; a grid needs at least 2 x 2 rho points");
  need_shape(f, lay.lat, lay.lon.shape, "those of lon_rho " + shape_text(lay.lon));
  const Var s = need_var(f, "s_rho", "for the s-coordinate of each level");
  if (s.shape.size() != 1 || s.shape[0] == 0) f.fail("s_rho", "has dimensions " + shape_text(s) + "; expected (s_rho) with at least one level");
  lay.N = s.shape[0];
  const std::string un = o.u_var.empty() ? "u" : o.u_var;
  const std::string vn = o.v_var.empty() ? "v" : o.v_var;
  lay.u = need_var(f, un, "for the velocity along xi (on the u-grid)");
  lay.v = need_var(f, vn, "for the velocity along eta (on the v-grid)");
  const std::string M = std::to_string(lay.M), L = std::to_string(lay.L), N = std::to_string(lay.N);
  if (lay.u.shape.size() != 4)
    f.fail(un, "has dimensions " + shape_text(lay.u) + "; expected (ocean_time, s_rho=" + N + ", eta_u=" + M + ", xi_u=" + std::to_string(lay.L - 1) + ")");
  const std::size_t nt = lay.u.shape[0];
  need_shape(f, lay.u, {nt, lay.N, lay.M, lay.L - 1},
             "(ocean_time, s_rho=" + N + ", eta_u=" + M + ", xi_u=" + std::to_string(lay.L - 1) + ") for a " + M + " x " + L + " rho grid");
  need_shape(f, lay.v, {nt, lay.N, lay.M - 1, lay.L},
             "(ocean_time=" + std::to_string(nt) + ", s_rho=" + N + ", eta_v=" + std::to_string(lay.M - 1) + ", xi_v=" + L + ") for a " + M + " x " + L + " rho grid");
  if (lay.v.dim_names[0] != lay.u.dim_names[0])
    f.fail(vn, "its time dimension '" + lay.v.dim_names[0] + "' differs from " + un + "'s '" + lay.u.dim_names[0] + "'");
  if (nt == 0) f.fail(un, "dimension '" + lay.u.dim_names[0] + "' is empty");
  lay.time = read_time(f, lay.u);
  if (lay.time.unix_s.size() != nt) f.fail(lay.time.var.name, "has " + std::to_string(lay.time.unix_s.size()) + " values but " + un + " has " + std::to_string(nt) + " times");
  return lay;
}

double velocity_units(const Nc& f, const Var& v) {
  const auto units = text_att(f, v.id, v.name, "units");
  if (!units) f.fail(v.name + ":units", "missing; ROMS writes 'meter second-1' (a silent guess can be wrong by a factor of 100)");
  const double k = velocity_scale(*units);
  if (k == 0.0) f.fail(v.name + ":units", "unsupported velocity unit '" + *units + "' (expected m/s or cm/s)");
  return k;
}

}  // namespace

std::pair<double, double> roms_time_span(int ncid, const std::string& path, const ForecastReadOptions& o) {
  const Nc f{ncid, path};
  const Layout lay = analyse(f, o);
  return {lay.time.unix_s.front(), lay.time.unix_s.back()};
}

ForecastGrid read_roms_forecast(int ncid, const std::string& path, const ForecastReadOptions& o) {
  const Nc f{ncid, path};
  if (!o.u_err_var.empty())
    f.fail(o.u_err_var, "error standard deviations are not supported for ROMS files");
  const Layout lay = analyse(f, o);
  const std::size_t M = lay.M, L = lay.L, N = lay.N;
  const double uk = velocity_units(f, lay.u), vk = velocity_units(f, lay.v);

  // Vertical coordinate parameters.
  const std::vector<double> s_rho = read_all(f, need_var(f, "s_rho", ""));
  std::vector<double> cs;
  if (auto c = find_var(f, "Cs_r")) {
    if (c->shape != std::vector<std::size_t>{N}) f.fail("Cs_r", "has dimensions " + shape_text(*c) + "; expected (s_rho=" + std::to_string(N) + ")");
    cs = read_all(f, *c);
  } else if (auto a = num_att(f, NC_GLOBAL, "", "Cs_r")) {
    if (a->size() != N) f.fail(":Cs_r", "has " + std::to_string(a->size()) + " values; expected " + std::to_string(N));
    cs = *a;
  } else {
    f.fail("Cs_r", "variable not found; a ROMS file needs it for the stretching C(s) of each level");
  }
  for (std::size_t k = 0; k < N; ++k) {
    if (!(s_rho[k] >= -1.0 && s_rho[k] <= 0.0)) f.fail("s_rho", "value " + fmt(s_rho[k]) + " at level " + std::to_string(k) + " is outside [-1, 0]");
    if (!(cs[k] >= -1.0 && cs[k] <= 0.0)) f.fail("Cs_r", "value " + fmt(cs[k]) + " at level " + std::to_string(k) + " is outside [-1, 0]");
    if (k > 0 && !(s_rho[k] > s_rho[k - 1])) f.fail("s_rho", "is not strictly ascending (bottom to surface) at level " + std::to_string(k));
  }
  const double vt = scalar_param(f, "Vtransform", "to turn s-levels into depths");
  if (vt != 1.0 && vt != 2.0) f.fail("Vtransform", "is " + fmt(vt) + "; only 1 and 2 are defined");
  const int vtransform = static_cast<int>(vt);
  const double hc = scalar_param(f, "hc", "(the critical depth) to turn s-levels into depths");
  if (!(hc >= 0.0)) f.fail("hc", "is " + fmt(hc) + "; must be >= 0");

  // Positions, and the rho-point block the box needs.
  std::vector<double> lon = read_all(f, lay.lon);
  const std::vector<double> lat = read_all(f, lay.lat);
  double fmin = std::numeric_limits<double>::infinity(), fmax = -fmin, gmin = fmin, gmax = -fmin;
  for (std::size_t p = 0; p < M * L; ++p) {
    const std::size_t j = p / L, i = p % L;
    for (const std::vector<double>* c : std::initializer_list<const std::vector<double>*>{&lon, &lat})
      if (!std::isfinite((*c)[p]))
        f.fail(c == &lon ? "lon_rho" : "lat_rho", "value at (eta_rho " + std::to_string(j) + ", xi_rho " + std::to_string(i) + ") is missing or not finite");
    if (!(lat[p] >= -90.0 && lat[p] <= 90.0)) f.fail("lat_rho", "latitude " + fmt(lat[p]) + " outside [-90, 90]");
    // A grid across the seam of its convention (179.9 next to -179.9) is continuous about its
    // first rho point: every longitude within half a turn of it.
    lon[p] += 360.0 * std::round((lon[0] - lon[p]) / 360.0);
    fmin = std::min(fmin, lon[p]);
    fmax = std::max(fmax, lon[p]);
    gmin = std::min(gmin, lat[p]);
    gmax = std::max(gmax, lat[p]);
  }
  if (fmax - fmin > 180.0)
    f.fail("lon_rho", "longitudes span " + fmt(fmin) + " .. " + fmt(fmax) + " about the first rho point (more than 180 degrees: a global or near-global grid is not supported)");
  // Unwrapped west of -180 (a first point just east of the antimeridian): a turn east, into
  // [-180, 360).
  if (fmin < -180.0) {
    for (double& x : lon) x += 360.0;
    fmin += 360.0;
    fmax += 360.0;
  }

  // Mean rho spacing (m), from the grid's own edges: the target spacing.
  auto edge_m = [&](std::size_t p, std::size_t q) {
    const double k = std::cos(0.5 * (lat[p] + lat[q]) * kPi / 180.0);
    return std::hypot((lon[q] - lon[p]) * k, lat[q] - lat[p]) * kMetresPerDegree;
  };
  double sum_m = 0.0;
  std::size_t edges = 0;
  for (std::size_t j = 0; j < M; j += std::max<std::size_t>(1, M / 50))
    for (std::size_t i = 0; i + 1 < L; i += std::max<std::size_t>(1, L / 50)) {
      sum_m += edge_m(j * L + i, j * L + i + 1);
      ++edges;
    }
  for (std::size_t j = 0; j + 1 < M; j += std::max<std::size_t>(1, M / 50))
    for (std::size_t i = 0; i < L; i += std::max<std::size_t>(1, L / 50)) {
      sum_m += edge_m(j * L + i, (j + 1) * L + i);
      ++edges;
    }
  const double spacing_m = sum_m / static_cast<double>(edges);
  if (!(spacing_m > 0.0)) f.fail("lon_rho", "rho points coincide (zero grid spacing)");

  Box box{fmin, fmax, gmin, gmax};
  if (o.lon_min_deg) {
    double w = *o.lon_max_deg - *o.lon_min_deg;
    w -= 360.0 * std::floor(w / 360.0);
    const double centre = *o.lon_min_deg + 0.5 * w;
    const double shift = 360.0 * std::round((0.5 * (fmin + fmax) - centre) / 360.0);
    box.lon_lo = *o.lon_min_deg + shift;
    box.lon_hi = box.lon_lo + w;
  }
  if (o.lat_min_deg) {
    box.lat_lo = *o.lat_min_deg;
    box.lat_hi = *o.lat_max_deg;
  }
  // Target axes: the box plus one target spacing each side (as the regular reader keeps one grid
  // point beyond the box), at about the ROMS spacing.
  const double lat_c = 0.5 * (box.lat_lo + box.lat_hi);
  double dlat = spacing_m / kMetresPerDegree;
  double dlon = dlat / std::max(0.01, std::cos(lat_c * kPi / 180.0));
  auto count = [](double lo, double hi, double d) { return static_cast<std::size_t>(std::ceil((hi - lo) / d - 1e-9)) + 1; };
  while (count(box.lon_lo - dlon, box.lon_hi + dlon, dlon) * count(box.lat_lo - dlat, box.lat_hi + dlat, dlat) > kMaxTargetPoints) {
    dlon *= 1.25;
    dlat *= 1.25;
  }
  const double tlon0 = box.lon_lo - dlon, tlat0 = std::max(-90.0, box.lat_lo - dlat);
  const std::size_t ntx = count(tlon0, box.lon_hi + dlon, dlon);
  const std::size_t nty = count(tlat0, std::min(90.0, box.lat_hi + dlat), dlat);
  std::vector<double> tlon(ntx), tlat(nty);
  for (std::size_t k = 0; k < ntx; ++k) tlon[k] = tlon0 + dlon * static_cast<double>(k);
  for (std::size_t k = 0; k < nty; ++k) tlat[k] = std::min(90.0, tlat0 + dlat * static_cast<double>(k));
  if (tlon.front() < -180.0 || tlon.back() >= 360.0)
    f.fail("lon_rho", "the box's longitudes " + fmt(tlon.front()) + " .. " + fmt(tlon.back()) + " cannot be expressed within [-180, 360)");

  // Rho block: every cell whose bounding box meets the target axes' extent.
  std::size_t j0 = M, j1 = 0, i0 = L, i1 = 0;
  for (std::size_t j = 0; j + 1 < M; ++j)
    for (std::size_t i = 0; i + 1 < L; ++i) {
      const std::size_t c[4] = {j * L + i, j * L + i + 1, (j + 1) * L + i, (j + 1) * L + i + 1};
      double xl = lon[c[0]], xh = xl, yl = lat[c[0]], yh = yl;
      for (std::size_t q : c) {
        xl = std::min(xl, lon[q]); xh = std::max(xh, lon[q]);
        yl = std::min(yl, lat[q]); yh = std::max(yh, lat[q]);
      }
      if (xh < tlon.front() || xl > tlon.back() || yh < tlat.front() || yl > tlat.back()) continue;
      j0 = std::min(j0, j); j1 = std::max(j1, j + 1);
      i0 = std::min(i0, i); i1 = std::max(i1, i + 1);
    }
  if (j0 > j1)
    f.fail("lon_rho", "the box lon " + fmt(box.lon_lo) + " .. " + fmt(box.lon_hi) + ", lat " + fmt(box.lat_lo) + " .. " + fmt(box.lat_hi) +
                          " does not overlap the ROMS grid (lon " + fmt(fmin) + " .. " + fmt(fmax) + ", lat " + fmt(gmin) + " .. " + fmt(gmax) + ")");
  const std::size_t by = j1 - j0 + 1, bx = i1 - i0 + 1, nb = by * bx;
  std::vector<double> blon(nb), blat(nb);
  for (std::size_t j = 0; j < by; ++j)
    for (std::size_t i = 0; i < bx; ++i) {
      blon[j * bx + i] = lon[(j0 + j) * L + i0 + i];
      blat[j * bx + i] = lat[(j0 + j) * L + i0 + i];
    }

  auto read_rho2d = [&](const std::string& name, bool required, double absent, const std::string& why) {
    auto var = find_var(f, name);
    if (!var) {
      if (required) f.fail(name, "variable not found; a ROMS file needs it " + why);
      return std::vector<double>(nb, absent);
    }
    need_shape(f, *var, {M, L}, "(eta_rho=" + std::to_string(M) + ", xi_rho=" + std::to_string(L) + "), as lon_rho");
    return read_slab(f, *var, {j0, i0}, {by, bx});
  };
  const std::vector<double> h = read_rho2d("h", true, 0.0, "(the bathymetry) to turn s-levels into depths");
  const std::vector<double> angle = read_rho2d("angle", true, 0.0, "(the angle of the xi axis from east) to rotate u and v to east and north");
  // The mask one rho point beyond the block all round (clamped to the grid): de-staggering must
  // know whether the point across each face is land.
  const std::size_t pj0 = j0 > 0 ? j0 - 1 : 0, pj1 = std::min(j1 + 1, M - 1);
  const std::size_t pi0 = i0 > 0 ? i0 - 1 : 0, pi1 = std::min(i1 + 1, L - 1);
  std::vector<double> pmask((pj1 - pj0 + 1) * (pi1 - pi0 + 1), 1.0);
  if (auto mv = find_var(f, "mask_rho")) {
    need_shape(f, *mv, {M, L}, "(eta_rho=" + std::to_string(M) + ", xi_rho=" + std::to_string(L) + "), as lon_rho");
    pmask = read_slab(f, *mv, {pj0, pi0}, {pj1 - pj0 + 1, pi1 - pi0 + 1});
  }
  std::vector<unsigned char> water_padded((by + 2) * (bx + 2), 0);
  for (std::size_t j = pj0; j <= pj1; ++j)
    for (std::size_t i = pi0; i <= pi1; ++i) {
      const double m = pmask[(j - pj0) * (pi1 - pi0 + 1) + (i - pi0)];
      water_padded[(j + 1 - j0) * (bx + 2) + (i + 1 - i0)] = m != 0.0 && !std::isnan(m);
    }
  std::vector<unsigned char> water(nb);
  for (std::size_t p = 0; p < nb; ++p) {
    water[p] = water_padded[(p / bx + 1) * (bx + 2) + p % bx + 1];
    if (!water[p]) continue;
    const std::string at = " at (eta_rho " + std::to_string(j0 + p / bx) + ", xi_rho " + std::to_string(i0 + p % bx) + ")";
    if (!(h[p] > 0.0)) f.fail("h", "bathymetry " + fmt(h[p]) + " m" + at + " in water; expected a positive depth");
    if (!std::isfinite(angle[p])) f.fail("angle", "missing or not finite" + at);
    if (std::abs(angle[p]) > 2.0 * kPi + 1e-6) f.fail("angle", "value " + fmt(angle[p]) + at + " is beyond 2 pi: angle must be in radians");
  }

  // Times.
  const auto [t0, t1] = select_times(lay.time.unix_s, o);
  const std::size_t nt = t1 - t0 + 1;

  // Free surface for the kept times (absent: 0, the unperturbed depths).
  std::vector<double> zeta(nt * nb, 0.0);
  if (auto zv = find_var(f, "zeta")) {
    need_shape(f, *zv, {lay.u.shape[0], M, L}, "(" + lay.u.dim_names[0] + ", eta_rho, xi_rho), as u's time and lon_rho");
    zeta = read_slab(f, *zv, {t0, j0, i0}, {nt, by, bx});
    for (double z : zeta)
      if (std::abs(z) > 100.0) f.fail("zeta", "free surface " + fmt(z) + " m is implausible (units not metres?)");
  }

  // Floors, target depths, then the shallowest s-level any column needs.
  double max_floor = 0.0;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t p = 0; p < nb; ++p)
      if (water[p] && !std::isnan(zeta[t * nb + p])) max_floor = std::max(max_floor, zeta[t * nb + p] + h[p]);
  std::vector<double> depths;
  for (double d : standard_depths_m()) {
    if (d > max_floor + 1e-9) break;
    if (o.depth_max_m && !depths.empty() && depths.back() >= *o.depth_max_m) break;
    depths.push_back(d);
  }
  if (depths.empty()) depths.push_back(0.0);
  const double deepest_target = depths.back();
  std::size_t k_lo = N - 1;  // s index 0 = bottom
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t p = 0; p < nb; ++p) {
      if (!water[p] || std::isnan(zeta[t * nb + p])) continue;
      const double zt = zeta[t * nb + p];
      std::size_t k = N - 1;
      while (k > 0 && zt - roms_z(vtransform, s_rho[k], cs[k], h[p], zt, hc) < deepest_target) --k;
      k_lo = std::min(k_lo, k);
    }
  const std::size_t nk = N - k_lo;

  // u faces of the block: face index i (west of rho i) is u column i-1; v likewise.
  const std::size_t fu0 = i0 > 0 ? i0 - 1 : 0, fu1 = std::min(i1, L - 2);
  const std::size_t fv0 = j0 > 0 ? j0 - 1 : 0, fv1 = std::min(j1, M - 2);
  std::vector<unsigned char> u_exists(bx + 1), v_exists(by + 1);
  for (std::size_t i = 0; i <= bx; ++i) {
    const std::ptrdiff_t col = static_cast<std::ptrdiff_t>(i0 + i) - 1;
    u_exists[i] = col >= 0 && col <= static_cast<std::ptrdiff_t>(L - 2);
  }
  for (std::size_t j = 0; j <= by; ++j) {
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(j0 + j) - 1;
    v_exists[j] = row >= 0 && row <= static_cast<std::ptrdiff_t>(M - 2);
  }

  const CurvilinearResampler rs(by, bx, blon, blat, tlon, tlat);
  ForecastGrid g;
  g.lon_deg = tlon;
  g.lat_deg = tlat;
  g.depth_m = depths;
  g.time_s.assign(lay.time.unix_s.begin() + static_cast<std::ptrdiff_t>(t0),
                  lay.time.unix_s.begin() + static_cast<std::ptrdiff_t>(t1 + 1));
  const std::size_t nz = depths.size(), plane = ntx * nty;
  g.u_mps.assign(nt * nz * plane, kNaNf);
  g.v_mps.assign(nt * nz * plane, kNaNf);

  std::vector<double> east_z(nz * nb), north_z(nz * nb), east, north, pu((bx + 1) * by), pv((by + 1) * bx);
  std::vector<double> col_d(nk), col_u(nk), col_v(nk), out_u, out_v, level(nb), res;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t tf = t0 + t;
    const std::vector<double> uraw = read_slab(f, lay.u, {tf, k_lo, j0, fu0}, {1, nk, by, fu1 - fu0 + 1});
    const std::vector<double> vraw = read_slab(f, lay.v, {tf, k_lo, fv0, i0}, {1, nk, fv1 - fv0 + 1, bx});
    const std::size_t unx = fu1 - fu0 + 1, vny = fv1 - fv0 + 1;
    // Per s-level: de-stagger and rotate, then per column the depths.
    std::vector<double> east_s(nk * nb), north_s(nk * nb);
    for (std::size_t k = 0; k < nk; ++k) {
      std::fill(pu.begin(), pu.end(), kNaN);
      std::fill(pv.begin(), pv.end(), kNaN);
      for (std::size_t j = 0; j < by; ++j)
        for (std::size_t i = 0; i <= bx; ++i)
          if (u_exists[i]) {
            const std::size_t col = i0 + i - 1 - fu0;
            const double x = uraw[(k * by + j) * unx + col] * uk;
            if (std::abs(x) > kMaxPlausibleMps)
              f.fail(lay.u.name, "implausible velocity " + fmt(x) + " m/s at (eta_u " + std::to_string(j0 + j) + ", xi_u " + std::to_string(i0 + i - 1) + "), s-level " + std::to_string(k_lo + k) + ", time index " + std::to_string(tf));
            pu[j * (bx + 1) + i] = x;
          }
      for (std::size_t j = 0; j <= by; ++j)
        if (v_exists[j])
          for (std::size_t i = 0; i < bx; ++i) {
            const std::size_t row = j0 + j - 1 - fv0;
            const double x = vraw[(k * vny + row) * bx + i] * vk;
            if (std::abs(x) > kMaxPlausibleMps)
              f.fail(lay.v.name, "implausible velocity " + fmt(x) + " m/s at (eta_v " + std::to_string(j0 + j - 1) + ", xi_v " + std::to_string(i0 + i) + "), s-level " + std::to_string(k_lo + k) + ", time index " + std::to_string(tf));
            pv[j * bx + i] = x;
          }
      destagger_block(by, bx, pu, u_exists, pv, v_exists, angle, water_padded, east, north);
      std::copy(east.begin(), east.end(), east_s.begin() + static_cast<std::ptrdiff_t>(k * nb));
      std::copy(north.begin(), north.end(), north_s.begin() + static_cast<std::ptrdiff_t>(k * nb));
    }
    for (std::size_t p = 0; p < nb; ++p) {
      const double zt = zeta[t * nb + p];
      if (!water[p] || std::isnan(zt)) {
        for (std::size_t z = 0; z < nz; ++z) east_z[z * nb + p] = north_z[z * nb + p] = kNaN;
        continue;
      }
      // Top level first: depth below the free surface ascends.
      for (std::size_t q = 0; q < nk; ++q) {
        const std::size_t k = nk - 1 - q;
        col_d[q] = zt - roms_z(vtransform, s_rho[k_lo + k], cs[k_lo + k], h[p], zt, hc);
        col_u[q] = east_s[k * nb + p];
        col_v[q] = north_s[k * nb + p];
      }
      interpolate_column(col_d, col_u, zt + h[p], depths, out_u);
      interpolate_column(col_d, col_v, zt + h[p], depths, out_v);
      for (std::size_t z = 0; z < nz; ++z) {
        east_z[z * nb + p] = out_u[z];
        north_z[z * nb + p] = out_v[z];
      }
    }
    for (std::size_t z = 0; z < nz; ++z) {
      for (int comp = 0; comp < 2; ++comp) {
        const std::vector<double>& src = comp == 0 ? east_z : north_z;
        std::copy(src.begin() + static_cast<std::ptrdiff_t>(z * nb), src.begin() + static_cast<std::ptrdiff_t>((z + 1) * nb), level.begin());
        rs.resample(level, res);
        std::vector<float>& dst = comp == 0 ? g.u_mps : g.v_mps;
        for (std::size_t p = 0; p < plane; ++p) dst[(t * nz + z) * plane + p] = static_cast<float>(res[p]);
      }
    }
  }
  std::size_t valid = 0;
  for (std::size_t p = 0; p < g.u_mps.size(); ++p) {
    if (std::isnan(g.u_mps[p]) || std::isnan(g.v_mps[p])) g.u_mps[p] = g.v_mps[p] = kNaNf;
    else ++valid;
  }
  if (valid == 0)
    f.fail(lay.u.name, "contains no valid data in the selected region (every point is land, masked, missing or outside the ROMS grid)");
  g.sources = {path};
  return g;
}

}  // namespace meander::roms
