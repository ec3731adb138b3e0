// The planner registry and the shared paper-problem fixture.
#include "domain/paper_problem.hpp"
#include "domain/planner.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <set>
#include <string>

using namespace meander;

TEST_CASE("the planner registry lists every algorithm once, in enum order", "[planner]") {
  const auto& reg = planner_registry();
  REQUIRE(reg.size() == all_algorithms().size());
  std::set<std::string> names, keys;
  for (std::size_t i = 0; i < reg.size(); ++i) {
    const PlannerInfo& p = reg[i];
    INFO(p.name);
    CHECK(static_cast<std::size_t>(p.algorithm) == i);
    CHECK(all_algorithms()[i] == p.algorithm);
    CHECK(&planner_info(p.algorithm) == &reg[i]);
    CHECK(std::string(name(p.algorithm)) == p.name);
    CHECK(traits(p.algorithm).robust == p.traits.robust);
    CHECK(traits(p.algorithm).astar == p.traits.astar);
    CHECK(traits(p.algorithm).zermelo == p.traits.zermelo);
    CHECK(traits(p.algorithm).stop_at_goal == p.traits.stop_at_goal);
    CHECK(find_planner(p.name) == &p);
    CHECK(find_planner(p.key) == &p);
    CHECK(p.solve != nullptr);
    CHECK(std::string(p.summary).size() > 0);
    names.insert(p.name);
    keys.insert(p.key);
  }
  CHECK(names.size() == reg.size());
  CHECK(keys.size() == reg.size());
  CHECK(find_planner("dijkstra") == nullptr);
  CHECK_THROWS_AS(planner_info(static_cast<Algorithm>(200)), std::invalid_argument);
}

TEST_CASE("every planner solves through the registry as run_search does", "[planner]") {
  for (const PlannerInfo& info : planner_registry()) {
    INFO(info.name);
    PlanningProblem p = paper_problem(info.algorithm, paper_starts()[0].position, 0.05, 0.5);
    p.refine.enabled = false;  // the registry's search itself (the refinement: route_refine tests)
    const SearchResult a = solve(p);
    const SearchResult b = run_search(p);
    REQUIRE(a.status == SearchStatus::found);
    CHECK(a.algorithm == info.algorithm);
    CHECK(a.arrival.lo == b.arrival.lo);
    CHECK(a.arrival.hi == b.arrival.hi);
    CHECK(a.path.size() == b.path.size());
    CHECK(a.counters.cfc == b.counters.cfc);
    CHECK(a.counters.rcfc == b.counters.rcfc);
    CHECK(a.counters.cmc == b.counters.cmc);
    CHECK(a.counters.expanded == b.counters.expanded);
  }
}

TEST_CASE("every planner returns cancelled when its cancel condition holds", "[planner]") {
  for (const PlannerInfo& info : planner_registry()) {
    INFO(info.name);
    const PlanningProblem p = paper_problem(info.algorithm, paper_starts()[1].position, 0.0, 0.5);
    int polls = 0;
    const SearchResult r = solve(p, [&] { return ++polls > 3; });
    CHECK(r.status == SearchStatus::cancelled);
    CHECK(r.path.empty());
    CHECK(r.counters.expanded <= 3);
  }
}

TEST_CASE("every planner reports a start off the grid as a status", "[planner]") {
  for (const PlannerInfo& info : planner_registry()) {
    INFO(info.name);
    const SearchResult r = solve(paper_problem(info.algorithm, {-50.0, 0.0}, 0.0, 0.5));
    CHECK(r.status == SearchStatus::invalid_start);
    CHECK_FALSE(r.message.empty());
  }
}

TEST_CASE("the paper problem is the benchmark of the paper", "[planner][fixture]") {
  const auto& sp = paper_starts();
  REQUIRE(sp.size() == 5);
  CHECK(std::string(sp[0].name) == "SP1");
  CHECK(sp[0].position == Vec2(1.0, -3.0));
  CHECK(sp[3].position == Vec2(5.5, 3.0));
  const PlanningProblem p = paper_problem(Algorithm::rtve, sp[2].position, 0.05);
  CHECK(p.graph->vertex_count() == 101u * 81u);
  CHECK(p.vehicle_speed == 0.5);
  CHECK(p.goal == paper_goal());
  CHECK(p.goal == Vec2(9.0, 3.0));
  CHECK(p.start == sp[2].position);
  CHECK(p.depart_time == 0.0);
  CHECK(p.search.algorithm == Algorithm::rtve);
  CHECK_FALSE(p.uncertainty.is_nominal());
  CHECK(paper_problem(Algorithm::tve, sp[0].position, 0.0).uncertainty.is_nominal());
}

TEST_CASE("every planner crosses still water at the vehicle's speed", "[planner]") {
  for (const PlannerInfo& info : planner_registry()) {
    INFO(info.name);
    PlanningProblem p = paper_problem(info.algorithm, {0.0, 0.0}, 0.0);
    p.field = std::make_shared<UniformField>(Vec2{0, 0});
    p.graph = std::make_shared<GridGraph>(Rect{0, 4, -2, 2}, 0.25, 32);
    p.goal = {3, 1};  // a lattice direction of the 32-neighbour grid: the straight line
    const SearchResult r = solve(p);
    REQUIRE(r.status == SearchStatus::found);
    const double exact = std::hypot(3.0, 1.0) / p.vehicle_speed;
    CHECK(r.arrival.lo == r.arrival.hi);
    if (!info.traits.zermelo) {
      CHECK(r.arrival.hi == Approx(exact).epsilon(1e-12));
    } else {  // the Zermelo cone may prune the optimum; stated tolerance 2 %
      CHECK(r.arrival.hi >= exact - 1e-9);
      CHECK(r.arrival.hi <= exact * 1.02);
    }
  }
}
