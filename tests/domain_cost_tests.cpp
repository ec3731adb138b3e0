#include "domain/edge_cost.hpp"
#include "domain/fields.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace meander;

namespace {
const Perturbation kNominal{};

UncertaintyModel five_percent() {
  ErrorBounds b;
  b.current_u = b.current_v = b.speed = 0.05;
  return UncertaintyModel(b, {});
}
}  // namespace

TEST_CASE("still water gives length over speed", "[cost]") {
  const UniformField still(Vec2{0, 0});
  for (int n : {1, 3}) {
    CostSettings s;
    s.min_substeps = n;
    const EdgeCostModel m(still, 0.5, s);
    CostCounters c;
    CHECK(m.travel_time({0, 0}, {0.3, 0.4}, 2.0, kNominal, c) == Approx(1.0).epsilon(1e-14));
    CHECK(m.travel_time({1, 1}, {1, 1}, 0.0, kNominal, c) == 0.0);
  }
}

TEST_CASE("a uniform current matches the closed-form ground speed", "[cost]") {
  const Vec2 cur{0.2, -0.15};
  const UniformField f(cur);
  const EdgeCostModel m(f, 0.5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ua(-kPi, kPi);
  for (int i = 0; i < 100; ++i) {
    const double a = ua(rng);
    const Vec2 e{std::cos(a), std::sin(a)};
    const double L = 0.37;
    const double cross_track = cross(e, cur);
    const double g = cur.dot(e) + std::sqrt(0.25 - cross_track * cross_track);
    CostCounters c;
    CHECK(m.travel_time({1, 1}, Vec2{1, 1} + L * e, 0.0, kNominal, c) ==
          Approx(L / g).epsilon(1e-12));
  }
}

TEST_CASE("a cross current as fast as the vehicle makes an edge infeasible", "[cost]") {
  const UniformField cross_current(Vec2{0, 0.5});
  const EdgeCostModel cross_model(cross_current, 0.5);
  CostCounters c;
  CHECK(std::isinf(cross_model.travel_time({0, 0}, {1, 0}, 0.0, kNominal, c)));
  const UniformField strong_cross(Vec2{0, 0.6});
  CHECK(std::isinf(EdgeCostModel(strong_cross, 0.5).travel_time({0, 0}, {1, 0}, 0, kNominal, c)));
  // A head current faster than the vehicle: no way along the edge, but the reverse edge is fast.
  const UniformField head(Vec2{-0.6, 0});
  const EdgeCostModel hm(head, 0.5);
  CHECK(std::isinf(hm.travel_time({0, 0}, {1, 0}, 0.0, kNominal, c)));
  CHECK(hm.travel_time({1, 0}, {0, 0}, 0.0, kNominal, c) == Approx(1.0 / 1.1));
}

TEST_CASE("a linear shear across the edge matches its integral", "[cost]") {
  // u = s y, edge straight up the y axis from 0 to Y: g(y) = sqrt(V^2 - (s y)^2) and
  // T = asin(s Y / V) / s.
  const double s = 0.4, V = 0.5, Y = 1.0;
  Eigen::Matrix2d A;
  A << 0.0, s, 0.0, 0.0;
  const LinearField shear(Vec2{0, 0}, A, Vec2{0, 0}, Rect{-2, 2, -2, 2});
  const double exact = std::asin(s * Y / V) / s;
  CostCounters c;
  CostSettings one;
  const double t1 = EdgeCostModel(shear, V, one).travel_time({0, 0}, {0, Y}, 0, kNominal, c);
  CostSettings fine;
  fine.max_substep_length = 0.05;
  const double t20 = EdgeCostModel(shear, V, fine).travel_time({0, 0}, {0, Y}, 0, kNominal, c);
  CHECK(t1 == Approx(exact).epsilon(2e-2));
  CHECK(t20 == Approx(exact).epsilon(1e-5));
  CHECK(std::abs(t20 - exact) < std::abs(t1 - exact) / 100);
}

TEST_CASE("wfunc counts one cost-function call and four current-model calls per sub-step",
          "[cost]") {
  const MeanderingJet jet;
  CostSettings s;
  s.max_substep_length = 0.05;
  const EdgeCostModel m(jet, 0.5, s);
  CHECK(m.substeps(0.1) == 2);
  CHECK(m.substeps(0.11) == 3);
  CostCounters c;
  m.travel_time({1, -3.5}, {1.1, -3.5}, 0.0, kNominal, c);
  CHECK(c.cfc == 1);
  CHECK(c.cmc == 8);
}

TEST_CASE("leaving later never arrives earlier along a jet edge", "[cost]") {
  const MeanderingJet jet;
  const EdgeCostModel m(jet, 0.5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0, 10), uy(-4, 4), ua(-kPi, kPi);
  CostCounters c;
  for (int i = 0; i < 200; ++i) {
    const Vec2 a{ux(rng), uy(rng)};
    const double ang = ua(rng);
    const Vec2 b = a + 0.2 * Vec2{std::cos(ang), std::sin(ang)};
    double prev = -kInfinity;
    for (double t = 0; t < 20; t += 0.25) {
      const double tt = m.travel_time(a, b, t, kNominal, c);
      if (!(tt < kInfinity)) {
        prev = -kInfinity;
        continue;
      }
      CHECK(t + tt >= prev - 1e-12);
      prev = t + tt;
    }
  }
}

TEST_CASE("the robust interval contains the nominal arrival", "[cost][robust]") {
  const MeanderingJet jet;
  const EdgeCostModel m(jet, 0.5);
  const UncertaintyModel um = five_percent();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(0, 10), uy(-4, 4), ua(-kPi, kPi), ut(0, 20);
  int feasible = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec2 a{ux(rng), uy(rng)};
    const double ang = ua(rng);
    const Vec2 b = a + 0.15 * Vec2{std::cos(ang), std::sin(ang)};
    const double t0 = ut(rng);
    CostCounters c;
    const Interval r = m.robust_arrival(a, b, {t0, t0 + 0.3}, um, c);
    if (!r.finite()) continue;
    ++feasible;
    CHECK(c.rcfc == 1);
    for (double t : {t0, t0 + 0.1, t0 + 0.3}) {
      const double nominal = t + m.travel_time(a, b, t, kNominal, c);
      CHECK(nominal >= r.lo - 1e-12);
      CHECK(nominal <= r.hi + 1e-12);
    }
  }
  CHECK(feasible > 100);
}

