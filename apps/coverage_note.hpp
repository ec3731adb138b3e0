#pragma once
/// Honest forecast coverage: whether a plan leans on a forecast slice held outside the
/// forecast's times (field.hold_last_slice), and by how much. Written into route.json's
/// `coverage` block and status.json's plans, and printed by `meander plan` as one warning line.
/// Pure: no clock, no files.

#include "apps/output_writer.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <optional>
#include <string>

namespace meander {

/// A plan's time span against its forecast's. Times are UTC, seconds since 1970-01-01.
struct CoverageNote {
  /// First and last forecast time the plan's field holds (the slices loaded: the reader keeps
  /// the forecast from the last slice at or before the departure on, so `forecast_first_unix_s`
  /// may be later than the file's first time; `forecast_last_unix_s` is the file's last).
  double forecast_first_unix_s = 0.0;
  double forecast_last_unix_s = 0.0;
  /// The plan's earliest time (the departure) and latest (the latest arrival, arrival.hi, or
  /// the departure when there is no route).
  double route_first_unix_s = 0.0;
  double route_last_unix_s = 0.0;
  /// How long (s, >= 0) the plan runs before the forecast's first time / after its last: time
  /// flown on a held slice (0 when none).
  double held_before_s = 0.0;
  double held_after_s = 0.0;

  bool leans_on_held_slice() const noexcept { return held_before_s > 0.0 || held_after_s > 0.0; }
  /// One line for the operator, empty when the plan lies inside the forecast's times:
  /// "WARNING: the route leans on the forecast's last slice held 712.0 h past its end
  /// (2025-03-13T23:00:00Z)" (and/or "... first slice held 3.0 h before its start (...)").
  std::string warning() const;
};

/// The note for a plan over a forecast covering [first_unix_s, last_unix_s] that departs at
/// `route_first_unix_s` and arrives at the latest at `route_last_unix_s` (a non-finite end is
/// taken as the departure: no route, no arrival).
CoverageNote make_coverage_note(double first_unix_s, double last_unix_s, double route_first_unix_s,
                                double route_last_unix_s);

/// The note for `result` of `problem` in frame `geo` (planning time t is UTC geo.epoch_unix_s +
/// t): present when the problem's field is a gridded forecast (GriddedField) and `geo` has a
/// mapping; nothing for analytic fields and planar missions. The route's span runs from
/// min(depart_time, every waypoint's t_min) to max(arrival.hi, every waypoint's t_max).
std::optional<CoverageNote> plan_coverage(const PlanningProblem& problem, const SearchResult& result,
                                          const GeoFrame* geo);

/// The terminal summary's warning for a plan, or nothing when it does not lean on a held slice
/// (or is not a forecast mission): plan_coverage(ctx.problem, ctx.result, ctx.geographic()).
std::optional<std::string> coverage_warning(const PlanOutputContext& ctx);

}  // namespace meander
