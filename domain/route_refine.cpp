#include "route_refine.hpp"

#include <algorithm>
#include <cstdio>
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

void Refinement::Chain::erase(std::size_t k) {
  const auto at = [k](auto& v) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(k)); };
  at(p);
  at(t);
  at(profile);
  at(hold);
  at(step);
  at(tstep);
}

void Refinement::Chain::reset_steps() {
  step.assign(p.size(), 0.0);
  tstep.assign(p.size(), 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i)
    step[i] = tstep[i] = 0.25 * (p[i + 1] - p[i - 1]).norm();
}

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

  Chain c;
  for (const Waypoint& w : graph_.path) c.p.push_back(w.position);
  if (!evaluate(c)) {  // cannot happen for a route the search found; keep it as it is
    status_ = RefineStatus::skipped;
    return;
  }
  graph_arrival_ = c.t.back();
  best_ = c;
  have_best_ = true;
  const double trip = graph_arrival_.hi - problem_.depart_time;
  tolerance_ = rs.tolerance * std::max(trip, 1e-12);
  min_step_ = 1e-3 * h;
  finest_leg_ = rs.finest_leg_spacings * h;
  budget_cmc_ = std::max<std::uint64_t>(
      kMinBudgetCmc, static_cast<std::uint64_t>(rs.work_fraction * double(graph_.counters.cmc)));
  // Level 0 begins with a sweep that only drops waypoints (sweeps_ == 0).
  start_level(std::move(c));
  levels_ = 0;
}

void Refinement::start_level(Chain c) {
  c.reset_steps();
  cur_ = std::move(c);
  sweep_start_ = cur_;
  undo_.clear();
  k_ = 1;
  ++levels_;
  level_sweeps_ = 0;
  stalled_sweeps_ = 0;
  level_start_hi_ = sweep_start_hi_ = best_.t.back().hi;
}

EdgeCost Refinement::leg(const Vec2& a, const Vec2& b, const Interval& depart) {
  // The leg a move checked last is often the next visit's first: a one-entry memo.
  if (memo_valid_ && memo_a_ == a && memo_b_ == b && memo_depart_.lo == depart.lo &&
      memo_depart_.hi == depart.hi)
    return memo_;
  EdgeCost e = cost_leg(a, b, depart);
  memo_valid_ = true;
  memo_a_ = a;
  memo_b_ = b;
  memo_depart_ = depart;
  memo_ = e;
  return e;
}

EdgeCost Refinement::cost_leg(const Vec2& a, const Vec2& b, const Interval& depart) {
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

bool Refinement::next_leg_ok(std::size_t j, const Interval& tj) {
  if (j + 1 >= cur_.p.size()) return true;
  return leg(cur_.p[j], cur_.p[j + 1], tj).arrival.finite();
}

bool Refinement::evaluate(Chain& c) {
  const std::size_t n = c.p.size();
  c.t.assign(n, Interval{});
  c.profile.assign(n, -1);
  c.hold.assign(n, 0.0);
  c.step.resize(n, 0.0);
  c.tstep.resize(n, 0.0);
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
  // The earlier arrival must leave the leg after it feasible (feasibility changes in time).
  if (!next_leg_ok(k + 1, e.arrival)) return false;
  undo_.emplace_back(k, c);
  c.erase(k);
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
  const Try plus = eval(s), minus = eval(-s);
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
        const Try v = eval(x);
        if (v.f < best.f) best = v;
      }
    }
  }
  if (!(best.f < f0 - 1e-12 * std::abs(f0)) || !next_leg_ok(k + 1, best.out.arrival)) {
    step = 0.5 * s;
    return false;
  }
  const double grown = std::max(2.0 * std::abs(best.x), min_step_);
  undo_.emplace_back(k, c);
  c.p[k] = p0 + best.x * dir;
  c.t[k] = best.in.arrival;
  c.profile[k] = best.in.profile;
  c.hold[k - 1] = best.in.hold;
  c.t[k + 1] = best.out.arrival;
  c.profile[k + 1] = best.out.profile;
  c.hold[k] = best.out.hold;
  step = grown;
  return true;
}

