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
#include "config/problem_builder.hpp"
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
    CHECK(a.path[i].position.x() == b.path[i].position.x());
    CHECK(a.path[i].position.y() == b.path[i].position.y());
    CHECK(a.path[i].arrival.lo == b.path[i].arrival.lo);
    CHECK(a.path[i].arrival.hi == b.path[i].arrival.hi);
  }
  // Refined (search.refine, the default) on both sides or on neither.
  REQUIRE(a.refinement.has_value() == b.refinement.has_value());
  if (a.refinement) CHECK(a.refinement->graph_arrival.hi == b.refinement->graph_arrival.hi);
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


// ---------------------------------------------------------------------------------------------
// Deterministic fixtures on CAF's test scheduler

struct test_config : caf::actor_system_config {
  test_config() {
    set("scheduler.policy", caf::atom("testing"));
    register_meander_types(*this);
  }
};

/// Everything the actors under test send to the outside.
struct Inbox {
  std::vector<forecast_snapshot> snapshots;
  std::vector<forecast_rejected> rejections;
  std::vector<forecast_update> updates;
  std::vector<plan_result> plans;
  std::vector<fallback_triggered> fallbacks;
};

using collector_actor =
    caf::typed_actor<caf::reacts_to<forecast_snapshot>, caf::reacts_to<forecast_rejected>,
                     caf::reacts_to<forecast_update>, caf::reacts_to<plan_result>,
                     caf::reacts_to<fallback_triggered>>;

collector_actor::behavior_type collector(collector_actor::pointer, std::shared_ptr<Inbox> in) {
  return {
      [in](const forecast_snapshot& s) { in->snapshots.push_back(s); },
      [in](const forecast_rejected& r) { in->rejections.push_back(r); },
      [in](const forecast_update& u) { in->updates.push_back(u); },
      [in](const plan_result& r) { in->plans.push_back(r); },
      [in](const fallback_triggered& f) { in->fallbacks.push_back(f); },
  };
}

struct sched_fixture {
  test_config cfg;
  caf::actor_system sys{cfg};
  caf::scheduler::test_coordinator& sched{
      dynamic_cast<caf::scheduler::test_coordinator&>(sys.scheduler())};
  std::shared_ptr<Inbox> inbox = std::make_shared<Inbox>();
  collector_actor out = sys.spawn(collector, inbox);
  std::vector<caf::actor_addr> to_stop;

