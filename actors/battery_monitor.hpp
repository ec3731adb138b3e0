#pragma once
/// The battery monitor: checks every battery reading against the current plan with the glider
/// energy model (domain/energy_model.hpp) and, when the energy left minus the reserve cannot
/// cover the plan's worst case, sends the search coordinator the fallback goal (a recovery
/// point) once and reports the decision. docs/energy.md describes the model and the decision.
///
/// Its messages (`battery_reading`, `plan_published`, `fallback_triggered`, `battery_status`,
/// `rearm_atom`), its settings and its handle (`battery_monitor_actor`) are declared in
/// actors/protocol.hpp (type-ID block `meander_battery`); docs/protocol.md lists them.

#include "actors/protocol.hpp"

namespace meander::actors {

/// Spawns a battery monitor.
///
/// Behaviour:
/// - Keeps the latest accepted reading and the latest accepted plan. A reading older than the
///   latest one, or with a negative or non-finite energy, is counted and dropped. A plan that
///   is not a route (status other than `found`) clears the current plan: nothing to check.
/// - After every accepted reading or plan, when both are known, computes
///   meander::check_energy (worst case). When it is not sufficient, the current plan leads to
///   the primary goal and no fallback decision is active, it sends `goal_update{fallback_goal}`
///   to `coordinator` and `fallback_triggered` to `subscriber`, and the decision becomes
///   active: nothing more is sent however many readings follow.
/// - While the decision is active, plans to the primary goal are stale (published before the
///   coordinator took the new goal) and dropped. A fallback plan that does not fit either is
///   only visible in the status: there is nowhere nearer to go.
/// - `rearm_atom` ends the decision (a new mission goal was set); `get_atom` replies
///   `battery_status`.
///
/// Throws std::invalid_argument when the settings' energy model is invalid or the fallback goal
/// is not finite.
battery_monitor_actor spawn_battery_monitor(caf::actor_system& sys,
                                            const BatteryMonitorSettings& settings,
                                            goal_sink_actor coordinator,
                                            fallback_subscriber_actor subscriber);

}  // namespace meander::actors
