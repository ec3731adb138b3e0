// Exact clearance (GriddedField::segment_clear) as properties over many random cases, against a
// brute-force check that knows nothing of the traversal: (a) random segments on random coasts,
// (b) every leg of every found route, (c) every thinned goto leg. Part of gridded_field_tests.
#include "apps/operator_outputs.hpp"
#include "apps/output_writer.hpp"
#include "config/geodesy.hpp"
#include "domain/edge_cost.hpp"
#include "domain/grid_graph.hpp"
#include "domain/gridded_field.hpp"
#include "domain/route_refine.hpp"
#include "domain/search.hpp"

#include "tests/test_mappings.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <random>

using namespace meander;

namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kR = 6371000.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEpoch = 1717200000.0;  // 2024-06-01T00:00:00Z

using LinearMapping = test::EquirectangularMapping;

std::vector<double> linspace(double a, double b, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1);
  return v;
}

/// A single-depth grid, two times 24 h apart, with a smooth current and NaN nodes where
/// `land(t, i, j)` says so.
template <class Land>
ForecastGrid coast_grid(std::vector<double> lon, std::vector<double> lat, Land land) {
  ForecastGrid g;
  g.lon_deg = std::move(lon);
  g.lat_deg = std::move(lat);
  g.depth_m = {0.0};
  g.time_s = {kEpoch, kEpoch + 86400.0};
  const std::size_t n = g.nt() * g.ny() * g.nx();
  g.u_mps.resize(n);
  g.v_mps.resize(n);
  for (std::size_t t = 0; t < g.nt(); ++t)
    for (std::size_t j = 0; j < g.ny(); ++j)
      for (std::size_t i = 0; i < g.nx(); ++i) {
        const bool nan = land(t, i, j);
        const double di = static_cast<double>(i), dj = static_cast<double>(j), dt = static_cast<double>(t);
        const double u = 0.08 * std::sin(0.7 * di + 0.3 * dt) + 0.05;
        const double v = 0.08 * std::cos(0.5 * dj - 0.2 * di);
        g.u_mps[g.index(t, 0, j, i)] = static_cast<float>(nan ? kNaN : u);
        g.v_mps[g.index(t, 0, j, i)] = static_cast<float>(nan ? kNaN : v);
      }
  return g;
}

/// Random coast: land west of a wavy shore with a cape reaching east, two one-point islands,
/// a few random NaN nodes (some only at the second time: missing data).
ForecastGrid random_coast(std::mt19937& rng, std::size_t nx, std::size_t ny, double lon0,
                          double lon1, double lat0, double lat1, double extra_land = 0.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double shore = 0.15 + 0.1 * u(rng);
  const double wave = 0.05 * u(rng);
  const double cape_j = 0.3 + 0.4 * u(rng);
  const double cape_len = 0.3 + 0.3 * u(rng);
  const double cape_w = 0.04 + 0.06 * u(rng);
  std::vector<std::pair<std::size_t, std::size_t>> islands;
  for (int k = 0; k < 2; ++k)
    islands.emplace_back(static_cast<std::size_t>(static_cast<double>(nx) * (0.5 + 0.4 * u(rng))),
                         static_cast<std::size_t>(static_cast<double>(ny) * (0.1 + 0.8 * u(rng))));
  std::vector<unsigned char> random_land(2 * nx * ny, 0);
  for (auto& c : random_land) c = u(rng) < 0.01 + extra_land ? 1 : 0;
  return coast_grid(linspace(lon0, lon1, nx), linspace(lat0, lat1, ny),
                    [&](std::size_t t, std::size_t i, std::size_t j) {
                      const double x = static_cast<double>(i) / static_cast<double>(nx - 1);
                      const double y = static_cast<double>(j) / static_cast<double>(ny - 1);
                      if (x < shore + wave * std::sin(9.0 * y)) return true;
                      if (std::abs(y - cape_j) < cape_w && x < shore + cape_len) return true;
                      for (const auto& isl : islands)
                        if (i == isl.first && j == isl.second) return true;
                      return random_land[(t * ny + j) * nx + i] != 0;
                    });
}

