// The scenario file format of `meander scenario` (see scenario_config.hpp, docs/scenarios.md).
//
// The mission inside a scenario is read by the mission parser itself (load_mission_config, and
// parse_mission_node for merged documents): `mission.override` is merged node by node over the
// mission file's YAML and the merged document parsed (never re-emitted as text), and an
// analytic forecast is the mission with its `field` replaced. Errors from those parses are
// mapped back to the scenario's own keys and lines.

#include "config/problem_builder.hpp"
#include "config/number_text.hpp"
#include "config/scenario_config.hpp"

#include "config/field_sources.hpp"
#include "config/mission_yaml.hpp"
#include "config/yaml_reader.hpp"

#include "domain/glider_sim.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <utility>

namespace meander {

const char* to_string(ScenarioEvent::Kind k) noexcept {
  switch (k) {
    case ScenarioEvent::Kind::forecast: return "forecast";
    case ScenarioEvent::Kind::position: return "position";
    case ScenarioEvent::Kind::battery: return "battery";
    case ScenarioEvent::Kind::goal: return "goal";
  }
  return "?";
}

template <>
std::optional<ScenarioEvent::Kind> from_string<ScenarioEvent::Kind>(std::string_view text) noexcept {
  constexpr ScenarioEvent::Kind all[] = {ScenarioEvent::Kind::forecast, ScenarioEvent::Kind::position,
                                         ScenarioEvent::Kind::battery, ScenarioEvent::Kind::goal};
  return find_by_name(all, text);
}

namespace {

using namespace yaml;  // Reader, describe, join, child_key, ... (config/yaml_reader.hpp)


namespace fs = std::filesystem;

using config_text::format_number;




int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.is_null() || m.line < 0 ? 0 : m.line + 1;
}

/// The reason of a ConfigError without its "<file>: <key>: " prefix and "(line N)" suffix (the
/// line of a merged, partly cloned document means nothing to the operator).
std::string bare_reason(const ConfigError& e) {
  std::string s = e.what();
  const std::size_t prefix = e.file().size() + 2 + (e.key().empty() ? 0 : e.key().size() + 2);
  s = prefix <= s.size() ? s.substr(prefix) : s;
  static const std::regex line_suffix(" \\(line [0-9]+\\)$");
  return std::regex_replace(s, line_suffix, "");
}

/// The node at a dotted key ("graph.forbidden[0].x") below `root`, or the deepest ancestor that
/// exists; `exact` says which.
YAML::Node find_path(const YAML::Node& root, const std::string& dotted, bool& exact) {
  exact = false;
  YAML::Node cur = root;
  if (!cur.IsDefined() || dotted.empty()) return cur;
  std::size_t pos = 0;
  while (pos < dotted.size()) {
    std::size_t end = dotted.find_first_of(".[", pos);
    std::string name = dotted.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (!name.empty()) {
      if (!cur.IsMap()) return cur;
      const YAML::Node& c = cur;
      const YAML::Node next = c[name];
      if (!next.IsDefined()) return cur;
      cur.reset(next);  // rebinds; `cur = next` would overwrite the node in the document
    }
    if (end == std::string::npos) break;
    if (dotted[end] == '[') {
      const std::size_t close = dotted.find(']', end);
      if (close == std::string::npos) return cur;
      const std::size_t i = std::stoul(dotted.substr(end + 1, close - end - 1));
      if (!cur.IsSequence() || i >= cur.size()) return cur;
      const YAML::Node item = cur[i];
      cur.reset(item);
      pos = close + 1;
      if (pos < dotted.size() && dotted[pos] == '.') ++pos;
    } else {
      pos = end + 1;
    }
  }
  exact = true;
  return cur;
}

/// `over` merged into a copy of `base`: maps key by key (recursively), anything else replaced.
/// A `field` map whose `kind` differs from the base's replaces the base's field whole.
YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsMap() || !base.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& entry : over) {
    const std::string k = entry.first.Scalar();
    const YAML::Node& b = base;
    const YAML::Node bv = b[k];
    bool replace = !bv.IsDefined() || !bv.IsMap() || !entry.second.IsMap();
    if (!replace && k == "field" && entry.second["kind"].IsDefined() && bv["kind"].IsDefined() &&
        entry.second["kind"].Scalar() != bv["kind"].Scalar())
      replace = true;
    out[k] = replace ? YAML::Clone(entry.second) : merge(bv, entry.second);
  }
  return out;
}

