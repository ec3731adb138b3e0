// The glider energy model (hand-computed figures) and the battery monitor, deterministic on
// CAF's test scheduler: every message is run by the test thread, one job at a time.

#include "actors/battery_monitor.hpp"
#include "domain/energy_model.hpp"

#include <caf/all.hpp>
#include <caf/scheduler/test_coordinator.hpp>

#include "tests/actor_test_support.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

using namespace meander;
using namespace meander::actors;
using Catch::Matchers::Contains;

namespace {

/// 1 W hotel, 120 J per 90 m dive at 0.15 m/s (a 1200 s cycle), 0.5 Wh reserve, hours as the
/// planning time unit: one hour costs (3600 J + 3 * 120 J) / 3600 = 1.1 Wh.
GliderEnergyModel test_model() {
  GliderEnergyModel m;
  m.hotel_w = 1.0;
  m.pump_j_per_dive = 120.0;
  m.dive_depth_m = 90.0;
  m.vertical_speed_mps = 0.15;
  m.reserve_wh = 0.5;
  m.seconds_per_time_unit = 3600.0;
  return m;
}

/// A found two-waypoint route leaving at `depart` and arriving in [lo, hi] (time units).
SearchResult route(double depart, double lo, double hi) {
  SearchResult r;
  r.status = SearchStatus::found;
  r.algorithm = Algorithm::rzastar_tve;
  r.depart_time = depart;
  r.arrival = {lo, hi};
  Waypoint a;
  a.position = {0.0, 0.0};
  a.vertex = 0;
  a.arrival = {depart, depart};
  Waypoint b;
  b.position = {1.0, 1.0};
  b.vertex = 1;
  b.arrival = {lo, hi};
  b.profile = 0;
  r.path = {a, b};
  return r;
}

}  // namespace

// -- The energy model -------------------------------------------------------------------------

TEST_CASE("a dive cycle lasts twice the dive depth over the vertical speed") {
  const GliderEnergyModel m = test_model();
  CHECK(m.cycle_s() == Approx(1200.0));
  CHECK(m.dives_for_duration(3600.0) == Approx(3.0));
  CHECK(m.dives_for_duration(600.0) == Approx(0.5));
  CHECK(m.dives_for_duration(0.0) == 0.0);
}

TEST_CASE("the energy of a duration is hotel load plus pump energy per dive") {
  const GliderEnergyModel m = test_model();
  // (1 W * 3600 s + 120 J * 3) / 3600 = 1.1 Wh
  CHECK(m.energy_for_duration_wh(3600.0) == Approx(1.1));
  // (1 W * 900 s + 120 J * 0.75) / 3600 = 0.275 Wh
  CHECK(m.energy_for_duration_wh(900.0) == Approx(0.275));
  GliderEnergyModel pump_only = m;
  pump_only.hotel_w = 0.0;
  CHECK(pump_only.energy_for_duration_wh(3600.0) == Approx(0.1));
}

TEST_CASE("a plan's energy runs from its departure to the upper or lower arrival bound") {
  const GliderEnergyModel m = test_model();
  const SearchResult r = route(2.0, 2.5, 3.0);  // 0.5 h nominal, 1 h worst case
  CHECK(m.plan_energy_wh(r, true) == Approx(1.1));
  CHECK(m.plan_energy_wh(r, false) == Approx(0.55));
  GliderEnergyModel seconds = m;
  seconds.seconds_per_time_unit = 1.0;
  CHECK(seconds.plan_energy_wh(route(0.0, 1800.0, 3600.0), true) == Approx(1.1));
}

TEST_CASE("the energy check subtracts the reserve and the worst-case need from what is left") {
  const GliderEnergyModel m = test_model();
  const SearchResult r = route(2.0, 2.5, 3.0);
  const EnergyCheck ok = check_energy(m, 2.0, r);
  CHECK(ok.remaining_wh == 2.0);
  CHECK(ok.needed_wh == Approx(1.1));
  CHECK(ok.margin_wh == Approx(0.4));
  CHECK(ok.sufficient);
  const EnergyCheck short_of = check_energy(m, 1.5, r);
  CHECK(short_of.margin_wh == Approx(-0.1));
  CHECK_FALSE(short_of.sufficient);
  // Exactly the reserve plus the need is enough.
  GliderEnergyModel exact = m;
  exact.hotel_w = 1.0;
  exact.pump_j_per_dive = 0.0;
  exact.reserve_wh = 1.0;
  CHECK(check_energy(exact, 2.0, r).sufficient);
}

