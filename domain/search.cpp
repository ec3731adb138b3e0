#include "search.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace meander {

namespace {



}  // namespace

const char* const kHoldHint =
    "Feasibility that changes in time can hide a route: holding at a vertex (cost.max_hold) "
    "may give one";

const char* to_string(SearchStatus s) noexcept {
  switch (s) {
    case SearchStatus::running: return "running";
    case SearchStatus::found: return "found";
    case SearchStatus::no_route: return "no_route";
    case SearchStatus::cancelled: return "cancelled";
    case SearchStatus::invalid_start: return "invalid_start";
    case SearchStatus::invalid_goal: return "invalid_goal";
  }
  return "unknown";
}

template <>
std::optional<SearchStatus> from_string<SearchStatus>(std::string_view text) noexcept {
  for (auto s : {SearchStatus::running, SearchStatus::found, SearchStatus::no_route,
                 SearchStatus::cancelled, SearchStatus::invalid_start, SearchStatus::invalid_goal})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

std::optional<double> track_keeping_heading(const Vec2& e, const Vec2& c, double speed) noexcept {
  const Vec2 n{-e.y(), e.x()};
  const double s = -c.dot(n) / speed;
  if (!(std::abs(s) < 1.0)) return std::nullopt;
  const Vec2 h = std::sqrt(1.0 - s * s) * e + s * n;
  return std::atan2(h.y(), h.x());
}

namespace {

/// Whether the vehicle can keep station at p at time t: in some profile the current there is
/// known and weaker than the vehicle's speed for every parameter set.
bool can_hold(const EdgeCostModel& model, const UncertaintyModel& uncertainty, const Vec2& p,
              double t, CostCounters& counters) noexcept {
  for (int k = 0; k < model.profile_count(); ++k) {
    Vec2 c, err;
    ++counters.cmc;
    if (model.profile_field(k).velocity_and_error(p.x(), p.y(), t, c, err) != FieldStatus::ok)
      continue;
    bool all = true;
    for (const auto& q : uncertainty.sets()) {
      const Vec2 cq = q.uses_forecast_error() ? q.current(c, err) : q.current(c);
      if (!(cq.norm() < q.speed(model.speed()))) {
        all = false;
        break;
      }
    }
    if (all) return true;
  }
  return false;
}

}  // namespace

EdgeCost cost_edge(const EdgeCostModel& model, const UncertaintyModel& uncertainty,
                   const Expansion& x, std::size_t i, CostCounters& counters) noexcept {
  const Vec2& a = x.from_position;
  const Vec2& b = x.edges[i].to_position;
  EdgeCost c = model.robust_cost(a, b, x.depart, uncertainty, counters);
  const CostSettings& s = model.cost_settings();
  if (c.arrival.finite() || !(s.max_hold > 0.0) || !x.depart.finite()) return c;
  const int steps = static_cast<int>(std::min(64.0, std::floor(s.max_hold / s.hold_step + 1e-9)));
  for (int k = 0; k <= steps; ++k) {
    const double h = k * s.hold_step;
    // Station kept at every step of the hold, at both ends of the departure interval.
    if (!can_hold(model, uncertainty, a, x.depart.lo + h, counters)) break;
    if (x.depart.hi != x.depart.lo && !can_hold(model, uncertainty, a, x.depart.hi + h, counters))
      break;
    if (k == 0) continue;
    EdgeCost r = model.robust_cost(a, b, {x.depart.lo + h, x.depart.hi + h}, uncertainty, counters);
    if (r.arrival.finite()) {
      r.hold = h;
      ++counters.holds;
      return r;
    }
  }
  return c;
}

void cost_expansion(const EdgeCostModel& model, const UncertaintyModel& uncertainty,
                    const Expansion& x, std::size_t begin, std::size_t end, EdgeCost* costs,
                    CostCounters& counters) noexcept {
  for (std::size_t i = begin; i < end; ++i) costs[i] = cost_edge(model, uncertainty, x, i, counters);
}

std::vector<const CurrentField*> profile_fields(const PlanningProblem& p) {
  if (!p.graph) throw std::invalid_argument("search: problem has no graph");
  if (p.dive_profiles.empty()) {
    if (!p.field) throw std::invalid_argument("search: problem has no current field");
    return {p.field.get()};
  }
  if (p.dive_profiles.size() > 255) throw std::invalid_argument("search: more than 255 dive profiles");
  std::vector<const CurrentField*> out;
  for (const auto& f : p.dive_profiles) {
    if (!f) throw std::invalid_argument("search: a dive profile has no current field");
    out.push_back(f.get());
  }
  return out;
}

UncertaintyModel search_uncertainty(const PlanningProblem& p) {
  return traits(p.search.algorithm).robust ? p.uncertainty : UncertaintyModel();
}

Search::Search(PlanningProblem problem)
    : problem_(std::move(problem)),
      traits_(traits(problem_.search.algorithm)),
      stop_at_goal_(problem_.search.stop_at_goal.value_or(traits_.stop_at_goal)),
      uncertainty_(search_uncertainty(problem_)),
      cost_(profile_fields(problem_), problem_.vehicle_speed, problem_.cost, problem_.robust,
            problem_.keep_out) {
  const auto& s = problem_.search;
  if (!(std::isfinite(s.dphi_max_rad) && s.dphi_max_rad > 0.0 && s.dphi_max_rad <= kPi))
    throw std::invalid_argument("search: dphi_max must lie in (0, 180] degrees");
  if (s.zermelo_steps < 1 || s.zermelo_steps > 63)
    throw std::invalid_argument("search: zermelo_steps must be between 1 and 63");
  if (!std::isfinite(problem_.depart_time))
    throw std::invalid_argument("search: departure time must be finite");

  const GridGraph& g = *problem_.graph;
  const VertexId n = g.vertex_count();
  const double tol = 1e-9 * g.spacing();
  const double radius = connector_radius(g);
  // A point in land (or missing data) in every dive profile at the departure time.
  auto on_land = [&](const Vec2& p) {
    for (int k = 0; k < cost_.profile_count(); ++k) {
      Vec2 c;
      if (cost_.profile_field(k).velocity(p.x(), p.y(), problem_.depart_time, c) !=
          FieldStatus::land)
        return false;
    }
    return true;
  };
  // A connector is kept when it is clear of the graph's land cells and of the land of at least
  // one profile (costing then rejects it in the others).
  const KeepOutSet* zones = cost_.keep_out();
  auto link_clear = [&](const Vec2& a, const Vec2& b) {
    if (!g.segment_clear(a, b)) return false;
    if (zones != nullptr && !zones->open_of_permanent_zones(a, b)) return false;
    for (int k = 0; k < cost_.profile_count(); ++k)
      if (cost_.profile_field(k).segment_clear(a, b)) return true;
    return false;
  };
  const auto start = g.nearest_vertex(problem_.start);
  const auto goal = g.nearest_vertex(problem_.goal);
  if (!start) {
    status_ = SearchStatus::invalid_start;
    message_ = "start " + format().point(problem_.start) + " lies outside the planning domain";
    return;
  }
  if (!goal) {
    status_ = SearchStatus::invalid_goal;
    message_ = "goal " + format().point(problem_.goal) + " lies outside the planning domain";
    return;
  }
  const bool start_is_vertex = (g.position(*start) - problem_.start).norm() <= tol;
  const bool goal_is_vertex = (g.position(*goal) - problem_.goal).norm() <= tol;
  goal_ = goal_is_vertex ? *goal : n;
  start_ = start_is_vertex ? *start : n + 1;
  if (!start_is_vertex && !goal_is_vertex &&
      (problem_.start - problem_.goal).norm() <= radius &&
      link_clear(problem_.start, problem_.goal))
    start_goal_link_ = true;
  auto walled = [&](const char* what, const Vec2& p, const std::vector<VertexId>& tried) {
    std::string m = std::string(what) + " " + format().point(p);
    if (on_land(p)) return m + " lies on land (or missing data) in every dive profile";
    // Name the keep-out zones that block connectors otherwise clear of land.
    std::vector<int> blocking;
    if (zones != nullptr)
      for (VertexId v : tried) {
        const Vec2 a = what[0] == 's' ? p : g.position(v), b = what[0] == 's' ? g.position(v) : p;
        if (!g.segment_clear(a, b)) continue;
        for (std::size_t z = 0; z < zones->zones().size(); ++z)
          if (zones->zones()[z].always_closed() && zones->zone_blocks(z, a, b) &&
              std::find(blocking.begin(), blocking.end(), int(z)) == blocking.end())
            blocking.push_back(int(z));
      }
    m += " is walled off: none of its " + std::to_string(tried.size()) +
         " connectors to the grid vertices within " + format().length(radius) + " is clear of ";
    if (blocking.empty()) return m + "land or forbidden cells";
    m += "land, forbidden cells and the keep-out zone";
    m += blocking.size() > 1 ? "s" : "";
    for (std::size_t i = 0; i < blocking.size(); ++i)
      m += (i ? ", '" : " '") + zones->zones()[std::size_t(blocking[i])].name + "'";
    return m;
  };
  // Joins the start (or goal) p to the graph; false, with the status and message set, when it
  // cannot be joined.
  auto join = [&](bool is_start, bool is_vertex, VertexId nearest, const Vec2& p,
                  std::vector<VertexId>& links) {
    const char* what = is_start ? "start" : "goal";
    const SearchStatus invalid = is_start ? SearchStatus::invalid_start : SearchStatus::invalid_goal;
    if (is_vertex) {
      if (!g.vertex_in_land(nearest)) return true;
      status_ = invalid;
      message_ = std::string(what) + " " + format().point(p) + " lies on land";
      return false;
    }
    const auto near = g.vertices_near(p, radius);
    for (VertexId v : near)
      if (is_start ? link_clear(p, g.position(v)) : link_clear(g.position(v), p))
        links.push_back(v);
    std::sort(links.begin(), links.end());
    if (!links.empty() || start_goal_link_) return true;
    status_ = invalid;
    message_ = walled(what, p, near);
    return false;
  };
  if (!join(true, start_is_vertex, *start, problem_.start, start_links_) ||
      !join(false, goal_is_vertex, *goal, problem_.goal, goal_links_))
    return;
  if (traits_.astar) {
    double c_max = 0.0, err_max = 0.0;
    for (int p = 0; p < cost_.profile_count(); ++p) {
      c_max = std::max(c_max, cost_.profile_field(p).max_speed());
      err_max = std::max(err_max, cost_.profile_field(p).max_error_speed());
    }
    h_scale_ = 1.0 / (uncertainty_.max_speed(problem_.vehicle_speed) +
                      uncertainty_.max_current(c_max, err_max));
  }

  const std::size_t labels = std::size_t(n) + 2;  // grid vertices, virtual goal, virtual start
  d_lo_.assign(labels, kInfinity);
  d_hi_.assign(labels, kInfinity);
  key_.assign(labels, kInfinity);
  parent_.assign(labels, kNoVertex);
  profile_.assign(labels, 0);
  fail_.assign(labels, 0);
  if (problem_.cost.max_hold > 0.0) hold_.assign(labels, 0.0);
  d_lo_[start_] = d_hi_[start_] = problem_.depart_time;
  key_[start_] = problem_.depart_time + heuristic(start_);
  heap_.push_back({key_[start_], start_});
  std::push_heap(heap_.begin(), heap_.end(), std::greater<QueueEntry>());
}

double connector_radius(const GridGraph& g) noexcept {
  double longest = 0.0;
  for (const auto& o : g.offsets()) longest = std::max(longest, o.length);
  return 2.0 * std::max(longest, std::sqrt(2.0)) * g.spacing();
}

Vec2 Search::pos(VertexId v) const noexcept {
  const GridGraph& g = *problem_.graph;
  const VertexId n = g.vertex_count();
  if (v < n) return g.position(v);
  return v == n ? problem_.goal : problem_.start;
}

bool Search::links_goal(VertexId v) const noexcept {
  return std::binary_search(goal_links_.begin(), goal_links_.end(), v);
}

double Search::heuristic(VertexId v) const noexcept {
  if (h_scale_ == 0.0) return 0.0;
  return (pos(v) - pos(goal_)).norm() * h_scale_;
}

void Search::predicted_directions(VertexId u, std::vector<double>& dirs,
                                  std::uint64_t& cmc) const {
  dirs.clear();
  const VertexId p = parent_[u];
  if (p == kNoVertex) return;
  const CurrentField& field = cost_.profile_field(profile_[u]);  // the band flown into u
  const Vec2 a = pos(p), b = pos(u);
  const Vec2 e = (b - a).normalized();
  const int n = problem_.search.zermelo_steps;
  const auto& sets = uncertainty_.sets();
  const double V = problem_.vehicle_speed;

  // The nominal field is sampled once per node (position moving linearly in time along the
  // edge) and shared by every parameter set; Heun's method then only needs node values.
  struct Node {
    Vec2 c;
    FlowGradient grad;
  };
  Node nodes[64];
  const int m = n;  // 1..63, checked in the constructor
  unsigned long long evals = 0;  // the field interface counts in unsigned long long
  auto run_end = [&](double t0, double t1) {
    for (int k = 0; k <= m; ++k) {
      const double f = double(k) / m;
      const Vec2 x = a + f * (b - a);
      if (field.velocity_gradient(x.x(), x.y(), t0 + f * (t1 - t0), nodes[k].c, nodes[k].grad,
                                  evals) != FieldStatus::ok)
        return;
    }
    const double dt = (t1 - t0) / m;
    for (const auto& q : sets) {
      const double Vq = q.speed(V);
      const auto theta0 = track_keeping_heading(e, q.current(nodes[0].c), Vq);
      if (!theta0) continue;
      auto grad_q = [&](const Node& nd) {
        const double fu = 1.0 + q.a_u * (nd.c.x() >= 0.0 ? 1.0 : -1.0);
        const double fv = 1.0 + q.a_v * (nd.c.y() >= 0.0 ? 1.0 : -1.0);
        return FlowGradient{nd.grad.u_x * fu, nd.grad.u_y * fu, nd.grad.v_x * fv,
                            nd.grad.v_y * fv};
      };
      double th = *theta0;
      FlowGradient gk = grad_q(nodes[0]);
      for (int k = 0; k < m; ++k) {
        const FlowGradient gk1 = grad_q(nodes[k + 1]);
        const double r0 = zermelo_heading_rate(th, gk);
        const double pred = th + dt * r0;
        th += 0.5 * dt * (r0 + zermelo_heading_rate(pred, gk1));
        gk = gk1;
      }
      const Vec2 ground = Vq * Vec2{std::cos(th), std::sin(th)} + q.current(nodes[m].c);
      dirs.push_back(std::atan2(ground.y(), ground.x()));
    }
  };
  const double held = hold_.empty() ? 0.0 : hold_[u];  // the leg into u left p this late
  run_end(d_lo_[p] + held, d_lo_[u]);
  if (d_hi_[p] != d_lo_[p] || d_hi_[u] != d_lo_[u]) run_end(d_hi_[p] + held, d_hi_[u]);
  cmc += evals;
}

void Search::build_expansion(VertexId u, Expansion& out, std::vector<double>& dirs,
                             std::uint64_t& cmc) const {
  const GridGraph& g = *problem_.graph;
  const VertexId n = g.vertex_count();
  out.from = u;
  out.from_position = pos(u);
  out.depart = {d_lo_[u], d_hi_[u]};
  out.edges.clear();
  auto add = [&](VertexId v) {
    if (d_hi_[u] < d_hi_[v]) out.edges.push_back({v, pos(v)});
  };
  if (u >= n) {  // the virtual start (the virtual goal has no successors)
    if (u == n + 1) {
      for (VertexId v : start_links_) add(v);
      if (start_goal_link_) add(n);
    }
    return;
  }
  // A cone of half-width 180 degrees keeps every edge.
  const bool prune = traits_.zermelo && u != start_ && problem_.search.dphi_max_rad < kPi;
  if (prune) predicted_directions(u, dirs, cmc);
  const auto& offs = g.offsets();
  for (int k = 0; k < static_cast<int>(offs.size()); ++k) {
    const VertexId v = g.neighbour(u, k);
    if (v == kNoVertex || !(d_hi_[u] < d_hi_[v])) continue;
    if (prune && !dirs.empty()) {
      const double phi = offs[k].angle_rad;
      const double lim = problem_.search.dphi_max_rad;
      if (std::none_of(dirs.begin(), dirs.end(), [&](double d) {
            return std::abs(wrap_angle_rad(d - phi)) < lim;
          }))
        continue;
    }
    out.edges.push_back({v, g.position(v)});
  }
  // The goal connector is never pruned: the cone predicts the track, not where the goal is.
  if (goal_ == n && links_goal(u)) add(n);
}

void Search::peek_expansions(std::size_t max_count, std::vector<Expansion>& out,
                             const std::function<bool(VertexId, const Interval&)>& skip,
                             std::size_t max_visit) const {
  out.clear();
  if (status_ != SearchStatus::running || max_count == 0 || heap_.empty()) return;
  // Best-first walk of the heap's tree: the children of entry i are 2i+1 and 2i+2, and a
  // child is never smaller than its parent, so a small frontier yields entries in order.
  using Item = std::pair<QueueEntry, std::size_t>;
  auto later = [](const Item& a, const Item& b) { return a.first > b.first; };
  std::vector<Item> frontier{{heap_[0], 0}};
  std::vector<double> dirs;
  std::uint64_t cmc = 0;  // speculative work is not the search's: not counted
  std::size_t visited = 0;
  while (!frontier.empty() && out.size() < max_count) {
    std::pop_heap(frontier.begin(), frontier.end(), later);
    const auto [entry, i] = frontier.back();
    frontier.pop_back();
    for (std::size_t c : {2 * i + 1, 2 * i + 2})
      if (c < heap_.size()) {
        frontier.push_back({heap_[c], c});
        std::push_heap(frontier.begin(), frontier.end(), later);
      }
    if (entry.key != key_[entry.v]) continue;  // superseded
    if (stop_at_goal_ && entry.v == goal_) return;
    if (max_visit > 0 && visited++ == max_visit) return;
    if (skip && skip(entry.v, Interval{d_lo_[entry.v], d_hi_[entry.v]})) continue;
    out.emplace_back();
    build_expansion(entry.v, out.back(), dirs, cmc);
  }
}

bool Search::next_expansion(Expansion& out) {
  if (status_ != SearchStatus::running) return false;
  if (expansion_open_) throw std::logic_error("search: next_expansion before complete_expansion");
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<QueueEntry>());
    const QueueEntry top = heap_.back();
    heap_.pop_back();
    if (top.key != key_[top.v]) continue;  // superseded by a later decrease-key
    const VertexId u = top.v;
    key_[u] = kInfinity;  // BLACK
    if (stop_at_goal_ && u == goal_) {
      finish(SearchStatus::found);
      return false;
    }
    ++counters_.expanded;
    build_expansion(u, out, dirs_, counters_.cmc);
    expansion_open_ = true;
    return true;
  }
  if (d_hi_[goal_] < kInfinity) {
    finish(SearchStatus::found);
  } else {
    finish(SearchStatus::no_route);
    message_ = no_route_message();
  }
  return false;
}

