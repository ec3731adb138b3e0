// PlannerRuntime (see runtime.hpp): one actor system with the costing pool, the search
// coordinator, forecast ingestion, current interpolation, the battery monitor and a relay that
// turns what they do into RuntimeEvents.
//
// Wiring (every arrow a message):
//
//   load_forecast  -> ingest --forecast_snapshot--> interpolation --forecast_update--> coordinator
//                        \--forecast_rejected--> relay      \--forecast_snapshot--> relay
//   position_fix, set_goal, battery_reading -> relay -> coordinator / battery monitor
//   coordinator --plan_result--> relay --plan_published--> battery monitor
//   battery monitor --goal_update (fallback), fallback_triggered--> relay -> coordinator
//
// The relay is the only sender of mission changes to the coordinator besides the interpolation
// actor's forecast updates, so their order is the order the inputs were made. The first
// snapshot becomes the relay's plan_request (the coordinator ignores forecast updates before
// one); later snapshots are also re-sent by the relay as forecast_update, which is harmless
// (the coordinator ignores versions it already has) and closes the race in which the
// interpolation actor's update overtakes the relay's plan_request.
//
// wait_idle is race-free by causality, not by timing: it asks the ingestion actor, then the
// interpolation actor, then the relay `idle_atom`, each after the previous answered, so every
// input posted before is in (or through) each mailbox before the question is. The relay asks
// the coordinator's status twice in a row (a restart the coordinator queued for itself behind
// the first question shows up as a started search in the second), then the battery monitor's,
// and answers idle only if the coordinator was not searching and nothing reached the relay
// meanwhile.

#include "config/problem_builder.hpp"
#include "actors/runtime.hpp"

#include "actors/battery_monitor.hpp"
#include "actors/costing_pool.hpp"
#include "actors/current_interpolation.hpp"
#include "actors/forecast_ingest.hpp"
#include "actors/search_coordinator.hpp"

#include <caf/actor_cast.hpp>
#include <caf/actor_system.hpp>
#include <caf/actor_system_config.hpp>
#include <caf/exit_reason.hpp>
#include <caf/scoped_actor.hpp>
#include <caf/send.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>
#include <caf/typed_response_promise.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>
#include <utility>

namespace meander {

namespace {

using namespace actors;

/// What the relay shares with the PlannerRuntime's callers.
struct Shared {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<RuntimeEvent> events;
  RuntimeCounters counters;  // the relay's part: forecasts, plans, fallback
  std::uint64_t pushed = 0;  // events ever pushed (wakes wait_idle)

  void push(RuntimeEvent e) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      events.push_back(std::move(e));
      ++pushed;
    }
    cv.notify_all();
  }
};

/// Handles the relay needs, filled in before any input is posted and constant afterwards (the
/// relay is spawned before the coordinator and the monitor, which need its handle).
struct Wiring {
  search_coordinator_actor coordinator;
  battery_monitor_actor monitor;  // invalid when energy is disabled
};

struct relay_state {
  std::shared_ptr<Shared> shared;
  std::shared_ptr<const MissionConfig> mission;
  std::shared_ptr<const Wiring> wiring;

  bool planned = false;  // the plan_request has gone to the coordinator
  Vec2 start{0.0, 0.0};
  double depart = 0.0;
  Vec2 goal{0.0, 0.0};          // what the coordinator plans to now
  bool fallback_active = false;
  std::optional<battery_reading> reading;
  std::shared_ptr<const GridGraph> graph;  // the latest snapshot's (the mission's grid)
  /// Forecast version -> snapshot, for plan events (plans only ever come from the newest few).
  std::map<std::uint64_t, std::shared_ptr<const ForecastSnapshot>> snapshots;
  std::uint64_t activity = 0;  // messages handled other than idle probes
  static inline const char* name = "meander.runtime_relay";
};

using relay_pointer = runtime_relay_actor::stateful_pointer<relay_state>;

