#include "route_refine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace meander {

const char* to_string(RefineStatus s) noexcept {
  switch (s) {
    case RefineStatus::running: return "running";
    case RefineStatus::converged: return "converged";
    case RefineStatus::budget: return "budget";
    case RefineStatus::cancelled: return "cancelled";
    case RefineStatus::skipped: return "skipped";
  }
  return "unknown";
}

namespace {

// Sweeps per level and levels at most: a guard, far above what the benchmark needs.
constexpr int kMaxLevelSweeps = 60;
constexpr int kMaxLevels = 10;
// A level has converged after this many sweeps in a row that gained less than a quarter of the
// tolerance (the steps shrink meanwhile, so a sweep that finds nothing is not yet the end).
constexpr int kStallSweeps = 3;
// The fewest current-model calls a refinement may spend (a search of a few expansions would
// otherwise leave it nothing).
constexpr std::uint64_t kMinBudgetCmc = 4000;

// a strictly earlier than b: worst case first, then best case.
bool earlier(const Interval& a, const Interval& b) noexcept {
  return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo);
}

}  // namespace

Refinement::Refinement(const PlanningProblem& problem, SearchResult graph)
    : problem_(problem), graph_(std::move(graph)) {
  const RefineSettings& rs = problem_.refine;
  if (!(rs.work_fraction > 0.0) || !std::isfinite(rs.work_fraction) || !(rs.tolerance > 0.0) ||
      !(rs.finest_leg_spacings > 0.0) || !std::isfinite(rs.finest_leg_spacings))
    throw std::invalid_argument(
        "refine: work_fraction, tolerance and finest_leg_spacings must be finite and > 0");
  if (!problem_.graph) throw std::invalid_argument("refine: the problem has no graph");
  if (!rs.enabled || graph_.status != SearchStatus::found || graph_.path.size() < 2) {
    status_ = RefineStatus::skipped;
    return;
  }
  uncertainty_ = search_uncertainty(problem_);
  // The search's edge model, with legs integrated at least as finely as grid edges are: a
  // refined leg may be many spacings long, and one RK4 step along it would be an error the
  // descent could exploit.
  CostSettings cost = problem_.cost;
  const double h = problem_.graph->spacing();
  cost.max_substep_length = cost.max_substep_length > 0.0 ? std::min(cost.max_substep_length, h) : h;
  model_ = std::make_unique<EdgeCostModel>(profile_fields(problem_), problem_.vehicle_speed, cost,
                                           problem_.robust, problem_.keep_out);
  scratch_.edges.resize(1);

  for (const Waypoint& w : graph_.path) cur_.p.push_back(w.position);
  if (!evaluate(cur_)) {  // cannot happen for a route the search found; keep it as it is
    status_ = RefineStatus::skipped;
    return;
  }
  graph_arrival_ = cur_.t.back();
  best_ = cur_;
  have_best_ = true;
  step_.assign(cur_.p.size(), 0.0);
  const double trip = graph_arrival_.hi - problem_.depart_time;
  tolerance_ = rs.tolerance * std::max(trip, 1e-12);
  min_step_ = 1e-3 * h;
  finest_leg_ = rs.finest_leg_spacings * h;
  budget_cmc_ = std::max<std::uint64_t>(
      kMinBudgetCmc, static_cast<std::uint64_t>(rs.work_fraction * double(graph_.counters.cmc)));
  level_start_hi_ = sweep_start_hi_ = graph_arrival_.hi;
  sweeps_ = 0;  // sweep 0 only drops waypoints
}

EdgeCost Refinement::leg(const Vec2& a, const Vec2& b, const Interval& depart) {
  ++work_.rcfc;  // counted here even when clearance stops it before any wfunc call
  if (!depart.finite() || !problem_.graph->segment_clear(a, b)) return {};
  scratch_.from_position = a;
  scratch_.depart = depart;
  scratch_.edges[0].to_position = b;
  CostCounters c;
  EdgeCost e = cost_edge(*model_, uncertainty_, scratch_, 0, c);
  c.rcfc = 0;
  work_ += c;
  return e;
}

bool Refinement::evaluate(Chain& c) {
  const std::size_t n = c.p.size();
  c.t.assign(n, Interval{});
  c.profile.assign(n, -1);
  c.hold.assign(n, 0.0);
  c.t[0] = {problem_.depart_time, problem_.depart_time};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const EdgeCost e = leg(c.p[i], c.p[i + 1], c.t[i]);
    if (!e.arrival.finite()) return false;
    c.t[i + 1] = e.arrival;
    c.profile[i + 1] = e.profile;
    c.hold[i] = e.hold;
  }
  return true;
}

