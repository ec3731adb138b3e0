#pragma once
/// Mission configuration: the YAML file format of `meander plan`, turned into domain values.
/// docs/config.md documents every key; `meander plan --example-config` prints a commented example.

#include "domain/departure_scan.hpp"
#include "domain/fields.hpp"
#include "domain/search.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace meander {

/// A configuration that cannot be used. what() reads "<file>: <key>: <reason>", for example
/// "mission.yaml: graph.connectivity: must be 8, 16 or 32 (got 12) (line 5)". Errors about the
/// file as a whole (unreadable, empty, YAML syntax) have an empty key and read "<file>: <reason>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, const std::string& reason);
  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// Which current field to plan in, and its parameters.
struct FieldConfig {
  enum class Kind { meandering_jet, uniform, linear };
  Kind kind = Kind::meandering_jet;
  MeanderingJetParams jet;           ///< kind meandering_jet
  Vec2 velocity{0.0, 0.0};           ///< kind uniform: (u, v); kind linear: c0
  Eigen::Matrix2d gradient = Eigen::Matrix2d::Zero();  ///< kind linear: [[du_dx, du_dy], [dv_dx, dv_dy]]
  Vec2 origin{0.0, 0.0};             ///< kind linear: p0
  Rect bounds;                       ///< kind linear: coverage; the parser sets it to the domain
};

/// A whole mission, as read from YAML. Units: the planning frame's (dimensionless for the
/// analytic fields).
struct MissionConfig {
  std::string source;                ///< file name, or "<embedded default mission>"
  FieldConfig field;
  double vehicle_speed = 0.5;        ///< vehicle.speed
  ErrorBounds errors;                ///< uncertainty.*
  std::vector<ParameterPoint> interior_points;  ///< uncertainty.interior_points
  Rect domain;                       ///< domain.x, domain.y
  double spacing = 0.1;              ///< graph.spacing
  int connectivity = 16;             ///< graph.connectivity
  std::vector<Rect> forbidden;       ///< graph.forbidden: land rectangles
  SearchSettings search;             ///< search.*
  CostSettings cost;                 ///< cost.*
  RobustSettings robust;             ///< robust.*
  Vec2 start{0.0, 0.0};              ///< mission.start
  Vec2 goal{0.0, 0.0};               ///< mission.goal
  double departure_time = 0.0;       ///< mission.departure_time
  ScanSettings scan;                 ///< scan.* (used by `meander scan`)
};

/// Reads and validates a YAML mission file. Throws ConfigError naming the file, the key and the
/// reason for: an unreadable file, YAML syntax errors, unknown keys, wrong types, missing
/// required keys, values out of range, start or goal outside the domain.
MissionConfig load_mission_config(const std::string& path);

/// The same for YAML text; `source_name` is used in error messages.
MissionConfig parse_mission_config(const std::string& yaml_text, const std::string& source_name);

/// The embedded default mission (the example: jet, RZA*TVE, SP1 to the goal).
const std::string& default_mission_yaml();

/// A commented example configuration listing every key with its default.
const std::string& example_config_yaml();

/// Builds the current field described by `f`.
std::shared_ptr<const CurrentField> make_field(const FieldConfig& f);

/// Builds the planning problem (field, grid with land, uncertainty, settings) for a mission.
/// The grid's cells whose centre lies in (or on the edge of) a graph.forbidden rectangle are land.
/// A MissionConfig from parse_mission_config always builds; one assembled in code that breaks a
/// domain invariant makes the domain constructors throw std::invalid_argument.
PlanningProblem make_problem(const MissionConfig& m);

}  // namespace meander
