// Continuous route refinement (issue 14, domain/route_refine.hpp): against known optima
// (closed forms in a uniform current and a linear shear; the benchmark's continuous optimum,
// computed independently by scripts/zermelo_reference.py into tests/data/zermelo_reference.json),
// and its contracts: never worse than the graph route, the interval re-derived by the same edge
// model, slices and cancellation, `refine.enabled = false`.
#include "domain/fields.hpp"
#include "domain/grid_graph.hpp"
#include "domain/paper_problem.hpp"
#include "domain/planner.hpp"
#include "domain/route_refine.hpp"
#include "domain/zermelo.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string>

using namespace meander;

namespace {

nlohmann::json reference() {
  std::ifstream in(std::string(MEANDER_SOURCE_DIR) + "/tests/data/zermelo_reference.json");
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

Vec2 vec(const nlohmann::json& a) { return {a.at(0).get<double>(), a.at(1).get<double>()}; }

PlanningProblem problem_in(std::shared_ptr<const CurrentField> field, const Rect& box,
                           double spacing, double speed, Vec2 start, Vec2 goal,
                           Algorithm a = Algorithm::astar_tve) {
  PlanningProblem p;
  p.field = std::move(field);
  p.graph = std::make_shared<GridGraph>(box, spacing, 16);
  p.vehicle_speed = speed;
  p.search.algorithm = a;
  p.start = start;
  p.goal = goal;
  return p;
}

/// The arrival of `path` re-derived leg by leg with an edge model built here the way the
/// refinement documents its own: the search's, legs integrated in sub-steps of at most a grid
/// spacing.
Interval rederive(const PlanningProblem& p, const std::vector<Waypoint>& path) {
  CostSettings c = p.cost;
  c.max_substep_length = p.graph->spacing();
  const EdgeCostModel model(profile_fields(p), p.vehicle_speed, c, p.robust, p.keep_out);
  const UncertaintyModel u = search_uncertainty(p);
  Interval t{p.depart_time, p.depart_time};
  CostCounters counters;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    REQUIRE(p.graph->segment_clear(path[i].position, path[i + 1].position));
    t = model.robust_cost(path[i].position, path[i + 1].position, t, u, counters).arrival;
  }
  return t;
}

}  // namespace

TEST_CASE("in a uniform current the refined route is the straight line, to 0.1 %",
          "[refine][closed_form]") {
  const nlohmann::json ref = reference();
  int cases = 0;
  for (const auto& c : ref.at("closed_form")) {
    if (c.at("field") != "uniform") continue;
    const auto& q = c.at("params");
    const Vec2 cur{q.at("u").get<double>(), q.at("v").get<double>()};
    const double V = q.at("speed").get<double>();
    const Vec2 a = vec(c.at("start")), b = vec(c.at("goal"));
    // The closed form itself, restated: |d| / (c.e + sqrt(V^2 - (c x e)^2)).
    const Vec2 e = (b - a).normalized();
    const double want = (b - a).norm() / (cur.dot(e) + std::sqrt(V * V - std::pow(cross(cur, e), 2)));
    REQUIRE(want == Approx(c.at("optimal_time").get<double>()).epsilon(1e-12));
    // A grid the goal direction is no grid angle of: shifted start, 0.3 spacing.
    const Vec2 a2 = a + Vec2(0.05, 0.13);
    const double want2 =
        (b - a2).norm() /
        (cur.dot((b - a2).normalized()) +
         std::sqrt(V * V - std::pow(cross(cur, (b - a2).normalized()), 2)));
    const PlanningProblem p = problem_in(std::make_shared<UniformField>(cur),
                                         Rect{-1.0, 11.0, -4.0, 4.0}, 0.3, V, a2, b);
    PlanningProblem off = p;
    off.refine.enabled = false;
    const SearchResult graph = solve(off);
    const SearchResult r = solve(p);
    REQUIRE(r.status == SearchStatus::found);
    REQUIRE(r.refinement);
    CHECK(r.arrival.hi - r.depart_time == Approx(want2).epsilon(1e-3));
    CHECK(r.arrival.hi <= graph.arrival.hi);
    ++cases;
  }
  CHECK(cases == 3);
}

