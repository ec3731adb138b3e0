// The measures of `meander evaluate` (domain/evaluation.hpp).
#include "domain/evaluation.hpp"

#include "apps/evaluate_jobs.hpp"  // header-only, no CAF: the coordinator's bookkeeping

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <set>

using namespace meander;

namespace {

Waypoint wp(double x, double y, double lo, double hi) {
  Waypoint w;
  w.position = Vec2(x, y);
  w.arrival = Interval{lo, hi};
  return w;
}

/// A straight path along x: waypoints at x = 0, 1, ..., 4 with arrival [x - 0.5 x, x + 0.5 x]
/// (a widening promise).
std::vector<Waypoint> widening_path() {
  std::vector<Waypoint> p;
  for (int i = 0; i <= 4; ++i) p.push_back(wp(i, 0.0, i - 0.1 * i, i + 0.1 * i));
  return p;
}

}  // namespace

TEST_CASE("The predicted box spans the waypoints between the last certainly passed and the first not yet reachable",
          "[evaluation]") {
  const auto p = widening_path();  // arrivals [0,0], [0.9,1.1], [1.8,2.2], [2.7,3.3], [3.6,4.4]
  SECTION("at t = 2 the vehicle is past waypoint 1 (hi 1.1) and not yet at 3 (lo 2.7)") {
    const Box2 b = predicted_position_box(p, 2.0, 0.0);
    CHECK(b.lo.x() == 1.0);
    CHECK(b.hi.x() == 3.0);
    CHECK(b.contains(Vec2(2.5, 0.0)));
    CHECK_FALSE(b.contains(Vec2(0.9, 0.0)));
    CHECK_FALSE(b.contains(Vec2(3.1, 0.0)));
  }
  SECTION("at a time inside one waypoint's interval the box reaches the next one") {
    const Box2 b = predicted_position_box(p, 1.0, 0.0);  // waypoint 1: [0.9, 1.1]
    CHECK(b.lo.x() == 0.0);
    CHECK(b.hi.x() == 2.0);
  }
  SECTION("before the departure it is the start, after the last upper bound the goal") {
    const Box2 before = predicted_position_box(p, -1.0, 0.0);
    CHECK(before.lo.x() == 0.0);
    CHECK(before.hi.x() == 0.0);
    const Box2 after = predicted_position_box(p, 10.0, 0.0);
    CHECK(after.lo.x() == 4.0);
    CHECK(after.hi.x() == 4.0);
  }
  SECTION("the margin grows the box on every side") {
    const Box2 b = predicted_position_box(p, 2.0, 0.25);
    CHECK(b.lo.x() == 0.75);
    CHECK(b.hi.x() == 3.25);
    CHECK(b.lo.y() == -0.25);
    CHECK(b.hi.y() == 0.25);
  }
  SECTION("a nominal plan (t- == t+) pins the vehicle to one leg") {
    std::vector<Waypoint> q;
    for (int i = 0; i <= 4; ++i) q.push_back(wp(i, 0.0, i, i));
    const Box2 b = predicted_position_box(q, 2.5, 0.0);
    CHECK(b.lo.x() == 2.0);
    CHECK(b.hi.x() == 3.0);
  }
  SECTION("bad input is an error, not a box") {
    CHECK_THROWS_AS(predicted_position_box({}, 1.0, 0.0), std::invalid_argument);
    std::vector<Waypoint> q = p;
    q[2].arrival = Interval{};
    CHECK_THROWS_AS(predicted_position_box(q, 1.0, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(predicted_position_box(p, 1.0, -1.0), std::invalid_argument);
  }
}

TEST_CASE("Property: a vehicle that keeps to its promise is always inside the predicted box", "[evaluation]") {
  // Random paths with intervals as a robust search makes them (lower and upper bounds both
  // grow along the path: each leg adds its best and its worst time); the vehicle passes each
  // waypoint at a random time inside its interval, in order, and moves linearly between
  // waypoints: at any time it must lie inside the box.
  StudyRng rng(42);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 2 + static_cast<int>(rng.uniform(0, 10));
    std::vector<Waypoint> path;
    std::vector<double> passed;
    double x = 0.0, y = 0.0, lo = 0.0, hi = 0.0, tp = 0.0;
    for (int i = 0; i < n; ++i) {
      if (i > 0) {
        x += rng.uniform(-1, 1);
        y += rng.uniform(-1, 1);
        const double dt = rng.uniform(0.1, 2.0), e = rng.uniform(0.0, 0.5);
        lo += dt * (1.0 - e);
        hi += dt * (1.0 + e);
        tp = rng.uniform(std::max(lo, tp), hi);
      }
      path.push_back(wp(x, y, lo, hi));
      passed.push_back(tp);
    }
    for (int k = 0; k < 20; ++k) {
      const double tq = rng.uniform(0.0, passed.back());
      std::size_t i = 0;
      while (i + 1 < passed.size() && passed[i + 1] < tq) ++i;
      if (i + 1 >= passed.size()) continue;
      if (!(passed[i + 1] > passed[i])) continue;
      const double f = (tq - passed[i]) / (passed[i + 1] - passed[i]);
      const Vec2 pos = path[i].position + f * (path[i + 1].position - path[i].position);
      const Box2 b = predicted_position_box(path, tq, 1e-9);
      INFO("trial " << trial << " t " << tq);
      REQUIRE(b.contains(pos));
    }
  }
}

TEST_CASE("Run measures: arrival ratio, interval and position coverage", "[evaluation]") {
  RunOutcome r;
  r.depart = 10.0;
  r.arrival = 22.0;
  r.promised = Interval{19.0, 23.0};
  r.predicted_box = Box2{Vec2(0, 0), Vec2(1, 1)};
  r.probe_position = Vec2(0.5, 2.0);
  const RunMeasures m = measure(r, 20.0);
  REQUIRE(m.arrival_ratio);
  CHECK(*m.arrival_ratio == Approx(1.2));
  CHECK(m.interval_covered == std::optional<bool>(true));
  CHECK(*m.interval_width_fraction == Approx(4.0 / 11.0));
  CHECK(m.position_covered == std::optional<bool>(false));
  r.arrival = 23.5;
  CHECK(measure(r, 20.0).interval_covered == std::optional<bool>(false));
  SECTION("no arrival: no ratio and no interval verdict; no optimum: no ratio") {
    RunOutcome u = r;
    u.arrival.reset();
    const RunMeasures a = measure(u, 20.0);
    CHECK_FALSE(a.arrival_ratio);
    CHECK_FALSE(a.interval_covered);
    CHECK_FALSE(measure(r, std::nullopt).arrival_ratio);
  }
}

TEST_CASE("Aggregates count what was judged and nothing else", "[evaluation]") {
  std::vector<RunOutcome> runs(4);
  std::vector<RunMeasures> ms(4);
  for (int i = 0; i < 4; ++i) {
    runs[i].success = i != 3;
    runs[i].replans = static_cast<std::uint64_t>(i);
    if (i < 3) ms[i].arrival_ratio = 1.0 + 0.1 * i;
  }
  ms[0].interval_covered = true;
  ms[1].interval_covered = false;
  ms[2].position_covered = true;
  const Aggregate a = aggregate(runs, ms);
  CHECK(a.runs == 4);
  CHECK(a.successes == 3);
  CHECK(a.success_rate == Approx(0.75));
  CHECK(a.arrival_ratio_median == Approx(1.1));
  CHECK(a.arrival_ratio_mean == Approx(1.1));
  CHECK(a.interval_judged == 2);
  CHECK(a.interval_coverage == Approx(0.5));
  CHECK(a.position_judged == 1);
  CHECK(a.position_coverage == Approx(1.0));
  CHECK(std::isnan(a.energy_used_mean_wh));
  CHECK(a.replans_mean == Approx(1.5));
  CHECK_THROWS_AS(aggregate(runs, {}), std::invalid_argument);
}

TEST_CASE("Quantiles interpolate like numpy's default", "[evaluation]") {
  CHECK(std::isnan(quantile({}, 0.5)));
  CHECK(quantile({3.0}, 0.9) == 3.0);
  CHECK(quantile({1, 2, 3, 4}, 0.5) == Approx(2.5));
  CHECK(quantile({4, 1, 3, 2}, 0.9) == Approx(3.7));  // numpy.quantile([1,2,3,4], 0.9) = 3.7
  CHECK(quantile({1, 2, 3, 4}, 0.0) == 1.0);
  CHECK(quantile({1, 2, 3, 4}, 1.0) == 4.0);
}

TEST_CASE("The study generator is fixed: the same numbers on every platform", "[evaluation]") {
  // splitmix64 from seed 0: the published reference sequence begins e220a8397b1dcdaf.
  StudyRng r(0);
  CHECK(r.next() == 0xe220a8397b1dcdafULL);
  CHECK(r.next() == 0x6e789e6aa1b965f4ULL);
  StudyRng a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const double u = a.uniform(-2.0, 3.0);
    CHECK(u == b.uniform(-2.0, 3.0));
    CHECK(u >= -2.0);
    CHECK(u < 3.0);
  }
  std::set<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 20; ++i)
    for (std::uint64_t j = 0; j < 20; ++j) seeds.insert(derive_seed(1, i, j));
  CHECK(seeds.size() == 400);
  CHECK(derive_seed(1, 2, 3) == derive_seed(1, 2, 3));
  CHECK(derive_seed(1, 2, 3) != derive_seed(2, 2, 3));
}

