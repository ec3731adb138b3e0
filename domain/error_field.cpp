// The random error field of a truth model (see error_field.hpp and docs/error_model.md).
//
// Determinism: nothing here calls libm's transcendental functions or the standard library's
// distributions. The modes are drawn with splitmix64, Marsaglia's polar method and the
// logarithm below; e is summed with the cosine below, in a fixed order. Only IEEE + - * / and
// sqrt (correctly rounded everywhere) and exact operations (frexp, integer arithmetic) are used.

#include "error_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace meander {

namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;  // splitmix64's increment
constexpr int kMaxModes = 65536;
constexpr std::size_t kLanes = 4;  // modes are padded to a multiple of this
/// Each of |kx x|, |ky y|, |omega t| stays within this inside the coverage, so a phase stays
/// below 1e6 rad: the argument reduction below is exact-to-rounding there (n < 2^20).
constexpr double kPhaseBudget = 3e5;
/// Relative margin of the speed bound over the zonotope vertex (rounding of the vertex walk
/// and of the sum of up to 2 * 65536 terms, each below 1.5e-11 of the amplitude sum).
constexpr double kBoundMargin = 1e-9;

// --- deterministic elementary functions ------------------------------------------------------

// Cody-Waite reduction by pi/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_2t): the first two
// have 33 significant bits, so n * part is exact for |n| < 2^20.
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_2t = 2.02226624879595063154e-21;
constexpr double kRoundShift = 6755399441055744.0;  // 1.5 * 2^52: (a + s) - s rounds a to an integer
// fdlibm's minimax kernels on [-pi/4, pi/4] (k_sin.c, k_cos.c; |error| < 2^-58).
constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                 kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                 kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                 kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                 kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;

/// a = n pi/2 + r, |r| <= pi/4 (plus rounding); returns n mod 4. |a| < 1.6e6.
inline unsigned reduce(double a, double& r) noexcept {
  const double big = a * kTwoOverPi + kRoundShift;
  const double fn = big - kRoundShift;
  std::uint64_t bits;
  std::memcpy(&bits, &big, sizeof bits);  // the mantissa of big holds 2^51 + n
  r = ((a - fn * kPio2_1) - fn * kPio2_2) - fn * kPio2_2t;
  return static_cast<unsigned>(bits & 3u);
}
inline double kernel_sin(double r, double z) noexcept {
  return r + r * z * (kS1 + z * (kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)))));
}
inline double kernel_cos(double z) noexcept {
  return (1.0 - 0.5 * z) + z * z * (kC1 + z * (kC2 + z * (kC3 + z * (kC4 + z * (kC5 + z * kC6)))));
}
inline double det_cos(double a) noexcept {
  double r;
  const unsigned q = reduce(a, r);
  const double z = r * r;
  const double s = kernel_sin(r, z), c = kernel_cos(z);
  const double m = (q & 1u) ? s : c;
  return ((q + 1u) & 2u) ? -m : m;  // q = 1, 2: negative
}
inline void det_sincos(double a, double& sn, double& cs) noexcept {
  double r;
  const unsigned q = reduce(a, r);
  const double z = r * r;
  const double s = kernel_sin(r, z), c = kernel_cos(z);
  const double sm = (q & 1u) ? c : s, cm = (q & 1u) ? s : c;
  sn = (q & 2u) ? -sm : sm;            // q = 2, 3: negative
  cs = ((q + 1u) & 2u) ? -cm : cm;     // q = 1, 2: negative
}

/// ln x for finite x > 0: x = 2^e m, m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s), s = (m-1)/(m+1),
/// |s| <= 0.172, summed to s^23 (truncation below 1e-17 relative).
double det_log(double x) noexcept {
  int e = 0;
  double m = std::frexp(x, &e);  // exact, m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double z = s * s;
  double p = 1.0 / 23.0;
  for (int k = 21; k >= 1; k -= 2) p = p * z + 1.0 / k;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (de * kLn2Lo + 2.0 * s * p);
}

// --- the random stream -----------------------------------------------------------------------

