#pragma once
/// The battery monitor: checks every battery reading against the current plan with the glider
/// energy model (domain/energy_model.hpp) and, when the energy left minus the reserve cannot
/// cover the plan's worst case, sends the search coordinator the fallback goal (a recovery
/// point) once and reports the decision. docs/energy.md describes the model and the decision.
///
/// | Actor | Receives | Replies / sends |
/// |---|---|---|
/// | battery monitor | `battery_reading`, `plan_published`, `rearm_atom`, `get_atom` | sends `goal_update` to the coordinator and `fallback_triggered` to its subscriber (once per decision); replies `battery_status` |
/// | fallback subscriber | `fallback_triggered` | — |
///
/// Its messages have their own type-ID block (`meander_battery`, from
/// caf::first_custom_type_id + 200), separate from protocol.hpp's `meander` block (from
/// caf::first_custom_type_id). Like protocol.hpp's, every payload is local-only
/// (`CAF_ALLOW_UNSAFE_MESSAGE_TYPE`, no `inspect`): none may cross the network.

#include "actors/protocol.hpp"
#include "domain/energy_model.hpp"

#include <caf/allowed_unsafe_message_type.hpp>
#include <caf/atom.hpp>
#include <caf/fwd.hpp>
#include <caf/replies_to.hpp>
#include <caf/type_id.hpp>
#include <caf/typed_actor.hpp>

#include <cstdint>

namespace meander::actors {

/// A battery reading: `remaining_wh` left in the battery at mission time `time_s` (s).
struct battery_reading {
  double time_s = 0.0;
  double remaining_wh = 0.0;
};

/// A plan that the vehicle now follows. `to_fallback` says whether it leads to the fallback
/// goal (set by whoever forwards the coordinator's plans; the coordinator does not know).
struct plan_published {
  SearchResult plan;
  bool to_fallback = false;
};

/// The monitor's decision to divert to the fallback goal, sent once per decision.
struct fallback_triggered {
  double time_s = 0.0;        ///< of the reading the decision was made on (s)
  double margin_wh = 0.0;     ///< remaining - reserve - needed (< 0)
  double remaining_wh = 0.0;  ///< as read
  double needed_wh = 0.0;     ///< worst-case energy of the plan that no longer fits
  Vec2 fallback_goal{0.0, 0.0};  ///< planning frame
};

/// What the monitor knows (for status, heartbeats and tests).
struct battery_status {
  bool has_check = false;       ///< `check` holds a result (a reading and a route were known)
  EnergyCheck check;            ///< the last check made
  bool has_plan = false;        ///< a route is current (the last plan accepted was found)
  bool plan_to_fallback = false;  ///< the current plan leads to the fallback goal
  bool fallback_active = false;   ///< the fallback decision has been made (until rearm_atom)
  std::uint64_t readings = 0;         ///< readings accepted
  std::uint64_t stale_readings = 0;   ///< older than the latest accepted one, dropped
  std::uint64_t rejected_readings = 0;  ///< negative or non-finite energy, dropped
  std::uint64_t plans = 0;            ///< plans accepted
  std::uint64_t stale_plans = 0;      ///< plans to the primary goal after the fallback decision
  std::uint64_t triggers = 0;         ///< fallback decisions made
};

/// The monitor's configuration.
struct BatteryMonitorSettings {
  GliderEnergyModel model;
  Vec2 fallback_goal{0.0, 0.0};  ///< the recovery point, planning frame
};

}  // namespace meander::actors

CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::battery_reading)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::plan_published)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::fallback_triggered)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::battery_status)

CAF_BEGIN_TYPE_ID_BLOCK(meander_battery, caf::first_custom_type_id + 200)
  CAF_ADD_TYPE_ID(meander_battery, (meander::actors::battery_reading))
  CAF_ADD_TYPE_ID(meander_battery, (meander::actors::plan_published))
  CAF_ADD_TYPE_ID(meander_battery, (meander::actors::fallback_triggered))
  CAF_ADD_TYPE_ID(meander_battery, (meander::actors::battery_status))
  /// The operator set a new mission goal: a later shortfall may trigger a new fallback decision.
  CAF_ADD_ATOM(meander_battery, meander::actors, rearm_atom, "batt_rearm")
CAF_END_TYPE_ID_BLOCK(meander_battery)

namespace meander::actors {

/// Where the monitor sends the fallback goal: the search coordinator (any actor that accepts
/// `goal_update`; a search_coordinator_actor converts to it).
using goal_sink_actor = caf::typed_actor<caf::reacts_to<goal_update>>;

/// Receives every fallback decision.
using fallback_subscriber_actor = caf::typed_actor<caf::reacts_to<fallback_triggered>>;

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
using battery_monitor_actor =
    caf::typed_actor<caf::reacts_to<battery_reading>, caf::reacts_to<plan_published>,
                     caf::reacts_to<rearm_atom>,
                     caf::replies_to<get_atom>::with<battery_status>>;

/// Throws std::invalid_argument when the settings' energy model is invalid or the fallback goal
/// is not finite.
battery_monitor_actor spawn_battery_monitor(caf::actor_system& sys,
                                            const BatteryMonitorSettings& settings,
                                            goal_sink_actor coordinator,
                                            fallback_subscriber_actor subscriber);

/// Announces the `meander_battery` block. Call once per actor_system_config, next to
/// register_meander_types, before constructing the system.
void register_battery_types(caf::actor_system_config& cfg);

}  // namespace meander::actors
