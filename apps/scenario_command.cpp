// `meander scenario FILE.yaml`: a mission timeline through the actor runtime on a simulated
// clock (docs/scenarios.md). The runner itself is apps/closed_loop.* (shared with `meander
// evaluate`); this file reads the scenario, runs it and writes the log, summary and picture.

#include "apps/closed_loop.hpp"
#include "apps/commands.hpp"
#include "apps/report.hpp"
#include "config/scenario_config.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace meander::app {

namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int run_scenario(const ScenarioOptions& o) {
  ScenarioConfig s;
  try {
    s = load_scenario_config(o.scenario_path);
  } catch (const ConfigError& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "meander: " << o.scenario_path << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  std::vector<std::shared_ptr<const CurrentField>> truth;
  try {
    truth = make_truth_fields(s);
  } catch (const std::exception& e) {  // ConfigError, ForecastError, invalid_argument
    std::cerr << "meander: " << o.scenario_path << ": truth.field: the true field cannot be built: " << e.what()
              << "\n";
    return kExitBadInput;
  }

  const std::string log_path = o.log_path.empty() ? (fs::path(o.out_dir) / "events.jsonl").string() : o.log_path;
  const std::string summary_path = (fs::path(o.out_dir) / "summary.json").string();
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    std::cerr << "meander: cannot create the output directory " << o.out_dir << ": " << ec.message() << "\n";
    return kExitIo;
  }
  if (const fs::path parent = fs::path(log_path).parent_path(); !parent.empty()) fs::create_directories(parent, ec);
  std::ofstream log(log_path, std::ios::binary | std::ios::trunc);
  if (!log) {
    std::cerr << "meander: cannot write the event log " << log_path << "\n";
    return kExitIo;
  }

  std::cout << "meander scenario: " << o.scenario_path << " (" << s.name << ")\n";
  std::cout << "  mission      " << (s.mission_file.empty() ? std::string("inline") : s.mission_file) << ", "
            << name(s.mission.search.algorithm) << "\n";
  std::cout << "  truth        " << s.truth.field.description;
  if (s.truth.scale != 1.0 || s.truth.offset != Vec2(0.0, 0.0))
    std::cout << " x " << s.truth.scale << " + (" << s.truth.offset.x() << ", " << s.truth.offset.y() << ")";
  std::cout << "\n";

  json summary;
  std::string picture;  // scenario.svg
  try {
    ClosedLoopOptions clo;
    clo.idle_timeout_s = o.idle_timeout_s;
    clo.narration = &std::cout;
    ClosedLoopResult r = run_closed_loop(s, truth, log, clo);
    summary = std::move(r.summary);
    ScenarioPlotData& d = r.plot;
    d.outcome = summary["outcome"].get<std::string>() + ": " + summary["message"].get<std::string>();
    picture = plot_scenario_svg(d);
  } catch (const RuntimeHang& e) {
    std::cerr << "meander: " << o.scenario_path << ": " << e.what() << "\n";
    return kExitIo;
  } catch (const std::invalid_argument& e) {  // the runtime refused the mission's settings
    std::cerr << "meander: " << o.scenario_path << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  log.close();
  const std::string picture_path = (fs::path(o.out_dir) / "scenario.svg").string();
  try {
    write_file_atomic(summary_path, summary.dump(2) + "\n");
    write_file_atomic(picture_path, picture);
  } catch (const std::exception& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return kExitIo;
  }
  const std::string outcome = summary["outcome"].get<std::string>();
  std::cout << "  outcome      " << outcome << ": " << summary["message"].get<std::string>() << "\n";
  if (!summary["energy_left_wh"].is_null())
    std::cout << "  energy left  " << fixed(summary["energy_left_wh"].get<double>(), 1) << " Wh\n";
  std::cout << "  replans      " << summary["replans"].get<std::uint64_t>() << " (plans "
            << summary["plans"].get<std::uint64_t>() << ", fallback decisions "
            << summary["fallback_decisions"].get<std::uint64_t>() << ")\n";
  std::cout << "  wrote        " << log_path << ", " << summary_path << ", " << picture_path << "\n";
  return outcome == "no_route" ? kExitNoRoute : kExitOk;
}

}  // namespace meander::app