TEST_CASE("in a linear shear the refined route reaches the closed-form optimum to 0.1 %",
          "[refine][closed_form]") {
  const nlohmann::json ref = reference();
  int cases = 0;
  for (const auto& c : ref.at("closed_form")) {
    if (c.at("field") != "linear_shear") continue;
    const double s = c.at("params").at("s").get<double>();
    const double V = c.at("params").at("speed").get<double>();
    const Vec2 a = vec(c.at("start")), b = vec(c.at("goal"));
    const double want = c.at("optimal_time").get<double>();
    Eigen::Matrix2d A;
    A << 0.0, s, 0.0, 0.0;  // u = s y
    const Rect box{-1.0, 11.0, -3.0, 6.0};
    const PlanningProblem p = problem_in(
        std::make_shared<LinearField>(Vec2(0.0, 0.0), A, Vec2(0.0, 0.0), box), box, 0.1, V, a, b);
    PlanningProblem off = p;
    off.refine.enabled = false;
    const SearchResult graph = solve(off);
    const SearchResult r = solve(p);
    REQUIRE(r.status == SearchStatus::found);
    INFO("graph " << graph.arrival.hi << ", refined " << r.arrival.hi << ", optimum " << want);
    CHECK(r.arrival.hi == Approx(want).epsilon(1e-3));
    CHECK(r.arrival.hi >= want * (1.0 - 1e-4));  // no route beats the optimum
    ++cases;
  }
  CHECK(cases >= 2);
}

TEST_CASE("on the benchmark the refined nominal arrival is within 1 % of the continuous optimum",
          "[refine][benchmark]") {
  const nlohmann::json ref = reference();
  REQUIRE(ref.at("starts").size() == paper_starts().size());
  for (const auto& s : ref.at("starts")) {
    const Vec2 start = vec(s.at("start"));
    const double optimum = s.at("optimal_time").get<double>();
    const PlanningProblem p = paper_problem(Algorithm::zastar_tve, start, 0.0);
    const SearchResult graph = run_search(p);
    const SearchResult r = refine_route(p, graph);
    REQUIRE(r.refinement);
    INFO(s.at("name").get<std::string>() << ": graph " << graph.arrival.hi << ", refined "
                                         << r.arrival.hi << ", optimum " << optimum);
    CHECK(r.arrival.hi <= optimum * 1.01);
    CHECK(r.arrival.hi >= optimum * (1.0 - 1e-3));
    CHECK(r.refinement->improved);
    // Within the search's own work: the budget is its current-model calls.
    CHECK(r.refinement->work.cmc <= graph.counters.cmc + 20000);
    // The arrival is the route's, re-derived by the same edge model.
    const Interval again = rederive(p, r.path);
    CHECK(again.hi == Approx(r.arrival.hi).epsilon(1e-12));
  }
}

TEST_CASE("the robust refinement lowers the worst case and its interval is re-derived",
          "[refine][robust]") {
  // The independent lower bound on any route's d+ (scripts/zermelo_reference.py
  // --robust-bound 0.05: the latest of the parameter sets' own continuous optima).
  const nlohmann::json ref = reference();
  std::map<std::string, double> bound;
  REQUIRE(ref.contains("robust_lower_bound"));
  REQUIRE(ref.at("robust_lower_bound").at("relative_bound").get<double>() == 0.05);
  for (const auto& s : ref.at("robust_lower_bound").at("starts"))
    bound[s.at("name").get<std::string>()] = s.at("lower_bound").get<double>();
  REQUIRE(bound.size() == paper_starts().size());
  for (const auto& sp : paper_starts()) {
    const PlanningProblem p = paper_problem(Algorithm::rzastar_tve, sp.position, 0.05);
    const SearchResult graph = run_search(p);
    const SearchResult r = refine_route(p, graph);
    REQUIRE(r.refinement);
    INFO(sp.name << ": graph " << graph.arrival.hi << ", refined " << r.arrival.hi);
    CHECK(r.arrival.hi < graph.arrival.hi);
    CHECK(r.arrival.lo <= r.arrival.hi);
    const Interval again = rederive(p, r.path);
    CHECK(again.lo == Approx(r.arrival.lo).epsilon(1e-12));
    CHECK(again.hi == Approx(r.arrival.hi).epsilon(1e-12));
    for (std::size_t i = 0; i < r.path.size(); ++i)
      CHECK(r.path[i].arrival.lo <= r.path[i].arrival.hi);
    CHECK(r.path.front().position == p.start);
    CHECK(r.path.back().position == p.goal);
    // No route beats the bound (the bound's smoothing and the legs' integration are far
    // inside 1e-4). From SP1, SP3 and SP4 the refinement reaches it to 0.1 %, so there no
    // route could do noticeably better; from SP2 and SP5 the bound is not tight (the worst
    // case switches parameter sets along the route).
    const double lb = bound.at(sp.name);
    INFO("lower bound " << lb);
    CHECK(r.arrival.hi >= lb * (1.0 - 1e-4));
    const std::string n = sp.name;
    if (n == "SP1" || n == "SP3" || n == "SP4") CHECK(r.arrival.hi <= lb * 1.001);
  }
}

