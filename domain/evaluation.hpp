#pragma once
/// The measures of `meander evaluate` (docs/evaluation.md): how a strategy's closed-loop run
/// is judged against its own promise and against the hindsight optimum, and how runs are
/// aggregated per strategy and error level. Pure: no files, clocks or threads; every figure is
/// a function of its inputs, so a study gives the same results for any worker count.

#include "domain/edge_cost.hpp"
#include "domain/enum_names.hpp"
#include "domain/geometry.hpp"
#include "domain/search.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// How the glider is steered in one run of a study.
enum class Strategy : unsigned char {
  robust_replan,   ///< the mission's robust algorithm, replanning at every surfacing
  nominal_replan,  ///< its nominal counterpart (no uncertainty), replanning at every surfacing
  robust_static,   ///< the first robust plan, flown to the end without replanning
  nominal_static,  ///< the first nominal plan, flown to the end
  straight,        ///< straight at the goal, holding the track (no planner)
  hindsight,       ///< planned (nominally) on the truth itself: the optimum the others are measured by
};
/// "robust_replan", ... (the study file's and the report's names).
const char* to_string(Strategy s) noexcept;
template <>
std::optional<Strategy> from_string<Strategy>(std::string_view text) noexcept;
/// Every strategy, in the order above.
const std::vector<Strategy>& all_strategies() noexcept;
/// The nominal algorithm of the same family: RZA*TVE -> ZA*TVE, RTVE -> TVE, ...; a nominal
/// algorithm is its own counterpart.
Algorithm nominal_counterpart(Algorithm a) noexcept;

/// splitmix64 (Steele, Lea & Flood 2014): a tiny, fully specified generator, so that sampled
/// missions and truth seeds are the same on every platform and standard library.
class StudyRng {
 public:
  explicit StudyRng(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept;
  /// Uniform in [lo, hi), from the top 53 bits.
  double uniform(double lo, double hi) noexcept;

 private:
  std::uint64_t state_;
};
/// A seed derived from `base` and up to three indices, each mixed in by splitmix64 (distinct
/// index tuples give unrelated seeds).
std::uint64_t derive_seed(std::uint64_t base, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0) noexcept;

/// An axis-aligned box in the planning frame.
struct Box2 {
  Vec2 lo{0.0, 0.0};
  Vec2 hi{0.0, 0.0};
  bool contains(const Vec2& p) const noexcept {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  }
};

/// Where a plan says the vehicle can be at time `t` (time units): on its path between the last
/// waypoint it has certainly passed (arrival upper bound <= t; the start if none) and the first
/// it cannot yet have reached (arrival lower bound >= t; the goal if none). The box bounds
/// those waypoints, grown by `margin` (length units: the tracking error a flown leg may show,
/// e.g. the arrival tolerance) on every side. Before the departure it is the start's box;
/// after the last waypoint's upper bound the goal's. `path` must hold at least one waypoint
/// with finite arrivals (a found route); otherwise std::invalid_argument.
Box2 predicted_position_box(const std::vector<Waypoint>& path, double t, double margin);

/// One run of a study: a mission, an error level, a truth realisation and a strategy.
struct RunOutcome {
  bool arrived = false;           ///< reached the goal (within the simulator's tolerance)
  bool success = false;           ///< arrived before the deadline with the battery reserve kept
  double depart = 0.0;            ///< departure, time units
  std::optional<double> arrival;  ///< when it arrived (time units)
  /// The first plan's promise (absent for `straight` and for runs that never had a route).
  std::optional<Interval> promised;
  /// The first plan's predicted position box at the probe time and the true position then.
  std::optional<Box2> predicted_box;
  std::optional<Vec2> probe_position;
  std::optional<double> energy_used_wh;  ///< with an energy model
  std::uint64_t replans = 0;
  std::string outcome;  ///< "goal", "end_time", "no_route", "battery_exhausted", "left_field", ...
};

/// Derived figures of one run, given the hindsight optimum's arrival of the same mission and
/// truth (nullopt when the hindsight plan found no route).
struct RunMeasures {
  std::optional<double> arrival_ratio;   ///< (arrival - depart) / (optimum - depart), arrivals only
  std::optional<bool> interval_covered;  ///< the true arrival inside the first plan's interval
  std::optional<double> interval_width_fraction;  ///< (hi - lo) / (mid - depart) of the promise
  std::optional<bool> position_covered;  ///< the true position inside the predicted box
};
RunMeasures measure(const RunOutcome& run, std::optional<double> optimum_arrival);

/// Aggregates of many runs of one strategy at one error level.
struct Aggregate {
  std::size_t runs = 0;
  std::size_t successes = 0;
  double success_rate = 0.0;
  /// Over the runs that arrived and have a ratio: median, mean, 90th percentile; NaN if none.
  double arrival_ratio_median = 0.0, arrival_ratio_mean = 0.0, arrival_ratio_p90 = 0.0;
  std::size_t interval_judged = 0, interval_covered = 0;  ///< runs with a promise and an arrival
  double interval_coverage = 0.0;                         ///< covered / judged; NaN if none judged
  double interval_width_median = 0.0;                     ///< of the promises; NaN if none
  std::size_t position_judged = 0, position_covered = 0;
  double position_coverage = 0.0;                         ///< NaN if none judged
  double energy_used_mean_wh = 0.0;                       ///< NaN without an energy model
  double replans_mean = 0.0;
};
Aggregate aggregate(const std::vector<RunOutcome>& runs, const std::vector<RunMeasures>& measures);

/// The q-quantile (0..1) of `values` by linear interpolation between order statistics
/// (Hyndman & Fan type 7, numpy's default); NaN for an empty list.
double quantile(std::vector<double> values, double q);

}  // namespace meander
