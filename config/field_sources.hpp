#pragma once
/// The registry of field sources (config/ internal, like yaml_reader.hpp: it names yaml-cpp
/// types). Each kind of `field:` (meandering_jet, uniform, linear, forecast; later curvilinear
/// grids) registers once, here: its YAML name, its keys and how they are read, and how it builds
/// a field and a mission's snapshot. The mission parser, the scenario and daemon readers,
/// make_field, make_problem, make_forecast_snapshot and to_string(FieldConfig::Kind) all go
/// through it.
///
/// Adding a source: a FieldConfig::Kind value and its parameters in FieldConfig
/// (mission_config.hpp), one file defining `FieldSource <name>_field_source()` (listed in
/// config/CMakeLists.txt), and one line in field_sources() (field_sources.cpp) with its
/// declaration below.

#include "config/forecast_snapshot.hpp"
#include "config/mission_config.hpp"
#include "config/yaml_reader.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace meander {

/// One kind of current field.
struct FieldSource {
  FieldConfig::Kind kind;
  const char* name;               ///< the YAML spelling of field.kind (to_string(kind))
  std::vector<std::string> keys;  ///< every key its field map may hold, "kind" first
  /// true: a geographic mission planned from forecast files (the mission frame is WGS84, the
  /// field needs the mission to be built); false: an analytic field of a planar mission.
  bool geographic = false;
  /// Reads this kind's keys of the field map `s` (key prefix "field"; the keys are already
  /// checked against `keys`) into `f`, whose kind is already set. Throws ConfigError via `r`.
  void (*read)(const yaml::Reader& r, const yaml::Section& s, FieldConfig& f) = nullptr;
  /// The field of `f` on its own; null for a source that needs its mission (forecast files).
  std::shared_ptr<const CurrentField> (*make_field)(const FieldConfig& f) = nullptr;
  /// Mission `m`'s own snapshot for field `f` (make_problem): field, dive profiles and the
  /// land-masked grid. `id.label` left empty.
  ForecastSnapshot (*mission_snapshot)(const MissionConfig& m, const FieldConfig& f) = nullptr;
  /// Mission `m`'s snapshot from forecast `files` (make_forecast_snapshot, and the mission's own
  /// plan with its own files); null for an analytic source.
  ForecastSnapshot (*file_snapshot)(const MissionConfig& m, const std::vector<std::string>& files,
                                    const ForecastUse& use) = nullptr;
  /// One line naming the field and its parameters, for scenario logs ("uniform (u=1, v=0)").
  std::string (*describe)(const FieldConfig& f) = nullptr;
};

/// Every registered source, in the order messages list them.
const std::vector<FieldSource>& field_sources();
/// The source of `kind`, or null for a value no source registered.
const FieldSource* find_field_source(FieldConfig::Kind kind) noexcept;
/// The source whose YAML name is `name`, or null.
const FieldSource* find_field_source(std::string_view name) noexcept;
/// The names joined, with `last` before the final one: ("meandering_jet, uniform, linear,
/// forecast" with ", "; "meandering_jet, uniform or linear" with " or "). `geographic`: all
/// sources, or only the analytic ones (false).
std::string field_source_names(const char* last = ", ", bool include_geographic = true);

/// Reads the `field` map `n` (key prefix "field": `kind`, then that kind's keys) into `f` and
/// returns its source. The caller has checked that `n` is a map. Throws ConfigError via `r` for
/// a missing or unknown kind and for keys the kind does not take.
const FieldSource& read_field_map(const yaml::Reader& r, const YAML::Node& n, FieldConfig& f);

// The registered sources (one file each, or one file for a family).
FieldSource meandering_jet_field_source();  // analytic_field_sources.cpp
FieldSource uniform_field_source();         // analytic_field_sources.cpp
FieldSource linear_field_source();          // analytic_field_sources.cpp
FieldSource forecast_field_source();        // forecast_field_source.cpp

}  // namespace meander
