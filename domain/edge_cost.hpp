#pragma once
/// Edge costs: the weight function wfunc (travel time along one straight edge for one parameter
/// set) and the robust cost ufunc (arrival interval over all parameter sets and start times,
/// equations (4) and (5)).

#include "current_field.hpp"
#include "keep_out.hpp"
#include "uncertainty.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace meander {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Work counters, named as in the paper's Table III.
struct CostCounters {
  std::uint64_t rcfc = 0;      ///< robust cost-function calls (ufunc); one per costed edge
  std::uint64_t cfc = 0;       ///< cost-function calls (wfunc)
  std::uint64_t cmc = 0;       ///< current-model calls (velocity or velocity+gradient evaluations)
  std::uint64_t expanded = 0;  ///< vertices expanded by a search
  /// wfunc calls made infeasible by a time outside the field's coverage (the forecast ran out):
  /// the reason a search reports when a route would need a longer forecast.
  std::uint64_t past_coverage = 0;
  // Why edges could not be flown, for the no-route reason (each counts one wfunc call or, for
  // clearance, one profile of one ufunc call):
  std::uint64_t cross_current = 0;   ///< wfunc: cross current >= speed, or no way made good
  std::uint64_t outside_space = 0;   ///< wfunc: a sample outside the field's spatial coverage
  std::uint64_t land_sampled = 0;    ///< wfunc: a sample on land or missing data
  std::uint64_t land_blocked = 0;    ///< ufunc: a profile whose field says the segment is not clear
  std::uint64_t keep_out_blocked = 0;  ///< ufunc: a keep-out zone blocks the segment (a profile)
  std::uint64_t holds = 0;           ///< edges flown only after a hold (CostSettings::max_hold)

  CostCounters& operator+=(const CostCounters& o) noexcept {
    rcfc += o.rcfc;
    cfc += o.cfc;
    cmc += o.cmc;
    expanded += o.expanded;
    past_coverage += o.past_coverage;
    cross_current += o.cross_current;
    outside_space += o.outside_space;
    land_sampled += o.land_sampled;
    land_blocked += o.land_blocked;
    keep_out_blocked += o.keep_out_blocked;
    holds += o.holds;
    return *this;
  }
};

/// Closed time interval [lo, hi] (time units). lo == hi for nominal quantities.
struct Interval {
  double lo = kInfinity;
  double hi = kInfinity;
  bool finite() const noexcept { return lo < kInfinity && hi < kInfinity; }
  double width() const noexcept { return hi - lo; }
};

/// A robust edge cost together with the dive profile that achieves it.
struct EdgeCost {
  Interval arrival;  ///< {+inf, +inf} when infeasible for every profile
  int profile = 0;   ///< index of the dive profile (depth band) flown along the edge
  /// Time (time units) the vehicle holds at the edge's start before it leaves: 0 unless the
  /// edge can only be flown after a hold (CostSettings::max_hold). `arrival` includes it.
  double hold = 0.0;
};

/// How wfunc integrates an edge.
struct CostSettings {
  /// Longest sub-step along the edge (length units). An edge of length L is integrated with
  /// max(min_substeps, ceil(L / max_substep_length)) classical Runge-Kutta (RK4) steps of
  /// dt/ds = 1 / g(s, t). <= 0 means "use min_substeps only".
  double max_substep_length = 0.0;
  /// Fewest RK4 sub-steps per edge (>= 1). Each sub-step costs 4 current-model calls: every
  /// stage samples the field at a new (position, time).
  int min_substeps = 1;
  /// Longest time one sub-step may span, as a fraction of the field's time_scale(). A sub-step
  /// whose travel time exceeds it, or whose four RK4 stage slownesses differ by more than 25 %
  /// (the vehicle close to stalling), is split in halves (up to 8 times), so slow edges through
  /// a changing field are integrated as finely as fast ones. <= 0 disables the time limit.
  double max_substep_time_fraction = 0.4;
  /// An along-track ground speed at or below this (velocity units, > 0) makes the edge
  /// infeasible: the vehicle could not make way along it.
  double min_ground_speed = 1e-9;
  /// Holding (beyond the paper, off by default): when an edge cannot be flown at its departure
  /// in any profile, the vehicle may hold at the edge's start and leave `hold_step`,
  /// 2 `hold_step`, ... later, up to `max_hold` (time units; 0: never hold), taking the first
  /// hold after which the edge can be flown. A hold is only possible while the vehicle can keep
  /// station: the current at the start (every parameter set, the profile with the weakest
  /// current) is weaker than its speed at every step of the hold. This is the remedy for
  /// feasibility that changes in time (a cross current that blocks an edge for a while, a
  /// keep-out zone that opens later): without it an earlier arrival at a vertex can lose a
  /// route a later one would have had, because a vertex keeps only its earliest arrival.
  double max_hold = 0.0;
  /// Step of the holds tried (time units, > 0 when max_hold > 0); at most 64 steps are tried.
  double hold_step = 0.0;
};

/// How ufunc adds start times inside a departure interval [d-, d+] (equation (5)).
struct RobustSettings {
  /// Spacing of additional start times as a fraction of the field's time_scale(). An interval of
  /// width W gets n = min(max_extra_start_times, ceil(W / spacing) - 1) evenly spaced interior
  /// start times besides d- and d+. <= 0 disables additional start times (equation (4)).
  double start_time_spacing_fraction = 0.25;
  /// Cap on additional interior start times per robust edge costing.
  int max_extra_start_times = 8;
};

