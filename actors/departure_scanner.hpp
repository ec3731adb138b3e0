#pragma once
/// The departure-time scanner: fans whole searches for different departure times across its own
/// search workers and replies with the travel-time curve and the optimum (meander::ScanResult).
///
/// Messages, per actor (its own CAF type-ID block, `meander_scan`, starting at
/// `caf::first_custom_type_id + 100` so that it never overlaps the `meander` block of
/// actors/protocol.hpp):
///
/// | Actor | Receives | Replies / sends |
/// |---|---|---|
/// | departure scanner | `scan_request`, `get_atom` | replies `meander::ScanResult` (or an error), `scanner_status` |
/// | search worker | `departure_request`; internal `worker_slice` | replies `meander::ScanPoint` (or an error) |
///
/// Every payload is local-only (it shares immutable fields and graphs through `shared_ptr`s) and
/// is allowed with `CAF_ALLOW_UNSAFE_MESSAGE_TYPE`; none may cross the network.
/// `register_scanner_types(cfg)` announces the block once per `actor_system_config`.

#include "domain/departure_scan.hpp"

#include <caf/allowed_unsafe_message_type.hpp>
#include <caf/atom.hpp>
#include <caf/fwd.hpp>
#include <caf/replies_to.hpp>
#include <caf/type_id.hpp>
#include <caf/typed_actor.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace meander::actors {

/// Scans `settings`' window of departures with searches of `base` (its depart_time is replaced
/// by each departure), exactly as meander::scan_departures does.
struct scan_request {
  PlanningProblem base;
  ScanSettings settings;
};

/// One whole search: `*base` leaving at `depart` (field time units). One message per departure.
struct departure_request {
  std::shared_ptr<const PlanningProblem> base;
  double depart = 0.0;
};

/// Internal to a search worker: run the next slice of its current search.
struct worker_slice {};

/// Runs one whole search per departure_request, in slices (see ScannerSettings).
using search_worker_actor =
    caf::typed_actor<caf::replies_to<departure_request>::with<ScanPoint>,
                     caf::reacts_to<worker_slice>>;

/// What the scanner reports about itself (for supervision tests and status).
struct scanner_status {
  std::vector<search_worker_actor> workers;
  std::uint64_t respawned = 0;      ///< workers replaced after they went down
  std::uint64_t resent = 0;         ///< departures resent after their worker went down
  std::uint64_t scans_done = 0;     ///< scans replied with a ScanResult
  std::uint64_t scans_failed = 0;   ///< scans replied with an error
  std::uint64_t searches = 0;       ///< departure searches completed
};

/// Sizes of the scanner.
struct ScannerSettings {
  /// Search workers (>= 1). Each runs one departure at a time; the scanner hands a worker its
  /// next departure when it replies, so uneven searches balance themselves.
  std::size_t workers = 1;
  /// Expansions per slice of a worker's search; between slices the worker handles other
  /// messages (an exit, a shutdown). 0: the whole search in one handler.
  std::size_t slice_expansions = 256;
};

}  // namespace meander::actors

// Local-only payloads (see the header comment).
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::scan_request)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::departure_request)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::worker_slice)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::scanner_status)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::ScanPoint)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::ScanResult)

CAF_BEGIN_TYPE_ID_BLOCK(meander_scan, caf::first_custom_type_id + 100)
  CAF_ADD_TYPE_ID(meander_scan, (meander::actors::scan_request))
  CAF_ADD_TYPE_ID(meander_scan, (meander::actors::departure_request))
  CAF_ADD_TYPE_ID(meander_scan, (meander::actors::worker_slice))
  CAF_ADD_TYPE_ID(meander_scan, (meander::actors::scanner_status))
  CAF_ADD_TYPE_ID(meander_scan, (meander::ScanPoint))
  CAF_ADD_TYPE_ID(meander_scan, (meander::ScanResult))
CAF_END_TYPE_ID_BLOCK(meander_scan)

namespace meander::actors {

/// Scans departure windows over its search workers; see spawn_departure_scanner.
using departure_scanner_actor =
    caf::typed_actor<caf::replies_to<scan_request>::with<ScanResult>,
                     caf::replies_to<caf::get_atom>::with<scanner_status>>;

/// Announces the `meander_scan` block (names for logs and `to_string`). Call once per
/// actor_system_config before constructing the system, besides register_meander_types if the
/// system also runs the actors of actors/protocol.hpp.
void register_scanner_types(caf::actor_system_config& cfg);

/// Spawns a departure scanner with `settings.workers` search workers.
///
/// Behaviour:
/// - A `scan_request` drives one meander::DepartureScan: every departure of the current round is
///   queued, each idle worker gets the next one (one `departure_request` per departure, a whole
///   search), each ScanPoint is reported as its reply arrives (in any order), and when a round is
///   complete the next one (a refinement) is queued. When the scan is done the request is
///   answered with its ScanResult, which equals meander::scan_departures on the same input.
///   Several scans may run at once; they share the workers in request order.
/// - Supervision: the scanner monitors its workers and replaces any that goes down (killed, or
///   an exception in a handler). A departure lost with its worker is resent once, to the next
///   idle worker; lost a second time, the scan fails with that error.
/// - Errors (the reply is an error, the scanner carries on): invalid scan settings and a
///   malformed problem (`sec::invalid_argument` with the reason).
/// - When the scanner terminates it stops its workers.
///
/// Throws std::invalid_argument for 0 workers.
departure_scanner_actor spawn_departure_scanner(caf::actor_system& sys,
                                                const ScannerSettings& settings);

/// One search worker (the scanner spawns these; exposed for tests).
search_worker_actor spawn_search_worker(caf::actor_system& sys, std::size_t slice_expansions);

}  // namespace meander::actors
