#pragma once
/// Shared by the deterministic actor tests (CAF's test scheduler under Catch2).

#include "domain/fields.hpp"
#include "domain/search.hpp"

#include <caf/all.hpp>
#include <catch2/catch.hpp>

#include <chrono>
#include <cstddef>
#include <memory>

namespace meander::test {

/// The small jet problem of tests/domain_search_tests.cpp: 21 x 17 vertices, 16 neighbours,
/// start (1, -3), goal (9, 3), 5 % relative bounds on u, v and V.
inline PlanningProblem small_jet_problem(Algorithm a = Algorithm::rzastar_tve, double b0 = 1.2) {
  PlanningProblem p;
  MeanderingJetParams jp;
  jp.B0 = b0;
  p.field = std::make_shared<MeanderingJet>(jp);
  p.graph = std::make_shared<GridGraph>(Rect{0, 10, -4, 4}, 0.5, 16);
  p.vehicle_speed = 0.5;
  ErrorBounds b;
  b.current_u = b.current_v = b.speed = 0.05;
  p.uncertainty = UncertaintyModel(b, {});
  p.search.algorithm = a;
  p.start = {1, -3};
  p.goal = {9, 3};
  return p;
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
