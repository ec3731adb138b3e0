#include "search.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace meander {

namespace {

std::string fmt_point(const Vec2& p) {
  std::ostringstream o;
  o << "(" << p.x() << ", " << p.y() << ")";
  return o.str();
}

}  // namespace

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

EdgeCost cost_edge(const EdgeCostModel& model, const UncertaintyModel& uncertainty,
                   const Expansion& x, std::size_t i, CostCounters& counters) noexcept {
  return model.robust_cost(x.from_position, x.edges[i].to_position, x.depart, uncertainty,
                           counters);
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
  const auto start = g.nearest_vertex(problem_.start);
  const auto goal = g.nearest_vertex(problem_.goal);
  if (!start) {
    status_ = SearchStatus::invalid_start;
    message_ = "start " + fmt_point(problem_.start) + " lies outside the planning domain";
    return;
  }
  if (g.vertex_in_land(*start)) {
    status_ = SearchStatus::invalid_start;
    message_ = "start " + fmt_point(problem_.start) + " lies on land";
    return;
  }
  if (!goal) {
    status_ = SearchStatus::invalid_goal;
    message_ = "goal " + fmt_point(problem_.goal) + " lies outside the planning domain";
    return;
  }
  if (g.vertex_in_land(*goal)) {
    status_ = SearchStatus::invalid_goal;
    message_ = "goal " + fmt_point(problem_.goal) + " lies on land";
    return;
  }
  start_ = *start;
  goal_ = *goal;
  if (traits_.astar) {
    double c_max = 0.0, err_max = 0.0;
    for (int p = 0; p < cost_.profile_count(); ++p) {
      c_max = std::max(c_max, cost_.profile_field(p).max_speed());
      err_max = std::max(err_max, cost_.profile_field(p).max_error_speed());
    }
    h_scale_ = 1.0 / (uncertainty_.max_speed(problem_.vehicle_speed) +
                      uncertainty_.max_current(c_max, err_max));
  }

  const std::size_t n = g.vertex_count();
  d_lo_.assign(n, kInfinity);
  d_hi_.assign(n, kInfinity);
  key_.assign(n, kInfinity);
  parent_.assign(n, kNoVertex);
  profile_.assign(n, 0);
  d_lo_[start_] = d_hi_[start_] = problem_.depart_time;
  key_[start_] = problem_.depart_time + heuristic(start_);
  heap_.push_back({key_[start_], start_});
  std::push_heap(heap_.begin(), heap_.end(), std::greater<QueueEntry>());
}

double Search::heuristic(VertexId v) const noexcept {
  if (h_scale_ == 0.0) return 0.0;
  const GridGraph& g = *problem_.graph;
  return (g.position(v) - g.position(goal_)).norm() * h_scale_;
}

void Search::predicted_directions(VertexId u, std::vector<double>& dirs,
                                  std::uint64_t& cmc) const {
  dirs.clear();
  const VertexId p = parent_[u];
  if (p == kNoVertex) return;
  const GridGraph& g = *problem_.graph;
  const CurrentField& field = cost_.profile_field(profile_[u]);  // the band flown into u
  const Vec2 a = g.position(p), b = g.position(u);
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
  run_end(d_lo_[p], d_lo_[u]);
  if (d_hi_[p] != d_lo_[p] || d_hi_[u] != d_lo_[u]) run_end(d_hi_[p], d_hi_[u]);
  cmc += evals;
}

void Search::build_expansion(VertexId u, Expansion& out, std::vector<double>& dirs,
                             std::uint64_t& cmc) const {
  const GridGraph& g = *problem_.graph;
  // A cone of half-width 180 degrees keeps every edge.
  const bool prune = traits_.zermelo && u != start_ && problem_.search.dphi_max_rad < kPi;
  if (prune) predicted_directions(u, dirs, cmc);
  out.from = u;
  out.from_position = g.position(u);
  out.depart = {d_lo_[u], d_hi_[u]};
  out.edges.clear();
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
    message_ = "no route from " + fmt_point(problem_.start) + " to " + fmt_point(problem_.goal);
    message_ += traits_.robust && !uncertainty_.is_nominal()
                    ? " that is passable for every parameter set of the uncertainty box"
                    : "";
    if (traits_.zermelo) message_ += " within the Zermelo direction cone";
    if (counters_.past_coverage > 0)
      message_ += "; " + std::to_string(counters_.past_coverage) +
                  " edge costings ran past the current field's time coverage (a longer forecast, "
                  "or holding its last time, may give one)";
  }
  return false;
}

void Search::complete_expansion(const Expansion& x, const EdgeCost* costs,
                                const CostCounters& work) {
  if (!expansion_open_) throw std::logic_error("search: complete_expansion without expansion");
  expansion_open_ = false;
  counters_ += work;
  for (std::size_t i = 0; i < x.edges.size(); ++i) {
    const VertexId v = x.edges[i].to;
    const Interval& a = costs[i].arrival;
    if (a.hi < d_hi_[v]) {
      d_lo_[v] = a.lo;
      d_hi_[v] = a.hi;
      parent_[v] = x.from;
      profile_[v] = static_cast<unsigned char>(costs[i].profile);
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
  if (status_ != SearchStatus::found) return r;
  const GridGraph& g = *problem_.graph;
  r.arrival = {d_lo_[goal_], d_hi_[goal_]};
  for (VertexId v = goal_; v != kNoVertex; v = parent_[v]) {
    r.path.push_back({g.position(v), v, {d_lo_[v], d_hi_[v]},
                      parent_[v] == kNoVertex ? -1 : static_cast<int>(profile_[v])});
    if (r.path.size() > g.vertex_count()) throw std::logic_error("search: parent cycle");
  }
  std::reverse(r.path.begin(), r.path.end());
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
