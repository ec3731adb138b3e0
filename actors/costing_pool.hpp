#pragma once
/// The robust edge-costing pool: workers that cost ranges of one expansion's edges in parallel.

#include "actors/protocol.hpp"

#include <cstddef>

namespace meander::actors {

/// Spawns a pool of `workers` (>= 1) costing workers. The pool monitors them and spawns a
/// replacement for any worker that goes down (killed, or an exception in a handler); when the
/// pool itself terminates it stops its workers. Throws std::invalid_argument for 0 workers.
costing_pool_actor spawn_costing_pool(caf::actor_system& sys, std::size_t workers);

/// One costing worker (the pool spawns these; exposed for tests).
costing_worker_actor spawn_costing_worker(caf::actor_system& sys);

/// Sets the CAF scheduler up for the planner: `threads` work-stealing threads
/// (scheduler.max-threads, >= 1), and idle threads that try to steal work at every poll rather
/// than CAF's default of once per 5 naps of 50 us. CAF puts an actor woken by a message on the
/// sender's own thread, so the other thread only gets a costing request by stealing it; with the
/// defaults a round of about 0.3 ms per worker often ran on one thread while the other napped.
/// The naps and the final condition-variable wait are CAF's: an idle planner costs no CPU.
/// Throws std::invalid_argument for 0 threads.
void configure_scheduler(caf::actor_system_config& cfg, std::size_t threads);

}  // namespace meander::actors
