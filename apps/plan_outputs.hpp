#pragma once
/// A mission's plan outputs: the bridge from MissionConfig to the writers of
/// apps/output_writer.hpp, shared by `meander plan` and `meander daemon`.

#include "apps/output_writer.hpp"
#include "config/mission_config.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <functional>


namespace meander::app {

/// The writers' settings from a mission's `outputs` section.
OutputSettings output_settings(const OutputConfig& outputs);

/// The context for writing `result` of `problem` for mission `m`: its output settings and its
/// goal (metres and, geographic, WGS84 degrees as the mission file gives it), with `geo`
/// (null or without a mapping: planar). Wall time, publication stamp and field_is_plans are
/// left at their defaults (NaN, none, true) for the caller to set. The referenced objects must
/// outlive the context.
PlanOutputContext plan_output_context(const MissionConfig& m, const PlanningProblem& problem,
                                      const SearchResult& result, const GeoFrame* geo);

/// solve(problem, cancel) with the refinement's wall time measured: solve_graph (the search and
/// its fallbacks: the wide Zermelo cone, automatic holds), then, when problem.refine.enabled and
/// a route was found, refine_route on the problem variant that found it, timed with a steady clock into result.refinement->wall_s (the refinement alone;
/// the search's time is not in it). The route, arrival and report are solve()'s.
/// `before_refining`, when given, is called with the graph search's result just before the
/// refinement starts (not when there is none): `meander plan` ends its "searching" progress
/// stage there and begins "refining the route".
SearchResult solve_measured(const PlanningProblem& problem, const CancelChecker& cancel = {},
                            const std::function<void(const SearchResult&)>& before_refining = {});

}  // namespace meander::app