RefineStatus Refinement::step(std::uint64_t max_cmc, const CancelChecker& cancel) {
  const std::uint64_t start = work_.cmc;
  while (status_ == RefineStatus::running) {
    if (max_cmc > 0 && work_.cmc - start >= max_cmc) break;
    if (cancel && cancel()) {
      finish(RefineStatus::cancelled);
      break;
    }
    if (work_.cmc >= budget_cmc_) {
      finish(RefineStatus::budget);
      break;
    }
    if (k_ + 1 < cur_.p.size()) {
      visit(k_);
    } else {
      end_sweep();
    }
  }
  return status_;
}

void Refinement::cancel_refinement() noexcept {
  if (status_ == RefineStatus::running) status_ = RefineStatus::cancelled;
}

void Refinement::finish(RefineStatus s) { status_ = s; }

bool Refinement::try_drop(std::size_t k) {
  Chain& c = cur_;
  const EdgeCost e = leg(c.p[k - 1], c.p[k + 1], c.t[k - 1]);
  // The drop sweep takes a waypoint out when that is no later; later sweeps only when it is
  // strictly earlier (else they would undo the splits of the level before).
  if (!e.arrival.finite() || earlier(c.t[k + 1], e.arrival)) return false;
  if (sweeps_ > 0 && !earlier(e.arrival, c.t[k + 1])) return false;
  c.p.erase(c.p.begin() + long(k));
  c.t.erase(c.t.begin() + long(k));
  c.profile.erase(c.profile.begin() + long(k));
  c.hold.erase(c.hold.begin() + long(k));
  step_.erase(step_.begin() + long(k));
  c.t[k] = e.arrival;
  c.profile[k] = e.profile;
  c.hold[k - 1] = e.hold;
  return true;
}

// One three-point parabolic line search of waypoint k along unit `dir` with step `step`.
bool Refinement::try_move(std::size_t k, const Vec2& dir, double& step) {
  Chain& c = cur_;
  const Vec2 p0 = c.p[k];
  const double f0 = c.t[k + 1].hi;
  struct Try {
    double x = 0.0;
    EdgeCost in, out;
    double f = kInfinity;
  };
  auto eval = [&](double x) {
    Try t;
    t.x = x;
    const Vec2 p = p0 + x * dir;
    t.in = leg(c.p[k - 1], p, c.t[k - 1]);
    if (!t.in.arrival.finite()) return t;
    t.out = leg(p, c.p[k + 1], t.in.arrival);
    if (t.out.arrival.finite()) t.f = t.out.arrival.hi;
    return t;
  };
  const double s = step;
  Try plus = eval(s), minus = eval(-s);
  Try best;
  best.f = f0;
  for (const Try* t : {&plus, &minus})
    if (t->f < best.f) best = *t;
  if (std::isfinite(plus.f) && std::isfinite(minus.f)) {
    const double denom = plus.f - 2.0 * f0 + minus.f;
    if (denom > 0.0) {
      double x = 0.5 * s * (minus.f - plus.f) / denom;
      x = std::clamp(x, -2.0 * s, 2.0 * s);
      if (std::abs(std::abs(x) - s) > 0.05 * s && std::abs(x) > min_step_) {
        Try v = eval(x);
        if (v.f < best.f) best = v;
      }
    }
  }
  if (!(best.f < f0 - 1e-12 * std::abs(f0))) {
    step = 0.5 * s;
    return false;
  }
  c.p[k] = p0 + best.x * dir;
  c.t[k] = best.in.arrival;
  c.profile[k] = best.in.profile;
  c.hold[k - 1] = best.in.hold;
  c.t[k + 1] = best.out.arrival;
  c.profile[k + 1] = best.out.profile;
  c.hold[k] = best.out.hold;
  step = std::max(2.0 * std::abs(best.x), min_step_);
  return true;
}

void Refinement::visit(std::size_t k) {
  Chain& c = cur_;
  // The arrival at k may have changed with the visit before: re-derive the leg out of k.
  const EdgeCost base = leg(c.p[k], c.p[k + 1], c.t[k]);
  if (!base.arrival.finite()) {
    // The earlier arrival at k made the next leg infeasible (feasibility that changes in
    // time): go back to the last complete chain and on with the next sweep.
    cur_ = best_;
    step_.assign(cur_.p.size(), 0.0);
    for (std::size_t i = 1; i + 1 < cur_.p.size(); ++i)
      step_[i] = 0.25 * (cur_.p[i + 1] - cur_.p[i - 1]).norm();
    k_ = cur_.p.size();  // ends the sweep
    return;
  }
  c.t[k + 1] = base.arrival;
  c.profile[k + 1] = base.profile;
  c.hold[k] = base.hold;
  if (try_drop(k)) {
    moved_in_sweep_ = true;
    return;  // k is now the next waypoint
  }
  if (sweeps_ > 0) {
    const Vec2 chord = c.p[k + 1] - c.p[k - 1];
    const double len = chord.norm();
    if (len > 0.0 && step_[k] >= min_step_) {
      const Vec2 normal{-chord.y() / len, chord.x() / len};
      if (try_move(k, normal, step_[k])) moved_in_sweep_ = true;
    }
  }
  ++k_;
}

