// The bridge from MissionConfig to the plan output writers.
#include "apps/plan_outputs.hpp"

namespace meander::app {

OutputSettings output_settings(const OutputConfig& outputs) {
  OutputSettings s;
  s.goto_options.max_waypoints = static_cast<std::size_t>(outputs.goto_max_waypoints);
  s.goto_options.list_when_wpt_dist_m = outputs.goto_wpt_dist_m;
  s.goto_options.initial_wpt = outputs.goto_initial_wpt;
  s.goto_options.num_legs_to_run = outputs.goto_num_legs_to_run;
  s.goto_file = outputs.goto_file;
  s.moos_grid = outputs.moos_grid;
  return s;
}

PlanOutputContext plan_output_context(const MissionConfig& m, const PlanningProblem& problem,
                                      const SearchResult& result, const GeoFrame* geo) {
  PlanOutputContext ctx(problem, result);
  ctx.geo = geo;
  ctx.outputs = output_settings(m.outputs);
  ctx.goal_m = m.goal;
  if (ctx.geographic()) ctx.goal_lonlat_deg = m.geo.goal_lonlat;
  return ctx;
}

}  // namespace meander::app
