#pragma once
/// One mission under way: a PlannerRuntime and what follows from its events. `meander daemon`
/// and `meander scenario` both drive a PlanSession, so "a forecast was loaded", "a plan was
/// published" (and written, with the stale operator files removed) and "the battery fallback
/// was triggered" are decided in one place; each app only says what it does besides (log
/// lines, status.json, an event log, the simulated glider) through a SessionListener.
///
/// No CAF, no processes, no clocks: the session is unit-tested with a real runtime writing into
/// a temporary folder (tests/session_tests.cpp).
///
/// Not thread-safe: one owner calls it (the runtime behind it is thread-safe).

#include "actors/runtime.hpp"
#include "apps/report.hpp"
#include "config/mission_config.hpp"
#include "domain/forecast_id.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace meander::app {

/// A plan event as the session handled it.
struct PublishedPlan {
  std::uint64_t number = 0;  ///< 1, 2, ...: plan events of this session, whatever their status
  RuntimeEvent event;        ///< kind plan: plan, forecast, snapshot, goal, to_fallback, energy
  /// The route files were written for it (found, and the session has an output folder).
  bool written = false;
  std::uint64_t written_number = 0;  ///< 1, 2, ... among the plans written; 0 when not written
  std::vector<std::string> files;    ///< file names written, in the order written (route.json last)
  std::string write_error;           ///< why writing failed ("" when it did not, or was not tried)
};

/// What a session has seen, for status files and summaries.
struct SessionState {
  std::optional<ForecastId> forecast;       ///< the current forecast (the last one loaded)
  std::optional<RuntimeEvent> last_rejected;  ///< the last forecast_rejected event
  std::optional<PublishedPlan> last_plan;     ///< the last plan event, whatever its status
  std::optional<PublishedPlan> last_good_plan;  ///< the last found plan
  bool has_energy = false;  ///< `energy` holds the last battery check the runtime reported
  EnergyCheck energy;
  Vec2 fallback_goal{0.0, 0.0};  ///< of the last fallback decision (`fallbacks` > 0)
  std::uint64_t forecasts_loaded = 0, forecasts_rejected = 0, plans = 0, plans_written = 0,
                fallbacks = 0;
};

/// What an app does besides the session's own bookkeeping; every hook is optional. Called from
/// PlanSession::drain, after the session's state already reflects the event.
class SessionListener {
 public:
  virtual ~SessionListener() = default;
  virtual void forecast_loaded(const RuntimeEvent&) {}
  virtual void forecast_rejected(const RuntimeEvent&) {}
  virtual void fallback_triggered(const RuntimeEvent&) {}
  virtual void plan(const PublishedPlan&) {}
};

/// Where and how found plans are written.
struct SessionOutputs {
  /// The folder plans are written into; empty: plans are not written (scenarios).
  std::filesystem::path dir;
  /// When set, route.json ends with a publication block (`"daemon": {...}`): the session fills
  /// the stamp's forecast and to_fallback, this completes it (plan number, time, pid).
  std::function<void(const PublishedPlan&, PublicationStamp&)> stamp;
};

class PlanSession {
 public:
  /// Spawns the runtime for `mission` (throws std::invalid_argument as PlannerRuntime does).
  PlanSession(MissionConfig mission, SessionOutputs outputs);
  ~PlanSession();
  PlanSession(const PlanSession&) = delete;
  PlanSession& operator=(const PlanSession&) = delete;

  PlannerRuntime& runtime() noexcept { return *runtime_; }
  const MissionConfig& mission() const noexcept { return runtime_->mission(); }
  const SessionState& state() const noexcept { return state_; }

  /// Handles every event queued so far (waiting up to `wait` for the first): the state is
  /// updated, found plans are written (write_plan_outputs: the files of writers that do not
  /// apply are removed, route.json lands last), then `listener` is told. Returns the
  /// number of events handled. A plan that cannot be written is reported in
  /// PublishedPlan::write_error and the session goes on.
  std::size_t drain(SessionListener& listener,
                    std::chrono::milliseconds wait = std::chrono::milliseconds(0));

  /// Writes the last found plan again, as it was published (its snapshot, goal and stamp):
  /// for a daemon whose write of it failed (a full disk) or whose output folder was lost.
  /// The listener is not told; the returned plan says how it went (`written`, `files`,
  /// `write_error`). Nothing when there is no found plan or no output folder.
  std::optional<PublishedPlan> rewrite_last_good();

  /// PlannerRuntime::wait_idle, then drain(). Returns whether the runtime became idle.
  bool wait_idle_and_drain(SessionListener& listener, std::chrono::milliseconds timeout);

  /// Stops the runtime (PlannerRuntime::stop) and handles the events it had already queued,
  /// so plans finished before the stop are written, not lost.
  void stop(SessionListener& listener);

 private:
  void handle(const RuntimeEvent& e, SessionListener& listener);
  void publish(PublishedPlan& p);

  SessionOutputs outputs_;
  GeoFrame frame_;
  PlanningProblem summary_;  ///< route.json's problem block without the forecast's parts
  std::unique_ptr<PlannerRuntime> runtime_;
  SessionState state_;
};

}  // namespace meander::app
