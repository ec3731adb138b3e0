#pragma once
/// The operator files of a geographic plan (GeoJSON, the Slocum goto list, the MOOS-IvP points),
/// shared by `meander plan` and `meander daemon` (moved out of plan_command.cpp unchanged).

#include "config/mission_config.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/search.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace meander::app {

/// GeoJSON, the Slocum goto list (thinned to the cap, the start dropped: the glider is there)
/// and the MOOS-IvP points string, each written atomically into `dir`. Returns the file names
/// written; nothing for a route of fewer than two waypoints. `geo.mapping` must be set.
std::vector<std::string> write_operator_outputs(const std::filesystem::path& dir,
                                                const MissionConfig& m, const SearchResult& r,
                                                const GeoFrame& geo);

}  // namespace meander::app
