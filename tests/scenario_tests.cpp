// Scripted scenarios: the simulated glider (domain/glider_sim.hpp) against hand-computed
// answers, and the scenario file format (config/scenario_config.hpp).

#include "config/scenario_config.hpp"
#include "domain/fields.hpp"
#include "domain/glider_sim.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

using namespace meander;

namespace {

std::vector<std::shared_ptr<const CurrentField>> uniform(double u, double v) {
  return {std::make_shared<UniformField>(Vec2(u, v))};
}

GliderSimSettings settings(double speed, double step = 0.05, double tol = 1e-3) {
  GliderSimSettings s;
  s.speed = speed;
  s.max_step = step;
  s.arrival_tolerance = tol;
  return s;
}

/// Along-track ground speed on unit direction e in current c at speed V (hand formula).
double along_speed(const Vec2& e, const Vec2& c, double V) {
  const double cross = e.x() * c.y() - e.y() * c.x();
  return std::sqrt(V * V - cross * cross) + c.dot(e);
}

int count(const SimResult& r, SimEvent::Kind k) {
  int n = 0;
  for (const auto& e : r.events) n += e.kind == k ? 1 : 0;
  return n;
}

}  // namespace

// --- the simulated glider -----------------------------------------------------------------------

TEST_CASE("In still water the glider follows the waypoints at its nominal speed", "[sim]") {
  GliderSimulator sim(uniform(0.0, 0.0), settings(0.5), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(3.0, 0.0), Vec2(3.0, 4.0), Vec2(0.0, 4.0)}, {}});
  // Half-way along the second leg: 3 + 2 = 5 length units at 0.5 -> t = 10.
  SimResult r = sim.advance(10.0);
  CHECK(r.status == SimStatus::en_route);
  CHECK(r.time == 10.0);
  CHECK(r.position.x() == Approx(3.0).margin(1e-9));
  CHECK(r.position.y() == Approx(2.0).margin(1e-9));
  CHECK(r.ground_distance == Approx(5.0));
  REQUIRE(count(r, SimEvent::Kind::waypoint_reached) == 1);
  CHECK(r.events[0].time == Approx(6.0));  // 3 / 0.5
  CHECK(sim.next_waypoint() == 1);

  // 10 units of track in all: the goal at t = 20, before the requested 30.
  r = sim.advance(30.0);
  CHECK(r.status == SimStatus::goal_reached);
  CHECK(r.time == Approx(20.0).epsilon(1e-9));
  CHECK(r.position.x() == Approx(0.0).margin(1e-3));
  CHECK(r.position.y() == Approx(4.0).margin(1e-3));
  CHECK(count(r, SimEvent::Kind::waypoint_reached) == 1);
  CHECK(count(r, SimEvent::Kind::goal_reached) == 1);
  CHECK(sim.arrived());
}

TEST_CASE("A uniform current with known drift gives the hand-computed arrival time", "[sim]") {
  const Vec2 c(0.1, 0.2);
  const double V = 0.5;
  GliderSimulator sim(uniform(c.x(), c.y()), settings(V, 0.3), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(4.0, 0.0), Vec2(4.0, 3.0)}, {}});
  // Leg 1 east: cross current 0.2, along sqrt(0.25 - 0.04) + 0.1; leg 2 north: cross 0.1
  // (from the west), along sqrt(0.25 - 0.01) + 0.2.
  const double t_leg1 = 4.0 / along_speed(Vec2(1, 0), c, V);
  const double t_leg2 = 3.0 / along_speed(Vec2(0, 1), c, V);
  CHECK(t_leg1 == Approx(4.0 / (std::sqrt(0.21) + 0.1)));
  const SimResult r = sim.advance(100.0);
  REQUIRE(r.status == SimStatus::goal_reached);
  CHECK(r.time == Approx(t_leg1 + t_leg2).epsilon(1e-9));
  REQUIRE(r.events.size() == 2);
  CHECK(r.events[0].kind == SimEvent::Kind::waypoint_reached);
  CHECK(r.events[0].time == Approx(t_leg1).epsilon(1e-9));
  // It held the track: the way over ground is the track's length, and it never drifted.
  CHECK(r.ground_distance == Approx(7.0).epsilon(1e-6));
  CHECK(r.drift_duration == 0.0);
  CHECK(count(r, SimEvent::Kind::drift_began) == 0);
}