/// Whether plan `r` was made for the goal the runtime plans to now. The coordinator does not say
/// which goal a plan was made for, and may publish one just before it takes a new goal (a
/// fallback decision, an operator's goal); a found route ends exactly at its goal (Search's
/// rule). A plan that is not a route cannot tell, and counts as current.
bool for_current_goal(const relay_state& st, const SearchResult& r) {
  if (r.status != SearchStatus::found || r.path.empty()) return true;
  return r.path.back().position == st.goal;
}

void on_snapshot(relay_pointer self, const forecast_snapshot& s) {
  auto& st = self->state;
  if (!s.snapshot) return;
  {
    std::lock_guard<std::mutex> lock(st.shared->mutex);
    ++st.shared->counters.forecasts_loaded;
    st.shared->counters.forecast_version = s.version;
  }
  RuntimeEvent e;
  e.kind = RuntimeEvent::Kind::forecast_loaded;
  e.forecast = s.snapshot->id;
  e.snapshot = s.snapshot;
  st.shared->push(std::move(e));

  st.graph = s.snapshot->graph;
  st.snapshots[s.version] = s.snapshot;
  while (st.snapshots.size() > 16) st.snapshots.erase(st.snapshots.begin());
  const auto& coordinator = st.wiring->coordinator;
  if (st.planned) {
    self->send(coordinator, forecast_update{s.version, s.snapshot->field, s.snapshot->dive_profiles,
                                            s.snapshot->graph});
    return;
  }
  PlanningProblem p;
  try {
    p = make_problem(*st.mission, *s.snapshot);
  } catch (const std::exception& ex) {
    // Cannot happen for a snapshot from make_forecast_snapshot (never without field or graph);
    // say so in a plan event rather than taking the relay down. The next snapshot tries again.
    RuntimeEvent bad;
    bad.kind = RuntimeEvent::Kind::plan;
    bad.forecast = s.snapshot->id;
    bad.snapshot = s.snapshot;
    bad.goal = st.goal;
    bad.plan.status = SearchStatus::cancelled;
    bad.plan.algorithm = st.mission->search.algorithm;
    bad.plan.depart_time = st.depart;
    bad.plan.message = std::string("cannot build the problem on forecast ") + s.snapshot->id.label + ": " + ex.what();
    st.shared->push(std::move(bad));
    return;
  }
  p.start = st.start;
  p.depart_time = st.depart;
  p.goal = st.goal;
  st.planned = true;
  self->send(coordinator, plan_request{s.version, std::move(p)});
}

void on_rejected(relay_pointer self, const forecast_rejected& r) {
  auto& st = self->state;
  {
    std::lock_guard<std::mutex> lock(st.shared->mutex);
    ++st.shared->counters.forecasts_rejected;
  }
  RuntimeEvent e;
  e.kind = RuntimeEvent::Kind::forecast_rejected;
  e.forecast.label = r.label;
  e.forecast.files = r.files;
  e.message = r.message;
  st.shared->push(std::move(e));
}

void on_plan(relay_pointer self, plan_result& r) {
  auto& st = self->state;
  const bool to_fallback = st.fallback_active;
  if (!for_current_goal(st, r.result)) {
    // Made for a goal the runtime has since left (published before the coordinator took the
    // new one): the plan for the current goal follows.
    std::lock_guard<std::mutex> lock(st.shared->mutex);
    ++st.shared->counters.plans_superseded;
    return;
  }
  RuntimeEvent e;
  e.kind = RuntimeEvent::Kind::plan;
  e.forecast.version = r.forecast_version;
  if (const auto it = st.snapshots.find(r.forecast_version); it != st.snapshots.end()) {
    e.snapshot = it->second;
    e.forecast = it->second->id;
  }
  e.to_fallback = to_fallback;
  e.goal = st.goal;
  if (st.mission->energy.enabled && st.reading && r.result.status == SearchStatus::found) {
    try {
      e.energy = check_energy(st.mission->energy.model, st.reading->remaining_wh, r.result);
      e.has_energy = true;
    } catch (const std::invalid_argument&) {
      // A found plan with a malformed arrival: no energy to report.
    }
  }
  e.plan = r.result;
  {
    std::lock_guard<std::mutex> lock(st.shared->mutex);
    ++st.shared->counters.plans_published;
  }
  if (st.wiring->monitor) self->send(st.wiring->monitor, plan_published{std::move(r.result), to_fallback});
  st.shared->push(std::move(e));
}