TEST_CASE("the robust interval collapses to the nominal arrival at zero variance",
          "[cost][robust]") {
  const MeanderingJet jet;
  const EdgeCostModel m(jet, 0.5);
  const UncertaintyModel nominal;
  CostCounters c;
  const Interval r = m.robust_arrival({1, -3}, {1.1, -2.9}, {0.0, 0.0}, nominal, c);
  const double t = m.travel_time({1, -3}, {1.1, -2.9}, 0.0, kNominal, c);
  CHECK(r.lo == r.hi);
  CHECK(r.lo == Approx(t).epsilon(1e-15));
  CHECK(c.cfc == 2);  // one inside ufunc (a single set, a single start time) and one above
}

TEST_CASE("ufunc adds interior start times by the interval's width", "[cost][robust]") {
  const MeanderingJet jet;  // time scale 2.5
  RobustSettings rs;
  rs.start_time_spacing_fraction = 0.2;  // spacing 0.5
  rs.max_extra_start_times = 3;
  const EdgeCostModel m(jet, 0.5, CostSettings{}, rs);
  CHECK(m.extra_start_times(0.0) == 0);
  CHECK(m.extra_start_times(0.5) == 0);
  CHECK(m.extra_start_times(0.51) == 1);
  CHECK(m.extra_start_times(1.2) == 2);
  CHECK(m.extra_start_times(100.0) == 3);
  const UncertaintyModel um = five_percent();
  CostCounters c;
  m.robust_arrival({2, -3.5}, {2.1, -3.5}, {1.0, 2.2}, um, c);
  CHECK(c.cfc == 8 * (2 + 2));
  RobustSettings off;
  off.start_time_spacing_fraction = 0.0;
  CHECK(EdgeCostModel(jet, 0.5, CostSettings{}, off).extra_start_times(100.0) == 0);
  // A steady field never needs them.
  const UniformField still(Vec2{0, 0});
  CHECK(EdgeCostModel(still, 0.5).extra_start_times(100.0) == 0);
}

TEST_CASE("an edge infeasible for one parameter set is infeasible for the robust cost",
          "[cost][robust]") {
  // Cross current 0.49 < V = 0.5 nominally, but a 5 % stronger current or slower vehicle fails.
  const UniformField f(Vec2{0, 0.49});
  const EdgeCostModel m(f, 0.5);
  CostCounters c;
  CHECK(m.travel_time({0, 0}, {1, 0}, 0, kNominal, c) < kInfinity);
  const Interval r = m.robust_arrival({0, 0}, {1, 0}, {0, 0}, five_percent(), c);
  CHECK_FALSE(r.finite());
}

