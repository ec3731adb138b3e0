#pragma once
/// The forecast ingestion actor: turns forecast files (or an analytic field) into immutable,
/// versioned snapshots for a mission under way, off the hot path.
///
/// Messages and handle (`forecast_load`, `forecast_snapshot`, `forecast_rejected`,
/// `ingest_status`, `idle_atom`, `forecast_ingest_actor`): actors/protocol.hpp, block
/// `meander_runtime`; docs/protocol.md.

#include "actors/protocol.hpp"

#include <memory>

namespace meander::actors {

/// Where the ingestion actor runs.
enum class IngestThread {
  /// Its own thread (CAF `detached`): blocking netCDF reads never hold a scheduler thread. In
  /// production. Detached actors get their own thread even under CAF's test scheduler.
  detached,
  /// On the scheduler like any actor: for deterministic tests on the test scheduler.
  scheduled,
};

/// Spawns the ingestion actor for mission `mission` (shared, immutable).
///
/// Behaviour:
/// - `forecast_load` with files: meander::make_forecast_snapshot(mission, files,
///   coverage_time_s, label), which reads only the mission's box, depths and times from the
///   vehicle's time on; with an analytic field: make_forecast_snapshot(mission, field, label).
///   The read blocks this actor (only): loads are handled one at a time, in order.
/// - A good snapshot gets the next version (1, 2, 3, ...; rejected ones use none) and goes to
///   `sink` as `forecast_snapshot` (shared, immutable).
/// - A forecast that cannot be used (any exception: ForecastError, ConfigError, a planar
///   mission given files, a geographic one given an analytic field, ...) goes to `rejections`
///   as `forecast_rejected` with the message, naming the file and why; nothing else changes.
/// - `get_atom` replies `ingest_status`; `idle_atom` replies `true` (after every earlier load).
///
/// Either handle may be invalid (nothing is sent there). Throws std::invalid_argument for a
/// null mission.
forecast_ingest_actor spawn_forecast_ingest(caf::actor_system& sys,
                                            std::shared_ptr<const MissionConfig> mission,
                                            forecast_snapshot_sink_actor sink,
                                            forecast_rejected_sink_actor rejections,
                                            IngestThread thread = IngestThread::detached);

}  // namespace meander::actors
