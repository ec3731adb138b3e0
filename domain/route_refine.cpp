#include "route_refine.hpp"

#include "zermelo.hpp"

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
      if (levels_ == 0 && c.tstep[k] >= min_step_) {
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
  if (earlier(cur_.t.back(), best_.t.back())) best_ = cur_;
  const double hi = best_.t.back().hi;
  const double gain = sweep_start_hi_ - hi;
  ++level_sweeps_;
  const bool first = sweeps_ == 0;
  ++sweeps_;
  if (first) {
    // After the drop sweep: seed with the Zermelo extremal near the route, once, and polish
    // that; else the moves start at a quarter chord.
    seeded_ = true;
    if (try_zermelo_seed()) {
      start_level(best_);
      sweeps_ = std::max(sweeps_, 1);
      return;
    }
    cur_.reset_steps();
  }
  bool steps_left = false;
  for (std::size_t i = 1; i + 1 < cur_.p.size(); ++i)
    steps_left |= cur_.step[i] >= min_step_ || (levels_ == 0 && cur_.tstep[i] >= min_step_);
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
  if ((levels_ > 0 && level_gain < tolerance_) || levels_ >= kMaxLevels) {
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

namespace {

/// The current of one parameter set q (uncertainty.hpp): c' = q.current(c), its gradient
/// scaled as the search's Zermelo prediction scales it. Sets that use the forecast's error
/// are not wrapped (their error has no gradient).
class ParameterSetField final : public CurrentField {
 public:
  ParameterSetField(const CurrentField& f, const Perturbation& q) : f_(f), q_(q) {}
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override {
    Vec2 c;
    const FieldStatus s = f_.velocity(x, y, t, c);
    if (s == FieldStatus::ok) out = q_.current(c);
    return s;
  }
  FieldStatus velocity_gradient(double x, double y, double t, Vec2& vel, FlowGradient& g,
                                unsigned long long& evaluations) const noexcept override {
    Vec2 c;
    const FieldStatus s = f_.velocity_gradient(x, y, t, c, g, evaluations);
    if (s != FieldStatus::ok) return s;
    const double fu = 1.0 + q_.a_u * (c.x() >= 0.0 ? 1.0 : -1.0);
    const double fv = 1.0 + q_.a_v * (c.y() >= 0.0 ? 1.0 : -1.0);
    g = FlowGradient{g.u_x * fu, g.u_y * fu, g.v_x * fv, g.v_y * fv};
    vel = q_.current(c);
    return s;
  }
  double max_speed() const noexcept override {
    return (1.0 + std::max(std::abs(q_.a_u), std::abs(q_.a_v))) * f_.max_speed() +
           std::hypot(q_.b_u, q_.b_v);
  }
  double time_scale() const noexcept override { return f_.time_scale(); }
  std::string describe() const override { return f_.describe(); }

 private:
  const CurrentField& f_;
  Perturbation q_;
};

}  // namespace

bool Refinement::try_zermelo_seed() {
  const Chain b = best_;
  if (b.p.size() < 2) return false;
  for (const double h : b.hold)
    if (h > 0.0) return false;  // a route that holds is no Zermelo extremal
  const std::vector<const CurrentField*> fields = profile_fields(problem_);
  const int prof = b.profile.size() > 1 && b.profile[1] >= 0 ? b.profile[1] : 0;
  const CurrentField& f = *fields[static_cast<std::size_t>(prof)];
  // The extremals tried. For a robust problem first those of the parameter set with the
  // slowest vehicle and the strongest current (the worst case is mostly its), flown at that
  // speed and at 6, 12 and 18 % less: an extremal rides the edge of what its own speed can
  // cross, and a later start in the departure interval meets a current a little different,
  // so the robust route needs a margin the nominal extremal lacks. Then the nominal one.
  struct Seed {
    Perturbation q;
    double speed_factor;
  };
  std::vector<Seed> seeds;
  if (!uncertainty_.is_nominal()) {
    const double V0 = problem_.vehicle_speed;
    const Perturbation* worst = nullptr;
    for (const Perturbation& q : uncertainty_.sets()) {
      if (q.uses_forecast_error()) continue;
      if (!worst || q.speed(V0) < worst->speed(V0) ||
          (q.speed(V0) == worst->speed(V0) && q.a_u + q.a_v + std::abs(q.b_u) + std::abs(q.b_v) >
                                                  worst->a_u + worst->a_v + std::abs(worst->b_u) +
                                                      std::abs(worst->b_v)))
        worst = &q;
    }
    if (worst)
      for (const double m : {1.0, 0.94, 0.88, 0.82}) seeds.push_back({*worst, m});
  }
  seeds.push_back({Perturbation{}, 1.0});
  const double h = problem_.graph->spacing();
  const double trip = b.t.back().hi - problem_.depart_time;
  const Vec2 e = (b.p[1] - b.p[0]).normalized();
  bool improved = false;
  for (const Seed& sd : seeds) {
    if (work_.cmc >= budget_cmc_) break;
    const Perturbation& q = sd.q;
    const ParameterSetField pf(f, q);
    const double V = sd.speed_factor * q.speed(problem_.vehicle_speed);
    Vec2 c0;
    std::uint64_t cmc = 1;
    if (pf.velocity(b.p[0].x(), b.p[0].y(), problem_.depart_time, c0) != FieldStatus::ok) {
      work_.cmc += cmc;
      continue;
    }
    const auto seed = track_keeping_heading(e, c0, V);
    if (!seed) {
      work_.cmc += cmc;
      continue;
    }
    double dt = std::min(h / (V + pf.max_speed()), trip / 100.0);
    if (std::isfinite(f.time_scale())) dt = std::min(dt, 0.05 * f.time_scale());
    const auto shot = zermelo_extremal(pf, V, b.p[0], problem_.depart_time, b.p.back(), *seed,
                                       dt, problem_.depart_time + 1.5 * trip, 1e-3 * h, 60, cmc);
    work_.cmc += cmc;
    if (!shot) continue;
    Chain z;
    if (!chain_along(*shot, z)) continue;
    if (earlier(z.t.back(), best_.t.back())) {
      best_ = std::move(z);
      improved = true;
    }
  }
  return improved;
}

bool Refinement::chain_along(const ZermeloShot& shot, Chain& z) {
  const Vec2 start = best_.p.front(), goal = best_.p.back();
  // The shot's samples as waypoints, legs of about a finest leg, ending exactly at the goal; a
  // leg that cannot be flown straight (the track curves too much for a chord) is shortened to
  // fewer samples, down to one integration step.
  std::vector<Vec2> track;
  for (std::size_t i = 0; i <= shot.closest_step && i < shot.track.size(); ++i)
    track.push_back(shot.track[i].p);
  if (track.size() > 1 && (track.back() - goal).norm() < 0.5 * finest_leg_) track.pop_back();
  track.front() = start;
  track.push_back(goal);
  z = Chain{};
  z.p.push_back(track[0]);
  z.t.push_back({problem_.depart_time, problem_.depart_time});
  z.profile.push_back(-1);
  std::size_t at = 0;
  while (at + 1 < track.size()) {
    std::size_t next = at + 1;
    double run = 0.0;
    while (next + 1 < track.size() && run + (track[next + 1] - track[next]).norm() <= finest_leg_) {
      run += (track[next + 1] - track[next]).norm();
      ++next;
    }
    EdgeCost e;
    for (;;) {
      e = leg(track[at], track[next], z.t.back());
      if (e.arrival.finite() || next == at + 1) break;
      next = at + (next - at) / 2;
    }
    if (!e.arrival.finite()) return false;
    z.hold.push_back(e.hold);
    z.p.push_back(track[next]);
    z.t.push_back(e.arrival);
    z.profile.push_back(e.profile);
    at = next;
  }
  z.hold.push_back(0.0);
  z.step.assign(z.p.size(), 0.0);
  z.tstep.assign(z.p.size(), 0.0);
  return true;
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