/// The mission document `root` parsed as `source` (relative paths: that file's folder).
MissionConfig parse_merged_mission(const YAML::Node& root, const std::string& source) {
  return parse_mission_node(root, source, fs::path(source).parent_path().string());
}




/// The value of `k` in `map`, or an undefined node. (yaml-cpp's own lookup of a missing key
/// gives an invalid node that throws when assigned; these are safe to copy around.)
YAML::Node get(const YAML::Node& map, const std::string& k) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& c = map;
  const YAML::Node v = c[k];
  if (!v.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return v;
}

/// Everything the scenario parser needs while reading.
struct Context {
  const Reader& r;
  ScenarioConfig& s;
  YAML::Node mission_root;     ///< the mission's YAML after the override (for re-parsing)
  std::string mission_source;  ///< the name the mission was parsed under
};

// ---------------------------------------------------------------------------------------------
// mission

void read_mission(Context& c, const YAML::Node& node) {
  const Reader& r = c.r;
  ScenarioConfig& s = c.s;
  if (node.IsMap()) r.check_keys(node, "mission", {"file", "override"});
  const YAML::Node file_node = node.IsScalar() ? node : get(node, "file");
  const YAML::Node over = get(node, "override");
  if (!node.IsScalar() && !node.IsMap()) {
    r.fail("mission", "must be a mission file name, or a map {file, override} (got " + describe(node) + ")",
           &node);
  }
  if (!file_node.IsDefined() && !over.IsDefined())
    r.fail("mission", "needs `file` (a mission YAML), `override` (mission sections), or both", &node);
  const std::string file_key = node.IsScalar() ? "mission" : "mission.file";

  if (file_node.IsDefined()) {
    const std::string given = r.text(file_node, file_key);
    const fs::path path = r.resolve_path(given);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      r.fail(file_key,
             "cannot read the mission file '" + given + "' (" + path.string() + "): " +
                 (fs::exists(path, ec) ? "not a regular file" : "no such file"),
             &file_node);
    s.mission_file = path.string();
    c.mission_source = s.mission_file;
    try {
      s.mission = load_mission_config(s.mission_file);
    } catch (const ConfigError& e) {
      r.fail(file_key, std::string("the mission does not load: ") + e.what(), &file_node);
    }
    if (!over.IsDefined()) {
      c.mission_root.reset(YAML::LoadFile(s.mission_file));
      return;
    }
    c.mission_root.reset(merge(YAML::LoadFile(s.mission_file), over));
  } else {
    c.mission_source = r.file();
    c.mission_root.reset(YAML::Clone(over));
  }
  if (!over.IsMap()) r.fail("mission.override", "must be a map of mission sections (got " + describe(over) + ")", &over);
  try {
    s.mission = parse_merged_mission(c.mission_root, c.mission_source);
  } catch (const ConfigError& e) {
    bool exact = false;
    const YAML::Node at = find_path(over, e.key(), exact);
    if (e.key().empty()) r.fail("mission.override", bare_reason(e), &over);
    // Inline missions: every key is the override's. With a file: the override's key if it set it.
    if (s.mission_file.empty() || exact) r.fail("mission.override." + e.key(), bare_reason(e), &at);
    r.fail("mission.override",
           "with it, the mission file's " + e.key() + " fails: " + bare_reason(e), &over);
  }
}

// ---------------------------------------------------------------------------------------------
// fields: forecasts and the truth

