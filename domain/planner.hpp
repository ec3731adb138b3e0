#pragma once
/// The planner interface and the registry of search variants (OMPL's `Planner` in small).
///
/// A planner takes a PlanningProblem and a cancel condition and returns a SearchResult: its
/// status (found, no_route, cancelled, invalid_start, invalid_goal), its work counters and, when
/// found, the route. Expected outcomes are statuses; exceptions only mean a malformed problem.
///
/// Every search variant is one row of the registry (planner.cpp); `all_algorithms()`, `name()`,
/// `parse_algorithm()` and `traits()` (search.hpp) are read from it. To add a variant: add its
/// value to `Algorithm` (search.hpp) and its row to the registry, in the enum's order (a
/// static_assert checks), plus its code if the shared `Search` cannot run it. Variants whose
/// behaviour is expressed by `AlgorithmTraits` share `Search` (and so the actor runtime's
/// batch API); a variant with a solve function of its own runs synchronously only.

#include "search.hpp"

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

namespace meander {

/// Runs one planner on `problem` (whose `search.algorithm` names that planner) to a final
/// status, polling `cancel` before each expansion (status `cancelled` when it returns true).
/// Throws std::invalid_argument for a malformed problem (see Search::Search).
using PlannerSolveFn = SearchResult (*)(const PlanningProblem& problem, const CancelChecker& cancel);

/// One registered search variant. Plain constant data.
struct PlannerInfo {
  Algorithm algorithm;    ///< its value in `Algorithm`; the registry is in enum order
  const char* name;       ///< the paper's name, e.g. "RZA*TVE"; unique, ASCII
  const char* key;        ///< snake_case spelling, e.g. "rzastar_tve"; unique, lower case
  AlgorithmTraits traits;
  const char* summary;    ///< one line for help texts and docs
  PlannerSolveFn solve;   ///< never null
};

/// Every registered planner, in `Algorithm` order (so `planner_registry()[int(a)]` is `a`'s).
const std::vector<PlannerInfo>& planner_registry() noexcept;

/// The registry row of `a`. Throws std::invalid_argument for a value with no row (a cast
/// integer), which is misuse.
const PlannerInfo& planner_info(Algorithm a);

/// The planner named `text`: the paper's name in any case ("rza*tve") or its key
/// ("rzastar_tve"); nullptr when none matches.
const PlannerInfo* find_planner(std::string_view text) noexcept;

/// Runs the planner `problem.search.algorithm` names: `planner_info(...).solve(problem, cancel)`.
/// When it finds no route because edges could not be flown at the times tried (cross currents,
/// keep-out zones, a start walled in) and the problem does not hold (cost.max_hold == 0) in a
/// field that changes in time, it searches again with automatic_holds() and, if that finds a
/// route, returns it with a message saying it was found only by holding (and where). A
/// remaining no_route of a robust algorithm is then explained by explain_no_route().
/// A found route is then refined continuously (route_refine.hpp) when problem.refine.enabled,
/// with the problem variant that found it (the wide cone or the holds): `refinement` reports
/// it, and the arrival and path are the refined route's when that is earlier.
SearchResult solve(const PlanningProblem& problem, const CancelChecker& cancel = {});

/// solve() without its refinement: the search and its fallbacks. When `used` is given it
/// receives the problem variant that found the route (the problem itself, or its wide-cone or
/// holding variant), which a refinement of the route must cost its legs with:
/// solve(p) == refine_route(used, solve_graph(p, cancel, &used)) for a found route.
SearchResult solve_graph(const PlanningProblem& problem, const CancelChecker& cancel = {},
                         PlanningProblem* used = nullptr);

/// The holds solve() tries when a problem without holding finds no route: steps of a quarter of
/// the fields' time scale (the shortest), 64 of them; for steady fields with keep-out zones that
/// have time windows, 1 h steps (in time units: seconds) over 64 h. nullopt when the problem
/// already holds or nothing in it changes in time.
std::optional<CostSettings> automatic_holds(const PlanningProblem& problem);

/// For a robust search that found no route with a non-nominal uncertainty box: runs the nominal
/// form of its algorithm (RZA*TVE -> ZA*TVE, ...) and appends to `result.message` whether a
/// nominal route exists and its arrival (then `no_route_kind` = "uncertainty": the box is too
/// wide). Anything else is left as it is.
void explain_no_route(const PlanningProblem& problem, SearchResult& result,
                      const CancelChecker& cancel = {});

/// The solve function of every variant that `Search` implements: run_search in one slice.
SearchResult solve_with_search(const PlanningProblem& problem, const CancelChecker& cancel);

}  // namespace meander
