#pragma once
/// The messages, atoms and typed actor handles of Meander's actor runtime (CAF 0.17.6).
///
/// Every payload of this slice is local-only: it carries `shared_ptr`s to immutable domain
/// values (fields, graph, expansions) and is allowed with `CAF_ALLOW_UNSAFE_MESSAGE_TYPE`. None
/// of them may cross the network; a payload that must would need an `inspect` overload.
///
/// Per actor (docs/protocol.md will carry the same table):
///
/// | Actor | Receives | Replies / sends |
/// |---|---|---|
/// | costing worker | `cost_request` | replies `cost_reply` |
/// | costing pool | `cost_request` (delegated to a worker), `get_atom` | `cost_reply` (from the worker), `pool_status` |
/// | search coordinator | `plan_request`, `forecast_update`, `position_update`, `goal_update`, `get_atom`; internal `continue_atom`, `restart_atom` | sends `plan_result` to its subscriber; replies `coordinator_status` |
/// | plan subscriber | `plan_result` | — |

#include "domain/search.hpp"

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

/// What a costing worker needs besides the expansion: the edge-cost model and the uncertainty
/// model of one search, built once per search and shared immutably by every worker.
///
/// Holds its own copy of the problem so that the fields the model points to outlive every
/// in-flight request, even after the coordinator has dropped the search. Thread-safe to read.
struct CostContext {
  explicit CostContext(PlanningProblem p);
  PlanningProblem problem;
  UncertaintyModel uncertainty;  ///< the problem's for robust algorithms, nominal otherwise
  EdgeCostModel model;           ///< points into `problem`'s fields
};

/// Builds the context exactly as `Search` builds its own model. Throws std::invalid_argument
/// for a malformed problem (as `Search` does).
std::shared_ptr<const CostContext> make_cost_context(const PlanningProblem& p);

/// Cost edges [begin, end) of one expansion. One message per worker per expansion.
struct cost_request {
  std::uint64_t generation = 0;  ///< the coordinator's search generation, echoed in the reply
  std::shared_ptr<const CostContext> context;
  std::shared_ptr<const Expansion> expansion;
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// The arrivals of edges [begin, begin + costs.size()) of the requested expansion.
struct cost_reply {
  std::uint64_t generation = 0;
  std::size_t begin = 0;
  std::vector<EdgeCost> costs;
  CostCounters counters;  ///< the work of this range only
};

/// Costs one range of one expansion with meander::cost_expansion.
using costing_worker_actor = caf::typed_actor<caf::replies_to<cost_request>::with<cost_reply>>;

/// What the pool reports about itself (for supervision tests and status).
struct pool_status {
  std::vector<costing_worker_actor> workers;
  std::uint64_t respawned = 0;  ///< workers replaced after they went down
};

/// Replaces the mission: the whole problem and the version of the forecast its field is from.
struct plan_request {
  std::uint64_t forecast_version = 0;
  PlanningProblem problem;
};

/// A new immutable forecast snapshot. Versions increase; an update whose version is not newer
/// than the current one is ignored.
struct forecast_update {
  std::uint64_t version = 0;
  std::shared_ptr<const CurrentField> field;
  /// When non-empty, one field per dive profile (see PlanningProblem::dive_profiles).
  std::vector<std::shared_ptr<const CurrentField>> dive_profiles;
};

/// A position fix: plan from `position` (planning frame) leaving at `time` (field time units).
struct position_update {
  double time = 0.0;
  Vec2 position{0.0, 0.0};
};

/// A new goal (planning frame).
struct goal_update {
  Vec2 goal{0.0, 0.0};
};

/// A finished plan. `forecast_version` is the version of the field the whole search ran on.
/// A problem the search rejects as malformed is published with status `cancelled` and the
/// reason in `result.message`; so is a search whose costing failed for good.
struct plan_result {
  std::uint64_t forecast_version = 0;
  std::uint64_t generation = 0;  ///< which search of the coordinator produced it
  SearchResult result;
};

/// The coordinator's counters (for tests, status and benchmarks).
struct coordinator_status {
  std::uint64_t generation = 0;       ///< incremented on every abandoned or started search
  std::uint64_t forecast_version = 0; ///< of the current problem
  std::uint64_t searches_started = 0;
  std::uint64_t searches_abandoned = 0;
  std::uint64_t plans_published = 0;
  std::uint64_t stale_replies = 0;    ///< cost replies of abandoned searches, dropped
  std::uint64_t costing_retries = 0;  ///< ranges resent after a costing error
  bool running = false;               ///< a search is in progress
};

/// Sizes of the coordinator's work units.
struct CoordinatorSettings {
  /// Expansions per slice; after a slice the coordinator sends itself `continue_atom` so other
  /// messages are handled in between (>= 1).
  std::size_t slice_expansions = 32;
  /// Ranges one expansion's edges are split into: ceil(edges / ranges) edges per request (>= 1).
  /// Normally the pool's worker count.
  std::size_t ranges = 1;
  /// Times one range is resent after a costing error before the search is given up.
  int max_costing_retries = 3;
};

}  // namespace meander::actors

