// RandomErrorField (domain/error_field.hpp, docs/error_model.md): the statistics of the random
// error against its documented covariance, its determinism, the speed bound, and the base's
// pass-through.
//
// Statistical checks use one sample per seed (so samples are independent draws from the
// ensemble the covariance describes) and a tolerance of kZ standard errors of the sample mean,
// the standard error estimated from the sample itself. The seeds are fixed, so every check is
// deterministic; kZ = 4 makes a chance failure of a correct implementation about 6e-5 per check.

#include "domain/error_field.hpp"
#include "domain/fields.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

using namespace meander;
using Catch::Contains;

namespace {

constexpr double kZ = 4.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Non-unit scales, so a mix-up of L, T, sigma or of L and L^2 shows.
constexpr double kSigma = 0.37;
constexpr double kL = 3.1;
constexpr double kT = 7.3;

/// Test points from a fixed generator (the standard distributions are implementation-defined).
class Points {
 public:
  explicit Points(std::uint64_t seed) : s_(seed) {}
  double uniform(double lo, double hi) {
    s_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = s_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1p-53);
  }

 private:
  std::uint64_t s_;
};

/// Sample mean and its standard error.
struct Moments {
  double n = 0.0, sum = 0.0, sum2 = 0.0;
  void add(double v) {
    n += 1.0;
    sum += v;
    sum2 += v * v;
  }
  double mean() const { return sum / n; }
  double standard_error() const {
    const double m = mean();
    return std::sqrt((sum2 / n - m * m) / (n - 1.0));
  }
};

void check_mean(const Moments& m, double expected, const std::string& what) {
  INFO(what << ": sample mean " << m.mean() << ", expected " << expected << ", standard error "
            << m.standard_error() << " (" << m.n << " samples)");
  CHECK(std::abs(m.mean() - expected) <= kZ * m.standard_error());
}

ErrorFieldSpec spec(std::uint64_t seed, bool divergence_free = false, int modes = 256) {
  ErrorFieldSpec s;
  s.component_rms = kSigma;
  s.length_scale = kL;
  s.time_scale = kT;
  s.seed = seed;
  s.modes = modes;
  s.divergence_free = divergence_free;
  return s;
}

std::shared_ptr<const CurrentField> still() { return std::make_shared<UniformField>(Vec2(0.0, 0.0)); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// A base with every status, error data, land segments and a depth band:
/// land for x < 0, outside_space for |y| > 10, outside_time for t < 0, c = (0.1 + 0.01 x, -0.2).
class StubField final : public CurrentField {
 public:
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override {
    if (t < 0.0) return FieldStatus::outside_time;
    if (std::abs(y) > 10.0) return FieldStatus::outside_space;
    if (x < 0.0) return FieldStatus::land;
    out = Vec2(0.1 + 0.01 * x, -0.2);
    return FieldStatus::ok;
  }
  FieldStatus velocity_and_error(double x, double y, double t, Vec2& vel,
                                 Vec2& err) const noexcept override {
    const FieldStatus s = velocity(x, y, t, vel);
    if (s == FieldStatus::ok) err = Vec2(0.05, 0.07);
    return s;
  }
  double max_error_speed() const noexcept override { return 0.09; }
  double max_speed() const noexcept override { return 2.0; }
  double time_scale() const noexcept override { return 5.0; }
  bool segment_clear(const Vec2& a, const Vec2& b) const noexcept override {
    return a.x() >= 0.0 && b.x() >= 0.0;
  }
  double gradient_step() const noexcept override { return 0.01; }
  std::string describe() const override { return "stub"; }
  std::optional<DepthBand> depth_band() const noexcept override { return DepthBand{0.0, 15.0}; }
};

/// One sample per seed of e at p, p + L ex, p + L ey, p + L (ex + ey) and (p, t + T).
struct LagSamples {
  Moments u, v, uu, vv, uv;           // zero lag
  Moments uu_x, uu_y, vv_x, vv_y;     // u(p) u(p + L ex) etc.
  Moments uv_x, uv_y, uv_xy;          // u(p) v(p + lag)
  Moments uu_t, vv_t;                 // temporal lag T
};

LagSamples lag_samples(bool divergence_free, int seeds) {
  LagSamples s;
  Points pts(divergence_free ? 77 : 78);
  for (int i = 0; i < seeds; ++i) {
    const RandomErrorField f(still(), spec(1000 + static_cast<std::uint64_t>(i), divergence_free));
    const double x = pts.uniform(-50.0, 50.0), y = pts.uniform(-50.0, 50.0), t = pts.uniform(0.0, 100.0);
    const Vec2 e = f.error_at(x, y, t);
    const Vec2 ex = f.error_at(x + kL, y, t), ey = f.error_at(x, y + kL, t);
    const Vec2 exy = f.error_at(x + kL, y + kL, t), et = f.error_at(x, y, t + kT);
    s.u.add(e.x());
    s.v.add(e.y());
    s.uu.add(e.x() * e.x());
    s.vv.add(e.y() * e.y());
    s.uv.add(e.x() * e.y());
    s.uu_x.add(e.x() * ex.x());
    s.uu_y.add(e.x() * ey.x());
    s.vv_x.add(e.y() * ex.y());
    s.vv_y.add(e.y() * ey.y());
    s.uv_x.add(e.x() * ex.y());
    s.uv_y.add(e.x() * ey.y());
    s.uv_xy.add(e.x() * exy.y());
    s.uu_t.add(e.x() * et.x());
    s.vv_t.add(e.y() * et.y());
  }
  return s;
}

constexpr int kSeeds = 20000;

}  // namespace

