#pragma once
/// The planner runtime: Meander's whole actor system (forecast ingestion, current
/// interpolation, costing pool, search coordinator, battery monitor) behind an interface that
/// includes no CAF header. `meander scenario` and `meander daemon` drive it; so can tests.
///
/// Thread-safe: any thread may call any member. What the actors do comes back as a queue of
/// RuntimeEvent values, read with next_event().
///
/// Time base: every time is in planning-frame time units after the mission's time origin. For
/// a geographic (forecast) mission that is seconds after `mission.departure_time` (UTC), for
/// the analytic fields the fields' own time. The origin never moves while a runtime lives; a
/// position fix says when the vehicle is where.
///
/// Life of a runtime:
/// - Construction spawns the actors (scheduler threads from `mission.runtime.threads`) and
///   plans nothing: there is no forecast yet.
/// - load_forecast() hands a forecast to the ingestion actor, which reads it off the hot path
///   (netCDF through the forecast reader, only the mission's box; or an analytic field). A
///   forecast that cannot be used gives a `forecast_rejected` event naming the file and why,
///   and changes nothing. A good one becomes an immutable snapshot with the next version
///   number (1, 2, ...), a `forecast_loaded` event, and a replan.
/// - position_fix(), set_goal() and a forecast each preempt the running search (or the running
///   refinement of its route) and start one on the latest state (bursts coalesce into one
///   search on the newest data); each search that finishes on current data gives one `plan`
///   event, after its continuous refinement when `search.refine` is on (the default): the
///   event's plan is then the refined route, with `plan.refinement` filled.
/// - battery_reading() goes to the battery monitor; when the energy left minus the reserve
///   cannot cover the current plan, it switches the goal to `energy.fallback` and a
///   `fallback_triggered` event follows, then the plan to the fallback.
/// - stop() (or the destructor) abandons any search or refinement within one slice and joins
///   the actors.

#include "config/mission_config.hpp"
#include "config/forecast_snapshot.hpp"
#include "domain/energy_model.hpp"
#include "domain/search.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// A forecast to ingest: netCDF files (read with the mission's `field` settings: variable
/// overrides, dive profiles, hold_last_slice) or, for planar missions, an analytic field.
struct ForecastSource {
  std::vector<std::string> files;       ///< netCDF paths; when empty, `analytic` is used
  std::optional<FieldConfig> analytic;  ///< kind meandering_jet, uniform or linear
  std::string label;                    ///< names the forecast in events ("" : file names)
};

/// Something the runtime did.
struct RuntimeEvent {
  enum class Kind {
    forecast_loaded,     ///< a new snapshot: forecast, snapshot
    forecast_rejected,   ///< forecast (label and files; version 0) and message (file,
                         ///< variable or key, and why)
    plan,                ///< a search finished on current data: plan, and the forecast and
                         ///< snapshot it ran on, ...
    fallback_triggered,  ///< the battery cannot cover the plan: energy, fallback_goal
  };
  Kind kind = Kind::plan;
  /// The forecast concerned (plan: the one the whole search ran on): snapshot->id when there is
  /// a snapshot.
  ForecastId forecast;
  /// forecast_loaded and plan: the snapshot itself (field, dive profiles, land-masked graph),
  /// so that what is written about a plan is always the forecast it was made on, however many
  /// snapshots came since. Null for a rejected forecast, and for a plan whose snapshot the
  /// runtime no longer holds (it keeps the newest 16).
  std::shared_ptr<const ForecastSnapshot> snapshot;
  std::string message;
  SearchResult plan;           ///< kind plan (status found, no_route, invalid_start, ...)
  bool to_fallback = false;    ///< kind plan: it leads to the fallback goal
  Vec2 goal{0.0, 0.0};         ///< kind plan: the goal it was planned to (planning frame)
  bool has_energy = false;     ///< `energy` holds the last battery check
  EnergyCheck energy;          ///< kind fallback_triggered, and plans made after a reading
  Vec2 fallback_goal{0.0, 0.0};  ///< kind fallback_triggered
};

/// Counters for status files, logs and tests. Searches abandoned depends on timing (how far a
/// search got before newer data arrived); everything else is deterministic for a given input
/// sequence when each input is followed by wait_idle().
struct RuntimeCounters {
  std::uint64_t forecasts_loaded = 0;
  std::uint64_t forecasts_rejected = 0;
  std::uint64_t forecast_version = 0;  ///< of the current snapshot (0: none yet)
  std::uint64_t searches_started = 0;
  std::uint64_t searches_abandoned = 0;
  /// Refinements of a found route dropped for newer data before they published (timing-
  /// dependent like searches_abandoned).
  std::uint64_t refinements_abandoned = 0;
  std::uint64_t plans_published = 0;
  /// Plans the coordinator made for a goal the runtime had already left (published just
  /// before it took the new goal): dropped, no event. Timing-dependent like searches_abandoned.
  std::uint64_t plans_superseded = 0;
  bool fallback_active = false;
  bool busy = false;  ///< a forecast is loading or a search (or its refinement) is running
  /// The coordinator's phase when the counters were read: "idle", "searching" or "refining".
  const char* phase = "idle";
};

/// Spawns and owns the actor system. Throws std::invalid_argument for runtime or energy
/// settings that cannot be used (they are validated by the config parser first, so this only
/// happens for a MissionConfig assembled in code).
class PlannerRuntime {
 public:
  explicit PlannerRuntime(MissionConfig mission);
  ~PlannerRuntime();  ///< stop()
  PlannerRuntime(const PlannerRuntime&) = delete;
  PlannerRuntime& operator=(const PlannerRuntime&) = delete;

  const MissionConfig& mission() const noexcept;

  /// Queues a forecast for ingestion (returns at once).
  void load_forecast(ForecastSource source);
  /// The vehicle is at `position` (planning frame) at `time`: replan from there, leaving then.
  void position_fix(double time, Vec2 position);
  /// `remaining_wh` left in the battery at `time` (planning time units).
  void battery_reading(double time, double remaining_wh);
  /// A new mission goal (planning frame); re-arms the battery fallback decision.
  void set_goal(Vec2 goal);

  /// Blocks until no forecast is loading, no search is running and every event so far is in
  /// the queue, or `timeout` passes. Returns whether it became idle.
  bool wait_idle(std::chrono::milliseconds timeout);
  /// The next event, waiting up to `timeout` for one (0: do not wait).
  std::optional<RuntimeEvent> next_event(std::chrono::milliseconds timeout);
  RuntimeCounters counters() const;
  /// The current forecast snapshot (shared, immutable), null before the first good one or
  /// after stop(). Answered by the interpolation actor after the snapshots it already has.
  std::shared_ptr<const ForecastSnapshot> current_forecast() const;

  /// Abandons any search within one slice, stops every actor and joins the scheduler. Events
  /// already queued stay readable. Idempotent.
  void stop();

 private:
  void spawn_actors();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meander