void on_fallback(relay_pointer self, const fallback_triggered& f) {
  auto& st = self->state;
  {
    std::lock_guard<std::mutex> lock(st.shared->mutex);
    st.shared->counters.fallback_active = true;
  }
  RuntimeEvent e;
  e.kind = RuntimeEvent::Kind::fallback_triggered;
  e.has_energy = true;
  e.energy.remaining_wh = f.remaining_wh;
  e.energy.needed_wh = f.needed_wh;
  e.energy.margin_wh = f.margin_wh;
  e.energy.sufficient = false;
  e.fallback_goal = f.fallback_goal;
  e.goal = f.fallback_goal;
  st.shared->push(std::move(e));
}

void on_goal(relay_pointer self, const goal_update& g) {
  auto& st = self->state;
  const bool from_monitor =
      st.wiring->monitor &&
      self->current_sender() == caf::actor_cast<caf::strong_actor_ptr>(st.wiring->monitor);
  st.goal = g.goal;
  if (from_monitor) {
    // The monitor's fallback decision (its fallback_triggered report follows).
    st.fallback_active = true;
  } else {
    st.fallback_active = false;
    std::lock_guard<std::mutex> lock(st.shared->mutex);
    st.shared->counters.fallback_active = false;
  }
  if (!from_monitor && st.wiring->monitor) self->send(st.wiring->monitor, rearm_atom::value);
  if (st.planned) self->send(st.wiring->coordinator, g);
}

void on_position(relay_pointer self, const position_update& p) {
  auto& st = self->state;
  st.start = p.position;
  st.depart = p.time;
  if (st.planned) self->send(st.wiring->coordinator, p);
}

void on_reading(relay_pointer self, const battery_reading& b) {
  auto& st = self->state;
  if (std::isfinite(b.remaining_wh) && b.remaining_wh >= 0.0 && std::isfinite(b.time_s) &&
      (!st.reading || b.time_s >= st.reading->time_s))
    st.reading = b;
  if (st.wiring->monitor) self->send(st.wiring->monitor, b);
}

caf::result<bool> on_idle_probe(relay_pointer self) {
  auto rp = self->make_response_promise<bool>();
  const std::uint64_t before = self->state.activity;
  const search_coordinator_actor coordinator = self->state.wiring->coordinator;
  const battery_monitor_actor monitor = self->state.wiring->monitor;
  auto fail = [rp](caf::error&) mutable { rp.deliver(false); };
  self->request(coordinator, caf::infinite, get_atom::value)
      .then(
          [=](const coordinator_status& first) mutable {
            if (first.running) {
              rp.deliver(false);
              return;
            }
            self->request(coordinator, caf::infinite, get_atom::value)
                .then(
                    [=](const coordinator_status& second) mutable {
                      if (second.running || second.searches_started != first.searches_started ||
                          second.plans_published != first.plans_published) {
                        rp.deliver(false);
                        return;
                      }
                      if (!monitor) {
                        rp.deliver(self->state.activity == before);
                        return;
                      }
                      self->request(monitor, caf::infinite, get_atom::value)
                          .then(
                              [=](const battery_status&) mutable {
                                rp.deliver(self->state.activity == before);
                              },
                              fail);
                    },
                    fail);
          },
          fail);
  return rp;
}

