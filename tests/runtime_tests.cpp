// The runtime layer of the actor runtime: forecast ingestion and current interpolation on CAF's
// test scheduler, the battery fallback through the real coordinator and pool, and
// PlannerRuntime on the real scheduler (wait_idle; timeouts are only hang guards).

#include "actors/battery_monitor.hpp"
#include "actors/costing_pool.hpp"
#include "actors/current_interpolation.hpp"
#include "actors/forecast_ingest.hpp"
#include "actors/runtime.hpp"
#include "actors/search_coordinator.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"

#include <caf/all.hpp>
#include <caf/scheduler/test_coordinator.hpp>

#include "tests/actor_test_support.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

using namespace meander;
using namespace meander::actors;
namespace fs = std::filesystem;
using std::chrono::milliseconds;

namespace {

constexpr milliseconds kHangGuard{60000};  // never reached unless something hangs

/// A small planar jet mission (21 x 17 vertices) with a 2-thread runtime section.
std::string jet_mission_yaml(const std::string& extra = "") {
  return "field: { kind: meandering_jet }\n"
         "vehicle: { speed: 0.5 }\n"
         "uncertainty: { current: 0.05, speed: 0.05 }\n"
         "domain: { x: [0, 10], y: [-4, 4] }\n"
         "graph: { spacing: 0.5, connectivity: 16 }\n"
         "search: { algorithm: RZA*TVE }\n"
         "mission: { start: [1, -3], goal: [9, 3] }\n"
         "runtime: { threads: 2, slice_expansions: 4 }\n" +
         extra;
}

MissionConfig jet_mission(const std::string& extra = "") {
  return parse_mission_config(jet_mission_yaml(extra), "runtime_test.yaml");
}

FieldConfig jet_field(double b0) {
  FieldConfig f;
  f.kind = FieldConfig::Kind::meandering_jet;
  f.jet.B0 = b0;
  return f;
}

void require_same(const SearchResult& a, const SearchResult& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.arrival.lo == b.arrival.lo);
  CHECK(a.arrival.hi == b.arrival.hi);
  REQUIRE(a.path.size() == b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    CHECK(a.path[i].vertex == b.path[i].vertex);
    CHECK(a.path[i].arrival.lo == b.path[i].arrival.lo);
    CHECK(a.path[i].arrival.hi == b.path[i].arrival.hi);
  }
}

/// Every event queued so far.
std::vector<RuntimeEvent> drain(PlannerRuntime& rt) {
  std::vector<RuntimeEvent> out;
  while (auto e = rt.next_event(milliseconds(0))) out.push_back(std::move(*e));
  return out;
}

