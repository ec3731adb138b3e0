// The current interpolation actor (see current_interpolation.hpp for the behaviour).

#include "actors/current_interpolation.hpp"

#include <caf/actor_system.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>

#include <utility>

namespace meander::actors {

namespace {

struct interpolation_state {
  forecast_update_sink_actor coordinator;
  forecast_snapshot_sink_actor subscriber;
  forecast_snapshot current;  // version 0, null: none yet
  static inline const char* name = "meander.current_interpolation";
};

using interpolation_pointer = current_interpolation_actor::stateful_pointer<interpolation_state>;

void on_snapshot(interpolation_pointer self, const forecast_snapshot& s) {
  auto& st = self->state;
  if (!s.snapshot || !s.snapshot->field || s.version <= st.current.version) return;
  st.current = s;
  if (st.coordinator)
    self->send(st.coordinator, forecast_update{s.version, s.snapshot->field,
                                               s.snapshot->dive_profiles, s.snapshot->graph});
  if (st.subscriber) self->send(st.subscriber, s);
}

current_samples sample(const forecast_snapshot& current, const current_query& q) {
  current_samples out;
  out.version = current.version;
  out.velocities.assign(q.points.size(), Vec2(0.0, 0.0));
  out.statuses.assign(q.points.size(), FieldStatus::outside_space);
  if (!current.snapshot) return out;
  const ForecastSnapshot& s = *current.snapshot;
  const CurrentField* f = nullptr;
  if (q.profile < 0)
    f = s.field.get();
  else if (static_cast<std::size_t>(q.profile) < s.dive_profiles.size())
    f = s.dive_profiles[static_cast<std::size_t>(q.profile)].get();
  else if (q.profile == 0 && s.dive_profiles.empty())
    f = s.field.get();  // a single-profile snapshot's profile 0 is its field
  if (f == nullptr) return out;
  for (std::size_t i = 0; i < q.points.size(); ++i) {
    const current_point& p = q.points[i];
    out.statuses[i] = f->velocity(p.x, p.y, p.t, out.velocities[i]);
  }
  return out;
}

current_interpolation_actor::behavior_type interpolation(interpolation_pointer self,
                                                         forecast_update_sink_actor coordinator,
                                                         forecast_snapshot_sink_actor subscriber) {
  self->state.coordinator = std::move(coordinator);
  self->state.subscriber = std::move(subscriber);
  return {
      [self](const forecast_snapshot& s) { on_snapshot(self, s); },
      [self](const current_query& q) -> current_samples { return sample(self->state.current, q); },
      [self](get_atom) -> forecast_snapshot { return self->state.current; },
      [](idle_atom) { return true; },
  };
}

}  // namespace

current_interpolation_actor spawn_current_interpolation(caf::actor_system& sys,
                                                        forecast_update_sink_actor coordinator,
                                                        forecast_snapshot_sink_actor subscriber) {
  return sys.spawn(interpolation, std::move(coordinator), std::move(subscriber));
}

}  // namespace meander::actors
