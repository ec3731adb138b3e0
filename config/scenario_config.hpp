#pragma once
/// Scripted scenarios: the YAML file format of `meander scenario` (docs/scenarios.md documents
/// every key). A scenario names a mission, the "true" current the simulated glider really moves
/// in, the simulation's settings, and a timeline of events at mission times (a new forecast, a
/// position fix, a battery reading, a new goal).
///
/// Strict like the mission format (config/mission_config.hpp): unknown keys, wrong types,
/// out-of-range values and times that do not increase are ConfigError, reading
/// "<file>: <key>: <reason> (line N)" with the full key (`timeline[2].forecast.B0`).
///
/// Times: planning time units of the mission (the analytic fields' own time; seconds after
/// `mission.departure_time` for a geographic mission, where UTC text is accepted too).
/// Positions: planning frame; a geographic mission writes them {lon, lat}.

#include "config/mission_config.hpp"
#include "config/problem_builder.hpp"
#include "domain/enum_names.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// A current given in a scenario: a new forecast of the timeline, or the truth.
struct ScenarioField {
  std::vector<std::string> files;       ///< netCDF paths (resolved); when empty, `analytic`
  std::optional<FieldConfig> analytic;  ///< kind meandering_jet, uniform or linear
  std::string label;                    ///< names it in logs ("" : the runtime's own naming)
  std::string description;              ///< one line for logs: "mission field", file names, ...
};

/// The field the simulated glider really moves in: `field`, times `scale`, plus `offset`.
struct ScenarioTruth {
  ScenarioField field;       ///< default: the mission's own field
  double scale = 1.0;        ///< multiplies the current (finite)
  Vec2 offset{0.0, 0.0};     ///< added to the current, velocity units (finite)
};

struct ScenarioSimulation {
  double step = 0.0;               ///< longest integration step, time units (> 0)
  double end_time = 0.0;           ///< the scenario ends here at the latest, time units
  double arrival_tolerance = 0.0;  ///< waypoint reached within this, length units (> 0)
  /// The glider surfaces every this many time units after the start: a position fix (its
  /// simulated position) and, with an energy section, a battery reading. 0: only at events.
  double surface_period = 0.0;
  /// Battery energy at the start, Wh (required with a mission energy section, else absent).
  std::optional<double> battery_wh;
};

/// One entry of the timeline.
struct ScenarioEvent {
  enum class Kind { forecast, position, battery, goal };
  Kind kind = Kind::forecast;
  double time = 0.0;        ///< when, planning time units
  std::size_t index = 0;    ///< its index in `timeline`
  int line = 0;             ///< its line in the scenario file (1-based; 0 unknown)
  ScenarioField forecast;   ///< kind forecast
  /// kind position: the fix (planning frame); nullopt: the simulated position at that time.
  std::optional<Vec2> position;
  double battery_wh = 0.0;  ///< kind battery: remaining energy (>= 0)
  Vec2 goal{0.0, 0.0};      ///< kind goal (planning frame)
  Vec2 lonlat{0.0, 0.0};    ///< geographic missions: the position or goal as written (degrees)
};
/// "forecast", "position", "battery", "goal": the timeline keys and the event log's names.
const char* to_string(ScenarioEvent::Kind k) noexcept;
template <>
std::optional<ScenarioEvent::Kind> from_string<ScenarioEvent::Kind>(std::string_view text) noexcept;

struct ScenarioConfig {
  std::string source;        ///< the scenario file's name
  std::string name;          ///< `name`, or the file's stem
  std::string mission_file;  ///< `mission.file` as resolved ("" : inline mission)
  MissionConfig mission;     ///< the mission after `mission.set`
  ScenarioTruth truth;
  ScenarioSimulation simulation;
  std::vector<ScenarioEvent> timeline;  ///< strictly increasing times

  /// When the glider starts from mission.start: mission.departure_time (0 for geographic).
  double start_time() const noexcept { return mission.departure_time; }
};

/// Reads and validates a scenario file; the mission file and forecast files it names are
/// relative to its folder. Throws ConfigError naming the file, the key and the reason (an
/// error inside the mission file names that file too). Forecast files must exist but are not
/// opened here (the runtime ingests them; an unusable one is a forecast_rejected event, as on
/// the vehicle, not a bad scenario).
ScenarioConfig load_scenario_config(const std::string& path);

/// The same for YAML text; `source_name` is used in messages and its folder resolves paths.
ScenarioConfig parse_scenario_config(const std::string& yaml_text, const std::string& source_name);

/// The `mission` of a document that writes it as a scenario does (a mission file name, or
/// {file, override}), read as a scenario reads it (relative paths from `source_name`'s folder).
/// For other formats that embed a scenario's mission (evaluation studies). Throws ConfigError
/// naming `source_name` and the key `mission...`; other top-level keys are not looked at.
MissionConfig read_scenario_mission(const std::string& document_text, const std::string& source_name);

/// The true current of scenario `s`, one field per dive profile of the mission (one field for
/// an analytic truth): the mission's field or the truth's, through PerturbedField when scale or
/// offset differ from 1 and 0. For netCDF files this reads them (make_forecast_snapshot) and
/// throws what it throws (ForecastError, ConfigError) for files it cannot use.
std::vector<std::shared_ptr<const CurrentField>> make_truth_fields(const ScenarioConfig& s);

}  // namespace meander
