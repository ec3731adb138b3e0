#pragma once
/// The messages, atoms, settings and typed actor handles of Meander's actor runtime (CAF 0.17.6):
/// the one header that declares every message of every actor. The actors' headers
/// (costing_pool.hpp, search_coordinator.hpp, departure_scanner.hpp, battery_monitor.hpp,
/// forecast_ingest.hpp, current_interpolation.hpp) hold only their spawn functions and the
/// behaviour; docs/protocol.md has the same table with more words.
///
/// Every payload is local-only: it carries `shared_ptr`s to immutable domain values (fields,
/// graph, expansions, snapshots) and is allowed with `CAF_ALLOW_UNSAFE_MESSAGE_TYPE`. None of
/// them may cross the network; a payload that must would need an `inspect` overload.
///
/// One type-ID block, `meander` (from caf::first_custom_type_id), holds every message and atom
/// of every section below; register_meander_types announces it. Sections: costing and search
/// coordination, departure-time scanning, battery monitoring, forecast ingestion, current
/// interpolation and the runtime's relay. Handles that name the block's atoms follow the block
/// (CAF defines an atom's type inside its block).
///
/// | Actor | Receives | Replies / sends |
/// |---|---|---|
/// | costing worker | `cost_request` | replies `cost_reply` |
/// | costing pool | `cost_request` (delegated to a worker), `get_atom` | `cost_reply` (from the worker), `pool_status` |
/// | search coordinator | `plan_request`, `forecast_update`, `position_update`, `goal_update`, `get_atom`; internal `continue_atom`, `restart_atom` | sends `plan_result` to its subscriber; replies `coordinator_status` |
/// | plan subscriber | `plan_result` | — |
/// | departure scanner | `scan_request`, `get_atom` | replies `meander::ScanResult` (or an error), `scanner_status` |
/// | search worker | `departure_request`; internal `worker_slice` | replies `meander::ScanPoint` (or an error) |
/// | battery monitor | `battery_reading`, `plan_published`, `rearm_atom`, `get_atom` | sends `goal_update` to the coordinator and `fallback_triggered` to its subscriber; replies `battery_status` |
/// | forecast ingestion | `forecast_load`, `get_atom`, `idle_atom` | sends `forecast_snapshot` (versions 1, 2, ...) to the interpolation actor, `forecast_rejected` to its subscriber; replies `ingest_status`, `true` |
/// | current interpolation | `forecast_snapshot`, `current_query`, `get_atom`, `idle_atom` | sends `forecast_update` to the coordinator and `forecast_snapshot` to its subscriber (newer versions only); replies `current_samples`, the current `forecast_snapshot`, `true` |
/// | runtime relay (actors/runtime.cpp) | `forecast_snapshot`, `forecast_rejected`, `plan_result`, `fallback_triggered`, `position_update`, `goal_update`, `battery_reading`, `idle_atom` | sends `plan_request` / `forecast_update` / `position_update` / `goal_update` to the coordinator, `plan_published` to the battery monitor; replies whether the runtime is idle |

#include "config/mission_config.hpp"
#include "config/forecast_snapshot.hpp"
#include "domain/departure_scan.hpp"
#include "domain/energy_model.hpp"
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
#include <optional>
#include <string>
#include <vector>

