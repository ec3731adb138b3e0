// ROMS reader (issue 11, config/roms_forecast.hpp): the pure pieces (s-to-z, de-staggering and
// rotation, column interpolation, curvilinear resampling) against formulas and analytic fields,
// and whole files written by tests/data/write_roms_forecast.py (python3-netcdf4, independent of
// Meander) against the analytic current that script samples. Malformed variants are made from
// the good file with the netCDF-C API.
#include <netcdf.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "config/netcdf_forecast.hpp"
#include "config/roms_forecast.hpp"

using namespace meander;

namespace {

constexpr double kPi = 3.14159265358979323846;

// --- the analytic field of tests/data/write_roms_forecast.py, restated ------------------------
constexpr double kLon0 = -73.8, kLat0 = 39.4, kR = 6371008.8, kAngle = kPi / 6.0, kDx = 2000.0;
constexpr double kMPerDeg = kR * kPi / 180.0;
constexpr double kT0 = 1717200000.0, kDays4 = 4 * 86400.0;
constexpr int kL = 46, kM = 36;
constexpr double kIslandX = 22000.0, kIslandY = 50000.0, kIslandR = 6000.0;

void local_xy(double lon, double lat, double& x, double& y) {
  x = (lon - kLon0) * std::cos(kLat0 * kPi / 180.0) * kMPerDeg;
  y = (lat - kLat0) * kMPerDeg;
}

std::pair<double, double> analytic(double lon, double lat, double depth, double unix_s) {
  double x, y;
  local_xy(lon, lat, x, y);
  const double xc = 10000.0, yc = 75000.0, rr = 15000.0, vmax = 0.2;
  const double dx = x - xc, dy = y - yc;
  const double g = std::exp(0.5 - (dx * dx + dy * dy) / (2 * rr * rr));
  const double ue = 0.15 - vmax * dy / rr * g, vn = 0.05 + vmax * dx / rr * g;
  const double prof = 0.5 + 0.5 * std::exp(-depth / 30.0);
  const double amp = 1.0 + 0.2 * (unix_s - kT0) / kDays4;
  return {ue * prof * amp, vn * prof * amp};
}

// Fractional grid indices (xi, eta) of a lon/lat: the inverse of the writer's Mercator layout.
void grid_index(double lon, double lat, double& xi, double& eta) {
  const double k = kR * std::cos(kLat0 * kPi / 180.0);
  const double y0 = k * std::log(std::tan(kPi / 4 + kLat0 * kPi / 360.0));
  const double x = (lon - kLon0) * kPi / 180.0 * k;
  const double y = k * std::log(std::tan(kPi / 4 + lat * kPi / 360.0)) - y0;
  xi = (x * std::cos(kAngle) + y * std::sin(kAngle)) / kDx;
  eta = (-x * std::sin(kAngle) + y * std::cos(kAngle)) / kDx;
}

// --- fixtures --------------------------------------------------------------------------------
std::string python() { return MEANDER_TEST_PYTHON; }

/// This run's scratch directory, removed when the tests end.
std::filesystem::path temp_dir() {
  struct Dir {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("meander_roms_tests_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// The python-written ROMS file (Vtransform 1 or 2), written once per run; empty when python3
/// with netCDF4 and numpy is missing (the file tests are then skipped with a warning).
std::string roms_file(int vtransform) {
  static std::string cached[3];
  if (!cached[vtransform].empty()) return cached[vtransform];
  const std::string out = (temp_dir() / ("roms_vt" + std::to_string(vtransform) + ".nc")).string();
  const std::string cmd = python() + " " + MEANDER_ROMS_WRITER + " " + out + " --vtransform " +
                          std::to_string(vtransform) + " > /dev/null";
  if (python().empty() || std::system(cmd.c_str()) != 0) return {};
  return cached[vtransform] = out;
}

/// A copy of the good file changed by `edit(ncid)` in define mode.
template <class F>
std::string broken_copy(const std::string& name, F edit) {
  const std::string good = roms_file(2);
  const std::string out = (temp_dir() / (name + ".nc")).string();
  std::filesystem::copy_file(good, out, std::filesystem::copy_options::overwrite_existing);
  int id = -1;
  REQUIRE(nc_open(out.c_str(), NC_WRITE, &id) == NC_NOERR);
  REQUIRE(nc_redef(id) == NC_NOERR);
  edit(id);
  nc_enddef(id);
  REQUIRE(nc_close(id) == NC_NOERR);
  return out;
}

int varid(int nc, const char* name) {
  int id = -1;
  REQUIRE(nc_inq_varid(nc, name, &id) == NC_NOERR);
  return id;
}

std::string error_of(const std::string& path, const ForecastReadOptions& o = {}) {
  try {
    (void)read_forecast(path, o);
  } catch (const ForecastError& e) {
    return e.what();
  }
  return "(no error)";
}

ForecastReadOptions mission_box() {
  ForecastReadOptions o;
  o.lon_min_deg = -74.0;
  o.lon_max_deg = -73.2;
  o.lat_min_deg = 39.55;
  o.lat_max_deg = 40.05;
  return o;
}

}  // namespace

TEST_CASE("roms_z follows the ROMS wiki formulas for Vtransform 1 and 2", "[roms]") {
  const double s = -0.3, C = -0.12, h = 80.0, zeta = 0.4, hc = 20.0;
  // Vtransform 1: S = hc s + (h - hc) C; z = S + zeta (1 + S / h)
  const double s1 = hc * s + (h - hc) * C;  // -6 - 7.2 = -13.2
  CHECK(roms::roms_z(1, s, C, h, zeta, hc) == Approx(s1 + zeta * (1 + s1 / h)).epsilon(1e-14));
  CHECK(roms::roms_z(1, s, C, h, zeta, hc) == Approx(-13.2 + 0.4 * (1 - 13.2 / 80.0)));
  // Vtransform 2: S = (hc s + h C) / (hc + h); z = zeta + (zeta + h) S
  const double s2 = (hc * s + h * C) / (hc + h);  // (-6 - 9.6) / 100 = -0.156
  CHECK(roms::roms_z(2, s, C, h, zeta, hc) == Approx(zeta + (zeta + h) * s2).epsilon(1e-14));
  CHECK(roms::roms_z(2, s, C, h, zeta, hc) == Approx(0.4 + 80.4 * -0.156));
  // Both put the surface (s = C = 0) at zeta and the bottom (s = C = -1) at -h.
  for (int vt : {1, 2}) {
    CHECK(roms::roms_z(vt, 0.0, 0.0, h, zeta, hc) == Approx(zeta));
    CHECK(roms::roms_z(vt, -1.0, -1.0, h, zeta, hc) == Approx(-h));
  }
  CHECK(std::isnan(roms::roms_z(3, s, C, h, zeta, hc)));
  CHECK(std::isnan(roms::roms_z(2, s, C, 0.0, zeta, hc)));
}

TEST_CASE("de-staggering and rotation recover the east/north current at rho points", "[roms]") {
  // A 12 x 15 grid 2 km apart with xi 30 degrees north of east; the analytic current (smooth,
  // not uniform) is sampled as grid components at u- and v-points.
  const std::size_t ny = 12, nx = 15;
  auto pos = [&](double xi, double eta, double& lon, double& lat) {
    const double x = xi * kDx * std::cos(kAngle) - eta * kDx * std::sin(kAngle) + 10000.0;
    const double y = xi * kDx * std::sin(kAngle) + eta * kDx * std::cos(kAngle) + 55000.0;
    lon = kLon0 + x / (std::cos(kLat0 * kPi / 180.0) * kMPerDeg);
    lat = kLat0 + y / kMPerDeg;
  };
  auto grid_uv = [&](double xi, double eta, double& uxi, double& veta) {
    double lon, lat;
    pos(xi, eta, lon, lat);
    const auto [e, n] = analytic(lon, lat, 0.0, kT0);
    uxi = e * std::cos(kAngle) + n * std::sin(kAngle);
    veta = -e * std::sin(kAngle) + n * std::cos(kAngle);
  };
  std::vector<double> u(ny * (nx - 1)), v((ny - 1) * nx), angle(ny * nx, kAngle), e, n;
  std::vector<unsigned char> water(ny * nx, 1);
  double dummy;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) grid_uv(static_cast<double>(i) + 0.5, static_cast<double>(j), u[j * (nx - 1) + i], dummy);
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) grid_uv(static_cast<double>(i), static_cast<double>(j) + 0.5, dummy, v[j * nx + i]);
  water[5 * nx + 7] = 0;  // one land point
  roms::destagger_rotate(ny, nx, u, v, angle, water, e, n);
  double worst = 0.0;
  for (std::size_t j = 1; j + 1 < ny; ++j)
    for (std::size_t i = 1; i + 1 < nx; ++i) {
      if (!water[j * nx + i]) continue;
      // the neighbours of the land point see a closed wall there: skip them
      if ((j == 5 && (i == 6 || i == 8)) || (i == 7 && (j == 4 || j == 6))) continue;
      double lon, lat;
      pos(static_cast<double>(i), static_cast<double>(j), lon, lat);
      const auto [ae, an] = analytic(lon, lat, 0.0, kT0);
      worst = std::max({worst, std::abs(e[j * nx + i] - ae), std::abs(n[j * nx + i] - an)});
    }
  INFO("max interior error " << worst << " m/s");
  CHECK(worst < 2e-3);  // second order in the 2 km spacing against a 15 km eddy
  CHECK(std::isnan(e[5 * nx + 7]));
  CHECK(std::isnan(n[5 * nx + 7]));

  // A uniform current is recovered exactly, edges included (they take their one face).
  const double ue = 0.3, vn = -0.2;
  std::fill(u.begin(), u.end(), ue * std::cos(kAngle) + vn * std::sin(kAngle));
  std::fill(v.begin(), v.end(), -ue * std::sin(kAngle) + vn * std::cos(kAngle));
  std::fill(water.begin(), water.end(), 1);
  roms::destagger_rotate(ny, nx, u, v, angle, water, e, n);
  for (std::size_t p = 0; p < ny * nx; ++p) {
    CHECK(e[p] == Approx(ue).margin(1e-12));
    CHECK(n[p] == Approx(vn).margin(1e-12));
  }
  // Rotation alone: xi 90 degrees from east means u_xi is northward.
  const auto en = roms::rotate_to_east_north(1.0, 0.0, kPi / 2);
  CHECK(en.first == Approx(0.0).margin(1e-15));
  CHECK(en.second == Approx(1.0));
}

TEST_CASE("a column is interpolated linearly, held to the surface and the floor, NaN below", "[roms]") {
  const std::vector<double> d{1.0, 4.0, 10.0, 30.0}, val{1.0, 2.0, 3.0, 5.0}, target{0, 2, 5, 10, 20, 30, 40, 50};
  std::vector<double> out;
  roms::interpolate_column(d, val, 45.0, target, out);
  CHECK(out[0] == 1.0);                        // above the top level: the top value
  CHECK(out[1] == Approx(1.0 + 1.0 / 3.0));    // between 1 and 4 m
  CHECK(out[2] == Approx(2.0 + 1.0 / 6.0));
  CHECK(out[3] == 3.0);
  CHECK(out[4] == Approx(4.0));
  CHECK(out[5] == 5.0);
  CHECK(out[6] == 5.0);                        // below the deepest level, above the floor
  CHECK(std::isnan(out[7]));                   // below the floor (45 m)
  std::vector<double> gap = val;
  gap[2] = std::numeric_limits<double>::quiet_NaN();
  roms::interpolate_column(d, gap, 45.0, target, out);
  CHECK(std::isnan(out[2]));
  CHECK(std::isnan(out[3]));
  CHECK(out[1] == Approx(1.0 + 1.0 / 3.0));
}

TEST_CASE("the curvilinear resampler is exact for linear fields and NaN outside the grid", "[roms]") {
  // A rotated, slightly sheared grid: lon/lat an affine function of (i, j) plus a bend.
  const std::size_t ny = 10, nx = 14;
  std::vector<double> lon(ny * nx), lat(ny * nx), f(ny * nx);
  for (std::size_t jj = 0; jj < ny; ++jj)
    for (std::size_t ii = 0; ii < nx; ++ii) {
      const double i = static_cast<double>(ii), j = static_cast<double>(jj);
      lon[jj * nx + ii] = -74.0 + 0.02 * i * std::cos(0.5) - 0.02 * j * std::sin(0.5);
      lat[jj * nx + ii] = 39.0 + 0.015 * i * std::sin(0.5) + 0.015 * j * std::cos(0.5) + 1e-4 * i * i;
    }
  std::vector<double> tl, tb;
  for (int k = 0; k <= 60; ++k) tl.push_back(-74.2 + 0.008 * k);
  for (int k = 0; k <= 40; ++k) tb.push_back(38.95 + 0.008 * k);
  const roms::CurvilinearResampler rs(ny, nx, lon, lat, tl, tb);
  REQUIRE(rs.inside_count() > 100);
  // f is bilinear in the cell coordinates: recovered exactly wherever the target is inside.
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double x = static_cast<double>(i), y = static_cast<double>(j);
      f[j * nx + i] = 2.0 * x - 3.0 * y + 0.5 * x * y;
    }
  std::vector<double> out;
  rs.resample(f, out);
  std::size_t inside = 0;
  for (std::size_t jt = 0; jt < tb.size(); ++jt)
    for (std::size_t it = 0; it < tl.size(); ++it) {
      std::size_t j, i;
      double s, t;
      const double x = out[jt * tl.size() + it];
      if (!rs.locate(jt, it, j, i, s, t)) {
        CHECK(std::isnan(x));
        continue;
      }
      ++inside;
      // the located point maps back onto the target
      const std::size_t c = j * nx + i;
      const double bl = (1 - s) * (1 - t) * lon[c] + s * (1 - t) * lon[c + 1] + (1 - s) * t * lon[c + nx] + s * t * lon[c + nx + 1];
      const double bb = (1 - s) * (1 - t) * lat[c] + s * (1 - t) * lat[c + 1] + (1 - s) * t * lat[c + nx] + s * t * lat[c + nx + 1];
      CHECK(bl == Approx(tl[it]).margin(1e-10));
      CHECK(bb == Approx(tb[jt]).margin(1e-10));
      const double fi = static_cast<double>(i) + s, fj = static_cast<double>(j) + t;
      CHECK(x == Approx(2.0 * fi - 3.0 * fj + 0.5 * fi * fj).margin(1e-9));
    }
  CHECK(inside == rs.inside_count());
  // A corner on land makes its cells NaN, and only those.
  f[4 * nx + 6] = std::numeric_limits<double>::quiet_NaN();
  rs.resample(f, out);
  for (std::size_t jt = 0; jt < tb.size(); ++jt)
    for (std::size_t it = 0; it < tl.size(); ++it) {
      std::size_t j, i;
      double s, t;
      if (!rs.locate(jt, it, j, i, s, t)) continue;
      const bool touches = (j == 4 || j == 3) && (i == 6 || i == 5);
      const bool on_edge = (s == 0.0 || s == 1.0 || t == 0.0 || t == 1.0);
      if (touches) CHECK(std::isnan(out[jt * tl.size() + it]));
      else if (!on_edge) CHECK(!std::isnan(out[jt * tl.size() + it]));
    }
}

