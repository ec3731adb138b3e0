#pragma once
/// The current interpolation actor: owns the current forecast snapshot (a shared_ptr to an
/// immutable ForecastSnapshot), passes each newer one on, and answers batched current queries.
///
/// Messages and handle (`forecast_snapshot`, `forecast_update`, `current_query`,
/// `current_samples`, `idle_atom`, `current_interpolation_actor`): actors/protocol.hpp;
/// docs/protocol.md.

#include "actors/protocol.hpp"

namespace meander::actors {

/// Spawns the interpolation actor.
///
/// Behaviour:
/// - `forecast_snapshot` newer than the current one (and with a snapshot): becomes current; it
///   is sent to `coordinator` as `forecast_update{version, field, dive_profiles, graph}` and to
///   `subscriber` as the same `forecast_snapshot`. An older or equal version, or a null
///   snapshot, is ignored.
/// - `current_query`: one `current_samples` for the whole batch, from the current snapshot's
///   field (or dive profile `profile`): CurrentField::velocity at each point, in order.
/// - `get_atom` replies the current `forecast_snapshot` (version 0, null before the first).
/// - `idle_atom` replies `true`.
///
/// Either handle may be invalid (nothing is sent there).
current_interpolation_actor spawn_current_interpolation(caf::actor_system& sys,
                                                        forecast_update_sink_actor coordinator,
                                                        forecast_snapshot_sink_actor subscriber);

}  // namespace meander::actors