namespace meander::actors {

// =============================================================================================
// Costing and search coordination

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

/// Cost edges [begin, end) of a round of expansions, the edges numbered across the batch in
/// order (expansion 0's edges first, then expansion 1's, ...). One message per worker per
/// round; a round is the expansion the search is waiting for plus any speculative look-ahead
/// expansions (CoordinatorSettings::lookahead_expansions).
struct cost_request {
  std::uint64_t generation = 0;  ///< the coordinator's search generation, echoed in the reply
  std::shared_ptr<const CostContext> context;
  std::shared_ptr<const std::vector<Expansion>> batch;
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// The arrivals of edges [begin, begin + costs.size()) of the requested batch, with the work
/// of each edge (so that reused speculative costs are counted exactly as if costed on demand).
struct cost_reply {
  std::uint64_t generation = 0;
  std::size_t begin = 0;
  std::vector<EdgeCost> costs;
  std::vector<CostCounters> counters;  ///< one per edge, same order as `costs`
};

/// Costs one range of a batch with meander::cost_expansion, edge by edge.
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
  /// When non-null, the graph masked with this forecast's land: it replaces the problem's
  /// graph. Null: the graph stays (analytic fields, or a sender that does not know).
  std::shared_ptr<const GridGraph> graph;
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
/// reason in `result.message`; so is a search whose costing failed for good. When the problem
/// refines (problem.refine.enabled) a found route is published only after its refinement:
/// `result` is then refine_route(problem, search result), with `result.refinement` filled
/// (its wall_s: the coordinator's time in the refinement's slices).
struct plan_result {
  std::uint64_t forecast_version = 0;
  std::uint64_t generation = 0;  ///< which search of the coordinator produced it
  SearchResult result;
};

/// What the coordinator is doing.
enum class coordinator_phase : unsigned char {
  idle,       ///< nothing to do: no problem yet, or the last plan is published
  searching,  ///< the graph search is running
  refining,   ///< the search found a route; its continuous refinement is running
};

/// "idle", "searching", "refining".
const char* to_string(coordinator_phase p) noexcept;

/// The coordinator's counters (for tests, status and benchmarks).
struct coordinator_status {
  std::uint64_t generation = 0;       ///< incremented on every abandoned or started search
  std::uint64_t forecast_version = 0; ///< of the current problem
  std::uint64_t searches_started = 0;
  std::uint64_t searches_abandoned = 0;
  std::uint64_t plans_published = 0;
  std::uint64_t stale_replies = 0;    ///< cost replies of abandoned searches, dropped
  std::uint64_t costing_retries = 0;  ///< ranges resent after a costing error
  std::uint64_t rounds = 0;           ///< cost rounds sent to the pool
  std::uint64_t speculated = 0;       ///< look-ahead expansions costed
  std::uint64_t speculation_hits = 0; ///< expansions whose costs came from the look-ahead
  std::uint64_t speculation_misses = 0;  ///< look-ahead costs unusable (label changed) or unused
  std::uint64_t refinements_started = 0;    ///< searches whose route went on to be refined
  std::uint64_t refinements_abandoned = 0;  ///< refinements dropped for newer data
  std::uint64_t refine_slices = 0;          ///< refinement slices run
  bool running = false;               ///< a search or a refinement is in progress
  coordinator_phase phase = coordinator_phase::idle;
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
  /// Speculative look-ahead: besides the expansion at the head of the queue, the edges of up to
  /// this many further queued vertices are costed in the same round (0: off). Their costs are
  /// used only if the vertex is later expanded with exactly the label and edges they were
  /// costed for, so the search is the same as without look-ahead; it only pays when there are
  /// idle threads.
  std::size_t lookahead_expansions = 0;
  /// Current-model calls per refinement slice (Refinement::step's max_cmc; 0: the whole
  /// refinement in one slice). Between
  /// slices the coordinator handles other messages, so new data preempts a refinement as it
  /// does a search. The refined route does not depend on it.
  std::uint64_t refine_slice_cmc = 20000;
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

// =============================================================================================
// Departure-time scanning.
// Behaviour: actors/departure_scanner.hpp.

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
  /// Current-model calls per slice of a departure's refinement (when its problem refines;
  /// 0: the whole refinement in one handler). The result does not depend on it.
  std::uint64_t refine_slice_cmc = 20000;
};

}  // namespace meander::actors

CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::scan_request)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::departure_request)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::worker_slice)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::scanner_status)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::ScanPoint)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::ScanResult)

// =============================================================================================
// Battery monitoring.
// Behaviour: actors/battery_monitor.hpp; the energy model: docs/energy.md.

namespace meander::actors {

/// A battery reading: `remaining_wh` left in the battery at mission time `time_s` (planning
/// time units: seconds for geographic missions).
struct battery_reading {
  double time_s = 0.0;
  double remaining_wh = 0.0;
};

/// A plan that the vehicle now follows. `to_fallback` says whether it leads to the fallback
/// goal (set by whoever forwards the coordinator's plans; the coordinator does not know).
struct plan_published {
  SearchResult plan;
  bool to_fallback = false;
};

/// The monitor's decision to divert to the fallback goal, sent once per decision.
struct fallback_triggered {
  double time_s = 0.0;        ///< of the reading the decision was made on
  double margin_wh = 0.0;     ///< remaining - reserve - needed (< 0)
  double remaining_wh = 0.0;  ///< as read
  double needed_wh = 0.0;     ///< worst-case energy of the plan that no longer fits
  Vec2 fallback_goal{0.0, 0.0};  ///< planning frame
};

/// What the monitor knows (for status, heartbeats and tests).
struct battery_status {
  bool has_check = false;       ///< `check` holds a result (a reading and a route were known)
  EnergyCheck check;            ///< the last check made
  bool has_plan = false;        ///< a route is current (the last plan accepted was found)
  bool plan_to_fallback = false;  ///< the current plan leads to the fallback goal
  bool fallback_active = false;   ///< the fallback decision has been made (until rearm_atom)
  std::uint64_t readings = 0;         ///< readings accepted
  std::uint64_t stale_readings = 0;   ///< older than the latest accepted one, dropped
  std::uint64_t rejected_readings = 0;  ///< negative or non-finite energy, dropped
  std::uint64_t plans = 0;            ///< plans accepted
  std::uint64_t stale_plans = 0;      ///< plans to the primary goal after the fallback decision
  std::uint64_t triggers = 0;         ///< fallback decisions made
};

/// The monitor's configuration.
struct BatteryMonitorSettings {
  GliderEnergyModel model;
  Vec2 fallback_goal{0.0, 0.0};  ///< the recovery point, planning frame
};

}  // namespace meander::actors

CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::battery_reading)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::plan_published)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::fallback_triggered)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::battery_status)

// =============================================================================================
// Forecast ingestion, current interpolation and the runtime's relay. Behaviour:
// actors/forecast_ingest.hpp, actors/current_interpolation.hpp, actors/runtime.cpp.

namespace meander::actors {

/// Load a forecast: netCDF `files` (read with the mission's `field` settings) or, when `files`
/// is empty, the analytic field `analytic` (planar missions). One message per forecast.
struct forecast_load {
  std::vector<std::string> files;
  std::optional<FieldConfig> analytic;
  std::string label;             ///< names the forecast in events; "": the files or the field kind
  /// Files only: the forecast must cover this planning time (the vehicle's latest time, s
  /// after the mission's departure). See make_forecast_snapshot.
  double coverage_time_s = 0.0;
};

/// An immutable, versioned forecast snapshot. Versions are 1, 2, 3, ... in the order the
/// ingestion actor accepted them; version 0 with a null snapshot means "none yet".
struct forecast_snapshot {
  std::uint64_t version = 0;
  std::shared_ptr<const ForecastSnapshot> snapshot;
};

/// A forecast that could not be used; nothing changed. `message` names the file (or key) and
/// why (a ForecastError's or ConfigError's what()).
struct forecast_rejected {
  std::string label;               ///< as requested, else the file names or the field kind
  std::vector<std::string> files;  ///< as requested (empty for an analytic field)
  std::string message;
};

/// What the ingestion actor has done (for status and tests).
struct ingest_status {
  std::uint64_t loaded = 0;    ///< snapshots published (the last one has version `loaded`)
  std::uint64_t rejected = 0;  ///< forecasts rejected
};

/// One point of a batched current query: planning-frame position and time.
struct current_point {
  double x = 0.0;
  double y = 0.0;
  double t = 0.0;
};

/// Velocities at many points of the current snapshot, in one message (never one per sample).
struct current_query {
  std::vector<current_point> points;
  /// Which field: -1 the snapshot's `field`; 0..n-1 its dive profile i (an index beyond the
  /// profiles answers every point with FieldStatus::outside_space).
  int profile = -1;
};

/// The answer to a current_query: one velocity and one status per point, in order. Without a
/// snapshot (version 0) every status is FieldStatus::outside_space and every velocity 0.
struct current_samples {
  std::uint64_t version = 0;  ///< of the snapshot the samples come from
  std::vector<Vec2> velocities;
  std::vector<FieldStatus> statuses;
};

}  // namespace meander::actors

CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::forecast_load)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::forecast_snapshot)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::forecast_rejected)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::ingest_status)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::current_query)
CAF_ALLOW_UNSAFE_MESSAGE_TYPE(meander::actors::current_samples)

