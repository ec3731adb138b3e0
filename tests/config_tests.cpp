// Tests of the YAML mission configuration (config/mission_config.hpp).

#include "config/daemon_config.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/problem_builder.hpp"
#include "config/scenario_config.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <thread>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using meander::ConfigError;
using meander::MissionConfig;
using meander::parse_mission_config;

namespace fs = std::filesystem;

const char* const kFile = "test.yaml";

using Changes = std::vector<std::pair<std::string, std::string>>;

/// `sections` as YAML, one per line, with each change replacing the section of that name (an
/// empty text removes it) and other names appended in the order given.
std::string with_changes(Changes sections, const Changes& changes) {
  for (const auto& c : changes) {
    bool replaced = false;
    for (auto& s : sections)
      if (s.first == c.first) {
        s.second = c.second;
        replaced = true;
      }
    if (!replaced) sections.push_back(c);
  }
  std::string text;
  for (const auto& s : sections)
    if (!s.second.empty()) text += s.first + ": " + s.second + "\n";
  return text;
}

/// A small valid mission, one section per line (field on line 1, vehicle 2, domain 3, graph 4,
/// mission 5). Each change replaces the section of that name (an empty text removes it); other
/// names are appended as new lines in the order given.
std::string mission_yaml(const Changes& changes = {}) {
  Changes sections{
      {"field", "{ kind: uniform, u: 0.1, v: 0 }"},
      {"vehicle", "{ speed: 0.5 }"},
      {"domain", "{ x: [0, 10], y: [-4, 4] }"},
      {"graph", "{ spacing: 0.5, connectivity: 8 }"},
      {"mission", "{ start: [1, -3], goal: [9, 3] }"},
  };
  return with_changes(std::move(sections), changes);
}

MissionConfig parse(const std::string& yaml) { return parse_mission_config(yaml, kFile); }

/// The ConfigError that parsing `yaml` throws; fails the test when it parses.
ConfigError config_error(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("expected a ConfigError for:\n" << yaml);
  throw std::logic_error("unreachable");
}

/// Parsing `yaml` fails for `key`, and the message reads "test.yaml: <key>: ...<reason>...".
void require_error(const std::string& yaml, const std::string& key, const std::string& reason) {
  const ConfigError e = config_error(yaml);
  INFO("yaml:\n" << yaml << "message: " << e.what());
  CHECK(e.file() == kFile);
  CHECK(e.key() == key);
  const std::string what = e.what();
  const std::string prefix = std::string(kFile) + ": " + (key.empty() ? "" : key + ": ");
  CHECK(what.rfind(prefix, 0) == 0);
  CHECK(what.find(reason) != std::string::npos);
}

/// A scratch directory for file tests, removed afterwards.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("meander_config_tests_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  const fs::path& path() const noexcept { return path_; }

 private:
  fs::path path_;
};