/// Parses `node` (the scalar `mission` or a field map) at scenario key `key`.
ScenarioField read_field(Context& c, const YAML::Node& node, const std::string& key) {
  const Reader& r = c.r;
  const MissionConfig& m = c.s.mission;
  const bool geo = m.geo.enabled;
  ScenarioField f;
  if (node.IsScalar()) {
    const std::string v = node.Scalar();
    if (v != "mission")
      r.fail(key, "must be `mission` (the mission's own field) or a field map (got " + describe(node) + ")", &node);
    if (geo) {
      f.files = m.field.forecast.files;
      f.description = "the mission's forecast files";
    } else {
      f.analytic = m.field;
      f.description = "the mission's field";
    }
    return f;
  }
  if (!node.IsMap())
    r.fail(key, "must be `mission` or a map: {files: [...]} or analytic field keys (got " + describe(node) + ")",
           &node);
  if (get(node, "files").IsDefined()) {
    r.check_keys(node, key, {"files"});
    if (!geo)
      r.fail(child_key(key, "files"),
             "netCDF forecasts need a geographic mission (field kind forecast); this mission's field is analytic",
             &node);
    const YAML::Node files = get(node, "files");
    for (const auto& [item, k] : r.one_or_more(files, child_key(key, "files"), "a file name", "file names")) {
      const std::string given = r.text(item, k);
      const fs::path path = r.resolve_path(given);
      // A missing file is a mistake in the scenario; a file that exists but cannot be used is
      // the runtime's to reject (a forecast_rejected event), as it would be on the vehicle.
      std::error_code ec;
      if (!fs::is_regular_file(path, ec))
        r.fail(k, "no forecast file '" + given + "' (" + path.string() + ")", &item);
      f.files.push_back(path.string());
    }
    std::string names;
    for (const auto& p : f.files) names += (names.empty() ? "" : ", ") + fs::path(p).filename().string();
    f.description = names;
    return f;
  }
  if (geo)
    r.fail(key, "a geographic mission takes forecasts as netCDF files ({files: [...]}) or `mission`", &node);
  // Analytic: the mission with its field replaced (same kind: merged key by key).
  YAML::Node root = YAML::Clone(c.mission_root);
  const YAML::Node base = get(c.mission_root, "field");
  const YAML::Node kind = get(node, "kind"), base_kind = get(base, "kind");
  const bool other_kind = kind.IsDefined() && base_kind.IsDefined() && kind.IsScalar() &&
                          base_kind.IsScalar() && kind.Scalar() != base_kind.Scalar();
  root["field"] = other_kind ? YAML::Clone(node) : merge(base, node);
  try {
    const MissionConfig fm = parse_merged_mission(root, c.mission_source);
    f.analytic = fm.field;
  } catch (const ConfigError& e) {
    const std::string k = e.key();
    if (k.rfind("field.", 0) == 0) {
      bool exact = false;
      const YAML::Node at = find_path(node, k.substr(6), exact);
      r.fail(child_key(key, k.substr(6)), bare_reason(e), &at);
    }
    if (k == "field") r.fail(key, bare_reason(e), &node);
    r.fail(key, "with this field the mission fails: " + k + ": " + bare_reason(e), &node);
  }
  f.description = find_field_source(f.analytic->kind)->describe(*f.analytic);
  return f;
}

void read_truth(Context& c, const YAML::Node& node) {
  const Reader& r = c.r;
  ScenarioTruth& t = c.s.truth;
  t = ScenarioTruth{};
  if (!node.IsDefined() || node.IsNull()) {
    t.field = read_field(c, YAML::Node("mission"), "truth.field");
    return;
  }
  r.check_keys(node, "truth", {"field", "scale", "offset"});
  const YAML::Node f = get(node, "field");
  t.field = read_field(c, f.IsDefined() ? f : YAML::Node("mission"), "truth.field");
  if (get(node, "scale").IsDefined()) t.scale = r.number(get(node, "scale"), "truth.scale");
  if (get(node, "offset").IsDefined()) {
    const auto o = r.numbers(get(node, "offset"), "truth.offset", 2, "[u, v]");
    t.offset = Vec2(o[0], o[1]);
  }
}

// ---------------------------------------------------------------------------------------------
// times and points

