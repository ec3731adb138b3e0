#pragma once
/// Sub-commands of the `meander` executable. Each returns the process exit code:
/// 0 success (route found), 2 bad input (reason on stderr), 3 no route, 1 an I/O failure.

#include <string>
#include <vector>

namespace meander::app {

constexpr int kExitOk = 0;
constexpr int kExitIo = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNoRoute = 3;

struct PlanOptions {
  std::string config_path;  ///< empty: the embedded default mission
  std::string out_dir = "meander-out";
  std::string algorithm;    ///< empty: the config's
  std::string start;        ///< --start LON,LAT (X,Y planar); empty: mission.start
  std::string depart;       ///< --depart ISO|now (a number planar); empty: mission.departure_time
  bool quiet = false;       ///< no progress on stderr (errors still)
  bool verbose = false;     ///< every stage on stderr as it begins and ends
  bool example_config = false;
};
int run_plan(const PlanOptions& o);

struct ScanOptions {
  std::string config_path;
  std::string algorithm;
  std::string start, depart;   ///< as PlanOptions
  bool quiet = false, verbose = false;
  /// {t0, t1}, empty: the config's scan.window. Geographic: ISO 8601 UTC, +6h/+2d/+90m from the
  /// departure, or seconds after it; planar: numbers.
  std::vector<std::string> window;
  int steps = 0;               ///< 0: the config's scan.steps
  std::string out_dir;         ///< empty: print only
};
int run_scan(const ScanOptions& o);

struct BenchOptions {
  std::string which;  ///< paper | throughput | accuracy | forecast | actors
  bool quick = false; ///< fewer repetitions (for smoke tests)
  /// `bench forecast FILE`: time one read of an existing forecast file (empty: the synthetic
  /// benchmark), optionally of a box "LON0,LAT0,LON1,LAT1", depths down to `depth_max` metres
  /// and the file's first `hours` hours (kept as text: bench_command.cpp checks them).
  std::string file, box, depth_max, hours;
};
int run_bench(const BenchOptions& o);

/// `meander bench actors`: the actor runtime's speed-ups and preemption latency (bench_actors.cpp).
int bench_actors(bool quick);

struct ForecastSynthOptions {
  std::string kind = "nj-shelf";  ///< nj-shelf | jet
  std::string layout = "hycom";   ///< hycom | copernicus
  std::string out;                ///< file to write
  int nlon = 0, nlat = 0, ntimes = 0;  ///< jet only: grid size (0: defaults)
};
int run_forecast_synth(const ForecastSynthOptions& o);

/// `meander daemon --config FILE [--check-config]` (daemon_command.cpp, docs/daemon.md): runs
/// until SIGTERM/SIGINT (exit 0); 2 for a bad configuration, 1 when an input cannot be opened.
struct DaemonOptions {
  std::string config_path;   ///< mission YAML with a `daemon:` section
  bool check_config = false; ///< validate the mission and daemon sections and exit (0 or 2)
};
int run_daemon(const DaemonOptions& o);

/// `meander scenario FILE.yaml` (scenario_command.cpp, docs/scenarios.md): runs a mission
/// timeline through the actor runtime on a simulated clock. 0 when it ran to its end (goal,
/// fallback, end time, ...), 3 when it ended because no route exists, 2 bad input, 1 failure.
struct ScenarioOptions {
  std::string scenario_path;
  std::string out_dir = "meander-out";  ///< summary.json (and events.jsonl unless log_path)
  std::string log_path;                 ///< the JSON-lines event log; empty: out_dir/events.jsonl
  double idle_timeout_s = 120.0;        ///< hang guard per runtime input (wall seconds)
};
int run_scenario(const ScenarioOptions& o);

/// `meander evaluate STUDY.yaml` (evaluate_command.cpp, docs/evaluation.md): a study's missions
/// flown closed-loop under forecast error, per strategy. 0 done, 2 bad input, 1 a run or an
/// output failed.
struct EvaluateOptions {
  std::string study_path;
  std::string out_dir = "meander-out";
  int workers = 0;                 ///< parallel runs; 0: one per core
  bool quiet = false;
  double idle_timeout_s = 120.0;   ///< hang guard per runtime input (wall seconds)
  bool workers_given = false;      ///< --workers was given (with --nodes: also run locally)
  // Across machines (apps/evaluate_distributed.*, docs/evaluation.md "Across machines"):
  int serve_port = -1;             ///< --serve PORT: be a worker node (0: any free port); -1: not
  std::string bind = "127.0.0.1";  ///< --serve: the address to listen on
  std::string nodes;               ///< --nodes HOST:PORT,...: coordinate these worker nodes
  double node_timeout_s = 30.0;    ///< a node (or coordinator) silent this long is lost
  std::string tls_dir;             ///< --tls DIR: cert.pem, key.pem, ca.pem (mutual TLS); empty: plain TCP
};
int run_evaluate(const EvaluateOptions& o);

/// `meander calibrate` (calibrate_command.cpp, docs/uncertainty.md): data-derived uncertainty
/// bounds and the coverage they reach, without planning. 0 done, 2 bad input.
struct CalibrateOptions {
  std::string pairs, holdout;          ///< F:A[,F:A...]
  double coverage = 0.95;
  std::string method = "linear";       ///< linear | conformal
  double window_km = 0.0, window_h = 0.0;  ///< a window (both > 0) or none
  std::string forecast, members, truths, statistic = "envelope";
  double quantile = 0.9, scale = 1.0;
  std::string config;                  ///< a mission: its box and depths, or its own calibration
};
int run_calibrate(const CalibrateOptions& o);

/// "model, cores, compiler, build type" of this machine and binary, for benchmark headers.
std::string machine_description();

}  // namespace meander::app
