#include "config/geodesy.hpp"
#include "domain/gridded_field.hpp"

#include "tests/test_mappings.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <utility>

using namespace meander;

namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kR = 6371000.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHour = 3600.0;
constexpr double kEpoch = 1717200000.0;  // 2024-06-01T00:00:00Z

using test::EquirectangularMapping;

/// Planning +x points south and +y east, so geographic east lies at +90 degrees from +x.
class SouthEastMapping final : public GeoMapping {
 public:
  SouthEastMapping(double lon0_deg, double lat0_deg) : inner_(lon0_deg, lat0_deg) {}
  void to_geographic(double x, double y, double& lon, double& lat) const override {
    inner_.to_geographic(y, -x, lon, lat);
  }
  void to_planar(double lon, double lat, double& x, double& y) const override {
    double e = 0.0, n = 0.0;
    inner_.to_planar(lon, lat, e, n);
    x = -n;
    y = e;
  }
  double east_to_x_angle_rad(double, double) const override { return 0.5 * kPi; }

 private:
  EquirectangularMapping inner_;
};

using ValueFn = std::function<std::pair<double, double>(double t_s, double z_m, double lat, double lon)>;

std::vector<double> linspace(double a, double b, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1);
  return v;
}

ForecastGrid make_grid(std::vector<double> lon, std::vector<double> lat, std::vector<double> depth,
                       std::vector<double> time, const ValueFn& f) {
  ForecastGrid g;
  g.lon_deg = std::move(lon);
  g.lat_deg = std::move(lat);
  g.depth_m = std::move(depth);
  g.time_s = std::move(time);
  const std::size_t n = g.nt() * g.nz() * g.ny() * g.nx();
  g.u_mps.resize(n);
  g.v_mps.resize(n);
  for (std::size_t t = 0; t < g.nt(); ++t)
    for (std::size_t z = 0; z < g.nz(); ++z)
      for (std::size_t j = 0; j < g.ny(); ++j)
        for (std::size_t i = 0; i < g.nx(); ++i) {
          const auto uv = f(g.time_s[t], g.depth_m[z], g.lat_deg[j], g.lon_deg[i]);
          g.u_mps[g.index(t, z, j, i)] = static_cast<float>(uv.first);
          g.v_mps[g.index(t, z, j, i)] = static_cast<float>(uv.second);
        }
  return g;
}

std::vector<double> hours(std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = kEpoch + kHour * static_cast<double>(k);
  return t;
}

/// Independent reference: linear scans for the cells, textbook bilinear/linear formulas, on a
/// single-depth grid. Returns false outside the grid.
bool reference_velocity(const ForecastGrid& g, double lon, double lat, double unix_s, double& u,
                        double& v) {
  auto cell = [](const std::vector<double>& a, double q, std::size_t& k, double& w) {
    if (q < a.front() || q > a.back()) return false;
    k = 0;
    while (k + 2 < a.size() && q > a[k + 1]) ++k;
    w = (q - a[k]) / (a[k + 1] - a[k]);
    return true;
  };
  std::size_t i = 0, j = 0, t = 0;
  double wi = 0, wj = 0, wt = 0;
  if (!cell(g.lon_deg, lon, i, wi) || !cell(g.lat_deg, lat, j, wj) || !cell(g.time_s, unix_s, t, wt))
    return false;
  auto bilinear = [&](const std::vector<float>& f, std::size_t tt) {
    const double f00 = f[g.index(tt, 0, j, i)], f10 = f[g.index(tt, 0, j, i + 1)];
    const double f01 = f[g.index(tt, 0, j + 1, i)], f11 = f[g.index(tt, 0, j + 1, i + 1)];
    return f00 * (1 - wi) * (1 - wj) + f10 * wi * (1 - wj) + f01 * (1 - wi) * wj + f11 * wi * wj;
  };
  u = (1 - wt) * bilinear(g.u_mps, t) + wt * bilinear(g.u_mps, t + 1);
  v = (1 - wt) * bilinear(g.v_mps, t) + wt * bilinear(g.v_mps, t + 1);
  return true;
}

GriddedFieldOptions options(double epoch = kEpoch, bool hold = false) {
  GriddedFieldOptions o;
  o.epoch_unix_s = epoch;
  o.hold_last_slice = hold;
  return o;
}

Rect square(double half_m) { return Rect{-half_m, half_m, -half_m, half_m}; }

/// Random single-depth grid over lon [10, 12], lat [40, 41.5], 5 hourly times.
ForecastGrid random_grid(std::vector<double> lon, std::vector<double> lat, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  return make_grid(std::move(lon), std::move(lat), {0.0}, hours(5),
                   [&](double, double, double, double) { return std::make_pair(val(rng), val(rng)); });
}

void check_against_reference(const ForecastGrid& g) {
  const EquirectangularMapping map(11.0, 40.75);
  const Rect bounds = square(60000.0);
  const GriddedField field(g, {0.0, 0.0}, map, bounds, options());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-60000.0, 60000.0), time(0.0, 4 * kHour);
  for (int n = 0; n < 2000; ++n) {
    const double x = pos(rng), y = pos(rng), t = time(rng);
    double lon = 0, lat = 0, u = 0, v = 0;
    map.to_geographic(x, y, lon, lat);
    REQUIRE(reference_velocity(g, lon, lat, kEpoch + t, u, v));
    Vec2 c;
    REQUIRE(field.velocity(x, y, t, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(u).margin(1e-9));
    CHECK(c.y() == Approx(v).margin(1e-9));
  }
}

/// Tangent-plane distance and geodesic distance between two geographic points.
double planar_distance_m(const LocalCartesianMapping& m, double lon1, double lat1, double lon2, double lat2) {
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
  m.to_planar(lon1, lat1, x1, y1);
  m.to_planar(lon2, lat2, x2, y2);
  return std::hypot(x2 - x1, y2 - y1);
}

/// Largest relative difference |planar - geodesic| / geodesic over random pairs of points
/// within radius_m of the origin (planning-frame positions, uniformly in the disc).
double worst_distance_error(const LocalCartesianMapping& m, double radius_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-radius_m, radius_m);
  double worst = 0.0;
  int pairs = 0;
  while (pairs < 4000) {
    const double x1 = u(rng), y1 = u(rng), x2 = u(rng), y2 = u(rng);
    if (std::hypot(x1, y1) > radius_m || std::hypot(x2, y2) > radius_m) continue;
    if (std::hypot(x2 - x1, y2 - y1) < 1000.0) continue;
    double lon1 = 0, lat1 = 0, lon2 = 0, lat2 = 0;
    m.to_geographic(x1, y1, lon1, lat1);
    m.to_geographic(x2, y2, lon2, lat2);
    const double s = geodesic_distance_m(lon1, lat1, lon2, lat2);
    worst = std::max(worst, std::abs(std::hypot(x2 - x1, y2 - y1) - s) / s);
    ++pairs;
  }
  return worst;
}

/// Largest distance (m) between the lookup table's position and the mapping's, over random
/// points of the bounds.
double worst_table_error_m(const GriddedField& f, const GeoMapping& m, Rect b, unsigned seed,
                           double* worst_angle_rad = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(b.x_min, b.x_max), uy(b.y_min, b.y_max);
  double worst = 0.0;
  double worst_angle = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double x = ux(rng), y = uy(rng);
    double lon = 0, lat = 0, a = 0, lon_t = 0, lat_t = 0, a_t = 0;
    m.to_geographic(x, y, lon, lat);
    a = m.east_to_x_angle_rad(x, y);
    REQUIRE(f.table_position(x, y, lon_t, lat_t, a_t));
    const double de = std::remainder(lon_t - lon, 360.0) * kDeg * kR * std::cos(lat * kDeg);
    const double dn = (lat_t - lat) * kDeg * kR;
    worst = std::max(worst, std::hypot(de, dn));
    worst_angle = std::max(worst_angle, std::abs(a_t - a));
  }
  if (worst_angle_rad != nullptr) *worst_angle_rad = worst_angle;
  return worst;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Interpolation

TEST_CASE("the gridded velocity equals an independent bilinear-linear interpolation at random points",
          "[gridded]") {
  SECTION("on uniform axes") {
    check_against_reference(random_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 31), 1));
  }
  SECTION("on non-uniform axes") {
    std::vector<double> lon = linspace(10.0, 12.0, 41), lat = linspace(40.0, 41.5, 31);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-0.015, 0.015);
    for (std::size_t k = 1; k + 1 < lon.size(); ++k) lon[k] += jitter(rng);
    for (std::size_t k = 1; k + 1 < lat.size(); ++k) lat[k] += jitter(rng);
    check_against_reference(random_grid(lon, lat, 2));
  }
  SECTION("on axes uniform only to float rounding, as read from files") {
    std::vector<double> lon = linspace(10.0, 12.0, 41), lat = linspace(40.0, 41.5, 31);
    for (double& v : lon) v = static_cast<double>(static_cast<float>(v));
    for (double& v : lat) v = static_cast<double>(static_cast<float>(v));
    check_against_reference(random_grid(lon, lat, 3));
  }
}

