// `meander plan` and `meander scan`.
#include "apps/commands.hpp"
#include "apps/output_writer.hpp"
#include "apps/plan_outputs.hpp"
#include "apps/report.hpp"
#include "config/mission_config.hpp"
#include "config/problem_builder.hpp"
#include "config/netcdf_forecast.hpp"
#include "domain/departure_scan.hpp"
#include "domain/planner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace meander::app {

namespace {

/// Loads the mission (file or embedded default) and applies a command-line algorithm override.
/// Prints the reason and returns false on bad input.
bool load_mission(const std::string& path, const std::string& algorithm, MissionConfig& out) {
  try {
    out = path.empty() ? parse_mission_config(default_mission_yaml(), "<embedded default mission>")
                       : load_mission_config(path);
  } catch (const ConfigError& e) {
    std::cerr << "meander: " << e.what() << "\n";
    return false;
  } catch (const std::invalid_argument& e) {  // e.g. an invalid mapping origin
    std::cerr << "meander: " << (path.empty() ? "<embedded default mission>" : path) << ": "
              << e.what() << "\n";
    return false;
  }
  if (!algorithm.empty()) {
    const auto a = parse_algorithm(algorithm);
    if (!a) {
      std::cerr << "meander: --algorithm: unknown algorithm '" << algorithm
                << "' (expected one of TVE, A*TVE, ZTVE, ZA*TVE, RTVE, RA*TVE, RZTVE, RZA*TVE)\n";
      return false;
    }
    out.search.algorithm = *a;
  }
  return true;
}

std::string interval_text(const Interval& i) {
  char buf[96];
  if (!i.finite()) return "-";
  if (i.lo == i.hi)
    std::snprintf(buf, sizeof buf, "%.4f", i.lo);
  else
    std::snprintf(buf, sizeof buf, "[%.4f, %.4f]", i.lo, i.hi);
  return buf;
}

/// make_problem re-checks the domain's invariants; a violation the config reader let through is
/// still bad input, reported against the file.
bool build_problem(const MissionConfig& m, PlanningProblem& out) {
  try {
    out = make_problem(m);
    return true;
  } catch (const ConfigError& e) {
    std::cerr << "meander: " << e.what() << "\n";
  } catch (const ForecastError& e) {
    std::cerr << "meander: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "meander: " << m.source << ": " << e.what() << "\n";
  }
  return false;
}

int exit_code(SearchStatus s) {
  switch (s) {
    case SearchStatus::found: return kExitOk;
    case SearchStatus::no_route: return kExitNoRoute;
    case SearchStatus::invalid_start:
    case SearchStatus::invalid_goal: return kExitBadInput;
    default: return kExitIo;
  }
}

}  // namespace

int run_plan(const PlanOptions& o) {
  if (o.example_config) {
    std::cout << example_config_yaml();
    return kExitOk;
  }
  MissionConfig m;
  if (!load_mission(o.config_path, o.algorithm, m)) return kExitBadInput;
  PlanningProblem problem;
  if (!build_problem(m, problem)) return kExitBadInput;

  const auto t0 = std::chrono::steady_clock::now();
  const SearchResult r = solve(problem);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (r.status == SearchStatus::invalid_start || r.status == SearchStatus::invalid_goal) {
    std::cerr << "meander: " << m.source << ": "
              << (r.status == SearchStatus::invalid_start ? "mission.start" : "mission.goal")
              << ": " << r.message << "\n";
    return kExitBadInput;
  }

  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::cerr << "meander: --out: cannot create directory '" << o.out_dir << "': " << ec.message()
              << "\n";
    return kExitIo;
  }
  const std::filesystem::path dir(o.out_dir);
  const GeoFrame geo = geo_frame(m);
  const GeoFrame* geo_ptr = geo.mapping ? &geo : nullptr;
  PlanOutputContext outputs = plan_output_context(m, problem, r, geo_ptr);
  outputs.wall_time_s = wall_s;
  WrittenOutputs files;
  try {
    files = write_plan_outputs(dir, outputs);
  } catch (const std::runtime_error& e) {
    // A goto cap that cannot keep every leg clear is the configuration's (exit 2, naming the
    // key); anything else is the disk's (exit 1). Either way no file of this plan is written.
    const std::string what = e.what();
    const bool cap = what.rfind("outputs.goto_max_waypoints", 0) == 0;
    std::cerr << "meander: " << (cap ? m.source + ": " : std::string()) << what
              << " (no output written; the route was " << to_string(r.status) << ")\n";
    return cap ? kExitBadInput : kExitIo;
  }

  const GridGraph& g = *problem.graph;
  std::printf("meander plan: %s\n", m.source.c_str());
  std::printf("  field        %s\n", problem.field->describe().c_str());
  std::printf("  uncertainty  %s\n", traits(r.algorithm).robust
                                          ? problem.uncertainty.describe().c_str()
                                          : "nominal (the algorithm is not robust)");
  std::printf("  graph        %u x %u vertices, spacing %g, %d neighbours\n", g.nx(), g.ny(),
              g.spacing(), g.connectivity());
  std::printf("  algorithm    %s\n", name(r.algorithm));
  if (geo_ptr) {
    std::printf("  from (lon %.5f, lat %.5f) to (lon %.5f, lat %.5f), departing %s\n",
                m.geo.start_lonlat.x(), m.geo.start_lonlat.y(), m.geo.goal_lonlat.x(),
                m.geo.goal_lonlat.y(), iso8601_utc(m.geo.depart_unix_s).c_str());
    std::printf("  frame        tangent plane about (lon %.5f, lat %.5f), metres and seconds\n",
                m.geo.origin_lon_deg, m.geo.origin_lat_deg);
  } else {
    std::printf("  from (%g, %g) to (%g, %g), departing %g\n", m.start.x(), m.start.y(), m.goal.x(),
                m.goal.y(), m.departure_time);
  }
  std::printf("  status       %s%s%s\n", to_string(r.status), r.message.empty() ? "" : ": ",
              r.message.c_str());
  if (r.status == SearchStatus::no_route)  // the reason, in one line, where errors go
    std::cerr << "meander: " << m.source << ": no route (" << r.no_route_kind << "): " << r.message
              << "\n";
  if (r.status == SearchStatus::found) {
    const Interval travel{r.arrival.lo - r.depart_time, r.arrival.hi - r.depart_time};
    std::printf("  arrival      %s (travel time %s) over %zu waypoints\n",
                interval_text(r.arrival).c_str(), interval_text(travel).c_str(), r.path.size());
    if (geo_ptr)
      std::printf("  arrival UTC  %s .. %s (%.2f .. %.2f h)\n",
                  iso8601_utc(geo.epoch_unix_s + r.arrival.lo).c_str(),
                  iso8601_utc(geo.epoch_unix_s + r.arrival.hi).c_str(), travel.lo / 3600.0,
                  travel.hi / 3600.0);
  }
  std::printf("  work         RCFC %llu, CFC %llu, CMC %llu, expanded %llu in %.3f s\n",
              static_cast<unsigned long long>(r.counters.rcfc),
              static_cast<unsigned long long>(r.counters.cfc),
              static_cast<unsigned long long>(r.counters.cmc),
              static_cast<unsigned long long>(r.counters.expanded), wall_s);
  std::printf("  wrote        ");
  for (std::size_t k = 0; k < files.written.size(); ++k)
    std::printf("%s%s", k ? ", " : "", files.written[k].c_str());
  std::printf("\n");
  return exit_code(r.status);
}

