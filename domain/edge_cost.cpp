#include "edge_cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace meander {

namespace {
// Sub-step control of wfunc (see CostSettings): a step is halved when its RK4 stage slownesses
// differ by more than this factor, up to kMaxSplitDepth times.
constexpr double kMaxStageRatio = 1.25;
constexpr int kMaxSplitDepth = 8;
}  // namespace

EdgeCostModel::EdgeCostModel(const CurrentField& field, double speed, CostSettings cost,
                             RobustSettings robust, std::shared_ptr<const KeepOutSet> keep_out)
    : profiles_{&field}, speed_(speed), cost_(cost), robust_(robust), keep_out_(std::move(keep_out)) {
  init();
}

EdgeCostModel::EdgeCostModel(std::vector<const CurrentField*> profiles, double speed,
                             CostSettings cost, RobustSettings robust,
                             std::shared_ptr<const KeepOutSet> keep_out)
    : profiles_(std::move(profiles)),
      speed_(speed),
      cost_(cost),
      robust_(robust),
      keep_out_(std::move(keep_out)) {
  if (profiles_.empty()) throw std::invalid_argument("edge cost: no dive profile");
  for (const auto* f : profiles_)
    if (f == nullptr) throw std::invalid_argument("edge cost: null dive profile field");
  init();
}

void EdgeCostModel::init() {
  if (keep_out_ && keep_out_->empty()) keep_out_.reset();  // no zones: the plain model
  const double speed = speed_;
  if (!(std::isfinite(speed) && speed > 0.0))
    throw std::invalid_argument("edge cost: vehicle speed must be finite and > 0");
  if (cost_.min_substeps < 1) throw std::invalid_argument("edge cost: min_substeps must be >= 1");
  if (!std::isfinite(cost_.max_substep_length))
    throw std::invalid_argument("edge cost: max_substep_length must be finite");
  if (!(std::isfinite(cost_.min_ground_speed) && cost_.min_ground_speed > 0.0))
    throw std::invalid_argument("edge cost: min_ground_speed must be finite and > 0");
  if (!std::isfinite(robust_.start_time_spacing_fraction))
    throw std::invalid_argument("edge cost: start_time_spacing_fraction must be finite");
  if (robust_.max_extra_start_times < 0)
    throw std::invalid_argument("edge cost: max_extra_start_times must be >= 0");
  if (!std::isfinite(cost_.max_substep_time_fraction))
    throw std::invalid_argument("edge cost: max_substep_time_fraction must be finite");
  if (!(std::isfinite(cost_.max_hold) && cost_.max_hold >= 0.0))
    throw std::invalid_argument("edge cost: max_hold must be finite and >= 0");
  if (cost_.max_hold > 0.0 && !(std::isfinite(cost_.hold_step) && cost_.hold_step > 0.0))
    throw std::invalid_argument("edge cost: hold_step must be finite and > 0 when max_hold > 0");
  double ts = kInfinity;
  for (const auto* f : profiles_) ts = std::min(ts, f->time_scale());
  max_step_time_ = (cost_.max_substep_time_fraction > 0.0 && std::isfinite(ts) && ts > 0.0)
                       ? cost_.max_substep_time_fraction * ts
                       : kInfinity;
  start_spacing_ = (robust_.start_time_spacing_fraction > 0.0 && std::isfinite(ts) && ts > 0.0)
                       ? robust_.start_time_spacing_fraction * ts
                       : kInfinity;
}

int EdgeCostModel::substeps(double length) const noexcept {
  if (cost_.max_substep_length <= 0.0) return cost_.min_substeps;
  const double n = std::ceil(length / cost_.max_substep_length - 1e-12);
  return std::max(cost_.min_substeps, static_cast<int>(std::min(n, 1e6)));
}

int EdgeCostModel::extra_start_times(double width) const noexcept {
  if (!(width > 0.0) || !std::isfinite(start_spacing_)) return 0;
  const double n = std::ceil(width / start_spacing_) - 1.0;
  if (n <= 0.0) return 0;
  return static_cast<int>(std::min<double>(n, robust_.max_extra_start_times));
}

