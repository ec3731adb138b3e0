#include "route_refine.hpp"

#include "zermelo.hpp"

#include <algorithm>
#include <array>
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
// Half-widths of the stretches the sweeps move as one, in turn (sweep by sweep).
constexpr std::array<std::size_t, 3> kBlockHalfWidths{3, 6, 2};
// The first sweep that moves stretches (the single moves gain most at first, and cheaper).
constexpr int kFirstBlockSweep = 3;

// a strictly earlier than b: worst case first, then best case.
bool earlier(const Interval& a, const Interval& b) noexcept {
  return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo);
}

// A three-point parabolic line search from the objective f0 at 0 with step s: tries +s and
// -s, then the vertex of the parabola through the three (within +-2s, when it is a minimum and
// not one of the two already tried). Returns the best try, or a Try with f = f0 (no move) when
// none is lower. `eval(x)` returns a Try with its objective in `.f` (infinite: infeasible).
template <class Try, class Eval>
Try parabolic_search(double f0, double s, double min_step, Eval&& eval) {
  Try plus = eval(s), minus = eval(-s);
  const double f_plus = plus.f, f_minus = minus.f;
  Try best;
  best.f = f0;
  if (plus.f < best.f) best = std::move(plus);
  if (minus.f < best.f) best = std::move(minus);
  if (std::isfinite(f_plus) && std::isfinite(f_minus)) {
    const double denom = f_plus - 2.0 * f0 + f_minus;
    if (denom > 0.0) {
      double x = 0.5 * s * (f_minus - f_plus) / denom;
      x = std::clamp(x, -2.0 * s, 2.0 * s);
      if (std::abs(std::abs(x) - s) > 0.05 * s && std::abs(x) > min_step) {
        Try v = eval(x);
        if (v.f < best.f) best = std::move(v);
      }
    }
  }
  return best;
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
  at(bstep);
}

void Refinement::Chain::reset_steps() {
  step.assign(p.size(), 0.0);
  tstep.assign(p.size(), 0.0);
  bstep.assign(p.size(), 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i)
    step[i] = tstep[i] = bstep[i] = 0.25 * (p[i + 1] - p[i - 1]).norm();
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
  c.bstep.resize(n, 0.0);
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

void Refinement::finish(RefineStatus s) {
  // Out of budget mid-sweep: the moves of this sweep are kept when the chain they made,
  // re-derived whole (one chain's legs past the budget), is earlier. A cancel returns at once.
  if (s == RefineStatus::budget && sweeps_ > 0 && k_ > 1) {
    Chain c = cur_;
    if (evaluate(c) && earlier(c.t.back(), best_.t.back())) best_ = std::move(c);
  }
  status_ = s;
}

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
  const Try best = parabolic_search<Try>(f0, s, min_step_, eval);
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
    cur_.bstep[j] *= 0.5;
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
    // A stretch of the route moved as one: single waypoints cannot move a whole bend (each
    // move alone makes its neighbours' legs worse), so the sweeps also bow the waypoints
    // around k across their chord, the half-width cycling from sweep to sweep.
    // Stretches are centred one stretch apart (an overlap would move each waypoint several
    // times a sweep), so a sweep's block moves cost about what its single moves do.
    const std::size_t hw = kBlockHalfWidths[static_cast<std::size_t>(sweeps_) % kBlockHalfWidths.size()];
    if (sweeps_ >= kFirstBlockSweep && cur_.p.size() > 2 * hw + 2 && k % (2 * hw + 1) == hw % (2 * hw + 1) &&
        cur_.bstep[k] >= min_step_) {
      double s = cur_.bstep[k];
      try_block(k, hw, s);
      cur_.bstep[k] = s;
    }
  }
  ++k_;
}