/// Land cells straight from the grid: any corner NaN at any time.
std::vector<unsigned char> oracle_land(const ForecastGrid& g) {
  const std::size_t nx = g.nx(), ny = g.ny();
  std::vector<unsigned char> out((nx - 1) * (ny - 1), 0);
  for (std::size_t t = 0; t < g.nt(); ++t)
    for (std::size_t j = 0; j + 1 < ny; ++j)
      for (std::size_t i = 0; i + 1 < nx; ++i)
        for (std::size_t c = 0; c < 4; ++c)
          if (std::isnan(g.u_mps[g.index(t, 0, j + c / 2, i + c % 2)])) out[j * (nx - 1) + i] = 1;
  return out;
}

/// The brute force: every land cell, closed clipping of the straight lon/lat segment against
/// the cell shrunk by `rel` of its size, then its midpoint strictly inside (a segment meeting a
/// convex set's interior has all but its end points of the clipped part inside it).
bool oracle_exact_clear(const ForecastGrid& g, const std::vector<unsigned char>& land, double plon,
                        double plat, double qlon, double qlat, double rel = 1e-9) {
  const std::size_t nx = g.nx();
  for (std::size_t j = 0; j + 1 < g.ny(); ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      if (!land[j * (nx - 1) + i]) continue;
      const double wx = g.lon_deg[i + 1] - g.lon_deg[i], wy = g.lat_deg[j + 1] - g.lat_deg[j];
      const double x0 = g.lon_deg[i] + rel * wx, x1 = g.lon_deg[i + 1] - rel * wx;
      const double y0 = g.lat_deg[j] + rel * wy, y1 = g.lat_deg[j + 1] - rel * wy;
      double t0 = 0.0, t1 = 1.0;
      bool empty = false;
      auto clip = [&](double p, double d, double a, double b) {
        if (d == 0.0) {
          if (p < a || p > b) empty = true;
          return;
        }
        const double ta = (a - p) / d, tb = (b - p) / d;
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
      };
      clip(plon, qlon - plon, x0, x1);
      clip(plat, qlat - plat, y0, y1);
      if (empty || t0 > t1) continue;
      const double tm = 0.5 * (t0 + t1);
      const double mx = plon + tm * (qlon - plon), my = plat + tm * (qlat - plat);
      if (mx > x0 && mx < x1 && my > y0 && my < y1) return false;
    }
  // Along an edge shared by two land cells: land on both sides, not clear.
  for (std::size_t j = 0; j + 1 < g.ny(); ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      if (!land[j * (nx - 1) + i]) continue;
      const double wx = g.lon_deg[i + 1] - g.lon_deg[i], wy = g.lat_deg[j + 1] - g.lat_deg[j];
      // East neighbour (i + 1, j): the meridian lon_deg[i + 1].
      if (i + 2 < nx && land[j * (nx - 1) + i + 1]) {
        const double line = g.lon_deg[i + 1], tol = rel * (g.lon_deg[i + 2] - g.lon_deg[i + 1]);
        const double lo = std::max(std::min(plat, qlat), g.lat_deg[j]);
        const double hi = std::min(std::max(plat, qlat), g.lat_deg[j + 1]);
        if (std::abs(plon - line) <= tol && std::abs(qlon - line) <= tol && hi - lo > rel * wy) return false;
      }
      // North neighbour (i, j + 1): the parallel lat_deg[j + 1].
      if (j + 2 < g.ny() && land[(j + 1) * (nx - 1) + i]) {
        const double line = g.lat_deg[j + 1], tol = rel * (g.lat_deg[j + 2] - g.lat_deg[j + 1]);
        const double lo = std::max(std::min(plon, qlon), g.lon_deg[i]);
        const double hi = std::min(std::max(plon, qlon), g.lon_deg[i + 1]);
        if (std::abs(plat - line) <= tol && std::abs(qlat - line) <= tol && hi - lo > rel * wx) return false;
      }
    }
  return true;
}