void Refinement::visit(std::size_t k) {
  Chain& c = cur_;
  // The arrival at k may have changed with the visit before: re-derive the leg out of k.
  const EdgeCost base = leg(c.p[k], c.p[k + 1], c.t[k]);
  if (!base.arrival.finite()) {
    // An earlier change of this sweep made this leg infeasible at its new departure
    // (feasibility that changes in time): back up to before the latest change, halve that
    // waypoint's steps and go on after it. The sweep's start chain is feasible throughout.
    if (undo_.empty()) {  // cannot happen; end the sweep on its start chain
      cur_ = sweep_start_;
      k_ = cur_.p.size();
      return;
    }
    const std::size_t j = undo_.back().first;
    cur_ = std::move(undo_.back().second);
    undo_.pop_back();
    cur_.step[j] *= 0.5;
    cur_.tstep[j] *= 0.5;
    k_ = j + 1;
    return;
  }
  c.t[k + 1] = base.arrival;
  c.profile[k + 1] = base.profile;
  c.hold[k] = base.hold;
  if (try_drop(k)) return;  // k is now the next waypoint
  if (sweeps_ > 0) {
    const Vec2 chord = c.p[k + 1] - c.p[k - 1];
    const double len = chord.norm();
    if (len > 0.0) {
      if (c.step[k] >= min_step_) {
        const Vec2 normal{-chord.y() / len, chord.x() / len};
        double s = c.step[k];
        const bool moved = try_move(k, normal, s);
        cur_.step[k] = s;
        (void)moved;
      }
      // Along the chord only on the first level: after a split the points are where the
      // coarse route bends, and sliding them along it changes little.
      if (levels_ == 1 && c.tstep[k] >= min_step_) {
        const Vec2 along = c.p[k + 1] - c.p[k - 1];
        const double alen = along.norm();
        double s = c.tstep[k];
        if (alen > 0.0) try_move(k, along / alen, s);
        cur_.tstep[k] = s;
      }
    }
  }
  ++k_;
}

void Refinement::end_sweep() {
  // After a full sweep every arrival of cur_ is exact (each visit re-derived the next one).
#ifdef RR_DEBUG
  std::fprintf(stderr, "sweep %d level %d n %zu cur %.6f best %.6f\n", sweeps_, levels_,
               cur_.p.size(), cur_.t.back().hi, best_.t.back().hi);
#endif
  if (earlier(cur_.t.back(), best_.t.back())) best_ = cur_;
  const double hi = best_.t.back().hi;
  const double gain = sweep_start_hi_ - hi;
  ++level_sweeps_;
  const bool first = sweeps_ == 0;
  ++sweeps_;
  if (first) cur_.reset_steps();  // after the drop sweep the moves start at a quarter chord
  bool steps_left = false;
  for (std::size_t i = 1; i + 1 < cur_.p.size(); ++i)
    steps_left |= cur_.step[i] >= min_step_ || (levels_ == 1 && cur_.tstep[i] >= min_step_);
  stalled_sweeps_ = gain < 0.25 * tolerance_ ? stalled_sweeps_ + 1 : 0;
  const bool level_done = !first && (!steps_left || stalled_sweeps_ >= kStallSweeps ||
                                     level_sweeps_ >= kMaxLevelSweeps);
  sweep_start_hi_ = hi;
  sweep_start_ = cur_;
  undo_.clear();
  k_ = 1;
  if (!level_done) return;
  // The level has converged: stop when it gained too little, else split the long legs.
  const double level_gain = level_start_hi_ - hi;
  if ((levels_ > 1 && level_gain < tolerance_) || levels_ >= kMaxLevels) {
    finish(RefineStatus::converged);
    return;
  }
  Chain next;
  const Chain& b = best_;
  for (std::size_t i = 0; i < b.p.size(); ++i) {
    next.p.push_back(b.p[i]);
    if (i + 1 == b.p.size()) break;
    if ((b.p[i + 1] - b.p[i]).norm() > finest_leg_) next.p.push_back(0.5 * (b.p[i] + b.p[i + 1]));
  }
  if (next.p.size() == b.p.size() || !evaluate(next)) {
    // Every leg is as short as it may be, or a split leg is infeasible where the whole one
    // was not (its midpoint reached at another time): keep the best.
    finish(RefineStatus::converged);
    return;
  }
  if (earlier(next.t.back(), best_.t.back())) best_ = next;
  start_level(std::move(next));
}

SearchResult Refinement::result() const {
  SearchResult r = graph_;
  RefinementReport rep;
  rep.status = to_string(status_);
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
