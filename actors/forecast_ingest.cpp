// The forecast ingestion actor (see forecast_ingest.hpp for the behaviour). Thin: the reading
// and building is make_forecast_snapshot's.

#include "config/problem_builder.hpp"
#include "actors/forecast_ingest.hpp"

#include <caf/actor_system.hpp>
#include <caf/actor_system_config.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>

#include <exception>
#include <stdexcept>
#include <utility>

namespace meander::actors {

namespace {

struct ingest_state {
  std::shared_ptr<const MissionConfig> mission;
  forecast_snapshot_sink_actor sink;
  forecast_rejected_sink_actor rejections;
  ingest_status status;
  static inline const char* name = "meander.forecast_ingest";
};

using ingest_pointer = forecast_ingest_actor::stateful_pointer<ingest_state>;

std::string default_label(const forecast_load& r) {
  if (!r.label.empty()) return r.label;
  if (r.files.empty()) return r.analytic ? to_string(r.analytic->kind) : "no forecast";
  std::string out;
  for (std::size_t i = 0; i < r.files.size(); ++i) out += (i > 0 ? ", " : "") + r.files[i];
  return out;
}

void on_load(ingest_pointer self, const forecast_load& r) {
  auto& st = self->state;
  ForecastSnapshot s;
  try {
    if (!r.files.empty())
      s = make_forecast_snapshot(*st.mission, r.files, r.coverage_time_s, r.label);
    else if (r.analytic)
      s = make_forecast_snapshot(*st.mission, *r.analytic, r.label);
    else
      throw std::invalid_argument("a forecast needs files or an analytic field");
  } catch (const std::exception& e) {
    // Whatever went wrong is about this forecast only: report it and keep the old snapshot.
    ++st.status.rejected;
    if (st.rejections) self->send(st.rejections, forecast_rejected{default_label(r), r.files, e.what()});
    return;
  }
  s.id.version = ++st.status.loaded;
  if (st.sink)
    self->send(st.sink, forecast_snapshot{s.id.version,
                                          std::make_shared<const ForecastSnapshot>(std::move(s))});
}

forecast_ingest_actor::behavior_type ingest(ingest_pointer self,
                                            std::shared_ptr<const MissionConfig> mission,
                                            forecast_snapshot_sink_actor sink,
                                            forecast_rejected_sink_actor rejections) {
  self->state.mission = std::move(mission);
  self->state.sink = std::move(sink);
  self->state.rejections = std::move(rejections);
  return {
      [self](const forecast_load& r) { on_load(self, r); },
      [self](get_atom) -> ingest_status { return self->state.status; },
      [](idle_atom) { return true; },
  };
}

}  // namespace

forecast_ingest_actor spawn_forecast_ingest(caf::actor_system& sys,
                                            std::shared_ptr<const MissionConfig> mission,
                                            forecast_snapshot_sink_actor sink,
                                            forecast_rejected_sink_actor rejections,
                                            IngestThread thread) {
  if (!mission) throw std::invalid_argument("forecast ingestion: the mission is null");
  if (thread == IngestThread::detached)
    return sys.spawn<caf::detached>(ingest, std::move(mission), std::move(sink), std::move(rejections));
  return sys.spawn(ingest, std::move(mission), std::move(sink), std::move(rejections));
}

}  // namespace meander::actors