TEST_CASE("a field bilinear in space and linear in time is reproduced exactly", "[gridded]") {
  // Dyadic coefficients on a quarter-degree grid: every node value is exact in float.
  auto f = [](double t_s, double lon, double lat) {
    const double a = lon - 10.0, b = lat - 40.0, h = (t_s - kEpoch) / kHour;
    return std::make_pair(0.5 + 0.25 * a - 0.125 * b + 0.0625 * a * b + 0.03125 * h,
                          -0.25 + 0.125 * a + 0.5 * b - 0.0625 * h * 2.0);
  };
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(4),
                                   [&](double t, double, double lat, double lon) { return f(t, lon, lat); });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-60000.0, 60000.0), time(0.0, 3 * kHour);
  for (int n = 0; n < 1000; ++n) {
    const double x = pos(rng), y = pos(rng), t = time(rng);
    double lon = 0, lat = 0;
    map.to_geographic(x, y, lon, lat);
    const auto expected = f(kEpoch + t, lon, lat);
    Vec2 c;
    REQUIRE(field.velocity(x, y, t, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(expected.first).margin(1e-12));
    CHECK(c.y() == Approx(expected.second).margin(1e-12));
  }
}

TEST_CASE("the default finite-difference gradient of a gridded shear is its slope in metres",
          "[gridded]") {
  // u = 0.5 (lon - 10) m/s per degree; du/dx = 0.5 / (metres per degree of longitude).
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(2),
                                   [](double, double, double, double lon) {
                                     return std::make_pair(0.5 * (lon - 10.0), 0.0);
                                   });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  Vec2 c;
  FlowGradient grad;
  unsigned long long evals = 0;
  REQUIRE(field.velocity_gradient(1234.0, -5678.0, 1800.0, c, grad, evals) == FieldStatus::ok);
  CHECK(grad.u_x == Approx(0.5 / map.kx()).epsilon(1e-6));
  CHECK(grad.u_y == Approx(0.0).margin(1e-12));
  CHECK(grad.v_x == Approx(0.0).margin(1e-12));
  // 1/20 of the quarter-degree longitude spacing at 40.75 N.
  CHECK(field.gradient_step() == Approx(0.25 * kDeg * 6371008.8 * std::cos(40.75 * kDeg) / 20.0));
}

// ---------------------------------------------------------------------------------------------
// Statuses

TEST_CASE("a cell with a NaN corner is land and cells away from it are not", "[gridded]") {
  // Node (lon 11.0, lat 40.75) is land at every time.
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(3),
                                   [](double, double, double lat, double lon) {
                                     if (lon == 11.0 && lat == 40.75) return std::make_pair(kNaN, kNaN);
                                     return std::make_pair(0.3, 0.1);
                                   });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  Vec2 c;
  // The four cells around the NaN node (the node is the planning origin).
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) CHECK(field.velocity(sx * 1000.0, sy * 1000.0, 0.0, c) == FieldStatus::land);
  // Two cells away: fine.
  const double far_x = 0.4 * map.kx(), far_y = 0.4 * map.ky();
  REQUIRE(field.velocity(far_x, far_y, 0.0, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(0.3).margin(1e-7));
  CHECK(c.y() == Approx(0.1).margin(1e-7));
  // is_land wants all four corners NaN: never true for a single NaN node.
  CHECK_FALSE(field.is_land(1000.0, 1000.0));
  CHECK_FALSE(field.is_land(far_x, far_y));
}

TEST_CASE("missing data at the later bracketing time makes the sample land", "[gridded]") {
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(3),
                                   [](double t, double, double, double) {
                                     if (t == kEpoch + 2 * kHour) return std::make_pair(kNaN, kNaN);
                                     return std::make_pair(0.3, 0.1);
                                   });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  Vec2 c;
  CHECK(field.velocity(0.0, 0.0, 0.5 * kHour, c) == FieldStatus::ok);
  CHECK(field.velocity(0.0, 0.0, 1.5 * kHour, c) == FieldStatus::land);
}

TEST_CASE("a region whose corners are all NaN is land for is_land and velocity", "[gridded]") {
  // Everything west of lon 10.75 is land.
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(2),
                                   [](double, double, double, double lon) {
                                     if (lon <= 10.5) return std::make_pair(kNaN, kNaN);
                                     return std::make_pair(0.2, 0.0);
                                   });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(80000.0), options());
  Vec2 c;
  const double x_land = (10.2 - 11.0) * map.kx();   // cell 10.0-10.25
  const double x_coast = (10.6 - 11.0) * map.kx();  // cell 10.5-10.75: one side NaN
  const double x_sea = (11.1 - 11.0) * map.kx();
  CHECK(field.is_land(x_land, 0.0));
  CHECK(field.velocity(x_land, 0.0, 0.0, c) == FieldStatus::land);
  CHECK_FALSE(field.is_land(x_coast, 0.0));
  CHECK(field.velocity(x_coast, 0.0, 0.0, c) == FieldStatus::land);
  CHECK_FALSE(field.is_land(x_sea, 0.0));
  CHECK(field.velocity(x_sea, 0.0, 0.0, c) == FieldStatus::ok);
}

TEST_CASE("points outside the planning bounds or the grid are outside_space", "[gridded]") {
  const ForecastGrid g = random_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 31), 5);
  const EquirectangularMapping map(11.0, 40.75);
  // Bounds reach past the grid's north edge (41.5 N is 83.4 km north of the origin).
  const GriddedField field(g, {0.0, 0.0}, map, Rect{-50000.0, 50000.0, -50000.0, 100000.0}, options());
  Vec2 c;
  CHECK(field.velocity(0.0, 0.0, 0.0, c) == FieldStatus::ok);
  CHECK(field.velocity(50001.0, 0.0, 0.0, c) == FieldStatus::outside_space);
  CHECK(field.velocity(0.0, -50001.0, 0.0, c) == FieldStatus::outside_space);
  CHECK(field.velocity(0.0, 90000.0, 0.0, c) == FieldStatus::outside_space);  // in bounds, north of the grid
  CHECK(field.velocity(kNaN, 0.0, 0.0, c) == FieldStatus::outside_space);
  CHECK_FALSE(field.is_land(0.0, 90000.0));
  const Rect b = field.planning_bounds();
  CHECK(b.x_min == -50000.0);
  CHECK(b.y_max == 100000.0);
}

TEST_CASE("times outside the forecast are outside_time unless the slices are held", "[gridded]") {
  // u = hour index, so the held value tells which slice is used.
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(5),
                                   [](double t, double, double, double) {
                                     return std::make_pair((t - kEpoch) / kHour, 0.0);
                                   });
  const EquirectangularMapping map(11.0, 40.75);
  // Planning time 0 is one hour into the forecast.
  const GriddedField strict(g, {0.0, 0.0}, map, square(50000.0), options(kEpoch + kHour, false));
  const GriddedField held(g, {0.0, 0.0}, map, square(50000.0), options(kEpoch + kHour, true));
  Vec2 c;
  REQUIRE(strict.velocity(0.0, 0.0, 0.5 * kHour, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(1.5));
  CHECK(strict.velocity(0.0, 0.0, -1.01 * kHour, c) == FieldStatus::outside_time);
  CHECK(strict.velocity(0.0, 0.0, 3.01 * kHour, c) == FieldStatus::outside_time);
  CHECK(strict.velocity(0.0, 0.0, kNaN, c) == FieldStatus::outside_time);
  REQUIRE(strict.velocity(0.0, 0.0, 3.0 * kHour, c) == FieldStatus::ok);  // the last time itself
  CHECK(c.x() == Approx(4.0));
  REQUIRE(held.velocity(0.0, 0.0, -5.0 * kHour, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(0.0).margin(1e-12));
  REQUIRE(held.velocity(0.0, 0.0, 50.0 * kHour, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(4.0));
  CHECK(held.velocity(0.0, 0.0, kNaN, c) == FieldStatus::outside_time);
  CHECK(held.first_time_unix_s() == kEpoch);
  CHECK(held.last_time_unix_s() == kEpoch + 4 * kHour);
}

// ---------------------------------------------------------------------------------------------
// Depth band

namespace {

/// Every column has the same profile: depths 0, 10, 30, 60, 100 m, u = 1, 2, 4, 1, 0, v = -2 u.
ForecastGrid profile_grid(bool nan_at_100m = false) {
  const std::vector<double> depth = {0.0, 10.0, 30.0, 60.0, 100.0};
  const double u[] = {1.0, 2.0, 4.0, 1.0, 0.0};
  return make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), depth, hours(2),
                   [&](double, double z, double, double) {
                     const std::size_t k = static_cast<std::size_t>(
                         std::find(depth.begin(), depth.end(), z) - depth.begin());
                     if (nan_at_100m && k == 4) return std::make_pair(kNaN, kNaN);
                     return std::make_pair(u[k], -2.0 * u[k]);
                   });
}

Vec2 band_velocity(const ForecastGrid& g, DepthBand band) {
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, band, map, square(40000.0), options());
  Vec2 c(kNaN, kNaN);
  const FieldStatus s = field.velocity(1000.0, 2000.0, 600.0, c);
  if (s != FieldStatus::ok) return Vec2(kNaN, kNaN);
  return c;
}

}  // namespace

TEST_CASE("the depth-band average is the trapezoid integral of the profile over the band",
          "[gridded][depth]") {
  const ForecastGrid g = profile_grid();
  // 0-30: (1+2)/2*10 + (2+4)/2*20 = 75, / 30.
  Vec2 c = band_velocity(g, {0.0, 30.0});
  CHECK(c.x() == Approx(2.5));
  CHECK(c.y() == Approx(-5.0));
  // 5-45: f(5) = 1.5, f(45) = 2.5: (1.5+2)/2*5 + 60 + (4+2.5)/2*15 = 117.5, / 40.
  CHECK(band_velocity(g, {5.0, 45.0}).x() == Approx(2.9375));
  // Inside one interval, 12-20: mean of f(12) = 2.2 and f(20) = 3.
  CHECK(band_velocity(g, {12.0, 20.0}).x() == Approx(2.6));
  // A single depth interpolates; a level itself is the level.
  CHECK(band_velocity(g, {20.0, 20.0}).x() == Approx(3.0));
  CHECK(band_velocity(g, {30.0, 30.0}).x() == Approx(4.0));
  // The whole column: 15 + 60 + 75 + 20 = 170, / 100.
  CHECK(band_velocity(g, {0.0, 100.0}).x() == Approx(1.7));
}

