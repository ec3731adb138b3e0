#pragma once
/// A mission's plan outputs: the bridge from MissionConfig to the writers of
/// apps/output_writer.hpp, shared by `meander plan` and `meander daemon`.

#include "apps/output_writer.hpp"
#include "config/mission_config.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"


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

}  // namespace meander::app