TEST_CASE("edge cost settings are validated", "[cost]") {
  const UniformField f(Vec2{0, 0});
  CHECK_THROWS_AS(EdgeCostModel(f, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(EdgeCostModel(f, std::nan("")), std::invalid_argument);
  CostSettings bad;
  bad.min_substeps = 0;
  CHECK_THROWS_AS(EdgeCostModel(f, 0.5, bad), std::invalid_argument);
  RobustSettings rbad;
  rbad.max_extra_start_times = -1;
  CHECK_THROWS_AS(EdgeCostModel(f, 0.5, CostSettings{}, rbad), std::invalid_argument);
}

TEST_CASE("each edge is flown with the fastest dive profile", "[cost][profiles]") {
  const UniformField head(Vec2{-0.2, 0});   // e.g. the surface layer against the vehicle
  const UniformField calm(Vec2{0, 0});
  const UniformField follow(Vec2{0.1, 0});  // a deeper band running with it
  const EdgeCostModel m({&head, &follow, &calm}, 0.5);
  CHECK(m.profile_count() == 3);
  CostCounters c;
  const EdgeCost east = m.robust_cost({0, 0}, {1, 0}, {0, 0}, UncertaintyModel(), c);
  CHECK(east.profile == 1);
  CHECK(east.arrival.hi == Approx(1.0 / 0.6));
  const EdgeCost west = m.robust_cost({1, 0}, {0, 0}, {0, 0}, UncertaintyModel(), c);
  CHECK(west.profile == 0);
  CHECK(west.arrival.hi == Approx(1.0 / 0.7));
  CHECK(c.rcfc == 2);
  CHECK(c.cfc <= 6);  // a profile is abandoned once it cannot beat the best so far
  const EdgeCost north = m.robust_cost({0, 0}, {0, 1}, {0, 0}, UncertaintyModel(), c);
  CHECK(north.profile == 2);  // calm water beats any cross current
  CHECK_THROWS_AS(EdgeCostModel(std::vector<const CurrentField*>{}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(EdgeCostModel(std::vector<const CurrentField*>{nullptr}, 0.5),
                  std::invalid_argument);
}

TEST_CASE("the robust profile choice minimises the worst-case arrival", "[cost][profiles]") {
  // Profile 0 is faster nominally, but under 5 % errors its cross current nearly stalls the
  // vehicle, so its worst case is the slower one.
  const UniformField tight(Vec2{0.35, 0.45});
  const UniformField slow(Vec2{0.0, 0.0});
  const EdgeCostModel m({&tight, &slow}, 0.5);
  ErrorBounds b;
  b.current_u = b.current_v = b.speed = 0.05;
  const UncertaintyModel um(b, {});
  CostCounters c;
  CHECK(m.robust_cost({0, 0}, {1, 0}, {0, 0}, UncertaintyModel(), c).profile == 0);
  const EdgeCost r = m.robust_cost({0, 0}, {1, 0}, {0, 0}, um, c);
  CHECK(r.profile == 1);
  CHECK(r.arrival.finite());
}

namespace {
/// A uniform current whose forecast error grows eastward: err = (0.02 x, 0.01 x).
class UniformWithError final : public CurrentField {
 public:
  FieldStatus velocity(double, double, double, Vec2& out) const noexcept override {
    out = {0.1, 0.0};
    return FieldStatus::ok;
  }
  FieldStatus velocity_and_error(double x, double y, double t, Vec2& vel,
                                 Vec2& err) const noexcept override {
    err = {0.02 * x, 0.01 * x};
    return velocity(x, y, t, vel);
  }
  double max_speed() const noexcept override { return 0.1; }
  double max_error_speed() const noexcept override { return 0.03; }
  double time_scale() const noexcept override { return kInfinity; }
  std::string describe() const override { return "uniform with error"; }
};
}  // namespace

TEST_CASE("forecast error variances scale the file's own error at each point", "[cost][robust]") {
  const UniformWithError f;
  const EdgeCostModel m(f, 0.5);
  ErrorBounds b;
  b.current_u = b.current_v = 2.0;  // two standard deviations
  b.current_mode = ErrorMode::forecast;
  const UncertaintyModel um(b, {});
  REQUIRE(um.sets().size() == 4);
  CostCounters c;
  // Along y at x = 1: err = (0.02, 0.01), so u' = 0.1 +- 0.04 across and v' = +-0.02 along.
  const Interval r = m.robust_arrival({1, 0}, {1, 1}, {0, 0}, um, c);
  const double slow = 1.0 / (-0.02 + std::sqrt(0.25 - 0.14 * 0.14));
  const double fast = 1.0 / (0.02 + std::sqrt(0.25 - 0.06 * 0.06));
  CHECK(r.hi == Approx(slow).epsilon(1e-12));
  CHECK(r.lo == Approx(fast).epsilon(1e-12));
  // Where the forecast is certain (x = 0) the box collapses.
  const Interval z = m.robust_arrival({0, 0}, {0, 1}, {0, 0}, um, c);
  CHECK(z.hi == Approx(z.lo).epsilon(1e-12));
  CHECK(um.max_current(0.1, 0.03) == Approx(0.1 + 2.0 * 0.03));
  ErrorBounds bad;
  bad.speed_mode = ErrorMode::forecast;
  CHECK_THROWS_AS(UncertaintyModel(bad, {}), std::invalid_argument);
}