std::string Search::no_route_message() const {
  const MessageFormat f = format();
  std::string m = "no route from " + f.point(problem_.start) + " to " + f.point(problem_.goal);
  if (traits_.robust && !uncertainty_.is_nominal())
    m += " that is passable for every parameter set of the uncertainty box";
  if (traits_.zermelo) m += " within the Zermelo direction cone";
  // The reached area: every vertex with an arrival. Its vertices nearest the goal are where
  // the search got stuck; why their edges could not be flown is the reason.
  const GridGraph& g = *problem_.graph;
  std::vector<std::pair<double, VertexId>> reached;
  for (VertexId v = 0; v < g.vertex_count(); ++v)
    if (d_hi_[v] < kInfinity) reached.push_back({(g.position(v) - problem_.goal).norm(), v});
  const std::size_t front = std::min<std::size_t>(reached.size(), 10);
  std::partial_sort(reached.begin(), reached.begin() + front, reached.end());
  unsigned char mask = 0;
  for (std::size_t i = 0; i < front; ++i) mask |= fail_[reached[i].second];
  const CostCounters& c = counters_;
  const std::uint64_t land = c.land_blocked + c.land_sampled;
  std::ostringstream o;
  o << m << ": ";
  // Land first: are start and goal in one water body of the grid at all (its edges, whatever
  // the times, plus the connectors)?
  {
    const VertexId n = g.vertex_count();
    // An edge is open to the flood fill when some profile's land and every zone closed at all
    // times leave it clear (the graph's own land is in neighbour()).
    const KeepOutSet* zones = cost_.keep_out();
    auto static_clear = [&](const Vec2& a, const Vec2& b) {
      if (zones != nullptr && !zones->open_of_permanent_zones(a, b)) return false;
      for (int k = 0; k < cost_.profile_count(); ++k)
        if (cost_.profile_field(k).segment_clear(a, b)) return true;
      return false;
    };
    auto water_body = [&](VertexId from, std::vector<unsigned char>& seen) {
      std::size_t count = 0;
      std::vector<VertexId> stack;
      auto visit = [&](VertexId v) {
        if (!seen[v]) {
          seen[v] = 1;
          stack.push_back(v);
        }
      };
      if (from < n) visit(from);
      for (VertexId v : from == n + 1 ? start_links_ : from == n ? goal_links_ : std::vector<VertexId>{})
        visit(v);
      while (!stack.empty()) {
        const VertexId u = stack.back();
        stack.pop_back();
        ++count;
        for (int k = 0; k < g.connectivity(); ++k) {
          const VertexId v = g.neighbour(u, k);
          if (v != kNoVertex && !seen[v] && static_clear(g.position(u), g.position(v))) visit(v);
        }
      }
      return count;
    };
    std::vector<unsigned char> from_start(n, 0), from_goal(n, 0);
    const std::size_t start_side = water_body(start_, from_start);
    bool joined = start_goal_link_ || (goal_ < n && from_start[goal_]);
    if (!joined && goal_ == n)
      joined = std::any_of(goal_links_.begin(), goal_links_.end(),
                           [&](VertexId v) { return from_start[v] != 0; });
    if (!joined) {
      const std::size_t goal_side = water_body(goal_, from_goal);
      no_route_kind_ = "separated_by_land";
      o << "land (or forbidden cells, or keep-out zones closed at all times) separates the "
           "start from the goal: no way through the grid's water joins them (the start's water "
           "holds "
        << start_side << " vertices, the goal's " << goal_side << ")";
      return o.str();
    }
  }
  if (reached.empty()) {
    o << "no connector out of the start can be flown";
    if (fail_[start_] & kFailCross) o << " (cross currents stronger than the vehicle)";
    else if (fail_[start_] & kFailCoverage) o << " (the current field's time coverage has ended)";
    else if (fail_[start_] & kFailLand) o << " (land)";
    else if (fail_[start_] & kFailKeepOut) o << " (keep-out zones)";
    no_route_kind_ = "start_walled_in";
    return o.str();
  }
  const VertexId nearest = reached.front().second;
  const double nearest_d = reached.front().first;
  if (mask & kFailCoverage) {
    no_route_kind_ = "coverage_ended";
    o << "the current field's time coverage ended before the route could be finished";
  } else if (mask & kFailCross) {
    no_route_kind_ = "cross_current";
    o << "cross currents stronger than the vehicle (" << f.speed(problem_.vehicle_speed);
    if (traits_.robust && !uncertainty_.is_nominal())
      o << " nominal, " << f.speed(uncertainty_.min_speed(problem_.vehicle_speed))
        << " at the uncertainty box's slowest, against its strongest currents";
    o << ") block the ways on from the reached area";
  } else if (mask & kFailLand) {
    no_route_kind_ = "land";
    o << "land (or missing data) walls in the reached area";
  } else if (mask & kFailKeepOut) {
    no_route_kind_ = "keep_out";
    o << "keep-out zones wall in the reached area";
  } else if (mask & kFailOutside) {
    no_route_kind_ = "outside_field";
    o << "the ways on from the reached area leave the current field's coverage";
  } else {
    no_route_kind_ = "unreachable";
    o << "the reached area has no edge on toward the goal";
  }
  const Vec2 where = g.position(nearest);
  o << " (" << reached.size() << " vertices reached; the nearest to the goal, " << f.point(where)
    << ", is " << f.length(nearest_d) << " from it, reached at " << f.time(d_hi_[nearest]);
  if (no_route_kind_ == "coverage_ended")
    o << "; nominal arrival estimate " << f.time(d_hi_[nearest] + nearest_d / problem_.vehicle_speed)
      << " at the vehicle's speed through still water";
  o << "). Edges not flown: " << c.cross_current << " cross current, " << c.past_coverage
    << " past the field's time coverage, " << land << " land, " << c.outside_space
    << " outside the field, " << c.keep_out_blocked << " keep-out";
  if (problem_.cost.max_hold <= 0.0 &&
      (no_route_kind_ == "cross_current" || no_route_kind_ == "keep_out"))
    o << ". " << kHoldHint;
  return o.str();
}