/// Dense sampling of the planning segment through the field's own table: false when any of
/// `samples` + 1 points lies inside a land cell by more than `rel` of its size.
bool sampled_clear(const GriddedField& f, const ForecastGrid& g, const std::vector<unsigned char>& land,
                   const Vec2& a, const Vec2& b, int samples = 10000, double rel = 1e-7) {
  const std::size_t nx = g.nx();
  for (int k = 0; k <= samples; ++k) {
    const Vec2 p = a + (b - a) * (static_cast<double>(k) / samples);
    double lon = 0, lat = 0, ang = 0;
    if (!f.table_position(p.x(), p.y(), lon, lat, ang)) continue;
    const auto ii = std::upper_bound(g.lon_deg.begin(), g.lon_deg.end(), lon) - g.lon_deg.begin() - 1;
    const auto jj = std::upper_bound(g.lat_deg.begin(), g.lat_deg.end(), lat) - g.lat_deg.begin() - 1;
    if (ii < 0 || jj < 0 || ii + 1 >= static_cast<long>(nx) || jj + 1 >= static_cast<long>(g.ny())) continue;
    const std::size_t i = static_cast<std::size_t>(ii), j = static_cast<std::size_t>(jj);
    if (!land[j * (nx - 1) + i]) continue;
    const double wx = g.lon_deg[i + 1] - g.lon_deg[i], wy = g.lat_deg[j + 1] - g.lat_deg[j];
    if (lon > g.lon_deg[i] + rel * wx && lon < g.lon_deg[i + 1] - rel * wx &&
        lat > g.lat_deg[j] + rel * wy && lat < g.lat_deg[j + 1] - rel * wy)
      return false;
  }
  return true;
}

/// A field that forgets clearance (the planner before it): the same velocities, segment_clear
/// always true. Shows that the route property below has teeth.
class WithoutClearance final : public CurrentField {
 public:
  explicit WithoutClearance(std::shared_ptr<const GriddedField> f) : f_(std::move(f)) {}
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override {
    return f_->velocity(x, y, t, out);
  }
  double max_speed() const noexcept override { return f_->max_speed(); }
  double time_scale() const noexcept override { return f_->time_scale(); }
  double gradient_step() const noexcept override { return f_->gradient_step(); }
  std::string describe() const override { return "without clearance"; }

 private:
  std::shared_ptr<const GriddedField> f_;
};

GriddedFieldOptions options() {
  GriddedFieldOptions o;
  o.epoch_unix_s = kEpoch;
  o.hold_last_slice = true;
  return o;
}

}  // namespace