/// splitmix64's output function.
std::uint64_t mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// splitmix64 started at mix64(seed), with exact uniform doubles and polar-method normals.
class Stream {
 public:
  explicit Stream(std::uint64_t seed) noexcept : state_(mix64(seed)) {}
  std::uint64_t next() noexcept {
    state_ += kGamma;
    return mix64(state_);
  }
  /// In (0, 1): (j + 1/2) 2^-53 for the top 53 bits j.
  double uniform_open() noexcept { return (static_cast<double>(next() >> 11) + 0.5) * 0x1p-53; }
  /// In [-1, 1): j 2^-52 - 1 (exact).
  double uniform_pm1() noexcept { return static_cast<double>(next() >> 11) * 0x1p-52 - 1.0; }
  /// Standard normal, Marsaglia's polar method; the pair's second value is used next.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = uniform_pm1();
      v = uniform_pm1();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * det_log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// --- summation -------------------------------------------------------------------------------

struct ModeArrays {
  const double* kx;
  const double* ky;
  const double* om;
  const double* ph;
  const double* ax;
  const double* ay;
  std::size_t n;  // a multiple of kLanes
};

inline double phase(const ModeArrays& m, std::size_t i, double x, double y, double t) noexcept {
  return ((m.kx[i] * x + m.ky[i] * y) - m.om[i] * t) + m.ph[i];
}

/// e at (x, y, t): four interleaved partial sums (for instruction-level parallelism), added in
/// a fixed order.
inline void sum_error(const ModeArrays& m, double x, double y, double t, double& eu,
                      double& ev) noexcept {
  double su[kLanes] = {0.0, 0.0, 0.0, 0.0}, sv[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < m.n; i += kLanes) {
    for (std::size_t l = 0; l < kLanes; ++l) {
      const double c = det_cos(phase(m, i + l, x, y, t));
      su[l] += m.ax[i + l] * c;
      sv[l] += m.ay[i + l] * c;
    }
  }
  eu = (su[0] + su[1]) + (su[2] + su[3]);
  ev = (sv[0] + sv[1]) + (sv[2] + sv[3]);
}

/// e (bit-identical to sum_error) and its gradient.
void sum_error_gradient(const ModeArrays& m, double x, double y, double t, double& eu, double& ev,
                        FlowGradient& g) noexcept {
  double su[kLanes] = {0.0, 0.0, 0.0, 0.0}, sv[kLanes] = {0.0, 0.0, 0.0, 0.0};
  double ux = 0.0, uy = 0.0, vx = 0.0, vy = 0.0;
  for (std::size_t i = 0; i < m.n; i += kLanes) {
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t j = i + l;
      double s, c;
      det_sincos(phase(m, j, x, y, t), s, c);
      su[l] += m.ax[j] * c;
      sv[l] += m.ay[j] * c;
      // d/dx A cos(k.p - w t + phi) = -A kx sin(...)
      ux -= m.ax[j] * m.kx[j] * s;
      uy -= m.ax[j] * m.ky[j] * s;
      vx -= m.ay[j] * m.kx[j] * s;
      vy -= m.ay[j] * m.ky[j] * s;
    }
  }
  eu = (su[0] + su[1]) + (su[2] + su[3]);
  ev = (sv[0] + sv[1]) + (sv[2] + sv[3]);
  g = FlowGradient{ux, uy, vx, vy};
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

std::string number(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << v;
  return s.str();
}

/// A positive scale: names the field and says why it is rejected.
void require_scale(double v, const char* name, bool allow_inf) {
  const std::string head = std::string("error field: ") + name;
  require(!std::isnan(v), head + " is NaN");
  require(v > 0.0, head + " must be > 0, got " + number(v));
  require(allow_inf || std::isfinite(v), head + " must be finite, got " + number(v));
  require(std::isfinite(1.0 / v), head + " is too small (its reciprocal overflows), got " + number(v));
}

/// max |sum s_i g_i| over s_i in [-1, 1]: the largest vertex of the zonotope sum [-g_i, g_i].
/// Generators turned into the half-plane of angles [0, pi) and sorted by angle; the vertices
/// are -S + 2 (g_1 + ... + g_k), k = 0..n (and their negatives, of equal norm).
double zonotope_max_norm(std::vector<Vec2> g) {
  for (Vec2& v : g)
    if (v.y() < 0.0 || (v.y() == 0.0 && v.x() < 0.0)) v = -v;
  g.erase(std::remove_if(g.begin(), g.end(), [](const Vec2& v) { return v.x() == 0.0 && v.y() == 0.0; }),
          g.end());
  // Pseudo-angle -x / (|x| + y): increasing in the angle over [0, pi), no libm. Ties broken by
  // the components, a total order of values, so any sort gives the same sequence.
  auto key = [](const Vec2& v) {
    return std::make_tuple(-v.x() / (std::abs(v.x()) + v.y()), v.x(), v.y());
  };
  std::sort(g.begin(), g.end(), [&](const Vec2& a, const Vec2& b) { return key(a) < key(b); });
  Vec2 vert = Vec2::Zero();
  for (const Vec2& v : g) vert -= v;
  double best = vert.norm();
  for (const Vec2& v : g) {
    vert += 2.0 * v;
    best = std::max(best, vert.norm());
  }
  return best;
}

}  // namespace