TEST_CASE("validate names the bad field and why", "[error_field]") {
  auto with = [](auto change) {
    ErrorFieldSpec s = spec(1);
    change(s);
    return s;
  };
  CHECK_NOTHROW(spec(1).validate());
  CHECK_NOTHROW(with([](ErrorFieldSpec& s) { s.time_scale = kInf; }).validate());  // frozen error
  for (const char* name : {"component_rms", "length_scale", "time_scale"}) {
    auto set = [&](double v) {
      return with([&](ErrorFieldSpec& s) {
        (std::string(name) == "component_rms" ? s.component_rms
         : std::string(name) == "length_scale" ? s.length_scale
                                               : s.time_scale) = v;
      });
    };
    INFO(name);
    CHECK_THROWS_WITH(set(kNaN).validate(), Contains(name) && Contains("NaN"));
    CHECK_THROWS_WITH(set(0.0).validate(), Contains(name) && Contains("> 0"));
    CHECK_THROWS_WITH(set(-1.0).validate(), Contains(name) && Contains("> 0"));
    CHECK_THROWS_WITH(set(-kInf).validate(), Contains(name) && Contains("> 0"));
    CHECK_THROWS_WITH(set(1e-310).validate(), Contains(name) && Contains("reciprocal"));
    if (std::string(name) != "time_scale")
      CHECK_THROWS_WITH(set(kInf).validate(), Contains(name) && Contains("finite"));
  }
  for (int m : {0, 1, -4, 65537, 1 << 30})
    CHECK_THROWS_WITH(with([&](ErrorFieldSpec& s) { s.modes = m; }).validate(), Contains("modes"));
  CHECK_NOTHROW(with([](ErrorFieldSpec& s) { s.modes = 3; }).validate());
  CHECK_THROWS_WITH(spec(1, true, 3).validate(), Contains("modes") && Contains("even"));
  CHECK_THROWS_WITH(RandomErrorField(nullptr, spec(1)), Contains("no base field"));
  CHECK_THROWS_WITH(RandomErrorField(still(), with([](ErrorFieldSpec& s) { s.length_scale = -2; })),
                    Contains("length_scale"));
}

