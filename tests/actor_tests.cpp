// Deterministic tests of the actor runtime on CAF's test scheduler: every message is run by
// the test thread, one job at a time, so preemption points are reproducible.

#include "actors/costing_pool.hpp"
#include "actors/search_coordinator.hpp"
#include "domain/fields.hpp"
#include "domain/planner.hpp"

#include <caf/all.hpp>
#include <caf/scheduler/test_coordinator.hpp>

#include "tests/actor_test_support.hpp"

#include <catch2/catch.hpp>

#include <random>

#include <chrono>
#include <memory>
#include <vector>

using namespace meander;
using namespace meander::actors;

namespace {

PlanningProblem small_jet_problem() { return test::small_jet_problem(); }

/// The forecast of version `v`: the jet's mean amplitude moves with the version.
std::shared_ptr<const CurrentField> jet_version(std::uint64_t v) {
  MeanderingJetParams jp;
  jp.B0 = 1.2 + 0.1 * static_cast<double>(v - 1);
  return std::make_shared<MeanderingJet>(jp);
}

PlanningProblem problem_version(std::uint64_t v) {
  PlanningProblem p = small_jet_problem();
  p.field = jet_version(v);
  return p;
}

struct test_config : caf::actor_system_config {
  test_config() {
    set("scheduler.policy", caf::atom("testing"));
    register_meander_types(*this);
  }
};

plan_subscriber_actor::behavior_type collector(plan_subscriber_actor::pointer,
                                               std::shared_ptr<std::vector<plan_result>> out) {
  return {[out](plan_result& r) { out->push_back(std::move(r)); }};
}

/// One actor system on the test scheduler with a pool, a coordinator and a plan collector.
struct fixture {
  explicit fixture(std::size_t workers = 2, std::size_t slice = 8, std::size_t lookahead = 0,
                   std::size_t ranges = 0, std::uint64_t refine_slice_cmc = 20000)
      : sys(cfg),
        sched(dynamic_cast<caf::scheduler::test_coordinator&>(sys.scheduler())),
        plans(std::make_shared<std::vector<plan_result>>()) {
    pool = spawn_costing_pool(sys, workers);
    CoordinatorSettings s;
    s.slice_expansions = slice;
    s.ranges = ranges > 0 ? ranges : workers;
    s.lookahead_expansions = lookahead;
    s.refine_slice_cmc = refine_slice_cmc;
    coordinator = spawn_search_coordinator(sys, s, pool, sys.spawn(collector, plans));
    sched.run();
  }
  ~fixture() {
    caf::anon_send_exit(coordinator, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(pool, caf::exit_reason::user_shutdown);
    sched.run();
  }

  coordinator_status status() { return test::query_status<coordinator_status>(sys, sched, coordinator); }

  pool_status pool_state() { return test::query_status<pool_status>(sys, sched, pool); }

  std::size_t run_steps(std::size_t n) { return test::run_steps(sched, n); }

  test_config cfg;
  caf::actor_system sys;
  caf::scheduler::test_coordinator& sched;
  std::shared_ptr<std::vector<plan_result>> plans;
  costing_pool_actor pool;
  search_coordinator_actor coordinator;
};

void require_same(const SearchResult& a, const SearchResult& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.algorithm == b.algorithm);
  CHECK(a.depart_time == b.depart_time);
  CHECK(a.arrival.lo == b.arrival.lo);
  CHECK(a.arrival.hi == b.arrival.hi);
  REQUIRE(a.path.size() == b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    CHECK(a.path[i].vertex == b.path[i].vertex);
    CHECK(a.path[i].position.x() == b.path[i].position.x());
    CHECK(a.path[i].position.y() == b.path[i].position.y());
    CHECK(a.path[i].arrival.lo == b.path[i].arrival.lo);
    CHECK(a.path[i].arrival.hi == b.path[i].arrival.hi);
    CHECK(a.path[i].profile == b.path[i].profile);
  }
  CHECK(a.counters.rcfc == b.counters.rcfc);
  CHECK(a.counters.cfc == b.counters.cfc);
  CHECK(a.counters.cmc == b.counters.cmc);
  CHECK(a.counters.expanded == b.counters.expanded);
  CHECK(a.counters.past_coverage == b.counters.past_coverage);
  CHECK(a.message == b.message);
  REQUIRE(a.refinement.has_value() == b.refinement.has_value());
  if (a.refinement) {  // everything but the wall time, which only the coordinator measures
    const RefinementReport &x = *a.refinement, &y = *b.refinement;
    CHECK(std::string(x.status) == y.status);
    CHECK(x.improved == y.improved);
    CHECK(x.graph_arrival.hi == y.graph_arrival.hi);
    CHECK(x.refined_arrival.lo == y.refined_arrival.lo);
    CHECK(x.refined_arrival.hi == y.refined_arrival.hi);
    CHECK(x.graph_waypoints == y.graph_waypoints);
    CHECK(x.refined_waypoints == y.refined_waypoints);
    CHECK(x.work.rcfc == y.work.rcfc);
    CHECK(x.work.cmc == y.work.cmc);
    CHECK(x.budget_cmc == y.budget_cmc);
    CHECK(x.sweeps == y.sweeps);
    CHECK(x.levels == y.levels);
  }
}

/// The plan the coordinator must publish for `p` (the search, then its refinement).
SearchResult want_plan(const PlanningProblem& p) { return test::synchronous_plan(p); }

/// The coordinator's status, taken by running the scheduler one job at a time only until the
/// coordinator has answered (so the work queued behind it has not run yet).
coordinator_status status_now(caf::actor_system& sys, caf::scheduler::test_coordinator& sched,
                              const search_coordinator_actor& c) {
  caf::scoped_actor self{sys};
  self->send(c, get_atom::value);
  for (;;) {
    coordinator_status out;
    bool got = false;
    self->receive([&](const coordinator_status& s) { out = s, got = true; },
                  caf::after(std::chrono::seconds(0)) >> [] {});
    if (got) return out;
    REQUIRE(sched.try_run_once());
  }
}

}  // namespace

