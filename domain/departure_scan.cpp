#include "departure_scan.hpp"

#include "route_refine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meander {

DepartureScan::DepartureScan(const ScanSettings& s) : s_(s) {
  if (!(std::isfinite(s.window_begin) && std::isfinite(s.window_end)))
    throw std::invalid_argument("scan: window must be finite");
  if (s.window_end < s.window_begin)
    throw std::invalid_argument("scan: window end precedes its beginning");
  if (s.steps < 1) throw std::invalid_argument("scan: steps must be >= 1");
  if (s.window_end > s.window_begin && s.steps < 2)
    throw std::invalid_argument("scan: a window of positive width needs steps >= 2");
  if (s.refine_levels < 0) throw std::invalid_argument("scan: refine_levels must be >= 0");
  if (s.refine_steps < 1) throw std::invalid_argument("scan: refine_steps must be >= 1");
  if (s.window_end == s.window_begin) {
    pending_ = {s.window_begin};
  } else {
    for (int i = 0; i < s.steps; ++i)
      pending_.push_back(i + 1 == s.steps
                             ? s.window_end
                             : s.window_begin + (s.window_end - s.window_begin) * i / (s.steps - 1));
  }
}

void DepartureScan::report(const ScanPoint& p) {
  const auto it = std::find(pending_.begin(), pending_.end(), p.depart);
  if (it == pending_.end()) throw std::logic_error("scan: reported a departure that is not pending");
  pending_.erase(it);
  curve_.insert(std::upper_bound(curve_.begin(), curve_.end(), p.depart,
                                 [](double d, const ScanPoint& q) { return d < q.depart; }),
                p);
  if (pending_.empty()) plan_next_round();
}

void DepartureScan::plan_next_round() {
  while (pending_.empty() && level_ < s_.refine_levels) {
    ++level_;
    const auto best = best_departure(curve_);
    if (!best) return;
    const std::size_t i = *best;
    const double left = i > 0 ? curve_[i - 1].depart : curve_[i].depart;
    const double right = i + 1 < curve_.size() ? curve_[i + 1].depart : curve_[i].depart;
    if (!(right > left)) return;
    for (int k = 1; k <= s_.refine_steps; ++k) {
      const double t = left + (right - left) * k / (s_.refine_steps + 1);
      const bool known = std::any_of(curve_.begin(), curve_.end(),
                                     [&](const ScanPoint& q) { return q.depart == t; });
      if (!known && std::find(pending_.begin(), pending_.end(), t) == pending_.end())
        pending_.push_back(t);
    }
  }
}

ScanResult DepartureScan::result() const {
  ScanResult r;
  r.curve = curve_;
  r.best = best_departure(curve_);
  for (const auto& p : curve_) r.total += p.counters;
  return r;
}

std::optional<std::size_t> best_departure(const std::vector<ScanPoint>& curve) noexcept {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    if (!(curve[i].travel_time < kInfinity)) continue;
    // Curves are sorted by departure, so a later point must be better by more than rounding
    // (1e-9 relative) to win: ties go to the earlier departure.
    if (!best || curve[i].travel_time < curve[*best].travel_time * (1.0 - 1e-9)) best = i;
  }
  return best;
}

ScanPoint to_scan_point(const SearchResult& r) {
  ScanPoint p;
  p.depart = r.depart_time;
  p.status = r.status;
  p.counters = r.counters;
  if (r.status == SearchStatus::found) {
    p.arrival = r.arrival;
    p.graph_arrival = r.arrival;
    p.travel_time = r.arrival.hi - r.depart_time;
  }
  if (r.refinement) {
    p.refined = true;
    p.improved = r.refinement->improved;
    p.graph_arrival = r.refinement->graph_arrival;
    p.refine_work = r.refinement->work;
  }
  return p;
}

ScanResult scan_departures(const PlanningProblem& base, const ScanSettings& s,
                           const CancelChecker& cancel) {
  DepartureScan scan(s);
  while (!scan.done()) {
    const double t = scan.pending().front();
    PlanningProblem p = base;
    p.depart_time = t;
    SearchResult r = run_search(p, cancel);
    if (r.status == SearchStatus::found && p.refine.enabled) r = refine_route(p, std::move(r), cancel);
    if (r.status == SearchStatus::cancelled || (cancel && cancel())) {
      ScanResult out = scan.result();
      out.cancelled = true;
      return out;
    }
    scan.report(to_scan_point(r));
  }
  return scan.result();
}

}  // namespace meander