void Search::complete_expansion(const Expansion& x, const EdgeCost* costs,
                                const CostCounters& work) {
  if (!expansion_open_) throw std::logic_error("search: complete_expansion without expansion");
  expansion_open_ = false;
  counters_ += work;
  // Why edges out of x.from could not be flown, for the no-route reason.
  fail_[x.from] |= static_cast<unsigned char>((work.cross_current > 0 ? kFailCross : 0) |
                                              (work.past_coverage > 0 ? kFailCoverage : 0) |
                                              (work.land_blocked + work.land_sampled > 0 ? kFailLand : 0) |
                                              (work.outside_space > 0 ? kFailOutside : 0) |
                                              (work.keep_out_blocked > 0 ? kFailKeepOut : 0));
  for (std::size_t i = 0; i < x.edges.size(); ++i) {
    const VertexId v = x.edges[i].to;
    const Interval& a = costs[i].arrival;
    if (a.hi < d_hi_[v]) {
      d_lo_[v] = a.lo;
      d_hi_[v] = a.hi;
      parent_[v] = x.from;
      profile_[v] = static_cast<unsigned char>(costs[i].profile);
      if (!hold_.empty()) hold_[v] = costs[i].hold;
      key_[v] = a.hi + heuristic(v);
      heap_.push_back({key_[v], v});  // GRAY: insert, or decrease-key by superseding
      std::push_heap(heap_.begin(), heap_.end(), std::greater<QueueEntry>());
    }
  }
}