TEST_CASE("independent u and v: mean, rms, spatial and temporal correlation match the covariance",
          "[error_field][statistics]") {
  const LagSamples s = lag_samples(false, kSeeds);
  const double s2 = kSigma * kSigma, rho = std::exp(-0.5);
  check_mean(s.u, 0.0, "mean u");
  check_mean(s.v, 0.0, "mean v");
  check_mean(s.uu, s2, "mean u^2 = sigma^2");
  check_mean(s.vv, s2, "mean v^2 = sigma^2");
  check_mean(s.uv, 0.0, "u v uncorrelated");
  check_mean(s.uu_x, s2 * rho, "u at lag L along x: exp(-1/2)");
  check_mean(s.uu_y, s2 * rho, "u at lag L along y: exp(-1/2)");
  check_mean(s.vv_x, s2 * rho, "v at lag L along x: exp(-1/2)");
  check_mean(s.vv_y, s2 * rho, "v at lag L along y: exp(-1/2)");
  check_mean(s.uv_x, 0.0, "u, v at lag L along x uncorrelated");
  check_mean(s.uv_xy, 0.0, "u, v at lag (L, L) uncorrelated");
  check_mean(s.uu_t, s2 * rho, "u at lag T: exp(-1/2)");
  check_mean(s.vv_t, s2 * rho, "v at lag T: exp(-1/2)");
}

TEST_CASE("divergence-free: rms, longitudinal, transverse, cross and temporal correlations",
          "[error_field][statistics]") {
  const LagSamples s = lag_samples(true, kSeeds);
  const double s2 = kSigma * kSigma, rho = std::exp(-0.5);
  check_mean(s.u, 0.0, "mean u");
  check_mean(s.v, 0.0, "mean v");
  check_mean(s.uu, s2, "mean u^2 = sigma^2");
  check_mean(s.vv, s2, "mean v^2 = sigma^2");
  check_mean(s.uv, 0.0, "u v uncorrelated at zero lag");
  check_mean(s.uu_x, s2 * rho, "longitudinal: u at lag L along x, (1 - 0) exp(-1/2)");
  check_mean(s.vv_y, s2 * rho, "longitudinal: v at lag L along y");
  check_mean(s.uu_y, 0.0, "transverse: u at lag L along y, (1 - 1) exp(-1/2) = 0");
  check_mean(s.vv_x, 0.0, "transverse: v at lag L along x");
  check_mean(s.uv_x, 0.0, "u, v at lag (L, 0): dx dy = 0");
  check_mean(s.uv_xy, s2 * std::exp(-1.0), "u, v at lag (L, L): (L L / L^2) exp(-1)");
  check_mean(s.uu_t, s2 * rho, "u at lag T: exp(-1/2)");
  check_mean(s.vv_t, s2 * rho, "v at lag T: exp(-1/2)");
}

TEST_CASE("every realisation has mean square sigma^2 per component and uncorrelated u, v",
          "[error_field]") {
  for (bool df : {false, true})
    for (std::uint64_t seed : {1u, 2u, 3u, 12345u}) {
      const RandomErrorField f(still(), spec(seed, df));
      double uu = 0.0, vv = 0.0, uv = 0.0;
      const auto modes = f.modes();
      CHECK(modes.size() == (df ? 256u : 512u));
      for (const ErrorFieldMode& m : modes) {
        // space-time mean of (A cos(...))^2 is A^2 / 2; distinct modes average to 0
        uu += 0.5 * m.amplitude.x() * m.amplitude.x();
        vv += 0.5 * m.amplitude.y() * m.amplitude.y();
        uv += 0.5 * m.amplitude.x() * m.amplitude.y();
        if (df) CHECK(std::abs(m.amplitude.dot(m.k)) <= 1e-14 * m.amplitude.norm() * m.k.norm());
        CHECK(m.phase > 0.0);
        CHECK(m.phase < 2.0 * kPi);
      }
      INFO("divergence_free " << df << " seed " << seed);
      CHECK(uu == Approx(kSigma * kSigma).epsilon(1e-12));
      CHECK(vv == Approx(kSigma * kSigma).epsilon(1e-12));
      CHECK(std::abs(uv) <= 1e-12 * kSigma * kSigma);
    }
}