TEST_CASE("a band below the seafloor is flown to the floor less the margin", "[gridded][depth][floor]") {
  const ForecastGrid g = profile_grid(true);  // the 100 m level is NaN: the floor is taken at 60 m
  const EquirectangularMapping map(11.0, 40.75);
  auto at = [&](DepthBand band, GriddedFieldOptions o) {
    const GriddedField f(g, band, map, square(40000.0), o);
    Vec2 c(kNaN, kNaN);
    return std::make_pair(f.velocity(1000.0, 2000.0, 0.0, c), c);
  };
  // Default margin 10 m: 0-80 and 0-60 are both flown 0-50. f(50) = 2:
  // 15 + 60 + (4 + 2) / 2 * 20 = 135, / 50.
  for (const DepthBand b : {DepthBand{0.0, 80.0}, DepthBand{0.0, 60.0}, DepthBand{0.0, 1000.0}}) {
    const auto [status, c] = at(b, options());
    REQUIRE(status == FieldStatus::ok);
    CHECK(c.x() == Approx(2.7));
    CHECK(c.y() == Approx(-5.4));
  }
  // Without a margin the band reaches the floor: 0-60 is inside the water column, 0-80 is cut
  // there. 15 + 60 + 75 = 150, / 60.
  GriddedFieldOptions no_margin = options();
  no_margin.altimeter_margin_m = 0.0;
  CHECK(at({0.0, 60.0}, no_margin).second.x() == Approx(2.5));
  CHECK(at({0.0, 80.0}, no_margin).second.x() == Approx(2.5));
  // 50-80 leaves no water between its top and floor - margin: land.
  const GriddedField deep(g, {50.0, 80.0}, map, square(40000.0), options());
  Vec2 c;
  CHECK(deep.velocity(1000.0, 2000.0, 0.0, c) == FieldStatus::land);
  CHECK(deep.is_land(1000.0, 2000.0));
}

TEST_CASE("a band outside the grid's depth range or malformed is rejected", "[gridded][depth]") {
  const ForecastGrid g = profile_grid();
  const EquirectangularMapping map(11.0, 40.75);
  auto build = [&](DepthBand b) { return GriddedField(g, b, map, square(40000.0), options()); };
  // A bottom below the deepest level is flown to the deepest level with data (the whole column:
  // 1.7); a top below it is outside the grid.
  CHECK(band_velocity(g, {0.0, 150.0}).x() == Approx(1.7));
  REQUIRE_THROWS_WITH(build({120.0, 130.0}),
                      Catch::Contains("depth band 120-130 m") && Catch::Contains("depth range 0-100 m") &&
                          Catch::Contains("its top lies below the deepest level"));
  REQUIRE_NOTHROW(build({100.0, 130.0}));
  REQUIRE_THROWS_AS(build({50.0, 40.0}), std::invalid_argument);
  REQUIRE_THROWS_AS(build({-5.0, 40.0}), std::invalid_argument);
  REQUIRE_THROWS_AS(build({kNaN, 40.0}), std::invalid_argument);
}

TEST_CASE("a shallowest level near the surface stands for the water above it", "[gridded][depth]") {
  // Copernicus-like first level at 0.5 m: band 0-10 = 2 * 0.5 + (2+4)/2 * 9.5 = 29.5, / 10.
  auto grid = [](double first_m) {
    return make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {first_m, 10.0}, hours(2),
                     [=](double, double z, double, double) {
                       return std::make_pair(z == first_m ? 2.0 : 4.0, 0.0);
                     });
  };
  CHECK(band_velocity(grid(0.5), {0.0, 10.0}).x() == Approx(2.95));
  CHECK(band_velocity(grid(0.5), {0.0, 0.0}).x() == Approx(2.0));
  // A first level 5 m down is not a surface layer: the band starts outside the data.
  const EquirectangularMapping map(11.0, 40.75);
  REQUIRE_THROWS_WITH(GriddedField(grid(5.0), {0.0, 10.0}, map, square(40000.0), options()),
                      Catch::Contains("surface_layer_m"));
}

TEST_CASE("a single-level grid is a surface current for any band", "[gridded][depth]") {
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                                   [](double, double, double, double) { return std::make_pair(0.7, -0.2); });
  const Vec2 c = band_velocity(g, {0.0, 1000.0});
  CHECK(c.x() == Approx(0.7));
  CHECK(c.y() == Approx(-0.2));
}

// ---------------------------------------------------------------------------------------------
// Longitude conventions and rotation

TEST_CASE("longitudes are wrapped into the grid's own convention", "[gridded][lon]") {
  // u = lon in the grid's own numbers, so the result tells which node values were used.
  auto grid = [](double lon_a, double lon_b) {
    return make_grid(linspace(lon_a, lon_b, 21), linspace(40.0, 42.0, 9), {0.0}, hours(2),
                     [](double, double, double, double lon) { return std::make_pair(lon, 0.0); });
  };
  Vec2 c;
  SECTION("a 0..360 grid queried with negative longitudes") {
    const GriddedField f(grid(345.0, 355.0), {0.0, 0.0}, EquirectangularMapping(-10.0, 41.0),
                         square(50000.0), options());
    REQUIRE(f.velocity(0.0, 0.0, 0.0, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(350.0));
  }
  SECTION("a -180..180 grid queried with longitudes past 180") {
    const GriddedField f(grid(-15.0, -5.0), {0.0, 0.0}, EquirectangularMapping(350.0, 41.0),
                         square(50000.0), options());
    REQUIRE(f.velocity(0.0, 0.0, 0.0, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(-10.0));
  }
  SECTION("a 0..360 grid across the antimeridian queried from both sides") {
    const EquirectangularMapping map(-179.9, 41.0);
    const GriddedField f(grid(175.0, 185.0), {0.0, 0.0}, map, square(100000.0), options());
    // 0.5 degrees west of the origin is lon -180.4 (= 179.6), 0.5 east is -179.4 (= 180.6).
    REQUIRE(f.velocity(-0.5 * map.kx(), 0.0, 0.0, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(179.6));
    REQUIRE(f.velocity(0.5 * map.kx(), 0.0, 0.0, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(180.6));
  }
  SECTION("a global grid interpolates across its seam") {
    const ForecastGrid g = make_grid(linspace(0.0, 359.0, 360), linspace(40.0, 42.0, 9), {0.0}, hours(2),
                                     [](double, double, double, double lon) {
                                       return std::make_pair(lon == 0.0 ? 1.0 : 0.0, 0.0);
                                     });
    const GriddedField f(g, {0.0, 0.0}, EquirectangularMapping(-0.5, 41.0), square(50000.0), options());
    REQUIRE(f.velocity(0.0, 0.0, 0.0, c) == FieldStatus::ok);  // lon 359.5: between 359 and 0
    CHECK(c.x() == Approx(0.5));
  }
  SECTION("a regional grid does not wrap") {
    const GriddedField f(grid(0.0, 10.0), {0.0, 0.0}, EquirectangularMapping(0.0, 41.0),
                         square(50000.0), options());
    CHECK(f.velocity(-1000.0, 0.0, 0.0, c) == FieldStatus::outside_space);
    CHECK(f.velocity(1000.0, 0.0, 0.0, c) == FieldStatus::ok);
  }
}

TEST_CASE("velocities are rotated from east/north into the planning frame", "[gridded]") {
  const ForecastGrid east = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                                      [](double, double, double, double) { return std::make_pair(0.4, 0.0); });
  const ForecastGrid north = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                                       [](double, double, double, double) { return std::make_pair(0.0, 0.3); });
  const SouthEastMapping map(11.0, 40.75);  // east lies at +90 degrees from +x
  Vec2 c;
  REQUIRE(GriddedField(east, {0.0, 0.0}, map, square(40000.0), options()).velocity(100.0, 200.0, 0.0, c) ==
          FieldStatus::ok);
  CHECK(c.x() == Approx(0.0).margin(1e-12));
  CHECK(c.y() == Approx(0.4));
  REQUIRE(GriddedField(north, {0.0, 0.0}, map, square(40000.0), options()).velocity(100.0, 200.0, 0.0, c) ==
          FieldStatus::ok);
  CHECK(c.x() == Approx(-0.3));
  CHECK(c.y() == Approx(0.0).margin(1e-12));
}

// ---------------------------------------------------------------------------------------------
// Bounds, description, storage, invariants

TEST_CASE("max_speed bounds every sampled speed and is attained at a node", "[gridded]") {
  const ForecastGrid g = random_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 31), 9);
  const LocalCartesianMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  double node_max = 0.0;
  for (std::size_t k = 0; k < g.u_mps.size(); ++k)
    node_max = std::max(node_max, std::hypot(static_cast<double>(g.u_mps[k]), static_cast<double>(g.v_mps[k])));
  CHECK(field.max_speed() == Approx(node_max).epsilon(1e-12));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-60000.0, 60000.0), time(0.0, 4 * kHour);
  for (int n = 0; n < 20000; ++n) {
    Vec2 c;
    REQUIRE(field.velocity(pos(rng), pos(rng), time(rng), c) == FieldStatus::ok);
    REQUIRE(c.norm() <= field.max_speed() * (1.0 + 1e-12));
  }
}