TEST_CASE("a costing worker returns the costs of its range as cost_expansion does", "[actors]") {
  fixture f(1);
  const PlanningProblem p = small_jet_problem();
  Search s(p);
  // A batch of two expansions: the open one and a peeked one; the range spans both.
  auto batch = std::make_shared<std::vector<Expansion>>(1);
  REQUIRE(s.step(1) == SearchStatus::running);  // the start's neighbours are queued now
  REQUIRE(s.next_expansion((*batch)[0]));
  std::vector<Expansion> peeked;
  s.peek_expansions(1, peeked);
  REQUIRE(peeked.size() == 1);
  batch->push_back(peeked[0]);
  const std::size_t n0 = (*batch)[0].edges.size(), n1 = (*batch)[1].edges.size();
  REQUIRE(n0 > 2);
  REQUIRE(n1 > 2);
  std::vector<EdgeCost> want0(n0), want1(n1);
  CostCounters want_work;
  cost_expansion(s.cost_model(), s.uncertainty(), (*batch)[0], 1, n0, want0.data(), want_work);
  cost_expansion(s.cost_model(), s.uncertainty(), (*batch)[1], 0, 2, want1.data(), want_work);

  auto worker = spawn_costing_worker(f.sys);
  caf::scoped_actor self{f.sys};
  self->send(worker, cost_request{7, make_cost_context(p), batch, 1, n0 + 2});
  f.sched.run();
  bool got = false;
  self->receive(
      [&](const cost_reply& r) {
        got = true;
        CHECK(r.generation == 7);
        CHECK(r.begin == 1);
        REQUIRE(r.costs.size() == n0 + 1);
        REQUIRE(r.counters.size() == n0 + 1);
        CostCounters sum;
        for (std::size_t i = 0; i < n0 + 1; ++i) {
          const EdgeCost& w = i + 1 < n0 ? want0[i + 1] : want1[i + 1 - n0];
          CHECK(r.costs[i].arrival.lo == w.arrival.lo);
          CHECK(r.costs[i].arrival.hi == w.arrival.hi);
          CHECK(r.costs[i].profile == w.profile);
          sum += r.counters[i];
        }
        CHECK(sum.rcfc == want_work.rcfc);
        CHECK(sum.cmc == want_work.cmc);
        CHECK(sum.cfc == want_work.cfc);
      },
      caf::after(std::chrono::seconds(0)) >> [] {});
  REQUIRE(got);
  caf::anon_send_exit(worker, caf::exit_reason::user_shutdown);
}