TEST_CASE("e is the documented sum of its modes, whatever the padding", "[error_field]") {
  // Reference: sum_i A_i cos(k_i . p - omega_i t + phi_i) with std::cos, for mode counts whose
  // cosines are not a multiple of the kernel's 4 lanes (6 and 2) and the default.
  struct Case {
    int modes;
    bool df;
  };
  Points pts(13);
  for (const Case c : {Case{3, false}, Case{2, true}, Case{6, true}, Case{256, false}, Case{256, true}}) {
    const RandomErrorField f(still(), spec(8, c.df, c.modes));
    const auto modes = f.modes();
    CHECK(modes.size() == static_cast<std::size_t>(c.df ? c.modes : 2 * c.modes));
    double sum_a = 0.0;
    for (const auto& m : modes) sum_a += m.amplitude.norm();
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const double x = pts.uniform(-40, 40), y = pts.uniform(-40, 40), t = pts.uniform(0, 90);
      Vec2 ref = Vec2::Zero();
      for (const auto& m : modes) ref += m.amplitude * std::cos(m.k.x() * x + m.k.y() * y - m.omega * t + m.phase);
      worst = std::max(worst, (f.error_at(x, y, t) - ref).norm());
    }
    INFO(c.modes << " modes, divergence_free " << c.df << ": max |e - reference| " << worst);
    CHECK(worst <= 1e-13 * sum_a);
  }
}

TEST_CASE("the divergence-free variant has zero divergence; the independent one does not",
          "[error_field]") {
  const double h = 1e-4 * kL;
  Points pts(5);
  for (bool df : {true, false}) {
    Moments div_fd;
    double worst = 0.0, worst_grad = 0.0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const RandomErrorField f(still(), spec(seed, df));
      for (int i = 0; i < 100; ++i) {
        const double x = pts.uniform(-30, 30), y = pts.uniform(-30, 30), t = pts.uniform(0, 50);
        const Vec2 xp = f.error_at(x + h, y, t), xm = f.error_at(x - h, y, t);
        const Vec2 yp = f.error_at(x, y + h, t), ym = f.error_at(x, y - h, t);
        const double ux = (xp.x() - xm.x()) / (2 * h), vx = (xp.y() - xm.y()) / (2 * h);
        const double uy = (yp.x() - ym.x()) / (2 * h), vy = (yp.y() - ym.y()) / (2 * h);
        div_fd.add((ux + vy) * (ux + vy));
        worst = std::max(worst, std::abs(ux + vy));
        // the analytic gradient agrees with the differences, and e with error_at bit for bit
        Vec2 e;
        FlowGradient g;
        f.error_gradient(x, y, t, e, g);
        const Vec2 e0 = f.error_at(x, y, t);
        CHECK((same_bits(e.x(), e0.x()) && same_bits(e.y(), e0.y())));
        const double diffs[] = {g.u_x - ux, g.u_y - uy, g.v_x - vx, g.v_y - vy};
        for (double d : diffs) worst_grad = std::max(worst_grad, std::abs(d));
        if (df) CHECK(std::abs(g.u_x + g.v_y) <= 1e-12 * kSigma / kL);
      }
    }
    INFO("divergence_free " << df << ": max |div| " << worst << ", rms " << std::sqrt(div_fd.mean())
                            << " (sigma/L = " << kSigma / kL << "), max |grad - fd| " << worst_grad);
    CHECK(worst_grad <= 1e-6 * kSigma / kL);
    if (df)
      CHECK(worst <= 1e-6 * kSigma / kL);
    else  // E (u_x + v_y)^2 = 2 sigma^2 / L^2 for independent components
      CHECK(std::sqrt(div_fd.mean()) > 0.5 * kSigma / kL);
  }
}