TEST_CASE("the time scale is the smallest forecast interval", "[gridded]") {
  std::vector<double> t = {kEpoch, kEpoch + 3 * kHour, kEpoch + 4 * kHour, kEpoch + 10 * kHour};
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, t,
                                   [](double, double, double, double) { return std::make_pair(0.1, 0.1); });
  const EquirectangularMapping map(11.0, 40.75);
  CHECK(GriddedField(g, {0.0, 0.0}, map, square(40000.0), options()).time_scale() == kHour);
  const ForecastGrid one = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, {kEpoch},
                                     [](double, double, double, double) { return std::make_pair(0.1, 0.1); });
  const GriddedField steady(one, {0.0, 0.0}, map, square(40000.0), options(kEpoch, true));
  CHECK(std::isinf(steady.time_scale()));
  Vec2 c;
  CHECK(steady.velocity(0.0, 0.0, 1e6, c) == FieldStatus::ok);
  const GriddedField instant(one, {0.0, 0.0}, map, square(40000.0), options(kEpoch, false));
  CHECK(instant.velocity(0.0, 0.0, 0.0, c) == FieldStatus::ok);
  CHECK(instant.velocity(0.0, 0.0, 1.0, c) == FieldStatus::outside_time);
}

TEST_CASE("describe names the grid size, time span and band", "[gridded]") {
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 31), {0.0, 100.0}, hours(49),
                                   [](double, double, double, double) { return std::make_pair(0.1, 0.1); });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField f(g, {0.0, 100.0}, map, square(40000.0), options());
  CHECK(f.describe() == "gridded forecast 41x31 points, 49 times 2024-06-01T00:00Z..2024-06-03T00:00Z, band 0-100 m");
}

TEST_CASE("the field keeps only band averages, not the 3-D forecast", "[gridded][memory]") {
  // 100 x 100 points, 12 times: 40 levels of 3-D data are 38.4 MB; the field keeps 12*100*100
  // (u, v) floats (0.96 MB) plus the lookup table (1.3 MB for 100 km x 100 km at 500 m),
  // whatever the number of levels. For 400 x 400 points, 40 levels, 48 times the grid holds
  // 2.46 GB and the field 61 MB + table.
  auto grid = [](std::size_t nz) {
    const std::vector<double> depth = nz == 1 ? std::vector<double>{0.0} : linspace(0.0, 1000.0, nz);
    return make_grid(linspace(10.0, 12.0, 100), linspace(40.0, 41.5, 100), depth, hours(12),
                     [](double, double z, double, double) { return std::make_pair(0.1 + 1e-4 * z, 0.0); });
  };
  const EquirectangularMapping map(11.0, 40.75);
  GriddedField* kept = nullptr;
  std::size_t bytes_40 = 0;
  {
    const ForecastGrid g40 = grid(40);
    const std::size_t bytes_3d = (g40.u_mps.size() + g40.v_mps.size()) * sizeof(float);
    kept = new GriddedField(g40, {0.0, 200.0}, map, square(50000.0), options());
    bytes_40 = kept->stored_bytes();
    CHECK(bytes_40 < bytes_3d / 10);
  }  // the grid is gone; the field still answers
  const ForecastGrid g1 = grid(1);
  const GriddedField f1(g1, {0.0, 200.0}, map, square(50000.0), options());
  CHECK(bytes_40 == f1.stored_bytes());
  const std::size_t samples = 12u * 100u * 100u * 2u * sizeof(float);
  const std::size_t table = 203u * 203u * 4u * sizeof(double);  // 100 km / 500 m + 3 nodes a side
  CHECK(bytes_40 >= samples + table);
  CHECK(bytes_40 < samples + table + 16384);
  Vec2 c;
  REQUIRE(kept->velocity(0.0, 0.0, 0.0, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(0.1 + 1e-4 * 100.0).epsilon(1e-6));  // band mean of a linear profile
  delete kept;
}

TEST_CASE("malformed grids, bounds and options are rejected with a reason", "[gridded]") {
  const EquirectangularMapping map(11.0, 40.75);
  auto good = [] {
    return make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                     [](double, double, double, double) { return std::make_pair(0.1, 0.1); });
  };
  ForecastGrid g = good();
  g.lat_deg[2] = g.lat_deg[1];
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), options()), Catch::Contains("lat_deg"));
  g = good();
  g.u_mps.pop_back();
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), options()), Catch::Contains("u_mps"));
  g = good();
  g.time_s.clear();
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), options()), Catch::Contains("time_s"));
  g = good();
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, Rect{0, 0, 0, 1}, options()), Catch::Contains("bounds"));
  GriddedFieldOptions o = options();
  o.table_spacing_m = 0.0;
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), o), Catch::Contains("table_spacing_m"));
  o.table_spacing_m = 1.0;
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e5), o), Catch::Contains("lookup-table nodes"));
  // A mapping with no image of the bounds (beyond the limb of the tangent plane).
  o.table_spacing_m = 1e5;
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, LocalCartesianMapping(11.0, 40.75), square(7e6), o),
                      Catch::Contains("no finite image"));
}

// ---------------------------------------------------------------------------------------------
// Forecast error

namespace {

/// Planning +x lies at angle_rad clockwise of east, i.e. geographic east lies at +angle_rad from
/// +x (SouthEastMapping is angle 90 degrees): a constant rotation, linear in x, y.
class RotatedMapping final : public GeoMapping {
 public:
  RotatedMapping(double lon0_deg, double lat0_deg, double angle_rad)
      : inner_(lon0_deg, lat0_deg), c_(std::cos(angle_rad)), s_(std::sin(angle_rad)), a_(angle_rad) {}
  void to_geographic(double x, double y, double& lon, double& lat) const override {
    inner_.to_geographic(c_ * x + s_ * y, -s_ * x + c_ * y, lon, lat);
  }
  void to_planar(double lon, double lat, double& x, double& y) const override {
    double e = 0.0, n = 0.0;
    inner_.to_planar(lon, lat, e, n);
    x = c_ * e - s_ * n;
    y = s_ * e + c_ * n;
  }
  double east_to_x_angle_rad(double, double) const override { return a_; }

 private:
  EquirectangularMapping inner_;
  double c_, s_, a_;
};

/// Fills u_err_mps/v_err_mps from f, like make_grid fills the velocities.
void add_errors(ForecastGrid& g, const ValueFn& f) {
  g.u_err_mps.resize(g.u_mps.size());
  g.v_err_mps.resize(g.v_mps.size());
  for (std::size_t t = 0; t < g.nt(); ++t)
    for (std::size_t z = 0; z < g.nz(); ++z)
      for (std::size_t j = 0; j < g.ny(); ++j)
        for (std::size_t i = 0; i < g.nx(); ++i) {
          const auto e = f(g.time_s[t], g.depth_m[z], g.lat_deg[j], g.lon_deg[i]);
          g.u_err_mps[g.index(t, z, j, i)] = static_cast<float>(e.first);
          g.v_err_mps[g.index(t, z, j, i)] = static_cast<float>(e.second);
        }
}

ValueFn constant(double a, double b) {
  return [=](double, double, double, double) { return std::make_pair(a, b); };
}

/// A random single-depth grid (random_grid) with random errors in [0, 0.5) m/s.
ForecastGrid random_grid_with_errors(unsigned seed) {
  ForecastGrid g = random_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 31), seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> err(0.0, 0.5);
  add_errors(g, [&](double, double, double, double) { return std::make_pair(err(rng), err(rng)); });
  return g;
}

/// Largest hypot(err_e, err_n) over a single-depth grid's error nodes.
double node_error_max(const ForecastGrid& g) {
  double m = 0.0;
  for (std::size_t k = 0; k < g.u_err_mps.size(); ++k)
    m = std::max(m, std::hypot(static_cast<double>(g.u_err_mps[k]), static_cast<double>(g.v_err_mps[k])));
  return m;
}

}  // namespace

TEST_CASE("the band-averaged forecast error is the trapezoid integral of the error profile",
          "[gridded][error][depth]") {
  // Error profile at depths 0, 10, 30, 60, 100 m: east 0.1, 0.2, 0.4, 0.1, 0.0; north 3 x east.
  ForecastGrid g = profile_grid();
  const std::vector<double> depth = g.depth_m;
  add_errors(g, [&](double, double z, double, double) {
    const double e[] = {0.1, 0.2, 0.4, 0.1, 0.0};
    const auto k = static_cast<std::size_t>(std::find(depth.begin(), depth.end(), z) - depth.begin());
    return std::make_pair(e[k], 3.0 * e[k]);
  });
  const EquirectangularMapping map(11.0, 40.75);
  auto band_error = [&](DepthBand band) {
    const GriddedField field(g, band, map, square(40000.0), options());
    REQUIRE(field.has_error());
    Vec2 c, err;
    REQUIRE(field.velocity_and_error(1000.0, 2000.0, 600.0, c, err) == FieldStatus::ok);
    return err;
  };
  // 0-30: (0.1+0.2)/2*10 + (0.2+0.4)/2*20 = 7.5, / 30.
  Vec2 err = band_error({0.0, 30.0});
  CHECK(err.x() == Approx(0.25).epsilon(1e-6));
  CHECK(err.y() == Approx(0.75).epsilon(1e-6));
  // 5-45: f(5) = 0.15, f(45) = 0.25: (0.15+0.2)/2*5 + 6 + (0.4+0.25)/2*15 = 11.75, / 40.
  CHECK(band_error({5.0, 45.0}).x() == Approx(0.29375).epsilon(1e-6));
  // Inside one interval, 12-20: mean of f(12) = 0.22 and f(20) = 0.3.
  CHECK(band_error({12.0, 20.0}).x() == Approx(0.26).epsilon(1e-6));
  // A single depth interpolates.
  CHECK(band_error({20.0, 20.0}).y() == Approx(0.9).epsilon(1e-6));
  // The whole column: 1.5 + 6 + 7.5 + 2 = 17, / 100.
  CHECK(band_error({0.0, 100.0}).x() == Approx(0.17).epsilon(1e-6));
}

