#pragma once
/// The search coordinator: one search at a time, driven in bounded slices over the costing pool,
/// preempted and restarted from the latest state when new data arrives.
///
/// Behaviour:
/// - `plan_request` replaces the whole problem; `forecast_update` (newer version only),
///   `position_update` and `goal_update` change part of it (before the first `plan_request`
///   they are ignored: there is nothing to change). Each abandons the running search at
///   once (its generation number is bumped, so cost replies still in flight are dropped) and
///   schedules one `restart_atom` through the mailbox: every update that arrives before that
///   restart is handled folds into the same new search, so a burst gives one search, on the
///   newest data.
/// - Per expansion: `Search::next_expansion`; if look-ahead costs made earlier for the same
///   vertex and departure interval cover its edges, they are used at once (or, if their round
///   is still out, waited for). Otherwise one round goes to the pool: this expansion plus up to
///   `lookahead_expansions` queued ones (`Search::peek_expansions`) not in a round yet, their
///   edges split into `ranges` requests of ceil(edges / ranges). With look-ahead on, the
///   coordinator keeps a second round out while it works through the first (never more than
///   3 x lookahead_expansions expansions ahead), so the workers do not wait for it.
///   `Search::complete_expansion` always gets the costs in the original edge order. Each edge's cost is a
///   pure function of its inputs and its work is counted with it, so the plan and its counters
///   are exactly those of the synchronous search, with or without look-ahead. After `slice_expansions`
///   expansions the coordinator sends itself `continue_atom` with the generation.
/// - A finished search is published as `plan_result` to the subscriber. Only the search of the
///   current generation can publish, so no plan built on superseded data is ever sent.
/// - Refinement (problem.refine.enabled, docs/algorithms.md "Continuous refinement"): a search
///   that found a route is not published yet. The coordinator makes a `Refinement` of it and
///   runs it in slices of `refine_slice_cmc` current-model calls (in the coordinator: legs are
///   costed by the refinement itself, not the pool), sending itself `continue_atom` with the
///   generation between slices, and publishes the refined plan when the refinement is final.
///   New data preempts a refinement exactly as it does a search (the generation is bumped, the
///   refinement dropped, counted in `refinements_abandoned`). The published plan is
///   refine_route(problem, run_search(problem)) whatever the slicing; `coordinator_status.phase`
///   says whether it is searching or refining.
/// - A failed cost request (worker went down) is resent up to `max_costing_retries` times; after
///   that the search is given up and published with status `cancelled` and the reason.

#include "actors/protocol.hpp"

namespace meander::actors {

/// Throws std::invalid_argument when slice_expansions or ranges is 0.
search_coordinator_actor spawn_search_coordinator(caf::actor_system& sys,
                                                  const CoordinatorSettings& settings,
                                                  costing_pool_actor pool,
                                                  plan_subscriber_actor subscriber);

}  // namespace meander::actors