TEST_CASE("A steady head current slows the glider to speed minus current", "[sim]") {
  GliderSimulator sim(uniform(-0.2, 0.0), settings(0.5, 0.1), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(3.0, 0.0)}, {}});
  const SimResult r = sim.advance(50.0);
  REQUIRE(r.status == SimStatus::goal_reached);
  CHECK(r.time == Approx(3.0 / 0.3).epsilon(1e-9));
}

TEST_CASE("A cross current stronger than the glider is reported as drift, not an error", "[sim]") {
  GliderSimulator sim(uniform(0.0, 0.6), settings(0.5, 0.1), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(10.0, 0.0)}, {}});
  SimResult r = sim.advance(4.0);
  CHECK(r.status == SimStatus::drifting);
  CHECK(sim.drifting());
  REQUIRE(count(r, SimEvent::Kind::drift_began) == 1);
  CHECK(r.events[0].kind == SimEvent::Kind::drift_began);
  CHECK(r.events[0].time == 0.0);
  CHECK(r.drift_duration == Approx(4.0));
  CHECK(r.time == 4.0);
  // Carried north of the track, still making way east (it points at the waypoint).
  CHECK(r.position.y() > 2.0);
  CHECK(r.position.x() > 0.0);
  CHECK(r.position.x() < 2.0);
  // Still drifting later: no second "began" event.
  r = sim.advance(6.0);
  CHECK(r.status == SimStatus::drifting);
  CHECK(count(r, SimEvent::Kind::drift_began) == 0);
}

TEST_CASE("A head current stronger than the glider is drift too: it is pushed back", "[sim]") {
  // u = 0.7 - 0.5 x: heading west from x = 0.2 the head current 0.6 beats the speed 0.5.
  const Rect bounds{-10.0, 10.0, -10.0, 10.0};
  Eigen::Matrix2d A;
  A << -0.5, 0.0, 0.0, 0.0;
  auto f = std::make_shared<LinearField>(Vec2(0.7, 0.0), A, Vec2(0.0, 0.0), bounds);
  GliderSimulator sim({f}, settings(0.5, 0.05), 0.0, Vec2(0.2, 0.0));
  sim.follow(GliderTrack{{Vec2(-3.0, 0.0)}, {}});
  const SimResult r = sim.advance(20.0);
  CHECK(r.status == SimStatus::drifting);
  REQUIRE(count(r, SimEvent::Kind::drift_began) == 1);
  CHECK(count(r, SimEvent::Kind::drift_ended) == 0);
  // Carried east towards x = 0.4, where the head current equals the speed, never past it.
  CHECK(r.position.x() > 0.2);
  CHECK(r.position.x() < 0.4);
  CHECK(r.position.y() == Approx(0.0).margin(1e-12));
}

TEST_CASE("Drift ends where the cross current eases, and the glider goes on to its goal", "[sim]") {
  // v = 0.8 - 0.2 x: more than the speed 0.5 west of x = 1.5.
  const Rect bounds{-10.0, 20.0, -10.0, 20.0};
  Eigen::Matrix2d A;
  A << 0.0, 0.0, -0.2, 0.0;
  auto f = std::make_shared<LinearField>(Vec2(0.0, 0.8), A, Vec2(0.0, 0.0), bounds);
  GliderSimulator sim({f}, settings(0.5, 0.05, 0.01), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(6.0, 0.0)}, {}});
  const SimResult r = sim.advance(200.0);
  REQUIRE(r.status == SimStatus::goal_reached);
  REQUIRE(r.events.size() == 3);
  CHECK(r.events[0].kind == SimEvent::Kind::drift_began);
  CHECK(r.events[0].time == 0.0);
  CHECK(r.events[1].kind == SimEvent::Kind::drift_ended);
  CHECK(r.events[1].position.x() > 0.5);
  CHECK(r.events[1].position.x() < 3.0);
  CHECK(r.events[1].position.y() > 0.1);  // it was carried north meanwhile
  CHECK(r.events[2].kind == SimEvent::Kind::goal_reached);
  CHECK(r.drift_duration == Approx(r.events[1].time));
}

