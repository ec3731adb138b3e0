#pragma once
/// The departure-time scanner: fans whole searches for different departure times across its own
/// search workers and replies with the travel-time curve and the optimum (meander::ScanResult).
///
/// Its messages (`scan_request`, `departure_request`, `worker_slice`, `scanner_status`,
/// `meander::ScanPoint`, `meander::ScanResult`), settings and handles
/// (`departure_scanner_actor`, `search_worker_actor`) are declared in actors/protocol.hpp
/// (type-ID block `meander_scan`); docs/protocol.md lists them.

#include "actors/protocol.hpp"

#include <cstddef>
#include <cstdint>

namespace meander::actors {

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

/// One search worker (the scanner spawns these; exposed for tests). A departure whose search
/// finds a route on a problem that refines (refine.enabled) is refined before the reply, in
/// slices of `refine_slice_cmc` current-model calls (0: one slice), exactly as
/// meander::scan_departures refines it.
search_worker_actor spawn_search_worker(caf::actor_system& sys, std::size_t slice_expansions,
                                        std::uint64_t refine_slice_cmc = 20000);

}  // namespace meander::actors