TEST_CASE("a ROMS file becomes a regular grid matching the analytic current", "[roms]") {
  for (int vt : {2, 1}) {
    const std::string path = roms_file(vt);
    if (path.empty()) {
      WARN("python3 with netCDF4 and numpy not found: ROMS file tests skipped");
      return;
    }
    CAPTURE(vt);
    ForecastReadOptions o = mission_box();
    o.depth_max_m = 45.0;
    o.time_min_s = kT0 + 6 * 3600.0;
    o.time_max_s = kT0 + 12 * 3600.0;
    const ForecastGrid g = read_forecast(path, o);
    // The provider from the ROMS global attribute `type` (no institution or title written).
    CHECK(g.provider == "ROMS/TOMS history file (synthetic, Meander tests)");
    REQUIRE(g.velocity_storage.size() == 2);
    CHECK(g.velocity_storage[0].name == "u");
    // Times: 6..12 h plus one slice each side, every 3 h.
    REQUIRE(g.nt() == 5);
    CHECK(g.time_s.front() == kT0 + 3 * 3600.0);
    CHECK(g.time_s.back() == kT0 + 15 * 3600.0);
    // Depths: the standard set down to 45 m plus the first level below.
    CHECK(g.depth_m == std::vector<double>{0, 2, 5, 10, 15, 20, 25, 30, 40, 50});
    // Regular axes at about the ROMS spacing (2 km), covering the box plus one point.
    REQUIRE(g.nx() > 10);
    const double dlat = g.lat_deg[1] - g.lat_deg[0];
    CHECK(dlat * kMPerDeg == Approx(kDx).epsilon(0.02));
    CHECK(g.lon_deg.front() < -74.0);
    CHECK(g.lon_deg.back() > -73.2);
    CHECK(g.lat_deg.front() < 39.55);
    CHECK(g.lat_deg.back() > 40.05);
    CHECK(g.sources == std::vector<std::string>{path});

    double worst = 0.0, sum2 = 0.0;
    std::size_t n = 0, inside = 0, outside_nan = 0, outside = 0, island_nan = 0, island = 0;
    for (std::size_t t = 0; t < g.nt(); ++t)
      for (std::size_t z = 0; z < g.nz(); ++z)
        for (std::size_t j = 0; j < g.ny(); ++j)
          for (std::size_t i = 0; i < g.nx(); ++i) {
            const double lon = g.lon_deg[i], lat = g.lat_deg[j];
            const float u = g.u_mps[g.index(t, z, j, i)], v = g.v_mps[g.index(t, z, j, i)];
            CHECK(std::isnan(u) == std::isnan(v));
            double xi, eta, x, y;
            grid_index(lon, lat, xi, eta);
            local_xy(lon, lat, x, y);
            const double r_island = std::hypot(x - kIslandX, y - kIslandY);
            if (xi < -0.01 || eta < -0.01 || xi > kL - 1 + 0.01 || eta > kM - 1 + 0.01) {
              ++outside;
              outside_nan += std::isnan(u);
              continue;
            }
            if (r_island < kIslandR - kDx) {
              ++island;
              island_nan += std::isnan(u);
              continue;
            }
            // Interior water: away from the grid's edge row (one-sided faces) and the island's
            // cells (closed walls).
            if (xi < 1 || eta < 1 || xi > kL - 2 || eta > kM - 2 || r_island < kIslandR + 2 * kDx) continue;
            // The deepest floor in the box is about 200 m, the shallowest 60 m: 50 m is water.
            ++inside;
            REQUIRE(!std::isnan(u));
            const auto [ae, an] = analytic(lon, lat, g.depth_m[z], g.time_s[t]);
            const double err = std::max(std::abs(u - ae), std::abs(v - an));
            worst = std::max(worst, err);
            sum2 += (u - ae) * (u - ae) + (v - an) * (v - an);
            n += 2;
          }
    const double rms = std::sqrt(sum2 / static_cast<double>(n));
    WARN("Vtransform " << vt << ": " << inside << " interior water samples, max error " << worst
                       << " m/s, rms " << rms << " m/s against the analytic current (up to 0.35 m/s)");
    CHECK(inside > 1000);
    CHECK(worst < 0.01);
    CHECK(rms < 0.003);
    // Outside the curvilinear grid: NaN (land / no data), and there are such points in the box.
    CHECK(outside > 100);
    CHECK(outside_nan == outside);
    // The island (mask_rho = 0): NaN.
    CHECK(island > 4);
    CHECK(island_nan == island);
  }
}

