// `meander evaluate STUDY.yaml`: many missions flown closed-loop under forecast error, each
// strategy on the same truths, judged against its own promise and the hindsight optimum
// (docs/evaluation.md). The study and its runs are apps/evaluate_study.*; this file runs them
// on worker threads and writes the outputs.
//
// Determinism: every run is a pure function of the study (its truth from a seed derived from
// the study's seed and the run's indices; the closed-loop runner's plans depend only on its
// inputs), results are stored by run index and written in that order, so results.json,
// runs.csv, summary.csv, report.md and the plots are byte-identical for any --workers.
// Wall-clock figures go to timing.csv only.
//
// With --serve the process is a worker node, with --nodes a coordinator of such nodes
// (apps/evaluate_distributed.*): the results come from elsewhere, the outputs are written here
// alike.

#include "apps/commands.hpp"
#include "apps/evaluate_distributed.hpp"
#include "apps/evaluate_report.hpp"
#include "apps/evaluate_study.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

namespace meander::app {

namespace {

namespace fs = std::filesystem;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

int write_outputs(const EvaluateOptions& o, const EvaluationStudy& study, const std::vector<EvaluationJobResult>& results,
                  std::chrono::steady_clock::time_point wall0, int workers);

}  // namespace

int run_evaluate(const EvaluateOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<EvaluationStudy> study;
  try {
    study = std::make_unique<EvaluationStudy>(o.study_path, o.idle_timeout_s);
  } catch (const ConfigError& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ForecastError& e) {
    std::cerr << "meander: " << o.study_path << ": mission: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "meander: " << o.study_path << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  const std::size_t n = study->jobs().size();
  if (!o.tls_dir.empty() && o.serve_port < 0 && o.nodes.empty()) {
    std::cerr << "meander: evaluate: --tls is for --serve or --nodes (a local run has no connection)\n";
    return kExitBadInput;
  }
  if (o.serve_port >= 0) {
    ServeOptions so;
    so.port = o.serve_port;
    so.bind = o.bind;
    so.workers = o.workers;
    so.node_timeout_s = o.node_timeout_s;
    so.tls_dir = o.tls_dir;
    so.quiet = o.quiet;
    return serve_evaluation(*study, o.study_path, so);
  }

  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    std::cerr << "meander: cannot create the output directory " << o.out_dir << ": " << ec.message() << "\n";
    return kExitIo;
  }
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  int workers = o.workers > 0 ? o.workers : static_cast<int>(hw);
  std::vector<EvaluationJobResult> results(n);
  if (!o.nodes.empty()) {
    if (!o.quiet)
      std::cout << "meander evaluate: " << o.study_path << " (" << study->name() << "): " << study->describe()
                << " on the nodes " << o.nodes << (o.workers_given ? " and " + std::to_string(workers) + " workers here" : "")
                << "\n";
    CoordinateOptions co;
    co.nodes = o.nodes;
    co.local_workers = o.workers_given ? workers : 0;
    co.fallback_workers = workers;
    co.node_timeout_s = o.node_timeout_s;
    co.tls_dir = o.tls_dir;
    co.quiet = o.quiet;
    CoordinateStats stats;
    if (const int rc = coordinate_evaluation(*study, co, results, stats); rc != kExitOk) return rc;
    return write_outputs(o, *study, results, wall0, stats.workers);
  }
  if (!o.quiet)
    std::cout << "meander evaluate: " << o.study_path << " (" << study->name() << "): " << study->describe() << " on "
              << workers << " workers\n";

  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      results[i] = study->run(i);
      const std::size_t k = done.fetch_add(1) + 1;
      if (!o.quiet && (k % 10 == 0 || k == n)) {
        std::lock_guard<std::mutex> lock(print);
        std::cerr << "meander: evaluate: " << k << " of " << n << " runs done\n";
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::min<int>(workers, static_cast<int>(n)); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return write_outputs(o, *study, results, wall0, workers);
}

namespace {

int write_outputs(const EvaluateOptions& o, const EvaluationStudy& study, const std::vector<EvaluationJobResult>& results,
                  std::chrono::steady_clock::time_point wall0, int workers) {
  int failures = 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const EvaluationData data = study.assemble(results, wall, workers, failures);
  try {
    write_evaluation(data, o.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return kExitIo;
  }
  if (!o.quiet) {
    std::cout << evaluation_table(data);
    std::cout << "  wrote        " << (fs::path(o.out_dir) / "report.md").string() << ", results.json, runs.csv, "
              << "summary.csv, the plots and timing.csv (" << fixed(data.wall_s, 1) << " s)\n";
  }
  return failures == 0 ? kExitOk : kExitIo;
}

}  // namespace

}  // namespace meander::app