namespace error_field_detail {
double deterministic_cos(double a) noexcept { return det_cos(a); }
double deterministic_log(double x) noexcept { return det_log(x); }
}  // namespace error_field_detail

// ---------------------------------------------------------------------------------------------

void ErrorFieldSpec::validate() const {
  require_scale(component_rms, "component_rms", false);
  require_scale(length_scale, "length_scale", false);
  require_scale(time_scale, "time_scale", true);
  require(modes >= 2 && modes <= kMaxModes,
          "error field: modes must be in [2, " + std::to_string(kMaxModes) + "], got " +
              std::to_string(modes));
  require(!divergence_free || modes % 2 == 0,
          "error field: modes must be even when divergence_free (directions come in "
          "perpendicular pairs), got " + std::to_string(modes));
}

RandomErrorField::RandomErrorField(std::shared_ptr<const CurrentField> base, const ErrorFieldSpec& spec)
    : base_(std::move(base)), spec_(spec) {
  require(base_ != nullptr, "error field: no base field");
  spec_.validate();
  const std::size_t n = static_cast<std::size_t>(spec_.modes);
  const double L = spec_.length_scale, T = spec_.time_scale, sigma = spec_.component_rms;
  count_ = spec_.divergence_free ? n : 2 * n;
  const std::size_t padded = (count_ + kLanes - 1) / kLanes * kLanes;
  for (auto* v : {&kx_, &ky_, &om_, &ph_, &ax_, &ay_}) v->reserve(padded);
  auto add = [&](double kx, double ky, double om, double ph, double ax, double ay) {
    kx_.push_back(kx);
    ky_.push_back(ky);
    om_.push_back(om);
    ph_.push_back(ph);
    ax_.push_back(ax);
    ay_.push_back(ay);
  };

  Stream rng(spec_.seed);
  if (!spec_.divergence_free) {
    // Per component: N modes, k ~ N(0, I / L^2), omega ~ N(0, 1 / T^2), amplitude sigma sqrt(2/N).
    const double a = sigma * std::sqrt(2.0 / static_cast<double>(n));
    for (int comp = 0; comp < 2; ++comp)
      for (std::size_t i = 0; i < n; ++i) {
        const double kx = rng.normal() / L;
        const double ky = rng.normal() / L;
        const double om = rng.normal() / T;
        const double ph = kTwoPi * rng.uniform_open();
        add(kx, ky, om, ph, comp == 0 ? a : 0.0, comp == 0 ? 0.0 : a);
      }
  } else {
    // psi's spectrum S(k) ~ exp(-|k|^2 L^2 / 2) weighted by |k|^2 (the velocity's): |k|^2 L^2 / 2
    // ~ Gamma(2, 1), direction uniform, drawn as pairs (n, n turned 90 degrees); amplitude
    // 2 sigma / sqrt(N) perpendicular to k.
    const double a = 2.0 * sigma / std::sqrt(static_cast<double>(n));
    for (std::size_t j = 0; j < n / 2; ++j) {
      double u, v, s;
      do {
        u = rng.uniform_pm1();
        v = rng.uniform_pm1();
        s = u * u + v * v;
      } while (s > 1.0 || s < 1e-6);
      const double inv = 1.0 / std::sqrt(s);
      const Vec2 dir0(u * inv, v * inv);
      for (const Vec2& d : {dir0, Vec2(-dir0.y(), dir0.x())}) {
        const double g2 = -(det_log(rng.uniform_open()) + det_log(rng.uniform_open()));
        const double kmag = std::sqrt(2.0 * g2) / L;
        const double om = rng.normal() / T;
        const double ph = kTwoPi * rng.uniform_open();
        add(kmag * d.x(), kmag * d.y(), om, ph, -a * d.y(), a * d.x());
      }
    }
  }
  while (kx_.size() < padded) add(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);  // contributes exactly 0

  std::vector<Vec2> amps;
  amps.reserve(count_);
  double amp_sum = 0.0, kx_max = 0.0, ky_max = 0.0, om_max = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    amps.emplace_back(ax_[i], ay_[i]);
    amp_sum += amps.back().norm();
    kx_max = std::max(kx_max, std::abs(kx_[i]));
    ky_max = std::max(ky_max, std::abs(ky_[i]));
    om_max = std::max(om_max, std::abs(om_[i]));
  }
  error_bound_ = zonotope_max_norm(std::move(amps)) + kBoundMargin * amp_sum;
  max_speed_ = base_->max_speed() + error_bound_;
  const double inf = std::numeric_limits<double>::infinity();
  x_limit_ = kx_max > 0.0 ? kPhaseBudget / kx_max : inf;
  y_limit_ = ky_max > 0.0 ? kPhaseBudget / ky_max : inf;
  t_limit_ = om_max > 0.0 ? kPhaseBudget / om_max : inf;
}