/// A time: a number (planning time units), or for a geographic mission UTC text.
double read_time(const Context& c, const YAML::Node& n, const std::string& key) {
  const MissionConfig& m = c.s.mission;
  if (!m.geo.enabled || !n.IsScalar()) return c.r.number(n, key);
  if (n.Tag() != "!") {
    try {
      (void)n.as<double>();
      return c.r.number(n, key);
    } catch (const YAML::Exception&) {
      // not a number: UTC text
    }
  }
  try {
    return parse_utc(n.Scalar()) - m.geo.depart_unix_s;
  } catch (const std::invalid_argument& e) {
    c.r.fail(key, std::string("must be seconds after mission.departure_time or a UTC time in ISO 8601 (") +
                      e.what() + ")",
             &n);
  }
}

std::string rect_text(const Rect& b) {
  return "x [" + format_number(b.x_min) + ", " + format_number(b.x_max) + "], y [" + format_number(b.y_min) +
         ", " + format_number(b.y_max) + "]";
}

/// A point in the mission's frame: [x, y], or {lon, lat} in a geographic mission. Inside the
/// domain and not on a land rectangle.
Vec2 read_point(const Context& c, const YAML::Node& n, const std::string& key, Vec2* lonlat) {
  const Reader& r = c.r;
  const MissionConfig& m = c.s.mission;
  Vec2 p;
  std::string at;
  if (m.geo.enabled) {
    r.check_keys(n, key, {"lon", "lat"});
    if (!get(n, "lon").IsDefined() || !get(n, "lat").IsDefined())
      r.fail(key, "must be {lon: degrees east, lat: degrees north}", &n);
    const double lon = r.number(get(n, "lon"), child_key(key, "lon"));
    const double lat = r.number(get(n, "lat"), child_key(key, "lat"));
    if (!(lat > -89.0 && lat < 89.0)) r.fail(child_key(key, "lat"), "must lie within (-89, 89) degrees", &n);
    double x = 0.0, y = 0.0;
    m.geo.mapping->to_planar(lon, lat, x, y);
    p = Vec2(x, y);
    if (lonlat != nullptr) *lonlat = Vec2(lon, lat);
    at = "(lon " + format_number(lon) + ", lat " + format_number(lat) + ")";
  } else {
    const auto v = r.numbers(n, key, 2, "[x, y]");
    p = Vec2(v[0], v[1]);
    at = "[" + format_number(v[0]) + ", " + format_number(v[1]) + "]";
  }
  if (!m.domain.contains(p)) r.fail(key, at + " lies outside the mission's domain (" + rect_text(m.domain) + ")", &n);
  for (std::size_t i = 0; i < m.forbidden.size(); ++i)
    if (m.forbidden[i].contains(p))
      r.fail(key, at + " lies in the land rectangle graph.forbidden[" + std::to_string(i) + "]", &n);
  return p;
}

// ---------------------------------------------------------------------------------------------