TEST_CASE("A drift carries over a new track: reported once, ended when the track can be held",
          "[sim]") {
  GliderSimulator sim(uniform(0.0, 0.6), settings(0.5, 0.1), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(10.0, 0.0)}, {}});
  SimResult r = sim.advance(1.0);
  REQUIRE(count(r, SimEvent::Kind::drift_began) == 1);
  // A replan to another eastward point: still impossible, not reported again.
  sim.follow(GliderTrack{{Vec2(10.0, 1.0)}, {}});
  r = sim.advance(2.0);
  CHECK(r.status == SimStatus::drifting);
  CHECK(r.events.empty());
  // A replan downstream (north): the track can be held, the drift ends at once.
  const double y = sim.position().y();
  sim.follow(GliderTrack{{Vec2(sim.position().x(), y + 5.0)}, {}});
  r = sim.advance(3.0);
  CHECK(r.status == SimStatus::en_route);
  REQUIRE(r.events.size() == 1);
  CHECK(r.events[0].kind == SimEvent::Kind::drift_ended);
  CHECK(r.events[0].time == 2.0);
  CHECK(r.drift_duration == 0.0);
}

TEST_CASE("The goal counts as reached within the arrival tolerance", "[sim]") {
  GliderSimulator sim(uniform(0.0, 0.0), settings(1.0, 1.0, 0.25), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(2.0, 0.1)}, {}});
  SimResult r = sim.advance(1.5);
  CHECK(r.status == SimStatus::en_route);
  r = sim.advance(10.0);
  REQUIRE(r.status == SimStatus::goal_reached);
  // Within 0.25 of the goal, no later than the exact arrival |(2, 0.1)| / 1.
  CHECK((r.position - Vec2(2.0, 0.1)).norm() <= 0.25);
  CHECK(r.time <= std::hypot(2.0, 0.1) + 1e-9);
  CHECK(r.events.back().kind == SimEvent::Kind::goal_reached);
  // Arrived: it stays there.
  const SimResult again = sim.advance(12.0);
  CHECK(again.status == SimStatus::goal_reached);
  CHECK(again.time == r.time);
  CHECK(again.events.empty());
}

TEST_CASE("Without a track the glider drifts with the current", "[sim]") {
  GliderSimulator sim(uniform(0.1, -0.05), settings(0.5), 2.0, Vec2(1.0, 1.0));
  const SimResult r = sim.advance(6.0);
  CHECK(r.status == SimStatus::no_track);
  CHECK(r.position.x() == Approx(1.4));
  CHECK(r.position.y() == Approx(0.8));
  CHECK(r.events.empty());
}

TEST_CASE("Leaving the true field's coverage stops the glider with a status", "[sim]") {
  const Rect bounds{0.0, 5.0, -1.0, 1.0};
  auto f = std::make_shared<LinearField>(Vec2(0.0, 0.0), Eigen::Matrix2d::Zero(), Vec2(0.0, 0.0), bounds);
  GliderSimulator sim({f}, settings(0.5, 0.1), 0.0, Vec2(4.0, 0.0));
  sim.follow(GliderTrack{{Vec2(8.0, 0.0)}, {}});
  const SimResult r = sim.advance(20.0);
  REQUIRE(r.status == SimStatus::field_unavailable);
  CHECK(r.position.x() <= 5.0);
  CHECK(r.position.x() > 4.9);
  CHECK(r.time < 20.0);
  REQUIRE(!r.events.empty());
  CHECK(r.events.back().kind == SimEvent::Kind::field_unavailable);
  CHECK(r.events.back().field_status == FieldStatus::outside_space);
}

TEST_CASE("Each leg is flown in the field of its dive profile", "[sim]") {
  // Profile 0 still, profile 1 a 0.25 following current; leg 2 (into waypoint 1) in profile 1.
  std::vector<std::shared_ptr<const CurrentField>> fields{std::make_shared<UniformField>(Vec2(0, 0)),
                                                          std::make_shared<UniformField>(Vec2(0.25, 0))};
  GliderSimulator sim(fields, settings(0.5, 0.1), 0.0, Vec2(0.0, 0.0));
  sim.follow(GliderTrack{{Vec2(1.0, 0.0), Vec2(4.0, 0.0)}, {0, 1}});
  const SimResult r = sim.advance(100.0);
  REQUIRE(r.status == SimStatus::goal_reached);
  CHECK(r.time == Approx(1.0 / 0.5 + 3.0 / 0.75).epsilon(1e-9));
}