TEST_CASE("the default model is valid and in the documented Slocum ranges") {
  const GliderEnergyModel m;
  REQUIRE_NOTHROW(m.validate());
  CHECK(m.hotel_w >= 0.5);
  CHECK(m.hotel_w <= 1.0);
  CHECK(m.pump_j_per_dive >= 50.0);
  CHECK(m.pump_j_per_dive <= 150.0);
}

TEST_CASE("an invalid energy model is rejected with the name of the field") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto with = [](auto change) {
    GliderEnergyModel m = test_model();
    change(m);
    return m;
  };
  CHECK_THROWS_WITH(with([](auto& m) { m.hotel_w = -0.1; }).validate(), Contains("hotel_w"));
  CHECK_THROWS_WITH(with([&](auto& m) { m.hotel_w = nan; }).validate(), Contains("hotel_w"));
  CHECK_THROWS_WITH(with([](auto& m) { m.pump_j_per_dive = -1.0; }).validate(),
                    Contains("pump_j_per_dive"));
  CHECK_THROWS_WITH(with([](auto& m) { m.dive_depth_m = 0.0; }).validate(),
                    Contains("dive_depth_m"));
  CHECK_THROWS_WITH(with([&](auto& m) { m.dive_depth_m = inf; }).validate(),
                    Contains("dive_depth_m"));
  CHECK_THROWS_WITH(with([](auto& m) { m.vertical_speed_mps = 0.0; }).validate(),
                    Contains("vertical_speed_mps"));
  CHECK_THROWS_WITH(with([](auto& m) { m.reserve_wh = -1.0; }).validate(),
                    Contains("reserve_wh"));
  CHECK_THROWS_WITH(with([](auto& m) { m.seconds_per_time_unit = 0.0; }).validate(),
                    Contains("seconds_per_time_unit"));
  // Zero loads and a zero reserve are allowed.
  CHECK_NOTHROW(with([](auto& m) {
                  m.hotel_w = 0.0;
                  m.pump_j_per_dive = 0.0;
                  m.reserve_wh = 0.0;
                }).validate());
  // check_energy validates the model too.
  CHECK_THROWS_AS(check_energy(with([](auto& m) { m.vertical_speed_mps = -1.0; }), 2.0,
                               route(0.0, 1.0, 1.0)),
                  std::invalid_argument);
}

TEST_CASE("durations, readings and plans that cannot be costed are rejected") {
  const GliderEnergyModel m = test_model();
  CHECK_THROWS_WITH(m.dives_for_duration(-1.0), Contains("duration_s"));
  CHECK_THROWS_AS(m.energy_for_duration_wh(std::nan("")), std::invalid_argument);
  CHECK_THROWS_WITH(check_energy(m, -0.1, route(0.0, 1.0, 1.0)), Contains("remaining_wh"));
  SearchResult none;
  none.status = SearchStatus::no_route;
  CHECK_THROWS_WITH(m.plan_energy_wh(none, true), Contains("no_route"));
  SearchResult backwards = route(2.0, 1.0, 1.5);
  CHECK_THROWS_AS(m.plan_energy_wh(backwards, true), std::invalid_argument);
  SearchResult endless = route(0.0, 1.0, std::numeric_limits<double>::infinity());
  CHECK_THROWS_AS(m.plan_energy_wh(endless, true), std::invalid_argument);
  CHECK(m.plan_energy_wh(endless, false) == Approx(1.1));
}

// -- The battery monitor ----------------------------------------------------------------------

