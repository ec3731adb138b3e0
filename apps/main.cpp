// meander: the command-line front end. Thin: parses arguments and calls a sub-command.
#include "commands.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  using namespace meander::app;
  CLI::App app{"meander: robust time-optimal route planning for underwater gliders "
               "through time-varying, uncertain ocean currents"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "meander 0.1.0");

  PlanOptions plan;
  auto* p = app.add_subcommand("plan", "plan one route and write route.json, route.csv, plot.svg");
  p->add_option("--config", plan.config_path, "mission YAML (default: the embedded default mission)");
  p->add_option("--out", plan.out_dir, "output directory")->capture_default_str();
  p->add_option("--algorithm", plan.algorithm,
                "override search.algorithm: TVE, A*TVE, ZTVE, ZA*TVE, RTVE, RA*TVE, RZTVE, RZA*TVE");
  p->add_flag("--example-config", plan.example_config, "print a commented example config and exit");

  ScanOptions scan;
  auto* s = app.add_subcommand("scan", "scan departure times: travel-time curve and optimum");
  s->add_option("--config", scan.config_path, "mission YAML (default: the embedded default mission)");
  s->add_option("--window", scan.window, "departure window T0 T1 (time units)")->expected(2);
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

  DaemonOptions daemon;
  auto* dm = app.add_subcommand("daemon", "run onboard: watch forecasts, read telemetry, write plans and status.json");
  dm->add_option("--config", daemon.config_path, "mission YAML with a daemon: section (docs/daemon.md)")->required();
  dm->add_flag("--check-config", daemon.check_config, "validate the mission and daemon sections and exit");

  BenchOptions bench;
  auto* b = app.add_subcommand("bench", "print benchmark figures");
  b->add_option("which", bench.which, "paper | throughput | accuracy | forecast | actors")
      ->required()
      ->check(CLI::IsMember({"paper", "throughput", "accuracy", "forecast", "actors"}));
  b->add_flag("--quick", bench.quick, "fewer repetitions (smoke test; figures less stable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (p->parsed()) return run_plan(plan);
    if (s->parsed()) return run_scan(scan);
    if (b->parsed()) return run_bench(bench);
    if (sc->parsed()) return run_scenario(scenario);
    if (dm->parsed()) return run_daemon(daemon);
    if (fs->parsed()) return run_forecast_synth(synth);
  } catch (const std::exception& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return kExitIo;
  }
  return kExitBadInput;
}