TEST_CASE("segment_clear agrees with a brute force on random coasts and random segments",
          "[clearance][property]") {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0, blocked = 0, special = 0;
  for (int grid_k = 0; grid_k < 24; ++grid_k) {
    // 0.02-0.05 degree cells, some grids non-uniform in latitude.
    const std::size_t nx = 12 + static_cast<std::size_t>(u(rng) * 10);
    const std::size_t ny = 10 + static_cast<std::size_t>(u(rng) * 10);
    const double dlon = 0.02 + 0.03 * u(rng), dlat = 0.02 + 0.03 * u(rng);
    ForecastGrid g = random_coast(rng, nx, ny, 10.0, 10.0 + dlon * static_cast<double>(nx - 1), 40.0,
                                  40.0 + dlat * static_cast<double>(ny - 1), 0.05);
    if (grid_k % 3 == 2) {
      for (std::size_t j = 1; j + 1 < ny; ++j) g.lat_deg[j] += 0.3 * dlat * std::sin(3.0 * static_cast<double>(j));
    }
    const auto land = oracle_land(g);
    const double lonc = 0.5 * (g.lon_deg.front() + g.lon_deg.back());
    const double latc = 0.5 * (g.lat_deg.front() + g.lat_deg.back());
    const LinearMapping map(lonc, latc);
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    map.to_planar(g.lon_deg.front(), g.lat_deg.front(), xmin, ymin);
    map.to_planar(g.lon_deg.back(), g.lat_deg.back(), xmax, ymax);
    const Rect bounds{xmin, xmax, ymin, ymax};
    GriddedFieldOptions o = options();
    o.table_spacing_m = 300.0 + 700.0 * u(rng);
    const GriddedField f(g, {0.0, 0.0}, map, bounds, o);
    std::size_t land_count = 0;
    for (std::size_t j = 0; j + 1 < ny; ++j)
      for (std::size_t i = 0; i + 1 < nx; ++i) {
        REQUIRE(f.land_cell(i, j) == (land[j * (nx - 1) + i] != 0));
        land_count += land[j * (nx - 1) + i];
      }
    REQUIRE(f.land_cell_count() == land_count);

    auto node = [&](std::size_t i, std::size_t j) {
      double x = 0, y = 0;
      map.to_planar(g.lon_deg[i], g.lat_deg[j], x, y);
      return Vec2(std::clamp(x, xmin, xmax), std::clamp(y, ymin, ymax));
    };
    auto random_point = [&] { return Vec2(xmin + u(rng) * (xmax - xmin), ymin + u(rng) * (ymax - ymin)); };
    auto ri = [&](std::size_t n) { return static_cast<std::size_t>(u(rng) * static_cast<double>(n)) % n; };
    for (int s = 0; s < 500; ++s) {
      Vec2 a, b;
      const int kind = s % 6;
      if (kind == 0) {  // random, any length
        a = random_point();
        b = random_point();
      } else if (kind == 1) {  // random, short (an edge)
        a = random_point();
        b = a + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 12000.0;
      } else if (kind == 2) {  // along a grid line (axis-aligned, on cell edges)
        const std::size_t i = ri(nx), j = ri(ny), i2 = ri(nx), j2 = ri(ny);
        if (s % 12 == 2) {
          a = node(i, j);
          b = node(i2, j);
        } else {
          a = node(i, j);
          b = node(i, j2);
        }
        ++special;
      } else if (kind == 3) {  // diagonal through cell corners (node to node)
        const std::size_t i = ri(nx - 3), j = ri(ny - 3);
        const std::size_t k = 1 + ri(3);
        a = node(i, j);
        b = node(std::min(i + k, nx - 1), std::min(j + k, ny - 1));
        if (s % 12 == 9) std::swap(a.x(), b.x());  // the other diagonal
        ++special;
      } else if (kind == 4) {  // an end point on a cell edge, the other random nearby
        const std::size_t i = ri(nx - 1), j = ri(ny - 1);
        const Vec2 c0 = node(i, j), c1 = node(i + 1, j);
        a = c0 + (c1 - c0) * u(rng);
        b = a + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 8000.0;
        ++special;
      } else {  // both end points on the edges of one cell (chords of a cell)
        const std::size_t i = ri(nx - 1), j = ri(ny - 1);
        const Vec2 c0 = node(i, j), c1 = node(i + 1, j + 1);
        a = Vec2(c0.x(), c0.y() + (c1.y() - c0.y()) * u(rng));
        b = Vec2(c0.x() + (c1.x() - c0.x()) * u(rng), c1.y());
        ++special;
      }
      a = Vec2(std::clamp(a.x(), xmin, xmax), std::clamp(a.y(), ymin, ymax));
      b = Vec2(std::clamp(b.x(), xmin, xmax), std::clamp(b.y(), ymin, ymax));
      double plon = 0, plat = 0, qlon = 0, qlat = 0;
      map.to_geographic(a.x(), a.y(), plon, plat);
      map.to_geographic(b.x(), b.y(), qlon, qlat);
      const bool got = f.segment_clear(a, b);
      const bool exact = oracle_exact_clear(g, land, plon, plat, qlon, qlat);
      INFO("grid " << grid_k << " segment " << s << " kind " << kind << ": (" << a.x() << ", "
                   << a.y() << ") -> (" << b.x() << ", " << b.y() << ")");
      REQUIRE(got == exact);
      // Any sample inside land means not clear (safety), whatever the traversal.
      if (!sampled_clear(f, g, land, a, b)) REQUIRE_FALSE(got);
      ++cases;
      blocked += got ? 0 : 1;
    }
  }
  std::cout << "segment_clear: " << cases << " random segments (" << special
            << " on grid lines, through corners or ending on edges), " << blocked
            << " not clear, all as the brute force says\n";
  CHECK(blocked > cases / 10);
  CHECK(blocked < cases * 9 / 10);
}