// Local-only payloads (see the header comment).
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::cost_request)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::cost_reply)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::pool_status)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::plan_request)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::forecast_update)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::position_update)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::goal_update)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::plan_result)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::coordinator_status)

CAF_BEGIN_TYPE_ID_BLOCK(meander, caf::first_custom_type_id)
  CAF_ADD_TYPE_ID(meander, (meander::actors::cost_request))
  CAF_ADD_TYPE_ID(meander, (meander::actors::cost_reply))
  CAF_ADD_TYPE_ID(meander, (meander::actors::pool_status))
  CAF_ADD_TYPE_ID(meander, (meander::actors::plan_request))
  CAF_ADD_TYPE_ID(meander, (meander::actors::forecast_update))
  CAF_ADD_TYPE_ID(meander, (meander::actors::position_update))
  CAF_ADD_TYPE_ID(meander, (meander::actors::goal_update))
  CAF_ADD_TYPE_ID(meander, (meander::actors::plan_result))
  CAF_ADD_TYPE_ID(meander, (meander::actors::coordinator_status))
  /// Internal to the coordinator: run the next slice of search `generation`.
  CAF_ADD_ATOM(meander, meander::actors, continue_atom, "continue")
  /// Internal to the coordinator: start a search on the latest state (coalesces bursts).
  CAF_ADD_ATOM(meander, meander::actors, restart_atom, "restart")
CAF_END_TYPE_ID_BLOCK(meander)

namespace meander::actors {

using get_atom = caf::get_atom;

/// Routes cost requests round-robin to its workers (delegation: the worker replies to the
/// original requester) and replaces any worker that goes down. A request caught by a dying
/// worker fails with `sec::request_receiver_down`; the requester resends it.
using costing_pool_actor = costing_worker_actor::extend<caf::replies_to<get_atom>::with<pool_status>>;

/// Receives every plan the coordinator publishes.
using plan_subscriber_actor = caf::typed_actor<caf::reacts_to<plan_result>>;

/// Runs one search at a time in bounded slices over the costing pool; see search_coordinator.hpp.
using search_coordinator_actor =
    caf::typed_actor<caf::reacts_to<plan_request>, caf::reacts_to<forecast_update>,
                     caf::reacts_to<position_update>, caf::reacts_to<goal_update>,
                     caf::reacts_to<continue_atom, std::uint64_t>, caf::reacts_to<restart_atom>,
                     caf::replies_to<get_atom>::with<coordinator_status>>;

/// Announces every type of the block above (names for logs and `to_string`). Call once per
/// actor_system_config before constructing the system.
void register_meander_types(caf::actor_system_config& cfg);

}  // namespace meander::actors