TEST_CASE("same spec, same field bit for bit; another seed, another field", "[error_field]") {
  for (bool df : {false, true}) {
    const RandomErrorField a(still(), spec(42, df)), b(still(), spec(42, df)), c(still(), spec(43, df));
    Points pts(9);
    int differ = 0;
    for (int i = 0; i < 1000; ++i) {
      const double x = pts.uniform(-100, 100), y = pts.uniform(-100, 100), t = pts.uniform(0, 100);
      const Vec2 ea = a.error_at(x, y, t), eb = b.error_at(x, y, t), ec = c.error_at(x, y, t);
      CHECK((same_bits(ea.x(), eb.x()) && same_bits(ea.y(), eb.y())));
      Vec2 va, vb;
      REQUIRE(a.velocity(x, y, t, va) == FieldStatus::ok);
      REQUIRE(b.velocity(x, y, t, vb) == FieldStatus::ok);
      CHECK((same_bits(va.x(), vb.x()) && same_bits(va.y(), vb.y())));
      if (ea.x() != ec.x() && ea.y() != ec.y()) ++differ;
    }
    CHECK(differ == 1000);
    CHECK(a.error_speed_bound() == b.error_speed_bound());
  }
}

TEST_CASE("the realisation is pinned: these values on every platform", "[error_field]") {
  // If this fails on a platform, the cross-machine promise is broken there (docs/error_model.md:
  // fused multiply-adds); if it fails after a change of the generator, every recorded
  // evaluation changes with it: change the values deliberately, with a note.
  const RandomErrorField ind(still(), spec(42, false)), df(still(), spec(42, true));
  const Vec2 a = ind.error_at(1.5, -2.25, 3.0), b = ind.error_at(-40.0, 17.0, 90.0);
  const Vec2 c = df.error_at(1.5, -2.25, 3.0), d = df.error_at(-40.0, 17.0, 90.0);
  const double got[] = {a.x(), a.y(), b.x(), b.y(), c.x(), c.y(), d.x(), d.y()};
  const double want[] = {0x1.7ade1df2ef87bp-1, 0x1.3af346dbb00fep-2, 0x1.20567d14a559p-4,  -0x1.35dd321dd88ecp-5,
                         0x1.68717db4eb9cp-6, -0x1.84245d0c0d1fep-3, 0x1.4dd477a9b26c3p-1, 0x1.0e0768513c9bcp-1};
  for (int i = 0; i < 8; ++i) {
    INFO(i << ": got " << std::hexfloat << got[i] << ", want " << want[i]);
    CHECK(same_bits(got[i], want[i]));
  }
}

TEST_CASE("sigma, L and T only scale the realisation of a seed", "[error_field]") {
  // e for (2 sigma, 2 L, 2 T) at (2x, 2y, 2t) is exactly 2 e(x, y, t): every scaling by 2 is
  // exact, so a sweep of error levels with one seed compares like with like.
  for (bool df : {false, true}) {
    ErrorFieldSpec s2 = spec(7, df);
    s2.component_rms *= 2;
    s2.length_scale *= 2;
    s2.time_scale *= 2;
    const RandomErrorField f(still(), spec(7, df)), g(still(), s2);
    Points pts(11);
    for (int i = 0; i < 200; ++i) {
      const double x = pts.uniform(-50, 50), y = pts.uniform(-50, 50), t = pts.uniform(0, 99);
      const Vec2 e = f.error_at(x, y, t), e2 = g.error_at(2 * x, 2 * y, 2 * t);
      CHECK((same_bits(e2.x(), 2 * e.x()) && same_bits(e2.y(), 2 * e.y())));
    }
  }
}

