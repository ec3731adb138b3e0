#include "planner.hpp"

#include "route_refine.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <cctype>
#include <stdexcept>
#include <string>

namespace meander {

namespace {

// The registry: one row per search variant, in `Algorithm` order. Traits follow Tables I and II
// of the paper: {robust, astar, zermelo, stop_at_goal}.
constexpr PlannerInfo kPlanners[] = {
    {Algorithm::tve, "TVE", "tve", {false, false, false, false},
     "time-varying Dijkstra over the whole graph (Table I)", &solve_with_search},
    {Algorithm::astar_tve, "A*TVE", "astar_tve", {false, true, false, true},
     "TVE with an admissible travel-time heuristic, stops at the goal", &solve_with_search},
    {Algorithm::ztve, "ZTVE", "ztve", {false, false, true, true},
     "TVE with successor edges pruned to the Zermelo-predicted track cone", &solve_with_search},
    {Algorithm::zastar_tve, "ZA*TVE", "zastar_tve", {false, true, true, true},
     "A*TVE with Zermelo pruning", &solve_with_search},
    {Algorithm::rtve, "RTVE", "rtve", {true, false, false, false},
     "robust TVE: arrival intervals over the error bounds (Table I)", &solve_with_search},
    {Algorithm::rastar_tve, "RA*TVE", "rastar_tve", {true, true, false, true},
     "robust A*TVE", &solve_with_search},
    {Algorithm::rztve, "RZTVE", "rztve", {true, false, true, true},
     "robust ZTVE", &solve_with_search},
    {Algorithm::rzastar_tve, "RZA*TVE", "rzastar_tve", {true, true, true, true},
     "robust ZA*TVE (Table II)", &solve_with_search},
};

constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < std::size(kPlanners); ++i)
    if (static_cast<std::size_t>(kPlanners[i].algorithm) != i) return false;
  return true;
}
static_assert(in_enum_order(), "planner registry rows must follow the Algorithm enum's order");

std::string lower(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}

}  // namespace

SearchResult solve_with_search(const PlanningProblem& problem, const CancelChecker& cancel) {
  return run_search(problem, cancel);
}

// The one copy every lookup returns (so a row's address identifies it).
const std::vector<PlannerInfo>& planner_registry() noexcept {
  static const std::vector<PlannerInfo> all(std::begin(kPlanners), std::end(kPlanners));
  return all;
}

const PlannerInfo& planner_info(Algorithm a) {
  const auto i = static_cast<std::size_t>(a);
  if (i >= std::size(kPlanners))
    throw std::invalid_argument("planner: no registered search for algorithm value " +
                                std::to_string(i));
  return planner_registry()[i];
}

const PlannerInfo* find_planner(std::string_view text) noexcept {
  std::string t;
  try {
    t = lower(text);
  } catch (...) {  // allocation failure: nothing can match
    return nullptr;
  }
  for (const auto& p : planner_registry())
    if (t == lower(p.name) || t == p.key) return &p;
  return nullptr;
}

void explain_no_route(const PlanningProblem& problem, SearchResult& result,
                      const CancelChecker& cancel) {
  if (result.status != SearchStatus::no_route || !traits(problem.search.algorithm).robust ||
      problem.uncertainty.is_nominal())
    return;
  PlanningProblem nominal = problem;
  // The enum lists the four nominal forms first, then their robust forms in the same order.
  nominal.search.algorithm = static_cast<Algorithm>(static_cast<int>(problem.search.algorithm) - 4);
  const SearchResult r = planner_info(nominal.search.algorithm).solve(nominal, cancel);
  std::ostringstream o;
  if (r.status == SearchStatus::found) {
    o << "; a nominal route (" << name(nominal.search.algorithm)
      << ", no uncertainty) exists, arriving at " << MessageFormat{&problem.geo}.time(r.arrival.hi)
      << ": the uncertainty box is too wide for a route passable in every case";
    result.no_route_kind = "uncertainty";
  } else if (r.status == SearchStatus::no_route) {
    o << "; there is no nominal route either";
  } else {
    return;
  }
  result.message += o.str();
}

std::optional<CostSettings> automatic_holds(const PlanningProblem& problem) {
  if (problem.cost.max_hold > 0.0) return std::nullopt;
  double ts = kInfinity;
  for (const CurrentField* f : profile_fields(problem)) ts = std::min(ts, f->time_scale());
  const bool timed_zones = problem.keep_out && problem.keep_out->has_timed_zones();
  if (!(std::isfinite(ts) && ts > 0.0)) {
    if (!timed_zones) return std::nullopt;  // nothing changes in time: holding cannot help
    ts = 3600.0 * 4;  // steady field, zones with windows: 1 h steps (seconds) over 64 h
  }
  CostSettings c = problem.cost;
  c.hold_step = ts / 4.0;
  c.max_hold = 64.0 * c.hold_step;
  return c;
}