/// The repository root, found from this file's path (CMake compiles it by absolute path).
fs::path source_root() { return fs::path(__FILE__).parent_path().parent_path(); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every key of the format, as documented.
const std::vector<std::string> kAllKeys{
    "field.kind", "field.B0", "field.epsilon", "field.omega", "field.theta", "field.k", "field.c",
    "field.u", "field.v", "field.u0", "field.v0", "field.du_dx", "field.du_dy", "field.dv_dx",
    "field.dv_dy", "field.origin", "vehicle.speed", "uncertainty.current", "uncertainty.current_u",
    "uncertainty.current_v", "uncertainty.speed", "uncertainty.current_mode",
    "uncertainty.speed_mode", "uncertainty.interior_points", "domain.x", "domain.y",
    "graph.spacing", "graph.connectivity", "graph.forbidden", "graph.keep_out", "search.algorithm",
    "search.dphi_max_deg", "search.zermelo_steps", "search.stop_at_goal", "search.refine",
    "search.refine_leg_spacings", "search.refine_work", "cost.max_substep_length", "cost.min_substeps",
    "cost.max_substep_time_fraction",
    "cost.min_ground_speed", "cost.max_hold", "cost.hold_step",
    "robust.start_time_spacing_fraction", "robust.max_extra_start_times", "mission.start",
    "mission.goal", "mission.departure_time", "scan.window", "scan.steps", "scan.refine_levels",
    "scan.refine_steps", "vehicle.allow_unusual_speed", "uncertainty.allow_unusual",
    "graph.allow_unusual_spacing"};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Defaults and parsing

namespace {

/// Every value of `values` round-trips through to_string/from_string, and the names differ.
template <class E, std::size_t N>
void check_names(const E (&values)[N]) {
  std::vector<std::string> names;
  for (E v : values) {
    const std::string n = meander::to_string(v);
    INFO(n);
    CHECK_FALSE(n.empty());
    CHECK(meander::from_string<E>(n) == std::optional<E>(v));
    names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  CHECK(std::adjacent_find(names.begin(), names.end()) == names.end());
  CHECK_FALSE(meander::from_string<E>("no such name").has_value());
}

}  // namespace

TEST_CASE("config enums that reach an output round-trip through to_string and from_string") {
  using meander::DaemonConfig;
  using meander::ScenarioEvent;
  using meander::SyntheticForecastSpec;
  using meander::TelemetryConfig;
  const TelemetryConfig::Kind telemetry[] = {TelemetryConfig::Kind::fifo, TelemetryConfig::Kind::socket};
  check_names(telemetry);
  const DaemonConfig::Watch watch[] = {DaemonConfig::Watch::inotify, DaemonConfig::Watch::poll};
  check_names(watch);
  const ScenarioEvent::Kind events[] = {ScenarioEvent::Kind::forecast, ScenarioEvent::Kind::position,
                                        ScenarioEvent::Kind::battery, ScenarioEvent::Kind::goal};
  check_names(events);
  const SyntheticForecastSpec::Layout layouts[] = {SyntheticForecastSpec::Layout::hycom,
                                                   SyntheticForecastSpec::Layout::copernicus};
  check_names(layouts);
  CHECK(std::string(meander::to_string(TelemetryConfig::Kind::socket)) == "socket");
  CHECK(std::string(meander::to_string(DaemonConfig::Watch::poll)) == "poll");
}

TEST_CASE("the embedded default mission is the paper's SP1 jet mission planned with RZA*TVE") {
  const MissionConfig m = parse_mission_config(meander::default_mission_yaml(),
                                               "<embedded default mission>");
  CHECK(m.source == "<embedded default mission>");
  CHECK(m.field.kind == meander::FieldConfig::Kind::meandering_jet);
  CHECK(m.field.jet.B0 == 1.2);
  CHECK(m.field.jet.epsilon == 0.3);
  CHECK(m.field.jet.omega == 0.4);
  CHECK(m.field.jet.theta == Approx(meander::kPi / 2).epsilon(1e-7));
  CHECK(m.field.jet.k == 0.84);
  CHECK(m.field.jet.c == 0.12);
  CHECK(m.vehicle_speed == 0.5);
  CHECK(m.errors.current_u == 0.05);
  CHECK(m.errors.current_v == 0.05);
  CHECK(m.errors.speed == 0.05);
  CHECK(m.errors.current_mode == meander::ErrorMode::relative);
  CHECK(m.errors.speed_mode == meander::ErrorMode::relative);
  CHECK(m.domain.x_min == 0.0);
  CHECK(m.domain.x_max == 10.0);
  CHECK(m.domain.y_min == -4.0);
  CHECK(m.domain.y_max == 4.0);
  CHECK(m.spacing == 0.1);
  CHECK(m.connectivity == 16);
  CHECK(m.search.algorithm == meander::Algorithm::rzastar_tve);
  CHECK(m.search.dphi_max_rad == Approx(30.0 * meander::kPi / 180.0));
  CHECK(m.start == meander::Vec2(1, -3));
  CHECK(m.goal == meander::Vec2(9, 3));
  CHECK(m.departure_time == 0.0);
}

TEST_CASE("the embedded default mission is exactly seven lines") {
  const std::string& text = meander::default_mission_yaml();
  CHECK(std::count(text.begin(), text.end(), '\n') == 7);
}

TEST_CASE("omitted optional sections and keys take the documented defaults") {
  const MissionConfig m = parse(mission_yaml());
  CHECK(m.source == kFile);
  CHECK(m.errors.current_u == 0.0);
  CHECK(m.errors.current_v == 0.0);
  CHECK(m.errors.speed == 0.0);
  CHECK(m.errors.current_mode == meander::ErrorMode::relative);
  CHECK(m.errors.speed_mode == meander::ErrorMode::relative);
  CHECK(m.interior_points.empty());
  CHECK(m.forbidden.empty());
  const meander::SearchSettings search;
  CHECK(m.search.algorithm == meander::Algorithm::rzastar_tve);
  CHECK(m.search.dphi_max_rad == Approx(search.dphi_max_rad));
  CHECK(m.search.zermelo_steps == search.zermelo_steps);
  CHECK_FALSE(m.search.stop_at_goal.has_value());
  CHECK(m.refine.enabled);  // search.refine defaults to true
  const meander::CostSettings cost;
  CHECK(m.cost.max_substep_length == cost.max_substep_length);
  CHECK(m.cost.min_substeps == cost.min_substeps);
  CHECK(m.cost.max_substep_time_fraction == cost.max_substep_time_fraction);
  CHECK(m.cost.min_ground_speed == cost.min_ground_speed);
  const meander::RobustSettings robust;
  CHECK(m.robust.start_time_spacing_fraction == robust.start_time_spacing_fraction);
  CHECK(m.robust.max_extra_start_times == robust.max_extra_start_times);
  CHECK(m.departure_time == 0.0);
  const meander::ScanSettings scan;
  CHECK(m.scan.window_begin == 0.0);
  CHECK(m.scan.window_end == 0.0);
  CHECK(m.scan.steps == scan.steps);
  CHECK(m.scan.refine_levels == scan.refine_levels);
  CHECK(m.scan.refine_steps == scan.refine_steps);
}

TEST_CASE("graph connectivity defaults to 16 and the meandering jet parameters to the paper's") {
  const MissionConfig m = parse(mission_yaml(
      {{"field", "{ kind: meandering_jet }"}, {"graph", "{ spacing: 0.5 }"}}));
  CHECK(m.connectivity == 16);
  const meander::MeanderingJetParams paper;
  CHECK(m.field.jet.B0 == paper.B0);
  CHECK(m.field.jet.epsilon == paper.epsilon);
  CHECK(m.field.jet.omega == paper.omega);
  CHECK(m.field.jet.theta == paper.theta);
  CHECK(m.field.jet.k == paper.k);
  CHECK(m.field.jet.c == paper.c);
}

TEST_CASE("empty optional sections mean all their defaults") {
  const MissionConfig m =
      parse(mission_yaml({{"search", "{}"}, {"cost", ""}, {"robust", "{}"}}) + "scan:\nuncertainty:\n");
  CHECK(m.search.algorithm == meander::Algorithm::rzastar_tve);
  CHECK(m.scan.steps == meander::ScanSettings{}.steps);
  CHECK(m.errors.speed == 0.0);
}

TEST_CASE("every key of every section is parsed") {
  const std::string yaml = R"(
field:
  kind: meandering_jet
  B0: 1.1
  epsilon: 0.2
  omega: 0.5
  theta: 1.0
  k: 0.7
  c: 0.1
vehicle: { speed: 0.6 }
uncertainty:
  current: 0.02
  current_v: 0.03
  speed: 0.04
  current_mode: absolute
  speed_mode: absolute
  interior_points: [[0, 0, 0], [0.5, -0.5, 1]]
domain: { x: [-1, 9], y: [-5, 5] }
graph:
  spacing: 0.25
  connectivity: 32
  forbidden:
    - { x: [3, 4], y: [0, 1] }
    - { x: [5, 6], y: [-2, -1] }
search: { algorithm: za*tve, dphi_max_deg: 45, zermelo_steps: 3, stop_at_goal: false, refine: false,
          refine_leg_spacings: 6, refine_work: 2.5 }
cost: { max_substep_length: 0.05, min_substeps: 2, max_substep_time_fraction: 0.3, min_ground_speed: 0.001 }
robust: { start_time_spacing_fraction: 0.5, max_extra_start_times: 3 }
mission: { start: [0, -4], goal: [8, 4], departure_time: 2.5 }
scan: { window: [0, 10], steps: 5, refine_levels: 1, refine_steps: 3 }
)";
  const MissionConfig m = parse(yaml);
  CHECK(m.field.kind == meander::FieldConfig::Kind::meandering_jet);
  CHECK(m.field.jet.B0 == 1.1);
  CHECK(m.field.jet.epsilon == 0.2);
  CHECK(m.field.jet.omega == 0.5);
  CHECK(m.field.jet.theta == 1.0);
  CHECK(m.field.jet.k == 0.7);
  CHECK(m.field.jet.c == 0.1);
  CHECK(m.vehicle_speed == 0.6);
  CHECK(m.errors.current_u == 0.02);  // from current
  CHECK(m.errors.current_v == 0.03);  // overridden
  CHECK(m.errors.speed == 0.04);
  CHECK(m.errors.current_mode == meander::ErrorMode::absolute);
  CHECK(m.errors.speed_mode == meander::ErrorMode::absolute);
  REQUIRE(m.interior_points.size() == 2);
  CHECK(m.interior_points[1].s_u == 0.5);
  CHECK(m.interior_points[1].s_v == -0.5);
  CHECK(m.interior_points[1].s_speed == 1.0);
  CHECK(m.domain.x_min == -1.0);
  CHECK(m.domain.x_max == 9.0);
  CHECK(m.domain.y_min == -5.0);
  CHECK(m.domain.y_max == 5.0);
  CHECK(m.field.bounds.x_min == -1.0);
  CHECK(m.field.bounds.y_max == 5.0);
  CHECK(m.spacing == 0.25);
  CHECK(m.connectivity == 32);
  REQUIRE(m.forbidden.size() == 2);
  CHECK(m.forbidden[1].x_min == 5.0);
  CHECK(m.forbidden[1].x_max == 6.0);
  CHECK(m.forbidden[1].y_min == -2.0);
  CHECK(m.forbidden[1].y_max == -1.0);
  CHECK(m.search.algorithm == meander::Algorithm::zastar_tve);
  CHECK(m.search.dphi_max_rad == Approx(meander::kPi / 4));
  CHECK(m.search.zermelo_steps == 3);
  REQUIRE(m.search.stop_at_goal.has_value());
  CHECK_FALSE(*m.search.stop_at_goal);
  CHECK_FALSE(m.refine.enabled);
  CHECK(m.refine.finest_leg_spacings == 6.0);
  CHECK(m.refine.work_fraction == 2.5);
  CHECK(m.cost.max_substep_length == 0.05);
  CHECK(m.cost.min_substeps == 2);
  CHECK(m.cost.max_substep_time_fraction == 0.3);
  CHECK(m.cost.min_ground_speed == 0.001);
  CHECK(m.robust.start_time_spacing_fraction == 0.5);
  CHECK(m.robust.max_extra_start_times == 3);
  CHECK(m.start == meander::Vec2(0, -4));
  CHECK(m.goal == meander::Vec2(8, 4));
  CHECK(m.departure_time == 2.5);
  CHECK(m.scan.window_begin == 0.0);
  CHECK(m.scan.window_end == 10.0);
  CHECK(m.scan.steps == 5);
  CHECK(m.scan.refine_levels == 1);
  CHECK(m.scan.refine_steps == 3);
}

TEST_CASE("the uniform field kind takes u and v") {
  const MissionConfig m = parse(mission_yaml({{"field", "{ kind: uniform, u: 0.3, v: -0.2 }"}}));
  CHECK(m.field.kind == meander::FieldConfig::Kind::uniform);
  CHECK(m.field.velocity == meander::Vec2(0.3, -0.2));
}

TEST_CASE("the linear field kind takes c0, the gradient and the origin, bounded by the domain") {
  const MissionConfig m = parse(mission_yaml(
      {{"field", "{ kind: linear, u0: 0.1, v0: 0.2, du_dx: 0.01, du_dy: 0.02, dv_dx: 0.03, "
                 "dv_dy: -0.01, origin: [5, 0] }"}}));
  CHECK(m.field.kind == meander::FieldConfig::Kind::linear);
  CHECK(m.field.velocity == meander::Vec2(0.1, 0.2));
  CHECK(m.field.gradient(0, 0) == 0.01);
  CHECK(m.field.gradient(0, 1) == 0.02);
  CHECK(m.field.gradient(1, 0) == 0.03);
  CHECK(m.field.gradient(1, 1) == -0.01);
  CHECK(m.field.origin == meander::Vec2(5, 0));
  CHECK(m.field.bounds.x_min == 0.0);
  CHECK(m.field.bounds.x_max == 10.0);
  CHECK(m.field.bounds.y_min == -4.0);
  CHECK(m.field.bounds.y_max == 4.0);

  const MissionConfig shear = parse(mission_yaml({{"field", "{ kind: linear, du_dy: 0.1 }"}}));
  CHECK(shear.field.velocity == meander::Vec2(0, 0));
  CHECK(shear.field.origin == meander::Vec2(0, 0));
  CHECK(shear.field.gradient(0, 1) == 0.1);
  CHECK(shear.field.gradient(0, 0) == 0.0);
}

TEST_CASE("every algorithm name of the paper is accepted in any case") {
  for (meander::Algorithm a : meander::all_algorithms()) {
    const std::string name = meander::name(a);
    CHECK(parse(mission_yaml({{"search", "{ algorithm: " + name + " }"}})).search.algorithm == a);
  }
  CHECK(parse(mission_yaml({{"search", "{ algorithm: rza*tve }"}})).search.algorithm ==
        meander::Algorithm::rzastar_tve);
}

TEST_CASE("an empty interior_points or forbidden list is allowed") {
  const MissionConfig m = parse(mission_yaml(
      {{"graph", "{ spacing: 0.5, forbidden: [] }"}, {"uncertainty", "{ interior_points: [] }"}}));
  CHECK(m.forbidden.empty());
  CHECK(m.interior_points.empty());
}

TEST_CASE("a single-departure scan window may have one step") {
  const MissionConfig m = parse(mission_yaml({{"scan", "{ window: [3, 3], steps: 1 }"}}));
  CHECK(m.scan.window_begin == 3.0);
  CHECK(m.scan.window_end == 3.0);
  CHECK(m.scan.steps == 1);
}

// ---------------------------------------------------------------------------------------------
// The example configuration and the shipped examples

TEST_CASE("the example configuration parses") {
  const MissionConfig m = parse_mission_config(meander::example_config_yaml(), "<example>");
  CHECK(m.field.kind == meander::FieldConfig::Kind::meandering_jet);
  CHECK(m.search.algorithm == meander::Algorithm::rzastar_tve);
  CHECK(m.connectivity == 16);
  CHECK(m.start == meander::Vec2(1, -3));
  CHECK(m.goal == meander::Vec2(9, 3));
}

TEST_CASE("the example configuration shows every key's default value") {
  // Apart from the keys that are required or commented out, the example's values are the
  // defaults: parsing it equals parsing its required keys alone.
  const MissionConfig example = parse_mission_config(meander::example_config_yaml(), "<example>");
  const MissionConfig required = parse(
      "field: { kind: meandering_jet }\nvehicle: { speed: 0.5 }\n"
      "domain: { x: [0, 10], y: [-4, 4] }\ngraph: { spacing: 0.25 }\n"
      "mission: { start: [1, -3], goal: [9, 3] }\n");
  CHECK(example.field.jet.theta == required.field.jet.theta);
  CHECK(example.field.jet.B0 == required.field.jet.B0);
  CHECK(example.errors.current_u == required.errors.current_u);
  CHECK(example.errors.speed == required.errors.speed);
  CHECK(example.connectivity == required.connectivity);
  CHECK(example.search.dphi_max_rad == required.search.dphi_max_rad);
  CHECK(example.search.zermelo_steps == required.search.zermelo_steps);
  CHECK(example.search.stop_at_goal == required.search.stop_at_goal);
  CHECK(example.refine.enabled == required.refine.enabled);
  CHECK(example.cost.max_substep_length == required.cost.max_substep_length);
  CHECK(example.cost.min_substeps == required.cost.min_substeps);
  CHECK(example.cost.min_ground_speed == required.cost.min_ground_speed);
  CHECK(example.robust.start_time_spacing_fraction == required.robust.start_time_spacing_fraction);
  CHECK(example.robust.max_extra_start_times == required.robust.max_extra_start_times);
  CHECK(example.departure_time == required.departure_time);
  CHECK(example.scan.window_begin == required.scan.window_begin);
  CHECK(example.scan.window_end == required.scan.window_end);
  CHECK(example.scan.steps == required.scan.steps);
  CHECK(example.scan.refine_levels == required.scan.refine_levels);
  CHECK(example.scan.refine_steps == required.scan.refine_steps);
}

TEST_CASE("the example configuration mentions every key") {
  const std::string& text = meander::example_config_yaml();
  for (const auto& key : kAllKeys) {
    const std::string leaf = key.substr(key.find('.') + 1);
    INFO(key);
    CHECK(text.find(leaf) != std::string::npos);
  }
}

TEST_CASE("docs/config.md documents every key") {
  const fs::path doc = source_root() / "docs" / "config.md";
  REQUIRE(fs::exists(doc));
  const std::string text = read_text(doc);
  for (const auto& key : kAllKeys) {
    INFO(key);
    CHECK(text.find("`" + key + "`") != std::string::npos);
  }
}

TEST_CASE("the shipped example missions load") {
  const fs::path dir = source_root() / "config" / "examples";
  const MissionConfig sp1 = meander::load_mission_config((dir / "jet_sp1.yaml").string());
  CHECK(sp1.source == (dir / "jet_sp1.yaml").string());
  CHECK(sp1.errors.current_u == 0.05);
  CHECK(sp1.start == meander::Vec2(1, -3));
  const MissionConfig land = meander::load_mission_config((dir / "uniform_with_land.yaml").string());
  CHECK(land.field.kind == meander::FieldConfig::Kind::uniform);
  CHECK(land.forbidden.size() == 1);
}

// ---------------------------------------------------------------------------------------------
// Errors: each names the file, the full dotted key and the reason

TEST_CASE("ConfigError reads file, key and reason") {
  const ConfigError e("mission.yaml", "graph.connectivity", "must be 8, 16 or 32 (got 12)");
  CHECK(std::string(e.what()) == "mission.yaml: graph.connectivity: must be 8, 16 or 32 (got 12)");
  CHECK(e.file() == "mission.yaml");
  CHECK(e.key() == "graph.connectivity");
  const ConfigError whole("mission.yaml", "", "is empty");
  CHECK(std::string(whole.what()) == "mission.yaml: is empty");
}

TEST_CASE("unknown keys are rejected at every level with their full dotted key") {
  require_error(mission_yaml({{"vehicle", "{ speed: 0.5, sped: 1 }"}}), "vehicle.sped", "unknown key");
  require_error(mission_yaml({{"planner", "{ a: 1 }"}}), "planner", "unknown section");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, forbidden: [{ x: [1, 2], y: [1, 2], z: 0 }] }"}}),
                "graph.forbidden[0].z", "unknown key");
  require_error(mission_yaml({{"cost", "{ min_substep: 2 }"}}), "cost.min_substep", "unknown key");
  require_error(mission_yaml({{"robust", "{ spacing: 2 }"}}), "robust.spacing", "unknown key");
  require_error(mission_yaml({{"scan", "{ windows: [0, 1] }"}}), "scan.windows", "unknown key");
  require_error(mission_yaml({{"search", "{ algo: TVE }"}}), "search.algo", "unknown key");
  require_error(mission_yaml({{"uncertainty", "{ currents: 0.1 }"}}), "uncertainty.currents",
                "unknown key");
  require_error(mission_yaml({{"mission", "{ start: [1, -3], goal: [9, 3], depart: 1 }"}}),
                "mission.depart", "unknown key");
  require_error(mission_yaml({{"domain", "{ x: [0, 10], y: [-4, 4], z: [0, 1] }"}}), "domain.z",
                "unknown key");
}