TEST_CASE("the base's statuses, error, clearance and depth band pass through", "[error_field]") {
  const auto base = std::make_shared<StubField>();
  ErrorFieldSpec s = spec(9);
  s.time_scale = 3.0;
  const RandomErrorField f(base, s);
  Points pts(3);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    const double x = pts.uniform(-5, 5), y = pts.uniform(-12, 12), t = pts.uniform(-2, 8);
    Vec2 cb(kNaN, kNaN), out(123.0, 456.0), vel(123.0, 456.0), err(7.0, 8.0), eb;
    const FieldStatus sb = base->velocity(x, y, t, cb);
    const FieldStatus sf = f.velocity(x, y, t, out);
    CHECK(sf == sb);
    CHECK(f.velocity_and_error(x, y, t, vel, err) == sb);
    ++counts[static_cast<int>(sb)];
    if (sb == FieldStatus::ok) {
      const Vec2 e = f.error_at(x, y, t);
      CHECK((same_bits(out.x(), cb.x() + e.x()) && same_bits(out.y(), cb.y() + e.y())));
      CHECK(vel == out);
      base->velocity_and_error(x, y, t, cb, eb);
      CHECK(err == eb);  // the forecast's error estimate, not sigma
    } else {
      CHECK(out == Vec2(123.0, 456.0));  // not written
      CHECK(vel == Vec2(123.0, 456.0));
      CHECK(err == Vec2(7.0, 8.0));
    }
  }
  for (int c : counts) CHECK(c > 50);  // every status was met
  CHECK(f.max_error_speed() == 0.09);
  CHECK(f.segment_clear(Vec2(1, 0), Vec2(2, 1)));
  CHECK_FALSE(f.segment_clear(Vec2(1, 0), Vec2(-2, 1)));
  CHECK(f.depth_band().has_value());
  CHECK(f.depth_band()->bottom_m == 15.0);
  CHECK(f.gradient_step() == 0.01);
  CHECK(f.time_scale() == 3.0);  // min(5, T = 3)
  CHECK(RandomErrorField(base, spec(9)).time_scale() == 5.0);  // min(5, T = 7.3)
  CHECK(f.max_speed() == 2.0 + f.error_speed_bound());
  CHECK(f.describe() ==
        "stub + random error (sigma=0.37 per component, L=3.1, T=3, seed 9, 256 modes, independent u and v)");
  CHECK(RandomErrorField(base, spec(9, true)).describe() ==
        "stub + random error (sigma=0.37 per component, L=3.1, T=7.3, seed 9, 256 modes, divergence-free)");
  CHECK_FALSE(RandomErrorField(still(), spec(1)).depth_band().has_value());
}

TEST_CASE("beyond the error's coverage: outside_space, outside_time, NaN error", "[error_field]") {
  const RandomErrorField f(still(), spec(4));
  CHECK(f.coverage_x() > 5e4 * kL);
  CHECK(f.coverage_y() > 5e4 * kL);
  CHECK(f.coverage_t() > 5e4 * kT);
  Vec2 out(1.0, 2.0);
  CHECK(f.velocity(1.01 * f.coverage_x(), 0, 0, out) == FieldStatus::outside_space);
  CHECK(f.velocity(0, -1.01 * f.coverage_y(), 0, out) == FieldStatus::outside_space);
  CHECK(f.velocity(0, 0, 1.01 * f.coverage_t(), out) == FieldStatus::outside_time);
  CHECK(f.velocity(kNaN, 0, 0, out) == FieldStatus::outside_space);
  CHECK(f.velocity(0, 0, kNaN, out) == FieldStatus::outside_time);
  CHECK(out == Vec2(1.0, 2.0));
  CHECK(std::isnan(f.error_at(0, 0, 1.01 * f.coverage_t()).x()));
  CHECK(f.velocity(0.99 * f.coverage_x(), 0.99 * f.coverage_y(), 0.99 * f.coverage_t(), out) ==
        FieldStatus::ok);
  CHECK(out.allFinite());
  // A frozen error (T = inf) has no time limit and never changes.
  ErrorFieldSpec frozen = spec(4);
  frozen.time_scale = kInf;
  const RandomErrorField g(still(), frozen);
  CHECK(g.coverage_t() == kInf);
  CHECK(g.time_scale() == kInf);
  CHECK(g.error_at(1, 2, 0) == g.error_at(1, 2, 1e300));
}