TEST_CASE("segment_clear: touching a land cell's boundary is clear, entering it is not",
          "[clearance]") {
  // One NaN node at (lon 10.1, lat 40.1): the four cells around it are land.
  const ForecastGrid g = coast_grid(linspace(10.0, 10.3, 4), linspace(40.0, 40.3, 4),
                                    [](std::size_t, std::size_t i, std::size_t j) { return i == 1 && j == 1; });
  const LinearMapping map(10.0, 40.0);
  const GriddedField f(g, {0.0, 0.0}, map, Rect{-1.0, 0.3 * map.kx() + 1.0, -1.0, 0.3 * map.ky() + 1.0}, options());
  auto P = [&](double lon, double lat) { return Vec2((lon - 10.0) * map.kx(), (lat - 40.0) * map.ky()); };
  CHECK(f.land_cell_count() == 4);
  // Along the boundary of the land block (lat 40.2, the top edge of cells j = 1): clear.
  CHECK(f.segment_clear(P(10.0, 40.2), P(10.3, 40.2)));
  CHECK(f.segment_clear(P(10.2, 40.0), P(10.2, 40.3)));
  // Through the corner (10.2, 40.2) of the block diagonally from outside: clear.
  CHECK(f.segment_clear(P(10.2, 40.3), P(10.3, 40.2)));
  // Ending on the block's edge: clear; one metre further: not.
  CHECK(f.segment_clear(P(10.25, 40.25), P(10.2, 40.15)));
  CHECK_FALSE(f.segment_clear(P(10.25, 40.25), P(10.2, 40.15) + Vec2(-1.0, 0.0)));
  // Along a grid line through the NaN node: land on both sides, not clear; along the block's
  // outer edge (land on one side only): clear.
  CHECK_FALSE(f.segment_clear(P(10.05, 40.1), P(10.25, 40.1)));
  // The main diagonal through the land block: not clear; a segment far away: clear.
  CHECK_FALSE(f.segment_clear(P(10.0, 40.0), P(10.3, 40.3)));
  CHECK(f.segment_clear(P(10.25, 40.0), P(10.3, 40.1)));
  CHECK(f.segment_clear(P(10.0, 40.0), P(10.2, 40.0)));
  // Outside the planning bounds the field cannot vouch.
  CHECK_FALSE(f.segment_clear(P(10.25, 40.25), P(10.35, 40.25)));
}

TEST_CASE("segment_clear sees land that appears only at a later forecast time", "[clearance]") {
  const ForecastGrid g = coast_grid(linspace(10.0, 10.3, 4), linspace(40.0, 40.3, 4),
                                    [](std::size_t t, std::size_t i, std::size_t j) {
                                      return t == 1 && i == 2 && j == 2;
                                    });
  const LinearMapping map(10.0, 40.0);
  const GriddedField f(g, {0.0, 0.0}, map, Rect{-1.0, 0.3 * map.kx() + 1.0, -1.0, 0.3 * map.ky() + 1.0}, options());
  CHECK(f.land_cell_count() == 4);
  CHECK_FALSE(f.segment_clear(Vec2(0.15 * map.kx(), 0.15 * map.ky()), Vec2(0.25 * map.kx(), 0.25 * map.ky())));
}

TEST_CASE("segment_clear works across the seam of a grid closing the globe", "[clearance]") {
  // 0..357.5 degrees every 2.5: periodic. The NaN node at lon 0 makes the seam cell land.
  const ForecastGrid g = coast_grid(linspace(0.0, 357.5, 144), linspace(39.0, 41.0, 5),
                                    [](std::size_t, std::size_t i, std::size_t j) { return i == 0 && j == 2; });
  const LinearMapping map(0.0, 40.0);
  const double kx = map.kx(), ky = map.ky();
  const GriddedField f(g, {0.0, 0.0}, map, Rect{-5.0 * kx, 5.0 * kx, -0.9 * ky, 0.9 * ky}, options());
  CHECK(f.land_cells_lon() == 144);
  CHECK(f.land_cell(143, 1));
  // West of lon 0 (the seam cell, 357.5..360) and east of it (0..2.5).
  CHECK_FALSE(f.segment_clear(Vec2(-2.0 * kx, -0.2 * ky), Vec2(-1.0 * kx, 0.2 * ky)));
  CHECK_FALSE(f.segment_clear(Vec2(1.0 * kx, -0.2 * ky), Vec2(2.0 * kx, 0.2 * ky)));
  CHECK(f.segment_clear(Vec2(-4.0 * kx, -0.2 * ky), Vec2(-3.0 * kx, 0.2 * ky)));
}