std::vector<RuntimeEvent> of_kind(const std::vector<RuntimeEvent>& events, RuntimeEvent::Kind k) {
  std::vector<RuntimeEvent> out;
  for (const auto& e : events)
    if (e.kind == k) out.push_back(e);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// PlannerRuntime on the real scheduler

TEST_CASE("a runtime plans nothing before its first forecast") {
  PlannerRuntime rt(jet_mission());
  rt.position_fix(0.0, Vec2(1, -3));
  REQUIRE(rt.wait_idle(kHangGuard));
  CHECK(drain(rt).empty());
  const RuntimeCounters c = rt.counters();
  CHECK(c.forecast_version == 0);
  CHECK(c.searches_started == 0);
  CHECK_FALSE(c.busy);
}

TEST_CASE("an analytic forecast gives version 1 and the plan run_search finds on the same problem") {
  const MissionConfig m = jet_mission();
  PlannerRuntime rt(m);
  ForecastSource src;
  src.analytic = jet_field(1.2);
  src.label = "jet 1.2";
  rt.load_forecast(src);
  REQUIRE(rt.wait_idle(kHangGuard));
  const auto events = drain(rt);
  REQUIRE(events.size() == 2);
  CHECK(events[0].kind == RuntimeEvent::Kind::forecast_loaded);
  CHECK(events[0].forecast_version == 1);
  CHECK(events[0].forecast_label == "jet 1.2");
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  CHECK(events[1].forecast_version == 1);
  CHECK_FALSE(events[1].to_fallback);
  CHECK(events[1].goal == m.goal);
  const SearchResult want = run_search(make_problem(m, make_forecast_snapshot(m, *src.analytic)));
  REQUIRE(want.status == SearchStatus::found);
  require_same(events[1].plan, want);
  const RuntimeCounters c = rt.counters();
  CHECK(c.forecasts_loaded == 1);
  CHECK(c.forecast_version == 1);
  CHECK(c.plans_published == 1);
  CHECK(c.searches_started == 1);
  CHECK_FALSE(c.busy);
}

TEST_CASE("a second forecast and a position fix replan on the newest data") {
  const MissionConfig m = jet_mission();
  PlannerRuntime rt(m);
  ForecastSource a;
  a.analytic = jet_field(1.2);
  rt.load_forecast(a);
  REQUIRE(rt.wait_idle(kHangGuard));
  drain(rt);

  ForecastSource b;
  b.analytic = jet_field(0.8);
  rt.load_forecast(b);
  REQUIRE(rt.wait_idle(kHangGuard));
  auto events = drain(rt);
  REQUIRE(events.size() == 2);
  CHECK(events[0].kind == RuntimeEvent::Kind::forecast_loaded);
  CHECK(events[0].forecast_version == 2);
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  CHECK(events[1].forecast_version == 2);
  PlanningProblem p = make_problem(m, make_forecast_snapshot(m, *b.analytic));
  require_same(events[1].plan, run_search(p));

  rt.position_fix(1.5, Vec2(2, -2));
  REQUIRE(rt.wait_idle(kHangGuard));
  events = drain(rt);
  REQUIRE(events.size() == 1);
  REQUIRE(events[0].kind == RuntimeEvent::Kind::plan);
  p.start = Vec2(2, -2);
  p.depart_time = 1.5;
  const SearchResult want = run_search(p);
  CHECK(events[0].plan.depart_time == 1.5);
  require_same(events[0].plan, want);
}

TEST_CASE("stop returns promptly in the middle of a search and leaves queued events readable") {
  // A fine grid: the search runs for seconds, so stop() lands mid-search.
  MissionConfig m = parse_mission_config(
      "field: { kind: meandering_jet }\nvehicle: { speed: 0.5 }\n"
      "uncertainty: { current: 0.05, speed: 0.05 }\ndomain: { x: [0, 10], y: [-4, 4] }\n"
      "graph: { spacing: 0.01, connectivity: 32 }\nsearch: { algorithm: RTVE }\n"
      "mission: { start: [1, -3], goal: [9, 3] }\nruntime: { threads: 2, slice_expansions: 8 }\n",
      "slow.yaml");
  auto rt = std::make_unique<PlannerRuntime>(m);
  ForecastSource src;
  src.analytic = jet_field(1.2);
  rt->load_forecast(src);
  // The forecast event comes before the search starts; the search then runs.
  auto first = rt->next_event(kHangGuard);
  REQUIRE(first);
  CHECK(first->kind == RuntimeEvent::Kind::forecast_loaded);
  const auto guard = std::chrono::steady_clock::now() + kHangGuard;
  while (rt->counters().searches_started == 0 && std::chrono::steady_clock::now() < guard)
    std::this_thread::sleep_for(milliseconds(1));
  REQUIRE(rt->counters().searches_started == 1);
  CHECK(rt->counters().busy);  // the search takes minutes
  const auto t0 = std::chrono::steady_clock::now();
  rt->stop();
  const auto stop_ms =
      std::chrono::duration_cast<milliseconds>(std::chrono::steady_clock::now() - t0).count();
  INFO("stop took " << stop_ms << " ms");
  CHECK(stop_ms < 10000);  // a hang guard: one slice is milliseconds
  CHECK(rt->wait_idle(milliseconds(0)));  // nothing runs any more
  rt->stop();                             // idempotent
  CHECK(drain(*rt).empty());              // abandoned: no plan
  CHECK(rt->counters().plans_published == 0);
  rt.reset();
}