Vec2 RandomErrorField::error_at(double x, double y, double t) const noexcept {
  if (!(std::abs(x) <= x_limit_ && std::abs(y) <= y_limit_ && std::abs(t) <= t_limit_)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return Vec2(nan, nan);
  }
  double eu, ev;
  sum_error(ModeArrays{kx_.data(), ky_.data(), om_.data(), ph_.data(), ax_.data(), ay_.data(), kx_.size()},
            x, y, t, eu, ev);
  return Vec2(eu, ev);
}

void RandomErrorField::error_gradient(double x, double y, double t, Vec2& e,
                                      FlowGradient& grad) const noexcept {
  if (!(std::abs(x) <= x_limit_ && std::abs(y) <= y_limit_ && std::abs(t) <= t_limit_)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    e = Vec2(nan, nan);
    grad = FlowGradient{nan, nan, nan, nan};
    return;
  }
  double eu, ev;
  sum_error_gradient(
      ModeArrays{kx_.data(), ky_.data(), om_.data(), ph_.data(), ax_.data(), ay_.data(), kx_.size()}, x,
      y, t, eu, ev, grad);
  e = Vec2(eu, ev);
}

namespace {
/// The status beyond the error's coverage (ok inside).
inline FieldStatus coverage_status(double x, double y, double t, double xl, double yl, double tl) noexcept {
  if (!(std::abs(x) <= xl && std::abs(y) <= yl)) return FieldStatus::outside_space;
  if (!(std::abs(t) <= tl)) return FieldStatus::outside_time;
  return FieldStatus::ok;
}
}  // namespace

FieldStatus RandomErrorField::velocity(double x, double y, double t, Vec2& out) const noexcept {
  Vec2 c;
  const FieldStatus s = base_->velocity(x, y, t, c);
  if (s != FieldStatus::ok) return s;
  const FieldStatus cov = coverage_status(x, y, t, x_limit_, y_limit_, t_limit_);
  if (cov != FieldStatus::ok) return cov;
  double eu, ev;
  sum_error(ModeArrays{kx_.data(), ky_.data(), om_.data(), ph_.data(), ax_.data(), ay_.data(), kx_.size()},
            x, y, t, eu, ev);
  out = Vec2(c.x() + eu, c.y() + ev);
  return FieldStatus::ok;
}