// =============================================================================================
// The one type-ID block: every message and atom above and the coordinator's, battery monitor's
// and runtime's internal atoms, announced by register_meander_types (actors/protocol.cpp).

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
  CAF_ADD_TYPE_ID(meander, (meander::actors::scan_request))
  CAF_ADD_TYPE_ID(meander, (meander::actors::departure_request))
  CAF_ADD_TYPE_ID(meander, (meander::actors::worker_slice))
  CAF_ADD_TYPE_ID(meander, (meander::actors::scanner_status))
  CAF_ADD_TYPE_ID(meander, (meander::ScanPoint))
  CAF_ADD_TYPE_ID(meander, (meander::ScanResult))
  CAF_ADD_TYPE_ID(meander, (meander::actors::battery_reading))
  CAF_ADD_TYPE_ID(meander, (meander::actors::plan_published))
  CAF_ADD_TYPE_ID(meander, (meander::actors::fallback_triggered))
  CAF_ADD_TYPE_ID(meander, (meander::actors::battery_status))
  /// The operator set a new mission goal: a later shortfall may trigger a new fallback decision.
  CAF_ADD_ATOM(meander, meander::actors, rearm_atom, "batt_rearm")
  CAF_ADD_TYPE_ID(meander, (meander::actors::forecast_load))
  CAF_ADD_TYPE_ID(meander, (meander::actors::forecast_snapshot))
  CAF_ADD_TYPE_ID(meander, (meander::actors::forecast_rejected))
  CAF_ADD_TYPE_ID(meander, (meander::actors::ingest_status))
  CAF_ADD_TYPE_ID(meander, (meander::actors::current_query))
  CAF_ADD_TYPE_ID(meander, (meander::actors::current_samples))
  /// "Have you handled everything sent to you before this?": answered `true` once every
  /// earlier message is handled (the relay answers whether the whole runtime is idle).
  CAF_ADD_ATOM(meander, meander::actors, idle_atom, "idle_probe")
CAF_END_TYPE_ID_BLOCK(meander)

// =============================================================================================
// Typed actor handles that name the block's atoms.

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

/// Scans departure windows over its search workers; see spawn_departure_scanner.
using departure_scanner_actor =
    caf::typed_actor<caf::replies_to<scan_request>::with<ScanResult>,
                     caf::replies_to<caf::get_atom>::with<scanner_status>>;

/// Where the monitor sends the fallback goal: the search coordinator (any actor that accepts
/// `goal_update`; a search_coordinator_actor converts to it).
using goal_sink_actor = caf::typed_actor<caf::reacts_to<goal_update>>;

/// Receives every fallback decision.
using fallback_subscriber_actor = caf::typed_actor<caf::reacts_to<fallback_triggered>>;

/// Checks battery readings against the current plan; see spawn_battery_monitor.
using battery_monitor_actor =
    caf::typed_actor<caf::reacts_to<battery_reading>, caf::reacts_to<plan_published>,
                     caf::reacts_to<rearm_atom>,
                     caf::replies_to<get_atom>::with<battery_status>>;

/// Receives versioned snapshots (the interpolation actor from ingestion, the relay from
/// interpolation).
using forecast_snapshot_sink_actor = caf::typed_actor<caf::reacts_to<forecast_snapshot>>;

/// Receives rejected forecasts.
using forecast_rejected_sink_actor = caf::typed_actor<caf::reacts_to<forecast_rejected>>;

/// Receives forecast updates: the search coordinator (a search_coordinator_actor converts).
using forecast_update_sink_actor = caf::typed_actor<caf::reacts_to<forecast_update>>;

/// Loads forecasts off the hot path; see spawn_forecast_ingest.
using forecast_ingest_actor =
    caf::typed_actor<caf::reacts_to<forecast_load>, caf::replies_to<get_atom>::with<ingest_status>,
                     caf::replies_to<idle_atom>::with<bool>>;

/// Owns the current snapshot and serves it; see spawn_current_interpolation.
using current_interpolation_actor =
    caf::typed_actor<caf::reacts_to<forecast_snapshot>,
                     caf::replies_to<current_query>::with<current_samples>,
                     caf::replies_to<get_atom>::with<forecast_snapshot>,
                     caf::replies_to<idle_atom>::with<bool>>;

/// PlannerRuntime's hub (internal to actors/runtime.cpp): turns the actors' output into
/// RuntimeEvents and is the single sender of mission changes to the coordinator.
using runtime_relay_actor =
    caf::typed_actor<caf::reacts_to<forecast_snapshot>, caf::reacts_to<forecast_rejected>,
                     caf::reacts_to<plan_result>, caf::reacts_to<fallback_triggered>,
                     caf::reacts_to<position_update>, caf::reacts_to<goal_update>,
                     caf::reacts_to<battery_reading>, caf::replies_to<idle_atom>::with<bool>>;

/// Announces every type and atom of the `meander` block (names for logs and `to_string`).
/// Call once per actor_system_config before constructing the system; the only registration
/// there is (actors/protocol.cpp).
void register_meander_types(caf::actor_system_config& cfg);

}  // namespace meander::actors
