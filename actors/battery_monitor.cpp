// The battery monitor (see battery_monitor.hpp for the behaviour). Thin: the energy arithmetic
// is meander::check_energy's.

#include "actors/battery_monitor.hpp"

#include <caf/actor_system.hpp>
#include <caf/actor_system_config.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

namespace meander::actors {

namespace {

struct monitor_state {
  BatteryMonitorSettings settings;
  goal_sink_actor coordinator;
  fallback_subscriber_actor subscriber;

  std::optional<battery_reading> reading;
  std::optional<SearchResult> plan;  // found routes only
  battery_status status;
  static inline const char* name = "meander.battery_monitor";
};

using monitor_pointer = battery_monitor_actor::stateful_pointer<monitor_state>;

void evaluate(monitor_pointer self) {
  auto& st = self->state;
  if (!st.reading || !st.plan) return;
  // Both were validated on arrival (reading >= 0 and finite, plan found with a finite arrival
  // no earlier than its departure), so this cannot throw for well-formed input; a plan whose
  // arrival is malformed anyway is dropped rather than taking the monitor down.
  EnergyCheck c;
  try {
    c = check_energy(st.settings.model, st.reading->remaining_wh, *st.plan);
  } catch (const std::invalid_argument&) {
    st.plan.reset();
    st.status.has_plan = false;
    return;
  }
  st.status.check = c;
  st.status.has_check = true;
  if (c.sufficient || st.status.plan_to_fallback || st.status.fallback_active) return;

  st.status.fallback_active = true;
  ++st.status.triggers;
  self->send(st.coordinator, goal_update{st.settings.fallback_goal});
  fallback_triggered report;
  report.time_s = st.reading->time_s;
  report.margin_wh = c.margin_wh;
  report.remaining_wh = c.remaining_wh;
  report.needed_wh = c.needed_wh;
  report.fallback_goal = st.settings.fallback_goal;
  self->send(st.subscriber, std::move(report));
}

void on_reading(monitor_pointer self, const battery_reading& r) {
  auto& st = self->state;
  if (!std::isfinite(r.remaining_wh) || r.remaining_wh < 0.0 || !std::isfinite(r.time_s)) {
    ++st.status.rejected_readings;
    return;
  }
  if (st.reading && r.time_s < st.reading->time_s) {
    ++st.status.stale_readings;
    return;
  }
  st.reading = r;
  ++st.status.readings;
  evaluate(self);
}

void on_plan(monitor_pointer self, plan_published& p) {
  auto& st = self->state;
  if (st.status.fallback_active && !p.to_fallback) {
    ++st.status.stale_plans;
    return;
  }
  ++st.status.plans;
  st.status.plan_to_fallback = p.to_fallback;
  const bool route = p.plan.status == SearchStatus::found;
  st.status.has_plan = route;
  if (route)
    st.plan = std::move(p.plan);
  else
    st.plan.reset();
  evaluate(self);
}

battery_monitor_actor::behavior_type battery_monitor(monitor_pointer self,
                                                     BatteryMonitorSettings settings,
                                                     goal_sink_actor coordinator,
                                                     fallback_subscriber_actor subscriber) {
  self->state.settings = std::move(settings);
  self->state.coordinator = std::move(coordinator);
  self->state.subscriber = std::move(subscriber);
  return {
      [self](const battery_reading& r) { on_reading(self, r); },
      [self](plan_published& p) { on_plan(self, p); },
      [self](rearm_atom) {
        self->state.status.fallback_active = false;
        // The next shortfall is a new decision, made on the next reading or plan.
      },
      [self](get_atom) -> battery_status { return self->state.status; },
  };
}

}  // namespace

battery_monitor_actor spawn_battery_monitor(caf::actor_system& sys,
                                            const BatteryMonitorSettings& settings,
                                            goal_sink_actor coordinator,
                                            fallback_subscriber_actor subscriber) {
  settings.model.validate();
  if (!std::isfinite(settings.fallback_goal.x()) || !std::isfinite(settings.fallback_goal.y()))
    throw std::invalid_argument("battery monitor: the fallback goal must be finite");
  return sys.spawn(battery_monitor, settings, std::move(coordinator), std::move(subscriber));
}

}  // namespace meander::actors