  template <class Handle>
  Handle keep(Handle h) {
    to_stop.push_back(caf::actor_cast<caf::actor_addr>(h));
    return h;
  }
  ~sched_fixture() {
    for (auto& a : to_stop) caf::anon_send_exit(a, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(out, caf::exit_reason::user_shutdown);
    sched.run();
  }
};

forecast_load analytic_load(double b0, const std::string& label = "") {
  forecast_load r;
  r.analytic = jet_field(b0);
  r.label = label;
  return r;
}

/// A scratch directory with small HYCOM-layout forecasts over [-74, -73] x [39, 40] (land west
/// of -73.8), and a geographic mission crossing it.
struct GeoScratch {
  fs::path dir;
  GeoScratch() {
    dir = fs::temp_directory_path() / ("meander_runtime_tests_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~GeoScratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string forecast(const std::string& name, double u_mps) const {
    SyntheticForecastSpec s;
    s.layout = SyntheticForecastSpec::Layout::hycom;
    s.lon0_deg = -74.0;
    s.lon1_deg = -73.0;
    s.lat0_deg = 39.0;
    s.lat1_deg = 40.0;
    s.nlon = 21;
    s.nlat = 21;
    s.depths_m = {0.0, 10.0};
    s.ntimes = 72;
    s.start_hours = (1717200000.0 - 946684800.0) / 3600.0;  // 2024-06-01T00Z
    s.velocity_mps = [u_mps](double, double, double, double) {
      return std::pair<double, double>{u_mps, 0.0};
    };
    s.is_land = [](double lon, double) { return lon < -73.8; };
    const fs::path p = dir / name;
    write_synthetic_forecast(p.string(), s);
    return p.string();
  }
  std::string corrupt(const std::string& name) const {
    const fs::path p = dir / name;
    std::ofstream(p) << "CDF\001 this is not a netCDF file at all\n";
    return p.string();
  }
  MissionConfig mission(const std::string& nc, const std::string& extra = "") const {
    return parse_mission_config(
        "field: { kind: forecast, files: [" + nc + "] }\n"
        "vehicle: { speed: 0.3 }\n"
        "domain: { lon: [-73.95, -73.05], lat: [39.2, 39.8] }\n"
        "graph: { spacing: 3000, connectivity: 16 }\n"
        "search: { algorithm: A*TVE }\n"
        "mission: { start: { lon: -73.6, lat: 39.5 }, goal: { lon: -73.3, lat: 39.5 }, "
        "departure_time: \"2024-06-01T02:00:00Z\" }\n"
        "runtime: { threads: 2, slice_expansions: 4 }\n" + extra,
        (dir / "mission.yaml").string());
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Forecast ingestion and current interpolation (deterministic)

TEST_CASE("ingestion versions good snapshots 1, 2, 3 in order") {
  sched_fixture f;
  auto mission = std::make_shared<const MissionConfig>(jet_mission());
  auto ingest = f.keep(spawn_forecast_ingest(f.sys, mission, f.out, f.out, IngestThread::scheduled));
  for (double b0 : {1.2, 1.0, 0.8}) caf::anon_send(ingest, analytic_load(b0));
  f.sched.run();
  REQUIRE(f.inbox->snapshots.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(f.inbox->snapshots[i].version == i + 1);
    REQUIRE(f.inbox->snapshots[i].snapshot != nullptr);
    CHECK(f.inbox->snapshots[i].snapshot->id.label == "meandering_jet");
    CHECK(f.inbox->snapshots[i].snapshot->graph != nullptr);
  }
  const auto* jet = dynamic_cast<const MeanderingJet*>(f.inbox->snapshots[2].snapshot->field.get());
  REQUIRE(jet != nullptr);
  CHECK(jet->params().B0 == 0.8);
  CHECK(f.inbox->rejections.empty());
  const auto st = test::query_status<ingest_status>(f.sys, f.sched, ingest);
  CHECK(st.loaded == 3);
  CHECK(st.rejected == 0);
}

TEST_CASE("a forecast ingestion cannot use is rejected by name and uses no version") {
  sched_fixture f;
  auto mission = std::make_shared<const MissionConfig>(jet_mission());
  auto ingest = f.keep(spawn_forecast_ingest(f.sys, mission, f.out, f.out, IngestThread::scheduled));
  forecast_load files;  // a planar mission has no forecast files to read
  files.files = {"/nowhere/run.nc"};
  caf::anon_send(ingest, files);
  forecast_load bad_kind;
  bad_kind.analytic = FieldConfig{};
  bad_kind.analytic->kind = FieldConfig::Kind::forecast;
  bad_kind.label = "wrong kind";
  caf::anon_send(ingest, bad_kind);
  bad_kind.label.clear();  // unnamed: labelled by its kind, as a good one would be
  caf::anon_send(ingest, bad_kind);
  caf::anon_send(ingest, forecast_load{});  // neither files nor a field
  caf::anon_send(ingest, analytic_load(1.0, "good"));
  f.sched.run();
  REQUIRE(f.inbox->rejections.size() == 4);
  CHECK(f.inbox->rejections[0].label == "/nowhere/run.nc");
  CHECK(f.inbox->rejections[0].files == std::vector<std::string>{"/nowhere/run.nc"});
  CHECK(f.inbox->rejections[0].message.find("not a forecast mission") != std::string::npos);
  CHECK(f.inbox->rejections[1].label == "wrong kind");
  CHECK(f.inbox->rejections[1].message.find("field.kind") != std::string::npos);
  CHECK(f.inbox->rejections[2].label == "forecast");
  CHECK(f.inbox->rejections[3].label == "no forecast");
  CHECK(f.inbox->rejections[3].message.find("needs files or an analytic field") != std::string::npos);
  REQUIRE(f.inbox->snapshots.size() == 1);
  CHECK(f.inbox->snapshots[0].version == 1);  // rejected forecasts took no version
  CHECK(f.inbox->snapshots[0].snapshot->id.label == "good");
}

TEST_CASE("interpolation passes on newer snapshots only, with their graph") {
  sched_fixture f;
  auto interp = f.keep(spawn_current_interpolation(f.sys, f.out, f.out));
  const MissionConfig m = jet_mission();
  auto snap = [&](double b0) {
    return std::make_shared<const ForecastSnapshot>(make_forecast_snapshot(m, jet_field(b0)));
  };
  const auto s2 = snap(1.0);
  caf::anon_send(interp, forecast_snapshot{2, s2});
  caf::anon_send(interp, forecast_snapshot{1, snap(1.2)});  // older: ignored
  caf::anon_send(interp, forecast_snapshot{2, snap(0.5)});  // same version: ignored
  caf::anon_send(interp, forecast_snapshot{3, nullptr});    // no snapshot: ignored
  f.sched.run();
  REQUIRE(f.inbox->updates.size() == 1);
  CHECK(f.inbox->updates[0].version == 2);
  CHECK(f.inbox->updates[0].field == s2->field);
  CHECK(f.inbox->updates[0].graph == s2->graph);
  REQUIRE(f.inbox->snapshots.size() == 1);
  CHECK(f.inbox->snapshots[0].snapshot == s2);
  const auto now = test::query_status<forecast_snapshot>(f.sys, f.sched, interp);
  CHECK(now.version == 2);
  CHECK(now.snapshot == s2);  // shared, not copied
}

TEST_CASE("a batched current query answers every point in one message, as the field does") {
  sched_fixture f;
  auto interp = f.keep(spawn_current_interpolation(f.sys, f.out, f.out));
  current_query q;
  for (int i = 0; i < 60; ++i) q.points.push_back({0.2 * i, -4.0 + 0.15 * i, 0.1 * i});
  q.points.push_back({50.0, 0.0, 0.0});  // a linear field's outside

  caf::scoped_actor self{f.sys};
  auto ask = [&](const current_query& query) {
    self->send(interp, query);
    f.sched.run();
    std::vector<current_samples> replies;
    while (self->mailbox().size() > 0)
      self->receive([&](const current_samples& s) { replies.push_back(s); },
                    caf::after(std::chrono::seconds(0)) >> [] {});
    REQUIRE(replies.size() == 1);  // one message per batch
    return replies.front();
  };
  // Before any snapshot: version 0, nothing covered.
  const current_samples none = ask(q);
  CHECK(none.version == 0);
  REQUIRE(none.statuses.size() == q.points.size());
  for (auto st : none.statuses) CHECK(st == FieldStatus::outside_space);

  FieldConfig lin;
  lin.kind = FieldConfig::Kind::linear;
  lin.velocity = Vec2(0.1, -0.05);
  lin.gradient << 0.01, 0.02, -0.03, 0.0;
  const MissionConfig m = jet_mission();
  const auto s = std::make_shared<const ForecastSnapshot>(make_forecast_snapshot(m, lin));
  caf::anon_send(interp, forecast_snapshot{1, s});
  f.sched.run();
  const current_samples got = ask(q);
  CHECK(got.version == 1);
  REQUIRE(got.velocities.size() == q.points.size());
  REQUIRE(got.statuses.size() == q.points.size());
  std::size_t ok = 0;
  for (std::size_t i = 0; i < q.points.size(); ++i) {
    Vec2 want;
    const FieldStatus st = s->field->velocity(q.points[i].x, q.points[i].y, q.points[i].t, want);
    CHECK(got.statuses[i] == st);
    if (st == FieldStatus::ok) {
      ++ok;
      CHECK(got.velocities[i] == want);
    }
  }
  CHECK(ok >= 40);
  CHECK(got.statuses.back() == FieldStatus::outside_space);
  // A dive profile the snapshot does not have: nothing covered.
  current_query q5 = q;
  q5.profile = 5;
  for (auto st : ask(q5).statuses) CHECK(st == FieldStatus::outside_space);
}

TEST_CASE("a rejected forecast file keeps the old snapshot and the last plan") {
  GeoScratch g;
  const std::string good = g.forecast("run1.nc", 0.1);
  const std::string good2 = g.forecast("run2.nc", 0.05);
  const std::string bad = g.corrupt("run_bad.nc");
  auto mission = std::make_shared<const MissionConfig>(g.mission(good));

  sched_fixture f;
  auto pool = f.keep(spawn_costing_pool(f.sys, 2));
  CoordinatorSettings cs;
  cs.slice_expansions = 4;
  cs.ranges = 2;
  auto coordinator = f.keep(spawn_search_coordinator(f.sys, cs, pool, f.out));
  auto interp = f.keep(spawn_current_interpolation(f.sys, coordinator, f.out));
  auto ingest = f.keep(spawn_forecast_ingest(f.sys, mission, interp, f.out, IngestThread::scheduled));

  forecast_load first;
  first.files = {good};
  caf::anon_send(ingest, first);
  f.sched.run();
  REQUIRE(f.inbox->snapshots.size() == 1);
  // The first snapshot becomes the mission's problem (what PlannerRuntime's relay does).
  caf::anon_send(coordinator, plan_request{1, make_problem(*mission, *f.inbox->snapshots[0].snapshot)});
  f.sched.run();
  REQUIRE(f.inbox->plans.size() == 1);
  CHECK(f.inbox->plans[0].forecast_version == 1);
  REQUIRE(f.inbox->plans[0].result.status == SearchStatus::found);

  forecast_load broken;
  broken.files = {bad};
  caf::anon_send(ingest, broken);
  f.sched.run();
  REQUIRE(f.inbox->rejections.size() == 1);
  INFO(f.inbox->rejections[0].message);
  CHECK(f.inbox->rejections[0].message.rfind(bad + ": ", 0) == 0);  // names the file first
  CHECK(f.inbox->rejections[0].label == bad);
  CHECK(f.inbox->plans.size() == 1);  // no replan, the last plan stands
  const auto now = test::query_status<forecast_snapshot>(f.sys, f.sched, interp);
  CHECK(now.version == 1);
  CHECK(now.snapshot == f.inbox->snapshots[0].snapshot);
  const auto cst = test::query_status<coordinator_status>(f.sys, f.sched, coordinator);
  CHECK(cst.forecast_version == 1);
  CHECK(cst.plans_published == 1);
  CHECK_FALSE(cst.running);

  // The next good file is version 2 and replans.
  forecast_load second;
  second.files = {good2};
  caf::anon_send(ingest, second);
  f.sched.run();
  REQUIRE(f.inbox->snapshots.size() == 2);
  CHECK(f.inbox->snapshots[1].version == 2);
  REQUIRE(f.inbox->plans.size() == 2);
  CHECK(f.inbox->plans[1].forecast_version == 2);
  // Slower current: a later arrival than on version 1.
  CHECK(f.inbox->plans[1].result.arrival.lo > f.inbox->plans[0].result.arrival.lo);
}

TEST_CASE("a forecast ingested mid-search preempts it and the plan carries the new version") {
  sched_fixture f;
  const MissionConfig m = jet_mission();
  auto mission = std::make_shared<const MissionConfig>(m);
  auto pool = f.keep(spawn_costing_pool(f.sys, 2));
  CoordinatorSettings cs;
  cs.slice_expansions = 1;
  cs.ranges = 2;
  auto coordinator = f.keep(spawn_search_coordinator(f.sys, cs, pool, f.out));
  auto interp = f.keep(spawn_current_interpolation(f.sys, coordinator, f.out));
  auto ingest = f.keep(spawn_forecast_ingest(f.sys, mission, interp, f.out, IngestThread::scheduled));

  caf::anon_send(ingest, analytic_load(1.2));
  f.sched.run();
  REQUIRE(f.inbox->snapshots.size() == 1);
  caf::anon_send(coordinator, plan_request{1, make_problem(m, *f.inbox->snapshots[0].snapshot)});
  test::run_steps(f.sched, 40);  // a few expansions into the search
  REQUIRE(f.inbox->plans.empty());  // still searching (query_status would run it to the end)

  caf::anon_send(ingest, analytic_load(0.9));
  f.sched.run();
  REQUIRE(f.inbox->plans.size() == 1);  // the first search never published
  CHECK(f.inbox->plans[0].forecast_version == 2);
  require_same(f.inbox->plans[0].result, test::synchronous_plan(make_problem(m, make_forecast_snapshot(m, jet_field(0.9)))));
  const auto st = test::query_status<coordinator_status>(f.sys, f.sched, coordinator);
  CHECK(st.searches_abandoned == 1);
  CHECK(st.forecast_version == 2);
}

// ---------------------------------------------------------------------------------------------
// Battery fallback with the real coordinator and pool (deterministic)

TEST_CASE("a battery reading below reserve replans to the fallback goal") {
  sched_fixture f;
  const MissionConfig m = jet_mission();
  const PlanningProblem p = make_problem(m, make_forecast_snapshot(m, jet_field(1.2)));
  auto pool = f.keep(spawn_costing_pool(f.sys, 2));
  CoordinatorSettings cs;
  cs.slice_expansions = 4;
  cs.ranges = 2;
  auto coordinator = f.keep(spawn_search_coordinator(f.sys, cs, pool, f.out));
  BatteryMonitorSettings bs;
  bs.model.seconds_per_time_unit = 3600.0;  // a time unit is an hour
  bs.model.reserve_wh = 5.0;
  bs.fallback_goal = Vec2(3.0, -3.0);
  auto monitor = f.keep(spawn_battery_monitor(f.sys, bs, coordinator, f.out));

  caf::anon_send(coordinator, plan_request{1, p});
  f.sched.run();
  REQUIRE(f.inbox->plans.size() == 1);
  const SearchResult primary = f.inbox->plans[0].result;
  REQUIRE(primary.status == SearchStatus::found);
  const double needed_wh = bs.model.plan_energy_wh(primary, true);
  REQUIRE(needed_wh > 5.0);  // the premise: the primary plan needs more than is left over

  caf::anon_send(monitor, plan_published{primary, false});
  caf::anon_send(monitor, battery_reading{0.5, bs.model.reserve_wh + needed_wh + 1.0});  // enough
  f.sched.run();
  CHECK(f.inbox->fallbacks.empty());
  CHECK(f.inbox->plans.size() == 1);

  const double remaining_wh = bs.model.reserve_wh + 0.5 * needed_wh;  // below reserve + plan
  caf::anon_send(monitor, battery_reading{1.0, remaining_wh});
  f.sched.run();
  REQUIRE(f.inbox->fallbacks.size() == 1);
  CHECK(f.inbox->fallbacks[0].fallback_goal == bs.fallback_goal);
  CHECK(f.inbox->fallbacks[0].remaining_wh == remaining_wh);
  CHECK(f.inbox->fallbacks[0].margin_wh < 0.0);
  REQUIRE(f.inbox->plans.size() == 2);
  const SearchResult diverted = f.inbox->plans[1].result;
  REQUIRE(diverted.status == SearchStatus::found);
  // The published plan ends at the fallback goal, and is the synchronous core's route there.
  CHECK(diverted.path.back().vertex == p.graph->nearest_vertex(bs.fallback_goal));
  CHECK(diverted.path.back().vertex != p.graph->nearest_vertex(p.goal));
  PlanningProblem to_fallback = p;
  to_fallback.goal = bs.fallback_goal;
  require_same(diverted, test::synchronous_plan(to_fallback));

  // More low readings make no second decision.
  caf::anon_send(monitor, plan_published{diverted, true});
  caf::anon_send(monitor, battery_reading{2.0, remaining_wh - 0.1});
  f.sched.run();
  CHECK(f.inbox->fallbacks.size() == 1);
  CHECK(f.inbox->plans.size() == 2);
  const auto bst = test::query_status<battery_status>(f.sys, f.sched, monitor);
  CHECK(bst.fallback_active);
  CHECK(bst.plan_to_fallback);
  CHECK(bst.triggers == 1);
}

namespace {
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

TEST_CASE("an analytic forecast gives version 1 and the synchronous plan of the same problem") {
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
  CHECK(events[0].forecast.version == 1);
  CHECK(events[0].forecast.label == "jet 1.2");
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  CHECK(events[1].forecast.version == 1);
  CHECK(events[1].forecast.label == "jet 1.2");  // plans name the forecast they ran on
  CHECK_FALSE(events[1].to_fallback);
  CHECK(events[1].goal == m.goal);
  const SearchResult want = test::synchronous_plan(make_problem(m, make_forecast_snapshot(m, *src.analytic)));
  REQUIRE(want.status == SearchStatus::found);
  require_same(events[1].plan, want);
  const RuntimeCounters c = rt.counters();
  CHECK(c.forecasts_loaded == 1);
  CHECK(c.forecast_version == 1);
  CHECK(c.plans_published == 1);
  CHECK(c.searches_started == 1);
  CHECK_FALSE(c.busy);
}

TEST_CASE("the runtime publishes the refined plan, or with search.refine false the graph route") {
  for (bool refine : {true, false}) {
    INFO("search.refine " << refine);
    std::string yaml = jet_mission_yaml();
    const std::string key = "search: { algorithm: RZA*TVE }";
    yaml.replace(yaml.find(key), key.size(),
                 std::string("search: { algorithm: RZA*TVE, refine: ") + (refine ? "true" : "false") + " }");
    const MissionConfig m = parse_mission_config(yaml, "runtime_test.yaml");
    PlannerRuntime rt(m);
    ForecastSource src;
    src.analytic = jet_field(1.2);
    rt.load_forecast(src);
    REQUIRE(rt.wait_idle(kHangGuard));
    const auto plans = of_kind(drain(rt), RuntimeEvent::Kind::plan);
    REQUIRE(plans.size() == 1);
    const SearchResult& got = plans[0].plan;
    const PlanningProblem p = make_problem(m, make_forecast_snapshot(m, *src.analytic));
    REQUIRE(p.refine.enabled == refine);
    require_same(got, test::synchronous_plan(p));
    const SearchResult graph = run_search(p);
    if (refine) {
      REQUIRE(got.refinement.has_value());
      CHECK(got.refinement->improved);
      CHECK(got.arrival.hi < graph.arrival.hi);  // earlier than the graph route
      CHECK(got.refinement->graph_arrival.hi == graph.arrival.hi);
      CHECK(got.refinement->wall_s >= 0.0);
    } else {
      CHECK_FALSE(got.refinement.has_value());
      require_same(got, graph);
    }
    CHECK(std::string(rt.counters().phase) == "idle");
  }
}

TEST_CASE("a plan event carries the snapshot it ran on, even after newer forecasts of the same name") {
  const MissionConfig m = jet_mission();
  PlannerRuntime rt(m);
  ForecastSource a;
  a.analytic = jet_field(1.2);
  a.label = "jet.field.yaml";
  rt.load_forecast(a);
  REQUIRE(rt.wait_idle(kHangGuard));
  const auto first = drain(rt);
  REQUIRE(first.size() == 2);
  REQUIRE(first[1].kind == RuntimeEvent::Kind::plan);
  const auto plan1_snapshot = first[1].snapshot;
  REQUIRE(plan1_snapshot != nullptr);
  CHECK(plan1_snapshot == first[0].snapshot);  // the loaded snapshot, not a copy
  CHECK(plan1_snapshot->id.version == 1);
  CHECK(first[1].forecast.version == 1);

  // The same file name dropped again with other contents: a new version, a new snapshot.
  ForecastSource b = a;
  b.analytic = jet_field(0.8);
  rt.load_forecast(b);
  REQUIRE(rt.wait_idle(kHangGuard));
  const auto second = drain(rt);
  REQUIRE(second.size() == 2);
  REQUIRE(second[1].kind == RuntimeEvent::Kind::plan);
  REQUIRE(second[1].snapshot != nullptr);
  CHECK(second[1].snapshot->id.version == 2);
  CHECK(second[1].forecast.label == "jet.field.yaml");
  CHECK(second[1].snapshot != plan1_snapshot);
  // The first plan's snapshot still holds the first forecast's field: a writer of plan 1 shows
  // B0 = 1.2, not the newer 0.8 that now has the same label.
  Vec2 c1, c2;
  REQUIRE(plan1_snapshot->field->velocity(2.0, 0.5, 0.0, c1) == FieldStatus::ok);
  REQUIRE(second[1].snapshot->field->velocity(2.0, 0.5, 0.0, c2) == FieldStatus::ok);
  CHECK(c1 != c2);
  const auto current = rt.current_forecast();
  REQUIRE(current != nullptr);
  CHECK(current->id.version == 2);  // current_forecast() keeps the version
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
  CHECK(events[0].forecast.version == 2);
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  CHECK(events[1].forecast.version == 2);
  PlanningProblem p = make_problem(m, make_forecast_snapshot(m, *b.analytic));
  require_same(events[1].plan, test::synchronous_plan(p));

  rt.position_fix(1.5, Vec2(2, -2));
  REQUIRE(rt.wait_idle(kHangGuard));
  events = drain(rt);
  REQUIRE(events.size() == 1);
  REQUIRE(events[0].kind == RuntimeEvent::Kind::plan);
  p.start = Vec2(2, -2);
  p.depart_time = 1.5;
  const SearchResult want = test::synchronous_plan(p);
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

TEST_CASE("a corrupt forecast file gives forecast_rejected naming it, and no plan is lost") {
  GeoScratch g;
  const std::string good = g.forecast("run1.nc", 0.1);
  const std::string bad = g.corrupt("run2.nc");
  const MissionConfig m = g.mission(good);
  PlannerRuntime rt(m);
  ForecastSource first;
  first.files = {good};
  rt.load_forecast(first);
  REQUIRE(rt.wait_idle(kHangGuard));
  auto events = drain(rt);
  REQUIRE(events.size() == 2);
  CHECK(events[0].kind == RuntimeEvent::Kind::forecast_loaded);
  CHECK(events[0].forecast.label == good);
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  REQUIRE(events[1].plan.status == SearchStatus::found);
  const SearchResult last_plan = events[1].plan;
  // The runtime's plan is make_problem's on the same files.
  require_same(last_plan, test::synchronous_plan(make_problem(m)));

  ForecastSource broken;
  broken.files = {bad};
  broken.label = "run 2";
  rt.load_forecast(broken);
  REQUIRE(rt.wait_idle(kHangGuard));
  events = drain(rt);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == RuntimeEvent::Kind::forecast_rejected);
  CHECK(events[0].forecast.label == "run 2");
  INFO(events[0].message);
  CHECK(events[0].message.rfind(bad + ": ", 0) == 0);
  RuntimeCounters c = rt.counters();
  CHECK(c.forecasts_loaded == 1);
  CHECK(c.forecasts_rejected == 1);
  CHECK(c.forecast_version == 1);
  CHECK(c.plans_published == 1);

  // Still planning on version 1: a position fix replans on it.
  rt.position_fix(600.0, m.start);
  REQUIRE(rt.wait_idle(kHangGuard));
  events = drain(rt);
  REQUIRE(events.size() == 1);
  REQUIRE(events[0].kind == RuntimeEvent::Kind::plan);
  CHECK(events[0].forecast.version == 1);
  CHECK(events[0].plan.status == SearchStatus::found);
  CHECK(events[0].plan.depart_time == 600.0);
}

TEST_CASE("the runtime diverts to the fallback when a battery reading cannot cover the plan") {
  const MissionConfig m = jet_mission(
      "energy: { seconds_per_time_unit: 3600, reserve_wh: 5, fallback: [3, -3] }\n");
  REQUIRE(m.energy.enabled);
  PlannerRuntime rt(m);
  ForecastSource src;
  src.analytic = jet_field(1.2);
  rt.load_forecast(src);
  REQUIRE(rt.wait_idle(kHangGuard));
  auto events = drain(rt);
  REQUIRE(events.size() == 2);
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  CHECK_FALSE(events[1].to_fallback);
  CHECK_FALSE(events[1].has_energy);  // no reading yet
  const double needed_wh = m.energy.model.plan_energy_wh(events[1].plan, true);

  // Enough energy: nothing happens.
  rt.battery_reading(0.5, m.energy.model.reserve_wh + needed_wh + 1.0);
  REQUIRE(rt.wait_idle(kHangGuard));
  CHECK(drain(rt).empty());

  rt.battery_reading(1.0, m.energy.model.reserve_wh + 0.5 * needed_wh);
  REQUIRE(rt.wait_idle(kHangGuard));
  events = drain(rt);
  REQUIRE(events.size() == 2);
  CHECK(events[0].kind == RuntimeEvent::Kind::fallback_triggered);
  CHECK(events[0].fallback_goal == m.energy.fallback);
  CHECK(events[0].has_energy);
  CHECK(events[0].energy.margin_wh < 0.0);
  REQUIRE(events[1].kind == RuntimeEvent::Kind::plan);
  CHECK(events[1].to_fallback);
  CHECK(events[1].goal == m.energy.fallback);
  REQUIRE(events[1].plan.status == SearchStatus::found);
  CHECK(events[1].has_energy);
  CHECK(events[1].energy.sufficient);
  PlanningProblem p = make_problem(m, make_forecast_snapshot(m, jet_field(1.2)));
  CHECK(events[1].plan.path.back().vertex == p.graph->nearest_vertex(m.energy.fallback));
  p.goal = m.energy.fallback;
  require_same(events[1].plan, test::synchronous_plan(p));
  CHECK(rt.counters().fallback_active);

  // A new goal from the operator ends the fallback decision and plans there; the battery still
  // cannot cover that plan, so a second decision diverts again.
  rt.set_goal(Vec2(8, 2));
  REQUIRE(rt.wait_idle(kHangGuard));
  events = drain(rt);
  REQUIRE(events.size() == 3);
  REQUIRE(events[0].kind == RuntimeEvent::Kind::plan);
  CHECK_FALSE(events[0].to_fallback);
  CHECK(events[0].goal == Vec2(8, 2));
  CHECK(events[0].plan.path.back().vertex == p.graph->nearest_vertex(Vec2(8, 2)));
  CHECK(events[0].has_energy);
  CHECK_FALSE(events[0].energy.sufficient);
  CHECK(events[1].kind == RuntimeEvent::Kind::fallback_triggered);
  REQUIRE(events[2].kind == RuntimeEvent::Kind::plan);
  CHECK(events[2].to_fallback);
  CHECK(events[2].plan.path.back().vertex == p.graph->nearest_vertex(m.energy.fallback));
}

TEST_CASE("PlannerRuntime refuses runtime and energy settings it cannot use") {
  MissionConfig m = jet_mission();
  m.runtime.threads = 0;
  CHECK_THROWS_AS(PlannerRuntime(m), std::invalid_argument);
  m = jet_mission();
  m.runtime.slice_expansions = 0;
  CHECK_THROWS_AS(PlannerRuntime(m), std::invalid_argument);
  m = jet_mission();
  m.energy.enabled = true;
  m.energy.model.dive_depth_m = 0.0;
  CHECK_THROWS_AS(PlannerRuntime(m), std::invalid_argument);
}

TEST_CASE("a burst of forecasts ends in a plan on the newest, and plans never go back in version") {
  const MissionConfig m = jet_mission();
  PlannerRuntime rt(m);
  std::vector<double> b0s;
  for (int i = 0; i < 10; ++i) b0s.push_back(1.2 - 0.05 * i);
  for (double b0 : b0s) {
    ForecastSource src;
    src.analytic = jet_field(b0);
    rt.load_forecast(src);
  }
  REQUIRE(rt.wait_idle(kHangGuard));
  const auto events = drain(rt);
  const auto loaded = of_kind(events, RuntimeEvent::Kind::forecast_loaded);
  REQUIRE(loaded.size() == 10);
  for (std::size_t i = 0; i < loaded.size(); ++i) CHECK(loaded[i].forecast.version == i + 1);
  const auto plans = of_kind(events, RuntimeEvent::Kind::plan);
  REQUIRE_FALSE(plans.empty());
  CHECK(plans.size() <= 10);  // how many coalesce depends on timing; never more than one each
  for (std::size_t i = 1; i < plans.size(); ++i)
    CHECK(plans[i].forecast.version > plans[i - 1].forecast.version);
  CHECK(plans.back().forecast.version == 10);
  require_same(plans.back().plan,
               test::synchronous_plan(make_problem(m, make_forecast_snapshot(m, jet_field(b0s.back())))));
  const RuntimeCounters c = rt.counters();
  CHECK(c.forecast_version == 10);
  CHECK(c.searches_started >= plans.size());
  CHECK(c.searches_started <= 10);
  REQUIRE(rt.current_forecast() != nullptr);
  CHECK(dynamic_cast<const MeanderingJet&>(*rt.current_forecast()->field).params().B0 == b0s.back());
}