void read_simulation(Context& c, const YAML::Node& node) {
  const Reader& r = c.r;
  const MissionConfig& m = c.s.mission;
  ScenarioSimulation& sim = c.s.simulation;
  if (!node.IsDefined() || node.IsNull())
    r.fail("simulation", "required section is missing (keys: step, end_time, arrival_tolerance, surface_period, battery_wh)");
  r.check_keys(node, "simulation", {"step", "end_time", "arrival_tolerance", "surface_period", "battery_wh"});
  auto required = [&](const char* k, const char* what) {
    const YAML::Node n = get(node, k);
    if (!n.IsDefined()) r.fail(std::string("simulation.") + k, std::string("required key is missing (") + what + ")", &node);
    return n;
  };
  const YAML::Node step = required("step", "longest integration step, time units, > 0");
  sim.step = r.number(step, "simulation.step");
  if (!(sim.step > 0.0)) r.fail("simulation.step", "must be > 0 (got " + format_number(sim.step) + ")", &step);
  const YAML::Node end = required("end_time", "when the scenario stops at the latest, mission time");
  sim.end_time = read_time(c, end, "simulation.end_time");
  if (!(sim.end_time > c.s.start_time()))
    r.fail("simulation.end_time",
           "must be after the mission's departure time " + format_number(c.s.start_time()) + " (got " +
               format_number(sim.end_time) + ")",
           &end);
  if ((sim.end_time - c.s.start_time()) / sim.step > 1e7)
    r.fail("simulation.step",
           "is too small for the scenario's length: more than 10 million steps (got " + format_number(sim.step) + ")",
           &step);
  sim.arrival_tolerance = 0.5 * m.spacing;
  if (const YAML::Node n = get(node, "arrival_tolerance"); n.IsDefined()) {
    sim.arrival_tolerance = r.number(n, "simulation.arrival_tolerance");
    if (!(sim.arrival_tolerance > 0.0))
      r.fail("simulation.arrival_tolerance", "must be > 0 (got " + format_number(sim.arrival_tolerance) + ")", &n);
  }
  if (const YAML::Node n = get(node, "surface_period"); n.IsDefined()) {
    sim.surface_period = r.number(n, "simulation.surface_period");
    if (!(sim.surface_period >= 0.0))
      r.fail("simulation.surface_period", "must be >= 0 (0: only at timeline events; got " +
                                              format_number(sim.surface_period) + ")", &n);
    if (sim.surface_period > 0.0 && (sim.end_time - c.s.start_time()) / sim.surface_period > 100000.0)
      r.fail("simulation.surface_period", "gives more than 100000 surfacings before end_time", &n);
  }
  const YAML::Node b = get(node, "battery_wh");
  if (m.energy.enabled) {
    if (!b.IsDefined())
      r.fail("simulation.battery_wh", "required key is missing (battery energy at the start, Wh: the mission has an energy section)",
             &node);
    sim.battery_wh = r.number(b, "simulation.battery_wh");
    if (!(*sim.battery_wh >= 0.0))
      r.fail("simulation.battery_wh", "must be >= 0 (got " + format_number(*sim.battery_wh) + ")", &b);
  } else if (b.IsDefined()) {
    r.fail("simulation.battery_wh", "the mission has no energy section, so there is no battery to simulate", &b);
  }
}

void read_timeline(Context& c, const YAML::Node& node) {
  const Reader& r = c.r;
  ScenarioConfig& s = c.s;
  if (!node.IsDefined() || node.IsNull())
    r.fail("timeline", "required key is missing (a list of events: {at, forecast | position | battery | goal})");
  if (!node.IsSequence() || node.size() == 0)
    r.fail("timeline", "must be a non-empty list of events {at, forecast | position | battery | goal} (got " +
                           describe(node) + ")",
           &node);
  bool any_forecast = false;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string key = index_key("timeline", i);
    const YAML::Node item = node[i];
    r.check_keys(item, key, {"at", "forecast", "position", "battery", "goal", "label"});
    ScenarioEvent e;
    e.index = i;
    e.line = line_of(item);
    const YAML::Node at = get(item, "at");
    if (!at.IsDefined()) r.fail(key + ".at", "required key is missing (the event's mission time)", &item);
    e.time = read_time(c, at, key + ".at");
    std::vector<std::string> kinds;
    for (const char* k : {"forecast", "position", "battery", "goal"})
      if (get(item, k).IsDefined()) kinds.emplace_back(k);
    if (kinds.size() != 1)
      r.fail(key, "needs exactly one of forecast, position, battery, goal (got " +
                      (kinds.empty() ? std::string("none") : join(kinds)) + ")",
             &item);
    const std::string what = kinds[0];
    const YAML::Node v = get(item, what);
    const std::string vkey = key + "." + what;
    if (get(item, "label").IsDefined() && what != "forecast")
      r.fail(key + ".label", "only forecast events take a label", &item);
    if (what == "forecast") {
      e.kind = ScenarioEvent::Kind::forecast;
      e.forecast = read_field(c, v, vkey);
      if (const YAML::Node l = get(item, "label"); l.IsDefined()) e.forecast.label = r.text(l, key + ".label");
      any_forecast = true;
    } else if (what == "position") {
      e.kind = ScenarioEvent::Kind::position;
      if (!(v.IsNull() || (v.IsScalar() && v.Scalar() == "simulated"))) e.position = read_point(c, v, vkey, &e.lonlat);
    } else if (what == "battery") {
      e.kind = ScenarioEvent::Kind::battery;
      if (!s.mission.energy.enabled)
        r.fail(vkey, "the mission has no energy section: battery readings need its energy model", &v);
      e.battery_wh = r.number(v, vkey);
      if (!(e.battery_wh >= 0.0)) r.fail(vkey, "must be >= 0 Wh (got " + format_number(e.battery_wh) + ")", &v);
    } else {
      e.kind = ScenarioEvent::Kind::goal;
      e.goal = read_point(c, v, vkey, &e.lonlat);
    }
    // Times: from the departure to the end, strictly increasing.
    if (e.time < s.start_time())
      r.fail(key + ".at", "is before the mission's departure time " + format_number(s.start_time()) + " (got " +
                              format_number(e.time) + ")",
             &at);
    if (e.time > s.simulation.end_time)
      r.fail(key + ".at", "is after simulation.end_time " + format_number(s.simulation.end_time) + " (got " +
                              format_number(e.time) + ")",
             &at);
    if (!s.timeline.empty() && !(e.time > s.timeline.back().time))
      r.fail(key + ".at", "must be later than timeline[" + std::to_string(i - 1) + "].at (" +
                              format_number(s.timeline.back().time) + "): times must increase (got " +
                              format_number(e.time) + ")",
             &at);
    s.timeline.push_back(std::move(e));
  }
  if (!any_forecast)
    r.fail("timeline", "has no forecast event: the planner plans nothing until it has a forecast", &node);
}

}  // namespace

