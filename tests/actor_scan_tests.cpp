// Deterministic tests of the departure-time scanner on CAF's test scheduler: every message is
// run by the test thread, one job at a time, so the points where a worker is killed are
// reproducible.

#include "actors/departure_scanner.hpp"
#include "domain/fields.hpp"

#include <caf/all.hpp>
#include <caf/scheduler/test_coordinator.hpp>

#include "tests/actor_test_support.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

using namespace meander;
using namespace meander::actors;

namespace {

PlanningProblem small_jet_problem(Algorithm a) { return test::small_jet_problem(a); }

ScanSettings small_scan() {
  ScanSettings s;
  s.window_begin = 0;
  s.window_end = 8;
  s.steps = 5;
  s.refine_levels = 2;
  s.refine_steps = 3;
  return s;
}

struct test_config : caf::actor_system_config {
  test_config() {
    set("scheduler.policy", caf::atom("testing"));
    register_meander_types(*this);
  }
};

/// What a client got back for its scan request.
struct outcome {
  std::optional<ScanResult> result;
  std::optional<caf::error> error;
};

/// One actor system on the test scheduler with a departure scanner.
struct fixture {
  explicit fixture(std::size_t workers, std::size_t slice = 256, std::uint64_t refine_slice_cmc = 20000)
      : sys(cfg), sched(dynamic_cast<caf::scheduler::test_coordinator&>(sys.scheduler())) {
    ScannerSettings s;
    s.workers = workers;
    s.slice_expansions = slice;
    s.refine_slice_cmc = refine_slice_cmc;
    scanner = spawn_departure_scanner(sys, s);
    sched.run();
  }
  ~fixture() {
    caf::anon_send_exit(scanner, caf::exit_reason::user_shutdown);
    sched.run();
  }

  /// Sends the request from a client actor (result and error handlers both set) and returns
  /// where its answer will land; run the scheduler to get it.
  std::shared_ptr<outcome> ask(scan_request req) {
    auto out = std::make_shared<outcome>();
    auto target = scanner;
    sys.spawn([out, target, req](caf::event_based_actor* self) {
      self->request(target, caf::infinite, req)
          .then([out](ScanResult& r) { out->result = std::move(r); },
                [out](caf::error& e) { out->error = std::move(e); });
    });
    return out;
  }

  scanner_status status() { return test::query_status<scanner_status>(sys, sched, scanner); }

  std::size_t run_steps(std::size_t n) { return test::run_steps(sched, n); }

  test_config cfg;
  caf::actor_system sys;
  caf::scheduler::test_coordinator& sched;
  departure_scanner_actor scanner;
};

void require_same(const ScanResult& a, const ScanResult& b) {
  REQUIRE(a.curve.size() == b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    const ScanPoint& x = a.curve[i];
    const ScanPoint& y = b.curve[i];
    CHECK(x.depart == y.depart);
    CHECK(x.status == y.status);
    CHECK(x.arrival.lo == y.arrival.lo);
    CHECK(x.arrival.hi == y.arrival.hi);
    CHECK(x.travel_time == y.travel_time);
    CHECK(x.counters.rcfc == y.counters.rcfc);
    CHECK(x.counters.cfc == y.counters.cfc);
    CHECK(x.counters.cmc == y.counters.cmc);
    CHECK(x.counters.expanded == y.counters.expanded);
    CHECK(x.graph_arrival.lo == y.graph_arrival.lo);
    CHECK(x.graph_arrival.hi == y.graph_arrival.hi);
    CHECK(x.refined == y.refined);
    CHECK(x.refine_work.rcfc == y.refine_work.rcfc);
    CHECK(x.refine_work.cmc == y.refine_work.cmc);
  }
  CHECK(a.best == b.best);
  CHECK(a.total.rcfc == b.total.rcfc);
  CHECK(a.total.cfc == b.total.cfc);
  CHECK(a.total.cmc == b.total.cmc);
  CHECK(a.total.expanded == b.total.expanded);
  CHECK(a.total.past_coverage == b.total.past_coverage);
  CHECK(a.cancelled == b.cancelled);
}

}  // namespace

TEST_CASE("the actor departure scan equals scan_departures with one and three workers",
          "[actors][scan]") {
  for (Algorithm a : {Algorithm::zastar_tve, Algorithm::rzastar_tve}) {
    const PlanningProblem p = small_jet_problem(a);
    const ScanResult want = scan_departures(p, small_scan());
    REQUIRE(want.best.has_value());
    REQUIRE(want.curve.size() > 5);  // the refinement rounds ran
    for (std::size_t workers : {1u, 3u}) {
      for (std::size_t slice : {0u, 16u}) {
        INFO("algorithm " << name(a) << ", " << workers << " workers, slice " << slice);
        fixture f(workers, slice);
        auto got = f.ask(scan_request{p, small_scan()});
        f.sched.run();
        REQUIRE_FALSE(got->error);
        REQUIRE(got->result);
        require_same(*got->result, want);
        const auto st = f.status();
        CHECK(st.scans_done == 1);
        CHECK(st.searches == want.curve.size());
        CHECK(st.respawned == 0);
      }
    }
  }
}