TEST_CASE("an unknown key's message lists the valid keys and suggests a near miss") {
  const ConfigError e = config_error(mission_yaml({{"vehicle", "{ speed: 0.5, sped: 1 }"}}));
  const std::string what = e.what();
  CHECK(what.find("valid keys: speed") != std::string::npos);
  CHECK(what.find("did you mean 'speed'?") != std::string::npos);
  CHECK(what.find("(line 2)") != std::string::npos);
}

TEST_CASE("keys of another field kind are rejected") {
  require_error(mission_yaml({{"field", "{ kind: uniform, u: 0.1, v: 0, B0: 1.2 }"}}), "field.B0",
                "not a key of field kind uniform");
  require_error(mission_yaml({{"field", "{ kind: meandering_jet, u: 0.1 }"}}), "field.u",
                "not a key of field kind meandering_jet");
  require_error(mission_yaml({{"field", "{ kind: linear, u: 0.1 }"}}), "field.u",
                "not a key of field kind linear");
  require_error(mission_yaml({{"field", "{ kind: vortex }"}}), "field.kind", "unknown field kind 'vortex'");
  const ConfigError e = config_error(mission_yaml({{"field", "{ kind: uniform, u: 0.1, v: 0, B0: 1.2 }"}}));
  CHECK(std::string(e.what()).find("did you mean") == std::string::npos);  // B0 is no misspelt u
}

TEST_CASE("missing required sections and keys are named") {
  require_error(mission_yaml({{"field", ""}}), "field", "required section is missing");
  require_error(mission_yaml({{"vehicle", ""}}), "vehicle", "required section is missing");
  require_error(mission_yaml({{"domain", ""}}), "domain", "required section is missing");
  require_error(mission_yaml({{"graph", ""}}), "graph", "required section is missing");
  require_error(mission_yaml({{"mission", ""}}), "mission", "required section is missing");
  require_error(mission_yaml({{"vehicle", "{}"}}), "vehicle.speed", "required key is missing");
  require_error(mission_yaml({{"field", "{ u: 0.1, v: 0 }"}}), "field.kind", "required key is missing");
  require_error(mission_yaml({{"field", "{ kind: uniform, u: 0.1 }"}}), "field.v", "required key is missing");
  require_error(mission_yaml({{"domain", "{ x: [0, 10] }"}}), "domain.y", "required key is missing");
  require_error(mission_yaml({{"graph", "{ connectivity: 8 }"}}), "graph.spacing", "required key is missing");
  require_error(mission_yaml({{"mission", "{ goal: [9, 3] }"}}), "mission.start", "required key is missing");
  require_error(mission_yaml({{"mission", "{ start: [1, -3] }"}}), "mission.goal", "required key is missing");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, forbidden: [{ x: [1, 2] }] }"}}),
                "graph.forbidden[0].y", "required key is missing");
  require_error(mission_yaml() + "vehicle_:\n", "vehicle_", "unknown section");
  require_error(mission_yaml({{"vehicle", ""}}) + "vehicle:\n", "vehicle", "required section is empty");
}

TEST_CASE("a string where a number is expected is rejected") {
  require_error(mission_yaml({{"vehicle", "{ speed: fast }"}}), "vehicle.speed", "must be a number (got 'fast')");
  require_error(mission_yaml({{"vehicle", "{ speed: \"0.5\" }"}}), "vehicle.speed", "quoted text");
  require_error(mission_yaml({{"vehicle", "{ speed: true }"}}), "vehicle.speed", "must be a number");
  require_error(mission_yaml({{"vehicle", "{ speed: }"}}), "vehicle.speed", "must be a number (got nothing)");
  require_error(mission_yaml({{"vehicle", "{ speed: [0.5] }"}}), "vehicle.speed", "must be a number");
  require_error(mission_yaml({{"mission", "{ start: [1, south], goal: [9, 3] }"}}), "mission.start[1]",
                "must be a number (got 'south')");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, connectivity: sixteen }"}}),
                "graph.connectivity", "must be a number");
  require_error(mission_yaml({{"cost", "{ min_substeps: 1.5 }"}}), "cost.min_substeps",
                "must be a whole number");
  require_error(mission_yaml({{"search", "{ stop_at_goal: 1 }"}}), "search.stop_at_goal",
                "must be true or false");
  require_error(mission_yaml({{"search", "{ refine: yes please }"}}), "search.refine",
                "must be true or false");
  require_error(mission_yaml({{"search", "{ refine_leg_spacings: 0.1 }"}}),
                "search.refine_leg_spacings", "must be >= 0.5");
  require_error(mission_yaml({{"search", "{ refine_leg_spacings: many }"}}),
                "search.refine_leg_spacings", "must be a number");
  require_error(mission_yaml({{"search", "{ refine_work: 0 }"}}), "search.refine_work",
                "must be > 0 and <= 1000");
  require_error(mission_yaml({{"search", "{ refine_work: 1e6 }"}}), "search.refine_work",
                "must be > 0 and <= 1000");
  require_error(mission_yaml({{"search", "{ refine_work: .nan }"}}), "search.refine_work",
                "must be");
  require_error(mission_yaml({{"search", "{ refine_work: lots }"}}), "search.refine_work",
                "must be a number");
  require_error(mission_yaml({{"search", "{ refine: [true] }"}}), "search.refine",
                "must be true or false");
  require_error(mission_yaml({{"search", "{ algorithm: [TVE] }"}}), "search.algorithm", "must be a name");
}

TEST_CASE("NaN and infinite numbers are rejected") {
  require_error(mission_yaml({{"mission", "{ start: [1, -3], goal: [9, 3], departure_time: .nan }"}}),
                "mission.departure_time", "must be a finite number (got '.nan')");
  require_error(mission_yaml({{"vehicle", "{ speed: .inf }"}}), "vehicle.speed", "must be a finite number");
  require_error(mission_yaml({{"domain", "{ x: [-.inf, 10], y: [-4, 4] }"}}), "domain.x[0]",
                "must be a finite number");
  require_error(mission_yaml({{"field", "{ kind: meandering_jet, k: .NaN }"}}), "field.k",
                "must be a finite number");
}

TEST_CASE("lists of the wrong shape are rejected") {
  require_error(mission_yaml({{"mission", "{ start: 1, goal: [9, 3] }"}}), "mission.start",
                "must be a list [x, y] (got '1')");
  require_error(mission_yaml({{"mission", "{ start: [1, -3, 0], goal: [9, 3] }"}}), "mission.start",
                "of 2 numbers (got 3 elements)");
  require_error(mission_yaml({{"mission", "{ start: [1, -3], goal: { x: 9, y: 3 } }"}}), "mission.goal",
                "must be a list [x, y] (got a map)");
  require_error(mission_yaml({{"domain", "{ x: [0], y: [-4, 4] }"}}), "domain.x", "of 2 numbers");
  require_error(mission_yaml({{"uncertainty", "{ interior_points: [0, 0, 0] }"}}),
                "uncertainty.interior_points[0]", "must be a list [s_u, s_v, s_speed]");
  require_error(mission_yaml({{"uncertainty", "{ interior_points: 0 }"}}), "uncertainty.interior_points",
                "must be a list");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, forbidden: { x: [1, 2], y: [1, 2] } }"}}),
                "graph.forbidden", "must be a list of rectangles");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, forbidden: [[1, 2, 1, 2]] }"}}),
                "graph.forbidden[0]", "must be a map of keys (x, y)");
  require_error(mission_yaml({{"vehicle", "0.5"}}), "vehicle", "must be a map of keys (speed, allow_unusual_speed)");
  require_error(mission_yaml({{"field", "meandering_jet"}}), "field", "must be a map");
  require_error(mission_yaml({{"scan", "{ window: 5 }"}}), "scan.window", "must be a list [min, max]");
}