TEST_CASE("max_speed bounds |c| at every sample; the error bound is the zonotope's", "[error_field]") {
  const auto jet = std::make_shared<MeanderingJet>();
  Points pts(21);
  for (bool df : {false, true}) {
    double seen = 0.0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const RandomErrorField f(jet, spec(seed, df, seed % 2 ? 256 : 64));
      const double eb = f.error_speed_bound();
      double worst_speed = 0.0, worst_error = 0.0;
      for (int i = 0; i < 5000; ++i) {
        const double x = pts.uniform(-20, 20), y = pts.uniform(-20, 20), t = pts.uniform(0, 100);
        Vec2 c;
        REQUIRE(f.velocity(x, y, t, c) == FieldStatus::ok);
        worst_speed = std::max(worst_speed, c.norm() / f.max_speed());
        const double e = f.error_at(x, y, t).norm();
        worst_error = std::max(worst_error, e / eb);
        seen = std::max(seen, e / kSigma);
      }
      CHECK(worst_speed <= 1.0);
      CHECK(worst_error <= 1.0);
      // The bound is max over directions d of sum |A_i . d| (the zonotope's largest vertex):
      // brute force over M directions is below it by at most sum |A_i| (pi / M) / 2.
      const auto modes = f.modes();
      double sum_a = 0.0;
      for (const auto& m : modes) sum_a += m.amplitude.norm();
      const int M = 4000;
      double brute = 0.0;
      for (int j = 0; j < M; ++j) {
        const double a = kPi * j / M;
        const Vec2 d(std::cos(a), std::sin(a));
        double s = 0.0;
        for (const auto& m : modes) s += std::abs(m.amplitude.dot(d));
        brute = std::max(brute, s);
      }
      INFO("divergence_free " << df << " seed " << seed << ": bound " << eb << ", brute " << brute
                              << ", sum |A| " << sum_a);
      CHECK(eb >= brute);
      CHECK(eb <= brute + sum_a * (kPi / M) / 2 + 2e-9 * sum_a);
      const double n = static_cast<double>(f.spec().modes);
      if (!df) CHECK(eb == Approx(2.0 * kSigma * std::sqrt(n)).epsilon(2e-9));
      if (df) CHECK(eb < 0.7 * 2.0 * kSigma * std::sqrt(n));  // about 2/pi of sum |A|
    }
    std::cout << (df ? "divergence-free" : "independent") << ": largest |e| / sigma seen in 5e4 samples "
              << seen << '\n';
  }
}

TEST_CASE("velocity_gradient is the base's plus the error's", "[error_field]") {
  const auto jet = std::make_shared<MeanderingJet>();
  const RandomErrorField f(jet, spec(3, true));
  Points pts(31);
  for (int i = 0; i < 200; ++i) {
    const double x = pts.uniform(0, 10), y = pts.uniform(-4, 4), t = pts.uniform(0, 40);
    Vec2 v, vb, ve, c;
    FlowGradient g, gb, ge;
    unsigned long long n = 0, nb = 0;
    REQUIRE(f.velocity_gradient(x, y, t, v, g, n) == FieldStatus::ok);
    REQUIRE(jet->velocity_gradient(x, y, t, vb, gb, nb) == FieldStatus::ok);
    f.error_gradient(x, y, t, ve, ge);
    CHECK(v == Vec2(vb.x() + ve.x(), vb.y() + ve.y()));
    // the jet's gradient path computes its velocity in another order than velocity(): equal
    // to rounding only
    REQUIRE(f.velocity(x, y, t, c) == FieldStatus::ok);
    CHECK((v - c).norm() <= 1e-15);
    CHECK(n == nb);
    CHECK(g.u_x == gb.u_x + ge.u_x);
    CHECK(g.u_y == gb.u_y + ge.u_y);
    CHECK(g.v_x == gb.v_x + ge.v_x);
    CHECK(g.v_y == gb.v_y + ge.v_y);
  }
}

