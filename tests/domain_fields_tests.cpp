#include "domain/fields.hpp"
#include "domain/uncertainty.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace meander;

namespace {

struct Sample {
  double x, y, t;
};

std::vector<Sample> samples(int n, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, 10), uy(-4, 4), ut(0, 40);
  std::vector<Sample> s;
  for (int i = 0; i < n; ++i) s.push_back({ux(rng), uy(rng), ut(rng)});
  return s;
}

/// A field that keeps the base class's finite-difference gradient: c = (x^2 y, -x y^2).
class QuadraticField final : public CurrentField {
 public:
  FieldStatus velocity(double x, double y, double, Vec2& out) const noexcept override {
    out = {x * x * y, -x * y * y};
    return FieldStatus::ok;
  }
  double max_speed() const noexcept override { return 1e9; }
  double time_scale() const noexcept override { return 1.0; }
  std::string describe() const override { return "quadratic"; }
};

}  // namespace

TEST_CASE("the jet's velocity is the curl of its stream function", "[fields]") {
  const MeanderingJet jet;
  const double h = 1e-5;
  for (const auto& s : samples(500)) {
    Vec2 c;
    REQUIRE(jet.velocity(s.x, s.y, s.t, c) == FieldStatus::ok);
    const double u_fd =
        -(jet.stream_function(s.x, s.y + h, s.t) - jet.stream_function(s.x, s.y - h, s.t)) / (2 * h);
    const double v_fd =
        (jet.stream_function(s.x + h, s.y, s.t) - jet.stream_function(s.x - h, s.y, s.t)) / (2 * h);
    CHECK(c.x() == Approx(u_fd).margin(1e-7));
    CHECK(c.y() == Approx(v_fd).margin(1e-7));
  }
}

TEST_CASE("the jet's analytic gradient matches finite differences and is divergence-free",
          "[fields]") {
  const MeanderingJet jet;
  const double h = 1e-5;
  for (const auto& s : samples(500, 2)) {
    Vec2 c, cx1, cx0, cy1, cy0;
    FlowGradient g;
    unsigned long long evals = 0;
    REQUIRE(jet.velocity_gradient(s.x, s.y, s.t, c, g, evals) == FieldStatus::ok);
    CHECK(evals == 1);
    jet.velocity(s.x + h, s.y, s.t, cx1);
    jet.velocity(s.x - h, s.y, s.t, cx0);
    jet.velocity(s.x, s.y + h, s.t, cy1);
    jet.velocity(s.x, s.y - h, s.t, cy0);
    CHECK(g.u_x == Approx((cx1.x() - cx0.x()) / (2 * h)).margin(1e-6));
    CHECK(g.v_x == Approx((cx1.y() - cx0.y()) / (2 * h)).margin(1e-6));
    CHECK(g.u_y == Approx((cy1.x() - cy0.x()) / (2 * h)).margin(1e-6));
    CHECK(g.v_y == Approx((cy1.y() - cy0.y()) / (2 * h)).margin(1e-6));
    CHECK(std::abs(g.u_x + g.v_y) < 1e-12);
    Vec2 plain;
    jet.velocity(s.x, s.y, s.t, plain);
    CHECK(plain.x() == Approx(c.x()).margin(1e-14));
    CHECK(plain.y() == Approx(c.y()).margin(1e-14));
  }
}

TEST_CASE("the jet's speed bound holds and is tight", "[fields]") {
  const MeanderingJet jet;
  double peak = 0.0;
  for (const auto& s : samples(200000, 3)) {
    Vec2 c;
    jet.velocity(s.x, s.y, s.t, c);
    peak = std::max(peak, c.norm());
  }
  CHECK(peak <= jet.max_speed());
  CHECK(peak > 0.95);
  CHECK(jet.max_speed() < 1.25);
}

TEST_CASE("the jet's time scale is the faster of its two oscillations", "[fields]") {
  const MeanderingJet jet;
  CHECK(jet.time_scale() == Approx(1.0 / 0.4));
  MeanderingJetParams p;
  p.omega = 0.0;
  p.c = 0.0;
  CHECK(std::isinf(MeanderingJet(p).time_scale()));
  p.k = std::nan("");
  CHECK_THROWS_AS(MeanderingJet(p), std::invalid_argument);
}

TEST_CASE("the default gradient is a central difference of the velocity", "[fields]") {
  const QuadraticField f;
  Vec2 c;
  FlowGradient g;
  unsigned long long evals = 0;
  REQUIRE(f.velocity_gradient(1.5, -0.5, 0.0, c, g, evals) == FieldStatus::ok);
  CHECK(evals == 5);
  CHECK(g.u_x == Approx(2 * 1.5 * -0.5).margin(1e-6));
  CHECK(g.u_y == Approx(1.5 * 1.5).margin(1e-6));
  CHECK(g.v_x == Approx(-0.25).margin(1e-6));
  CHECK(g.v_y == Approx(-2 * 1.5 * -0.5).margin(1e-6));
}

