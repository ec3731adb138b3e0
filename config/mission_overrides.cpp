// --start / --depart: the mission document edited before it is read (mission_overrides.hpp).
#include "config/mission_overrides.hpp"

#include "config/mission_yaml.hpp"
#include "config/yaml_reader.hpp"

#include <charconv>
#include <cmath>
#include <ctime>
#include <filesystem>

namespace meander {

namespace {

/// A finite decimal number, all of `s` (no locale, no trailing text).
bool parse_number(const std::string& s, double& out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  if (b < e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool geographic(const YAML::Node& root) {
  const YAML::Node field = root.IsMap() ? root["field"] : YAML::Node();
  if (!field || !field.IsMap()) return false;
  const YAML::Node kind = field["kind"];
  return kind && kind.IsScalar() && kind.Scalar() == "forecast";
}

std::string utc_text(double unix_s) {
  const std::time_t t = static_cast<std::time_t>(std::floor(unix_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

MissionConfig load_mission_config(const std::string& path, const MissionOverrides& o) {
  const std::string source = path.empty() ? "<embedded default mission>" : path;
  const std::string text = path.empty() ? default_mission_yaml() : yaml::read_config_file(path);
  YAML::Node root = yaml::load_document(text, source, "a mission",
                                        "a mission needs the sections field, vehicle, domain, graph and mission "
                                        "(`meander plan --example-config` prints an example)");
  if (o.empty() || !root.IsMap())
    return parse_mission_node(root, source, path.empty() ? "" : std::filesystem::path(path).parent_path().string());
  const bool geo = geographic(root);
  YAML::Node mission = root["mission"];
  if (!mission || !mission.IsMap()) {
    // Leave it to the reader: it names the missing or malformed section.
    return parse_mission_node(root, source, path.empty() ? "" : std::filesystem::path(path).parent_path().string());
  }

  if (!o.start.empty()) {
    const auto comma = o.start.find(',');
    double a = 0.0, b = 0.0;
    if (comma == std::string::npos || !parse_number(o.start.substr(0, comma), a) ||
        !parse_number(o.start.substr(comma + 1), b))
      throw ConfigError("--start", "",
                        "'" + o.start + "' is not " + (geo ? "LON,LAT (degrees, e.g. -74.15,39.45)" : "X,Y (e.g. 1,-3)"));
    YAML::Node p;
    if (geo) {
      p["lon"] = a;
      p["lat"] = b;
    } else {
      p.push_back(a);
      p.push_back(b);
    }
    mission["start"] = p;
  }
  if (!o.depart.empty()) {
    if (geo) {
      mission["departure_time"] = o.depart == "now" ? utc_text(o.now_unix_s) : o.depart;
    } else {
      double t = 0.0;
      if (!parse_number(o.depart, t))
        throw ConfigError("--depart", "", "'" + o.depart + "' is not a time: " + source +
                                              " is a planar mission, whose departure is a number in its time units");
      mission["departure_time"] = t;
    }
  }
  try {
    return parse_mission_node(root, source, path.empty() ? "" : std::filesystem::path(path).parent_path().string());
  } catch (const ConfigError& e) {
    // The option's value is at fault when the reader refuses the key it replaced.
    const std::string& k = e.key();
    const bool start = !o.start.empty() && k.rfind("mission.start", 0) == 0;
    const bool depart = !o.depart.empty() && k.rfind("mission.departure_time", 0) == 0;
    if (!start && !depart) throw;
    std::string reason = e.what();
    const std::string prefix = e.file() + ": " + k + ": ";
    if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
    // The reader's " (line N)" points into a node built here, not into the file.
    if (const auto at = reason.rfind(" (line "); at != std::string::npos && reason.back() == ')')
      reason = reason.substr(0, at);
    throw ConfigError(start ? "--start" : "--depart", "",
                      (start ? o.start : o.depart) + ": " + reason + " (mission of " + source + ")");
  }
}

}  // namespace meander