TEST_CASE("a plan through the coordinator and a two-worker pool equals the synchronous plan", "[actors]") {
  fixture f(2);
  const PlanningProblem p = problem_version(1);
  const SearchResult want = want_plan(p);
  REQUIRE(want.status == SearchStatus::found);

  caf::anon_send(f.coordinator, plan_request{1, p});
  f.sched.run();

  REQUIRE(f.plans->size() == 1);
  CHECK(f.plans->front().forecast_version == 1);
  require_same(f.plans->front().result, want);
  const auto st = f.status();
  CHECK(st.searches_started == 1);
  CHECK(st.searches_abandoned == 0);
  CHECK(st.plans_published == 1);
  CHECK_FALSE(st.running);
}

TEST_CASE("slicing and splitting do not change the plan", "[actors]") {
  const PlanningProblem p = problem_version(1);
  const SearchResult want = want_plan(p);
  for (std::size_t workers : {1u, 3u}) {
    for (std::size_t slice : {1u, 1000u}) {
      fixture f(workers, slice);
      caf::anon_send(f.coordinator, plan_request{1, p});
      f.sched.run();
      REQUIRE(f.plans->size() == 1);
      require_same(f.plans->front().result, want);
    }
  }
}

TEST_CASE("speculative look-ahead costing gives exactly the synchronous plan", "[actors]") {
  // Robust and nominal, with and without the Zermelo cone (whose edges depend on the parent's
  // labels), and look-ahead windows from 1 to 16: route, intervals and every counter are those
  // of the synchronous search, and most look-ahead costs are used.
  for (Algorithm a : {Algorithm::rtve, Algorithm::rzastar_tve, Algorithm::tve, Algorithm::ztve}) {
    PlanningProblem p = problem_version(1);
    p.search.algorithm = a;
    const SearchResult want = want_plan(p);
    REQUIRE(want.status == SearchStatus::found);
    for (std::size_t lookahead : {1u, 4u, 16u}) {
      fixture f(2, 8, lookahead);
      caf::anon_send(f.coordinator, plan_request{1, p});
      f.sched.run();
      INFO(name(a) << " lookahead " << lookahead);
      REQUIRE(f.plans->size() == 1);
      require_same(f.plans->front().result, want);
      const auto st = f.status();
      CHECK(st.speculated > 0);
      CHECK(st.speculation_hits > 0);
      CHECK(st.speculation_hits + st.speculation_misses <= st.speculated);
      // Most expansions take their costs from the look-ahead, in far fewer rounds.
      if (lookahead >= 4) CHECK(st.rounds < want.counters.expanded / 2);
      CHECK(st.speculation_hits * 4 >= st.rounds);
      WARN("rounds " << st.rounds << " hits " << st.speculation_hits << " speculated "
                     << st.speculated << " misses " << st.speculation_misses);
    }
  }
}

TEST_CASE("a killed costing worker during look-ahead rounds is replaced and the plan is exact",
          "[actors]") {
  const PlanningProblem p = problem_version(1);
  const SearchResult want = want_plan(p);
  for (std::size_t steps = 7; steps <= 70; steps += 9) {
    fixture f(2, 8, 8);
    const auto before = f.pool_state();
    caf::anon_send(f.coordinator, plan_request{1, p});
    f.run_steps(steps);
    caf::anon_send_exit(before.workers[steps % 2], caf::exit_reason::kill);
    f.sched.run();
    REQUIRE(f.plans->size() == 1);
    require_same(f.plans->front().result, want);
    CHECK(f.pool_state().respawned == 1);
  }
}