runtime_relay_actor::behavior_type relay(relay_pointer self, std::shared_ptr<Shared> shared,
                                         std::shared_ptr<const MissionConfig> mission,
                                         std::shared_ptr<const Wiring> wiring) {
  auto& st = self->state;
  st.shared = std::move(shared);
  st.mission = std::move(mission);
  st.wiring = std::move(wiring);
  st.start = st.mission->start;
  st.depart = st.mission->departure_time;
  st.goal = st.mission->goal;
  return {
      [self](const forecast_snapshot& s) {
        ++self->state.activity;
        on_snapshot(self, s);
      },
      [self](const forecast_rejected& r) {
        ++self->state.activity;
        on_rejected(self, r);
      },
      [self](plan_result& r) {
        ++self->state.activity;
        on_plan(self, r);
      },
      [self](const fallback_triggered& f) {
        ++self->state.activity;
        on_fallback(self, f);
      },
      [self](const position_update& p) {
        ++self->state.activity;
        on_position(self, p);
      },
      [self](const goal_update& g) {
        ++self->state.activity;
        on_goal(self, g);
      },
      [self](const battery_reading& b) {
        ++self->state.activity;
        on_reading(self, b);
      },
      [self](idle_atom) -> caf::result<bool> { return on_idle_probe(self); },
  };
}

void validate(const MissionConfig& m) {
  const RuntimeConfig& r = m.runtime;
  if (r.threads < 1 || r.threads > 64)
    throw std::invalid_argument("PlannerRuntime: runtime.threads must be 1..64 (got " +
                                std::to_string(r.threads) + ")");
  if (r.costing_workers < 0 || r.costing_workers > 256)
    throw std::invalid_argument("PlannerRuntime: runtime.costing_workers must be 0..256 (got " +
                                std::to_string(r.costing_workers) + ")");
  if (r.slice_expansions < 1)
    throw std::invalid_argument("PlannerRuntime: runtime.slice_expansions must be >= 1 (got " +
                                std::to_string(r.slice_expansions) + ")");
  if (r.lookahead_expansions < -1)
    throw std::invalid_argument("PlannerRuntime: runtime.lookahead_expansions must be >= -1 (got " +
                                std::to_string(r.lookahead_expansions) + ")");
  if (m.energy.enabled) {
    try {
      m.energy.model.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("PlannerRuntime: energy: ") + e.what());
    }
    if (!std::isfinite(m.energy.fallback.x()) || !std::isfinite(m.energy.fallback.y()))
      throw std::invalid_argument("PlannerRuntime: energy.fallback must be finite");
  }
}

}  // namespace

struct PlannerRuntime::Impl {
  std::shared_ptr<const MissionConfig> mission;
  std::shared_ptr<Shared> shared = std::make_shared<Shared>();
  caf::actor_system_config cfg;
  std::unique_ptr<caf::actor_system> sys;
  costing_pool_actor pool;
  search_coordinator_actor coordinator;
  battery_monitor_actor monitor;
  forecast_ingest_actor ingest;
  current_interpolation_actor interpolation;
  runtime_relay_actor relay;

  /// Held shared while a caller talks to the actors through a scoped actor, exclusively by
  /// stop() while it destroys the system.
  mutable std::shared_mutex life;
  mutable std::mutex mutex;  // guards the members below
  bool stopped = false;
  double latest_time = 0.0;  // of the latest position fix: forecasts must cover it
  std::uint64_t loads_posted = 0;
  coordinator_status last_coordinator;  // the last status read (kept after stop)

  std::optional<coordinator_status> coordinator_status_now() const {
    caf::scoped_actor self{*sys};
    std::optional<coordinator_status> out;
    self->request(coordinator, std::chrono::seconds(2), get_atom::value)
        .receive([&](const coordinator_status& s) { out = s; }, [](caf::error&) {});
    return out;
  }

  /// One probe through ingestion, interpolation and the relay (see the top of this file).
  bool idle_once(std::chrono::steady_clock::time_point deadline) const {
    caf::scoped_actor self{*sys};
    bool idle = true;
    auto wait = [&]() {
      const auto now = std::chrono::steady_clock::now();
      return now < deadline ? std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now)
                            : std::chrono::milliseconds(0);
    };
    auto ask = [&](const auto& to) {
      if (!idle) return;
      bool answered = false;
      const auto left = wait();
      if (left.count() <= 0) {
        idle = false;
        return;
      }
      self->request(to, left, idle_atom::value)
          .receive([&](bool b) { answered = true, idle = b; }, [&](caf::error&) { idle = false; });
      if (!answered) idle = false;
    };
    ask(ingest);
    ask(interpolation);
    ask(relay);
    return idle;
  }
};