SearchStatus Search::step(std::size_t max_expansions, const CancelChecker& cancel) {
  std::size_t done = 0;
  while (status_ == SearchStatus::running && (max_expansions == 0 || done < max_expansions)) {
    if (cancel && cancel()) {
      cancel_search();
      break;
    }
    if (!next_expansion(scratch_)) break;
    scratch_costs_.resize(scratch_.edges.size());
    CostCounters work;
    cost_expansion(cost_, uncertainty_, scratch_, 0, scratch_.edges.size(), scratch_costs_.data(),
                   work);
    complete_expansion(scratch_, scratch_costs_.data(), work);
    ++done;
  }
  return status_;
}

void Search::cancel_search() noexcept {
  if (status_ == SearchStatus::running) {
    status_ = SearchStatus::cancelled;
    message_ = "search cancelled";
    expansion_open_ = false;
  }
}

Interval Search::label(VertexId v) const noexcept {
  if (v >= d_lo_.size()) return {};
  return {d_lo_[v], d_hi_[v]};
}

SearchResult Search::result() const {
  SearchResult r;
  r.status = status_;
  r.algorithm = problem_.search.algorithm;
  r.depart_time = problem_.depart_time;
  r.counters = counters_;
  r.message = message_;
  r.no_route_kind = no_route_kind_;
  if (status_ != SearchStatus::found) return r;
  const GridGraph& g = *problem_.graph;
  r.arrival = {d_lo_[goal_], d_hi_[goal_]};
  for (VertexId v = goal_; v != kNoVertex; v = parent_[v]) {
    r.path.push_back({pos(v), v < g.vertex_count() ? v : kNoVertex, {d_lo_[v], d_hi_[v]},
                      parent_[v] == kNoVertex ? -1 : static_cast<int>(profile_[v])});
    if (r.path.size() > std::size_t(g.vertex_count()) + 2)
      throw std::logic_error("search: parent cycle");
  }
  std::reverse(r.path.begin(), r.path.end());
  if (!hold_.empty())
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
      const VertexId next = r.path[i + 1].vertex != kNoVertex ? r.path[i + 1].vertex : goal_;
      r.path[i].hold = hold_[next];
    }
  r.path.front().position = problem_.start;  // exactly the mission's (a vertex is within 1e-9 h)
  r.path.back().position = problem_.goal;
  return r;
}

SearchResult run_search(const PlanningProblem& problem, const CancelChecker& cancel,
                        std::size_t slice_expansions) {
  Search s(problem);
  while (s.step(slice_expansions, cancel) == SearchStatus::running) {
  }
  return s.result();
}

}  // namespace meander
