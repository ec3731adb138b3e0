#pragma once
/// Continuous route refinement (issue 14): the graph route polished toward the continuous
/// optimum. A graph route bends only at grid angles; this moves its waypoints off the grid,
/// drops and adds them, to minimise the arrival (nominal algorithms) or the worst-case arrival
/// d+ (robust ones), costing every leg with the search's own edge model (EdgeCostModel through
/// cost_edge: every parameter set and start time, dive profiles, holds, keep-out zones and the
/// field's land) plus the graph's exact land clearance (GridGraph::segment_clear).
///
/// The method (docs/algorithms.md, "Continuous refinement") is a coarse-to-fine coordinate
/// descent on the waypoints:
///  1. drop: every interior waypoint whose removal does not delay the arrival at its successor
///     goes (any-angle shortcutting of the grid's zig-zags);
///  2. seed: Zermelo extremals (the nominal one; for a robust problem first those of every
///     parameter set with the slowest vehicle) replace the route when they can be flown as
///     legs and arrive earlier;
///  3. sweeps: each interior waypoint in turn is moved across its chord by a three-point
///     parabolic line search, then along it, keeping a move only when the arrival at the next
///     waypoint gets earlier (its predecessors' arrivals fixed); each waypoint keeps its own
///     step, grown after a success and halved after a failure. From the fourth sweep,
///     stretches of waypoints are also moved as one, judged against the sweep start's arrival
///     after them (a non-monotone step);
///  4. subdivide: when a level has converged, every leg longer than the finest leg length is
///     split at its midpoint where both halves can be flown, and the sweeps go on, until a
///     level gains less than the tolerance.
/// The whole chain is re-derived after every sweep; the refined route replaces the graph route
/// only when its arrival (d+, then d-) is strictly earlier than the graph route's, so the result
/// is never worse than the search's and never crosses land or a keep-out zone.
///
/// Work is bounded by a budget of current-model calls (a multiple of the search's own), so the
/// refinement costs no more than the search that fed it; it runs in bounded slices and polls a
/// cancel condition between them, so the actor runtime can preempt it like a search.
///
/// Pure: no clocks, files or threads. Not thread-safe; the problem's fields are shared
/// immutably.

#include "search.hpp"
#include "zermelo.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace meander {

/// Outcome of a refinement. Everything but `running` is final.
enum class RefineStatus : unsigned char {
  running,
  converged,   ///< the finest level gained less than the tolerance
  budget,      ///< the work budget ran out first (the best route so far is kept)
  cancelled,   ///< cancelled (the best route so far is kept)
  skipped,     ///< nothing to refine: no route, a two-point route, or refinement off
};
const char* to_string(RefineStatus s) noexcept;

/// Builds, for the route `graph` found on `problem`, the refinement's report and the refined
/// route. Time is the caller's: this only does work.
class Refinement {
 public:
  /// `graph` is the search's result on `problem` (any status: anything but a found route with
  /// an interior waypoint is `skipped`). Throws std::invalid_argument for a malformed problem,
  /// as Search does.
  Refinement(const PlanningProblem& problem, SearchResult graph);

  RefineStatus status() const noexcept { return status_; }

  /// Runs until about `max_cmc` more current-model calls are spent (0: no limit) or the status
  /// is final, polling `cancel` between waypoint visits (status `cancelled` when it returns
  /// true). A slice ends between visits, so it may overrun by one visit's work.
  RefineStatus step(std::uint64_t max_cmc, const CancelChecker& cancel = {});

  /// Ends with status `cancelled`, keeping the best route so far (no-op once final).
  void cancel_refinement() noexcept;

  /// The result: the refined route if it is strictly earlier, else the graph route unchanged;
  /// `refinement` is filled in either case (for `skipped` too). Valid in any status; while
  /// running, the best route so far.
  SearchResult result() const;

  /// The work so far (rcfc: legs costed).
  const CostCounters& work() const noexcept { return work_; }

