#pragma once
/// One mission flown closed-loop: a scenario (config/scenario_config.hpp) through the actor
/// runtime (PlanSession) on a simulated clock, the simulated glider (domain/glider_sim.hpp)
/// following each plan through a true current. `meander scenario` runs one and writes its
/// log; `meander evaluate` runs many, on several threads at once, and keeps the results.
///
/// The runner is a loop over "stops": the timeline's events and the periodic surfacings, in
/// time order. Between stops the glider flies the current plan through the true field and its
/// battery drains. At a stop the glider is at the surface: it reports its position (a fix),
/// then the stop's own input (a forecast, a fix, a battery reading, a goal), then, with an
/// energy section, its battery. Each input is followed by wait_idle() and every event the
/// runtime produced is drained before the next input, so the sequence of plans, and therefore
/// every result except the wall-clock figures, depends only on the scenario (the runtime's
/// contract). docs/scenarios.md describes it for users.
///
/// No CAF header: the runtime is behind PlanSession's own interface.

#include "apps/scenario_plot.hpp"
#include "config/scenario_config.hpp"
#include "domain/current_field.hpp"
#include "domain/search.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <vector>

namespace meander::app {

/// The runtime did not become idle within the idle timeout after an input: a hang guard.
struct RuntimeHang : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ClosedLoopOptions {
  /// Wall seconds the runtime may take to settle after one input (RuntimeHang beyond).
  double idle_timeout_s = 120.0;
  /// Where the readable account goes (one line per forecast, plan, drift, the end); null: none.
  std::ostream* narration = nullptr;
  /// Mission times (planning time units) at which the true position is recorded in
  /// ClosedLoopResult::probes, e.g. "where is the glider 12 h after the departure".
  std::vector<double> probe_times;
  /// A replan that finds no route while the glider has one: false (`meander scenario`) ends
  /// the run (outcome no_route); true (`meander evaluate`) keeps the glider on the route it
  /// has, as the vehicle would, and counts it (summary "replans_without_route").
  bool keep_track_on_no_route = false;
};

struct ClosedLoopResult {
  /// summary.json of `meander scenario`: outcome, arrival_time, energy_left_wh, replans, ...;
  /// wall-clock figures only under the key "wall".
  nlohmann::ordered_json summary;
  /// What scenario.svg draws.
  ScenarioPlotData plot;
  /// The first plan the glider followed (a found route), if any: its arrival interval is the
  /// promise the run is judged against.
  std::optional<SearchResult> first_plan;
  /// Per probe time: the glider's true position then (it stays at its goal after arriving);
  /// nullopt when the run ended elsewhere before it (flat battery, no route, left the field).
  std::vector<std::optional<Vec2>> probes;
};

/// Runs scenario `s` with the glider in `truth` (one field per dive profile, as
/// make_truth_fields gives), writing its JSON-lines event log to `log`.
/// Throws RuntimeHang (the runtime did not settle), std::invalid_argument (the runtime refused
/// the mission's settings) and std::runtime_error when `log` cannot be written.
ClosedLoopResult run_closed_loop(const ScenarioConfig& s,
                                 const std::vector<std::shared_ptr<const CurrentField>>& truth,
                                 std::ostream& log, const ClosedLoopOptions& options);

}  // namespace meander::app