/// Costs straight edges for a vehicle of given nominal speed through one current field, or
/// through several dive profiles: one field per depth band, the current averaged over the band
/// a glider's saw-tooth dives span. With several profiles every edge is costed in each and the
/// fastest is flown (the paper's "optimal dive profile").
///
/// Thread-safety: const members are safe to call concurrently (the fields are immutable and
/// the counters are the caller's).
class EdgeCostModel {
 public:
  /// `field` must outlive the model. Throws std::invalid_argument for a non-positive or
  /// non-finite speed or invalid settings. `keep_out` (null or empty: none) is shared.
  EdgeCostModel(const CurrentField& field, double speed, CostSettings cost = {},
                RobustSettings robust = {}, std::shared_ptr<const KeepOutSet> keep_out = nullptr);
  /// A temporary field would dangle.
  EdgeCostModel(const CurrentField&& field, double speed, CostSettings cost = {},
                RobustSettings robust = {},
                std::shared_ptr<const KeepOutSet> keep_out = nullptr) = delete;
  /// One field per dive profile (at least one, none null); they must outlive the model.
  EdgeCostModel(std::vector<const CurrentField*> profiles, double speed, CostSettings cost = {},
                RobustSettings robust = {}, std::shared_ptr<const KeepOutSet> keep_out = nullptr);

  /// wfunc: travel time (time units) along the straight edge a -> b leaving a at `depart`, for
  /// parameter set `q`, with the heading chosen at every instant so that the ground track stays
  /// on the edge: ground speed g = c.e + sqrt(V^2 - (c x e)^2). Returns +inf when the edge is
  /// infeasible anywhere (|c x e| >= V, g <= min_ground_speed, or a field status other than ok).
  /// Adds 1 to cfc and the current-model evaluations to cmc. Does not test clearance (the
  /// field's samples only): robust_cost and robust_arrival do, once per edge and profile.
  double travel_time(const Vec2& a, const Vec2& b, double depart, const Perturbation& q,
                     CostCounters& counters, int profile = 0) const noexcept;

  /// ufunc: the interval of arrival times at b over every parameter set of `model` and every
  /// start time in {d-, interior start times, d+} of `depart`. An edge infeasible for any set or
  /// start time returns {+inf, +inf}: a robust route must be passable in every case.
  /// When depart.lo == depart.hi a single start time is used. A segment that is not clear in
  /// a profile is infeasible there (see robust_cost). Adds 1 to rcfc.
  Interval robust_arrival(const Vec2& a, const Vec2& b, const Interval& depart,
                          const UncertaintyModel& model, CostCounters& counters) const noexcept {
    return robust_cost(a, b, depart, model, counters).arrival;
  }

  /// ufunc over every dive profile: the profile with the earliest worst-case arrival (ties: the
  /// earlier best case, then the lower index) and its interval. A profile whose field says the
  /// segment a -> b is not clear (CurrentField::segment_clear: it enters a land cell between
  /// wfunc's samples) is infeasible, checked once per call and profile before any wfunc call.
  /// A profile is abandoned as soon as one of its arrivals exceeds the best worst case found so
  /// far. With keep-out zones (KeepOutSet: the exact segment predicate), a segment that a zone
  /// closed at every time blocks is infeasible in every profile, checked before any wfunc
  /// call; one that a zone with time windows blocks over [depart.lo, the profile's arrival.hi]
  /// is infeasible in that profile, checked after costing it. Adds 1 to rcfc.
  EdgeCost robust_cost(const Vec2& a, const Vec2& b, const Interval& depart,
                       const UncertaintyModel& model, CostCounters& counters) const noexcept;

  /// Number of interior start times ufunc uses for a departure interval of this width.
  int extra_start_times(double width) const noexcept;

  /// Number of RK4 sub-steps used for an edge of this length.
  int substeps(double length) const noexcept;

  /// The first (or only) profile's field.
  const CurrentField& field() const noexcept { return *profiles_.front(); }
  const CurrentField& profile_field(int p) const noexcept { return *profiles_[p]; }
  int profile_count() const noexcept { return static_cast<int>(profiles_.size()); }
  double speed() const noexcept { return speed_; }
  const CostSettings& cost_settings() const noexcept { return cost_; }
  const RobustSettings& robust_settings() const noexcept { return robust_; }
  /// The keep-out zones the model respects; null when none.
  const KeepOutSet* keep_out() const noexcept { return keep_out_.get(); }

 private:
  void init();
  Interval profile_arrival(const Vec2& a, const Vec2& b, const Interval& depart,
                           const UncertaintyModel& model, CostCounters& counters, int profile,
                           double give_up_after) const noexcept;
  std::vector<const CurrentField*> profiles_;
  double speed_;
  CostSettings cost_;
  RobustSettings robust_;
  std::shared_ptr<const KeepOutSet> keep_out_;  // null when there are no zones
  double start_spacing_;  // absolute spacing of extra start times (time units), +inf if none
  double max_step_time_;  // absolute sub-step time limit (time units), +inf if none
};

}  // namespace meander