TEST_CASE("values out of range are rejected with the range and the value") {
  require_error(mission_yaml({{"vehicle", "{ speed: 0 }"}}), "vehicle.speed", "must be > 0 (got 0)");
  require_error(mission_yaml({{"vehicle", "{ speed: -0.5 }"}}), "vehicle.speed", "must be > 0 (got -0.5)");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, connectivity: 12 }"}}), "graph.connectivity",
                "must be 8, 16 or 32 (got 12)");
  require_error(mission_yaml({{"graph", "{ spacing: 0 }"}}), "graph.spacing", "must be > 0");
  require_error(mission_yaml({{"graph", "{ spacing: 20 }"}}), "graph.spacing", "20 is too large for the domain");
  require_error(mission_yaml({{"graph", "{ spacing: 1e-5 }"}}), "graph.spacing", "too small for the domain");
  require_error(mission_yaml({{"graph", "{ spacing: 0.0003 }"}}), "graph.spacing", "whose search labels would need");
  require_error(mission_yaml({{"domain", "{ x: [10, 0], y: [-4, 4] }"}}), "domain.x",
                "max > min (got [10, 0])");
  require_error(mission_yaml({{"domain", "{ x: [0, 10], y: [4, 4] }"}}), "domain.y", "max > min");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, forbidden: [{ x: [2, 1], y: [1, 2] }] }"}}),
                "graph.forbidden[0].x", "max > min");
  require_error(mission_yaml({{"uncertainty", "{ current: -0.1 }"}}), "uncertainty.current", "must be >= 0");
  require_error(mission_yaml({{"uncertainty", "{ current_u: -0.1 }"}}), "uncertainty.current_u",
                "must be >= 0");
  require_error(mission_yaml({{"uncertainty", "{ current_v: -0.1 }"}}), "uncertainty.current_v",
                "must be >= 0");
  require_error(mission_yaml({{"uncertainty", "{ speed: -0.1 }"}}), "uncertainty.speed", "must be >= 0");
  require_error(mission_yaml({{"uncertainty", "{ speed: 1 }"}}), "uncertainty.speed",
                "a relative speed bound must be < 1");
  require_error(mission_yaml({{"uncertainty", "{ speed: 0.5, speed_mode: absolute }"}}),
                "uncertainty.speed", "less than vehicle.speed (0.5)");
  require_error(mission_yaml({{"uncertainty", "{ current_mode: percent }"}}), "uncertainty.current_mode",
                "must be relative, absolute, forecast, ensemble or calibrated (got 'percent')");
  require_error(mission_yaml({{"uncertainty", "{ current_mode: forecast }"}}), "uncertainty.current_mode",
                "forecast needs a forecast field with error variables");
  require_error(mission_yaml({{"uncertainty", "{ speed_mode: 1 }"}}), "uncertainty.speed_mode",
                "must be relative or absolute");
  require_error(mission_yaml({{"uncertainty", "{ interior_points: [[0, 0, 0], [0, 1.5, 0]] }"}}),
                "uncertainty.interior_points[1][1]", "must lie in [-1, 1] (got 1.5)");
  require_error(mission_yaml({{"search", "{ dphi_max_deg: 0 }"}}), "search.dphi_max_deg",
                "must be > 0 and <= 180");
  require_error(mission_yaml({{"search", "{ dphi_max_deg: 181 }"}}), "search.dphi_max_deg",
                "must be > 0 and <= 180");
  require_error(mission_yaml({{"search", "{ zermelo_steps: 0 }"}}), "search.zermelo_steps", "must be between 1 and 63");
  require_error(mission_yaml({{"search", "{ zermelo_steps: 64 }"}}), "search.zermelo_steps", "must be between 1 and 63");
  require_error(mission_yaml({{"cost", "{ max_substep_length: -1 }"}}), "cost.max_substep_length",
                "must be >= 0");
  require_error(mission_yaml({{"cost", "{ min_substeps: 0 }"}}), "cost.min_substeps", "must be >= 1");
  require_error(mission_yaml({{"cost", "{ min_ground_speed: 0 }"}}), "cost.min_ground_speed", "must be > 0");
  require_error(mission_yaml({{"robust", "{ start_time_spacing_fraction: -0.1 }"}}),
                "robust.start_time_spacing_fraction", "must be >= 0");
  require_error(mission_yaml({{"robust", "{ max_extra_start_times: -1 }"}}), "robust.max_extra_start_times",
                "must be >= 0");
  require_error(mission_yaml({{"scan", "{ window: [5, 1] }"}}), "scan.window", "max >= min");
  require_error(mission_yaml({{"scan", "{ steps: 0 }"}}), "scan.steps", "must be >= 1");
  require_error(mission_yaml({{"scan", "{ window: [0, 10], steps: 1 }"}}), "scan.steps",
                "must be >= 2 when scan.window has a positive width");
  require_error(mission_yaml({{"scan", "{ refine_levels: -1 }"}}), "scan.refine_levels", "must be >= 0");
  require_error(mission_yaml({{"scan", "{ refine_steps: 0 }"}}), "scan.refine_steps", "must be >= 1");
}

TEST_CASE("an unknown algorithm's message lists the valid names") {
  const ConfigError e = config_error(mission_yaml({{"search", "{ algorithm: dijkstra }"}}));
  CHECK(e.key() == "search.algorithm");
  const std::string what = e.what();
  CHECK(what.find("unknown algorithm 'dijkstra'") != std::string::npos);
  for (meander::Algorithm a : meander::all_algorithms()) CHECK(what.find(meander::name(a)) != std::string::npos);
}

TEST_CASE("start and goal outside the domain or on land are rejected") {
  require_error(mission_yaml({{"mission", "{ start: [-1, -3], goal: [9, 3] }"}}), "mission.start",
                "[-1, -3] lies outside the domain (x [0, 10], y [-4, 4])");
  require_error(mission_yaml({{"mission", "{ start: [1, -3], goal: [9, 4.5] }"}}), "mission.goal",
                "lies outside the domain");
  require_error(mission_yaml({{"graph", "{ spacing: 0.5, forbidden: [{ x: [0, 2], y: [-4, -2] }] }"}}),
                "mission.start", "lies in the land rectangle graph.forbidden[0]");
}

TEST_CASE("a point on the domain boundary is inside it") {
  const MissionConfig m = parse(mission_yaml({{"mission", "{ start: [0, -4], goal: [10, 4] }"}}));
  CHECK(m.start == meander::Vec2(0, -4));
  CHECK(m.goal == meander::Vec2(10, 4));
}

TEST_CASE("duplicate keys are rejected") {
  require_error(mission_yaml({{"vehicle", "{ speed: 0.5, speed: 0.6 }"}}), "vehicle.speed",
                "appears more than once in vehicle");
  require_error(mission_yaml() + "vehicle: { speed: 0.6 }\n", "vehicle", "appears more than once");
}

TEST_CASE("YAML syntax errors are reported with their line number") {
  const ConfigError e = config_error(mission_yaml({{"graph", "{ spacing: 0.5, connectivity: [8 }"}}));
  CHECK(e.key().empty());
  const std::string what = e.what();
  INFO(what);
  CHECK(what.rfind("test.yaml: YAML syntax error at line 4", 0) == 0);

  const ConfigError tab = config_error("vehicle:\n\tspeed: 0.5\n");
  CHECK(std::string(tab.what()).find("at line 2") != std::string::npos);
}

TEST_CASE("a ',' that yaml-cpp cannot place is a syntax error, not a parser that never returns") {
  // Fuzzing finding (docs/hardening.md): yaml-cpp 0.7's LoadAll loops for ever on these, so
  // `meander plan`, --check-config, a SIGHUP reload or an analytic forecast file would hang.
  // Each parse runs on its own thread so that, were it to hang again, the test fails in 10 s
  // instead of waiting for CTest's time-out (the stuck thread is left behind).
  const std::vector<std::string> texts = {",\n", "[1],\n", "{a: 1},\n", std::string(",\x01\0on:\n  forecast_dir: fc\n", 21),
                                         mission_yaml() + "---\n,\n"};
  for (const std::string& text : texts) {
    INFO(text);
    std::packaged_task<std::string()> task([text] {
      try {
        parse(text);
      } catch (const ConfigError& e) {
        return std::string(e.what());
      }
      return std::string("no error");
    });
    std::future<std::string> result = task.get_future();
    std::thread(std::move(task)).detach();
    REQUIRE(result.wait_for(std::chrono::seconds(10)) == std::future_status::ready);
    const std::string what = result.get();
    CHECK(what.rfind("test.yaml: YAML syntax error at line ", 0) == 0);
    CHECK(what.find("','") != std::string::npos);
  }
  const meander::DaemonConfig d = meander::parse_daemon_config(
      "daemon: {forecast_dir: fc, output_dir: out, telemetry: {fifo: t.fifo}}\n", "d.yaml", "/tmp");
  CHECK(d.poll_ms == 100);  // a one-document file still reads
}

TEST_CASE("an empty document is rejected") {
  for (const char* text : {"", "\n", "# only a comment\n", "~\n"}) {
    const ConfigError e = config_error(text);
    CHECK(e.key().empty());
    CHECK(std::string(e.what()).rfind("test.yaml: is empty", 0) == 0);
  }
}

TEST_CASE("a top level that is not a map is rejected") {
  require_error("- field\n- vehicle\n", "", "the top level must be a map of sections");
  require_error("just some text\n", "", "the top level must be a map of sections");
}

TEST_CASE("a file of several YAML documents is rejected") {
  const ConfigError e = config_error(mission_yaml() + "---\n" + mission_yaml());
  CHECK(std::string(e.what()).find("holds 2 YAML documents") != std::string::npos);
}

