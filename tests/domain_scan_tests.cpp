#include "domain/departure_scan.hpp"
#include "domain/fields.hpp"
#include "domain/route_refine.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace meander;

namespace {
PlanningProblem problem(std::shared_ptr<const CurrentField> f, Algorithm a = Algorithm::zastar_tve) {
  PlanningProblem p;
  p.field = std::move(f);
  p.graph = std::make_shared<GridGraph>(Rect{0, 4, -2, 2}, 0.25, 16);
  p.vehicle_speed = 0.5;
  p.search.algorithm = a;
  p.start = {0.5, -1.5};
  p.goal = {3.5, 1.5};
  return p;
}

ScanPoint fake(double t, double travel) {
  ScanPoint p;
  p.depart = t;
  p.status = SearchStatus::found;
  p.travel_time = travel;
  p.arrival = {t + travel, t + travel};
  return p;
}
}  // namespace

TEST_CASE("a scan plans evenly spaced departures then refines around the best", "[scan]") {
  ScanSettings s;
  s.window_begin = 0;
  s.window_end = 8;
  s.steps = 5;
  s.refine_levels = 1;
  s.refine_steps = 3;
  DepartureScan scan(s);
  REQUIRE(scan.pending() == std::vector<double>{0, 2, 4, 6, 8});
  // Report in reverse order: the plan must not depend on it.
  for (double t : {8.0, 6.0, 4.0, 2.0, 0.0}) scan.report(fake(t, t == 6.0 ? 1.0 : 5.0));
  // Refinement: 3 evenly spaced points in (4, 8) around the best departure 6; 6 is known.
  const auto& pend = scan.pending();
  REQUIRE(pend == std::vector<double>{5.0, 7.0});
  const std::vector<double> copy = pend;
  for (double t : copy) scan.report(fake(t, t < 6.0 ? 0.5 : 2.0));
  CHECK(scan.done());
  const ScanResult r = scan.result();
  CHECK(r.curve.size() == 7);
  CHECK(r.curve[*r.best].travel_time == 0.5);
  CHECK(std::is_sorted(r.curve.begin(), r.curve.end(),
                       [](const ScanPoint& a, const ScanPoint& b) { return a.depart < b.depart; }));
  REQUIRE(r.best.has_value());
  CHECK(r.curve[*r.best].depart == Approx(5.0));
  CHECK_THROWS_AS(scan.report(fake(1.234, 1.0)), std::logic_error);
}

TEST_CASE("scan settings are validated", "[scan]") {
  ScanSettings s;
  s.window_begin = 1;
  s.window_end = 0;
  CHECK_THROWS_AS(DepartureScan(s), std::invalid_argument);
  s.window_end = 2;
  s.steps = 1;
  CHECK_THROWS_AS(DepartureScan(s), std::invalid_argument);
  s.window_end = 1;
  CHECK(DepartureScan(s).pending().size() == 1);
}

TEST_CASE("in a steady current every departure takes as long; ties go to the earliest",
          "[scan]") {
  ScanSettings s;
  s.window_begin = 0;
  s.window_end = 10;
  s.steps = 4;
  const ScanResult r = scan_departures(problem(std::make_shared<UniformField>(Vec2{0.1, 0.05})), s);
  REQUIRE(r.best.has_value());
  CHECK(r.curve[*r.best].depart == 0.0);
  for (const auto& p : r.curve) CHECK(p.travel_time == Approx(r.curve[0].travel_time).epsilon(1e-12));
}

TEST_CASE("the scan's optimum is the least travel time of its curve in the jet", "[scan]") {
  ScanSettings s;
  s.window_begin = 0;
  s.window_end = 15;
  s.steps = 6;
  s.refine_levels = 2;
  s.refine_steps = 3;
  const PlanningProblem base = problem(std::make_shared<MeanderingJet>());
  const ScanResult r = scan_departures(base, s);
  REQUIRE(r.best.has_value());
  CHECK(r.curve.size() > 6);
  CHECK(r.curve.size() <= 6 + 2 * 3);
  REQUIRE(base.refine.enabled);  // the default
  std::size_t improved = 0;
  for (const auto& p : r.curve) {
    CHECK(p.travel_time >= r.curve[*r.best].travel_time);
    // Each point is the search at that departure, refined: the graph route's arrival is kept
    // beside the refined one, which is never later.
    PlanningProblem q = base;
    q.depart_time = p.depart;
    const SearchResult graph = run_search(q);
    CHECK(graph.arrival.hi == Approx(p.graph_arrival.hi).epsilon(1e-15));
    const SearchResult refined = refine_route(q, graph);
    CHECK(refined.arrival.hi == p.arrival.hi);
    CHECK(p.travel_time == p.arrival.hi - p.depart);
    INFO("depart " << p.depart << " status " << to_string(p.status));
    if (p.status != SearchStatus::found) {  // no route: nothing to refine
      CHECK_FALSE(p.refined);
      continue;
    }
    CHECK(p.refined);
    CHECK(p.arrival.hi <= p.graph_arrival.hi);
    CHECK(p.refine_work.rcfc > 0);
    if (p.arrival.hi < p.graph_arrival.hi) ++improved;
  }
  CHECK(improved > 0);
  CHECK(r.total.cfc > 0);

  // search.refine false: every point is the plain search.
  PlanningProblem plain = base;
  plain.refine.enabled = false;
  const ScanResult g = scan_departures(plain, s);
  for (const auto& p : g.curve) {
    PlanningProblem q = plain;
    q.depart_time = p.depart;
    CHECK(run_search(q).arrival.hi == p.arrival.hi);
    CHECK(p.graph_arrival.hi == p.arrival.hi);
    CHECK_FALSE(p.refined);
  }
}

TEST_CASE("a cancelled scan says so", "[scan]") {
  ScanSettings s;
  s.window_end = 4;
  s.steps = 3;
  int polls = 0;
  const ScanResult r = scan_departures(problem(std::make_shared<MeanderingJet>()), s,
                                       [&] { return ++polls > 50; });
  CHECK(r.cancelled);
}