TEST_CASE("messages in random order, killed workers and goal changes still give the synchronous plan",
          "[actors]") {
  // The test scheduler runs the oldest or the newest job at random, so cost replies,
  // continue_atom, restarts and exits arrive out of order; at random steps a worker is killed
  // or the goal moves. Every run must end with no search running and its last plan equal to
  // the synchronous plan (search, then refinement) on the final problem (or cancelled, when a
  // killed worker used up the retries).
  std::mt19937 rng(123);
  std::size_t compared = 0;
  for (Algorithm a : all_algorithms()) {
    for (const auto& [b0, variance] : {std::pair{0.8, 0.3}, std::pair{1.2, 0.05}, std::pair{2.0, 0.3}}) {
      PlanningProblem p = test::small_jet_problem(a, b0);
      ErrorBounds b;
      b.current_u = b.current_v = b.speed = variance;
      p.uncertainty = UncertaintyModel(b, {});
      if (b0 == 2.0) p.search.dphi_max_rad = 15.0 * kPi / 180.0;  // a narrow Zermelo cone
      for (int rep = 0; rep < 2; ++rep) {
        const std::size_t lookahead = 1 + rng() % 32, slice = 1 + rng() % 7,
                          workers = 1 + rng() % 3, ranges = 1 + rng() % 4;
        INFO(name(a) << " B0 " << b0 << " variance " << variance << " lookahead " << lookahead << " slice "
                     << slice << " workers " << workers << " ranges " << ranges);
        fixture f(workers, slice, lookahead, ranges);
        const auto before = f.pool_state();
        caf::anon_send(f.coordinator, plan_request{1, p});
        PlanningProblem q = p;
        std::size_t killed = 0, steps = 0, next_event = rng() % 300;
        while ((rng() % 2) ? f.sched.try_run_once_lifo() : f.sched.try_run_once()) {
          if (++steps != next_event) continue;
          next_event += 1 + rng() % 300;
          const auto e = rng() % 4;
          if (e == 0 && killed < workers) {
            caf::anon_send_exit(before.workers[killed++], caf::exit_reason::kill);
          } else if (e == 1) {
            q.goal = Vec2{8.0 + 0.5 * static_cast<double>(rng() % 3), 2.0};
            caf::anon_send(f.coordinator, goal_update{q.goal});
          }
        }
        CHECK_FALSE(f.status().running);
        REQUIRE_FALSE(f.plans->empty());
        const SearchResult& got = f.plans->back().result;
        if (got.status == SearchStatus::cancelled) continue;  // retries used up: said so
        require_same(got, want_plan(q));
        ++compared;
      }
    }
  }
  CHECK(compared > 20);
}

TEST_CASE("a new forecast mid-search preempts it and the one plan carries the new version",
          "[actors]") {
  fixture f(2);
  const SearchResult old_plan = want_plan(problem_version(1));
  const SearchResult want = want_plan(problem_version(2));
  REQUIRE(want.status == SearchStatus::found);
  REQUIRE(old_plan.arrival.hi != want.arrival.hi);  // the versions are told apart

  caf::anon_send(f.coordinator, plan_request{1, problem_version(1)});
  REQUIRE(f.run_steps(40) == 40);  // well into the search
  REQUIRE(f.plans->empty());
  caf::anon_send(f.coordinator, forecast_update{2, jet_version(2), {}, nullptr});
  f.sched.run();

  REQUIRE(f.plans->size() == 1);
  CHECK(f.plans->front().forecast_version == 2);
  require_same(f.plans->front().result, want);
  const auto st = f.status();
  CHECK(st.searches_started == 2);
  CHECK(st.searches_abandoned == 1);
  CHECK(st.stale_replies > 0);  // the abandoned search had costing in flight
  CHECK(st.forecast_version == 2);
}

TEST_CASE("a burst of five forecasts gives one search, on the newest", "[actors]") {
  fixture f(2);
  const SearchResult want = want_plan(problem_version(6));
  REQUIRE(want.status == SearchStatus::found);

  caf::anon_send(f.coordinator, plan_request{1, problem_version(1)});
  REQUIRE(f.run_steps(40) == 40);
  for (std::uint64_t v = 2; v <= 6; ++v)
    caf::anon_send(f.coordinator, forecast_update{v, jet_version(v), {}, nullptr});
  f.sched.run();

  REQUIRE(f.plans->size() == 1);
  CHECK(f.plans->front().forecast_version == 6);
  require_same(f.plans->front().result, want);
  const auto st = f.status();
  CHECK(st.searches_started == 2);  // the preempted one and one for the whole burst
  CHECK(st.searches_abandoned == 1);
}