SearchResult solve_graph(const PlanningProblem& problem, const CancelChecker& cancel,
                         PlanningProblem* used_out) {
  PlanningProblem scratch;
  PlanningProblem& used = used_out ? *used_out : scratch;
  used = problem;
  const MessageFormat f{&problem.geo};
  auto run = [&](const PlanningProblem& p) {
    return planner_info(p.search.algorithm).solve(p, cancel);
  };
  SearchResult r = run(problem);
  if (r.status != SearchStatus::no_route) return r;
  PlanningProblem p = problem;
  std::string note;  // what the fallbacks found out
  // 1. The Zermelo cone is a heuristic: it may prune the only way (round a cape, say).
  if (traits(problem.search.algorithm).zermelo && problem.search.dphi_max_rad < kPi) {
    PlanningProblem wide = p;
    wide.search.dphi_max_rad = kPi;  // keeps every edge
    SearchResult w = run(wide);
    if (w.status == SearchStatus::found) {
      std::ostringstream o;
      o << "found only without the Zermelo cone (search.dphi_max_deg "
        << problem.search.dphi_max_rad * 180.0 / kPi
        << " pruned every way; every edge kept instead): " << r.message;
      w.message = o.str();
      w.counters += r.counters;
      used = wide;
      return w;
    }
    if (w.status == SearchStatus::no_route) {
      note += "; without the Zermelo cone there is no route either";
      p = wide;
      r.counters += w.counters;
    }
  }
  // 2. Feasibility that changes in time: hold.
  const std::string hint = std::string(". ") + kHoldHint;
  const auto at = r.message.find(hint);
  if (r.no_route_kind == "cross_current" || r.no_route_kind == "keep_out" ||
      r.no_route_kind == "start_walled_in") {
    if (const auto holds = automatic_holds(p)) {
      PlanningProblem held = p;
      held.cost = *holds;
      SearchResult h = run(held);
      if (h.status == SearchStatus::found) {
        std::size_t n = 0;
        for (const auto& w : h.path) n += w.hold > 0.0 ? 1 : 0;
        std::ostringstream o;
        o << "found only by holding at " << n << (n == 1 ? " waypoint" : " waypoints")
          << " (hold_time in route.json; the goto list cannot express a hold): without holding "
             "there is no route ("
          << (at == std::string::npos ? r.message : r.message.substr(0, at))
          << "); holds of up to " << f.duration(holds->max_hold) << " in steps of "
          << f.duration(holds->hold_step) << " were tried because cost.max_hold is 0";
        h.message = o.str();
        h.counters += r.counters;
        used = held;
        return h;
      }
      std::ostringstream o;
      o << "; holding up to " << f.duration(holds->max_hold) << " in steps of "
        << f.duration(holds->hold_step) << " does not give one either";
      note += o.str();
      if (at != std::string::npos) r.message.erase(at);
      r.counters += h.counters;
    }
  }
  r.message += note;
  explain_no_route(problem, r, cancel);
  return r;
}

SearchResult solve(const PlanningProblem& problem, const CancelChecker& cancel) {
  PlanningProblem used;
  SearchResult r = solve_graph(problem, cancel, &used);
  if (r.status != SearchStatus::found || !problem.refine.enabled) return r;
  if (cancel && cancel()) return r;
  return refine_route(used, std::move(r), cancel);
}

// The names search.hpp has always offered, read from the registry.

AlgorithmTraits traits(Algorithm a) noexcept {
  const auto i = static_cast<std::size_t>(a);
  return i < std::size(kPlanners) ? kPlanners[i].traits : AlgorithmTraits{false, false, false, false};
}

const char* name(Algorithm a) noexcept {
  const auto i = static_cast<std::size_t>(a);
  return i < std::size(kPlanners) ? kPlanners[i].name : "unknown";
}

std::optional<Algorithm> parse_algorithm(std::string_view text) noexcept {
  const PlannerInfo* p = find_planner(text);
  if (!p) return std::nullopt;
  return p->algorithm;
}

const std::vector<Algorithm>& all_algorithms() noexcept {
  static const std::vector<Algorithm> all = [] {
    std::vector<Algorithm> v;
    for (const auto& p : kPlanners) v.push_back(p.algorithm);
    return v;
  }();
  return all;
}

}  // namespace meander
