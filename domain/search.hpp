#pragma once
/// The time-varying graph searches of Eichhorn & Kremer: TVE, A*TVE, ZTVE, ZA*TVE and their
/// robust forms RTVE, RA*TVE, RZTVE, RZA*TVE (Tables I and II). docs/algorithms.md says exactly
/// how each step of the paper is read.

#include "current_field.hpp"
#include "edge_cost.hpp"
#include "enum_names.hpp"
#include "grid_graph.hpp"
#include "geo_mapping.hpp"
#include "message_format.hpp"
#include "keep_out.hpp"
#include "uncertainty.hpp"

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace meander {

enum class Algorithm : unsigned char {
  tve, astar_tve, ztve, zastar_tve, rtve, rastar_tve, rztve, rzastar_tve,
};

struct AlgorithmTraits {
  bool robust;        ///< vertices carry [d-, d+] from ufunc over all parameter sets
  bool astar;         ///< priority f = d(+) + h with an admissible heuristic
  bool zermelo;       ///< successor edges pruned to +-dphi_max of the Zermelo-predicted track
  bool stop_at_goal;  ///< default: stop when the goal is extracted (Table II); TVE/RTVE of
                      ///< Table I run until the queue is empty
};

// The four functions below are read from the planner registry (planner.hpp, planner.cpp).

/// The traits of `a` (all false for a value with no registry row).
AlgorithmTraits traits(Algorithm a) noexcept;
/// The paper's name, e.g. "RZA*TVE" ("unknown" for a value with no registry row).
const char* name(Algorithm a) noexcept;
/// Accepts the paper's names in any case ("rza*tve") and "rzastar_tve"-style spellings.
std::optional<Algorithm> parse_algorithm(std::string_view text) noexcept;
/// Every registered algorithm, in enum order.
const std::vector<Algorithm>& all_algorithms() noexcept;
/// The paper's name; from_string(to_string(a)) == a. Same as name() / parse_algorithm().
inline const char* to_string(Algorithm a) noexcept { return name(a); }
/// Accepts what parse_algorithm accepts.
template <>
inline std::optional<Algorithm> from_string<Algorithm>(std::string_view text) noexcept {
  return parse_algorithm(text);
}

/// Outcome of a search. Everything but `running` is final.
enum class SearchStatus : unsigned char {
  running, found, no_route, cancelled, invalid_start, invalid_goal,
};
/// The snake_case name, e.g. "no_route" (as route.json and logs write it).
const char* to_string(SearchStatus s) noexcept;
template <>
std::optional<SearchStatus> from_string<SearchStatus>(std::string_view text) noexcept;

struct SearchSettings {
  Algorithm algorithm = Algorithm::rzastar_tve;
  /// Half-width of the cone of successor edges kept around a predicted track direction (rad).
  double dphi_max_rad = 30.0 * kPi / 180.0;
  /// Heun steps of Zermelo's heading equation along the incoming edge (1 to 63).
  int zermelo_steps = 2;
  /// Overrides the algorithm's default goal test when set.
  std::optional<bool> stop_at_goal;
};

/// Continuous refinement of the route a search found (domain/route_refine.hpp): run by solve(),
/// scan_departures() and the actor runtime after the search, never by Search itself.
struct RefineSettings {
  bool enabled = true;  ///< `search.refine`
  /// Work budget in current-model calls, as a multiple of the search's own (> 0); the
  /// refinement stops with status `budget` when it is spent.
  double work_fraction = 1.0;
  /// A refinement level gaining less than this fraction of the trip time ends it (> 0).
  double tolerance = 2e-4;
  /// Legs are split down to this length, in grid spacings (> 0).
  double finest_leg_spacings = 2.0;
};

/// Everything a search needs. Positions are in the planning frame, times in field time units.
struct PlanningProblem {
  /// The current field; with dive profiles, the first profile's (used for plots and summaries).
  std::shared_ptr<const CurrentField> field;
  /// Optional: one field per dive profile (depth band). When non-empty every edge is costed in
  /// each and flown with the fastest; `field` is then ignored by the search.
  std::vector<std::shared_ptr<const CurrentField>> dive_profiles;
  std::shared_ptr<const GridGraph> graph;
  /// Keep-out zones (planning frame, field time); null: none. Every edge is tested exactly
  /// against them (EdgeCostModel::robust_cost), as are the operator files' thinned legs.
  std::shared_ptr<const KeepOutSet> keep_out;
  double vehicle_speed = 0.0;       ///< nominal speed through water (velocity units, > 0)
  UncertaintyModel uncertainty;     ///< used by robust algorithms; nominal ones ignore it
  CostSettings cost;
  RobustSettings robust;
  SearchSettings search;
  RefineSettings refine;
  Vec2 start{0.0, 0.0};
  Vec2 goal{0.0, 0.0};
  double depart_time = 0.0;
  /// A geographic mission's frame (mapping null: planar). Only for messages: the search's
  /// statuses and messages name points in lon/lat and times in UTC with it.
  GeoFrame geo;
};

struct Waypoint {
  Vec2 position;
  /// The grid vertex, or kNoVertex for the mission's own start and goal when they are not
  /// vertices (see "Start and goal connectors" at Search).
  VertexId vertex = kNoVertex;
  Interval arrival;  ///< [t-, t+]; t- == t+ for nominal algorithms
  int profile = -1;  ///< dive profile flown on the leg into this waypoint; -1 at the start
  /// Time (time units) the vehicle holds here before it leaves on the next leg (0 unless
  /// CostSettings::max_hold allowed a hold); the next waypoint's arrival includes it.
  double hold = 0.0;
};

/// What a continuous refinement did to a route (route.json's `refinement`).
struct RefinementReport {
  /// "converged", "budget", "cancelled" or "skipped" (to_string(RefineStatus)).
  const char* status = "skipped";
  bool improved = false;          ///< the refined route replaced the graph route
  Interval graph_arrival;         ///< at the goal, as the search found it
  Interval refined_arrival;       ///< at the goal after refinement (== graph_arrival if kept)
  std::size_t graph_waypoints = 0;
  std::size_t refined_waypoints = 0;
  CostCounters work;              ///< the refinement's own (rcfc: legs costed)
  std::uint64_t budget_cmc = 0;   ///< its budget of current-model calls (0: none)
  int sweeps = 0;                 ///< coordinate-descent sweeps
  int levels = 0;                 ///< subdivision levels
  /// Seconds of wall time, filled by the caller that measured it (domain code has no clock);
  /// negative when not measured.
  double wall_s = -1.0;
};

struct SearchResult {
  SearchStatus status = SearchStatus::running;
  Algorithm algorithm = Algorithm::tve;
  double depart_time = 0.0;
  Interval arrival;              ///< at the goal; infinite unless found
  /// The mission's start first and its goal last (exactly problem.start and problem.goal),
  /// grid vertices between; empty unless found.
  std::vector<Waypoint> path;
  CostCounters counters;
  std::string message;           ///< why, for invalid_start / invalid_goal / no_route
  /// For no_route, the main reason: "separated_by_land" (start and goal in different water
  /// bodies of the grid), "coverage_ended", "cross_current", "land", "keep_out",
  /// "outside_field", "unreachable", "start_walled_in", "zermelo_cone" (set by solve(): the
  /// cone pruned the way), or (set by solve() after a nominal re-check) "uncertainty"; else empty.
  std::string no_route_kind;
  /// Set when a refinement ran (or was skipped) on this result; the arrival, path and
  /// counters above are then the refined route's (counters stay the search's own).
  std::optional<RefinementReport> refinement;
};

/// The fields a search over `p` costs edges in: its dive profiles when there are any, else
/// `p.field`. Throws std::invalid_argument for a missing field or graph, or more than 255
/// profiles. Search and anything that costs edges for it (the actor runtime's costing context)
/// build their EdgeCostModel from this, so they cannot drift apart.
std::vector<const CurrentField*> profile_fields(const PlanningProblem& p);

/// The uncertainty model a search over `p` costs with: `p.uncertainty` for the robust
/// algorithms, the nominal model otherwise.
UncertaintyModel search_uncertainty(const PlanningProblem& p);

/// The sentence a no_route message ends with when holding might help (solve() replaces it).
extern const char* const kHoldHint;

/// Polled between expansions; returning true cancels the search (status `cancelled`).
using CancelChecker = std::function<bool()>;

/// The successor edges of one expansion that need costing: the unit of parallel work.
struct Expansion {
  struct Edge {
    VertexId to;
    Vec2 to_position;
  };
  VertexId from = kNoVertex;
  Vec2 from_position{0.0, 0.0};
  Interval depart;  ///< [d-[from], d+[from]]
  std::vector<Edge> edges;
};

/// The look-ahead window the actor runtime uses unless configured otherwise: the edges of this
/// many queued vertices are costed ahead (see Search::peek_expansions). Measured on the bench
/// problem (`meander bench actors`): about 98 % of them are used, and with two costing rounds
/// in flight it keeps two workers busy; on one worker it costs 0 to 4 % against the
/// synchronous search (docs/benchmarks.md).
inline constexpr std::size_t kDefaultLookaheadExpansions = 8;

/// Whether costs made for `speculated` can stand in for those of `actual`: same vertex and
/// exactly the same departure interval (each edge's cost then only depends on its target).
inline bool same_inputs(const Expansion& speculated, const Expansion& actual) noexcept {
  return speculated.from == actual.from && speculated.depart.lo == actual.depart.lo &&
         speculated.depart.hi == actual.depart.hi;
}

/// The cost of edge `i` of `x`: what cost_expansion writes to costs[i], its work added to
/// `counters`.
EdgeCost cost_edge(const EdgeCostModel& model, const UncertaintyModel& uncertainty,
                   const Expansion& x, std::size_t i, CostCounters& counters) noexcept;

/// Costs edges [begin, end) of `x` into costs[begin..end): a pure function of its arguments,
/// safe to run for disjoint ranges on several threads at once.
void cost_expansion(const EdgeCostModel& model, const UncertaintyModel& uncertainty,
                    const Expansion& x, std::size_t begin, std::size_t end, EdgeCost* costs,
                    CostCounters& counters) noexcept;

/// The radius (planning units) within which the start and the goal are joined to grid
/// vertices: twice the longest edge of the graph's connectivity (8: 2 sqrt 2, 16: 2 sqrt 5,
/// 32: 2 sqrt 13 spacings; about 24, 60 and 160 vertices). A point inside any cell reaches its
/// cell's four corners, and the connectors' directions are finer than the grid's own, so a
/// slow vehicle in a strong current (which can only make good a narrow cone of tracks) still
/// finds a connector it can fly.
double connector_radius(const GridGraph& g) noexcept;

/// One search over one problem, resumable in bounded slices.
///
/// Start and goal connectors: a start (goal) that is not a grid vertex (within 1e-9 spacings)
/// is a vertex of its own, joined by straight connectors to every grid vertex within
/// connector_radius() (and start to goal directly when they are that close). A connector is an
/// edge like any other: costed robustly in every dive profile by the same EdgeCostModel
/// (clearance included) and kept only when it is clear of the graph's land cells
/// (GridGraph::segment_clear). So the route, its arrival interval and every output begin at the
/// mission's start and end at its goal. A start or goal on a vertex is that vertex, as in the
/// paper (the benchmark's counters are unchanged).
///
/// Synchronous use: `step(n)` until the status is final, then `result()`. Parallel use (the
/// actor runtime): `next_expansion()` hands out the edges of one expansion, the caller costs
/// them (for instance with `cost_expansion` on several workers) and passes the arrivals to
/// `complete_expansion()`. Both ways give the same result, however the work is sliced.
///
/// Not thread-safe: one owner drives it. The problem's field and graph are shared immutably.
class Search {
 public:
  /// Throws std::invalid_argument when the problem is malformed (null field or graph,
  /// non-positive speed, bad settings). A start or goal off the grid or in land is not an
  /// exception but the status invalid_start / invalid_goal.
  explicit Search(PlanningProblem problem);

  SearchStatus status() const noexcept { return status_; }

  /// Runs at most `max_expansions` expansions (0: no limit), polling `cancel` before each.
  SearchStatus step(std::size_t max_expansions, const CancelChecker& cancel = {});

  /// Pops the next vertex to expand and fills `out` with its successor edges (possibly none).
  /// Returns false when the search has ended instead (status() says how). Must be followed by
  /// complete_expansion() before the next call.
  bool next_expansion(Expansion& out);
  /// Relaxes the edges of `x` with their costs (same order as x.edges).
  void complete_expansion(const Expansion& x, const EdgeCost* costs, const CostCounters& work);

  /// Speculation support: fills `out` with the expansions of up to `max_count` queued vertices,
  /// in the order next_expansion() would hand them out if no label changed in between (current
  /// queue entries only; stops before the goal when the search stops there). Changes nothing:
  /// not the queue, the labels or the counters. May be called with an expansion open.
  ///
  /// An edge's cost is a pure function of (from_position, depart, to_position), so costs made
  /// for a peeked expansion are exactly those of a later next_expansion() of the same vertex
  /// whenever its `depart` is still the same (see `same_inputs`). Labels only decrease, so the
  /// later expansion's edges are then a subset of the peeked ones, except when the Zermelo cone
  /// moved; callers must match edges by target vertex and treat a missing one as a miss.
  ///
  /// `skip(v, depart)`, when given, leaves out a vertex whose expansion the caller already has
  /// for that departure interval (skipped vertices do not count toward `max_count` and cost no
  /// expansion building); `max_visit` > 0 bounds the queued vertices looked at, skipped or not.
  void peek_expansions(std::size_t max_count, std::vector<Expansion>& out,
                       const std::function<bool(VertexId, const Interval&)>& skip = {},
                       std::size_t max_visit = 0) const;

  /// Ends the search with status `cancelled` (no-op once final).
  void cancel_search() noexcept;

  /// The result so far; the path is filled once status is `found`.
  SearchResult result() const;

  /// Arrival label of a vertex ({inf, inf} when unreached). For full searches this is the
  /// earliest-arrival map from the start.
  Interval label(VertexId v) const noexcept;

  const PlanningProblem& problem() const noexcept { return problem_; }
  const EdgeCostModel& cost_model() const noexcept { return cost_; }
  const UncertaintyModel& uncertainty() const noexcept { return uncertainty_; }
  const CostCounters& counters() const noexcept { return counters_; }

 private:
  struct QueueEntry {
    double key;
    VertexId v;
    bool operator>(const QueueEntry& o) const noexcept {
      return key > o.key || (key == o.key && v > o.v);
    }
  };
  double heuristic(VertexId v) const noexcept;
  /// Zermelo-predicted track directions leaving u; adds its current-model calls to `cmc`.
  void predicted_directions(VertexId u, std::vector<double>& dirs, std::uint64_t& cmc) const;
  /// The successor edges of u at the current labels (`dirs` is scratch).
  void build_expansion(VertexId u, Expansion& out, std::vector<double>& dirs,
                       std::uint64_t& cmc) const;
  void finish(SearchStatus s) noexcept { status_ = s; }
  /// Planning position of a grid vertex or of the virtual start/goal.
  Vec2 pos(VertexId v) const noexcept;
  bool links_goal(VertexId v) const noexcept;
  MessageFormat format() const noexcept { return MessageFormat{&problem_.geo}; }
  /// The no-route message: the reached area, where it ends and why (sets no_route_kind_).
  std::string no_route_message() const;

  PlanningProblem problem_;
  AlgorithmTraits traits_;
  bool stop_at_goal_;
  UncertaintyModel uncertainty_;
  EdgeCostModel cost_;
  SearchStatus status_ = SearchStatus::running;
  std::string message_;
  mutable std::string no_route_kind_;
  VertexId start_ = kNoVertex;  // a grid vertex, or virtual_start() = vertex_count() + 1
  VertexId goal_ = kNoVertex;   // a grid vertex, or virtual_goal() = vertex_count()
  std::vector<VertexId> start_links_;  // grid vertices the virtual start connects to
  std::vector<VertexId> goal_links_;   // sorted: grid vertices connected to the virtual goal
  bool start_goal_link_ = false;       // the virtual start connects straight to the goal
  double h_scale_ = 0.0;  // 1 / (max vehicle speed + max current), time per length

  std::vector<double> d_lo_, d_hi_;  // [d-, d+] per vertex
  std::vector<double> key_;          // current queue key per vertex (inf when not queued)
  std::vector<VertexId> parent_;
  std::vector<unsigned char> profile_;  // dive profile of the edge parent -> vertex
  std::vector<unsigned char> fail_;  // why edges out of a vertex failed (kFail* bits)
  static constexpr unsigned char kFailCross = 1, kFailCoverage = 2, kFailLand = 4, kFailOutside = 8,
                                 kFailKeepOut = 16;
  std::vector<double> hold_;  // hold at the parent before the edge parent -> vertex (max_hold > 0)
  /// Binary min-heap on (key, v) kept with std::push_heap / std::pop_heap and
  /// std::greater, exactly as std::priority_queue would, but open to peek_expansions().
  std::vector<QueueEntry> heap_;
  CostCounters counters_;
  bool expansion_open_ = false;
  std::vector<double> dirs_;  // scratch
  Expansion scratch_;
  std::vector<EdgeCost> scratch_costs_;
};

/// Runs a search to completion in slices of `slice_expansions` (0: one slice).
SearchResult run_search(const PlanningProblem& problem, const CancelChecker& cancel = {},
                        std::size_t slice_expansions = 0);

/// Zermelo's navigation equation for the heading theta (rad) of a vehicle in current gradient g:
/// dtheta/dt = sin^2 th v_x + sin th cos th (u_x - v_y) - cos^2 th u_y.
inline double zermelo_heading_rate(double theta, const FlowGradient& g) noexcept {
  const double s = std::sin(theta), c = std::cos(theta);
  return s * s * g.v_x + s * c * (g.u_x - g.v_y) - c * c * g.u_y;
}

/// The heading (rad) that keeps the ground track on unit direction `e` in current `c` at speed
/// `speed`; nullopt when the cross current is at least the speed.
std::optional<double> track_keeping_heading(const Vec2& e, const Vec2& c, double speed) noexcept;

}  // namespace meander
