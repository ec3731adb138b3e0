#pragma once
/// The mission parser's entry point for an already parsed YAML document (config/ internal, like
/// yaml_reader.hpp: yaml-cpp stays out of every public header). The scenario reader merges
/// nodes (a mission file and its override) and parses the result here, never re-emitting text.

#include "config/mission_config.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace meander {

/// Reads and validates the mission document `root` exactly as parse_mission_config does with
/// its text: errors name `source_name`, the key and, for nodes that carry one, their line (a
/// node loaded from a file keeps that file's lines; nodes built in code or cloned carry their
/// own). Relative paths (field.files) are resolved against `base_dir` (empty: left as written).
/// A null or undefined `root` is the file-level "is empty" error.
MissionConfig parse_mission_node(const YAML::Node& root, const std::string& source_name,
                                 const std::string& base_dir);

}  // namespace meander