TEST_CASE("uniform and linear fields give their closed forms", "[fields]") {
  const UniformField u(Vec2{0.3, -0.1});
  Vec2 c;
  REQUIRE(u.velocity(5, 5, 5, c) == FieldStatus::ok);
  CHECK(c == Vec2(0.3, -0.1));
  CHECK(u.max_speed() == Approx(std::hypot(0.3, 0.1)));

  Eigen::Matrix2d A;
  A << 0.0, 0.2, 0.0, 0.0;  // shear u = 0.2 y
  const LinearField shear(Vec2{0, 0}, A, Vec2{0, 0}, Rect{0, 10, -2, 2});
  REQUIRE(shear.velocity(3, 1.5, 0, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(0.3));
  CHECK(c.y() == 0.0);
  CHECK(shear.max_speed() == Approx(0.4));
  CHECK(shear.velocity(3, 2.5, 0, c) == FieldStatus::outside_space);
  FlowGradient g;
  unsigned long long evals = 0;
  REQUIRE(shear.velocity_gradient(3, 1, 0, c, g, evals) == FieldStatus::ok);
  CHECK(g.u_y == 0.2);
  CHECK_THROWS_AS(UniformField(Vec2{std::nan(""), 0}), std::invalid_argument);
}

TEST_CASE("the uncertainty box has eight distinct corners", "[uncertainty]") {
  ErrorBounds b;
  b.current_u = b.current_v = b.speed = 0.05;
  const UncertaintyModel m(b, {});
  REQUIRE(m.sets().size() == 8);
  CHECK_FALSE(m.is_nominal());
  // Relative: u' = u (1 +- 5 %) for positive u, V' = V (1 +- 5 %).
  double lo = 1e9, hi = -1e9;
  for (const auto& q : m.sets()) {
    const Vec2 c = q.current(Vec2{0.4, -0.2});
    CHECK(std::abs(c.x() - 0.4) == Approx(0.02));
    CHECK(std::abs(c.y() + 0.2) == Approx(0.01));
    lo = std::min(lo, q.speed(0.5));
    hi = std::max(hi, q.speed(0.5));
  }
  CHECK(lo == Approx(0.475));
  CHECK(hi == Approx(0.525));
  CHECK(m.max_speed(0.5) == Approx(0.525));
  CHECK(m.min_speed(0.5) == Approx(0.475));
  CHECK(m.max_current(1.0) == Approx(1.05));
}

TEST_CASE("coinciding parameter sets are evaluated once", "[uncertainty]") {
  CHECK(UncertaintyModel(ErrorBounds{}, {}).is_nominal());
  CHECK(UncertaintyModel(ErrorBounds{}, {}).sets().size() == 1);
  ErrorBounds speed_only;
  speed_only.speed = 0.1;
  CHECK(UncertaintyModel(speed_only, {}).sets().size() == 2);
  ErrorBounds b;
  b.current_u = b.current_v = 0.05;
  b.speed = 0.05;
  CHECK(UncertaintyModel(b, {{0, 0, 0}, {1, 1, 1}}).sets().size() == 9);
}

TEST_CASE("absolute error bounds shift the current by a fixed amount", "[uncertainty]") {
  ErrorBounds b;
  b.current_u = 0.1;
  b.current_v = 0.2;
  b.current_mode = ErrorMode::absolute;
  b.speed = 0.05;
  b.speed_mode = ErrorMode::absolute;
  const UncertaintyModel m(b, {});
  REQUIRE(m.sets().size() == 8);
  for (const auto& q : m.sets()) {
    const Vec2 c = q.current(Vec2{0.0, 0.0});
    CHECK(std::abs(c.x()) == Approx(0.1));
    CHECK(std::abs(c.y()) == Approx(0.2));
    CHECK(std::abs(q.speed(0.3) - 0.3) == Approx(0.05));
  }
  CHECK(m.max_current(1.0) == Approx(1.0 + std::hypot(0.1, 0.2)));
}

TEST_CASE("invalid uncertainty bounds are rejected", "[uncertainty]") {
  ErrorBounds b;
  b.current_u = -0.1;
  CHECK_THROWS_AS(UncertaintyModel(b, {}), std::invalid_argument);
  b = {};
  b.speed = 1.0;
  CHECK_THROWS_AS(UncertaintyModel(b, {}), std::invalid_argument);
  b = {};
  b.current_v = std::nan("");
  CHECK_THROWS_AS(UncertaintyModel(b, {}), std::invalid_argument);
  CHECK_THROWS_AS(UncertaintyModel(ErrorBounds{}, {{1.5, 0, 0}}), std::invalid_argument);
}