// A three-point parabolic line search of the waypoints k - hw .. k + hw (those that exist),
// displaced across the chord from the waypoint before them to the one after them, weighted by
// a hat (1 at k, falling to 0 one past either end). The objective is the arrival at the
// waypoint after the stretch, the waypoints before it fixed.
bool Refinement::try_block(std::size_t k, std::size_t hw, double& step) {
  Chain& c = cur_;
  const std::size_t n = c.p.size();
  const std::size_t first = k > hw ? k - hw : 1;
  const std::size_t last = std::min(k + hw, n - 2);
  const std::size_t before = first - 1, after = last + 1;
  const Vec2 chord = c.p[after] - c.p[before];
  const double len = chord.norm();
  if (!(len > 0.0) || !c.t[before].finite()) {
    step *= 0.5;
    return false;
  }
  const Vec2 normal{-chord.y() / len, chord.x() / len};
  // The move is judged against the arrival at `after` as this sweep found it, not as the
  // sweep's earlier moves upstream have made it (the sweep re-derives arrivals only up to
  // k + 1; the one at `after` is still the sweep start's). So a stretch move may give back some
  // of what those moves gained, where that lets a whole bend move: a non-monotone step. It is
  // what takes robust SP5 out of the basin where monotone moves stall (11.135 at 3 and 10
  // times the budget with the current arrival as the reference, 11.038 and 10.942 with this
  // one). The result is the best chain at the end of any sweep, so a step back that does not
  // pay never reaches it.
  const double f0 = c.t[after].hi;
  struct Try {
    double x = 0.0;
    std::vector<Vec2> p;
    std::vector<EdgeCost> legs;  // legs[i]: into waypoint before + 1 + i
    double f = kInfinity;
  };
  auto eval = [&](double x) {
    Try t;
    t.x = x;
    for (std::size_t j = first; j <= last; ++j) {
      const double d = static_cast<double>(j > k ? j - k : k - j);
      t.p.push_back(c.p[j] + x * (1.0 - d / static_cast<double>(hw + 1)) * normal);
    }
    Interval at = c.t[before];
    Vec2 from = c.p[before];
    for (std::size_t j = first; j <= after; ++j) {
      const Vec2 to = j <= last ? t.p[j - first] : c.p[after];
      const EdgeCost e = leg(from, to, at);
      if (!e.arrival.finite()) return t;
      t.legs.push_back(e);
      at = e.arrival;
      from = to;
    }
    t.f = at.hi;
    return t;
  };
  const double s = step;
  const Try best = parabolic_search<Try>(f0, s, min_step_, eval);
  if (!(best.f < f0 - 1e-12 * std::abs(f0)) ||
      !next_leg_ok(after, best.legs.back().arrival)) {
    step = 0.5 * s;
    return false;
  }
  step = std::max(2.0 * std::abs(best.x), min_step_);
  undo_.emplace_back(k, c);
  for (std::size_t j = first; j <= last; ++j) c.p[j] = best.p[j - first];
  for (std::size_t j = first; j <= after; ++j) {
    const EdgeCost& e = best.legs[j - first];
    c.t[j] = e.arrival;
    c.profile[j] = e.profile;
    c.hold[j - 1] = e.hold;
  }
  return true;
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
    steps_left |= cur_.step[i] >= min_step_ || cur_.bstep[i] >= min_step_ ||
                  (levels_ == 0 && cur_.tstep[i] >= min_step_);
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
  if (!split_legs(best_, next)) {
    // Every leg is as short as it may be, or the chain cannot be flown with any of its legs
    // split (a midpoint reached at another time): keep the best.
    finish(RefineStatus::converged);
    return;
  }
  if (earlier(next.t.back(), best_.t.back())) best_ = next;
  start_level(std::move(next));
}

