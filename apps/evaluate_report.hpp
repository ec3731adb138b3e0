#pragma once
/// The outputs of `meander evaluate` (docs/evaluation.md): results.json, runs.csv, summary.csv,
/// report.md with three SVG plots, and timing.csv. Everything but timing.csv is a function of
/// the runs' outcomes alone (no wall clock), so a study gives byte-identical files for any
/// worker count.

#include "domain/evaluation.hpp"

#include <optional>
#include <string>
#include <vector>

namespace meander::app {

struct EvaluationRun {
  std::size_t mission = 0, level = 0, realisation = 0;
  Strategy strategy = Strategy::hindsight;
  RunOutcome outcome;
  RunMeasures measures;
  std::optional<double> optimum;  ///< the hindsight arrival of the same mission and truth
  double wall_s = 0.0;            ///< timing.csv only
  std::string node;               ///< timing.csv only: the worker node that ran it; empty: this process
  std::string error;              ///< a run that could not be made
};

struct EvaluationData {
  std::string study, source;
  bool geographic = false;
  double time_unit_s = 1.0;  ///< hours are shown for geographic studies (3600), else 1
  std::vector<std::string> levels;    ///< labels, in the study's order
  std::vector<std::string> missions;  ///< names
  std::vector<std::string> mission_notes;  ///< per mission: "start -> goal, distance" for people
  std::vector<Strategy> strategies;   ///< as listed in the study
  std::vector<EvaluationRun> runs;    ///< mission-major, then level, truth, strategy
  double wall_s = 0.0;
  int workers = 1;
  /// The mission's uncertainty as planned ("uncertainty calibrated from ..."; empty: not shown).
  std::string uncertainty;
  /// The coverage the mission's bounds were calibrated for (current_mode calibrated): the
  /// report judges every robust strategy's interval coverage against it; empty: no target.
  std::optional<double> coverage_target;
};

/// The aggregate of one strategy at one level.
Aggregate aggregate_of(const EvaluationData& d, Strategy s, std::size_t level);

/// Writes every output into `dir` (which exists). Throws std::runtime_error naming a file it
/// cannot write.
void write_evaluation(const EvaluationData& d, const std::string& dir);

/// The summary table for stdout: per level and strategy, success, arrival ratio, coverage.
std::string evaluation_table(const EvaluationData& d);

/// The SVG plots (also written by write_evaluation): a rate (success, interval coverage or
/// position coverage) against the error level, one line per strategy; and the distribution of
/// arrival ratios per strategy and level.
std::string plot_rate_svg(const EvaluationData& d, const std::string& what);
std::string plot_ratio_svg(const EvaluationData& d);

}  // namespace meander::app
