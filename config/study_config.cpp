// The study file format of `meander evaluate` (study_config.hpp, docs/evaluation.md).
//
// A study's `mission` and `simulation` are a scenario's: each run is a scenario text built
// here (the study's mission with the run's start, goal and algorithm as an override, its
// simulation with the strategy's surfacing) and read by the scenario parser itself.

#include "config/study_config.hpp"

#include "config/number_text.hpp"
#include "config/yaml_reader.hpp"
#include "domain/geo_mapping.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>

namespace meander {

namespace {

using namespace yaml;
namespace fs = std::filesystem;
using config_text::format_number;

YAML::Node get(const YAML::Node& map, const std::string& k) {
  const YAML::Node& m = map;
  return m[k];
}

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool geographic(const StudyConfig& s) { return s.mission.geo.enabled; }

/// A point as the study writes it: [x, y] planar, {lon, lat} geographic; planning frame out.
Vec2 read_point(const Reader& r, const StudyConfig& s, const YAML::Node& n, const std::string& key) {
  if (!geographic(s)) {
    const auto p = r.numbers(n, key, 2, "[x, y]");
    return {p[0], p[1]};
  }
  if (!n.IsMap()) r.fail(key, "must be {lon, lat} in a geographic mission (got " + describe(n) + ")", &n);
  r.check_keys(n, key, {"lon", "lat"});
  const YAML::Node lon = get(n, "lon"), lat = get(n, "lat");
  if (!lon.IsDefined() || !lat.IsDefined()) r.fail(key, "needs both lon and lat", &n);
  const double lo = r.number(lon, child_key(key, "lon"), -180.0, 360.0);
  const double la = r.number(lat, child_key(key, "lat"), -90.0, 90.0);
  Vec2 p;
  s.mission.geo.mapping->to_planar(lo, la, p.x(), p.y());
  return p;
}

/// A box: {x: [min, max], y: [min, max]} planar, {lon: [..], lat: [..]} geographic, given in the
/// planning frame (a geographic box becomes the planning rectangle of its corners).
Rect read_box(const Reader& r, const StudyConfig& s, const YAML::Node& n, const std::string& key) {
  const bool geo = geographic(s);
  const char* a = geo ? "lon" : "x";
  const char* b = geo ? "lat" : "y";
  r.check_keys(n, key, {a, b});
  const YAML::Node na = get(n, a), nb = get(n, b);
  if (!na.IsDefined() || !nb.IsDefined()) r.fail(key, std::string("needs both ") + a + " and " + b, &n);
  const auto va = r.numbers(na, child_key(key, a), 2, "[min, max]");
  const auto vb = r.numbers(nb, child_key(key, b), 2, "[min, max]");
  if (!(va[0] < va[1])) r.fail(child_key(key, a), "must be [min, max] with min < max", &na);
  if (!(vb[0] < vb[1])) r.fail(child_key(key, b), "must be [min, max] with min < max", &nb);
  if (!geo) return Rect{va[0], va[1], vb[0], vb[1]};
  Rect out{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (double lo : va)
    for (double la : vb) {
      double x = 0.0, y = 0.0;
      s.mission.geo.mapping->to_planar(lo, la, x, y);
      out.x_min = std::min(out.x_min, x);
      out.x_max = std::max(out.x_max, x);
      out.y_min = std::min(out.y_min, y);
      out.y_max = std::max(out.y_max, y);
    }
  return out;
}

/// A length or a time whose key depends on the frame: `planar_key` (planning units) in a
/// planar mission, `geo_key` (km or h, scaled by `geo_factor` to m or s) in a geographic one.
/// The other key is an error with a hint.
std::optional<double> read_scaled(const Reader& r, const StudyConfig& s, const YAML::Node& map,
                                  const std::string& prefix, const char* planar_key, const char* geo_key,
                                  double geo_factor) {
  const bool geo = geographic(s);
  const char* want = geo ? geo_key : planar_key;
  const char* other = geo ? planar_key : geo_key;
  if (const YAML::Node o = get(map, other); o.IsDefined())
    r.fail(child_key(prefix, other),
           std::string(geo ? "a geographic mission gives this as `" : "a planar mission gives this in its own units as `") +
               want + "`",
           &o);
  const YAML::Node n = get(map, want);
  if (!n.IsDefined()) return std::nullopt;
  const double v = r.number(n, child_key(prefix, want));
  if (!(v > 0.0)) r.fail(child_key(prefix, want), "must be > 0 (got " + describe(n) + ")", &n);
  return geo ? v * geo_factor : v;
}

void read_missions(const Reader& r, StudyConfig& s, const YAML::Node& list, const YAML::Node& sample) {
  if (list.IsDefined() && sample.IsDefined())
    r.fail("sample", "give either `missions` (a list) or `sample` (drawn start/goal pairs), not both", &sample);
  if (!list.IsDefined() && !sample.IsDefined()) {  // the mission's own start and goal
    s.missions.push_back({"m0", s.mission.start, s.mission.goal});
    return;
  }
  if (list.IsDefined()) {
    if (!list.IsSequence() || list.size() == 0)
      r.fail("missions", "must be a non-empty list of {start, goal} (got " + describe(list) + ")", &list);
    if (list.size() > 10000) r.fail("missions", "at most 10000 missions (got " + std::to_string(list.size()) + ")", &list);
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = index_key("missions", i);
      const YAML::Node e = list[i];
      r.check_keys(e, key, {"name", "start", "goal"});
      StudyMission m;
      m.name = get(e, "name").IsDefined() ? r.text(get(e, "name"), child_key(key, "name")) : "m" + std::to_string(i);
      if (!names.insert(m.name).second) r.fail(child_key(key, "name"), "'" + m.name + "' names two missions", &e);
      if (!get(e, "start").IsDefined() || !get(e, "goal").IsDefined()) r.fail(key, "needs start and goal", &e);
      m.start = read_point(r, s, get(e, "start"), child_key(key, "start"));
      m.goal = read_point(r, s, get(e, "goal"), child_key(key, "goal"));
      s.missions.push_back(m);
    }
    return;
  }
  r.check_keys(sample, "sample", {"count", "start_box", "goal_box", "min_distance", "min_distance_km", "seed"});
  StudySample sm;
  const YAML::Node count = get(sample, "count");
  if (!count.IsDefined()) r.fail("sample.count", "required key is missing (how many start/goal pairs)", &sample);
  sm.count = r.integer(count, "sample.count", 1, 10000);
  for (const char* k : {"start_box", "goal_box"}) {
    const YAML::Node b = get(sample, k);
    if (!b.IsDefined()) r.fail(std::string("sample.") + k, "required key is missing", &sample);
    (std::string(k) == "start_box" ? sm.start_box : sm.goal_box) = read_box(r, s, b, std::string("sample.") + k);
  }
  sm.min_distance = read_scaled(r, s, sample, "sample", "min_distance", "min_distance_km", 1000.0).value_or(0.0);
  if (const YAML::Node n = get(sample, "seed"); n.IsDefined())
    sm.seed = static_cast<std::uint64_t>(r.integer(n, "sample.seed", 0, 2147483647));
  s.sample = sm;
}

void read_truth(const Reader& r, StudyConfig& s, const YAML::Node& n) {
  if (!n.IsDefined()) r.fail("truth", "required key is missing (kind error_field with rms levels, or kind files)");
  const YAML::Node kind = get(n, "kind");
  const std::string k = kind.IsDefined() ? r.text(kind, "truth.kind") : "error_field";
  StudyTruth& t = s.truth;
  if (k == "files") {
    r.check_keys(n, "truth", {"kind", "files"});
    if (!geographic(s)) r.fail("truth.files", "a file truth needs a geographic mission (field kind forecast)", &n);
    for (const auto& [item, key] : r.one_or_more(get(n, "files"), "truth.files", "a file name", "file names")) {
      const std::string given = r.text(item, key);
      const fs::path path = r.resolve_path(given);
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) r.fail(key, "no truth file '" + given + "' (" + path.string() + ")", &item);
      t.files.push_back(path.string());
      t.files_label += (t.files_label.empty() ? "" : ", ") + path.filename().string();
    }
    t.kind = StudyTruth::Kind::files;
    return;
  }
  if (k != "error_field") r.fail("truth.kind", "must be error_field or files (got '" + k + "')", &kind);
  r.check_keys(n, "truth", {"kind", "rms", "rms_mode", "length_scale", "length_scale_km", "time_scale", "time_scale_h",
                            "realisations", "seed", "divergence_free"});
  const YAML::Node rms = get(n, "rms");
  if (!rms.IsDefined()) r.fail("truth.rms", "required key is missing (the error levels: RMS per component)", &n);
  const YAML::Node mode = get(n, "rms_mode");
  const std::string m = mode.IsDefined() ? r.text(mode, "truth.rms_mode") : (geographic(s) ? "absolute" : "relative");
  if (m != "relative" && m != "absolute")
    r.fail("truth.rms_mode", "must be relative (fractions of the forecast's max speed) or absolute (velocity units) (got '" + m + "')", &mode);
  t.rms_relative = m == "relative";
  for (const auto& [item, key] : r.one_or_more(rms, "truth.rms", "a number", "numbers")) {
    const double v = r.number(item, key);
    if (!(v >= 0.0)) r.fail(key, "must be >= 0 (got " + describe(item) + ")", &item);
    if (t.rms_relative && v > 2.0)
      r.fail(key, "is relative to the forecast's max speed: " + format_number(v) + " is " + format_number(100 * v) +
                      " %; 0.2 for 20 %?", &item);
    if (!t.rms_relative && geographic(s) && v > 3.0)
      r.fail(key, format_number(v) + " m/s of forecast error is no ocean; in cm/s?", &item);
    t.rms.push_back(v);
  }
  if (t.rms.size() > 32) r.fail("truth.rms", "at most 32 error levels", &rms);
  const auto L = read_scaled(r, s, n, "truth", "length_scale", "length_scale_km", 1000.0);
  const auto T = read_scaled(r, s, n, "truth", "time_scale", "time_scale_h", 3600.0);
  if (!L) r.fail(geographic(s) ? "truth.length_scale_km" : "truth.length_scale", "required key is missing (the error's decorrelation length)", &n);
  if (!T) r.fail(geographic(s) ? "truth.time_scale_h" : "truth.time_scale", "required key is missing (the error's decorrelation time)", &n);
  t.length_scale = *L;
  t.time_scale = *T;
  if (const YAML::Node v = get(n, "realisations"); v.IsDefined()) t.realisations = r.integer(v, "truth.realisations", 1, 1000);
  if (const YAML::Node v = get(n, "seed"); v.IsDefined()) t.seed = static_cast<std::uint64_t>(r.integer(v, "truth.seed", 0, 2147483647));
  if (const YAML::Node v = get(n, "divergence_free"); v.IsDefined()) t.divergence_free = r.boolean(v, "truth.divergence_free");
  t.kind = StudyTruth::Kind::error_field;
}

void read_strategies(const Reader& r, StudyConfig& s, const YAML::Node& n) {
  if (!n.IsDefined()) {
    s.strategies = all_strategies();
  } else {
    for (const auto& [item, key] : r.one_or_more(n, "strategies", "a strategy", "strategies")) {
      const std::string name = r.text(item, key);
      const auto st = from_string<Strategy>(name);
      if (!st) {
        std::vector<std::string> valid;
        for (Strategy v : all_strategies()) valid.emplace_back(to_string(v));
        std::string reason = "unknown strategy '" + name + "' (valid: " + join(valid) + ")";
        if (const auto hint = closest(name, valid)) reason += "; did you mean '" + *hint + "'?";
        r.fail(key, reason, &item);
      }
      if (std::find(s.strategies.begin(), s.strategies.end(), *st) != s.strategies.end())
        r.fail(key, "'" + name + "' is listed twice", &item);
      s.strategies.push_back(*st);
    }
  }
  const bool robust = traits(s.mission.search.algorithm).robust;
  for (Strategy st : s.strategies)
    if (!robust && (st == Strategy::robust_replan || st == Strategy::robust_static))
      r.fail("strategies", std::string(to_string(st)) + " needs a robust search.algorithm in the mission (it has " +
                               name(s.mission.search.algorithm) + ")", &n);
}

/// The scenario text of one run (see study_scenario).
std::string scenario_text(const StudyConfig& study, const StudyMission& m, Strategy s) {
  YAML::Node root;
  root["name"] = study.name + " " + m.name + " " + to_string(s);
  YAML::Node mission = YAML::Load(study.mission_yaml);
  if (mission.IsScalar()) {
    YAML::Node map;
    map["file"] = mission.Scalar();
    mission = map;
  }
  YAML::Node over = mission["override"];
  if (!over.IsDefined() || over.IsNull()) over = YAML::Node(YAML::NodeType::Map);
  auto point = [&](const Vec2& p) {
    YAML::Node n;
    if (geographic(study)) {
      double lon = 0.0, lat = 0.0;
      study.mission.geo.mapping->to_geographic(p.x(), p.y(), lon, lat);
      n["lon"] = exact(lon);
      n["lat"] = exact(lat);
    } else {
      n.push_back(exact(p.x()));
      n.push_back(exact(p.y()));
      n.SetStyle(YAML::EmitterStyle::Flow);
    }
    return n;
  };
  over["mission"]["start"] = point(m.start);
  over["mission"]["goal"] = point(m.goal);
  const bool robust = s == Strategy::robust_replan || s == Strategy::robust_static;
  const Algorithm a = robust ? study.mission.search.algorithm : nominal_counterpart(study.mission.search.algorithm);
  over["search"]["algorithm"] = name(a);
  mission["override"] = over;
  root["mission"] = mission;
  YAML::Node sim = YAML::Load(study.simulation_yaml);
  if (s == Strategy::robust_static || s == Strategy::nominal_static) sim["surface_period"] = 0;
  root["simulation"] = sim;
  YAML::Node ev;
  ev["at"] = exact(study.mission.geo.enabled ? 0.0 : study.mission.departure_time);
  ev["forecast"] = "mission";
  root["timeline"].push_back(ev);
  YAML::Emitter out;
  out << root;
  return out.c_str();
}

}  // namespace