TEST_CASE("an old forecast version does not restart the search", "[actors]") {
  fixture f(2);
  caf::anon_send(f.coordinator, plan_request{3, problem_version(3)});
  f.sched.run();
  caf::anon_send(f.coordinator, forecast_update{2, jet_version(2), {}, nullptr});
  caf::anon_send(f.coordinator, forecast_update{3, jet_version(3), {}, nullptr});
  f.sched.run();
  REQUIRE(f.plans->size() == 1);
  CHECK(f.status().searches_started == 1);
}

TEST_CASE("position and goal updates replan from the latest state", "[actors]") {
  fixture f(2);
  PlanningProblem p = problem_version(1);
  caf::anon_send(f.coordinator, plan_request{1, p});
  f.run_steps(10);
  caf::anon_send(f.coordinator, position_update{0.5, Vec2{2.0, -3.0}});
  caf::anon_send(f.coordinator, goal_update{Vec2{8.0, 2.0}});
  f.sched.run();
  p.start = {2.0, -3.0};
  p.depart_time = 0.5;
  p.goal = {8.0, 2.0};
  REQUIRE(f.plans->size() == 1);
  require_same(f.plans->front().result, want_plan(p));
}

TEST_CASE("a killed costing worker is replaced and the plan still completes", "[actors]") {
  const PlanningProblem p = problem_version(1);
  const SearchResult want = want_plan(p);
  std::uint64_t retries = 0;
  // Kill at many points of the search so that some kills catch a request in the worker.
  for (std::size_t steps = 5; steps <= 60; steps += 5) {
    fixture f(2);
    const auto before = f.pool_state();
    REQUIRE(before.workers.size() == 2);
    caf::anon_send(f.coordinator, plan_request{1, p});
    f.run_steps(steps);
    caf::anon_send_exit(before.workers[steps % 2], caf::exit_reason::kill);
    f.sched.run();

    REQUIRE(f.plans->size() == 1);
    require_same(f.plans->front().result, want);
    const auto after = f.pool_state();
    CHECK(after.respawned == 1);
    REQUIRE(after.workers.size() == 2);
    CHECK(after.workers[steps % 2] != before.workers[steps % 2]);
    CHECK(after.workers[1 - steps % 2] == before.workers[1 - steps % 2]);
    retries += f.status().costing_retries;
  }
  CHECK(retries > 0);  // at least one kill caught a request, which was resent
}

TEST_CASE("a malformed problem is published as cancelled with the reason", "[actors]") {
  fixture f(1);
  PlanningProblem p = problem_version(1);
  p.vehicle_speed = -1.0;
  caf::anon_send(f.coordinator, plan_request{1, p});
  f.sched.run();
  REQUIRE(f.plans->size() == 1);
  CHECK(f.plans->front().result.status == SearchStatus::cancelled);
  CHECK(f.plans->front().result.message.rfind("invalid problem: ", 0) == 0);
}

// ---------------------------------------------------------------------------------------------
// Continuous refinement (issue 14): its own preemptible step after the search

TEST_CASE("with refinement on, the published plan is solve()'s, refined in many slices",
          "[actors][refine]") {
  const PlanningProblem p = problem_version(1);
  REQUIRE(p.refine.enabled);  // the default
  const SearchResult want = solve(p);
  REQUIRE(want.status == SearchStatus::found);
  REQUIRE(want.refinement.has_value());
  REQUIRE(want.refinement->improved);  // the refinement changed the route: the test means something
  REQUIRE(want.arrival.hi < want.refinement->graph_arrival.hi);
  for (std::uint64_t slice_cmc : {std::uint64_t{0}, std::uint64_t{2000}, std::uint64_t{1}}) {
    INFO("refine_slice_cmc " << slice_cmc);
    fixture f(2, 8, 4, 0, slice_cmc);
    caf::anon_send(f.coordinator, plan_request{1, p});
    f.sched.run();
    REQUIRE(f.plans->size() == 1);
    require_same(f.plans->front().result, want);
    CHECK(f.plans->front().result.refinement->wall_s >= 0.0);  // the coordinator measured it
    const auto st = f.status();
    CHECK(st.refinements_started == 1);
    CHECK(st.refinements_abandoned == 0);
    if (slice_cmc == 0) CHECK(st.refine_slices == 1);
    if (slice_cmc == 1) CHECK(st.refine_slices > 10);  // one waypoint visit per slice
    CHECK_FALSE(st.running);
    CHECK(st.phase == coordinator_phase::idle);
  }
}