TEST_CASE("dive profiles share one realisation or get independent ones", "[error_field]") {
  const auto stub = std::make_shared<StubField>();
  std::vector<std::shared_ptr<const CurrentField>> profiles = {still(), stub, still()};
  const auto same = with_random_error(profiles, spec(5), ProfileErrors::same);
  const auto indep = with_random_error(profiles, spec(5), ProfileErrors::independent);
  REQUIRE(same.size() == 3);
  REQUIRE(indep.size() == 3);
  auto err = [](const std::shared_ptr<const CurrentField>& f, double x) {
    return dynamic_cast<const RandomErrorField&>(*f).error_at(x, 1.0, 2.0);
  };
  const RandomErrorField ref(still(), spec(5));
  for (double x : {0.5, 3.0, 9.0}) {
    CHECK(err(same[0], x) == ref.error_at(x, 1.0, 2.0));
    CHECK(err(same[1], x) == err(same[0], x));
    CHECK(err(same[2], x) == err(same[0], x));
    CHECK(err(indep[0], x) == ref.error_at(x, 1.0, 2.0));
    CHECK(err(indep[1], x) != err(indep[0], x));
    CHECK(err(indep[2], x) != err(indep[1], x));
  }
  CHECK(dynamic_cast<const RandomErrorField&>(*indep[2]).spec().seed == error_seed_for_profile(5, 2));
  CHECK(error_seed_for_profile(5, 0) == 5u);
  CHECK(error_seed_for_profile(5, 1) != error_seed_for_profile(5, 2));
  CHECK(same[1]->depth_band()->bottom_m == 15.0);
  profiles[1] = nullptr;
  CHECK_THROWS_WITH(with_random_error(profiles, spec(5), ProfileErrors::same), Contains("profile 1"));
}

TEST_CASE("the deterministic cosine and logarithm are accurate", "[error_field]") {
  Points pts(17);
  double worst_cos = 0.0, worst_log = 0.0, largest = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double mag = std::pow(10.0, pts.uniform(-3.0, 6.2));  // up to 1.6e6
    const double a = pts.uniform(-1.0, 1.0) * mag;
    const double c = error_field_detail::deterministic_cos(a);
    largest = std::max(largest, std::abs(c));
    worst_cos = std::max(worst_cos, std::abs(c - std::cos(a)));
    const double x = std::pow(10.0, pts.uniform(-300.0, 300.0));
    worst_log = std::max(worst_log, std::abs(error_field_detail::deterministic_log(x) / std::log(x) - 1.0));
  }
  INFO("max |cos error| " << worst_cos << ", max relative log error " << worst_log);
  CHECK(largest <= 1.0);  // the speed bound relies on |cos| <= 1
  CHECK(worst_cos <= 3e-16);
  CHECK(worst_log <= 7e-16);  // 3 ulp
  CHECK(error_field_detail::deterministic_log(1.0) == 0.0);
}

TEST_CASE("cost of velocity() (measurement, not a test)", "[.benchmark]") {
  // Wall time and this process's CPU time (less sensitive to other load on the machine) per
  // velocity() over a uniform base (its own cost is a few ns), at points along a line.
  const auto base = still();
  for (bool df : {false, true}) {
    const RandomErrorField f(base, spec(1, df));
    const int calls = 200000;
    Vec2 c, sum = Vec2::Zero();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < calls; ++i) {
      f.velocity(0.001 * i, 5.0 - 0.0007 * i, 0.01 * i, c);
      sum += c;
    }
    const std::clock_t c1 = std::clock();
    const auto t1 = std::chrono::steady_clock::now();
    std::cout << (df ? "divergence-free" : "independent") << ", N = 256 ("
              << f.modes().size() << " cosines): "
              << std::chrono::duration<double, std::nano>(t1 - t0).count() / calls << " ns wall, "
              << 1e9 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC / calls
              << " ns CPU per velocity() (" << calls << " calls, checksum " << sum.sum() << ")\n";
  }
}