TEST_CASE("a ROMS column is NaN below its floor and read only down to the depth limit", "[roms]") {
  const std::string path = roms_file(2);
  if (path.empty()) return;
  ForecastReadOptions o = mission_box();
  o.time_min_s = o.time_max_s = kT0;
  const ForecastGrid g = read_forecast(path, o);
  // No depth limit: levels down to the deepest floor in the box (< 200 m + zeta).
  CHECK(g.depth_m.back() <= 200.0);
  CHECK(g.depth_m.back() >= 150.0);
  // The floor deepens from 60 m (xi = 0) to 200 m (xi = 45): columns at 6 <= xi <= 11 (all
  // four corners of their cell between 75 m and 100 m deep) have 75 m but not 100 m.
  std::size_t checked = 0;
  const std::size_t z75 = static_cast<std::size_t>(std::find(g.depth_m.begin(), g.depth_m.end(), 75.0) - g.depth_m.begin());
  const std::size_t z100 = z75 + 1;
  REQUIRE(z100 < g.nz());
  for (std::size_t j = 0; j < g.ny(); ++j)
    for (std::size_t i = 0; i < g.nx(); ++i) {
      double xi, eta, x, y;
      grid_index(g.lon_deg[i], g.lat_deg[j], xi, eta);
      local_xy(g.lon_deg[i], g.lat_deg[j], x, y);
      if (xi < 6 || xi > 11 || eta < 1 || eta > kM - 2 || std::hypot(x - kIslandX, y - kIslandY) < kIslandR + 2 * kDx) continue;
      ++checked;
      CHECK(!std::isnan(g.u_mps[g.index(0, z75, j, i)]));
      CHECK(std::isnan(g.u_mps[g.index(0, z100, j, i)]));
    }
  CHECK(checked > 10);
  // In the time window only the nearest slice when the window misses the file.
  o.time_min_s = o.time_max_s = kT0 + 30 * 86400.0;
  CHECK(read_forecast(path, o).nt() == 1);
  // The series span names the file's own first and last ocean_time.
  const auto span = forecast_series_time_span({path}, o);
  CHECK(span.first == kT0);
  CHECK(span.second == kT0 + 32 * 3 * 3600.0);
  // A box in the 0..360 convention reads the same.
  ForecastReadOptions o360 = mission_box();
  o360.lon_min_deg = 360.0 - 74.0;
  o360.lon_max_deg = 360.0 - 73.2;
  o360.time_min_s = o360.time_max_s = kT0;
  const ForecastGrid g360 = read_forecast(path, o360);
  CHECK(g360.lon_deg == g.lon_deg);
  CHECK(g360.nx() == g.nx());
}

