#pragma once
/// Evaluation studies: the YAML file format of `meander evaluate` (docs/evaluation.md documents
/// every key). A study names a mission (as a scenario does), the missions to fly (listed, or
/// start/goal pairs sampled in boxes with a seed), a truth model (the forecast plus a random
/// error field at several error levels, or other files as the truth), the strategies to
/// compare and the simulation's settings.
///
/// Strict like the mission and scenario formats: unknown keys, wrong types and out-of-range
/// values are ConfigError "<file>: <key>: <reason> (line N)". Each run of a study is a scenario
/// (config/scenario_config.hpp) built by study_scenario(), read by the scenario parser itself,
/// so every mission and simulation check applies to it.

#include "config/mission_config.hpp"
#include "config/scenario_config.hpp"
#include "domain/evaluation.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// One start/goal pair of a study (planning frame; lon/lat as written for geographic missions).
struct StudyMission {
  std::string name;  ///< "m0", "m1", ... or `missions[i].name`
  Vec2 start{0.0, 0.0};
  Vec2 goal{0.0, 0.0};
};

/// Start/goal pairs drawn uniformly in boxes (planning frame), reproducibly from `seed`.
struct StudySample {
  int count = 0;
  Rect start_box;  ///< x: [xmin, xmax], y: [ymin, ymax] (planning frame)
  Rect goal_box;
  double min_distance = 0.0;  ///< length units: start and goal at least this far apart
  std::uint64_t seed = 1;
};

struct StudyTruth {
  enum class Kind { error_field, files };
  Kind kind = Kind::error_field;
  /// error_field: the RMS of each error component per level, in velocity units (for `relative`
  /// given as fractions of the forecast's max speed and converted by the runner).
  std::vector<double> rms;
  bool rms_relative = false;
  double length_scale = 0.0;  ///< decorrelation length, length units (m for geographic)
  double time_scale = 0.0;    ///< decorrelation time, time units (s for geographic)
  int realisations = 1;       ///< random truths per mission and level
  /// The error from a stream function (rotational, eddy-like) instead of independent u and v
  /// (domain/error_field.hpp, docs/error_model.md).
  bool divergence_free = false;
  std::uint64_t seed = 1;
  /// files: netCDF files read with the mission's field settings as the truth (one level).
  std::vector<std::string> files;
  std::string files_label;  ///< names that level in the report ("hindcast.nc")
};

struct StudyConfig {
  std::string source;  ///< the study file
  std::string name;
  MissionConfig mission;  ///< the study's mission as written (its own start and goal)
  std::vector<StudyMission> missions;   ///< listed (empty when sampled)
  std::optional<StudySample> sample;    ///< sampled (drawn by the runner, which knows land)
  StudyTruth truth;
  std::vector<Strategy> strategies;
  /// Where the glider's position is judged against the first plan's prediction: this long
  /// after the departure (time units; geographic from `position_after_h`).
  double position_after = 0.0;
  /// The predicted box is grown by this on every side (length units; default the simulator's
  /// arrival tolerance).
  double position_margin = 0.0;
  /// The scenario parts every run shares, as YAML text (internal to study_scenario()).
  std::string mission_yaml;
  std::string simulation_yaml;
};

/// Reads and validates a study file. The mission file and forecast files it names are relative
/// to its folder. Throws ConfigError naming the file, the key and the reason.
StudyConfig load_study_config(const std::string& path);
/// The same for YAML text; `source_name` is used in messages and its folder resolves paths.
StudyConfig parse_study_config(const std::string& yaml_text, const std::string& source_name);

/// The scenario of one run: the study's mission flown from `m.start` to `m.goal` with
/// strategy `s` (its algorithm, and surfacing only when it replans), one forecast event (the
/// mission's own field) at the departure. Throws ConfigError as the scenario parser does (a
/// start or goal outside the domain names `missions[i]`). `straight` and `hindsight` are not
/// flown through the runtime; for them this gives the nominal scenario (its mission and
/// simulation settings).
ScenarioConfig study_scenario(const StudyConfig& study, const StudyMission& m, Strategy s,
                              std::size_t mission_index);

}  // namespace meander
