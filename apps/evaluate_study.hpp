#pragma once
/// One evaluation study ready to run (docs/evaluation.md): the study file read, its mission's
/// forecast and truth files loaded, its missions drawn, and its runs listed. Each run is a pure
/// function of the study and its index, so any number of threads (`meander evaluate
/// --workers`) or processes can run any subset, and the results, put back in index order,
/// are the same. No CAF header.

#include "apps/evaluate_report.hpp"
#include "domain/evaluation.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace meander::app {

struct EvaluationJob {
  std::size_t mission = 0, level = 0, realisation = 0;
  Strategy strategy = Strategy::hindsight;
};

struct EvaluationJobResult {
  RunOutcome run;
  double wall_s = 0.0;  ///< wall seconds (timing.csv only)
  std::string error;    ///< the run could not be made (e.g. the runtime hung); empty when it ran
  std::string node;     ///< where it ran, "host:port" of a worker node; empty: this process (timing.csv only)
};

class EvaluationStudy {
 public:
  /// Reads `study_path` and everything it names. Throws ConfigError (bad study or mission),
  /// ForecastError (an unusable forecast or truth file) and std::invalid_argument.
  EvaluationStudy(const std::string& study_path, double idle_timeout_s);
  ~EvaluationStudy();
  EvaluationStudy(const EvaluationStudy&) = delete;
  EvaluationStudy& operator=(const EvaluationStudy&) = delete;

  /// Every run, mission-major, then level, truth, strategy (the hindsight run of each
  /// (mission, level, truth) is always among them).
  const std::vector<EvaluationJob>& jobs() const noexcept;
  /// Runs job `index` (thread-safe; never throws: a failure is the result's `error`).
  EvaluationJobResult run(std::size_t index) const noexcept;
  /// The outputs' data from one result per job, in job order. Failed runs are kept (marked)
  /// and counted in `failures`.
  EvaluationData assemble(const std::vector<EvaluationJobResult>& results, double wall_s, int workers,
                          int& failures) const;
  /// "N missions x L error levels x T truths x S strategies = J runs".
  std::string describe() const;
  const std::string& name() const noexcept;
  /// A fingerprint of the study file's text and the job list: two processes agree on it only
  /// when they run the same study.
  std::uint64_t fingerprint() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A job result as one line of JSON text and back (doubles round-trip exactly), for sending it
/// between processes. job_result_from_json throws std::invalid_argument for text that is not
/// one.
std::string job_result_to_json(const EvaluationJobResult& r);
EvaluationJobResult job_result_from_json(const std::string& text);

}  // namespace meander::app
