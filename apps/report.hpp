#pragma once
/// Operator outputs of `meander plan`: route.json, route.csv and plot.svg.

#include "domain/search.hpp"

#include <string>

namespace meander {

/// route.json: status, algorithm, departure_time, arrival_time {min, max}, waypoints
/// [{x, y, t_min, t_max}], counters {rcfc, cfc, cmc, expanded}, wall_time_s, plus the problem
/// summary (start, goal, vehicle speed, grid, uncertainty). Infinite times are written as null.
std::string route_json(const PlanningProblem& problem, const SearchResult& result,
                       double wall_time_s);

/// route.csv: header "index,x,y,t_min,t_max" then one line per waypoint.
std::string route_csv(const SearchResult& result);

/// plot.svg: current speed (colour) and arrows at the departure time over the graph's domain,
/// land cells, the route, start and goal (the paper's Figure 6), and beneath it the arrival
/// intervals [t-, t+] along the route (Figure 9). Valid for every status (no route: no line).
std::string plot_svg(const PlanningProblem& problem, const SearchResult& result);

/// Writes `content` to `path` atomically (temporary file in the same directory, fsync, rename).
/// Throws std::runtime_error naming the path and the system error.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace meander