TEST_CASE("the lon/lat polyline of segment_clear stays within 5 mm of the table's curve at 40 N",
          "[clearance][geodesy]") {
  // The tangent plane at 40 N: a straight planning segment is a curve in lon/lat. Measure the
  // largest distance between the table's image of dense points of a random segment and the
  // polyline segment_clear tests (pieces of half the 500 m table spacing).
  const ForecastGrid g = coast_grid(linspace(-71.5, -68.5, 31), linspace(38.8, 41.2, 25),
                                    [](std::size_t, std::size_t, std::size_t) { return false; });
  const LocalCartesianMapping map(-70.0, 40.0);
  const GriddedField f(g, {0.0, 0.0}, map, Rect{-100000, 100000, -100000, 100000}, options());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-100000.0, 100000.0);
  double worst_m = 0.0;
  for (int s = 0; s < 200; ++s) {
    const Vec2 a(u(rng), u(rng));
    const Vec2 b = a + (Vec2(u(rng), u(rng)) - a) * 0.2;
    const double piece = 250.0;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / piece)));
    for (int k = 0; k < n; ++k) {
      const Vec2 p0 = a + (b - a) * (double(k) / n), p1 = a + (b - a) * (double(k + 1) / n);
      double lon0 = 0, lat0 = 0, lon1 = 0, lat1 = 0, ang = 0;
      REQUIRE(f.table_position(p0.x(), p0.y(), lon0, lat0, ang));
      REQUIRE(f.table_position(p1.x(), p1.y(), lon1, lat1, ang));
      for (int m = 1; m < 8; ++m) {
        const double w = m / 8.0;
        const Vec2 pm = p0 + (p1 - p0) * w;
        double lon = 0, lat = 0;
        REQUIRE(f.table_position(pm.x(), pm.y(), lon, lat, ang));
        // Distance from the chord at the same parameter bounds the distance to the chord.
        const double de = (lon - (lon0 + w * (lon1 - lon0))) * kDeg * kR * std::cos(lat * kDeg);
        const double dn = (lat - (lat0 + w * (lat1 - lat0))) * kDeg * kR;
        worst_m = std::max(worst_m, std::hypot(de, dn));
      }
    }
  }
  std::cout << "segment_clear lon/lat pieces of 250 m at 40 N: worst bow " << worst_m * 1000.0 << " mm\n";
  CHECK(worst_m < 5e-3);
}