TEST_CASE("A plan's track skips the start vertex and ends at the goal itself", "[sim]") {
  SearchResult plan;
  plan.status = SearchStatus::found;
  for (int i = 0; i < 3; ++i) {
    Waypoint w;
    w.position = Vec2(i, 0.0);
    w.profile = i == 0 ? -1 : 2;
    plan.path.push_back(w);
  }
  GliderTrack t = track_from_plan(plan, Vec2(2.05, 0.02), 0.1);
  REQUIRE(t.waypoints.size() == 2);  // within tolerance of the last vertex: not added
  CHECK(t.waypoints[0].x() == 1.0);
  CHECK(t.profiles == std::vector<int>{2, 2});
  t = track_from_plan(plan, Vec2(2.3, 0.0), 0.1);
  REQUIRE(t.waypoints.size() == 3);
  CHECK(t.waypoints[2].x() == 2.3);

  SearchResult none;
  none.status = SearchStatus::no_route;
  CHECK_THROWS_AS(track_from_plan(none, Vec2(0, 0), 0.1), std::invalid_argument);
}

TEST_CASE("A perturbed field scales and offsets its base", "[sim]") {
  auto base = std::make_shared<UniformField>(Vec2(0.2, -0.1));
  const PerturbedField f(base, 1.5, Vec2(0.01, 0.02));
  Vec2 c;
  REQUIRE(f.velocity(0, 0, 0, c) == FieldStatus::ok);
  CHECK(c.x() == Approx(0.31));
  CHECK(c.y() == Approx(-0.13));
  CHECK(f.max_speed() >= c.norm());
  CHECK_THROWS_AS(PerturbedField(nullptr, 1.0, Vec2(0, 0)), std::invalid_argument);
}