 private:
  /// A route being refined: its points, the exact arrivals at each (as far as the sweep has
  /// re-derived them) and, per interior point, its line-search steps.
  struct Chain {
    std::vector<Vec2> p;
    std::vector<Interval> t;      // arrival at p[i]; t[0] = {depart, depart}
    std::vector<int> profile;     // dive profile of the leg into p[i] (-1 at the start)
    std::vector<double> hold;     // hold at p[i] before the leg to p[i + 1]
    std::vector<double> step;     // across p[i]'s chord (length units)
    std::vector<double> tstep;    // along it
    std::vector<double> bstep;    // the stretch around p[i], across its chord
    void erase(std::size_t k);
    void reset_steps();
  };
  EdgeCost leg(const Vec2& a, const Vec2& b, const Interval& depart);
  EdgeCost cost_leg(const Vec2& a, const Vec2& b, const Interval& depart);
  /// Whether the leg out of cur_.p[j] is feasible when p[j] is reached at `tj`.
  bool next_leg_ok(std::size_t j, const Interval& tj);
  /// Re-derives the whole chain from its points; false when a leg is infeasible.
  bool evaluate(Chain& c);
  void visit(std::size_t k);
  bool try_drop(std::size_t k);
  bool try_move(std::size_t k, const Vec2& dir, double& step);
  bool try_block(std::size_t k, std::size_t hw, double& step);
  void end_sweep();
  void start_level(Chain c);
  /// The next level's chain: `b` with its long legs split where both halves can be flown;
  /// false when no leg was split or the chain cannot be flown.
  bool split_legs(const Chain& b, Chain& next);
  /// Replaces best_ by the nominal Zermelo extremal nearest it when that is earlier.
  bool try_zermelo_seed();
  /// The chain of waypoints along a Zermelo shot's track up to the goal; false when a leg of
  /// it cannot be flown.
  bool chain_along(const ZermeloShot& shot, Chain& z);
  void finish(RefineStatus s);

  PlanningProblem problem_;
  SearchResult graph_;
  UncertaintyModel uncertainty_;
  std::unique_ptr<EdgeCostModel> model_;
  RefineStatus status_ = RefineStatus::running;
  CostCounters work_;
  std::uint64_t budget_cmc_ = 0;
  double tolerance_ = 0.0;        // time units: a level gaining less ends the refinement
  double min_step_ = 0.0;         // length units: steps below this are not tried
  double finest_leg_ = 0.0;       // length units: legs are not split below this

  Chain cur_;                     // being refined
  Chain sweep_start_;             // cur_ when the sweep began (every arrival exact)
  /// The chain before each change of this sweep, with the waypoint changed: when a change
  /// makes a later leg infeasible (feasibility changes in time), the sweep backs up to it.
  std::vector<std::pair<std::size_t, Chain>> undo_;
  Interval graph_arrival_;        // the graph route in the refinement's own model
  Chain best_;                    // best complete chain so far (exact arrivals)
  bool have_best_ = false;
  bool seeded_ = false;
  std::size_t k_ = 1;             // next waypoint to visit in the sweep
  int sweeps_ = 0;
  int levels_ = 0;
  int level_sweeps_ = 0;
  int stalled_sweeps_ = 0;
  double sweep_start_hi_ = 0.0;
  double level_start_hi_ = 0.0;
  Expansion scratch_;
  bool memo_valid_ = false;       // the last leg costed
  Vec2 memo_a_{0.0, 0.0}, memo_b_{0.0, 0.0};
  Interval memo_depart_;
  EdgeCost memo_;
};

/// Refines `graph` (found on `problem`) to a final status in one slice when
/// problem.refine.enabled; otherwise returns `graph` with its refinement report `skipped`.
SearchResult refine_route(const PlanningProblem& problem, SearchResult graph,
                          const CancelChecker& cancel = {});

}  // namespace meander