PlannerRuntime::PlannerRuntime(MissionConfig mission) : impl_(std::make_unique<Impl>()) {
  validate(mission);
  Impl& d = *impl_;
  d.mission = std::make_shared<const MissionConfig>(std::move(mission));
  d.latest_time = d.mission->departure_time;
  const RuntimeConfig& rc = d.mission->runtime;
  register_meander_types(d.cfg);
  configure_scheduler(d.cfg, static_cast<std::size_t>(rc.threads));
  d.sys = std::make_unique<caf::actor_system>(d.cfg);

  try {
    spawn_actors();
  } catch (...) {
    // ~actor_system would wait for the actors already spawned: stop them first.
    stop();
    throw;
  }
}

void PlannerRuntime::spawn_actors() {
  Impl& d = *impl_;
  const RuntimeConfig& rc = d.mission->runtime;
  auto wiring = std::make_shared<Wiring>();
  d.relay = d.sys->spawn(relay, d.shared, d.mission, std::shared_ptr<const Wiring>(wiring));
  d.pool = spawn_costing_pool(*d.sys, static_cast<std::size_t>(rc.workers()));
  CoordinatorSettings cs;
  cs.slice_expansions = static_cast<std::size_t>(rc.slice_expansions);
  cs.ranges = static_cast<std::size_t>(rc.workers());
  cs.lookahead_expansions = static_cast<std::size_t>(rc.lookahead());
  d.coordinator = spawn_search_coordinator(*d.sys, cs, d.pool, d.relay);
  if (d.mission->energy.enabled) {
    BatteryMonitorSettings bs;
    bs.model = d.mission->energy.model;
    bs.fallback_goal = d.mission->energy.fallback;
    d.monitor = spawn_battery_monitor(*d.sys, bs, d.relay, d.relay);
  }
  wiring->coordinator = d.coordinator;
  wiring->monitor = d.monitor;
  d.interpolation = spawn_current_interpolation(*d.sys, d.coordinator, d.relay);
  d.ingest = spawn_forecast_ingest(*d.sys, d.mission, d.interpolation, d.relay, IngestThread::detached);
}

PlannerRuntime::~PlannerRuntime() { stop(); }

const MissionConfig& PlannerRuntime::mission() const noexcept { return *impl_->mission; }

void PlannerRuntime::load_forecast(ForecastSource source) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->stopped) return;
  forecast_load r;
  r.files = std::move(source.files);
  r.analytic = std::move(source.analytic);
  r.label = std::move(source.label);
  r.coverage_time_s = impl_->latest_time;
  ++impl_->loads_posted;
  caf::anon_send(impl_->ingest, std::move(r));
}

void PlannerRuntime::position_fix(double time, Vec2 position) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->stopped) return;
  if (std::isfinite(time)) impl_->latest_time = std::max(impl_->latest_time, time);
  caf::anon_send(impl_->relay, position_update{time, position});
}

void PlannerRuntime::battery_reading(double time, double remaining_wh) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->stopped) return;
  caf::anon_send(impl_->relay, actors::battery_reading{time, remaining_wh});
}

void PlannerRuntime::set_goal(Vec2 goal) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->stopped) return;
  caf::anon_send(impl_->relay, goal_update{goal});
}