TEST_CASE("Bad simulator settings and times are rejected", "[sim]") {
  CHECK_THROWS_AS(GliderSimulator(uniform(0, 0), settings(0.0), 0.0, Vec2(0, 0)), std::invalid_argument);
  CHECK_THROWS_AS(GliderSimulator(uniform(0, 0), settings(0.5, -1.0), 0.0, Vec2(0, 0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(GliderSimulator({}, settings(0.5), 0.0, Vec2(0, 0)), std::invalid_argument);
  GliderSimulator sim(uniform(0, 0), settings(0.5), 1.0, Vec2(0, 0));
  CHECK_THROWS_AS(sim.advance(0.5), std::invalid_argument);
  CHECK_THROWS_AS(sim.follow(GliderTrack{{Vec2(1, 0)}, {0, 0}}), std::invalid_argument);
}

// --- the battery ---------------------------------------------------------------------------------

TEST_CASE("The battery drains at the energy model's power and says when it runs flat", "[sim]") {
  GliderEnergyModel m;  // docs/energy.md's example: 1 W, 120 J per 1200 s cycle = 1.1 Wh/h
  m.hotel_w = 1.0;
  m.pump_j_per_dive = 120.0;
  m.dive_depth_m = 90.0;
  m.vertical_speed_mps = 0.15;
  m.reserve_wh = 0.0;
  m.seconds_per_time_unit = 3600.0;  // one time unit = one hour
  BatteryDrain b = drain_battery(m, 10.0, 2.0, 5.0);
  CHECK_FALSE(b.exhausted);
  CHECK(b.remaining_wh == Approx(10.0 - 3.3));
  b = drain_battery(m, 2.2, 1.0, 5.0);  // 2.2 Wh last 2 h
  CHECK(b.exhausted);
  CHECK(b.remaining_wh == 0.0);
  CHECK(b.exhausted_time == Approx(3.0));
  b = drain_battery(m, 5.0, 4.0, 4.0);
  CHECK_FALSE(b.exhausted);
  CHECK(b.remaining_wh == 5.0);
  CHECK_THROWS_AS(drain_battery(m, -1.0, 0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(drain_battery(m, 1.0, 2.0, 1.0), std::invalid_argument);
}

// --- the scenario file format ---------------------------------------------------------------

namespace {

/// A small planar mission, inline (no file): a coarse jet grid.
const char* kInlineMission = R"(mission:
  override:
    field:   { kind: meandering_jet, B0: 1.2, k: 0.84 }
    vehicle: { speed: 0.5 }
    domain:  { x: [0, 10], y: [-4, 4] }
    graph:   { spacing: 0.5 }
    mission: { start: [1, -3], goal: [9, 3] }
    energy:  { hotel_w: 1, reserve_wh: 10, seconds_per_time_unit: 3600, fallback: { x: 3, y: -3 } }
)";

std::string scenario(const std::string& body) {
  return std::string(kInlineMission) + body;
}

const char* kSimulation = R"(simulation: { step: 0.05, end_time: 30, battery_wh: 100 }
)";

/// Parses `text`; returns the ConfigError's message ("" when it parsed).
std::string error_of(const std::string& text, const std::string& name = "s.yaml") {
  try {
    parse_scenario_config(text, name);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// A scratch folder with files, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("meander_scenario_tests_" + std::to_string(std::hash<std::string>{}(
                                            Catch::getResultCapture().getCurrentTestName())));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
};

}  // namespace

TEST_CASE("A scenario reads its mission, truth, simulation and timeline", "[scenario]") {
  const ScenarioConfig s = parse_scenario_config(scenario(std::string(kSimulation) + R"(
name: two forecasts and a battery drop
truth: { field: { epsilon: 0.35 }, scale: 1.02, offset: [0.01, 0] }
timeline:
  - { at: 0, forecast: mission }
  - { at: 4, forecast: { B0: 1.3 }, label: second run }
  - { at: 5, battery: 42.5 }
  - { at: 6, position: [4, -1] }
  - { at: 7, position: simulated }
  - { at: 8, goal: [8, 2] }
)"),
                                                 "dir/s.yaml");
  CHECK(s.name == "two forecasts and a battery drop");
  CHECK(s.mission.spacing == 0.5);
  CHECK(s.mission.energy.enabled);
  CHECK(s.simulation.step == 0.05);
  CHECK(s.simulation.end_time == 30.0);
  CHECK(s.simulation.arrival_tolerance == 0.25);  // default: half the grid spacing
  CHECK(s.simulation.surface_period == 0.0);
  REQUIRE(s.simulation.battery_wh);
  CHECK(*s.simulation.battery_wh == 100.0);
  REQUIRE(s.truth.field.analytic);
  CHECK(s.truth.field.analytic->jet.epsilon == 0.35);
  CHECK(s.truth.field.analytic->jet.B0 == 1.2);  // the mission's, kept
  CHECK(s.truth.scale == 1.02);
  CHECK(s.truth.offset.x() == 0.01);

  REQUIRE(s.timeline.size() == 6);
  CHECK(s.timeline[0].kind == ScenarioEvent::Kind::forecast);
  REQUIRE(s.timeline[0].forecast.analytic);
  CHECK(s.timeline[0].forecast.analytic->jet.B0 == 1.2);
  CHECK(s.timeline[1].forecast.analytic->jet.B0 == 1.3);
  CHECK(s.timeline[1].forecast.analytic->jet.epsilon == 0.3);
  CHECK(s.timeline[1].forecast.label == "second run");
  CHECK(s.timeline[1].time == 4.0);
  CHECK(s.timeline[2].kind == ScenarioEvent::Kind::battery);
  CHECK(s.timeline[2].battery_wh == 42.5);
  REQUIRE(s.timeline[3].position);
  CHECK(s.timeline[3].position->x() == 4.0);
  CHECK(s.timeline[4].kind == ScenarioEvent::Kind::position);
  CHECK_FALSE(s.timeline[4].position);
  CHECK(s.timeline[5].goal.y() == 2.0);
  CHECK(s.timeline[5].line > 0);
}

TEST_CASE("A forecast of another kind replaces the mission's field", "[scenario]") {
  const ScenarioConfig s = parse_scenario_config(scenario(std::string(kSimulation) + R"(
timeline:
  - { at: 0, forecast: { kind: uniform, u: 0.1, v: -0.2 } }
)"),
                                                 "s.yaml");
  REQUIRE(s.timeline[0].forecast.analytic);
  CHECK(s.timeline[0].forecast.analytic->kind == FieldConfig::Kind::uniform);
  CHECK(s.timeline[0].forecast.analytic->velocity.y() == -0.2);
  // Without a truth section the glider moves in the mission's own field.
  REQUIRE(s.truth.field.analytic);
  CHECK(s.truth.field.analytic->kind == FieldConfig::Kind::meandering_jet);
  const auto truth = make_truth_fields(s);
  REQUIRE(truth.size() == 1);
  Vec2 c;
  REQUIRE(truth[0]->velocity(5, 0, 0, c) == FieldStatus::ok);
  CHECK(c.norm() > 0.5);  // the jet's core
}

TEST_CASE("A scenario's mission file is relative to it and the override merges over it", "[scenario]") {
  TempDir dir;
  const std::string jet = std::string(MEANDER_SOURCE_DIR) + "/config/examples/jet_sp1.yaml";
  const std::string path = dir.write("sub/s.yaml", "mission:\n  file: " + jet + R"(
  override:
    graph: { spacing: 0.25 }
    energy: { fallback: [3, -3] }
simulation: { step: 0.1, end_time: 20, battery_wh: 500 }
timeline:
  - { at: 0, forecast: mission }
)");
  const ScenarioConfig s = load_scenario_config(path);
  CHECK(s.mission.spacing == 0.25);
  CHECK(s.mission.connectivity == 16);                       // from the file
  CHECK(s.mission.search.algorithm == Algorithm::rzastar_tve);  // from the file
  CHECK(s.mission.energy.enabled);
  CHECK(s.mission_file == jet);

  dir.write("sub/mission.yaml", "field: { kind: uniform, u: 0.1, v: 0 }\nvehicle: { speed: 1 }\n"
                                "domain: { x: [0, 4], y: [0, 4] }\ngraph: { spacing: 1 }\n"
                                "mission: { start: [0, 0], goal: [4, 4] }\n");
  const std::string rel = dir.write("sub/rel.yaml", R"(mission: mission.yaml
simulation: { step: 0.1, end_time: 20 }
timeline: [ { at: 0, forecast: mission } ]
)");
  const ScenarioConfig r = load_scenario_config(rel);
  CHECK(r.mission.field.kind == FieldConfig::Kind::uniform);
  CHECK_FALSE(r.mission.energy.enabled);
  CHECK_FALSE(r.simulation.battery_wh);
}

TEST_CASE("Bad scenarios name the file, the key and the line", "[scenario]") {
  const std::string sim(kSimulation);
  const std::string t0 = "timeline:\n  - { at: 0, forecast: mission }\n";
  // Unknown keys, at every level.
  CHECK_THAT(error_of(scenario(sim + t0 + "timelime: []\n")),
             Catch::Contains("s.yaml: timelime: unknown key") && Catch::Contains("(line 1"));
  CHECK_THAT(error_of(scenario("simulation: { step: 0.05, end_time: 30, battery_wh: 1, sped: 2 }\n" + t0)),
             Catch::Contains("s.yaml: simulation.sped: unknown key") &&
                 Catch::Contains("did you mean 'step'? (line 9)"));
  CHECK_THAT(error_of(scenario(sim + "timeline:\n  - { at: 0, forecast: mission, when: 3 }\n")),
             Catch::Contains("timeline[0].when: unknown key (valid keys: at, forecast"));
  // Times that do not increase, before the departure, after the end.
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 5, battery: 50 }\n  - { at: 5, battery: 40 }\n")),
             Catch::Contains("s.yaml: timeline[2].at: must be later than timeline[1].at (5)") &&
                 Catch::Contains("(line 13)"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 3, battery: 50 }\n  - { at: 1, battery: 40 }\n")),
             Catch::Contains("timeline[2].at: must be later"));
  CHECK_THAT(error_of(scenario(sim + "timeline:\n  - { at: -1, forecast: mission }\n")),
             Catch::Contains("timeline[0].at: is before the mission's departure time 0"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 31, battery: 50 }\n")),
             Catch::Contains("timeline[1].at: is after simulation.end_time 30"));
  // Wrong types and ranges.
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: soon, battery: 50 }\n")),
             Catch::Contains("timeline[1].at: must be a number (got 'soon')"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, battery: -5 }\n")),
             Catch::Contains("timeline[1].battery: must be >= 0 Wh"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, goal: [20, 0] }\n")),
             Catch::Contains("timeline[1].goal: [20, 0] lies outside the mission's domain"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, position: [1] }\n")),
             Catch::Contains("timeline[1].position: must be a list [x, y] of 2 numbers"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, battery: 5, goal: [1, 1] }\n")),
             Catch::Contains("timeline[1]: needs exactly one of forecast, position, battery, goal (got battery, goal)"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, battery: 5, label: x }\n")),
             Catch::Contains("timeline[1].label: only forecast events take a label"));
  CHECK_THAT(error_of(scenario("simulation: { step: 0, end_time: 30, battery_wh: 1 }\n" + t0)),
             Catch::Contains("simulation.step: must be > 0 (got 0)"));
  CHECK_THAT(error_of(scenario("simulation: { end_time: 30, battery_wh: 1 }\n" + t0)),
             Catch::Contains("simulation.step: required key is missing"));
  CHECK_THAT(error_of(scenario("simulation: { step: 0.1, end_time: 30 }\n" + t0)),
             Catch::Contains("simulation.battery_wh: required key is missing"));
  CHECK_THAT(error_of(scenario(sim + "timeline:\n  - { at: 0, battery: 3 }\n")),
             Catch::Contains("timeline: has no forecast event"));
  CHECK_THAT(error_of(scenario(sim + "timeline: []\n")), Catch::Contains("timeline: must be a non-empty list"));
  // Forecast fields: the mission parser's checks, under the scenario's key and line.
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, forecast: { B0: big } }\n")),
             Catch::Contains("s.yaml: timeline[1].forecast.B0: must be a number (got 'big') (line 12)"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, forecast: { kind: uniform, u: 1, B0: 1 } }\n")),
             Catch::Contains("timeline[1].forecast.B0: not a key of field kind uniform"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, forecast: { files: [a.nc] } }\n")),
             Catch::Contains("timeline[1].forecast.files: netCDF forecasts need a geographic mission"));
  CHECK_THAT(error_of(scenario(sim + t0 + "  - { at: 2, forecast: latest }\n")),
             Catch::Contains("timeline[1].forecast: must be `mission`"));
  CHECK_THAT(error_of(scenario(sim + "truth: { scale: x }\n" + t0)), Catch::Contains("truth.scale: must be a number"));
}