double EdgeCostModel::travel_time(const Vec2& a, const Vec2& b, double depart,
                                  const Perturbation& q, CostCounters& counters,
                                  int profile) const noexcept {
  ++counters.cfc;
  const Vec2 d = b - a;
  const double L = d.norm();
  if (L == 0.0) return 0.0;
  const Vec2 e = d / L;
  const double V = q.speed(speed_);
  const double V2 = V * V;
  const double g_min = cost_.min_ground_speed;
  const CurrentField& field = *profiles_[profile];
  std::uint64_t cmc = 0;

  // dt/ds = 1 / g(s, t): slowness along the edge at arc length s and time t. False when the
  // vehicle cannot hold the track there.
  const bool with_error = q.uses_forecast_error();
  std::uint64_t CostCounters::*cause = nullptr;  // why the last sample failed
  auto slowness = [&](double s, double t, double& out) noexcept {
    ++cmc;
    Vec2 c;
    FieldStatus st;
    if (with_error) {
      Vec2 err;
      st = field.velocity_and_error(a.x() + s * e.x(), a.y() + s * e.y(), t, c, err);
      if (st == FieldStatus::ok) c = q.current(c, err);
    } else {
      st = field.velocity(a.x() + s * e.x(), a.y() + s * e.y(), t, c);
      if (st == FieldStatus::ok) c = q.current(c);
    }
    if (st != FieldStatus::ok) {
      cause = st == FieldStatus::outside_time    ? &CostCounters::past_coverage
              : st == FieldStatus::outside_space ? &CostCounters::outside_space
                                                 : &CostCounters::land_sampled;
      return false;
    }
    const double cross_track = cross(e, c);
    const double disc = V2 - cross_track * cross_track;
    cause = &CostCounters::cross_current;
    if (!(disc > 0.0)) return false;
    const double g = c.dot(e) + std::sqrt(disc);
    if (!(g > g_min)) return false;
    out = 1.0 / g;
    return true;
  };

  // One RK4 step over [s, s + h] from time t; false when infeasible anywhere in it. `smooth`
  // says whether the four stage slownesses agree within kMaxStageRatio.
  auto rk4 = [&](double s, double h, double t, double& t_out, bool& smooth) noexcept {
    double k1, k2, k3, k4;
    if (!(slowness(s, t, k1) && slowness(s + 0.5 * h, t + 0.5 * h * k1, k2) &&
          slowness(s + 0.5 * h, t + 0.5 * h * k2, k3) && slowness(s + h, t + h * k3, k4)))
      return false;
    t_out = t + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    smooth = std::max({k1, k2, k3, k4}) <= kMaxStageRatio * std::min({k1, k2, k3, k4});
    return true;
  };
  const double dt_max = max_step_time_;
  // A step that spans more than dt_max of field time, or over which the ground speed changes by
  // more than the stage-ratio limit (the vehicle is close to stalling), is redone as two halves.
  auto advance = [&](auto& self, double s, double h, double& t, int depth) noexcept -> bool {
    double t1;
    bool smooth;
    if (!rk4(s, h, t, t1, smooth)) return false;
    if ((t1 - t <= dt_max && smooth) || depth >= kMaxSplitDepth) {
      t = t1;
      return true;
    }
    return self(self, s, 0.5 * h, t, depth + 1) && self(self, s + 0.5 * h, 0.5 * h, t, depth + 1);
  };

  const int n = substeps(L);
  const double h = L / n;
  double t = depart;
  bool ok = true;
  for (int i = 0; i < n && ok; ++i) ok = advance(advance, i * h, h, t, 0);
  counters.cmc += cmc;
  if (!ok && cause != nullptr) ++(counters.*cause);
  return ok ? t - depart : kInfinity;
}

Interval EdgeCostModel::profile_arrival(const Vec2& a, const Vec2& b, const Interval& depart,
                                        const UncertaintyModel& model, CostCounters& counters,
                                        int profile, double give_up_after) const noexcept {
  const auto& sets = model.sets();
  Interval out{kInfinity, -kInfinity};
  auto run = [&](double t0) noexcept {
    for (const auto& q : sets) {
      const double tt = travel_time(a, b, t0, q, counters, profile);
      if (!(tt < kInfinity) || t0 + tt > give_up_after) return false;
      out.lo = std::min(out.lo, t0 + tt);
      out.hi = std::max(out.hi, t0 + tt);
    }
    return true;
  };
  if (!(depart.lo < kInfinity && depart.hi < kInfinity)) return {};
  const double width = depart.hi - depart.lo;
  if (!run(depart.lo)) return {};
  if (width > 0.0) {
    const int n = extra_start_times(width);
    for (int i = 1; i <= n; ++i)
      if (!run(depart.lo + width * i / (n + 1))) return {};
    if (!run(depart.hi)) return {};
  }
  return out;
}

EdgeCost EdgeCostModel::robust_cost(const Vec2& a, const Vec2& b, const Interval& depart,
                                    const UncertaintyModel& model,
                                    CostCounters& counters) const noexcept {
  ++counters.rcfc;
  EdgeCost best;
  // Keep-out zones closed at every time block the segment in every profile: no wfunc call.
  const KeepOutSet* zones = keep_out_.get();
  if (zones != nullptr && !zones->open_of_permanent_zones(a, b)) {
    ++counters.keep_out_blocked;
    return best;
  }
  const bool timed = zones != nullptr && zones->has_timed_zones();
  for (int p = 0; p < profile_count(); ++p) {
    // Exact clearance first: wfunc's samples can miss a corner of land between them, and a
    // blocked profile costs no wfunc call at all. Fields without land answer true at once.
    if (!profiles_[p]->segment_clear(a, b)) {
      ++counters.land_blocked;
      continue;
    }
    // A later profile only matters if it beats the best worst case; ties keep the earlier one.
    const Interval r = profile_arrival(a, b, depart, model, counters, p, best.arrival.hi);
    if (!r.finite()) continue;
    // A zone with time windows blocks the profile when closed at some time of its traversal,
    // from the earliest departure to its latest arrival.
    if (timed && !zones->open_of_timed_zones(a, b, depart.lo, r.hi)) {
      ++counters.keep_out_blocked;
      continue;
    }
    if (r.hi < best.arrival.hi || (r.hi == best.arrival.hi && r.lo < best.arrival.lo)) {
      best.arrival = r;
      best.profile = p;
    }
  }
  return best;
}

}  // namespace meander