ScenarioConfig study_scenario(const StudyConfig& study, const StudyMission& m, Strategy s, std::size_t mission_index) {
  const std::string text = scenario_text(study, m, s);
  try {
    return parse_scenario_config(text, study.source);
  } catch (const ConfigError& e) {
    const std::string k = e.key();
    const std::string what = study.sample ? "the sampled mission " + m.name : index_key("missions", mission_index);
    std::string reason = e.what();
    const std::size_t cut = reason.find(": ", study.source.size() + 2);
    reason = cut == std::string::npos ? reason : reason.substr(cut + 2);
    // Lines of the generated scenario mean nothing to the study's author.
    reason = std::regex_replace(reason, std::regex(" \\(line [0-9]+\\)$"), "");
    if (k.find("mission.start") != std::string::npos) throw ConfigError(study.source, what + ".start", reason);
    if (k.find("mission.goal") != std::string::npos) throw ConfigError(study.source, what + ".goal", reason);
    throw ConfigError(study.source, what, "the run's scenario fails: " + k + ": " + reason);
  }
}

StudyConfig parse_study_config(const std::string& yaml_text, const std::string& source_name) {
  const Reader r(source_name);
  const YAML::Node root = load_document(yaml_text, source_name, "a study",
                                        "a study needs mission, truth and simulation (docs/evaluation.md)");
  r.check_keys(root, "", {"name", "mission", "missions", "sample", "truth", "strategies", "simulation", "metrics"});
  StudyConfig s;
  s.source = source_name;
  s.name = fs::path(source_name).stem().string();
  if (const YAML::Node n = get(root, "name"); n.IsDefined()) s.name = r.text(n, "name");
  s.mission = read_scenario_mission(yaml_text, source_name);
  s.mission_yaml = YAML::Dump(get(root, "mission"));
  const YAML::Node sim = get(root, "simulation");
  if (!sim.IsDefined() || !sim.IsMap())
    r.fail("simulation", "required map is missing (step, end_time, surface_period, ... as in a scenario)", &sim);
  s.simulation_yaml = YAML::Dump(sim);
  read_missions(r, s, get(root, "missions"), get(root, "sample"));
  read_truth(r, s, get(root, "truth"));
  read_strategies(r, s, get(root, "strategies"));

  // The simulation as the scenario parser reads it (and the tolerance for the margin default).
  const ScenarioConfig first = study_scenario(s, s.missions.empty() ? StudyMission{"m0", s.mission.start, s.mission.goal}
                                                                    : s.missions.front(),
                                              Strategy::nominal_replan, 0);
  for (std::size_t i = 1; i < s.missions.size(); ++i) (void)study_scenario(s, s.missions[i], Strategy::nominal_replan, i);

  const YAML::Node metrics = get(root, "metrics");
  s.position_after = geographic(s) ? 12.0 * 3600.0 : 0.25 * (first.simulation.end_time - first.start_time());
  s.position_margin = first.simulation.arrival_tolerance;
  if (metrics.IsDefined()) {
    r.check_keys(metrics, "metrics", {"position_after", "position_after_h", "position_margin", "position_margin_km"});
    if (const auto v = read_scaled(r, s, metrics, "metrics", "position_after", "position_after_h", 3600.0)) s.position_after = *v;
    if (const auto v = read_scaled(r, s, metrics, "metrics", "position_margin", "position_margin_km", 1000.0)) s.position_margin = *v;
  }
  return s;
}

StudyConfig load_study_config(const std::string& path) {
  return parse_study_config(read_config_file(path), path);
}

}  // namespace meander