TEST_CASE("Strategies have names and nominal counterparts", "[evaluation]") {
  for (Strategy s : all_strategies()) CHECK(from_string<Strategy>(to_string(s)) == s);
  CHECK_FALSE(from_string<Strategy>("robust"));
  CHECK(nominal_counterpart(Algorithm::rzastar_tve) == Algorithm::zastar_tve);
  CHECK(nominal_counterpart(Algorithm::rtve) == Algorithm::tve);
  CHECK(nominal_counterpart(Algorithm::rastar_tve) == Algorithm::astar_tve);
  CHECK(nominal_counterpart(Algorithm::rztve) == Algorithm::ztve);
  CHECK(nominal_counterpart(Algorithm::ztve) == Algorithm::ztve);
}

// --- the distributed coordinator's bookkeeping (apps/evaluate_jobs.hpp) --------------------------

TEST_CASE("a result arriving twice for one job is counted once", "[evaluation][distributed]") {
  using meander::app::JobBook;
  JobBook book(4);
  // Jobs 0 and 1 go to node A, 2 to node B.
  REQUIRE(book.next() == std::optional<std::size_t>(0));
  REQUIRE(book.next() == std::optional<std::size_t>(1));
  REQUIRE(book.next() == std::optional<std::size_t>(2));
  CHECK(book.complete(0));
  // Node A falls silent and is lost with job 1 unanswered: it goes back to the front.
  CHECK(book.give_back({1}) == 1);
  CHECK(book.reruns() == 1);
  CHECK(book.next() == std::optional<std::size_t>(1));  // handed out again, to node B
  // Both answer job 1: the late one of the lost node A, then B's.
  CHECK(book.complete(1));
  CHECK_FALSE(book.complete(1));
  CHECK(book.duplicates() == 1);
  CHECK(book.completed() == 2);
  // The same result a third time, and a result for a job that does not exist: not counted as done.
  CHECK_FALSE(book.complete(1));
  CHECK_FALSE(book.complete(9));
  CHECK(book.duplicates() == 2);
  CHECK(book.completed() == 2);
  CHECK_FALSE(book.finished());
  CHECK(book.complete(2));
  CHECK(book.next() == std::optional<std::size_t>(3));
  CHECK(book.complete(3));
  CHECK(book.finished());
  CHECK(book.remaining() == 0);
  CHECK_FALSE(book.next().has_value());
}

TEST_CASE("a lost node gives back only its jobs that are not done, in order", "[evaluation][distributed]") {
  using meander::app::JobBook;
  JobBook book(6);
  for (int i = 0; i < 4; ++i) (void)book.next();  // 0..3 out
  CHECK(book.complete(2));                         // 2 answered before the node died
  CHECK(book.give_back({0, 2, 3}) == 2);           // 0 and 3 back, 2 is done
  CHECK(book.next() == std::optional<std::size_t>(0));
  CHECK(book.next() == std::optional<std::size_t>(3));
  CHECK(book.next() == std::optional<std::size_t>(4));
  // A job given back whose late result then arrives is skipped when its turn comes.
  CHECK(book.give_back({5}) == 1);  // (5 was never handed out here; the queue has it twice now)
  CHECK(book.complete(5));
  CHECK_FALSE(book.next().has_value());  // both queued 5s are skipped: it is done
  CHECK(book.duplicates() == 0);
}