TEST_CASE("every leg of every found route and every thinned goto leg keeps clear of land",
          "[clearance][property]") {
  std::mt19937 rng(9);
  int routes = 0, legs = 0, thinned_legs = 0, violations_without = 0, routes_without = 0;
  int refined_legs = 0, refined_routes = 0, refined_thinned = 0;
  for (int coast = 0; coast < 6; ++coast) {
    // About 2.2 km x 2.8 km cells (0.025 degrees) over 0.8 x 0.5 degrees at 40 N.
    const ForecastGrid shallow = random_coast(rng, 33, 21, 10.0, 10.8, 40.0, 40.5);
    // A deeper profile: the shallow land plus more (some coast is too shallow for it).
    ForecastGrid deep = shallow;
    {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (std::size_t k = 0; k < deep.u_mps.size(); ++k)
        if (u(rng) < 0.03) deep.u_mps[k] = deep.v_mps[k] = std::numeric_limits<float>::quiet_NaN();
    }
    const LinearMapping map(10.4, 40.25);
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    map.to_planar(10.0, 40.0, xmin, ymin);
    map.to_planar(10.8, 40.5, xmax, ymax);
    const Rect bounds{xmin, xmax, ymin, ymax};
    auto fs = std::make_shared<const GriddedField>(shallow, DepthBand{0.0, 0.0}, map, bounds, options());
    auto fd = std::make_shared<const GriddedField>(deep, DepthBand{0.0, 0.0}, map, bounds, options());
    const auto land_s = oracle_land(shallow), land_d = oracle_land(deep);
    const ForecastGrid* grids[2] = {&shallow, &deep};
    const std::vector<unsigned char>* lands[2] = {&land_s, &land_d};
    const GriddedField* fields[2] = {fs.get(), fd.get()};
    for (const double spacing : {2000.0, 3000.0, 4000.0})
      for (const int conn : {16, 32})
        for (const Algorithm alg : {Algorithm::astar_tve, Algorithm::rzastar_tve})
          for (const bool with_clearance : {true, false}) {
            auto graph = std::make_shared<GridGraph>(bounds, spacing, conn);
            graph->mark_land([&](const Vec2& c) { return fs->is_land(c.x(), c.y()); });
            PlanningProblem p;
            p.field = fs;
            if (with_clearance) {
              p.dive_profiles = {fs, fd};
            } else {
              p.dive_profiles = {std::make_shared<WithoutClearance>(fs),
                                 std::make_shared<WithoutClearance>(fd)};
            }
            p.graph = graph;
            p.vehicle_speed = 0.4;
            p.uncertainty = UncertaintyModel(ErrorBounds{0.1, 0.1, ErrorMode::relative, 0.05, ErrorMode::relative}, {});
            p.cost.max_substep_time_fraction = 0.0;
            p.search.algorithm = alg;
            // From the south-west corner's sea, round the cape, to the north.
            p.start = Vec2(xmin + 0.55 * (xmax - xmin), ymin + 0.04 * (ymax - ymin));
            p.goal = Vec2(xmin + 0.45 * (xmax - xmin), ymin + 0.96 * (ymax - ymin));
            const SearchResult r = run_search(p);
            if (r.status != SearchStatus::found) continue;
            auto leg_clear = [&](const Vec2& a, const Vec2& b, int prof) {
              double plon = 0, plat = 0, qlon = 0, qlat = 0;
              map.to_geographic(a.x(), a.y(), plon, plat);
              map.to_geographic(b.x(), b.y(), qlon, qlat);
              return oracle_exact_clear(*grids[prof], *lands[prof], plon, plat, qlon, qlat) &&
                     sampled_clear(*fields[prof], *grids[prof], *lands[prof], a, b, 2000);
            };
            if (!with_clearance) {
              ++routes_without;
              for (std::size_t k = 1; k < r.path.size(); ++k)
                if (!leg_clear(r.path[k - 1].position, r.path[k].position, r.path[k].profile))
                  ++violations_without;
              continue;
            }
            ++routes;
            for (std::size_t k = 1; k < r.path.size(); ++k) {
              INFO("coast " << coast << " spacing " << spacing << " conn " << conn << " " << name(alg) << " leg " << k);
              REQUIRE(leg_clear(r.path[k - 1].position, r.path[k].position, r.path[k].profile));
              ++legs;
            }
            // The product refines the route (search.refine, on by default; issue 14): every leg
            // of the refined route is clear of land in the profile it is flown in, too.
            const SearchResult refined = refine_route(p, r);
            REQUIRE(refined.status == SearchStatus::found);
            if (refined.refinement && refined.refinement->improved) ++refined_routes;
            for (std::size_t k = 1; k < refined.path.size(); ++k) {
              INFO("coast " << coast << " spacing " << spacing << " conn " << conn << " " << name(alg)
                            << " refined leg " << k);
              REQUIRE(leg_clear(refined.path[k - 1].position, refined.path[k].position,
                                refined.path[k].profile));
              ++refined_legs;
            }
            const std::vector<const CurrentField*> pf{fs.get(), fd.get()};
            // ... and so is every leg of the goto list thinned from it (the operator files).
            for (const std::size_t cap : {3u, 5u}) {
              std::vector<std::size_t> keep;
              try {
                keep = thin_route_clear_of_land(refined.path, pf, cap, nullptr);
              } catch (const std::runtime_error&) {
                continue;
              }
              REQUIRE(keep.size() <= cap);
              for (std::size_t m = 1; m < keep.size(); ++m)
                for (std::size_t k = keep[m - 1] + 1; k <= keep[m]; ++k) {
                  INFO("refined route thinned to " << cap << ", leg " << m << " over leg " << k);
                  REQUIRE(leg_clear(refined.path[keep[m - 1]].position, refined.path[keep[m]].position,
                                    refined.path[k].profile));
                  ++refined_thinned;
                }
            }
            for (const std::size_t cap : {3u, 5u, 9u}) {
              std::vector<std::size_t> keep;
              try {
                keep = thin_route_clear_of_land(r.path, pf, cap, nullptr);
              } catch (const std::runtime_error&) {
                continue;  // the cap cannot be met clear of land: said, never violated
              }
              REQUIRE(keep.size() <= cap);
              REQUIRE(keep.front() == 0);
              REQUIRE(keep.back() == r.path.size() - 1);
              for (std::size_t m = 1; m < keep.size(); ++m)
                for (std::size_t k = keep[m - 1] + 1; k <= keep[m]; ++k) {
                  INFO("thinned to " << cap << ", leg " << m << " over route leg " << k);
                  REQUIRE(leg_clear(r.path[keep[m - 1]].position, r.path[keep[m]].position,
                                    r.path[k].profile));
                  ++thinned_legs;
                }
            }
          }
  }
  std::cout << "clearance: " << routes << " routes, " << legs << " legs and " << thinned_legs
            << " thinned leg x profile checks clear; without clearance " << violations_without
            << " legs of " << routes_without << " routes entered land; " << refined_legs
            << " legs of refined routes clear (" << refined_routes << " routes improved), "
            << refined_thinned << " thinned leg x profile checks of them\n";
  CHECK(routes >= 30);
  CHECK(refined_routes > 0);  // refined routes that differ from the graph routes were checked
  CHECK(violations_without > 0);
}

