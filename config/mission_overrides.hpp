#pragma once
/// Command-line replacements of a mission's start and departure (`meander plan` and `meander
/// scan`: `--start LON,LAT`, `--depart ISO|now`), applied to the YAML document before it is
/// read, so every check of the mission (inside the domain, off land, keep-out, the forecast's
/// times) applies to them exactly as to the file's values.

#include "config/mission_config.hpp"

#include <string>

namespace meander {

struct MissionOverrides {
  /// "LON,LAT" in degrees for a geographic mission, "X,Y" in length units for a planar one;
  /// empty: the file's mission.start.
  std::string start;
  /// ISO 8601 UTC ("2024-06-01T06:00:00Z") or "now" for a geographic mission, a number (time
  /// units) for a planar one; empty: the file's mission.departure_time.
  std::string depart;
  /// What "now" means, seconds since 1970-01-01T00:00:00Z (the caller's clock; a parameter so
  /// tests fix it).
  double now_unix_s = 0.0;

  bool empty() const noexcept { return start.empty() && depart.empty(); }
};

/// Loads `path` (empty: the embedded default mission) with `o` applied. Throws ConfigError as
/// load_mission_config does; an override that is malformed or that the mission refuses (outside
/// the domain, on land, a bad time) is a ConfigError whose file is the option ("--start",
/// "--depart") and whose message quotes the value and names the mission file.
MissionConfig load_mission_config(const std::string& path, const MissionOverrides& o);

}  // namespace meander