ScenarioConfig parse_scenario_config(const std::string& yaml_text, const std::string& source_name) {
  const Reader r(source_name);
  const YAML::Node root =
      load_document(yaml_text, source_name, "a scenario", "a scenario needs mission, simulation and timeline");
  r.check_keys(root, "", {"name", "mission", "truth", "simulation", "timeline"});

  ScenarioConfig s;
  s.source = source_name;
  s.name = fs::path(source_name).stem().string();
  if (const YAML::Node n = get(root, "name"); n.IsDefined()) s.name = r.text(n, "name");
  Context c{r, s, YAML::Node(), ""};
  const YAML::Node mission = get(root, "mission");
  if (!mission.IsDefined() || mission.IsNull())
    r.fail("mission", "required key is missing (a mission file, or {file, override})");
  read_mission(c, mission);
  read_truth(c, get(root, "truth"));
  read_simulation(c, get(root, "simulation"));
  read_timeline(c, get(root, "timeline"));
  return s;
}

MissionConfig read_scenario_mission(const std::string& document_text, const std::string& source_name) {
  const Reader r(source_name);
  const YAML::Node root = load_document(document_text, source_name, "a document", "it needs a mission");
  if (!root.IsMap()) r.fail("", "the top level must be a map (got " + describe(root) + ")", &root);
  const YAML::Node mission = get(root, "mission");
  if (!mission.IsDefined() || mission.IsNull())
    r.fail("mission", "required key is missing (a mission file, or {file, override})");
  ScenarioConfig s;
  s.source = source_name;
  Context c{r, s, YAML::Node(), ""};
  read_mission(c, mission);
  return s.mission;
}

ScenarioConfig load_scenario_config(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ConfigError(path, "", "cannot read the scenario: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot read the scenario: no such file or not readable");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario_config(text.str(), path);
}

std::vector<std::shared_ptr<const CurrentField>> make_truth_fields(const ScenarioConfig& s) {
  const ScenarioTruth& t = s.truth;
  std::vector<std::shared_ptr<const CurrentField>> fields;
  if (!t.field.files.empty()) {
    MissionConfig m = s.mission;
    m.field.forecast.files = t.field.files;
    const PlanningProblem p = make_problem(m);
    if (p.dive_profiles.empty())
      fields.push_back(p.field);
    else
      fields = p.dive_profiles;
  } else if (t.field.analytic) {
    FieldConfig f = *t.field.analytic;
    f.bounds = s.mission.domain;
    fields.push_back(make_field(f));
  } else {
    throw std::invalid_argument("make_truth_fields: the truth has neither files nor an analytic field");
  }
  if (t.scale != 1.0 || t.offset != Vec2(0.0, 0.0))
    for (auto& f : fields) f = std::make_shared<PerturbedField>(f, t.scale, t.offset);
  return fields;
}

}  // namespace meander
