#pragma once
/// The departure-time scan: whole searches over a window of departure times, refined around the
/// best one, giving the travel-time curve and the optimal departure (the paper's fifth level of
/// parallelism; section III.B of its reference [3]).

#include "search.hpp"

#include <optional>
#include <vector>

namespace meander {

struct ScanSettings {
  double window_begin = 0.0;  ///< earliest departure considered (time units)
  double window_end = 0.0;    ///< latest departure considered (>= window_begin)
  int steps = 9;              ///< evenly spaced departures over the window (>= 2, or 1 when begin == end)
  int refine_levels = 2;      ///< refinement rounds around the best departure (>= 0)
  int refine_steps = 4;       ///< new departures per refinement round (>= 1)
};

/// One departure of the curve. travel_time is the worst-case travel time arrival.hi - depart
/// (for nominal algorithms lo == hi); infinite when no route was found. With refinement
/// (PlanningProblem::refine.enabled) `arrival` and travel_time are the refined route's and
/// `graph_arrival` the graph search's; without, they are equal.
struct ScanPoint {
  double depart = 0.0;
  SearchStatus status = SearchStatus::running;
  Interval arrival;
  double travel_time = kInfinity;
  CostCounters counters;      ///< the search's work
  Interval graph_arrival;     ///< the graph route's arrival (== arrival when not refined)
  bool refined = false;       ///< a refinement ran on this departure's route
  bool improved = false;      ///< ... and its refined route replaced the graph route
  CostCounters refine_work;   ///< the refinement's work (rcfc: legs costed); zero when none
};

struct ScanResult {
  std::vector<ScanPoint> curve;  ///< sorted by departure, unique departures
  std::optional<std::size_t> best;  ///< index into curve of the least travel time, if any found
  CostCounters total;
  bool cancelled = false;
};

/// Plans the scan in rounds so that every round's searches can run in parallel: `pending()`
/// gives the departures of the current round, `report()` takes each result (in any order), and
/// once a round is complete the next one (a refinement) is planned. Deterministic: the same
/// reports give the same rounds regardless of their order.
class DepartureScan {
 public:
  /// Throws std::invalid_argument for invalid settings (non-finite or reversed window, steps < 1).
  explicit DepartureScan(const ScanSettings& s);

  /// Departures still to be searched in this round (empty once done()).
  const std::vector<double>& pending() const noexcept { return pending_; }
  /// Records the search for departure p.depart (which must be pending).
  void report(const ScanPoint& p);
  bool done() const noexcept { return pending_.empty(); }
  ScanResult result() const;

 private:
  void plan_next_round();
  ScanSettings s_;
  int level_ = 0;
  std::vector<double> pending_;
  std::vector<ScanPoint> curve_;
};

/// The best point of a sorted curve: least travel time; ties (within 1e-9 relative) go to the
/// earlier departure.
std::optional<std::size_t> best_departure(const std::vector<ScanPoint>& curve) noexcept;

/// Runs the scan serially with searches of `base` at each departure, each found route refined
/// (refine_route) when base.refine.enabled.
ScanResult scan_departures(const PlanningProblem& base, const ScanSettings& s,
                           const CancelChecker& cancel = {});

/// Turns a finished search (refined or not) into a scan point.
ScanPoint to_scan_point(const SearchResult& r);

}  // namespace meander
