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

}  // namespace meander::actors
