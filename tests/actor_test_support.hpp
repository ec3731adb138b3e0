#pragma once
/// Shared by the deterministic actor tests (CAF's test scheduler under Catch2).

#include "domain/paper_problem.hpp"
#include "domain/route_refine.hpp"
#include "domain/search.hpp"

#include <caf/all.hpp>
#include <catch2/catch.hpp>

#include <chrono>
#include <cstddef>
#include <memory>

namespace meander::test {

/// The paper's problem (domain/paper_problem.hpp) on a coarse grid, as in
/// tests/domain_search_tests.cpp: 21 x 17 vertices (spacing 0.5), 16 neighbours, start SP1
/// (1, -3), goal (9, 3), 5 % relative bounds on u, v and V; `b0` is the jet's mean meander
/// amplitude (a different value stands for a newer forecast).
inline PlanningProblem small_jet_problem(Algorithm a = Algorithm::rzastar_tve, double b0 = 1.2) {
  PaperProblemOptions o;
  o.algorithm = a;
  o.start = paper_starts()[0].position;
  o.variance = 0.05;
  o.spacing = 0.5;
  o.jet.B0 = b0;
  return paper_problem(o);
}

/// What the actor runtime publishes for `p`, computed synchronously: the graph search
/// (run_search) and, when it found a route and p.refine.enabled, refine_route on it. (solve()
/// gives the same for a found route; the coordinator does not try solve()'s fallbacks.)
inline SearchResult synchronous_plan(const PlanningProblem& p) {
  SearchResult r = run_search(p);
  if (r.status != SearchStatus::found || !p.refine.enabled) return r;
  return refine_route(p, std::move(r));
}

/// Sends `get_atom` to `to`, runs the test scheduler until idle and returns the reply, which
/// must have arrived.
template <class Reply, class Handle>
Reply query_status(caf::actor_system& sys, caf::scheduler::test_coordinator& sched,
                   const Handle& to) {
  caf::scoped_actor self{sys};
  self->send(to, caf::get_atom::value);
  sched.run();
  Reply out;
  bool got = false;
  self->receive([&](const Reply& s) { out = s, got = true; },
                caf::after(std::chrono::seconds(0)) >> [] {});
  REQUIRE(got);
  return out;
}

/// Runs at most n scheduler jobs; returns how many ran.
inline std::size_t run_steps(caf::scheduler::test_coordinator& sched, std::size_t n) {
  std::size_t k = 0;
  while (k < n && sched.try_run_once()) ++k;
  return k;
}

}  // namespace meander::test