TEST_CASE("an edge that is not clear is infeasible before any wfunc call; analytic fields are untouched",
          "[clearance][cost]") {
  const ForecastGrid g = coast_grid(linspace(10.0, 10.3, 4), linspace(40.0, 40.3, 4),
                                    [](std::size_t, std::size_t i, std::size_t j) { return i == 1 && j == 1; });
  const LinearMapping map(10.0, 40.0);
  const GriddedField f(g, {0.0, 0.0}, map, Rect{-1.0, 0.3 * map.kx() + 1.0, -1.0, 0.3 * map.ky() + 1.0}, options());
  auto P = [&](double lon, double lat) { return Vec2((lon - 10.0) * map.kx(), (lat - 40.0) * map.ky()); };
  const EdgeCostModel m(f, 0.5);
  CostCounters c;
  // Both end points in sea, the corner cell between them land: wfunc's samples would miss it
  // at these end points only if they fell on sea; the predicate stops it without a call.
  const EdgeCost e = m.robust_cost(P(10.25, 40.05), P(10.05, 40.25), {0.0, 0.0}, UncertaintyModel(), c);
  CHECK_FALSE(e.arrival.finite());
  CHECK(c.rcfc == 1);
  CHECK(c.cfc == 0);
  CHECK(c.cmc == 0);
  const EdgeCost ok = m.robust_cost(P(10.25, 40.05), P(10.25, 40.25), {0.0, 0.0}, UncertaintyModel(), c);
  CHECK(ok.arrival.finite());
  CHECK(c.cfc == 1);
}

TEST_CASE("a goto cap that cannot keep every leg clear of land is an error naming the key",
          "[clearance][operator]") {
  // Land block lon 10.1-10.3, lat 40.1-40.3 (NaN node at 10.2, 40.2); a U-shaped route round
  // its east, north and west sides. Every shortcut of two or more legs crosses the block, so
  // the goto list needs all 3 points after the start.
  const ForecastGrid g = coast_grid(linspace(10.0, 10.5, 6), linspace(40.0, 40.5, 6),
                                    [](std::size_t, std::size_t i, std::size_t j) { return i == 2 && j == 2; });
  auto map = std::make_shared<const LinearMapping>(10.0, 40.0);
  auto f = std::make_shared<const GriddedField>(
      g, DepthBand{0.0, 0.0}, *map, Rect{-1.0, 0.5 * map->kx() + 1.0, -1.0, 0.5 * map->ky() + 1.0}, options());
  auto P = [&](double lon, double lat) { return Vec2((lon - 10.0) * map->kx(), (lat - 40.0) * map->ky()); };
  PlanningProblem problem;
  problem.field = f;
  problem.graph = std::make_shared<GridGraph>(f->planning_bounds(), 1000.0, 16);
  problem.vehicle_speed = 0.5;
  problem.goal = P(10.05, 40.15);
  SearchResult r;
  r.status = SearchStatus::found;
  r.algorithm = Algorithm::astar_tve;
  for (const Vec2& p : {P(10.35, 40.15), P(10.35, 40.35), P(10.05, 40.35), P(10.05, 40.15)}) {
    Waypoint w;
    w.position = p;
    w.arrival = {0.0, 0.0};
    w.profile = r.path.empty() ? -1 : 0;
    r.path.push_back(w);
  }
  GeoFrame geo;
  geo.mapping = map;
  geo.epoch_unix_s = kEpoch;
  PlanOutputContext ctx(problem, r);
  ctx.geo = &geo;
  const auto writer = make_slocum_goto_writer();
  REQUIRE(writer->applies(ctx));
  ctx.outputs.goto_options.max_waypoints = 3;
  CHECK(writer->render(ctx).find("num_waypoints(nodim) 3") != std::string::npos);
  // The plain thinning would cut the block with a cap of 2 waypoints (3 points).
  std::vector<Vec2> xy;
  for (const auto& w : r.path) xy.push_back(w.position);
  CHECK(thin_route(xy, 3).size() == 3);
  ctx.outputs.goto_options.max_waypoints = 2;
  try {
    (void)writer->render(ctx);
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("outputs.goto_max_waypoints 2") == 0);
    CHECK(std::string(e.what()).find("fewer than 4 points") != std::string::npos);
  }
}