TEST_CASE("a ROMS grid across the antimeridian reads as the same grid away from it", "[roms][seam]") {
  const std::string good = roms_file(2);
  if (good.empty()) return;
  ForecastReadOptions o = mission_box();
  o.time_min_s = o.time_max_s = kT0 + 6 * 3600.0;
  o.depth_max_m = 20.0;
  const ForecastGrid ref = read_forecast(good, o);
  // Moved east by `delta` and written in -180..180, so that lon_rho jumps from about 180 to
  // about -180 inside the grid: its first rho point west of the antimeridian (179.8), or east
  // of it (-179.9, the grid then unwrapped a turn east).
  for (const double delta : {253.6, 253.9}) {
    CAPTURE(delta);
    const std::string path = (temp_dir() / ("roms_antimeridian_" + std::to_string(static_cast<int>(delta * 10)) + ".nc")).string();
    std::filesystem::copy_file(good, path, std::filesystem::copy_options::overwrite_existing);
    int nc = -1;
    REQUIRE(nc_open(path.c_str(), NC_WRITE, &nc) == NC_NOERR);
    std::vector<double> lon(static_cast<std::size_t>(kL * kM));
    const int lon_id = varid(nc, "lon_rho");
    REQUIRE(nc_get_var_double(nc, lon_id, lon.data()) == NC_NOERR);
    std::size_t east = 0, west = 0;
    for (double& x : lon) {
      x = std::remainder(x + delta, 360.0);
      (x > 0 ? east : west) += 1;
    }
    REQUIRE(east > 0);
    REQUIRE(west > 0);
    REQUIRE(nc_put_var_double(nc, lon_id, lon.data()) == NC_NOERR);
    REQUIRE(nc_close(nc) == NC_NOERR);
    ForecastReadOptions od = o;
    od.lon_min_deg = std::remainder(*o.lon_min_deg + delta, 360.0);  // 179.6 or 179.9
    od.lon_max_deg = std::remainder(*o.lon_max_deg + delta, 360.0);  // -179.6 or -179.3
    const ForecastGrid g = read_forecast(path, od);
    REQUIRE(g.nx() == ref.nx());
    REQUIRE(g.ny() == ref.ny());
    CHECK(g.lon_deg.front() > 179.0);  // continuous across 180, within [-180, 360)
    CHECK(g.lon_deg.back() > 180.0);
    for (std::size_t i = 0; i < g.nx(); ++i) CHECK(g.lon_deg[i] == Approx(ref.lon_deg[i] + delta).margin(1e-9));
    // (The target spacing comes from the grid's edges in degrees: equal to rounding.)
    for (std::size_t j = 0; j < g.ny(); ++j) CHECK(g.lat_deg[j] == Approx(ref.lat_deg[j]).margin(1e-9));
    CHECK(g.depth_m == ref.depth_m);
    std::size_t nan_mismatch = 0, valid = 0;
    double worst = 0.0;
    for (std::size_t n = 0; n < g.u_mps.size(); ++n) {
      if (std::isnan(g.u_mps[n]) != std::isnan(ref.u_mps[n])) {
        ++nan_mismatch;
        continue;
      }
      if (std::isnan(g.u_mps[n])) continue;
      ++valid;
      worst = std::max({worst, std::abs(double(g.u_mps[n]) - ref.u_mps[n]), std::abs(double(g.v_mps[n]) - ref.v_mps[n])});
    }
    CHECK(nan_mismatch == 0);
    CHECK(valid > 1000);
    CHECK(worst < 1e-5);
  }
}