TEST_CASE("the interpolated forecast error equals an independent bilinear-linear interpolation",
          "[gridded][error]") {
  const ForecastGrid g = random_grid_with_errors(21);
  ForecastGrid errors_as_velocity = g;  // the reference interpolates u_mps/v_mps
  errors_as_velocity.u_mps = g.u_err_mps;
  errors_as_velocity.v_mps = g.v_err_mps;
  const EquirectangularMapping map(11.0, 40.75);  // east is +x: the error is not rotated
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> pos(-60000.0, 60000.0), time(0.0, 4 * kHour);
  for (int n = 0; n < 2000; ++n) {
    const double x = pos(rng), y = pos(rng), t = time(rng);
    double lon = 0, lat = 0, e = 0, nn = 0;
    map.to_geographic(x, y, lon, lat);
    REQUIRE(reference_velocity(errors_as_velocity, lon, lat, kEpoch + t, e, nn));
    Vec2 c, c_only, err;
    REQUIRE(field.velocity_and_error(x, y, t, c, err) == FieldStatus::ok);
    CHECK(err.x() == Approx(e).margin(1e-9));
    CHECK(err.y() == Approx(nn).margin(1e-9));
    // The velocity is velocity()'s, to the bit.
    REQUIRE(field.velocity(x, y, t, c_only) == FieldStatus::ok);
    CHECK(c.x() == c_only.x());
    CHECK(c.y() == c_only.y());
  }
}

TEST_CASE("a 90-degree mapping swaps the error components", "[gridded][error]") {
  ForecastGrid g = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                             constant(0.4, 0.0));
  add_errors(g, constant(0.1, 0.3));
  const SouthEastMapping map(11.0, 40.75);  // east lies at +90 degrees from +x
  const GriddedField field(g, {0.0, 0.0}, map, square(40000.0), options());
  Vec2 c, err;
  REQUIRE(field.velocity_and_error(100.0, 200.0, 0.0, c, err) == FieldStatus::ok);
  CHECK(c.x() == Approx(0.0).margin(1e-12));
  CHECK(c.y() == Approx(0.4));
  CHECK(err.x() == Approx(0.3).epsilon(1e-6));  // north error along +x (south)
  CHECK(err.y() == Approx(0.1).epsilon(1e-6));  // east error along +y
  CHECK(field.max_error_speed() == Approx(std::hypot(0.1, 0.3)).epsilon(1e-6));
}

TEST_CASE("the rotated error bounds the rotated components' standard deviations for any correlation",
          "[gridded][error]") {
  ForecastGrid g = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                             constant(0.2, 0.1));
  const double e = 0.1, n = 0.3;
  add_errors(g, constant(e, n));
  const double sd_e = static_cast<double>(static_cast<float>(e));
  const double sd_n = static_cast<double>(static_cast<float>(n));
  for (double deg : {30.0, 45.0, 135.0, -60.0, 200.0}) {
    const double a = deg * kDeg, ca = std::cos(a), sa = std::sin(a);
    const RotatedMapping map(11.0, 40.75, a);
    const GriddedField field(g, {0.0, 0.0}, map, square(40000.0), options());
    Vec2 c, err;
    REQUIRE(field.velocity_and_error(-3000.0, 5000.0, 1800.0, c, err) == FieldStatus::ok);
    CHECK(err.x() == Approx(std::abs(ca) * sd_e + std::abs(sa) * sd_n).epsilon(1e-12));
    CHECK(err.y() == Approx(std::abs(sa) * sd_e + std::abs(ca) * sd_n).epsilon(1e-12));
    // x = c E - s N, y = s E + c N for east/north errors E, N with correlation rho.
    double worst_x = 0.0, worst_y = 0.0;
    for (double rho : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      const double sd_x = std::sqrt(std::max(0.0, ca * ca * sd_e * sd_e + sa * sa * sd_n * sd_n -
                                                      2.0 * ca * sa * rho * sd_e * sd_n));
      const double sd_y = std::sqrt(std::max(0.0, sa * sa * sd_e * sd_e + ca * ca * sd_n * sd_n +
                                                      2.0 * ca * sa * rho * sd_e * sd_n));
      CHECK(sd_x <= err.x() * (1.0 + 1e-12));
      CHECK(sd_y <= err.y() * (1.0 + 1e-12));
      worst_x = std::max(worst_x, sd_x);
      worst_y = std::max(worst_y, sd_y);
    }
    // ... and is attained at full correlation: the bound is tight.
    CHECK(worst_x == Approx(err.x()).epsilon(1e-12));
    CHECK(worst_y == Approx(err.y()).epsilon(1e-12));
    // max_error_speed is |(e, n)| (|cos a| + |sin a|), at most sqrt(2) |(e, n)|.
    CHECK(field.max_error_speed() == Approx(std::hypot(sd_e, sd_n) * (std::abs(ca) + std::abs(sa))).epsilon(1e-12));
    CHECK(err.norm() <= field.max_error_speed() * (1.0 + 1e-12));
    CHECK(field.max_error_speed() <= std::sqrt(2.0) * std::hypot(sd_e, sd_n) * (1.0 + 1e-12));
  }
}

TEST_CASE("max_error_speed bounds every interpolated and rotated error", "[gridded][error]") {
  const ForecastGrid g = random_grid_with_errors(22);
  const double node_max = node_error_max(g);
  SECTION("on the tangent plane, whose east turns slightly across the bounds") {
    const LocalCartesianMapping map(11.0, 40.75);
    const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
    CHECK(field.max_error_speed() >= node_max);
    CHECK(field.max_error_speed() <= node_max * (1.0 + 0.02));  // east within ~0.5 degrees of +x
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> pos(-60000.0, 60000.0), time(0.0, 4 * kHour);
    for (int k = 0; k < 20000; ++k) {
      Vec2 c, err;
      REQUIRE(field.velocity_and_error(pos(rng), pos(rng), time(rng), c, err) == FieldStatus::ok);
      REQUIRE(err.norm() <= field.max_error_speed() * (1.0 + 1e-12));
    }
  }
  SECTION("with east at 45 degrees, the worst case of the conservative rotation") {
    const RotatedMapping map(11.0, 40.75, 45.0 * kDeg);
    const GriddedField field(g, {0.0, 0.0}, map, square(40000.0), options());
    CHECK(field.max_error_speed() == Approx(std::sqrt(2.0) * node_max).epsilon(1e-12));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(-40000.0, 40000.0), time(0.0, 4 * kHour);
    for (int k = 0; k < 20000; ++k) {
      Vec2 c, err;
      REQUIRE(field.velocity_and_error(pos(rng), pos(rng), time(rng), c, err) == FieldStatus::ok);
      REQUIRE(err.norm() <= field.max_error_speed() * (1.0 + 1e-12));
    }
  }
}

TEST_CASE("without error data the error is zero and velocity_and_error is velocity", "[gridded][error]") {
  const ForecastGrid g = random_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 31), 23);
  const LocalCartesianMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  CHECK_FALSE(field.has_error());
  CHECK(field.max_error_speed() == 0.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> pos(-60000.0, 60000.0), time(0.0, 4 * kHour);
  for (int n = 0; n < 1000; ++n) {
    const double x = pos(rng), y = pos(rng), t = time(rng);
    Vec2 c, c_only, err(9.0, 9.0);
    REQUIRE(field.velocity_and_error(x, y, t, c, err) == FieldStatus::ok);
    CHECK(err.x() == 0.0);
    CHECK(err.y() == 0.0);
    REQUIRE(field.velocity(x, y, t, c_only) == FieldStatus::ok);
    CHECK(c.x() == c_only.x());
    CHECK(c.y() == c_only.y());
  }
}

TEST_CASE("velocity_and_error gives velocity's statuses where the error is valid", "[gridded][error]") {
  // Land west of lon 10.5 and missing data at hour 3; bounds reach past the grid's north edge.
  ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(5),
                             [](double t, double, double, double lon) {
                               if (lon <= 10.5 || t == kEpoch + 3 * kHour) return std::make_pair(kNaN, kNaN);
                               return std::make_pair(0.3, -0.1);
                             });
  add_errors(g, constant(0.05, 0.02));
  const EquirectangularMapping map(11.0, 40.75);
  for (bool hold : {false, true}) {
    const GriddedField field(g, {0.0, 0.0}, map, Rect{-90000.0, 90000.0, -50000.0, 100000.0},
                             options(kEpoch + kHour, hold));
    std::mt19937 rng(10);
    std::uniform_real_distribution<double> px(-100000.0, 100000.0), py(-60000.0, 110000.0),
        time(-2.0 * kHour, 5.0 * kHour);
    int counts[4] = {0, 0, 0, 0};
    for (int n = 0; n < 5000; ++n) {
      const double x = px(rng), y = py(rng), t = time(rng);
      Vec2 c, c_only, err;
      const FieldStatus s = field.velocity_and_error(x, y, t, c, err);
      REQUIRE(s == field.velocity(x, y, t, c_only));
      ++counts[static_cast<int>(s)];
    }
    // Every status was exercised (held slices are never outside_time).
    CHECK(counts[static_cast<int>(FieldStatus::ok)] > 0);
    CHECK(counts[static_cast<int>(FieldStatus::outside_space)] > 0);
    CHECK(counts[static_cast<int>(FieldStatus::land)] > 0);
    CHECK((counts[static_cast<int>(FieldStatus::outside_time)] > 0) == !hold);
  }
}