TEST_CASE("any truncation of a valid file parses or throws ConfigError, never anything else") {
  const std::string& text = meander::example_config_yaml();
  for (std::size_t n = 0; n < text.size(); n += 7) {
    try {
      parse(text.substr(0, n));
    } catch (const ConfigError&) {
    } catch (const std::exception& e) {
      FAIL("truncated at " << n << ": " << e.what());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Files

TEST_CASE("a mission file loads with its path as the source") {
  const TempDir dir;
  const std::string path = dir.write("mission.yaml", mission_yaml());
  const MissionConfig m = meander::load_mission_config(path);
  CHECK(m.source == path);
  CHECK(m.vehicle_speed == 0.5);
}

TEST_CASE("errors in a mission file name that file") {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", mission_yaml({{"graph", "{ spacing: 0.5, connectivity: 12 }"}}));
  try {
    meander::load_mission_config(path);
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.file() == path);
    CHECK(std::string(e.what()) == path + ": graph.connectivity: must be 8, 16 or 32 (got 12) (line 4)");
  }
}

TEST_CASE("a file that does not exist is reported with its name") {
  const std::string path = "/nonexistent-meander-dir/mission.yaml";
  try {
    meander::load_mission_config(path);
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.file() == path);
    CHECK(e.key().empty());
    CHECK(std::string(e.what()).find(path + ": cannot read the configuration: No such file") == 0);
  }
}

TEST_CASE("a directory given as the configuration is rejected") {
  const TempDir dir;
  CHECK_THROWS_WITH(meander::load_mission_config(dir.path().string()),
                    Catch::Contains("is a directory, not a file"));
}

TEST_CASE("an unreadable file is reported") {
  const TempDir dir;
  const std::string path = dir.write("secret.yaml", mission_yaml());
  fs::permissions(path, fs::perms::none);
  if (std::ifstream(path).good()) {
    WARN("running with privileges that ignore file permissions; unreadable-file check skipped");
    return;
  }
  CHECK_THROWS_WITH(meander::load_mission_config(path),
                    Catch::Contains(path + ": cannot read the configuration: Permission denied"));
}

TEST_CASE("an empty file is rejected") {
  const TempDir dir;
  const std::string path = dir.write("empty.yaml", "");
  CHECK_THROWS_WITH(meander::load_mission_config(path), path + ": is empty: a mission needs the sections "
                                                               "field, vehicle, domain, graph and mission "
                                                               "(`meander plan --example-config` prints "
                                                               "an example)");
}

// ---------------------------------------------------------------------------------------------
// Domain objects

TEST_CASE("make_field builds the meandering jet with the configured parameters") {
  meander::FieldConfig f;
  f.kind = meander::FieldConfig::Kind::meandering_jet;
  f.jet.B0 = 1.0;
  f.jet.c = 0.2;
  const auto field = meander::make_field(f);
  const auto* jet = dynamic_cast<const meander::MeanderingJet*>(field.get());
  REQUIRE(jet != nullptr);
  CHECK(jet->params().B0 == 1.0);
  CHECK(jet->params().c == 0.2);
  const meander::MeanderingJet reference(f.jet);
  meander::Vec2 a, b;
  REQUIRE(field->velocity(3.0, 0.5, 2.0, a) == meander::FieldStatus::ok);
  REQUIRE(reference.velocity(3.0, 0.5, 2.0, b) == meander::FieldStatus::ok);
  CHECK(a == b);
}

TEST_CASE("make_field builds a uniform field") {
  const MissionConfig m = parse(mission_yaml({{"field", "{ kind: uniform, u: 0.3, v: -0.2 }"}}));
  const auto field = meander::make_field(m.field);
  REQUIRE(dynamic_cast<const meander::UniformField*>(field.get()) != nullptr);
  meander::Vec2 c;
  REQUIRE(field->velocity(123.0, -45.0, 6.0, c) == meander::FieldStatus::ok);
  CHECK(c.x() == Approx(0.3));
  CHECK(c.y() == Approx(-0.2));
}

TEST_CASE("make_field builds a linear field covering the mission domain") {
  const MissionConfig m = parse(mission_yaml(
      {{"field", "{ kind: linear, u0: 0.1, v0: 0.2, du_dy: 0.05, dv_dx: -0.02, origin: [5, 0] }"}}));
  const auto field = meander::make_field(m.field);
  REQUIRE(dynamic_cast<const meander::LinearField*>(field.get()) != nullptr);
  meander::Vec2 c;
  REQUIRE(field->velocity(7.0, 2.0, 0.0, c) == meander::FieldStatus::ok);
  CHECK(c.x() == Approx(0.1 + 0.05 * 2.0));
  CHECK(c.y() == Approx(0.2 - 0.02 * 2.0));
  CHECK(field->velocity(11.0, 0.0, 0.0, c) == meander::FieldStatus::outside_space);
  CHECK(field->velocity(5.0, -4.5, 0.0, c) == meander::FieldStatus::outside_space);
}

TEST_CASE("make_problem builds the grid, settings, start, goal and departure time") {
  const MissionConfig m = parse(mission_yaml(
      {{"graph", "{ spacing: 0.5, connectivity: 16 }"},
       {"search", "{ algorithm: ZA*TVE, dphi_max_deg: 20, zermelo_steps: 4, stop_at_goal: true }"},
       {"cost", "{ max_substep_length: 0.1, min_substeps: 3, min_ground_speed: 0.01 }"},
       {"robust", "{ start_time_spacing_fraction: 0.1, max_extra_start_times: 2 }"},
       {"mission", "{ start: [1, -3], goal: [9, 3], departure_time: 1.5 }"}}));
  const meander::PlanningProblem p = meander::make_problem(m);
  REQUIRE(p.field != nullptr);
  REQUIRE(p.graph != nullptr);
  CHECK(p.graph->nx() == 21);
  CHECK(p.graph->ny() == 17);
  CHECK(p.graph->spacing() == 0.5);
  CHECK(p.graph->connectivity() == 16);
  CHECK(p.graph->domain().x_max == 10.0);
  CHECK_FALSE(p.graph->has_land());
  CHECK(p.vehicle_speed == 0.5);
  CHECK(p.search.algorithm == meander::Algorithm::zastar_tve);
  CHECK(p.search.dphi_max_rad == Approx(20.0 * meander::kPi / 180.0));
  CHECK(p.search.zermelo_steps == 4);
  CHECK(p.search.stop_at_goal == std::optional<bool>(true));
  CHECK(p.refine.enabled);  // search.refine absent: on
  CHECK_FALSE(meander::make_problem(parse(mission_yaml({{"search", "{ refine: false }"}})))
                  .refine.enabled);
  CHECK(p.cost.max_substep_length == 0.1);
  CHECK(p.cost.min_substeps == 3);
  CHECK(p.cost.min_ground_speed == 0.01);
  CHECK(p.robust.start_time_spacing_fraction == 0.1);
  CHECK(p.robust.max_extra_start_times == 2);
  CHECK(p.start == meander::Vec2(1, -3));
  CHECK(p.goal == meander::Vec2(9, 3));
  CHECK(p.depart_time == 1.5);
  CHECK(p.uncertainty.is_nominal());
}

TEST_CASE("make_problem marks every cell whose centre lies in a forbidden rectangle as land") {
  const MissionConfig m = parse(
      "field: { kind: uniform, u: 0, v: 0 }\nvehicle: { speed: 1 }\n"
      "domain: { x: [0, 10], y: [0, 10] }\n"
      "graph: { spacing: 1, connectivity: 8, forbidden: [{ x: [2.2, 4.8], y: [2.2, 3.8] }, "
      "{ x: [7.2, 9.4], y: [8.2, 9.9] }] }\n"
      "mission: { start: [0, 0], goal: [10, 10] }\n");
  const meander::PlanningProblem p = meander::make_problem(m);
  REQUIRE(p.graph->has_land());
  int land = 0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      // Cell (i, j) has its centre at (i + 0.5, j + 0.5).
      const bool first = i >= 2 && i <= 4 && j >= 2 && j <= 3;
      const bool second = i >= 7 && i <= 8 && j >= 8;
      INFO("cell " << i << ", " << j);
      CHECK(p.graph->land_cell(i, j) == (first || second));
      land += p.graph->land_cell(i, j) ? 1 : 0;
    }
  CHECK(land == 10);
}

TEST_CASE("make_problem builds the uncertainty model from the bounds and interior points") {
  const MissionConfig robust = parse(mission_yaml(
      {{"uncertainty", "{ current: 0.05, speed: 0.05, interior_points: [[0, 0, 0]] }"}}));
  const meander::PlanningProblem p = meander::make_problem(robust);
  CHECK(p.uncertainty.bounds().current_u == 0.05);
  CHECK(p.uncertainty.bounds().current_v == 0.05);
  CHECK(p.uncertainty.bounds().speed == 0.05);
  CHECK(p.uncertainty.sets().size() == 9);  // 8 corners + the nominal interior point

  const MissionConfig speed_only = parse(mission_yaml({{"uncertainty", "{ speed: 0.1 }"}}));
  CHECK(meander::make_problem(speed_only).uncertainty.sets().size() == 2);

  const MissionConfig absolute = parse(mission_yaml(
      {{"uncertainty", "{ current: 0.02, current_mode: absolute, speed: 0.1, speed_mode: absolute }"}}));
  const meander::PlanningProblem q = meander::make_problem(absolute);
  CHECK(q.uncertainty.bounds().current_mode == meander::ErrorMode::absolute);
  CHECK(q.uncertainty.bounds().speed_mode == meander::ErrorMode::absolute);
  CHECK(q.uncertainty.max_speed(0.5) == Approx(0.6));
}

TEST_CASE("make_problem rejects invalid hand-built configurations with std::invalid_argument") {
  MissionConfig m = parse(mission_yaml());
  m.connectivity = 12;
  CHECK_THROWS_AS(meander::make_problem(m), std::invalid_argument);
  m = parse(mission_yaml());
  m.errors.speed = 2.0;
  CHECK_THROWS_AS(meander::make_problem(m), std::invalid_argument);
}

TEST_CASE("the default mission's problem has the paper's eight parameter sets") {
  const MissionConfig m = parse_mission_config(meander::default_mission_yaml(), "<embedded default mission>");
  const meander::PlanningProblem p = meander::make_problem(m);
  CHECK(p.uncertainty.sets().size() == 8);
  CHECK(p.graph->nx() == 101);
  CHECK(p.graph->ny() == 81);
  CHECK(dynamic_cast<const meander::MeanderingJet*>(p.field.get()) != nullptr);
}

// ---------------------------------------------------------------------------------------------
// Sections of the actor runtime: runtime, energy, daemon

TEST_CASE("the runtime section defaults to two threads, one worker per thread and automatic look-ahead") {
  const MissionConfig m = parse(mission_yaml());
  CHECK(m.runtime.threads == 2);
  CHECK(m.runtime.costing_workers == 0);
  CHECK(m.runtime.workers() == 2);
  CHECK(m.runtime.slice_expansions == 32);
  CHECK(m.runtime.lookahead_expansions == -1);
  CHECK(m.runtime.lookahead() == 8);
  const MissionConfig one = parse(mission_yaml({{"runtime", "{ threads: 1 }"}}));
  CHECK(one.runtime.workers() == 1);
  CHECK(one.runtime.lookahead() == 8);  // automatic: the same on any worker count
}

TEST_CASE("every runtime key is parsed") {
  const MissionConfig m = parse(mission_yaml(
      {{"runtime", "{ threads: 4, costing_workers: 3, slice_expansions: 7, lookahead_expansions: 0 }"}}));
  CHECK(m.runtime.threads == 4);
  CHECK(m.runtime.costing_workers == 3);
  CHECK(m.runtime.workers() == 3);
  CHECK(m.runtime.slice_expansions == 7);
  CHECK(m.runtime.lookahead() == 0);
  CHECK(parse(mission_yaml({{"runtime", "{ lookahead_expansions: 9 }"}})).runtime.lookahead() == 9);
}

TEST_CASE("bad runtime values are rejected with their key") {
  require_error(mission_yaml({{"runtime", "{ threads: 0 }"}}), "runtime.threads", "between 1 and 64");
  require_error(mission_yaml({{"runtime", "{ threads: 65 }"}}), "runtime.threads", "between 1 and 64");
  require_error(mission_yaml({{"runtime", "{ threads: 1.5 }"}}), "runtime.threads", "whole number");
  require_error(mission_yaml({{"runtime", "{ threads: two }"}}), "runtime.threads", "must be a number");
  require_error(mission_yaml({{"runtime", "{ costing_workers: -1 }"}}), "runtime.costing_workers",
                "between 0 and 256");
  require_error(mission_yaml({{"runtime", "{ slice_expansions: 0 }"}}), "runtime.slice_expansions",
                "between 1 and 100000");
  require_error(mission_yaml({{"runtime", "{ lookahead_expansions: -2 }"}}),
                "runtime.lookahead_expansions", "between -1 and 1024");
  require_error(mission_yaml({{"runtime", "{ thread: 2 }"}}), "runtime.thread", "did you mean 'threads'");
}

TEST_CASE("without an energy section there is no battery monitoring") {
  const MissionConfig m = parse(mission_yaml());
  CHECK_FALSE(m.energy.enabled);
  CHECK_FALSE(parse(mission_yaml({{"energy", "{}"}})).energy.enabled);
}

TEST_CASE("every energy key is parsed and the fallback is a planar point") {
  const MissionConfig m = parse(mission_yaml(
      {{"energy", "{ hotel_w: 0.5, pump_j_per_dive: 80, dive_depth_m: 50, vertical_speed_mps: 0.2, "
                  "reserve_wh: 20, seconds_per_time_unit: 10000, fallback: { x: 2, y: -1 } }"}}));
  CHECK(m.energy.enabled);
  CHECK(m.energy.model.hotel_w == 0.5);
  CHECK(m.energy.model.pump_j_per_dive == 80.0);
  CHECK(m.energy.model.dive_depth_m == 50.0);
  CHECK(m.energy.model.vertical_speed_mps == 0.2);
  CHECK(m.energy.model.reserve_wh == 20.0);
  CHECK(m.energy.model.seconds_per_time_unit == 10000.0);
  CHECK(m.energy.fallback == meander::Vec2(2, -1));
  // A list works too, and omitted model keys take GliderEnergyModel's defaults.
  const MissionConfig l = parse(mission_yaml({{"energy", "{ fallback: [3, 1] }"}}));
  CHECK(l.energy.fallback == meander::Vec2(3, 1));
  CHECK(l.energy.model.hotel_w == meander::GliderEnergyModel{}.hotel_w);
  CHECK(l.energy.model.reserve_wh == meander::GliderEnergyModel{}.reserve_wh);
  // enabled: false switches monitoring off and needs no fallback.
  CHECK_FALSE(parse(mission_yaml({{"energy", "{ enabled: false, hotel_w: 1 }"}})).energy.enabled);
}

