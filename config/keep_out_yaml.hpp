#pragma once
/// `graph.keep_out` (config/ internal, like yaml_reader.hpp: yaml-cpp stays out of every public
/// header): inline polygons and GeoJSON files -> MissionConfig::keep_out and keep_out_set.

#include "config/mission_config.hpp"
#include "config/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace meander {

/// Longest planning-frame edge of a lon/lat ring after densification along the geodesic (m).
inline constexpr double kKeepOutDensify_m = 500.0;

/// Reads the list `graph.keep_out` (node `list`, key `key`) into m.keep_out: rings in the
/// planning frame, closed windows still in absolute time (UTC seconds in a geographic mission,
/// field time in a planar one). Needs m.domain and, for a geographic mission, m.geo.mapping.
void read_keep_out(const yaml::Reader& r, const YAML::Node& list, const std::string& key,
                   MissionConfig& m);

/// Once the mission section is read: the windows into field time (seconds after the departure
/// in a geographic mission), m.keep_out_set built, and mission.start / mission.goal checked
/// against the zones closed at the departure.
void finish_keep_out(const yaml::Reader& r, const YAML::Node& root, MissionConfig& m);

}  // namespace meander