namespace {

static_assert(std::is_constructible_v<goal_sink_actor, search_coordinator_actor>,
              "the search coordinator must be usable as the monitor's goal sink");

struct test_config : caf::actor_system_config {
  test_config() {
    set("scheduler.policy", caf::atom("testing"));
    register_meander_types(*this);
  }
};

/// Stands in for the search coordinator: records every goal it is sent.
goal_sink_actor::behavior_type fake_coordinator(goal_sink_actor::pointer,
                                                std::shared_ptr<std::vector<goal_update>> out) {
  return {[out](const goal_update& g) { out->push_back(g); }};
}

fallback_subscriber_actor::behavior_type report_collector(
    fallback_subscriber_actor::pointer, std::shared_ptr<std::vector<fallback_triggered>> out) {
  return {[out](const fallback_triggered& f) { out->push_back(f); }};
}

const Vec2 kFallbackGoal{4.0, -2.5};

struct fixture {
  fixture()
      : sys(cfg),
        sched(dynamic_cast<caf::scheduler::test_coordinator&>(sys.scheduler())),
        goals(std::make_shared<std::vector<goal_update>>()),
        reports(std::make_shared<std::vector<fallback_triggered>>()) {
    BatteryMonitorSettings s;
    s.model = test_model();
    s.fallback_goal = kFallbackGoal;
    coordinator = sys.spawn(fake_coordinator, goals);
    subscriber = sys.spawn(report_collector, reports);
    monitor = spawn_battery_monitor(sys, s, coordinator, subscriber);
    sched.run();
  }
  ~fixture() {
    caf::anon_send_exit(monitor, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(coordinator, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(subscriber, caf::exit_reason::user_shutdown);
    sched.run();
  }

  void reading(double time_s, double remaining_wh) {
    caf::anon_send(monitor, battery_reading{time_s, remaining_wh});
    sched.run();
  }
  void plan(SearchResult r, bool to_fallback) {
    caf::anon_send(monitor, plan_published{std::move(r), to_fallback});
    sched.run();
  }

  battery_status status() { return test::query_status<battery_status>(sys, sched, monitor); }

  test_config cfg;
  caf::actor_system sys;
  caf::scheduler::test_coordinator& sched;
  std::shared_ptr<std::vector<goal_update>> goals;
  std::shared_ptr<std::vector<fallback_triggered>> reports;
  goal_sink_actor coordinator;
  fallback_subscriber_actor subscriber;
  battery_monitor_actor monitor;
};

}  // namespace

TEST_CASE("the monitor refuses an invalid energy model or fallback goal at spawn") {
  fixture f;
  BatteryMonitorSettings s;
  s.model.hotel_w = -1.0;
  CHECK_THROWS_WITH(spawn_battery_monitor(f.sys, s, f.coordinator, f.subscriber),
                    Contains("hotel_w"));
  BatteryMonitorSettings g;
  g.fallback_goal = {std::nan(""), 0.0};
  CHECK_THROWS_AS(spawn_battery_monitor(f.sys, g, f.coordinator, f.subscriber),
                  std::invalid_argument);
}

TEST_CASE("a reading above reserve plus the plan's need triggers nothing") {
  fixture f;
  f.plan(route(2.0, 2.5, 3.0), false);  // needs 1.1 Wh worst case
  f.reading(10.0, 5.0);
  CHECK(f.goals->empty());
  CHECK(f.reports->empty());
  const battery_status s = f.status();
  REQUIRE(s.has_check);
  CHECK(s.check.remaining_wh == 5.0);
  CHECK(s.check.needed_wh == Approx(1.1));
  CHECK(s.check.margin_wh == Approx(3.4));
  CHECK(s.check.sufficient);
  CHECK_FALSE(s.fallback_active);
  CHECK(s.readings == 1);
  CHECK(s.plans == 1);
}

TEST_CASE("a low reading without a plan triggers nothing: there is nothing to check") {
  fixture f;
  f.reading(10.0, 0.1);
  SearchResult none;
  none.status = SearchStatus::no_route;
  f.plan(none, false);
  CHECK(f.goals->empty());
  CHECK(f.reports->empty());
  const battery_status s = f.status();
  CHECK_FALSE(s.has_check);
  CHECK_FALSE(s.has_plan);
}

TEST_CASE("a reading below the plan's need sends the fallback goal once and reports it") {
  fixture f;
  f.plan(route(2.0, 2.5, 3.0), false);
  f.reading(10.0, 5.0);
  f.reading(100.0, 1.5);  // 1.5 - 0.5 - 1.1 = -0.1 Wh
  REQUIRE(f.goals->size() == 1);
  CHECK(f.goals->front().goal.x() == kFallbackGoal.x());
  CHECK(f.goals->front().goal.y() == kFallbackGoal.y());
  REQUIRE(f.reports->size() == 1);
  const fallback_triggered& r = f.reports->front();
  CHECK(r.time_s == 100.0);
  CHECK(r.margin_wh == Approx(-0.1));
  CHECK(r.remaining_wh == 1.5);
  CHECK(r.needed_wh == Approx(1.1));
  CHECK(r.fallback_goal.x() == kFallbackGoal.x());
  CHECK(r.fallback_goal.y() == kFallbackGoal.y());

  // Further low readings and a stale plan to the primary goal do not repeat the decision.
  f.reading(200.0, 1.4);
  f.plan(route(2.0, 2.5, 3.0), false);
  f.reading(250.0, 1.3);
  CHECK(f.goals->size() == 1);
  CHECK(f.reports->size() == 1);
  battery_status s = f.status();
  CHECK(s.fallback_active);
  CHECK(s.triggers == 1);
  CHECK(s.stale_plans == 1);
  CHECK_FALSE(s.check.sufficient);

  // The plan to the fallback fits (0.275 Wh): it does not trigger again.
  f.plan(route(2.0, 2.1, 2.25), true);
  f.reading(300.0, 1.2);
  CHECK(f.goals->size() == 1);
  CHECK(f.reports->size() == 1);
  s = f.status();
  CHECK(s.plan_to_fallback);
  CHECK(s.check.needed_wh == Approx(0.275));
  CHECK(s.check.margin_wh == Approx(1.2 - 0.5 - 0.275));
  CHECK(s.check.sufficient);
  CHECK(s.triggers == 1);
}

TEST_CASE("a fallback plan that does not fit either sends nothing more") {
  fixture f;
  f.plan(route(0.0, 1.0, 1.0), false);
  f.reading(1.0, 1.0);  // 1.0 - 0.5 - 1.1 < 0
  REQUIRE(f.goals->size() == 1);
  f.plan(route(0.0, 1.0, 1.0), true);
  f.reading(2.0, 0.9);
  CHECK(f.goals->size() == 1);
  CHECK(f.reports->size() == 1);
  CHECK_FALSE(f.status().check.sufficient);
}

TEST_CASE("a plan that arrives after a low reading triggers the decision itself") {
  fixture f;
  f.reading(50.0, 1.5);
  CHECK(f.goals->empty());
  f.plan(route(2.0, 2.5, 3.0), false);
  REQUIRE(f.goals->size() == 1);
  REQUIRE(f.reports->size() == 1);
  CHECK(f.reports->front().time_s == 50.0);
}

TEST_CASE("stale and malformed readings are dropped") {
  fixture f;
  f.plan(route(2.0, 2.5, 3.0), false);
  f.reading(100.0, 5.0);
  f.reading(90.0, 0.1);  // older than the latest: dropped, no trigger
  f.reading(110.0, -1.0);
  f.reading(120.0, std::numeric_limits<double>::quiet_NaN());
  CHECK(f.goals->empty());
  const battery_status s = f.status();
  CHECK(s.readings == 1);
  CHECK(s.stale_readings == 1);
  CHECK(s.rejected_readings == 2);
  CHECK(s.check.remaining_wh == 5.0);
}

TEST_CASE("after rearm a new shortfall is a new decision") {
  fixture f;
  f.plan(route(2.0, 2.5, 3.0), false);
  f.reading(100.0, 1.5);
  REQUIRE(f.goals->size() == 1);
  caf::anon_send(f.monitor, rearm_atom::value);
  f.sched.run();
  CHECK_FALSE(f.status().fallback_active);
  f.plan(route(3.0, 3.5, 4.0), false);  // a new primary goal, still 1.1 Wh
  CHECK(f.goals->size() == 2);
  CHECK(f.reports->size() == 2);
  CHECK(f.status().triggers == 2);
}