TEST_CASE("the actor scan refines in slices and equals scan_departures, refinement on or off",
          "[actors][scan][refine]") {
  for (bool refine : {true, false}) {
    PlanningProblem p = small_jet_problem(Algorithm::rzastar_tve);
    p.refine.enabled = refine;
    const ScanResult want = scan_departures(p, small_scan());
    REQUIRE(want.best.has_value());
    std::size_t improved = 0;
    for (const ScanPoint& x : want.curve) {
      CHECK(x.refined == refine);
      if (x.arrival.hi < x.graph_arrival.hi) ++improved;
    }
    CHECK((improved > 0) == refine);  // refinement makes a difference here, and only when on
    for (std::uint64_t slice_cmc : {std::uint64_t{1}, std::uint64_t{5000}}) {
      INFO("refine " << refine << ", refine_slice_cmc " << slice_cmc);
      fixture f(2, 16, slice_cmc);
      auto got = f.ask(scan_request{p, small_scan()});
      f.sched.run();
      REQUIRE_FALSE(got->error);
      REQUIRE(got->result);
      require_same(*got->result, want);
    }
  }
}

TEST_CASE("two scans at once share the workers and each equals scan_departures",
          "[actors][scan]") {
  const PlanningProblem za = small_jet_problem(Algorithm::zastar_tve);
  const PlanningProblem rza = small_jet_problem(Algorithm::rzastar_tve);
  fixture f(2, 16);
  auto a = f.ask(scan_request{za, small_scan()});
  auto b = f.ask(scan_request{rza, small_scan()});
  f.sched.run();
  REQUIRE(a->result);
  REQUIRE(b->result);
  require_same(*a->result, scan_departures(za, small_scan()));
  require_same(*b->result, scan_departures(rza, small_scan()));
}

TEST_CASE("a worker killed mid-scan is replaced and the scan result does not change",
          "[actors][scan]") {
  const PlanningProblem p = small_jet_problem(Algorithm::rzastar_tve);
  const ScanResult want = scan_departures(p, small_scan());
  // Sliced workers die holding a response promise (found through the down message); whole-
  // search workers (slice 0) die with a request in their mailbox (request_receiver_down).
  for (std::size_t slice : {0u, 16u}) {
    std::uint64_t resent = 0;
    for (std::size_t workers : {1u, 3u}) {
      // Kill at many points of the scan so that kills catch workers mid-search, between
      // searches, and with a request in the mailbox.
      // A whole-search scan takes a few dozen jobs, a sliced one a few hundred.
      const std::size_t last = slice == 0 ? 30 : 120;
      const std::size_t stride = slice == 0 ? 3 : 13;
      for (std::size_t steps = 3; steps <= last; steps += stride) {
        INFO(workers << " workers, slice " << slice << ", kill after " << steps << " jobs");
        fixture f(workers, slice);
        const auto before = f.status();
        REQUIRE(before.workers.size() == workers);
        auto got = f.ask(scan_request{p, small_scan()});
        REQUIRE(f.run_steps(steps) == steps);
        REQUIRE_FALSE(got->result);  // still scanning
        const std::size_t victim = steps % workers;
        caf::anon_send_exit(before.workers[victim], caf::exit_reason::kill);
        f.sched.run();

        REQUIRE_FALSE(got->error);
        REQUIRE(got->result);
        require_same(*got->result, want);
        const auto after = f.status();
        CHECK(after.respawned == 1);
        REQUIRE(after.workers.size() == workers);
        CHECK(after.workers[victim] != before.workers[victim]);
        for (std::size_t i = 0; i < workers; ++i)
          if (i != victim) CHECK(after.workers[i] == before.workers[i]);
        resent += after.resent;
      }
    }
    INFO("slice " << slice);
    CHECK(resent > 0);  // at least one kill caught a departure, which was resent
  }
}

TEST_CASE("invalid settings and a malformed problem are replied as errors", "[actors][scan]") {
  fixture f(2);
  ScanSettings bad = small_scan();
  bad.window_end = -1.0;
  auto a = f.ask(scan_request{small_jet_problem(Algorithm::zastar_tve), bad});
  PlanningProblem broken = small_jet_problem(Algorithm::zastar_tve);
  broken.vehicle_speed = -1.0;
  auto b = f.ask(scan_request{broken, small_scan()});
  f.sched.run();
  REQUIRE(a->error);
  CHECK(*a->error == caf::sec::invalid_argument);
  CHECK(f.sys.render(*a->error).find("invalid scan settings") != std::string::npos);
  REQUIRE(b->error);
  CHECK(*b->error == caf::sec::invalid_argument);
  CHECK(f.sys.render(*b->error).find("invalid problem") != std::string::npos);
  const auto st = f.status();
  CHECK(st.scans_failed == 2);
  CHECK(st.respawned == 0);  // an invalid problem is not a worker death
}

TEST_CASE("a scanner needs at least one worker", "[actors][scan]") {
  test_config cfg;
  caf::actor_system sys{cfg};
  CHECK_THROWS_AS(spawn_departure_scanner(sys, ScannerSettings{0, 16}), std::invalid_argument);
}