TEST_CASE("bad energy values are rejected with their key") {
  const auto with = [](const std::string& body) { return mission_yaml({{"energy", "{ fallback: [2, 1], " + body + " }"}}); };
  require_error(with("hotel_w: -1"), "energy.hotel_w", "must be >= 0");
  require_error(with("pump_j_per_dive: -0.1"), "energy.pump_j_per_dive", "must be >= 0");
  require_error(with("dive_depth_m: 0"), "energy.dive_depth_m", "must be > 0");
  require_error(with("vertical_speed_mps: -1"), "energy.vertical_speed_mps", "must be > 0");
  require_error(with("reserve_wh: -5"), "energy.reserve_wh", "must be >= 0");
  require_error(with("seconds_per_time_unit: 0"), "energy.seconds_per_time_unit", "must be > 0");
  require_error(with("hotel_w: .nan"), "energy.hotel_w", "finite");
  require_error(with("hotel_w: \"1\""), "energy.hotel_w", "quoted");
  require_error(with("enabled: maybe"), "energy.enabled", "true or false");
  require_error(with("hotel: 1"), "energy.hotel", "did you mean 'hotel_w'");
  require_error(mission_yaml({{"energy", "{ hotel_w: 1 }"}}), "energy.fallback", "required key is missing");
  require_error(mission_yaml({{"energy", "{ fallback: { x: 20, y: 0 } }"}}), "energy.fallback",
                "outside the domain");
  require_error(mission_yaml({{"energy", "{ fallback: { x: 2 } }"}}), "energy.fallback.y",
                "required key is missing");
  require_error(mission_yaml({{"energy", "{ fallback: { lon: 2, lat: 1 } }"}}), "energy.fallback.lon",
                "unknown key");
  require_error(mission_yaml({{"energy", "{ fallback: [5, 0] }"},
                              {"graph", "{ spacing: 0.5, forbidden: [{ x: [4, 6], y: [-1, 1] }] }"}}),
                "energy.fallback", "land rectangle graph.forbidden[0]");
}

TEST_CASE("a daemon section is accepted by the mission parser and left to the daemon") {
  const MissionConfig m =
      parse(mission_yaml({{"daemon", "{ forecast_dir: /tmp/in, anything: [1, 2], nested: { a: 1 } }"}}));
  CHECK(m.goal == meander::Vec2(9, 3));
  require_error(mission_yaml({{"deamon", "{}"}}), "deamon", "did you mean 'daemon'");
}