bool PlannerRuntime::wait_idle(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    std::uint64_t pushed_before;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      if (impl_->stopped) return true;  // nothing runs any more
    }
    {
      std::lock_guard<std::mutex> lock(impl_->shared->mutex);
      pushed_before = impl_->shared->pushed;
    }
    {
      std::shared_lock<std::shared_mutex> alive(impl_->life);
      if (!impl_->sys) return true;
      if (impl_->idle_once(deadline)) return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    // Busy: wait for the next event (or a few milliseconds: a search may end with a plan that
    // is superseded and pushes nothing), then ask again.
    std::unique_lock<std::mutex> lock(impl_->shared->mutex);
    impl_->shared->cv.wait_for(lock, std::chrono::milliseconds(5),
                               [&] { return impl_->shared->pushed != pushed_before; });
  }
}

std::optional<RuntimeEvent> PlannerRuntime::next_event(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->shared->mutex);
  auto& q = impl_->shared->events;
  if (q.empty() && timeout.count() > 0)
    impl_->shared->cv.wait_for(lock, timeout, [&] { return !q.empty(); });
  if (q.empty()) return std::nullopt;
  RuntimeEvent e = std::move(q.front());
  q.pop_front();
  return e;
}

std::shared_ptr<const ForecastSnapshot> PlannerRuntime::current_forecast() const {
  std::shared_lock<std::shared_mutex> alive(impl_->life);
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->stopped || !impl_->sys) return nullptr;
  }
  caf::scoped_actor self{*impl_->sys};
  std::shared_ptr<const ForecastSnapshot> out;
  self->request(impl_->interpolation, std::chrono::seconds(2), get_atom::value)
      .receive([&](const forecast_snapshot& s) { out = s.snapshot; }, [](caf::error&) {});
  return out;
}

RuntimeCounters PlannerRuntime::counters() const {
  coordinator_status cs;
  std::uint64_t posted = 0;
  bool stopped = false;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    stopped = impl_->stopped;
    cs = impl_->last_coordinator;
    posted = impl_->loads_posted;
  }
  std::shared_lock<std::shared_mutex> alive(impl_->life);
  if (!stopped && impl_->sys) {
    if (auto now = impl_->coordinator_status_now()) {
      cs = *now;
      std::lock_guard<std::mutex> lock(impl_->mutex);
      impl_->last_coordinator = cs;
    }
  }
  RuntimeCounters out;
  {
    std::lock_guard<std::mutex> lock(impl_->shared->mutex);
    out = impl_->shared->counters;
  }
  out.searches_started = cs.searches_started;
  out.searches_abandoned = cs.searches_abandoned;
  out.refinements_abandoned = cs.refinements_abandoned;
  out.phase = stopped ? "idle" : to_string(cs.phase);
  out.busy = !stopped && (cs.running || posted > out.forecasts_loaded + out.forecasts_rejected);
  return out;
}

void PlannerRuntime::stop() {
  if (!impl_) return;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->stopped) return;
    impl_->stopped = true;
  }
  if (impl_->coordinator) {
    std::shared_lock<std::shared_mutex> alive(impl_->life);
    if (auto cs = impl_->coordinator_status_now()) {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      impl_->last_coordinator = *cs;
    }
  }
  // Exits are handled between handlers: the coordinator stops after the expansion it is
  // costing, the ingestion actor after the file it is reading. ~actor_system then joins.
  const auto reason = caf::exit_reason::user_shutdown;
  if (impl_->ingest) caf::anon_send_exit(impl_->ingest, reason);
  if (impl_->interpolation) caf::anon_send_exit(impl_->interpolation, reason);
  if (impl_->coordinator) caf::anon_send_exit(impl_->coordinator, reason);
  if (impl_->pool) caf::anon_send_exit(impl_->pool, reason);
  if (impl_->monitor) caf::anon_send_exit(impl_->monitor, reason);
  if (impl_->relay) caf::anon_send_exit(impl_->relay, reason);
  std::unique_lock<std::shared_mutex> alone(impl_->life);
  impl_->ingest = nullptr;
  impl_->interpolation = nullptr;
  impl_->coordinator = nullptr;
  impl_->pool = nullptr;
  impl_->monitor = nullptr;
  impl_->relay = nullptr;
  impl_->sys.reset();
}

}  // namespace meander