TEST_CASE("refinement in slices gives the one-go result; cancelled, it keeps a valid route",
          "[refine][slices]") {
  const PlanningProblem p = paper_problem(Algorithm::rzastar_tve, paper_starts()[4].position, 0.05);
  const SearchResult graph = run_search(p);
  const SearchResult once = refine_route(p, graph);
  Refinement sliced(p, graph);
  int slices = 0;
  while (sliced.step(5000) == RefineStatus::running) ++slices;
  CHECK(slices > 3);
  const SearchResult r = sliced.result();
  REQUIRE(r.path.size() == once.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    CHECK(r.path[i].position == once.path[i].position);
    CHECK(r.path[i].arrival.hi == once.path[i].arrival.hi);
  }
  CHECK(r.refinement->work.cmc == once.refinement->work.cmc);

  // Cancelled after a few slices: status cancelled, a route no worse than the graph's.
  Refinement cut(p, graph);
  const std::uint64_t half = once.refinement->work.cmc / 2;
  const auto cancel = [&] { return cut.work().cmc > half; };
  CHECK(cut.step(0, cancel) == RefineStatus::cancelled);
  const SearchResult c = cut.result();
  CHECK(std::string(c.refinement->status) == "cancelled");
  CHECK(c.arrival.hi <= graph.arrival.hi);
  if (c.refinement->improved)
    CHECK(rederive(p, c.path).hi == Approx(c.arrival.hi).epsilon(1e-12));
  else
    CHECK(c.arrival.hi == graph.arrival.hi);  // the graph route as the search costed it
}

TEST_CASE("refine.enabled = false returns the graph route unchanged; no route is skipped",
          "[refine]") {
  PlanningProblem p = paper_problem(Algorithm::zastar_tve, paper_starts()[1].position, 0.0);
  p.refine.enabled = false;
  const SearchResult graph = run_search(p);
  const SearchResult r = solve(p);
  CHECK_FALSE(r.refinement);
  REQUIRE(r.path.size() == graph.path.size());
  CHECK(r.arrival.hi == graph.arrival.hi);
  const SearchResult skipped = refine_route(p, graph);
  REQUIRE(skipped.refinement);
  CHECK(std::string(skipped.refinement->status) == "skipped");
  CHECK(skipped.arrival.hi == graph.arrival.hi);

  PlanningProblem on = p;
  on.refine.enabled = true;
  SearchResult none;
  none.status = SearchStatus::no_route;
  const SearchResult n = refine_route(on, none);
  CHECK(n.status == SearchStatus::no_route);
  CHECK(std::string(n.refinement->status) == "skipped");

  on.refine.work_fraction = 0.0;
  CHECK_THROWS_AS(Refinement(on, graph), std::invalid_argument);
}

TEST_CASE("a Zermelo shot in a uniform current flies straight to the goal", "[refine][zermelo]") {
  const UniformField f(Vec2(0.2, 0.1));
  std::uint64_t cmc = 0;
  // Heading that keeps the track on +x at speed 0.5: sin th = -0.1 / 0.5.
  const double th = std::asin(-0.2);
  const Vec2 goal(7.0, 0.0);
  const auto hit = zermelo_extremal(f, 0.5, Vec2(0.0, 0.0), 0.0, goal, th + 0.3, 0.05, 40.0, 1e-9,
                                    60, cmc);
  REQUIRE(hit);
  const double g = 0.2 + 0.5 * std::cos(th);
  CHECK(hit->closest_time == Approx(7.0 / g).epsilon(1e-9));
  CHECK(hit->track.front().heading_rad == Approx(th).epsilon(1e-7));
  CHECK(cmc > 0);
}