TEST_CASE("a malformed ROMS file is a ForecastError naming the file and the variable", "[roms]") {
  if (roms_file(2).empty()) return;
  auto expect = [](const std::string& path, const std::string& what, const ForecastReadOptions& o = {}) {
    const std::string msg = error_of(path, o);
    INFO(msg);
    CHECK(msg.rfind(path + ": " + what, 0) == 0);
  };
  expect(broken_copy("no_cs_r", [](int nc) { REQUIRE(nc_rename_var(nc, varid(nc, "Cs_r"), "Cs_w") == NC_NOERR); }),
         "Cs_r: variable not found");
  expect(broken_copy("no_h", [](int nc) { REQUIRE(nc_rename_var(nc, varid(nc, "h"), "bathy") == NC_NOERR); }),
         "h: variable not found");
  expect(broken_copy("no_angle", [](int nc) { REQUIRE(nc_rename_var(nc, varid(nc, "angle"), "ang") == NC_NOERR); }),
         "angle: variable not found");
  expect(broken_copy("no_units", [](int nc) { REQUIRE(nc_del_att(nc, varid(nc, "u"), "units") == NC_NOERR); }),
         "u:units: missing");
  expect(broken_copy("knots", [](int nc) { REQUIRE(nc_put_att_text(nc, varid(nc, "v"), "units", 5, "knots") == NC_NOERR); }),
         "v:units: unsupported velocity unit 'knots'");
  expect(broken_copy("time_units", [](int nc) {
           REQUIRE(nc_put_att_text(nc, varid(nc, "ocean_time"), "units", 7, "seconds") == NC_NOERR);
         }),
         "ocean_time:units: ");
  expect(broken_copy("vtransform3", [](int nc) {
           nc_enddef(nc);
           const int three = 3;
           REQUIRE(nc_put_var_int(nc, varid(nc, "Vtransform"), &three) == NC_NOERR);
           nc_redef(nc);
         }),
         "Vtransform: is 3; only 1 and 2 are defined");
  expect(broken_copy("no_vtransform", [](int nc) { REQUIRE(nc_rename_var(nc, varid(nc, "Vtransform"), "Vt") == NC_NOERR); }),
         "Vtransform: not found");
  // u on the wrong grid (an override naming a 2-D variable).
  ForecastReadOptions wrong;
  wrong.u_var = "lon_u";
  expect(roms_file(2), "lon_u: has dimensions (eta_u=36, xi_u=45); expected (ocean_time, s_rho=12, eta_u=36, xi_u=45)", wrong);
  ForecastReadOptions wrong_v;
  wrong_v.v_var = "u";
  expect(roms_file(2), "u: has dimensions (ocean_time=33, s_rho=12, eta_u=36, xi_u=45); expected (ocean_time=33, s_rho=12, eta_v=35, xi_v=46)", wrong_v);
  // A box off the grid.
  ForecastReadOptions far;
  far.lon_min_deg = 10.0;
  far.lon_max_deg = 11.0;
  far.lat_min_deg = 0.0;
  far.lat_max_deg = 1.0;
  expect(roms_file(2), "lon_rho: the box lon 10 .. 11, lat 0 .. 1 does not overlap the ROMS grid", far);
  // Error variables are not supported for ROMS.
  ForecastReadOptions errs;
  errs.u_err_var = "u";
  errs.v_err_var = "v";
  expect(roms_file(2), "u: error standard deviations are not supported", errs);
  // A truncated file is refused before any ROMS parsing (the generic open checks).
  const std::string cut = (temp_dir() / "cut.nc").string();
  std::filesystem::copy_file(roms_file(2), cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
  const std::string msg = error_of(cut);
  INFO(msg);
  CHECK(msg.rfind(cut + ": ", 0) == 0);
}