void Refinement::end_sweep() {
  // After a full sweep every arrival of cur_ is exact (each visit re-derived the next one).
  if (earlier(cur_.t.back(), best_.t.back())) best_ = cur_;
  const double hi = best_.t.back().hi;
  const double gain = sweep_start_hi_ - hi;
  ++level_sweeps_;
  const bool first = sweeps_ == 0;
  ++sweeps_;
  bool steps_left = false;
  for (std::size_t i = 1; i + 1 < cur_.p.size(); ++i) steps_left |= step_[i] >= min_step_;
  if (first) {
    // After the drop sweep: the moves start at a quarter of each waypoint's chord.
    for (std::size_t i = 1; i + 1 < cur_.p.size(); ++i)
      step_[i] = 0.25 * (cur_.p[i + 1] - cur_.p[i - 1]).norm();
    steps_left = cur_.p.size() > 2;
  }
  stalled_sweeps_ = gain < 0.25 * tolerance_ ? stalled_sweeps_ + 1 : 0;
  const bool level_done = !first && (!steps_left || stalled_sweeps_ >= kStallSweeps ||
                                     level_sweeps_ >= kMaxLevelSweeps);
  sweep_start_hi_ = hi;
  moved_in_sweep_ = false;
  k_ = 1;
  if (!level_done) return;
  // The level has converged: stop when it gained too little, else split the long legs.
  const double level_gain = level_start_hi_ - hi;
  if ((levels_ > 0 && level_gain < tolerance_) || levels_ >= kMaxLevels) {
    finish(RefineStatus::converged);
    return;
  }
  Chain next;
  std::vector<double> steps;
  const Chain& b = best_;
  for (std::size_t i = 0; i < b.p.size(); ++i) {
    next.p.push_back(b.p[i]);
    if (i + 1 == b.p.size()) break;
    const double len = (b.p[i + 1] - b.p[i]).norm();
    if (len > finest_leg_) next.p.push_back(0.5 * (b.p[i] + b.p[i + 1]));
  }
  if (next.p.size() == b.p.size()) {  // every leg is as short as it may be
    finish(RefineStatus::converged);
    return;
  }
  if (!evaluate(next)) {  // a split leg infeasible where the whole one was not: keep best
    finish(RefineStatus::converged);
    return;
  }
  if (earlier(next.t.back(), best_.t.back())) best_ = next;
  cur_ = std::move(next);
  step_.assign(cur_.p.size(), 0.0);
  for (std::size_t i = 1; i + 1 < cur_.p.size(); ++i)
    step_[i] = 0.25 * (cur_.p[i + 1] - cur_.p[i - 1]).norm();
  ++levels_;
  level_sweeps_ = 0;
  stalled_sweeps_ = 0;
  level_start_hi_ = sweep_start_hi_ = best_.t.back().hi;
}

SearchResult Refinement::result() const {
  SearchResult r = graph_;
  RefinementReport rep;
  rep.status = to_string(status_ == RefineStatus::running ? RefineStatus::running : status_);
  rep.graph_arrival = graph_.arrival;
  rep.refined_arrival = graph_.arrival;
  rep.graph_waypoints = graph_.path.size();
  rep.refined_waypoints = graph_.path.size();
  rep.work = work_;
  rep.budget_cmc = budget_cmc_;
  rep.sweeps = sweeps_;
  rep.levels = levels_;
  if (have_best_ && earlier(best_.t.back(), graph_arrival_) &&
      earlier(best_.t.back(), graph_.arrival)) {
    r.path.clear();
    const std::size_t n = best_.p.size();
    for (std::size_t i = 0; i < n; ++i) {
      Waypoint w;
      w.position = best_.p[i];
      w.vertex = i == 0 ? graph_.path.front().vertex
                        : (i + 1 == n ? graph_.path.back().vertex : kNoVertex);
      w.arrival = best_.t[i];
      w.profile = best_.profile[i];
      w.hold = best_.hold[i];
      r.path.push_back(w);
    }
    r.arrival = best_.t.back();
    rep.improved = true;
    rep.refined_arrival = r.arrival;
    rep.refined_waypoints = n;
  }
  r.refinement = rep;
  return r;
}

SearchResult refine_route(const PlanningProblem& problem, SearchResult graph,
                          const CancelChecker& cancel) {
  Refinement r(problem, std::move(graph));
  r.step(0, cancel);
  return r.result();
}

}  // namespace meander
