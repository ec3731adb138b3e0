// `meander plan` and `meander scan`.
#include "apps/commands.hpp"
#include "apps/coverage_note.hpp"
#include "apps/output_writer.hpp"
#include "apps/plan_outputs.hpp"
#include "apps/progress.hpp"
#include "apps/report.hpp"
#include "apps/scan_plot.hpp"
#include "config/mission_config.hpp"
#include "config/mission_overrides.hpp"
#include "config/problem_builder.hpp"
#include "config/netcdf_forecast.hpp"
#include "domain/departure_scan.hpp"
#include "domain/message_format.hpp"
#include "domain/planner.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace meander::app {

namespace {

double now_unix_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Loads the mission (file or embedded default) with --start/--depart applied, and a
/// command-line algorithm override. Prints the reason and returns false on bad input.
bool load_mission(const std::string& path, const std::string& algorithm, const std::string& start,
                  const std::string& depart, MissionConfig& out) {
  try {
    MissionOverrides o;
    o.start = start;
    o.depart = depart;
    o.now_unix_s = now_unix_s();
    out = o.empty() ? (path.empty() ? parse_mission_config(default_mission_yaml(), "<embedded default mission>")
                                    : load_mission_config(path))
                    : load_mission_config(path, o);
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

/// A planning time as the number it is (planar missions).
std::string svg_free_number(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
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
bool build_problem(const MissionConfig& m, PlanningProblem& out, ForecastId* forecast = nullptr) {
  try {
    const ForecastSnapshot s = mission_snapshot(m);
    out = make_problem(m, s);
    if (forecast) *forecast = s.id;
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

Progress::Level progress_level(bool quiet, bool verbose) {
  return quiet ? Progress::Level::quiet : verbose ? Progress::Level::verbose : Progress::Level::normal;
}

/// An age: "6.0 h", from two days on "3.4 d".
std::string age_text(double seconds) {
  char buf[48];
  const double h = std::abs(seconds) / 3600.0;
  if (h >= 48.0)
    std::snprintf(buf, sizeof buf, "%.1f d", h / 24.0);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", h);
  return buf;
}

/// The summary's forecast line: who made it, its run (issue) time in UTC and its age at the
/// departure and now (when the plan is made); empty for an analytic field.
std::string forecast_text(const ForecastId& f, double depart_unix_s, double now_s) {
  if (f.files.empty()) return {};
  std::string s = f.provider.empty() ? std::string("provider not named in the files") : f.provider;
  if (!std::isfinite(f.run_unix_s)) return s + "; run time not given in the files";
  auto rel = [&](double at, const char* what) {
    return age_text(at - f.run_unix_s) + (at >= f.run_unix_s ? " before " : " after ") + what;
  };
  return s + "; run " + iso8601_utc(f.run_unix_s) + ", " + rel(depart_unix_s, "the departure") + ", " +
         rel(now_s, "now");
}

/// "65.76 h" and, from two days on, "(2.74 d)".
std::string hours_text(double seconds) {
  if (!std::isfinite(seconds)) return "-";
  char buf[64];
  const double h = seconds / 3600.0;
  if (h >= 48.0)
    std::snprintf(buf, sizeof buf, "%.2f h (%.2f d)", h, h / 24.0);
  else
    std::snprintf(buf, sizeof buf, "%.2f h", h);
  return buf;
}

/// The dive bands of a problem with several, "0-15 m, 0-30 m, 0-60 m"; empty otherwise.
std::string bands_text(const PlanningProblem& p) {
  if (p.dive_profiles.size() < 2) return "";
  std::string out;
  for (const auto& f : p.dive_profiles) {
    const auto b = f ? f->depth_band() : std::nullopt;
    out += (out.empty() ? "" : ", ") + (b ? depth_band_text(*b) : std::string("?"));
  }
  return out;
}

/// Legs per band along the route, in the profiles' order: "0-15 m 5 legs, 0-60 m 11 legs".
std::string legs_by_band(const PlanningProblem& p, const SearchResult& r) {
  std::vector<int> counts(std::max<std::size_t>(p.dive_profiles.size(), 1), 0);
  for (const Waypoint& w : r.path)
    if (w.profile >= 0 && static_cast<std::size_t>(w.profile) < counts.size()) ++counts[static_cast<std::size_t>(w.profile)];
  std::string out;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] == 0) continue;
    const CurrentField* f = p.dive_profiles.empty() ? p.field.get() : p.dive_profiles[k].get();
    const auto b = f ? f->depth_band() : std::nullopt;
    out += (out.empty() ? "" : ", ") + (b ? depth_band_text(*b) : "profile " + std::to_string(k)) + " " +
           std::to_string(counts[k]) + (counts[k] == 1 ? " leg" : " legs");
  }
  return out;
}

/// The field's description; with several dive profiles without the first one's band (the
/// "dive bands" line lists them all).
std::string field_text(const PlanningProblem& p) {
  std::string d = p.field->describe();
  if (p.dive_profiles.size() > 1)
    if (const auto b = p.field->depth_band()) {
      const std::string band = ", band " + depth_band_text(*b);
      if (const auto at = d.find(band); at != std::string::npos) d.erase(at, band.size());
    }
  return d;
}

/// A departure-window bound for `meander scan --window`: planning time from the text. A
/// geographic mission takes ISO 8601 UTC, an offset from the departure ("+6h", "+2d", "+90m",
/// "+3600s", also negative) or a number of seconds after the departure; a planar one a number.
bool window_time(const std::string& text, const MissionConfig& m, double& out, std::string& why) {
  auto number = [](const std::string& t, double& v) {
    char* end = nullptr;
    errno = 0;
    v = std::strtod(t.c_str(), &end);
    return !t.empty() && end && *end == '\0' && errno == 0 && std::isfinite(v);
  };
  if (!m.geo.enabled) {
    if (number(text, out)) return true;
    why = "'" + text + "' is not a number (a planar mission's times are in its own units)";
    return false;
  }
  if (number(text, out)) return true;  // seconds after the departure
  if (!text.empty() && (text[0] == '+' || text[0] == '-') && text.size() > 2) {
    const char unit = text.back();
    const double scale = unit == 'd' ? 86400.0 : unit == 'h' ? 3600.0 : unit == 'm' ? 60.0 : unit == 's' ? 1.0 : 0.0;
    double v = 0.0;
    if (scale > 0.0 && number(text.substr(0, text.size() - 1), v)) {
      out = v * scale;
      return true;
    }
  }
  try {
    out = parse_utc(text) - m.geo.depart_unix_s;
    return true;
  } catch (const std::invalid_argument& e) {
    why = "'" + text + "' is neither a UTC time (ISO 8601, e.g. 2024-06-01T06:00:00Z), an offset from the "
          "departure (+6h, +2d, +90m) nor seconds after it (" + e.what() + ")";
    return false;
  }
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
  Progress progress = Progress::for_stderr(progress_level(o.quiet, o.verbose));
  MissionConfig m;
  progress.begin("reading the mission");
  if (!load_mission(o.config_path, o.algorithm, o.start, o.depart, m)) return kExitBadInput;
  PlanningProblem problem;
  ForecastId forecast;
  progress.begin(m.geo.enabled ? "reading the forecast" : "building the problem");
  if (!build_problem(m, problem, &forecast)) {
    if (!o.depart.empty()) std::cerr << "meander: (the departure " << o.depart << " came from --depart)\n";
    return kExitBadInput;
  }
  progress.end();
  for (const std::string& w : forecast.warnings) std::cerr << "meander: warning: " << forecast.label << ": " << w << "\n";

  const auto t0 = std::chrono::steady_clock::now();
  progress.begin(std::string("searching (") + name(m.search.algorithm) + ")");
  // The search and the refinement, with the refinement's wall time in r.refinement->wall_s.
  // The refinement is its own progress stage: a long one (search.refine_work) is not silent.
  bool refining = false;
  const SearchResult r = solve_measured(problem, progress.ticker(), [&](const SearchResult& graph) {
    progress.end(with_commas(graph.counters.expanded) + " vertices expanded");
    progress.begin("refining the route", "waypoint visits");
    refining = true;
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (refining && r.refinement)
    progress.end(with_commas(r.refinement->work.rcfc) + " legs costed, " + r.refinement->status);
  else
    progress.end(with_commas(r.counters.expanded) + " vertices expanded");

  if (r.status == SearchStatus::invalid_start || r.status == SearchStatus::invalid_goal) {
    std::cerr << "meander: " << m.source << ": "
              << (r.status == SearchStatus::invalid_start ? (o.start.empty() ? "mission.start" : "--start")
                                                          : "mission.goal")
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
  if (!forecast.files.empty()) outputs.forecast = forecast;
  WrittenOutputs files;
  progress.begin("writing the outputs");
  try {
    files = write_plan_outputs(dir, outputs);
  } catch (const std::runtime_error& e) {
    // A goto cap that cannot keep every leg clear is the configuration's (exit 2, naming the
    // key); anything else is the disk's (exit 1). Either way no file of this plan is written.
    progress.end();
    const std::string what = e.what();
    const bool cap = what.rfind("outputs.goto_max_waypoints", 0) == 0;
    std::cerr << "meander: " << (cap ? m.source + ": " : std::string()) << what
              << " (no output written; the route was " << to_string(r.status) << ")\n";
    return cap ? kExitBadInput : kExitIo;
  }
  progress.end();

  const GridGraph& g = *problem.graph;
  const MessageFormat fmt{geo_ptr};
  std::printf("meander plan: %s\n", m.source.c_str());
  std::printf("  field        %s\n", field_text(problem).c_str());
  if (const std::string f = forecast_text(forecast, m.geo.depart_unix_s, now_unix_s()); !f.empty())
    std::printf("  forecast     %s\n", f.c_str());
  if (const std::string bands = bands_text(problem); !bands.empty())
    std::printf("  dive bands   %s (each leg flies the fastest)\n", bands.c_str());
  std::printf("  uncertainty  %s\n", traits(r.algorithm).robust
                                          ? problem.uncertainty.describe().c_str()
                                          : "nominal (the algorithm is not robust)");
  std::printf("  vehicle      %s through the water\n", fmt.speed(problem.vehicle_speed).c_str());
  std::printf("  graph        %u x %u vertices, spacing %s, %d neighbours\n", g.nx(), g.ny(),
              fmt.length(g.spacing()).c_str(), g.connectivity());
  std::printf("  algorithm    %s\n", name(r.algorithm));
  if (geo_ptr) {
    std::printf("  from         (lon %.5f, lat %.5f)%s\n", m.geo.start_lonlat.x(), m.geo.start_lonlat.y(),
                o.start.empty() ? "" : " (--start)");
    std::printf("  to           (lon %.5f, lat %.5f), %s away\n", m.geo.goal_lonlat.x(), m.geo.goal_lonlat.y(),
                fmt.length((m.goal - m.start).norm()).c_str());
    std::printf("  departing    %s%s\n", iso8601_utc(m.geo.depart_unix_s).c_str(),
                o.depart.empty() ? "" : " (--depart)");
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
    if (geo_ptr) {
      // A nominal plan's interval is one instant: printed once.
      const bool point = r.arrival.lo == r.arrival.hi;
      std::printf("  arrival      %s%s%s\n", iso8601_utc(geo.epoch_unix_s + r.arrival.lo).c_str(), point ? "" : " .. ",
                  point ? "" : iso8601_utc(geo.epoch_unix_s + r.arrival.hi).c_str());
      std::printf("  travel time  %s%s%s over %zu waypoints\n", hours_text(travel.lo).c_str(), point ? "" : " .. ",
                  point ? "" : hours_text(travel.hi).c_str(), r.path.size());
    } else {
      std::printf("  arrival      %s (travel time %s) over %zu waypoints\n",
                  interval_text(r.arrival).c_str(), interval_text(travel).c_str(), r.path.size());
    }
    if (const std::string refined = refinement_text(r, geo_ptr); !refined.empty())
      std::printf("  refined      %s\n", refined.c_str());
    if (const std::string legs = legs_by_band(problem, r); !legs.empty() && problem.dive_profiles.size() > 1)
      std::printf("  legs         %s\n", legs.c_str());
  }
  // Loudly, in the summary and where errors go: a route on a held slice flies stale currents.
  if (const auto warning = coverage_warning(outputs)) {
    std::printf("  %s\n", warning->c_str());
    std::cerr << "meander: " << m.source << ": " << *warning << "\n";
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
  Progress progress = Progress::for_stderr(progress_level(o.quiet, o.verbose));
  MissionConfig m;
  if (!load_mission(o.config_path, o.algorithm, o.start, o.depart, m)) return kExitBadInput;
  ScanSettings s = m.scan;
  if (o.window.size() == 2) {
    double t[2];
    for (int k = 0; k < 2; ++k) {
      std::string why;
      if (!window_time(o.window[static_cast<std::size_t>(k)], m, t[k], why)) {
        std::cerr << "meander: --window: " << why << "\n";
        return kExitBadInput;
      }
    }
    s.window_begin = t[0];
    s.window_end = t[1];
  } else if (!o.window.empty()) {
    std::cerr << "meander: --window: needs two times T0 T1\n";
    return kExitBadInput;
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
  progress.begin(m.geo.enabled ? "reading the forecast" : "building the problem");
  if (!build_problem(m, problem)) {
    if (!o.depart.empty()) std::cerr << "meander: (the departure " << o.depart << " came from --depart)\n";
    return kExitBadInput;
  }
  progress.end();
  {
    const Search probe(problem);
    if (probe.status() == SearchStatus::invalid_start || probe.status() == SearchStatus::invalid_goal) {
      std::cerr << "meander: " << m.source << ": "
                << (probe.status() == SearchStatus::invalid_start ? (o.start.empty() ? "mission.start" : "--start")
                                                                  : "mission.goal")
                << ": " << probe.result().message << "\n";
      return kExitBadInput;
    }
  }
  const GeoFrame geo = geo_frame(m);
  const GeoFrame* geo_ptr = geo.mapping ? &geo : nullptr;
  auto when = [&](double t) { return geo_ptr ? iso8601_utc(geo.epoch_unix_s + t) : svg_free_number(t); };

  const bool single = !(s.window_end > s.window_begin);
  progress.begin(std::string("scanning departures (") + name(m.search.algorithm) + ")");
  const auto t0 = std::chrono::steady_clock::now();
  const ScanResult r = scan_departures(problem, s, progress.ticker());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.end(std::to_string(r.curve.size()) + " departures");

  std::ostringstream csv;
  // graph_travel_time: the graph route's worst case before refinement (== travel_time when not
  // refined), in travel_time's unit; refined: whether a refined route replaced it.
  csv << (geo_ptr ? "depart_utc,status,arrival_min_utc,arrival_max_utc,travel_time_h,depart,arrival_min,arrival_max,travel_time,graph_travel_time,refined\n"
                  : "depart,status,arrival_min,arrival_max,travel_time,graph_travel_time,refined\n");
  if (single)
    std::printf("meander scan: %s, %s, one departure at %s (no window: give --window T0 T1 or scan.window)\n",
                m.source.c_str(), name(m.search.algorithm), when(s.window_begin).c_str());
  else
    std::printf("meander scan: %s, %s, window %s .. %s, %d steps, %d refinement levels\n", m.source.c_str(),
                name(m.search.algorithm), when(s.window_begin).c_str(), when(s.window_end).c_str(), s.steps,
                s.refine_levels);
  if (geo_ptr)
    std::printf("  %-20s  %-9s  %-42s  %12s\n", "departure (UTC)", "status", "arrival (UTC)", "travel (h)");
  else
    std::printf("  %12s  %-9s  %-24s  %12s\n", "departure", "status", "arrival", "travel time");
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    const auto& p = r.curve[i];
    const char* mark = r.best && *r.best == i ? "  <- optimum" : "";
    if (geo_ptr) {
      const std::string arrival = p.arrival.finite() ? when(p.arrival.lo) + " .. " + when(p.arrival.hi) : "-";
      char travel[32] = "-";
      if (p.travel_time < kInfinity) std::snprintf(travel, sizeof travel, "%.2f", p.travel_time / 3600.0);
      std::printf("  %-20s  %-9s  %-42s  %12s%s\n", when(p.depart).c_str(), to_string(p.status), arrival.c_str(),
                  travel, mark);
    } else {
      std::printf("  %12.4f  %-9s  %-24s  %12s%s\n", p.depart, to_string(p.status),
                  interval_text(p.arrival).c_str(),
                  p.travel_time < kInfinity ? interval_text({p.travel_time, p.travel_time}).c_str() : "-", mark);
    }
    char line[384];
    const double graph_travel = p.graph_arrival.finite() ? p.graph_arrival.hi - p.depart : kInfinity;
    const bool replaced = p.improved;
    if (geo_ptr) {
      const bool f = p.arrival.finite();
      std::snprintf(line, sizeof line, "%s,%s,%s,%s,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n", when(p.depart).c_str(),
                    to_string(p.status), f ? when(p.arrival.lo).c_str() : "", f ? when(p.arrival.hi).c_str() : "",
                    p.travel_time / 3600.0, p.depart, p.arrival.lo, p.arrival.hi, p.travel_time, graph_travel,
                    replaced ? "true" : "false");
    } else {
      std::snprintf(line, sizeof line, "%.10g,%s,%.10g,%.10g,%.10g,%.10g,%s\n", p.depart, to_string(p.status),
                    p.arrival.lo, p.arrival.hi, p.travel_time, graph_travel, replaced ? "true" : "false");
    }
    csv << line;
  }
  if (r.best) {
    const auto& b = r.curve[*r.best];
    if (geo_ptr)
      std::printf("  optimum: depart %s, worst-case travel time %s, arrival %s .. %s\n", when(b.depart).c_str(),
                  hours_text(b.travel_time).c_str(), when(b.arrival.lo).c_str(), when(b.arrival.hi).c_str());
    else
      std::printf("  optimum: depart %.4f, worst-case travel time %.4f, arrival %s\n", b.depart,
                  b.travel_time, interval_text(b.arrival).c_str());
    if (b.refined)  // search.refine: the curve is of refined routes; the graph route's beside it
      std::printf("  refined      the graph route of the optimum took %s worst case\n",
                  geo_ptr ? hours_text(b.graph_arrival.hi - b.depart).c_str()
                          : interval_text({b.graph_arrival.hi - b.depart, b.graph_arrival.hi - b.depart}).c_str());
  } else {
    std::printf("  no departure in the window has a route\n");
  }
  CostCounters refine_work;
  for (const ScanPoint& p : r.curve) refine_work += p.refine_work;
  std::printf("  %zu searches, CFC %llu, CMC %llu", r.curve.size(),
              static_cast<unsigned long long>(r.total.cfc),
              static_cast<unsigned long long>(r.total.cmc));
  if (refine_work.rcfc > 0)
    std::printf("; refinements: %llu legs costed, CMC %llu",
                static_cast<unsigned long long>(refine_work.rcfc),
                static_cast<unsigned long long>(refine_work.cmc));
  std::printf(", %.3f s\n", wall_s);
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) {
      std::cerr << "meander: --out: cannot create directory '" << o.out_dir << "': " << ec.message()
                << "\n";
      return kExitIo;
    }
    const std::filesystem::path dir(o.out_dir);
    write_file_atomic((dir / "scan.csv").string(), csv.str());
    write_file_atomic((dir / "scan.svg").string(),
                      plot_scan_svg(r, s, geo_ptr, "meander scan: " + m.source + ", " + name(m.search.algorithm)));
    std::printf("  wrote        %s, %s\n", (dir / "scan.csv").string().c_str(), (dir / "scan.svg").string().c_str());
  }
  return r.best ? kExitOk : kExitNoRoute;
}

}  // namespace meander::app