TEST_CASE("Mission errors inside a scenario name the mission key", "[scenario]") {
  TempDir dir;
  const std::string jet = std::string(MEANDER_SOURCE_DIR) + "/config/examples/jet_sp1.yaml";
  const std::string rest = "simulation: { step: 0.1, end_time: 20 }\ntimeline: [ { at: 0, forecast: mission } ]\n";
  // A missing mission file.
  const std::string missing = dir.write("a.yaml", "mission: { file: nowhere.yaml }\n" + rest);
  CHECK_THROWS_WITH(load_scenario_config(missing),
                    Catch::Contains("a.yaml: mission.file: cannot read the mission file 'nowhere.yaml'") &&
                        Catch::Contains("no such file (line 1)"));
  // A bad mission file: its own file, key and line, under mission.file.
  dir.write("bad_mission.yaml", "field: { kind: uniform, u: 0, v: 0 }\nvehicle: { speed: 0 }\n");
  const std::string bad = dir.write("b.yaml", "mission: bad_mission.yaml\n" + rest);
  CHECK_THROWS_WITH(load_scenario_config(bad),
                    Catch::Contains("b.yaml: mission: the mission does not load: ") &&
                        Catch::Contains("bad_mission.yaml: vehicle.speed: must be > 0 (got 0) (line 2)"));
  // An override that breaks the mission: the override's key and line.
  const std::string over = dir.write("c.yaml", "mission:\n  file: " + jet +
                                                   "\n  override:\n    graph:\n      spacing: -1\n" + rest);
  CHECK_THROWS_WITH(load_scenario_config(over),
                    Catch::Contains("c.yaml: mission.override.graph.spacing: must be > 0 (got -1) (line 5)"));
  // An override that makes a key of the file fail names both.
  const std::string moved = dir.write("d.yaml", "mission:\n  file: " + jet +
                                                    "\n  override: { domain: { x: [2, 10], y: [-4, 4] } }\n" + rest);
  CHECK_THROWS_WITH(load_scenario_config(moved),
                    Catch::Contains("d.yaml: mission.override: with it, the mission file's mission.start fails: "
                                    "[1, -3] lies outside the domain"));
  CHECK_THROWS_WITH(load_scenario_config(dir.write("e.yaml", "mission: {}\n" + rest)),
                    Catch::Contains("e.yaml: mission: needs `file`"));
  // Battery without an energy section.
  CHECK_THROWS_WITH(load_scenario_config(dir.write("f.yaml", "mission: " + jet + "\n" +
                                                                 "simulation: { step: 0.1, end_time: 20 }\n"
                                                                 "timeline:\n  - { at: 0, forecast: mission }\n"
                                                                 "  - { at: 1, battery: 50 }\n")),
                    Catch::Contains("f.yaml: timeline[1].battery: the mission has no energy section"));
  CHECK_THROWS_WITH(load_scenario_config((dir.path / "none.yaml").string()), Catch::Contains("cannot read the scenario"));
}

