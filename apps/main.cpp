// meander: the command-line front end. Thin: parses arguments and calls a sub-command.
#include "commands.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

namespace {

const char* const kExitCodes =
    "\nExit codes:\n"
    "  0  success (plan, scan: a route was found)\n"
    "  1  an I/O failure (a file that cannot be written, a disk error)\n"
    "  2  bad input: the message names the file, the key or option, and why\n"
    "  3  no route (plan, scan, scenario): the reason is on stderr and in route.json\n"
    "\nDocumentation: docs/ (config.md for every key, daemon.md, scenarios.md), man meander.";

}  // namespace

int main(int argc, char** argv) {
  using namespace meander::app;
  // Results go to stdout line by line even through a pipe (tee, a supervisor's log).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{"meander: robust time-optimal route planning for underwater gliders "
               "through time-varying, uncertain ocean currents"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "meander 0.1.0");
  app.footer(kExitCodes);

  PlanOptions plan;
  auto* p = app.add_subcommand("plan", "plan one route and write route.json, route.csv, plot.svg");
  p->add_option("--config", plan.config_path, "mission YAML (default: the embedded default mission)");
  p->add_option("--out", plan.out_dir, "output directory")->capture_default_str();
  p->add_option("--algorithm", plan.algorithm,
                "override search.algorithm: TVE, A*TVE, ZTVE, ZA*TVE, RTVE, RA*TVE, RZTVE, RZA*TVE");
  p->add_option("--start", plan.start,
                "start here instead of mission.start: LON,LAT in degrees (X,Y for a planar mission)");
  p->add_option("--depart", plan.depart,
                "depart at this UTC time instead of mission.departure_time: ISO 8601 or 'now' "
                "(a number for a planar mission)");
  p->add_flag("-q,--quiet", plan.quiet, "no progress on stderr (errors are still printed)");
  p->add_flag("-v,--verbose", plan.verbose, "print every stage on stderr as it begins and ends");
  p->add_flag("--example-config", plan.example_config, "print a commented example config and exit");

  ScanOptions scan;
  auto* s = app.add_subcommand("scan", "scan departure times: travel-time curve and optimum");
  s->add_option("--config", scan.config_path, "mission YAML (default: the embedded default mission)");
  s->add_option("--window", scan.window,
                "departure window T0 T1: UTC times (ISO 8601), offsets from the departure (+6h, +2d, "
                "+90m) or seconds after it; a planar mission's time units")
      ->expected(2)
      ->allow_extra_args(false);
  s->add_option("--start", scan.start, "as plan --start");
  s->add_option("--depart", scan.depart, "as plan --depart: the time offsets and seconds of --window count from it");
  s->add_flag("-q,--quiet", scan.quiet, "no progress on stderr");
  s->add_flag("-v,--verbose", scan.verbose, "every stage on stderr");
  s->add_option("--steps", scan.steps, "departures over the window (default: scan.steps)");
  s->add_option("--algorithm", scan.algorithm, "override search.algorithm");
  s->add_option("--out", scan.out_dir, "also write scan.csv into this directory");

  ForecastSynthOptions synth;
  auto* fc = app.add_subcommand("forecast", "forecast file tools");
  fc->require_subcommand(1);
  auto* fs = fc->add_subcommand("synth", "write a deterministic synthetic forecast (netCDF)");
  fs->add_option("--kind", synth.kind, "nj-shelf (New Jersey shelf, 3 days) or jet (analytic jet in metres)")
      ->check(CLI::IsMember({"nj-shelf", "jet"}))
      ->capture_default_str();
  fs->add_option("--layout", synth.layout, "hycom or copernicus")
      ->check(CLI::IsMember({"hycom", "copernicus"}))
      ->capture_default_str();
  fs->add_option("--out", synth.out, "file to write")->required();
  fs->add_option("--nlon", synth.nlon, "jet: longitude points");
  fs->add_option("--nlat", synth.nlat, "jet: latitude points");
  fs->add_option("--ntimes", synth.ntimes, "jet: times");

  ScenarioOptions scenario;
  auto* sc = app.add_subcommand("scenario", "run a scripted mission timeline through the actor runtime "
                                            "on a simulated clock (docs/scenarios.md)");
  sc->add_option("file", scenario.scenario_path, "scenario YAML")->required();
  sc->add_option("--out", scenario.out_dir, "output directory (summary.json, events.jsonl)")
      ->capture_default_str();
  sc->add_option("--log", scenario.log_path, "JSON-lines event log (default: OUT/events.jsonl)");
  sc->add_option("--idle-timeout", scenario.idle_timeout_s,
                 "hang guard: wall seconds the runtime may take per input")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  EvaluateOptions evaluate;
  auto* ev = app.add_subcommand("evaluate", "fly a study's missions closed-loop under forecast error and compare "
                                            "strategies (docs/evaluation.md)");
  ev->add_option("study", evaluate.study_path, "study YAML")->required();
  ev->add_option("--out", evaluate.out_dir, "output directory (report.md, results.json, runs.csv, summary.csv, plots)")
      ->capture_default_str();
  ev->add_option("--workers", evaluate.workers, "runs in parallel (0: one per core); results do not depend on it")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  ev->add_option("--idle-timeout", evaluate.idle_timeout_s, "hang guard: wall seconds the runtime may take per input")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  ev->add_flag("-q,--quiet", evaluate.quiet, "print nothing but errors");
  auto* ev_serve = ev->add_option("--serve", evaluate.serve_port,
                                  "be a worker node: serve the study's runs on this TCP port (0: any free port, "
                                  "printed) until SIGTERM; the coordinator needs the same study")
                       ->check(CLI::Range(0, 65535));
  ev->add_option("--bind", evaluate.bind, "--serve: the address to listen on; not 127.0.0.1 exposes the node "
                                          "to the network, without authentication")
      ->capture_default_str()
      ->needs(ev_serve);
  ev->add_option("--nodes", evaluate.nodes, "coordinate: run the study on these worker nodes, HOST:PORT,HOST:PORT "
                                            "(with --workers N, also N runs here)")
      ->excludes(ev_serve);
  ev->add_option("--tls", evaluate.tls_dir, "--serve, --nodes: TLS, each side proving itself with DIR/cert.pem and "
                                          "DIR/key.pem, signed by DIR/ca.pem (needs libcaf_openssl)");
  ev->add_option("--node-timeout", evaluate.node_timeout_s,
                 "seconds before an unanswered connection or a silent node (or coordinator) is lost")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  CalibrateOptions calibrate;
  auto* cal = app.add_subcommand("calibrate", "current uncertainty bounds from forecast/analysis pairs or an "
                                              "ensemble, and the coverage they reach (docs/uncertainty.md)");
  cal->add_option("--pairs", calibrate.pairs, "calibration pairs FORECAST:ANALYSIS[,FORECAST:ANALYSIS...]");
  cal->add_option("--holdout", calibrate.holdout, "held-out pairs to check the bounds on, same form");
  cal->add_option("--coverage", calibrate.coverage, "fraction of errors the bound covers, in (0, 1)")
      ->capture_default_str();
  cal->add_option("--method", calibrate.method, "pairs: linear (numpy's quantile) or conformal (ceil((n+1)q)-th)")
      ->capture_default_str();
  cal->add_option("--window-km", calibrate.window_km, "pairs: average the error along tracks this long (km) ...");
  cal->add_option("--window-h", calibrate.window_h, "... flown in this time (h); both or neither");
  cal->add_option("--forecast", calibrate.forecast, "ensemble: the planning forecast the members spread about");
  cal->add_option("--members", calibrate.members, "ensemble: member files M1,M2,...");
  cal->add_option("--statistic", calibrate.statistic, "ensemble: envelope | quantile")->capture_default_str();
  cal->add_option("--quantile", calibrate.quantile, "ensemble quantile statistic: the quantile, in (0, 1]");
  cal->add_option("--scale", calibrate.scale, "ensemble: multiply the half-width (uncertainty.current), > 0");
  cal->add_option("--truths", calibrate.truths, "ensemble: truth files on the forecast's grid to measure coverage on");
  cal->add_option("--config", calibrate.config,
                  "a forecast mission: read only its box and depths; alone, a calibrated mission's own derivation");

  DaemonOptions daemon;
  auto* dm = app.add_subcommand("daemon", "run onboard: watch forecasts, read telemetry, write plans and status.json");
  dm->add_option("--config", daemon.config_path, "mission YAML with a daemon: section (docs/daemon.md)")->required();
  dm->add_flag("--check-config", daemon.check_config, "validate the mission and daemon sections and exit");

  BenchOptions bench;
  auto* b = app.add_subcommand("bench", "print benchmark figures");
  b->add_option("which", bench.which, "paper | throughput | accuracy | forecast | actors")
      ->required()
      ->check(CLI::IsMember({"paper", "throughput", "accuracy", "forecast", "actors"}));
  b->add_option("file", bench.file,
                "forecast only: time one read of this existing forecast file (as meander plan reads it), "
                "its peak memory and the chunking of its velocity variables");
  b->add_flag("--quick", bench.quick, "fewer repetitions (smoke test; figures less stable)");
  b->add_option("--box", bench.box, "forecast FILE: read only the box LON0,LAT0,LON1,LAT1 (degrees)");
  b->add_option("--depth-max", bench.depth_max, "forecast FILE: read depths down to M metres (and one level below)");
  b->add_option("--hours", bench.hours, "forecast FILE: read the file's first H hours");

  std::string help_topic;
  auto* h = app.add_subcommand("help", "print this help, or a command's: meander help plan");
  h->add_option("command", help_topic, "plan, scan, forecast, scenario, evaluate, calibrate, daemon or bench");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  if (h->parsed()) {
    if (help_topic.empty()) {
      // Not app.help(): after parsing it gives the selected sub-command's (help's own) help.
      std::cout << app.get_formatter()->make_help(&app, "meander", CLI::AppFormatMode::Normal);
      return kExitOk;
    }
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      if (sub->get_name() == help_topic && sub != h) {
        std::cout << sub->help("meander");
        return kExitOk;
      }
    std::cerr << "meander: help: no command '" << help_topic
              << "' (commands: plan, scan, forecast, scenario, evaluate, calibrate, daemon, bench)\n";
    return kExitBadInput;
  }
  try {
    if (p->parsed()) return run_plan(plan);
    if (s->parsed()) return run_scan(scan);
    if (b->parsed()) return run_bench(bench);
    if (sc->parsed()) return run_scenario(scenario);
    if (ev->parsed()) {
      evaluate.workers_given = ev->count("--workers") > 0;
      return run_evaluate(evaluate);
    }
    if (dm->parsed()) return run_daemon(daemon);
    if (cal->parsed()) return run_calibrate(calibrate);
    if (fs->parsed()) return run_forecast_synth(synth);
  } catch (const std::exception& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return kExitIo;
  }
  return kExitBadInput;
}