TEST_CASE("docs/config.md documents the runtime, energy and daemon sections") {
  const std::string text = read_text(source_root() / "docs" / "config.md");
  for (const char* key :
       {"runtime.threads", "runtime.costing_workers", "runtime.slice_expansions",
        "runtime.lookahead_expansions", "energy.enabled", "energy.hotel_w", "energy.pump_j_per_dive",
        "energy.dive_depth_m", "energy.vertical_speed_mps", "energy.reserve_wh",
        "energy.seconds_per_time_unit", "energy.fallback", "daemon"}) {
    INFO(key);
    CHECK(text.find(std::string("`") + key + "`") != std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Forecast snapshots for a mission under way

TEST_CASE("an analytic snapshot gives make_problem's problem on a new field") {
  const MissionConfig m = parse(mission_yaml(
      {{"field", "{ kind: meandering_jet }"},
       {"graph", "{ spacing: 0.5, forbidden: [{ x: [4, 5], y: [-1, 1] }] }"}}));
  meander::FieldConfig f;
  f.kind = meander::FieldConfig::Kind::uniform;
  f.velocity = meander::Vec2(0.2, -0.1);
  const meander::ForecastSnapshot s = meander::make_forecast_snapshot(m, f, "storm");
  CHECK(s.id.label == "storm");
  CHECK(s.id.files.empty());
  CHECK(std::isnan(s.id.run_unix_s));
  CHECK(std::isnan(s.id.coverage_begin_unix_s));
  REQUIRE(s.field != nullptr);
  REQUIRE(s.graph != nullptr);
  CHECK(s.dive_profiles.empty());
  meander::Vec2 c;
  REQUIRE(s.field->velocity(1.0, 1.0, 0.0, c) == meander::FieldStatus::ok);
  CHECK(c == meander::Vec2(0.2, -0.1));
  CHECK(s.graph->has_land());
  CHECK(meander::make_forecast_snapshot(m, f).id.label == "uniform");

  const meander::PlanningProblem want = meander::make_problem(m);
  const meander::PlanningProblem own = meander::make_problem(m, meander::make_forecast_snapshot(m, m.field));
  CHECK(own.start == want.start);
  CHECK(own.goal == want.goal);
  CHECK(own.vehicle_speed == want.vehicle_speed);
  CHECK(own.search.algorithm == want.search.algorithm);
  CHECK(own.graph->nx() == want.graph->nx());
  CHECK(own.graph->has_land() == want.graph->has_land());
  const meander::SearchResult a = meander::run_search(want), b = meander::run_search(own);
  REQUIRE(a.status == meander::SearchStatus::found);
  CHECK(a.arrival.lo == b.arrival.lo);
  CHECK(a.arrival.hi == b.arrival.hi);
  CHECK(a.path.size() == b.path.size());
}

TEST_CASE("an analytic linear snapshot is bounded by the mission domain") {
  const MissionConfig m = parse(mission_yaml());
  meander::FieldConfig f;
  f.kind = meander::FieldConfig::Kind::linear;
  f.velocity = meander::Vec2(0.1, 0.0);
  const meander::ForecastSnapshot s = meander::make_forecast_snapshot(m, f);
  meander::Vec2 c;
  CHECK(s.field->velocity(5.0, 0.0, 0.0, c) == meander::FieldStatus::ok);
  CHECK(s.field->velocity(11.0, 0.0, 0.0, c) == meander::FieldStatus::outside_space);
}

TEST_CASE("a forecast kind or a planar mission given files is not a snapshot") {
  const MissionConfig m = parse(mission_yaml());
  meander::FieldConfig f;
  f.kind = meander::FieldConfig::Kind::forecast;
  try {
    meander::make_forecast_snapshot(m, f);
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "field.kind");
  }
  CHECK_THROWS_AS(meander::make_forecast_snapshot(m, std::vector<std::string>{"a.nc"}, 0.0),
                  std::invalid_argument);
}

namespace {

constexpr double kJune1 = 1717200000.0;  // 2024-06-01T00:00:00Z

/// A small HYCOM-layout forecast over [-74, -73] x [39, 40] with `ntimes` hourly times from
/// 2024-06-01T00Z + start_h, a uniform current `u_mps` east, and land west of -73.8.
void write_forecast(const fs::path& p, int ntimes, double start_h, double u_mps,
                    const std::string& run_time = "") {
  meander::SyntheticForecastSpec s;
  s.layout = meander::SyntheticForecastSpec::Layout::hycom;
  s.lon0_deg = -74.0;
  s.lon1_deg = -73.0;
  s.lat0_deg = 39.0;
  s.lat1_deg = 40.0;
  s.nlon = 21;
  s.nlat = 21;
  s.depths_m = {0.0, 10.0};
  s.ntimes = ntimes;
  s.start_hours = (kJune1 - 946684800.0) / 3600.0 + start_h;
  s.velocity_mps = [u_mps](double, double, double, double) { return std::pair<double, double>{u_mps, 0.0}; };
  s.is_land = [](double lon, double) { return lon < -73.8; };
  s.run_time = run_time;
  meander::write_synthetic_forecast(p.string(), s);
}

std::string geo_mission(const fs::path& nc, const std::string& extra = "") {
  return "field: { kind: forecast, files: [" + nc.string() + "] }\n"
         "vehicle: { speed: 0.3 }\n"
         "domain: { lon: [-73.95, -73.05], lat: [39.2, 39.8] }\n"
         "graph: { spacing: 2000, connectivity: 16 }\n"
         "search: { algorithm: A*TVE }\n"
         "mission: { start: { lon: -73.6, lat: 39.5 }, goal: { lon: -73.3, lat: 39.5 }, "
         "departure_time: \"2024-06-01T02:00:00Z\" }\n" +
         extra;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a file snapshot keeps the mission's time origin and needs the vehicle's time covered") {
  TempDir dir;
  const fs::path first = dir.path() / "first.nc", later = dir.path() / "later.nc";
  write_forecast(first, 24, 0.0, 0.1);   // 00Z .. 23Z
  write_forecast(later, 24, 10.0, 0.2, "2024-06-01 10:00:00");  // 10Z .. 09Z next day: no longer covers 02Z
  const MissionConfig m = parse_mission_config(geo_mission(first), (dir.path() / "m.yaml").string());

  // At the vehicle's time 10 h after the 02Z departure (12Z) the later run covers it.
  const double t_s = 10.0 * 3600.0;
  const meander::ForecastSnapshot s = meander::make_forecast_snapshot(m, {later.string()}, t_s, "run 2");
  CHECK(s.id.label == "run 2");
  // The snapshot's identity: unversioned until the runtime accepts it, the file it came from,
  // the run's issue time (HYCOM tau:time_origin) and the slices kept (from the one before 12Z).
  CHECK(s.id.version == 0);
  CHECK(s.id.files == std::vector<std::string>{later.string()});
  CHECK(s.id.run_unix_s == Approx(kJune1 + 10.0 * 3600.0));
  CHECK(s.id.coverage_begin_unix_s == Approx(kJune1 + 11.0 * 3600.0));
  CHECK(s.id.coverage_end_unix_s == Approx(kJune1 + 33.0 * 3600.0));
  REQUIRE(s.field != nullptr);
  REQUIRE(s.graph != nullptr);
  CHECK(s.graph->has_land());
  meander::Vec2 c;
  // Planning time t_s is 12Z: inside the later run, with its 0.2 m/s.
  REQUIRE(s.field->velocity(m.goal.x(), m.goal.y(), t_s, c) == meander::FieldStatus::ok);
  CHECK(c.x() == Approx(0.2).margin(1e-3));
  // Planning time 0 (02Z) is before the later run: the epoch did not move to its first time.
  CHECK(s.field->velocity(m.goal.x(), m.goal.y(), 0.0, c) == meander::FieldStatus::outside_time);
  CHECK(meander::make_forecast_snapshot(m, {later.string()}, t_s).id.label == later.string());

  // The same run at the departure does not cover the vehicle's time 02Z: a ConfigError naming
  // the file.
  const std::string e = error_of([&] { meander::make_forecast_snapshot(m, {later.string()}, 0.0); });
  INFO(e);
  CHECK(e.rfind(later.string() + ": ", 0) == 0);
  CHECK(e.find("does not cover the vehicle's time 2024-06-01T02:00:00Z") != std::string::npos);
}

TEST_CASE("a corrupt or missing forecast file is a ForecastError naming the file") {
  TempDir dir;
  const fs::path good = dir.path() / "good.nc";
  write_forecast(good, 24, 0.0, 0.1);
  const MissionConfig m = parse_mission_config(geo_mission(good), (dir.path() / "m.yaml").string());
  const std::string bad = dir.write("bad.nc", "this is not netCDF\n");
  try {
    meander::make_forecast_snapshot(m, {bad}, 0.0);
    FAIL("expected a ForecastError");
  } catch (const meander::ForecastError& e) {
    CHECK(e.file() == bad);
    CHECK(std::string(e.what()).rfind(bad + ": ", 0) == 0);
  }
  const std::string missing = (dir.path() / "missing.nc").string();
  CHECK_THROWS_AS(meander::make_forecast_snapshot(m, {missing}, 0.0), meander::ForecastError);
  // make_problem's behaviour is unchanged: errors about the mission's own forecast name the
  // mission file and key.
  const MissionConfig late =
      parse_mission_config(geo_mission(good).replace(geo_mission(good).find("02:00:00Z"), 9, "23:30:00Z"),
                           (dir.path() / "late.yaml").string());
  const std::string e = error_of([&] { meander::make_problem(late); });
  CHECK(e.find("late.yaml: mission.departure_time: ") != std::string::npos);
}

TEST_CASE("a snapshot checks the goal and the energy fallback against the forecast's land") {
  TempDir dir;
  const fs::path nc = dir.path() / "f.nc";
  write_forecast(nc, 24, 0.0, 0.1);
  // The forecast has land west of -73.8: a fallback at -73.4 is in water, one at -73.9 on land.
  const MissionConfig ok = parse_mission_config(
      geo_mission(nc, "energy: { fallback: { lon: -73.4, lat: 39.6 } }\n"), (dir.path() / "a.yaml").string());
  CHECK(ok.energy.enabled);
  CHECK_NOTHROW(meander::make_forecast_snapshot(ok, {nc.string()}, 0.0));
  const MissionConfig on_land = parse_mission_config(
      geo_mission(nc, "energy: { fallback: { lon: -73.9, lat: 39.6 } }\n"), (dir.path() / "b.yaml").string());
  const std::string e = error_of([&] { meander::make_forecast_snapshot(on_land, {nc.string()}, 0.0); });
  INFO(e);
  CHECK(e.rfind(nc.string() + ": energy.fallback: lies on land", 0) == 0);
}

TEST_CASE("a geographic mission's energy section takes {lon, lat} and seconds") {
  TempDir dir;
  const fs::path nc = dir.path() / "f.nc";
  write_forecast(nc, 24, 0.0, 0.1);
  const std::string file = (dir.path() / "m.yaml").string();
  const MissionConfig m = parse_mission_config(geo_mission(nc, "energy: { fallback: { lon: -73.5, lat: 39.4 } }\n"), file);
  CHECK(m.energy.fallback_lonlat == meander::Vec2(-73.5, 39.4));
  double x, y;
  m.geo.mapping->to_planar(-73.5, 39.4, x, y);
  CHECK(m.energy.fallback.x() == Approx(x));
  CHECK(m.energy.fallback.y() == Approx(y));
  auto fails = [&](const std::string& energy, const std::string& key, const std::string& reason) {
    try {
      parse_mission_config(geo_mission(nc, "energy: " + energy + "\n"), file);
      FAIL("expected a ConfigError for " << energy);
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(e.key() == key);
      CHECK(std::string(e.what()).find(reason) != std::string::npos);
    }
  };
  fails("{ seconds_per_time_unit: 10, fallback: { lon: -73.5, lat: 39.4 } }", "energy.seconds_per_time_unit",
        "must be 1 in a geographic mission");
  fails("{ fallback: { x: 1, y: 2 } }", "energy.fallback.x", "unknown key");
  fails("{ fallback: { lon: -70, lat: 39.4 } }", "energy.fallback", "outside the domain");
}

TEST_CASE("the example configuration shows the runtime defaults and leaves energy off") {
  const MissionConfig example = parse_mission_config(meander::example_config_yaml(), "<example>");
  const meander::RuntimeConfig defaults;
  CHECK(example.runtime.threads == defaults.threads);
  CHECK(example.runtime.costing_workers == defaults.costing_workers);
  CHECK(example.runtime.slice_expansions == defaults.slice_expansions);
  CHECK(example.runtime.lookahead_expansions == defaults.lookahead_expansions);
  CHECK_FALSE(example.energy.enabled);
  const std::string& text = meander::example_config_yaml();
  for (const char* leaf : {"threads", "costing_workers", "slice_expansions", "lookahead_expansions",
                           "hotel_w", "pump_j_per_dive", "dive_depth_m", "vertical_speed_mps",
                           "reserve_wh", "seconds_per_time_unit", "fallback", "daemon"}) {
    INFO(leaf);
    CHECK(text.find(leaf) != std::string::npos);
  }
}

// --- field sources and merged sub-documents ----------------------------------------------------

TEST_CASE("every field kind's YAML name round-trips through the registry") {
  using K = meander::FieldConfig::Kind;
  for (K k : {K::meandering_jet, K::uniform, K::linear, K::forecast}) {
    INFO(meander::to_string(k));
    CHECK(meander::field_kind_from_string(meander::to_string(k)) == k);
  }
  CHECK(std::string(meander::to_string(K::linear)) == "linear");
  CHECK_FALSE(meander::field_kind_from_string("jet").has_value());
  CHECK_FALSE(meander::field_kind_from_string("").has_value());
  // The parser lists the registered kinds.
  require_error(mission_yaml({{"field", "{ kind: swirl }"}}), "field.kind",
                "unknown field kind 'swirl' (valid kinds: meandering_jet, uniform, linear, forecast)");
  // make_field builds every analytic kind and refuses the one that needs its mission.
  meander::FieldConfig f;
  for (K k : {K::meandering_jet, K::uniform, K::linear}) {
    f.kind = k;
    f.bounds = meander::Rect{0.0, 1.0, 0.0, 1.0};
    CHECK(meander::make_field(f) != nullptr);
  }
  f.kind = K::forecast;
  CHECK_THROWS_WITH(meander::make_field(f), "make_field: a forecast field needs its mission (make_problem)");
}

TEST_CASE("an analytic forecast file is read on its own nodes, not glued to mission text") {
  TempDir dir;
  const MissionConfig m = parse(mission_yaml());
  // A flow-style document could not take the mission's sections appended as text.
  const meander::FieldConfig f =
      meander::load_analytic_forecast(dir.write("a.field.yaml", "{field: {kind: uniform, u: 0.3, v: -0.1}}"), m);
  CHECK(f.kind == meander::FieldConfig::Kind::uniform);
  CHECK(f.velocity.x() == 0.3);
  const meander::FieldConfig lin =
      meander::load_analytic_forecast(dir.write("b.field.yaml", "field: {kind: linear, du_dx: 0.1}\n"), m);
  CHECK(lin.bounds.x_min == m.domain.x_min);
  CHECK(lin.bounds.y_max == m.domain.y_max);
  const std::string c = dir.write("c.field.yaml", "field:\n  kind: linear\n  origin: [1]\n");
  CHECK_THROWS_WITH(meander::load_analytic_forecast(c, m),
                    c + ": field.origin: must be a list [x, y] of 2 numbers (got 1 elements) (line 3)");
}

TEST_CASE("a scenario's mission override is merged as YAML nodes and read as written") {
  TempDir dir;
  const std::string mission = dir.write("m.yaml", mission_yaml());
  const std::string tail =
      "simulation: { step: 0.1, end_time: 20 }\n"
      "timeline:\n  - { at: 0, forecast: mission }\n";
  const meander::ScenarioConfig s = meander::load_scenario_config(
      dir.write("s.yaml", "mission: { file: m.yaml, override: { vehicle: { speed: 0.25 } } }\n" + tail));
  CHECK(s.mission.vehicle_speed == 0.25);
  CHECK(s.mission.field.kind == meander::FieldConfig::Kind::uniform);
  // A quoted number stays quoted text (it was re-emitted as a plain number before).
  const std::string bad = dir.write("bad.yaml", "mission: { file: m.yaml, override: { vehicle: { speed: \"0.25\" } } }\n" + tail);
  CHECK_THROWS_WITH(meander::load_scenario_config(bad),
                    bad + ": mission.override.vehicle.speed: must be a number, not the quoted text '0.25' (line 1)");
}

TEST_CASE("cost.max_hold and cost.hold_step are read and checked") {
  const MissionConfig m = parse(mission_yaml({{"cost", "{ max_hold: 3600, hold_step: 600 }"}}));
  CHECK(m.cost.max_hold == 3600.0);
  CHECK(m.cost.hold_step == 600.0);
  CHECK(parse(mission_yaml({})).cost.max_hold == 0.0);
  require_error(mission_yaml({{"cost", "{ max_hold: 3600 }"}}), "cost.hold_step",
                "is required when max_hold > 0");
  require_error(mission_yaml({{"cost", "{ max_hold: -1 }"}}), "cost.max_hold", "must be >= 0");
  require_error(mission_yaml({{"cost", "{ max_hold: 3600, hold_step: 0 }"}}), "cost.hold_step",
                "must be > 0");
  require_error(mission_yaml({{"cost", "{ max_hold: 3600, hold_step: 10 }"}}), "cost.hold_step",
                "more than 64 holds");
  require_error(mission_yaml({{"cost", "{ max_hold: soon, hold_step: 10 }"}}), "cost.max_hold", "");
}

// ---------------------------------------------------------------------------------------------
// Issue 10: plausible ranges, coverage messages, the surface layer, YAML line numbers.

namespace {

/// A geographic mission (parsed only: the file is not read) with `changes` replacing its lines
/// as mission_yaml does.
std::string geo_yaml(const Changes& changes) {
  Changes sections{
      {"field", "{ kind: forecast, files: [f.nc] }"},
      {"vehicle", "{ speed: 0.3 }"},
      {"domain", "{ lon: [-73.95, -73.05], lat: [39.2, 39.8] }"},
      {"graph", "{ spacing: 2000 }"},
      {"mission", "{ start: { lon: -73.6, lat: 39.5 }, goal: { lon: -73.3, lat: 39.5 }, "
                  "departure_time: \"2024-06-01T02:00:00Z\" }"},
  };
  return with_changes(std::move(sections), changes);
}

}  // namespace

TEST_CASE("a geographic mission refuses a glider speed given in cm/s and says so") {
  require_error(geo_yaml({{"vehicle", "{ speed: 30 }"}}), "vehicle.speed",
                "30 m/s is no glider speed (gliders fly 0.1-1.5 m/s");
  require_error(geo_yaml({{"vehicle", "{ speed: 30 }"}}), "vehicle.speed", "; 0.3 m/s, given in cm/s?");
  require_error(geo_yaml({{"vehicle", "{ speed: 300 }"}}), "vehicle.speed", "0.3 m/s, given in mm/s?");
  require_error(geo_yaml({{"vehicle", "{ speed: 0.005 }"}}), "vehicle.speed",
                "vehicle.allow_unusual_speed: true accepts it");
  // The unusual vehicle, said so; and the dimensionless jet keeps any speed.
  CHECK(parse(geo_yaml({{"vehicle", "{ speed: 4, allow_unusual_speed: true }"}})).vehicle_speed == 4.0);
  CHECK(parse(mission_yaml({{"vehicle", "{ speed: 30 }"}})).vehicle_speed == 30.0);
  require_error(geo_yaml({{"vehicle", "{ speed: 0.3, allow_unusual_speed: yes please }"}}),
                "vehicle.allow_unusual_speed", "must be true or false");
}

TEST_CASE("a relative uncertainty above 1 is taken for a percentage") {
  require_error(mission_yaml({{"uncertainty", "{ current: 20 }"}}), "uncertainty.current",
                "20 is relative (a fraction of the local current, current_mode relative): 0.2 for 20 %?");
  require_error(geo_yaml({{"uncertainty", "{ current_v: 5 }"}}), "uncertainty.current_v", "0.05 for 5 %?");
  require_error(mission_yaml({{"uncertainty", "{ speed: 5 }"}}), "uncertainty.speed", "0.05 for 5 %?");
  // Absolute bounds in m/s (geographic) and sigma multiples have their own ceilings.
  require_error(geo_yaml({{"uncertainty", "{ current: 20, current_mode: absolute }"}}),
                "uncertainty.current", "20 m/s is no current error");
  CHECK(parse(mission_yaml({{"uncertainty", "{ current: 20, current_mode: absolute }"}})).errors.current_u == 20.0);
  // What was meant, and the explicit outlier.
  CHECK(parse(mission_yaml({{"uncertainty", "{ current: 0.2 }"}})).errors.current_u == 0.2);
  CHECK(parse(mission_yaml({{"uncertainty", "{ current: 1.5, allow_unusual: true }"}})).errors.current_u == 1.5);
}

TEST_CASE("a geographic spacing, hold or energy figure in the wrong unit is refused with a guess") {
  require_error(geo_yaml({{"graph", "{ spacing: 2 }"}}), "graph.spacing", "2000 m, given in km?");
  require_error(geo_yaml({{"graph", "{ spacing: 0.02 }"}}), "graph.spacing", "about 2 km: given in degrees?");
  CHECK(parse(geo_yaml({{"graph", "{ spacing: 5, allow_unusual_spacing: true }"}})).spacing == 5.0);
  CHECK(parse(mission_yaml({{"graph", "{ spacing: 0.5 }"}})).spacing == 0.5);  // planar: units are the frame's
  require_error(geo_yaml({{"cost", "{ max_hold: 6, hold_step: 1 }"}}), "cost.max_hold", "21600 s for 6 h");
  CHECK(parse(geo_yaml({{"cost", "{ max_hold: 3600, hold_step: 600 }"}})).cost.hold_step == 600.0);
  require_error(geo_yaml({{"energy", "{ hotel_w: 750, fallback: { lon: -73.5, lat: 39.5 } }"}}),
                "energy.hotel_w", "0.75 W, given in mW?");
  require_error(geo_yaml({{"energy", "{ vertical_speed_mps: 15, fallback: { lon: -73.5, lat: 39.5 } }"}}),
                "energy.vertical_speed_mps", "0.15 m/s, given in cm/s?");
  CHECK(parse(geo_yaml({{"energy", "{ hotel_w: 75, allow_unusual: true, fallback: { lon: -73.5, lat: 39.5 } }"}}))
            .energy.model.hotel_w == 75.0);
}

TEST_CASE("field.surface_layer_m and field.hold_limit_h are read and checked") {
  const MissionConfig d = parse(geo_yaml({}));
  CHECK(d.field.forecast.surface_layer_m == 3.0);
  CHECK(d.field.forecast.hold_limit_h == 24.0);
  const MissionConfig m = parse(geo_yaml(
      {{"field", "{ kind: forecast, files: [f.nc], surface_layer_m: 5, hold_last_slice: true, hold_limit_h: 48 }"}}));
  CHECK(m.field.forecast.surface_layer_m == 5.0);
  CHECK(m.field.forecast.hold_limit_h == 48.0);
  require_error(geo_yaml({{"field", "{ kind: forecast, files: [f.nc], surface_layer_m: -1 }"}}),
                "field.surface_layer_m", "must be between 0 and 50 m");
  require_error(geo_yaml({{"field", "{ kind: forecast, files: [f.nc], hold_limit_h: 48 }"}}),
                "field.hold_limit_h", "only means something with field.hold_last_slice: true");
  require_error(geo_yaml({{"field", "{ kind: forecast, files: [f.nc], dive_profiles: [[-100, 0]] }"}}),
                "field.dive_profiles[0]", "depths are metres positive down: [0, 100]?");
}

TEST_CASE("a departure after the forecast names the file's true coverage and the time needed") {
  TempDir dir;
  const fs::path nc = dir.path() / "f.nc";
  write_forecast(nc, 24, 0.0, 0.1);  // 2024-06-01T00Z .. 23Z
  auto plan_error = [&](const std::string& field_extra, const std::string& departure) {
    std::string text = geo_mission(nc);
    text.replace(text.find("] }"), 3, "]" + field_extra + " }");
    text.replace(text.find("2024-06-01T02:00:00Z"), 20, departure);
    const MissionConfig m = parse_mission_config(text, (dir.path() / "m.yaml").string());
    return error_of([&] { meander::make_problem(m); });
  };
  // A month late: the file's span, not the one slice the time window kept.
  std::string e = plan_error("", "2024-07-01T23:00:00Z");
  INFO(e);
  CHECK(e.find("m.yaml: mission.departure_time: 2024-07-01T23:00:00Z is outside the forecast's times, "
               "720.0 h after its last time 2024-06-01T23:00:00Z") != std::string::npos);
  CHECK(e.find("covers [2024-06-01T00:00:00Z, 2024-06-01T23:00:00Z]") != std::string::npos);
  CHECK(e.find("but only up to field.hold_limit_h = 24 h") != std::string::npos);
  // Following the hint is refused too, past the limit...
  e = plan_error(", hold_last_slice: true", "2024-07-01T23:00:00Z");
  CHECK(e.find("field.hold_last_slice holds a slice at most field.hold_limit_h = 24 h") != std::string::npos);
  // ...and allowed within it, or with the limit raised on purpose.
  CHECK(plan_error(", hold_last_slice: true", "2024-06-02T05:00:00Z") == "");
  CHECK(plan_error(", hold_last_slice: true, hold_limit_h: 1000", "2024-07-01T23:00:00Z") == "");
  // Before the forecast.
  e = plan_error("", "2024-05-31T21:00:00Z");
  CHECK(e.find("3.0 h before its first time 2024-06-01T00:00:00Z") != std::string::npos);
}

TEST_CASE("a surface band on a first level deeper than field.surface_layer_m names that key") {
  TempDir dir;
  const fs::path nc = dir.path() / "med.nc";
  meander::SyntheticForecastSpec s;
  s.lon0_deg = -74.0;
  s.lon1_deg = -73.0;
  s.lat0_deg = 39.0;
  s.lat1_deg = 40.0;
  s.nlon = 11;
  s.nlat = 11;
  s.depths_m = {4.5, 10.0, 50.0, 150.0};
  s.ntimes = 24;
  s.start_hours = (kJune1 - 946684800.0) / 3600.0;
  s.velocity_mps = [](double, double, double, double) { return std::pair<double, double>{0.1, 0.0}; };
  meander::write_synthetic_forecast(nc.string(), s);
  auto plan_error = [&](const std::string& field_extra) {
    std::string text = geo_mission(nc);
    text.replace(text.find("] }"), 3, "], dive_profiles: [[0, 100]]" + field_extra + " }");
    const MissionConfig m = parse_mission_config(text, (dir.path() / "m.yaml").string());
    return error_of([&] { meander::make_problem(m); });
  };
  const std::string e = plan_error("");
  INFO(e);
  CHECK(e.find("m.yaml: field.dive_profiles[0]: starts at 0 m, above the forecast's first depth level "
               "4.5 m, which is deeper than field.surface_layer_m (3 m)") != std::string::npos);
  CHECK(plan_error(", surface_layer_m: 5") == "");
}

TEST_CASE("a YAML syntax error of an unclosed bracket points at the bracket's line") {
  const std::string text =
      "field: { kind: uniform, u: 0.1, v: 0 }  # a comment with [ and {\n"
      "vehicle: { speed: 0.5\n"
      "domain: { x: [0, 10], y: [-4, 4] }\n"
      "graph: { spacing: 0.5 }\n"
      "mission: { start: [1, -3], goal: [9, 3] }\n";
  const ConfigError e = config_error(text);
  INFO(e.what());
  CHECK(std::string(e.what()).find("YAML syntax error at line 2, column 10: end of map flow not found: "
                                   "the '{' opened here is never closed (the parser gave up at line 3") !=
        std::string::npos);
  const ConfigError l = config_error("field: { kind: uniform, u: 0.1, v: 0 }\nvehicle:\n  speed: [0.5\n"
                                     "domain: { x: [0, 10], y: [-4, 4] }\n");
  CHECK(std::string(l.what()).find("at line 3, column 10: end of sequence flow not found") != std::string::npos);
  // A bracket inside quoted text is no bracket.
  const ConfigError q = config_error("field: { kind: uniform, u: 0.1, v: \"[\" }\nvehicle: [0.5\ngraph: 1\n");
  CHECK(std::string(q.what()).find("at line 2, column 10") != std::string::npos);
}

TEST_CASE("outputs.moos_grid is utm by default, read, and checked against the mission") {
  // A geographic mission (the forecast file is not read while parsing).
  const Changes geo{{"field", "{ kind: forecast, files: [f.nc] }"},
                    {"domain", "{ lon: [-74.5, -72.9], lat: [38.8, 39.8] }"},
                    {"graph", "{ spacing: 2000, connectivity: 16 }"},
                    {"mission", "{ start: { lon: -74.15, lat: 39.45 }, goal: { lon: -73.35, lat: 39.30 }, "
                                "departure_time: \"2024-06-01T06:00:00Z\" }"}};
  CHECK(parse(mission_yaml(geo)).outputs.moos_grid == meander::MoosGrid::utm);
  CHECK(parse(mission_yaml({})).outputs.moos_grid == meander::MoosGrid::utm);  // planar: unused
  Changes tangent = geo;
  tangent.emplace_back("outputs", "{ moos_grid: tangent }");
  CHECK(parse(mission_yaml(tangent)).outputs.moos_grid == meander::MoosGrid::tangent);
  require_error(mission_yaml({{"outputs", "{ moos_grid: UTM }"}}), "outputs.moos_grid",
                "must be utm or tangent (got 'UTM') (line 6)");
  require_error(mission_yaml({{"outputs", "{ moos_grid: [utm] }"}}), "outputs.moos_grid", "");
  // A box too wide for one UTM zone (-80 lies 11 degrees from zone 19's central meridian at
  // the equator), and one beyond UTM's 84 N: utm, even by default, names the key; tangent is
  // accepted.
  Changes wide{{"field", "{ kind: forecast, files: [f.nc] }"},
               {"domain", "{ lon: [-80, -60], lat: [0, 2] }"},
               {"graph", "{ spacing: 20000, connectivity: 16 }"},
               {"mission", "{ start: { lon: -75, lat: 1 }, goal: { lon: -65, lat: 1 }, "
                           "departure_time: \"2024-06-01T06:00:00Z\" }"}};
  require_error(mission_yaml(wide), "outputs.moos_grid",
                "utm (the default): MOOS-IvP's UTM grid cannot hold this mission (MOOS UTM grid (zone 19N): point");
  wide.emplace_back("outputs", "{ moos_grid: tangent }");
  CHECK(parse(mission_yaml(wide)).outputs.moos_grid == meander::MoosGrid::tangent);
  const Changes polar{{"field", "{ kind: forecast, files: [f.nc] }"},
                      {"domain", "{ lon: [10, 12], lat: [84.2, 84.8] }"},
                      {"graph", "{ spacing: 2000, connectivity: 16 }"},
                      {"mission", "{ start: { lon: 10.5, lat: 84.5 }, goal: { lon: 11.5, lat: 84.5 }, "
                                  "departure_time: \"2024-06-01T06:00:00Z\" }"},
                      {"outputs", "{ moos_grid: utm }"}};
  require_error(mission_yaml(polar), "outputs.moos_grid", "must be finite with lat in [-80, 84]");
}