FieldStatus RandomErrorField::velocity_and_error(double x, double y, double t, Vec2& vel,
                                                 Vec2& err) const noexcept {
  Vec2 c, e_base;
  const FieldStatus s = base_->velocity_and_error(x, y, t, c, e_base);
  if (s != FieldStatus::ok) return s;
  const FieldStatus cov = coverage_status(x, y, t, x_limit_, y_limit_, t_limit_);
  if (cov != FieldStatus::ok) return cov;
  double eu, ev;
  sum_error(ModeArrays{kx_.data(), ky_.data(), om_.data(), ph_.data(), ax_.data(), ay_.data(), kx_.size()},
            x, y, t, eu, ev);
  vel = Vec2(c.x() + eu, c.y() + ev);
  err = e_base;
  return FieldStatus::ok;
}

FieldStatus RandomErrorField::velocity_gradient(double x, double y, double t, Vec2& vel,
                                                FlowGradient& grad,
                                                unsigned long long& evaluations) const noexcept {
  Vec2 c;
  FlowGradient gb;
  const FieldStatus s = base_->velocity_gradient(x, y, t, c, gb, evaluations);
  if (s != FieldStatus::ok) return s;
  const FieldStatus cov = coverage_status(x, y, t, x_limit_, y_limit_, t_limit_);
  if (cov != FieldStatus::ok) return cov;
  double eu, ev;
  FlowGradient ge;
  sum_error_gradient(
      ModeArrays{kx_.data(), ky_.data(), om_.data(), ph_.data(), ax_.data(), ay_.data(), kx_.size()}, x,
      y, t, eu, ev, ge);
  vel = Vec2(c.x() + eu, c.y() + ev);
  grad = FlowGradient{gb.u_x + ge.u_x, gb.u_y + ge.u_y, gb.v_x + ge.v_x, gb.v_y + ge.v_y};
  return FieldStatus::ok;
}

double RandomErrorField::time_scale() const noexcept {
  return std::min(base_->time_scale(), spec_.time_scale);
}

std::string RandomErrorField::describe() const {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << base_->describe() << " + random error (sigma=" << spec_.component_rms
    << " per component, L=" << spec_.length_scale << ", T=" << spec_.time_scale << ", seed "
    << spec_.seed << ", " << spec_.modes << " modes, "
    << (spec_.divergence_free ? "divergence-free" : "independent u and v") << ")";
  return o.str();
}

std::vector<ErrorFieldMode> RandomErrorField::modes() const {
  std::vector<ErrorFieldMode> m;
  m.reserve(count_);
  for (std::size_t i = 0; i < count_; ++i)
    m.push_back(ErrorFieldMode{Vec2(kx_[i], ky_[i]), om_[i], ph_[i], Vec2(ax_[i], ay_[i])});
  return m;
}

std::uint64_t error_seed_for_profile(std::uint64_t seed, std::size_t profile) noexcept {
  if (profile == 0) return seed;
  return mix64(seed + kGamma * static_cast<std::uint64_t>(profile));
}

std::vector<std::shared_ptr<const CurrentField>> with_random_error(
    const std::vector<std::shared_ptr<const CurrentField>>& profiles, const ErrorFieldSpec& spec,
    ProfileErrors mode) {
  std::vector<std::shared_ptr<const CurrentField>> out;
  out.reserve(profiles.size());
  for (std::size_t p = 0; p < profiles.size(); ++p) {
    require(profiles[p] != nullptr, "error field: dive profile " + std::to_string(p) + " has no field");
    ErrorFieldSpec s = spec;
    if (mode == ProfileErrors::independent) s.seed = error_seed_for_profile(spec.seed, p);
    out.push_back(std::make_shared<RandomErrorField>(profiles[p], s));
  }
  return out;
}

}  // namespace meander