TEST_CASE("an update during the refinement cancels it; the one plan is built on the new data",
          "[actors][refine]") {
  PlanningProblem moved = problem_version(1);
  moved.start = {2.0, -3.0};
  moved.depart_time = 0.5;
  const SearchResult old_plan = want_plan(problem_version(1));
  const SearchResult want_moved = want_plan(moved);
  const SearchResult want_v2 = want_plan(problem_version(2));
  REQUIRE(want_moved.refinement.has_value());
  REQUIRE(want_v2.refinement.has_value());
  REQUIRE(old_plan.arrival.hi != want_moved.arrival.hi);
  REQUIRE(old_plan.arrival.hi != want_v2.arrival.hi);

  for (int which = 0; which < 2; ++which) {
    INFO((which == 0 ? "position_update" : "forecast_update"));
    fixture f(2, 8, 0, 0, 1);  // one waypoint visit per refinement slice: a long refinement
    caf::anon_send(f.coordinator, plan_request{1, problem_version(1)});
    coordinator_status st = status_now(f.sys, f.sched, f.coordinator);
    std::size_t polls = 0;
    bool searched = false;
    while (st.phase != coordinator_phase::refining) {
      REQUIRE(f.plans->empty());       // nothing is published before the refinement is done
      REQUIRE(++polls < 100000);
      searched = searched || st.phase == coordinator_phase::searching;
      st = status_now(f.sys, f.sched, f.coordinator);
    }
    CHECK(searched);  // searching, then refining
    CHECK(st.running);
    CHECK(st.refinements_started == 1);
    // A few slices into the refinement.
    for (int k = 0; k < 3; ++k) st = status_now(f.sys, f.sched, f.coordinator);
    REQUIRE(st.phase == coordinator_phase::refining);
    REQUIRE(f.plans->empty());
    if (which == 0)
      caf::anon_send(f.coordinator, position_update{moved.depart_time, moved.start});
    else
      caf::anon_send(f.coordinator, forecast_update{2, jet_version(2), {}, nullptr});
    f.sched.run();

    REQUIRE(f.plans->size() == 1);  // the refinement of the old data never published
    require_same(f.plans->front().result, which == 0 ? want_moved : want_v2);
    CHECK(f.plans->front().forecast_version == (which == 0 ? 1u : 2u));
    st = f.status();
    CHECK(st.searches_started == 2);
    CHECK(st.searches_abandoned == 0);     // the first search had finished
    CHECK(st.refinements_started == 2);
    CHECK(st.refinements_abandoned == 1);  // its refinement was dropped
    CHECK(st.plans_published == 1);
    CHECK(st.phase == coordinator_phase::idle);
  }
}

TEST_CASE("with search.refine false the coordinator publishes the graph route unchanged",
          "[actors][refine]") {
  PlanningProblem p = problem_version(1);
  p.refine.enabled = false;
  const SearchResult want = run_search(p);
  REQUIRE(want.status == SearchStatus::found);
  fixture f(2, 8, 0, 0, 1);
  caf::anon_send(f.coordinator, plan_request{1, p});
  f.sched.run();
  REQUIRE(f.plans->size() == 1);
  const SearchResult& got = f.plans->front().result;
  CHECK_FALSE(got.refinement.has_value());
  require_same(got, want);
  for (std::size_t i = 1; i + 1 < got.path.size(); ++i) CHECK(got.path[i].vertex != kNoVertex);
  const auto st = f.status();
  CHECK(st.refinements_started == 0);
  CHECK(st.refine_slices == 0);
}