TEST_CASE("a NaN or negative error corner is land for velocity_and_error but not for velocity",
          "[gridded][error]") {
  // Error node (lon 11.0, lat 40.75) is NaN at every time; node (11.5, 40.75) is negative.
  ForecastGrid g = make_grid(linspace(10.0, 12.0, 9), linspace(40.0, 41.5, 7), {0.0}, hours(3),
                             constant(0.3, 0.1));
  add_errors(g, [](double, double, double lat, double lon) {
    if (lon == 11.0 && lat == 40.75) return std::make_pair(0.1, kNaN);
    if (lon == 11.5 && lat == 40.75) return std::make_pair(-0.1, 0.1);
    return std::make_pair(0.1, 0.2);
  });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField field(g, {0.0, 0.0}, map, square(60000.0), options());
  Vec2 c, err;
  const double x_negative = 0.5 * map.kx();
  for (double x0 : {0.0, x_negative})
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) {
        CHECK(field.velocity_and_error(x0 + sx * 1000.0, sy * 1000.0, 0.0, c, err) == FieldStatus::land);
        CHECK(field.velocity(x0 + sx * 1000.0, sy * 1000.0, 0.0, c) == FieldStatus::ok);
        CHECK_FALSE(field.is_land(x0 + sx * 1000.0, sy * 1000.0));
      }
  // Away from both nodes: fine.
  REQUIRE(field.velocity_and_error(-0.4 * map.kx(), 0.4 * map.ky(), 0.0, c, err) == FieldStatus::ok);
  CHECK(err.x() == Approx(0.1).epsilon(1e-6));
  CHECK(err.y() == Approx(0.2).epsilon(1e-6));
  // The invalid samples do not enter the bound.
  CHECK(field.max_error_speed() == Approx(std::hypot(0.1, 0.2)).epsilon(1e-6));
}

TEST_CASE("an error level the band does not need may be missing, one it needs may not",
          "[gridded][error][depth]") {
  ForecastGrid g = profile_grid();  // velocities valid at every level
  add_errors(g, [](double, double z, double, double) {
    return z == 100.0 ? std::make_pair(kNaN, kNaN) : std::make_pair(0.1, 0.1);
  });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField shallow(g, {0.0, 60.0}, map, square(40000.0), options());
  const GriddedField deep(g, {0.0, 80.0}, map, square(40000.0), options());
  Vec2 c, err;
  REQUIRE(shallow.velocity_and_error(1000.0, 2000.0, 0.0, c, err) == FieldStatus::ok);
  CHECK(err.x() == Approx(0.1).epsilon(1e-6));
  CHECK(deep.velocity_and_error(1000.0, 2000.0, 0.0, c, err) == FieldStatus::land);
  CHECK(deep.velocity(1000.0, 2000.0, 0.0, c) == FieldStatus::ok);
  CHECK(deep.max_error_speed() == 0.0);  // no valid error sample at all
}

TEST_CASE("error variables of the wrong size, or only one of them, are rejected", "[gridded][error]") {
  const EquirectangularMapping map(11.0, 40.75);
  auto good = [] {
    ForecastGrid g = make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), {0.0}, hours(2),
                               constant(0.1, 0.1));
    add_errors(g, constant(0.01, 0.02));
    return g;
  };
  ForecastGrid g = good();
  REQUIRE_NOTHROW(GriddedField(g, {0, 0}, map, square(1e4), options()));
  g.u_err_mps.pop_back();
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), options()),
                      Catch::Contains("u_err_mps/v_err_mps have 39/40 values"));
  g = good();
  g.v_err_mps.push_back(0.0f);
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), options()), Catch::Contains("v_err_mps"));
  g = good();
  g.v_err_mps.clear();
  REQUIRE_THROWS_WITH(GriddedField(g, {0, 0}, map, square(1e4), options()),
                      Catch::Contains("u_err_mps") && Catch::Contains("both error variables or neither"));
  g = good();
  g.u_err_mps.clear();
  REQUIRE_THROWS_AS(GriddedField(g, {0, 0}, map, square(1e4), options()), std::invalid_argument);
}

TEST_CASE("error data add one more float pair per band-averaged sample and nothing without them",
          "[gridded][error][memory]") {
  ForecastGrid g = make_grid(linspace(10.0, 12.0, 100), linspace(40.0, 41.5, 100), {0.0, 50.0, 100.0}, hours(12),
                             constant(0.1, 0.0));
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField plain(g, {0.0, 100.0}, map, square(50000.0), options());
  add_errors(g, constant(0.02, 0.01));
  const GriddedField with_error(g, {0.0, 100.0}, map, square(50000.0), options());
  CHECK(with_error.has_error());
  CHECK(with_error.stored_bytes() - plain.stored_bytes() == 12u * 100u * 100u * 2u * sizeof(float));
}

// ---------------------------------------------------------------------------------------------
// Dive profiles to the floor, against an analytic column

namespace {

/// Levels 0, 10, 20, 30, 50, 75, 100 m. u(z) = 0.5 - 0.004 z is linear, so its trapezoid mean
/// over any band is u at the band's middle; v(z) = z^2 / 1e4 is quadratic, so its mean is the
/// trapezoid integral of the interpolated profile, worked by hand below.
const std::vector<double> kFloorLevels = {0.0, 10.0, 20.0, 30.0, 50.0, 75.0, 100.0};
double lin_u(double z) { return 0.5 - 0.004 * z; }
double quad_v(double z) { return z * z / 1e4; }

/// Every column holds the analytic profile down to level first_nan - 1 and NaN from level
/// first_nan down (kFloorLevels.size(): no NaN), at time 0; at time 1 from level first_nan_t1.
ForecastGrid floor_grid(std::size_t first_nan, std::size_t first_nan_t1) {
  return make_grid(linspace(10.0, 12.0, 5), linspace(40.0, 41.5, 4), kFloorLevels, hours(2),
                   [=](double t, double z, double, double) {
                     const std::size_t k = static_cast<std::size_t>(
                         std::find(kFloorLevels.begin(), kFloorLevels.end(), z) - kFloorLevels.begin());
                     if (k >= (t == kEpoch ? first_nan : first_nan_t1)) return std::make_pair(kNaN, kNaN);
                     return std::make_pair(lin_u(z), quad_v(z));
                   });
}
ForecastGrid floor_grid(std::size_t first_nan) { return floor_grid(first_nan, first_nan); }
constexpr std::size_t kNoFloor = 7;

GriddedFieldOptions floor_options(double margin_m = 10.0, double min_water_m = 5.0) {
  GriddedFieldOptions o = options();
  o.altimeter_margin_m = margin_m;
  o.min_water_m = min_water_m;
  return o;
}

/// The field's status and velocity at one interior point and time.
std::pair<FieldStatus, Vec2> floor_sample(const ForecastGrid& g, DepthBand band, GriddedFieldOptions o,
                                          double t = 0.0) {
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField f(g, band, map, square(40000.0), o);
  Vec2 c(kNaN, kNaN);
  const FieldStatus s = f.velocity(1000.0, 2000.0, t, c);
  return {s, c};
}

}  // namespace

TEST_CASE("a column deep enough for the band averages exactly as without a floor",
          "[gridded][depth][floor]") {
  // The 100 m level is NaN: floor 75 m, so any band down to 75 - 10 = 65 m lies in the water.
  const ForecastGrid floored = floor_grid(6);
  const ForecastGrid full = floor_grid(kNoFloor);
  const auto [status, c] = floor_sample(floored, {0.0, 60.0}, floor_options());
  REQUIRE(status == FieldStatus::ok);
  CHECK(c.x() == Approx(lin_u(30.0)));
  // 0-60 of z^2 (1e-4 units) on 0, 10, 20, 30, 50, 75: 500 + 2500 + 6500 + (900 + 2500) / 2 * 20
  // + (2500 + 3750) / 2 * 10 = 74750 (3750 = z^2 interpolated at 60), / 60.
  CHECK(c.y() == Approx(74750.0 / 60.0 / 1e4));
  // Bit-identical to the same band on a column without any NaN, for every band inside 0-65 m.
  for (double top : {0.0, 3.0, 10.0, 22.5, 40.0})
    for (double bottom : {top, top + 0.5, 30.0, 49.0, 50.0, 65.0}) {
      if (bottom < top) continue;
      const auto a = floor_sample(floored, {top, bottom}, floor_options());
      const auto b = floor_sample(full, {top, bottom}, floor_options());
      INFO("band " << top << "-" << bottom);
      REQUIRE(a.first == FieldStatus::ok);
      REQUIRE(b.first == FieldStatus::ok);
      CHECK(a.second.x() == b.second.x());
      CHECK(a.second.y() == b.second.y());
    }
}