TEST_CASE("A geographic scenario takes UTC times and lon/lat points", "[scenario]") {
  TempDir dir;
  const std::string nj = std::string(MEANDER_SOURCE_DIR) + "/config/examples/nj_shelf_hycom.yaml";
  const std::string head = "mission:\n  file: " + nj +
                           "\n  override: { energy: { reserve_wh: 50, fallback: { lon: -74.0, lat: 39.4 } } }\n"
                           "simulation: { step: 60, end_time: \"2024-06-04T06:00:00Z\", battery_wh: 200 }\n";
  const ScenarioConfig s = load_scenario_config(dir.write("geo.yaml", head + R"(timeline:
  - { at: 0, forecast: mission }
  - { at: "2024-06-01T18:00:00Z", position: { lon: -74.0, lat: 39.4 } }
  - { at: 86400, goal: { lon: -73.5, lat: 39.2 } }
)"));
  CHECK(s.mission.geo.enabled);
  CHECK(s.simulation.end_time == Approx(72.0 * 3600.0));
  REQUIRE(s.timeline.size() == 3);
  CHECK(s.timeline[0].forecast.files == s.mission.field.forecast.files);
  CHECK(s.timeline[1].time == Approx(12.0 * 3600.0));
  REQUIRE(s.timeline[1].position);
  CHECK(s.timeline[1].lonlat.x() == -74.0);
  double x = 0.0, y = 0.0;
  s.mission.geo.mapping->to_planar(-74.0, 39.4, x, y);
  CHECK(s.timeline[1].position->x() == Approx(x));
  CHECK(s.timeline[2].time == 86400.0);
  CHECK(s.timeline[2].goal.norm() > 1000.0);  // metres about the origin
  // Forecast files must exist (relative to the scenario); analytic fields are refused.
  CHECK_THROWS_WITH(load_scenario_config(dir.write("g2.yaml", head + "timeline:\n  - { at: 0, forecast: { files: [run2.nc] } }\n")),
                    Catch::Contains("g2.yaml: timeline[0].forecast.files[0]: no forecast file 'run2.nc'"));
  CHECK_THROWS_WITH(load_scenario_config(dir.write("g3.yaml", head + "timeline:\n  - { at: 0, forecast: { kind: uniform, u: 0, v: 0 } }\n")),
                    Catch::Contains("timeline[0].forecast: a geographic mission takes forecasts as netCDF files"));
  CHECK_THROWS_WITH(load_scenario_config(dir.write("g4.yaml", head + "timeline:\n  - { at: \"June 2\", forecast: mission }\n")),
                    Catch::Contains("timeline[0].at: must be seconds after mission.departure_time or a UTC time"));
  CHECK_THROWS_WITH(load_scenario_config(dir.write("g5.yaml", head + "timeline:\n  - { at: 0, forecast: mission }\n  - { at: 10, goal: [1, 2] }\n")),
                    Catch::Contains("timeline[1].goal: must be a map of keys (lon, lat)"));
}