bool Refinement::split_legs(const Chain& b, Chain& next) {
  // Each leg longer than the finest leg is split at its midpoint when both halves can be
  // flown from the arrival the chain so far gives; otherwise it stays whole. Feasibility
  // changes in time, and in a robust problem a split gives the worst case one more choice of
  // parameter set, so splitting every leg blindly can make the chain infeasible.
  next = Chain{};
  next.p.push_back(b.p.front());
  next.t.push_back({problem_.depart_time, problem_.depart_time});
  next.profile.push_back(-1);
  bool any_split = false;
  for (std::size_t i = 0; i + 1 < b.p.size(); ++i) {
    const Vec2 a = b.p[i], c = b.p[i + 1];
    const Interval t = next.t.back();
    if ((c - a).norm() > finest_leg_) {
      const Vec2 m = 0.5 * (a + c);
      const EdgeCost e1 = leg(a, m, t);
      if (e1.arrival.finite()) {
        const EdgeCost e2 = leg(m, c, e1.arrival);
        if (e2.arrival.finite()) {
          next.hold.push_back(e1.hold);
          next.p.push_back(m);
          next.t.push_back(e1.arrival);
          next.profile.push_back(e1.profile);
          next.hold.push_back(e2.hold);
          next.p.push_back(c);
          next.t.push_back(e2.arrival);
          next.profile.push_back(e2.profile);
          any_split = true;
          continue;
        }
      }
    }
    const EdgeCost e = leg(a, c, t);
    if (!e.arrival.finite()) return false;
    next.hold.push_back(e.hold);
    next.p.push_back(c);
    next.t.push_back(e.arrival);
    next.profile.push_back(e.profile);
  }
  next.hold.push_back(0.0);
  next.step.assign(next.p.size(), 0.0);
  next.tstep.assign(next.p.size(), 0.0);
  next.bstep.assign(next.p.size(), 0.0);
  return any_split;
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
  const double h = problem_.graph->spacing();
  const double trip = b.t.back().hi - problem_.depart_time;
  const Vec2 e = (b.p[1] - b.p[0]).normalized();
  bool improved = false;

  // Shoots the extremal of parameter set q and, when its track can be flown as a chain of
  // legs, keeps that chain if it is earlier than the best so far.
  auto shoot = [&](const Perturbation& q) {
    const ParameterSetField pf(f, q);
    const double V = q.speed(problem_.vehicle_speed);
    Vec2 c0;
    std::uint64_t cmc = 1;
    if (pf.velocity(b.p[0].x(), b.p[0].y(), problem_.depart_time, c0) != FieldStatus::ok) {
      work_.cmc += cmc;
      return;
    }
    const auto seed = track_keeping_heading(e, c0, V);
    if (!seed) {
      work_.cmc += cmc;
      return;
    }
    double dt = std::min(h / (V + pf.max_speed()), trip / 100.0);
    if (std::isfinite(f.time_scale())) dt = std::min(dt, 0.05 * f.time_scale());
    const auto shot = zermelo_extremal(pf, V, b.p[0], problem_.depart_time, b.p.back(), *seed,
                                       dt, problem_.depart_time + 1.5 * trip, 1e-3 * h, 60, cmc);
    work_.cmc += cmc;
    if (!shot) return;
    Chain z;
    if (chain_along(*shot, z) && earlier(z.t.back(), best_.t.back())) {
      best_ = std::move(z);
      improved = true;
    }
  };

  if (!uncertainty_.is_nominal()) {
    // A robust problem: the worst case d+ is at least the earliest arrival of every single
    // parameter set, so the route to seed from is the extremal of the set whose own optimum is
    // latest, and which set that is depends on the route (from the benchmark's SP4 it is
    // (a_u, a_v) = (-, +), from SP5 (+, -)). Shoot the extremal of each set with the slowest
    // vehicle (the others' optima are earlier) and keep the earliest chain that can be flown.
    // Where none can (an extremal rides the edge of what its own speed can cross, and a later
    // start in the departure interval meets a current a little different), the descent starts
    // from the graph route.
    const double V0 = problem_.vehicle_speed;
    const double vmin = uncertainty_.min_speed(V0);
    for (const Perturbation& q : uncertainty_.sets()) {
      if (q.uses_forecast_error() || q.speed(V0) > vmin) continue;
      if (work_.cmc >= budget_cmc_) return improved;
      shoot(q);
    }
  }
  if (work_.cmc < budget_cmc_) shoot(Perturbation{});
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
    if (!e.arrival.finite()) {
      return false;
    }
    z.hold.push_back(e.hold);
    z.p.push_back(track[next]);
    z.t.push_back(e.arrival);
    z.profile.push_back(e.profile);
    at = next;
  }
  z.hold.push_back(0.0);
  z.step.assign(z.p.size(), 0.0);
  z.tstep.assign(z.p.size(), 0.0);
  z.bstep.assign(z.p.size(), 0.0);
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
