#include "domain/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace meander {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr Strategy kAll[] = {Strategy::robust_replan, Strategy::nominal_replan, Strategy::robust_static,
                             Strategy::nominal_static, Strategy::straight,       Strategy::hindsight};

std::uint64_t mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

const char* to_string(Strategy s) noexcept {
  switch (s) {
    case Strategy::robust_replan: return "robust_replan";
    case Strategy::nominal_replan: return "nominal_replan";
    case Strategy::robust_static: return "robust_static";
    case Strategy::nominal_static: return "nominal_static";
    case Strategy::straight: return "straight";
    case Strategy::hindsight: return "hindsight";
  }
  return "?";
}

template <>
std::optional<Strategy> from_string<Strategy>(std::string_view text) noexcept {
  return find_by_name(kAll, text);
}

const std::vector<Strategy>& all_strategies() noexcept {
  static const std::vector<Strategy> all(std::begin(kAll), std::end(kAll));
  return all;
}

Algorithm nominal_counterpart(Algorithm a) noexcept {
  switch (a) {
    case Algorithm::rtve: return Algorithm::tve;
    case Algorithm::rastar_tve: return Algorithm::astar_tve;
    case Algorithm::rztve: return Algorithm::ztve;
    case Algorithm::rzastar_tve: return Algorithm::zastar_tve;
    default: return a;
  }
}

std::uint64_t StudyRng::next() noexcept {
  state_ += 0x9e3779b97f4a7c15ULL;
  return mix(state_);
}

double StudyRng::uniform(double lo, double hi) noexcept {
  const double u = static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
  return lo + (hi - lo) * u;
}

std::uint64_t derive_seed(std::uint64_t base, std::uint64_t a, std::uint64_t b, std::uint64_t c) noexcept {
  std::uint64_t s = mix(base + 0x9e3779b97f4a7c15ULL);
  s = mix(s ^ (a + 0x632be59bd9b4e019ULL));
  s = mix(s ^ (b + 0x85157af5ULL));
  return mix(s ^ (c + 0x2545f4914f6cdd1dULL));
}

Box2 predicted_position_box(const std::vector<Waypoint>& path, double t, double margin) {
  if (path.empty()) throw std::invalid_argument("predicted_position_box: the path is empty");
  for (const Waypoint& w : path)
    if (!w.arrival.finite()) throw std::invalid_argument("predicted_position_box: a waypoint has no finite arrival");
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw std::invalid_argument("predicted_position_box: the margin must be finite and >= 0");
  // a: the last waypoint certainly passed by t; b: the first one that cannot be reached by t.
  std::size_t a = 0;
  for (std::size_t i = 0; i < path.size(); ++i)
    if (path[i].arrival.hi <= t) a = i;
  std::size_t b = path.size() - 1;
  for (std::size_t i = a; i < path.size(); ++i)
    if (path[i].arrival.lo >= t) {
      b = i;
      break;
    }
  Box2 box{path[a].position, path[a].position};
  for (std::size_t i = a; i <= b; ++i) {
    box.lo = box.lo.cwiseMin(path[i].position);
    box.hi = box.hi.cwiseMax(path[i].position);
  }
  box.lo.array() -= margin;
  box.hi.array() += margin;
  return box;
}

RunMeasures measure(const RunOutcome& run, std::optional<double> optimum_arrival) {
  RunMeasures m;
  if (run.arrival && optimum_arrival && *optimum_arrival > run.depart)
    m.arrival_ratio = (*run.arrival - run.depart) / (*optimum_arrival - run.depart);
  if (run.promised && run.promised->finite()) {
    const double mid = 0.5 * (run.promised->lo + run.promised->hi);
    if (mid > run.depart) m.interval_width_fraction = run.promised->width() / (mid - run.depart);
    if (run.arrival) m.interval_covered = *run.arrival >= run.promised->lo && *run.arrival <= run.promised->hi;
  }
  if (run.predicted_box && run.probe_position) m.position_covered = run.predicted_box->contains(*run.probe_position);
  return m;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Aggregate aggregate(const std::vector<RunOutcome>& runs, const std::vector<RunMeasures>& measures) {
  if (runs.size() != measures.size()) throw std::invalid_argument("aggregate: one measure per run");
  Aggregate a;
  a.runs = runs.size();
  std::vector<double> ratios, widths, energy;
  double replans = 0.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunOutcome& r = runs[i];
    const RunMeasures& m = measures[i];
    if (r.success) ++a.successes;
    if (m.arrival_ratio) ratios.push_back(*m.arrival_ratio);
    if (m.interval_width_fraction) widths.push_back(*m.interval_width_fraction);
    if (m.interval_covered) {
      ++a.interval_judged;
      if (*m.interval_covered) ++a.interval_covered;
    }
    if (m.position_covered) {
      ++a.position_judged;
      if (*m.position_covered) ++a.position_covered;
    }
    if (r.energy_used_wh) energy.push_back(*r.energy_used_wh);
    replans += static_cast<double>(r.replans);
  }
  auto rate = [](std::size_t k, std::size_t n) { return n == 0 ? kNaN : static_cast<double>(k) / static_cast<double>(n); };
  a.success_rate = rate(a.successes, a.runs);
  a.arrival_ratio_median = quantile(ratios, 0.5);
  a.arrival_ratio_p90 = quantile(ratios, 0.9);
  a.arrival_ratio_mean = kNaN;
  if (!ratios.empty()) {
    double s = 0.0;
    for (double v : ratios) s += v;  // in run order: deterministic
    a.arrival_ratio_mean = s / static_cast<double>(ratios.size());
  }
  a.interval_coverage = rate(a.interval_covered, a.interval_judged);
  a.interval_width_median = quantile(widths, 0.5);
  a.position_coverage = rate(a.position_covered, a.position_judged);
  a.energy_used_mean_wh = kNaN;
  if (!energy.empty()) {
    double s = 0.0;
    for (double v : energy) s += v;
    a.energy_used_mean_wh = s / static_cast<double>(energy.size());
  }
  a.replans_mean = a.runs == 0 ? kNaN : replans / static_cast<double>(a.runs);
  return a;
}

}  // namespace meander