TEST_CASE("a band deeper than the water is flown to the floor less the altimeter margin",
          "[gridded][depth][floor]") {
  // The 75 m level is NaN: the true floor lies between 50 and 75 m; it is taken at 50 m.
  const ForecastGrid g = floor_grid(5);
  // 0-60 and 0-1000 are flown 0-40. z^2 over 0-40: 500 + 2500 + 6500 + (900 + 1700) / 2 * 10 =
  // 22500 (1700 = z^2 interpolated at 40 between 30 and 50), / 40.
  for (const DepthBand b : {DepthBand{0.0, 60.0}, DepthBand{0.0, 1000.0}, DepthBand{0.0, 41.0}}) {
    const auto [status, c] = floor_sample(g, b, floor_options());
    INFO("band " << b.top_m << "-" << b.bottom_m);
    REQUIRE(status == FieldStatus::ok);
    CHECK(c.x() == Approx(lin_u(20.0)));
    CHECK(c.y() == Approx(22500.0 / 40.0 / 1e4));
  }
  // 10-60 is flown 10-40: 2500 + 6500 + 13000 = 22000, / 30.
  auto c = floor_sample(g, {10.0, 60.0}, floor_options()).second;
  CHECK(c.x() == Approx(lin_u(25.0)));
  CHECK(c.y() == Approx(22000.0 / 30.0 / 1e4));
  // A 20 m margin flies 0-30: 500 + 2500 + 6500 = 9500, / 30.
  c = floor_sample(g, {0.0, 60.0}, floor_options(20.0)).second;
  CHECK(c.x() == Approx(lin_u(15.0)));
  CHECK(c.y() == Approx(9500.0 / 30.0 / 1e4));
  // No margin: to the floor, 0-50: 9500 + (900 + 2500) / 2 * 20 = 43500, / 50.
  c = floor_sample(g, {0.0, 60.0}, floor_options(0.0)).second;
  CHECK(c.x() == Approx(lin_u(25.0)));
  CHECK(c.y() == Approx(43500.0 / 50.0 / 1e4));
  // A band that ends within the water is untouched: 0-40 is 0-40.
  CHECK(floor_sample(g, {0.0, 40.0}, floor_options()).second.x() == Approx(lin_u(20.0)));
}

TEST_CASE("a column with too little water for the band, or its top below the floor, is land",
          "[gridded][depth][floor]") {
  const ForecastGrid g = floor_grid(3);  // 30 m is NaN: floor 20 m, flown at most to 10 m
  // 0-60: 10 m of water left >= 5: flown 0-10, z^2 mean (0 + 100) / 2.
  auto s = floor_sample(g, {0.0, 60.0}, floor_options());
  REQUIRE(s.first == FieldStatus::ok);
  CHECK(s.second.x() == Approx(lin_u(5.0)));
  CHECK(s.second.y() == Approx(50.0 / 1e4));
  // 6-60: 4 m of water left < 5: land; with min_water_m 4 it is flown 6-10 (z^2 interpolated
  // linearly between 0 and 100 on 0-10: 60 and 100, mean 80).
  CHECK(floor_sample(g, {6.0, 60.0}, floor_options()).first == FieldStatus::land);
  s = floor_sample(g, {6.0, 60.0}, floor_options(10.0, 4.0));
  REQUIRE(s.first == FieldStatus::ok);
  CHECK(s.second.x() == Approx(lin_u(8.0)));
  CHECK(s.second.y() == Approx(80.0 / 1e4));
  // A top within the margin of the floor, or below the floor, is land even with no minimum.
  CHECK(floor_sample(g, {15.0, 60.0}, floor_options(10.0, 0.0)).first == FieldStatus::land);
  CHECK(floor_sample(g, {25.0, 60.0}, floor_options(0.0, 0.0)).first == FieldStatus::land);
  CHECK(floor_sample(g, {25.0, 25.0}, floor_options(0.0, 0.0)).first == FieldStatus::land);
  // ... and at the floor itself with neither margin nor minimum it is the floor's level.
  s = floor_sample(g, {20.0, 60.0}, floor_options(0.0, 0.0));
  REQUIRE(s.first == FieldStatus::ok);
  CHECK(s.second.x() == Approx(lin_u(20.0)));
  // The surface inside the water column (20 - 10 >= 0) is the surface; in a column whose floor
  // is its shallowest level, or with no valid level at all, it is land.
  s = floor_sample(g, {0.0, 0.0}, floor_options());
  REQUIRE(s.first == FieldStatus::ok);
  CHECK(s.second.x() == Approx(lin_u(0.0)));
  CHECK(floor_sample(floor_grid(1), {0.0, 0.0}, floor_options()).first == FieldStatus::land);
  CHECK(floor_sample(floor_grid(0), {0.0, 0.0}, floor_options()).first == FieldStatus::land);
  // The land is land for is_land and the clearance cells too.
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField f(g, {6.0, 60.0}, map, square(40000.0), floor_options());
  CHECK(f.is_land(1000.0, 2000.0));
  CHECK(f.land_cell_count() == 4u * 3u);
  CHECK_FALSE(f.segment_clear({-1000.0, 0.0}, {1000.0, 0.0}));
}

TEST_CASE("the forecast error is averaged with the velocity's per-column weights",
          "[gridded][depth][floor][error]") {
  ForecastGrid g = floor_grid(5);  // floor 50 m: 0-60 is flown 0-40
  // Error east 0.02 + 0.001 z (linear), north z^2 / 1e5; NaN where the velocity is (the file's
  // fill), so only the velocity's floor decides.
  add_errors(g, [](double, double z, double, double) {
    if (z >= 75.0) return std::make_pair(kNaN, kNaN);
    return std::make_pair(0.02 + 0.001 * z, z * z / 1e5);
  });
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField f(g, {0.0, 60.0}, map, square(40000.0), floor_options());
  Vec2 c, err;
  REQUIRE(f.velocity_and_error(1000.0, 2000.0, 0.0, c, err) == FieldStatus::ok);
  CHECK(err.x() == Approx(0.02 + 0.001 * 20.0).epsilon(1e-6));
  CHECK(err.y() == Approx(22500.0 / 40.0 / 1e5).epsilon(1e-6));
  CHECK(c.x() == Approx(lin_u(20.0)));
  // An error missing at 50 m, which the flown 0-40 m needs (40 lies between 30 and 50), is land
  // for velocity_and_error only; one missing at 75 m (below the flown band) is not.
  ForecastGrid gap = floor_grid(kNoFloor);
  add_errors(gap, [](double, double z, double, double) {
    return z == 50.0 ? std::make_pair(kNaN, kNaN) : std::make_pair(0.1, 0.1);
  });
  for (std::size_t k = 0; k < gap.u_mps.size(); ++k)  // velocity floor 50 m: 75, 100 m missing
    if (k / (gap.ny() * gap.nx()) % gap.nz() >= 5) gap.u_mps[k] = gap.v_mps[k] = std::nanf("");
  const GriddedField fg(gap, {0.0, 60.0}, map, square(40000.0), floor_options());
  CHECK(fg.velocity_and_error(1000.0, 2000.0, 0.0, c, err) == FieldStatus::land);
  CHECK(fg.velocity(1000.0, 2000.0, 0.0, c) == FieldStatus::ok);
  const GriddedField fg_shallow(gap, {0.0, 25.0}, map, square(40000.0), floor_options());
  REQUIRE(fg_shallow.velocity_and_error(1000.0, 2000.0, 0.0, c, err) == FieldStatus::ok);
  CHECK(err.x() == Approx(0.1).epsilon(1e-6));
}

TEST_CASE("a floor that changes with time is taken per time sample", "[gridded][depth][floor]") {
  // No floor at time 0 (0-60 is 0-60); at time 1 h 30 m is NaN (floor 20: flown 0-10).
  const ForecastGrid g = floor_grid(kNoFloor, 3);
  CHECK(floor_sample(g, {0.0, 60.0}, floor_options(), 0.0).second.x() == Approx(lin_u(30.0)));
  CHECK(floor_sample(g, {0.0, 60.0}, floor_options(), kHour).second.x() == Approx(lin_u(5.0)));
  CHECK(floor_sample(g, {0.0, 60.0}, floor_options(), 0.5 * kHour).second.x() ==
        Approx(0.5 * (lin_u(30.0) + lin_u(5.0))));
  // Land at one time (floor 0 at time 1) is land in the clearance cells at every time.
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField f(floor_grid(kNoFloor, 1), {0.0, 60.0}, map, square(40000.0), floor_options());
  Vec2 c;
  CHECK(f.velocity(1000.0, 2000.0, 0.0, c) == FieldStatus::land);  // the later corner is land
  CHECK(f.land_cell_count() == 4u * 3u);
}

TEST_CASE("a 0-1000 m profile on a shelf is water where the column leaves enough of it",
          "[gridded][depth][floor]") {
  // HYCOM's levels to 1000 m; the floor deepens eastwards from 5 m (lon 10) to 200 m (lon 12);
  // every level below it is NaN, as in a file. No column has data at 1000 m, so a band that
  // needed every level down to its bottom would be land everywhere.
  const std::vector<double> levels = {0, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40, 45, 50, 60,
                                      70, 80, 90, 100, 125, 150, 200, 250, 300, 400, 500, 600,
                                      700, 800, 900, 1000};
  auto floor_at = [](double lon) { return 5.0 + 195.0 * (lon - 10.0) / 2.0; };
  const ForecastGrid g = make_grid(linspace(10.0, 12.0, 41), linspace(40.0, 41.5, 7), levels, hours(2),
                                   [&](double, double z, double, double lon) {
                                     if (z > floor_at(lon)) return std::make_pair(kNaN, kNaN);
                                     return std::make_pair(lin_u(z), 0.05);
                                   });
  for (std::size_t i = 0; i < g.nx(); ++i) REQUIRE(std::isnan(g.u_mps[g.index(0, levels.size() - 1, 0, i)]));
  const EquirectangularMapping map(11.0, 40.75);
  const GriddedField f(g, {0.0, 1000.0}, map, square(80000.0), floor_options());
  // Columns whose last level above the floor is shallower than 10 + 5 m are land (h < 15 m:
  // lon 10 .. 10.1, 3 columns), and so are the cells they touch; every other column is water.
  std::size_t land_columns = 0;
  for (std::size_t i = 0; i < g.nx(); ++i) {
    const double lon = g.lon_deg[i];
    const double floor_m = *std::prev(std::upper_bound(levels.begin(), levels.end(), floor_at(lon)));
    if (floor_m - 10.0 < 5.0) {
      ++land_columns;
      continue;
    }
    double x = 0.0, y = 0.0;
    map.to_planar(lon, 40.75, x, y);
    if (!f.planning_bounds().contains(Vec2(x, y))) continue;
    Vec2 c;
    INFO("lon " << lon << ", floor " << floor_m);
    REQUIRE(f.velocity(x, y, 0.0, c) == FieldStatus::ok);
    CHECK(c.x() == Approx(lin_u(0.5 * (floor_m - 10.0))).margin(1e-6));  // flown 0 to floor - 10
  }
  CHECK(land_columns == 3u);
  CHECK(f.land_cell_count() == land_columns * (g.ny() - 1));
  // The floors cost no memory: the same bytes as a field on a grid without any NaN.
  const ForecastGrid full = make_grid(g.lon_deg, g.lat_deg, levels, hours(2), constant(0.1, 0.0));
  CHECK(f.stored_bytes() == GriddedField(full, {0.0, 1000.0}, map, square(80000.0), floor_options()).stored_bytes());
}