int run_scan(const ScanOptions& o) {
  MissionConfig m;
  if (!load_mission(o.config_path, o.algorithm, m)) return kExitBadInput;
  ScanSettings s = m.scan;
  if (o.window.size() == 2) {
    s.window_begin = o.window[0];
    s.window_end = o.window[1];
  }
  if (o.steps != 0) s.steps = o.steps;
  m.scan = s;  // a forecast mission reads the times the scan needs
  if (!(std::isfinite(s.window_begin) && std::isfinite(s.window_end)) ||
      s.window_end < s.window_begin) {
    std::cerr << "meander: --window: needs two finite times T0 <= T1\n";
    return kExitBadInput;
  }
  if (s.steps < 1 || (s.window_end > s.window_begin && s.steps < 2)) {
    std::cerr << "meander: --steps: a window of positive width needs at least 2 steps\n";
    return kExitBadInput;
  }
  PlanningProblem problem;
  if (!build_problem(m, problem)) return kExitBadInput;
  {
    const Search probe(problem);
    if (probe.status() == SearchStatus::invalid_start || probe.status() == SearchStatus::invalid_goal) {
      std::cerr << "meander: " << m.source << ": "
                << (probe.status() == SearchStatus::invalid_start ? "mission.start" : "mission.goal")
                << ": " << probe.result().message << "\n";
      return kExitBadInput;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ScanResult r = scan_departures(problem, s);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::ostringstream csv;
  csv << "depart,status,arrival_min,arrival_max,travel_time\n";
  std::printf("meander scan: %s, %s, window [%g, %g], %d steps, %d refinement levels\n",
              m.source.c_str(), name(m.search.algorithm), s.window_begin, s.window_end, s.steps,
              s.refine_levels);
  std::printf("  %12s  %-9s  %-24s  %12s\n", "departure", "status", "arrival", "travel time");
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    const auto& p = r.curve[i];
    std::printf("  %12.4f  %-9s  %-24s  %12s%s\n", p.depart, to_string(p.status),
                interval_text(p.arrival).c_str(),
                p.travel_time < kInfinity ? interval_text({p.travel_time, p.travel_time}).c_str() : "-",
                r.best && *r.best == i ? "  <- optimum" : "");
    char line[160];
    std::snprintf(line, sizeof line, "%.10g,%s,%.10g,%.10g,%.10g\n", p.depart, to_string(p.status),
                  p.arrival.lo, p.arrival.hi, p.travel_time);
    csv << line;
  }
  if (r.best) {
    const auto& b = r.curve[*r.best];
    std::printf("  optimum: depart %.4f, worst-case travel time %.4f, arrival %s\n", b.depart,
                b.travel_time, interval_text(b.arrival).c_str());
  } else {
    std::printf("  no departure in the window has a route\n");
  }
  std::printf("  %zu searches, CFC %llu, CMC %llu, %.3f s\n", r.curve.size(),
              static_cast<unsigned long long>(r.total.cfc),
              static_cast<unsigned long long>(r.total.cmc), wall_s);
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) {
      std::cerr << "meander: --out: cannot create directory '" << o.out_dir << "': " << ec.message()
                << "\n";
      return kExitIo;
    }
    write_file_atomic((std::filesystem::path(o.out_dir) / "scan.csv").string(), csv.str());
  }
  return r.best ? kExitOk : kExitNoRoute;
}

}  // namespace meander::app
