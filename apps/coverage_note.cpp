// Honest forecast coverage (see coverage_note.hpp).
#include "apps/coverage_note.hpp"

#include "domain/gridded_field.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meander {

namespace {

std::string hours_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f h", s / 3600.0);
  return buf;
}

}  // namespace

std::string CoverageNote::warning() const {
  if (!leans_on_held_slice()) return {};
  std::string out = "WARNING: the route leans on the forecast's ";
  if (held_before_s > 0.0)
    out += "first slice held " + hours_text(held_before_s) + " before its start (" +
           iso8601_utc(forecast_first_unix_s) + ")";
  if (held_before_s > 0.0 && held_after_s > 0.0) out += " and on its ";
  if (held_after_s > 0.0)
    out += "last slice held " + hours_text(held_after_s) + " past its end (" +
           iso8601_utc(forecast_last_unix_s) + ")";
  out += ": the current there is stale, not forecast (field.hold_last_slice)";
  return out;
}

CoverageNote make_coverage_note(double first_unix_s, double last_unix_s, double route_first_unix_s,
                                double route_last_unix_s) {
  CoverageNote n;
  n.forecast_first_unix_s = first_unix_s;
  n.forecast_last_unix_s = last_unix_s;
  n.route_first_unix_s = route_first_unix_s;
  n.route_last_unix_s = std::isfinite(route_last_unix_s) ? std::max(route_last_unix_s, route_first_unix_s)
                                                          : route_first_unix_s;
  n.held_before_s = std::max(0.0, first_unix_s - n.route_first_unix_s);
  n.held_after_s = std::max(0.0, n.route_last_unix_s - last_unix_s);
  return n;
}

std::optional<CoverageNote> plan_coverage(const PlanningProblem& problem, const SearchResult& result,
                                          const GeoFrame* geo) {
  if (geo == nullptr || !geo->mapping) return std::nullopt;
  const CurrentField* f = problem.field.get();
  if (f == nullptr && !problem.dive_profiles.empty()) f = problem.dive_profiles.front().get();
  const auto* g = dynamic_cast<const GriddedField*>(f);
  if (g == nullptr) return std::nullopt;
  double first = std::isfinite(result.depart_time) ? result.depart_time : problem.depart_time;
  double last = result.arrival.hi;
  for (const Waypoint& w : result.path) {
    if (std::isfinite(w.arrival.lo)) first = std::min(first, w.arrival.lo);
    if (std::isfinite(w.arrival.hi)) last = std::isfinite(last) ? std::max(last, w.arrival.hi) : w.arrival.hi;
  }
  return make_coverage_note(g->first_time_unix_s(), g->last_time_unix_s(), geo->epoch_unix_s + first,
                            geo->epoch_unix_s + last);
}

std::optional<std::string> coverage_warning(const PlanOutputContext& ctx) {
  const auto note = plan_coverage(ctx.problem, ctx.result, ctx.geographic());
  if (!note || !note->leans_on_held_slice()) return std::nullopt;
  return note->warning();
}

}  // namespace meander