TEST_CASE("the altimeter margin and the minimum water are checked", "[gridded][depth][floor]") {
  const ForecastGrid g = floor_grid(kNoFloor);
  const EquirectangularMapping map(11.0, 40.75);
  auto build = [&](GriddedFieldOptions o) { return GriddedField(g, {0.0, 60.0}, map, square(40000.0), o); };
  REQUIRE_THROWS_WITH(build(floor_options(-1.0)), Catch::Contains("altimeter_margin_m"));
  REQUIRE_THROWS_WITH(build(floor_options(kNaN)), Catch::Contains("altimeter_margin_m"));
  REQUIRE_THROWS_WITH(build(floor_options(10.0, -0.5)), Catch::Contains("min_water_m"));
  REQUIRE_THROWS_WITH(build(floor_options(10.0, std::numeric_limits<double>::infinity())),
                      Catch::Contains("min_water_m"));
  REQUIRE_NOTHROW(build(floor_options(0.0, 0.0)));
  CHECK(GriddedFieldOptions{}.altimeter_margin_m == 10.0);
  CHECK(GriddedFieldOptions{}.min_water_m == 5.0);
}

// ---------------------------------------------------------------------------------------------
// LocalCartesianMapping

TEST_CASE("the tangent-plane mapping round-trips geographic and planar positions", "[geodesy]") {
  for (const auto& origin : {std::make_pair(-70.0, 40.0), std::make_pair(179.5, -35.0), std::make_pair(0.0, 0.0),
                             std::make_pair(10.0, 75.0)}) {
    const LocalCartesianMapping m(origin.first, origin.second);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> d(-1.5, 1.5);
    for (int n = 0; n < 2000; ++n) {
      const double lon = origin.first + d(rng), lat = origin.second + d(rng);
      double x = 0, y = 0, lon2 = 0, lat2 = 0, x2 = 0, y2 = 0;
      m.to_planar(lon, lat, x, y);
      m.to_geographic(x, y, lon2, lat2);
      CHECK(std::abs(std::remainder(lon2 - lon, 360.0)) < 1e-9);
      CHECK(std::abs(lat2 - lat) < 1e-9);
      m.to_planar(lon2, lat2, x2, y2);
      CHECK(std::hypot(x2 - x, y2 - y) < 1e-6);
    }
    double x = 1, y = 1;
    m.to_planar(origin.first, origin.second, x, y);
    CHECK(std::hypot(x, y) < 1e-6);
  }
}

TEST_CASE("tangent-plane distances are within the measured bound of WGS84 geodesics", "[geodesy]") {
  // The orthographic projection keeps tangential lengths and shrinks radial ones by cos(r / R),
  // so no planar distance within radius r of the origin is short by more than r^2 / (2 R^2):
  // 3.1e-5 at 50 km, 2.8e-4 at 150 km. Measured over 4000 random pairs in the disc at 40 N
  // (see [.measure]): worst 2.5e-5 (50 km), 1.0e-4 (100 km), 2.3e-4 (150 km), 4.0e-4 (200 km).
  const LocalCartesianMapping m(-70.0, 40.0);
  auto bound = [](double r) { return r * r / (2.0 * kR * kR); };
  CHECK(worst_distance_error(m, 50000.0, 1) < bound(50000.0));
  CHECK(worst_distance_error(m, 50000.0, 1) > 0.7 * bound(50000.0));
  CHECK(worst_distance_error(m, 150000.0, 2) < bound(150000.0));
  // Straight out from the origin the shrink is r^2 / (6 R^2) of the distance.
  double lon = 0, lat = 0;
  m.to_geographic(150000.0, 0.0, lon, lat);
  const double s = geodesic_distance_m(-70.0, 40.0, lon, lat);
  CHECK(planar_distance_m(m, -70.0, 40.0, lon, lat) < s);
  CHECK((s - 150000.0) / s == Approx(150000.0 * 150000.0 / (6.0 * kR * kR)).epsilon(0.05));
}

TEST_CASE("the tangent plane's east direction turns by about sin(lat) times the longitude offset",
          "[geodesy]") {
  const LocalCartesianMapping m(-70.0, 40.0);
  CHECK(m.east_to_x_angle_rad(0.0, 0.0) == Approx(0.0).margin(1e-9));
  double x = 0, y = 0;
  m.to_planar(-69.0, 40.0, x, y);  // 1 degree east
  const double east = m.east_to_x_angle_rad(x, y);
  CHECK(east > 0.0);
  CHECK(east == Approx(std::sin(40.0 * kDeg) * 1.0 * kDeg).epsilon(0.01));
  m.to_planar(-71.0, 40.0, x, y);  // 1 degree west
  CHECK(m.east_to_x_angle_rad(x, y) == Approx(-east).epsilon(1e-3));
  const LocalCartesianMapping south(-70.0, -40.0);
  south.to_planar(-69.0, -40.0, x, y);
  CHECK(south.east_to_x_angle_rad(x, y) == Approx(-east).epsilon(1e-3));
}

TEST_CASE("the tangent-plane mapping rejects bad origins and has no image past the limb", "[geodesy]") {
  REQUIRE_THROWS_AS(LocalCartesianMapping(0.0, 90.0), std::invalid_argument);
  REQUIRE_THROWS_AS(LocalCartesianMapping(kNaN, 10.0), std::invalid_argument);
  REQUIRE_THROWS_AS(LocalCartesianMapping(0.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
  const LocalCartesianMapping m(0.0, 0.0);
  double lon = 0, lat = 0;
  m.to_geographic(7e6, 0.0, lon, lat);
  CHECK(std::isnan(lon));
  CHECK(std::isnan(lat));
  CHECK(std::isnan(m.east_to_x_angle_rad(7e6, 0.0)));
}

TEST_CASE("the lookup table reproduces the tangent-plane mapping to millimetres at 500 m spacing",
          "[geodesy][gridded]") {
  // 200 km x 200 km at 40 N, table spacing h = 500 m. The parallels bow in the tangent plane
  // (y = x^2 tan(lat) / (2 R)), so bilinear interpolation of latitude errs by up to
  // h^2 tan(lat) / (8 R) = 4.1 mm. Measured (see [.measure]): worst position error 4.2 mm
  // (1.0 mm at 250 m, 17 mm at 1 km, 67 mm at 2 km), east direction 1.5e-10 rad.
  const ForecastGrid g = random_grid(linspace(-71.5, -68.5, 61), linspace(38.8, 41.2, 49), 4);
  const LocalCartesianMapping map(-70.0, 40.0);
  const Rect b = square(100000.0);
  const GriddedField f(g, {0.0, 0.0}, map, b, options());
  double worst_angle = 0.0;
  const double predicted_m = 500.0 * 500.0 * std::tan(40.0 * kDeg) / (8.0 * kR);
  const double measured_m = worst_table_error_m(f, map, b, 3, &worst_angle);
  CHECK(measured_m < 1.1 * predicted_m);
  CHECK(measured_m > 0.5 * predicted_m);
  CHECK(worst_angle < 1e-9);
  // A linear mapping is reproduced to rounding.
  const EquirectangularMapping linear(-70.0, 40.0);
  const GriddedField fl(g, {0.0, 0.0}, linear, b, options());
  CHECK(worst_table_error_m(fl, linear, b, 4) < 1e-6);
}

TEST_CASE("measured distortion of the tangent plane and of the lookup table", "[.measure]") {
  const LocalCartesianMapping m(-70.0, 40.0);
  for (double r : {50000.0, 100000.0, 150000.0, 200000.0})
    std::cout << "planar vs geodesic, pairs within " << r / 1000 << " km: worst relative "
              << worst_distance_error(m, r, 1) << "\n";
  const ForecastGrid g = random_grid(linspace(-71.5, -68.5, 61), linspace(38.8, 41.2, 49), 4);
  for (double spacing : {250.0, 500.0, 1000.0, 2000.0}) {
    GriddedFieldOptions o = options();
    o.table_spacing_m = spacing;
    const GriddedField f(g, {0.0, 0.0}, m, square(100000.0), o);
    double angle = 0.0;
    const double err = worst_table_error_m(f, m, square(100000.0), 3, &angle);
    std::cout << "table spacing " << spacing << " m over 200 km: worst position error " << err
              << " m, east direction " << angle << " rad, stored " << f.stored_bytes() << " B\n";
  }
}
