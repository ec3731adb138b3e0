// `meander bench paper | throughput | accuracy`: prints figures; asserts nothing.
#include "apps/bench_harness.hpp"
#include "apps/commands.hpp"
#include "config/geodesy.hpp"
#include "config/netcdf_forecast.hpp"
#include "domain/fields.hpp"
#include "domain/gridded_field.hpp"
#include "domain/paper_problem.hpp"
#include "domain/planner.hpp"
#include "domain/route_refine.hpp"
#include "domain/search.hpp"
#include "domain/utc_time.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace meander::app {

namespace {

// The benchmark problem of issue 2 and its start points SP1..SP5 (domain/paper_problem.hpp).
const auto& kStarts = paper_starts();

struct Timed {
  SearchResult r;
  double best_s;
};

Timed timed_search(const PlanningProblem& p, int reps) {
  Timed t{{}, 0.0};
  t.best_s = best_of(reps, [&] { t.r = run_search(p); });
  return t;
}

/// The robust planners of Table III, in registry order (RTVE first: the others are compared
/// against it).
std::vector<Algorithm> robust_planners() {
  std::vector<Algorithm> out;
  for (const PlannerInfo& p : planner_registry())
    if (p.traits.robust) out.push_back(p.algorithm);
  return out;
}

std::string interval_text(const SearchResult& r) {
  if (r.status != SearchStatus::found) return to_string(r.status);
  char buf[80];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f]", r.arrival.lo, r.arrival.hi);
  return buf;
}

/// Largest distance from a vertex of one path to the nearest vertex of the other (symmetric).
double path_distance(const SearchResult& a, const SearchResult& b) {
  auto one_way = [](const SearchResult& x, const SearchResult& y) {
    double worst = 0.0;
    for (const auto& w : x.path) {
      double best = 1e300;
      for (const auto& z : y.path) best = std::min(best, (w.position - z.position).norm());
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::max(one_way(a, b), one_way(b, a));
}

/// The benchmark's references per start, from tests/data/zermelo_reference.json
/// (scripts/zermelo_reference.py, independent of this code) when the source tree is at hand:
/// the continuous optimum, and the lower bound on any route's worst case d+ in the 5 % robust
/// problem (the latest of the parameter sets' own optima). Empty when not at hand.
struct ContinuousReferences {
  std::map<std::string, double> optimum;
  std::map<std::string, double> robust_bound;  // relative bounds 0.05
};
ContinuousReferences continuous_references() {
  ContinuousReferences out;
#ifdef MEANDER_ZERMELO_REFERENCE
  std::ifstream in(MEANDER_ZERMELO_REFERENCE);
  if (!in) return out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& s : j.at("starts"))
      out.optimum[s.at("name").get<std::string>()] = s.at("optimal_time").get<double>();
    if (j.contains("robust_lower_bound") &&
        j.at("robust_lower_bound").at("relative_bound").get<double>() == 0.05)
      for (const auto& s : j.at("robust_lower_bound").at("starts"))
        out.robust_bound[s.at("name").get<std::string>()] = s.at("lower_bound").get<double>();
  } catch (const std::exception&) {
    out = ContinuousReferences{};
  }
#endif
  return out;
}

/// Graph against refined routes (issue 14): the nominal ZA*TVE and the robust RZA*TVE (5 %)
/// from every start, search and refinement timed side by side in one run.
void bench_refinement(int reps) {
  const ContinuousReferences refs = continuous_references();
  const std::map<std::string, double>& optimum = refs.optimum;
  std::printf("\n## Continuous refinement: graph route against refined route\n\n");
  std::printf("Travel times (arrival - departure; robust: [d-, d+]); gain = 1 - refined / graph "
              "(worst case); optimum = the continuous time-optimal route (tests/data/"
              "zermelo_reference.json, %s); robust rows: `/ optimum` is at most the ratio to the lower "
              "bound on any route's d+ (the latest of the parameter sets' own optima, %s); "
              "the refinement's budget is the search's own current-model calls (CMC).\n\n",
              optimum.empty() ? "not found" : "read", refs.robust_bound.empty() ? "not found" : "read");
  std::printf("| method | start | graph | refined | gain | graph / optimum | refined / optimum "
              "| waypoints | legs costed | CMC search | CMC refine | search s | refine s "
              "| refine / search | status |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---|\n");
  std::map<std::string, double> gain_nominal, gain_robust, robust_graph;
  for (const Algorithm a : {Algorithm::zastar_tve, Algorithm::rzastar_tve}) {
    const bool robust = traits(a).robust;
    for (const auto& sp : kStarts) {
      const PlanningProblem p = paper_problem(a, sp.position, robust ? 0.05 : 0.0);
      const Timed t = timed_search(p, reps);
      SearchResult refined;
      const double refine_s = best_of(reps, [&] { refined = refine_route(p, t.r); });
      if (t.r.status != SearchStatus::found || !refined.refinement) {
        std::printf("| %s | %s | %s | - | - | - | - | - | - | - | - | - | - | - | - |\n", name(a),
                    sp.name, to_string(t.r.status));
        continue;
      }
      const RefinementReport& rep = *refined.refinement;
      const double g = t.r.arrival.hi - t.r.depart_time;
      const double f = refined.arrival.hi - refined.depart_time;
      const double gain = 1.0 - f / g;
      (robust ? gain_robust : gain_nominal)[sp.name] = gain;
      char graph[64], ref[64], vs_graph[32] = "-", vs_ref[32] = "-";
      if (robust) {
        std::snprintf(graph, sizeof graph, "[%.4f, %.4f]", t.r.arrival.lo - t.r.depart_time, g);
        std::snprintf(ref, sizeof ref, "[%.4f, %.4f]", refined.arrival.lo - refined.depart_time, f);
        const auto o = refs.robust_bound.find(sp.name);
        if (o != refs.robust_bound.end()) {
          std::snprintf(vs_graph, sizeof vs_graph, "<= %.4f", g / o->second);
          std::snprintf(vs_ref, sizeof vs_ref, "<= %.4f", f / o->second);
        }
        robust_graph[sp.name] = g;
      } else {
        std::snprintf(graph, sizeof graph, "%.4f", g);
        std::snprintf(ref, sizeof ref, "%.4f", f);
        const auto o = optimum.find(sp.name);
        if (o != optimum.end()) {
          std::snprintf(vs_graph, sizeof vs_graph, "%.4f", g / o->second);
          std::snprintf(vs_ref, sizeof vs_ref, "%.4f", f / o->second);
        }
      }
      std::printf("| %s | %s | %s | %s | %.2f %% | %s | %s | %zu -> %zu | %llu | %llu | %llu | "
                  "%.4f | %.4f | %.2f | %s |\n",
                  name(a), sp.name, graph, ref, 100.0 * gain, vs_graph, vs_ref,
                  rep.graph_waypoints, rep.refined_waypoints,
                  static_cast<unsigned long long>(rep.work.rcfc),
                  static_cast<unsigned long long>(t.r.counters.cmc),
                  static_cast<unsigned long long>(rep.work.cmc), t.best_s, refine_s,
                  refine_s / t.best_s, rep.status);
      std::fflush(stdout);
    }
  }
  // The largest gain any route could give the robust worst case: down to the lower bound.
  std::printf("\n| start | nominal gain | robust d+ gain | robust gain >= nominal gain "
              "| largest robust gain possible (to the lower bound) |\n");
  std::printf("|---|---:|---:|---|---:|\n");
  for (const auto& sp : kStarts) {
    const auto n = gain_nominal.find(sp.name), r = gain_robust.find(sp.name);
    if (n == gain_nominal.end() || r == gain_robust.end()) continue;
    char possible[32] = "-";
    const auto b = refs.robust_bound.find(sp.name);
    const auto g = robust_graph.find(sp.name);
    if (b != refs.robust_bound.end() && g != robust_graph.end())
      std::snprintf(possible, sizeof possible, "%.2f %%", 100.0 * (1.0 - b->second / g->second));
    std::printf("| %s | %.2f %% | %.2f %% | %s | %s |\n", sp.name, 100.0 * n->second,
                100.0 * r->second, r->second >= n->second ? "yes" : "no", possible);
  }
  // What more work buys where the budget binds: robust SP5 at several multiples of the
  // search's current-model calls.
  std::printf("\n| RZA*TVE SP5: budget / search CMC | refined d+ | gain | sweeps | levels | CMC "
              "refine | refine s | status |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---|\n");
  PlanningProblem p = paper_problem(Algorithm::rzastar_tve, kStarts[4].position, 0.05);
  const SearchResult graph = run_search(p);
  for (const double fraction : {1.0, 2.0, 3.0, 10.0}) {
    p.refine.work_fraction = fraction;
    SearchResult refined;
    const double s = best_of(1, [&] { refined = refine_route(p, graph); });
    if (!refined.refinement) continue;
    const RefinementReport& rep = *refined.refinement;
    std::printf("| %g | %.4f | %.2f %% | %d | %d | %llu | %.3f | %s |\n", fraction,
                refined.arrival.hi - refined.depart_time,
                100.0 * (1.0 - (refined.arrival.hi - p.depart_time) / (graph.arrival.hi - p.depart_time)),
                rep.sweeps, rep.levels, static_cast<unsigned long long>(rep.work.cmc), s,
                rep.status);
    std::fflush(stdout);
  }
}

int bench_paper(bool quick) {
  const int reps = quick ? 1 : 3;
  const std::vector<Algorithm> robust = robust_planners();
  const int methods = static_cast<int>(robust.size());
  std::printf("# meander bench paper\n# machine: %s\n", machine_description().c_str());
  std::printf("# jet defaults, domain [0,10]x[-4,4], V=0.5, goal (9,3), departure 0, spacing 0.1, "
              "16 neighbours,\n# 5 %% relative variance on u, v and V; wall time = best of %d, one thread\n\n",
              reps);
  std::printf("## Table III: robust methods\n\n");
  std::printf("| method | start | RCFC | CFC | CMC | expanded | wall s | arrival [d-, d+] |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---|\n");
  std::vector<std::vector<SearchResult>> results(robust.size());
  for (int m = 0; m < methods; ++m)
    for (const auto& sp : kStarts) {
      const Timed t = timed_search(paper_problem(robust[m], sp.position, 0.05), reps);
      const auto& c = t.r.counters;
      std::printf("| %s | %s | %llu | %llu | %llu | %llu | %.3f | %s |\n", name(robust[m]),
                  sp.name, static_cast<unsigned long long>(c.rcfc),
                  static_cast<unsigned long long>(c.cfc), static_cast<unsigned long long>(c.cmc),
                  static_cast<unsigned long long>(c.expanded), t.best_s,
                  interval_text(t.r).c_str());
      std::fflush(stdout);
      results[m].push_back(t.r);
    }
  std::printf("\n## Agreement and savings against RTVE\n\n");
  std::printf("| start | method | CFC RTVE / CFC method | max path distance to RTVE | d+ difference |\n");
  std::printf("|---|---|---:|---:|---:|\n");
  for (std::size_t s = 0; s < std::size(kStarts); ++s)
    for (int m = 1; m < methods; ++m) {
      const auto& base = results[0][s];
      const auto& r = results[m][s];
      if (base.status != SearchStatus::found || r.status != SearchStatus::found) {
        std::printf("| %s | %s | - | - | - |\n", kStarts[s].name, name(robust[m]));
        continue;
      }
      std::printf("| %s | %s | %.1f | %.3f | %+.4f |\n", kStarts[s].name, name(robust[m]),
                  double(base.counters.cfc) / double(std::max<std::uint64_t>(1, r.counters.cfc)),
                  path_distance(base, r), r.arrival.hi - base.arrival.hi);
    }

  std::printf("\n## Error-variance study (arrival interval, or no route)\n\n");
  const double variances[] = {0.0, 0.025, 0.05, 0.10, 0.15};
  std::printf("| start | method |");
  for (double v : variances) std::printf(" %.1f %% |", v * 100);
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i < std::size(variances); ++i) std::printf("---|");
  std::printf("\n");
  for (int s = 0; s < 2; ++s)
    for (int m = 0; m < methods; ++m) {
      std::printf("| %s | %s |", kStarts[s].name, name(robust[m]));
      for (double v : variances) {
        const SearchResult r = run_search(paper_problem(robust[m], kStarts[s].position, v));
        std::printf(" %s |", interval_text(r).c_str());
      }
      std::printf("\n");
      std::fflush(stdout);
    }

  std::printf("\n## Convergence of the nominal graph answer (TVE travel time)\n\n");
  std::printf("| spacing | neighbours | vertices |");
  for (const auto& sp : kStarts) std::printf(" %s |", sp.name);
  std::printf(" wall s (all five) |\n|---:|---:|---:|");
  for (std::size_t i = 0; i <= std::size(kStarts); ++i) std::printf("---:|");
  std::printf("\n");
  for (double h : {0.2, 0.1, 0.05})
    for (int conn : {16, 32}) {
      const auto probe = paper_problem(Algorithm::tve, kStarts[0].position, 0.0, h, conn);
      std::printf("| %.2f | %d | %u |", h, conn, probe.graph->vertex_count());
      const auto t0 = BenchClock::now();
      for (const auto& sp : kStarts) {
        const SearchResult r = run_search(paper_problem(Algorithm::tve, sp.position, 0.0, h, conn));
        if (r.status == SearchStatus::found)
          std::printf(" %.4f |", r.arrival.hi - r.depart_time);
        else
          std::printf(" %s |", to_string(r.status));
      }
      std::printf(" %.3f |\n", seconds_since(t0));
      std::fflush(stdout);
    }
  bench_refinement(reps);
  return kExitOk;
}

int bench_throughput(bool quick) {
  const MeanderingJet jet;
  std::printf("# meander bench throughput\n# machine: %s\n# one thread; figures are per core\n\n",
              machine_description().c_str());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-4.0, 4.0), ut(0.0, 30.0);
  constexpr std::size_t kPoints = 4096;
  std::vector<double> xs(kPoints), ys(kPoints), ts(kPoints);
  for (std::size_t i = 0; i < kPoints; ++i) {
    xs[i] = ux(rng);
    ys[i] = uy(rng);
    ts[i] = ut(rng);
  }
  std::printf("| measure | calls | seconds | calls per second |\n|---|---:|---:|---:|\n");

  {  // raw current-model calls
    const std::size_t n = quick ? 2'000'000 : 40'000'000;
    double sink = 0.0;
    const auto t0 = BenchClock::now();
    for (std::size_t i = 0; i < n; ++i) {
      Vec2 c;
      const std::size_t k = i & (kPoints - 1);
      jet.velocity(xs[k], ys[k], ts[k] + 1e-9 * double(i), c);
      sink += c.x();
    }
    const double s = seconds_since(t0);
    std::printf("| jet velocity (CMC) | %zu | %.3f | %.3g |\n", n, s, double(n) / s);
    if (sink == 12345.678) std::printf("#\n");
  }
  {  // velocity + analytic gradient
    const std::size_t n = quick ? 1'000'000 : 10'000'000;
    double sink = 0.0;
    unsigned long long evals = 0;
    const auto t0 = BenchClock::now();
    for (std::size_t i = 0; i < n; ++i) {
      Vec2 c;
      FlowGradient g;
      const std::size_t k = i & (kPoints - 1);
      jet.velocity_gradient(xs[k], ys[k], ts[k], c, g, evals);
      sink += g.u_x;
    }
    const double s = seconds_since(t0);
    std::printf("| jet velocity + gradient | %zu | %.3f | %.3g |\n", n, s, double(n) / s);
    if (sink == 12345.678) std::printf("#\n");
  }
  // Edges as a 16-neighbour grid of spacing 0.1 has them.
  const Vec2 offs[] = {{0.1, 0.0}, {0.1, 0.1}, {0.2, 0.1}, {0.1, 0.2}, {-0.1, 0.2}, {-0.2, 0.1}};
  const EdgeCostModel model(jet, 0.5);
  {
    const std::size_t n = quick ? 200'000 : 4'000'000;
    CostCounters c;
    double sink = 0.0;
    const Perturbation nominal;
    const auto t0 = BenchClock::now();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = i & (kPoints - 1);
      const Vec2 a{xs[k], ys[k]};
      const double tt = model.travel_time(a, a + offs[i % 6], ts[k], nominal, c);
      sink += tt < kInfinity ? tt : 0.0;
    }
    const double s = seconds_since(t0);
    std::printf("| wfunc, nominal (CFC) | %llu | %.3f | %.3g |\n",
                static_cast<unsigned long long>(c.cfc), s, double(c.cfc) / s);
    std::printf("| CMC inside wfunc | %llu | %.3f | %.3g |\n",
                static_cast<unsigned long long>(c.cmc), s, double(c.cmc) / s);
    if (sink == 12345.678) std::printf("#\n");
  }
  {
    ErrorBounds b;
    b.current_u = b.current_v = b.speed = 0.05;
    const UncertaintyModel um(b, {});
    const std::size_t n = quick ? 20'000 : 400'000;
    CostCounters c;
    double sink = 0.0;
    const auto t0 = BenchClock::now();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = i & (kPoints - 1);
      const Vec2 a{xs[k], ys[k]};
      const Interval r = model.robust_arrival(a, a + offs[i % 6], {ts[k], ts[k] + 0.5}, um, c);
      sink += r.finite() ? r.hi : 0.0;
    }
    const double s = seconds_since(t0);
    std::printf("| ufunc, 5 %%, departure interval width 0.5 (RCFC) | %llu | %.3f | %.3g |\n",
                static_cast<unsigned long long>(c.rcfc), s, double(c.rcfc) / s);
    std::printf("| CFC inside ufunc | %llu | %.3f | %.3g |\n",
                static_cast<unsigned long long>(c.cfc), s, double(c.cfc) / s);
    if (sink == 12345.678) std::printf("#\n");
  }
  return kExitOk;
}

int bench_accuracy(bool quick) {
  const MeanderingJet jet;
  std::printf("# meander bench accuracy\n# machine: %s\n\n", machine_description().c_str());
  std::printf("## wfunc: relative error of the travel time against 512 RK4 sub-steps\n\n");
  std::printf("# random edges in [0,10]x[-4,4], departures in [0,30], jet defaults, V=0.5, nominal\n\n");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(-4.0, 4.0), ut(0.0, 30.0),
      ua(-kPi, kPi);
  const int edges = quick ? 300 : 3000;
  CostSettings ref_s;
  ref_s.min_substeps = 512;
  const EdgeCostModel ref(jet, 0.5, ref_s);
  std::printf("| edge length | RK4 sub-steps | CMC per edge | median rel. error | 99th pct | max rel. error | feasibility disagrees |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  struct Edge {
    Vec2 a, b;
    double t;
  };
  for (double len : {0.1, 0.1 * std::sqrt(5.0), 0.2 * std::sqrt(5.0), 0.5}) {
    // The same edges for every sub-step count, so the rows compare like with like.
    std::vector<Edge> sample;
    for (int i = 0; i < edges; ++i) {
      const Vec2 a{ux(rng), uy(rng)};
      const double ang = ua(rng);
      sample.push_back({a, a + len * Vec2{std::cos(ang), std::sin(ang)}, ut(rng)});
    }
    std::vector<double> reference;
    CostCounters cr;
    for (const auto& e : sample) reference.push_back(ref.travel_time(e.a, e.b, e.t, Perturbation{}, cr));
    for (int n : {1, 2, 4}) {
      CostSettings cs;
      cs.min_substeps = n;
      const EdgeCostModel m(jet, 0.5, cs);
      std::vector<double> errs;
      int disagree = 0;
      CostCounters c;
      for (std::size_t i = 0; i < sample.size(); ++i) {
        const double r = reference[i];
        const double x = m.travel_time(sample[i].a, sample[i].b, sample[i].t, Perturbation{}, c);
        if (r < kInfinity && x < kInfinity) errs.push_back(std::abs(x - r) / r);
        if ((r < kInfinity) != (x < kInfinity)) ++disagree;
      }
      std::sort(errs.begin(), errs.end());
      const double cmc_per = double(c.cmc) / double(std::max<std::uint64_t>(1, c.cfc));
      auto pct = [&](double q) {
        return errs.empty() ? 0.0 : errs[std::min(errs.size() - 1, static_cast<std::size_t>(q * static_cast<double>(errs.size())))];
      };
      std::printf("| %.3f | %d | %.1f | %.2e | %.2e | %.2e | %d of %d |\n", len, n, cmc_per,
                  pct(0.5), pct(0.99), errs.empty() ? 0.0 : errs.back(), disagree, edges);
    }
  }
  std::printf("\n## Route level: TVE travel time with 1 sub-step per edge against max sub-step 0.005\n\n");
  std::printf("| start | 1 sub-step | sub-steps <= 0.005 | difference |\n|---|---:|---:|---:|\n");
  for (const auto& sp : kStarts) {
    PlanningProblem p = paper_problem(Algorithm::tve, sp.position, 0.0);
    p.search.stop_at_goal = true;
    const SearchResult coarse = run_search(p);
    p.cost.max_substep_length = 0.005;
    const SearchResult fine = run_search(p);
    if (coarse.status != SearchStatus::found || fine.status != SearchStatus::found) {
      std::printf("| %s | %s | %s | - |\n", sp.name, to_string(coarse.status), to_string(fine.status));
      continue;
    }
    std::printf("| %s | %.6f | %.6f | %.2e |\n", sp.name, coarse.arrival.hi, fine.arrival.hi,
                coarse.arrival.hi - fine.arrival.hi);
  }
  return kExitOk;
}

/// Resident set size now and at peak, in MiB (Linux /proc/self/status).
std::pair<double, double> rss_mib() {
  std::ifstream in("/proc/self/status");
  double now = 0.0, peak = 0.0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) now = std::stod(line.substr(6)) / 1024.0;
    if (line.rfind("VmHWM:", 0) == 0) peak = std::stod(line.substr(6)) / 1024.0;
  }
  return {now, peak};
}

/// Resets the peak RSS counter (VmHWM) so that each stage's peak is its own.
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

int bench_forecast(bool quick) {
  const int nlon = quick ? 100 : 400, nlat = quick ? 100 : 400, ndepth = 40, ntime = 48;
  std::printf("# meander bench forecast%s\n# machine: %s\n\n", quick ? " --quick" : "",
              machine_description().c_str());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("meander_bench_forecast_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "regional.nc").string();
  SyntheticForecastSpec spec;
  spec.layout = SyntheticForecastSpec::Layout::hycom;
  spec.lon0_deg = 285.0;
  spec.lon1_deg = 285.0 + 0.04 * (nlon - 1);
  spec.lat0_deg = 36.0;
  spec.lat1_deg = 36.0 + 0.04 * (nlat - 1);
  spec.nlon = nlon;
  spec.nlat = nlat;
  spec.depths_m.clear();
  for (int z = 0; z < ndepth; ++z) spec.depths_m.push_back(z < 10 ? 2.0 * z : 20.0 + 10.0 * (z - 10));
  spec.ntimes = ntime;
  spec.time_units = "hours since 2000-01-01 00:00:00";
  spec.start_hours = (1717200000.0 - 946684800.0) / 3600.0;
  spec.velocity_mps = [](double lon, double lat, double depth, double t) {
    const double d = std::exp(-depth / 200.0);
    return std::pair<double, double>{0.3 * d * std::sin(0.7 * lon + 1e-5 * t) * std::cos(0.9 * lat),
                                     0.2 * d * std::cos(0.5 * lon) * std::sin(1.1 * lat - 2e-5 * t)};
  };
  spec.is_land = [](double lon, double lat) { return lon + 0.5 * lat < 285.0 + 0.5 * 36.0 + 0.3; };
  auto t0 = BenchClock::now();
  write_synthetic_forecast(file, spec);
  const double write_s = seconds_since(t0);
  const double raw_mib = 2.0 * nlon * nlat * ndepth * ntime * sizeof(short) / 1048576.0;
  const double file_mib = static_cast<double>(std::filesystem::file_size(file)) / 1048576.0;
  std::printf("regional forecast: %d x %d points, %d depths, %d times, HYCOM layout (packed shorts);\n"
              "file %.0f MiB (velocity data %.0f MiB packed, %.0f MiB as float), written in %.1f s\n\n",
              nlon, nlat, ndepth, ntime, file_mib, raw_mib, 2.0 * raw_mib, write_s);
  std::printf("| stage | seconds | grid held (MiB) | peak RSS (MiB) |\n|---|---:|---:|---:|\n");

  const double base = rss_mib().first;
  reset_peak_rss();
  t0 = BenchClock::now();
  ForecastGrid all = read_forecast(file);
  const double read_all_s = seconds_since(t0);
  const double held_all = static_cast<double>((all.u_mps.size() + all.v_mps.size()) * sizeof(float)) / 1048576.0;
  std::printf("| read the whole file | %.2f | %.0f | %.0f (%.0f above start) |\n", read_all_s, held_all,
              rss_mib().second, rss_mib().second - base);
  all = ForecastGrid{};  // free it before the next stage

  ForecastReadOptions box;
  box.lon_min_deg = 285.0 + 0.04 * nlon * 0.375;
  box.lon_max_deg = 285.0 + 0.04 * nlon * 0.625;
  box.lat_min_deg = 36.0 + 0.04 * nlat * 0.375;
  box.lat_max_deg = 36.0 + 0.04 * nlat * 0.625;
  box.depth_max_m = 100.0;
  reset_peak_rss();
  t0 = BenchClock::now();
  const ForecastGrid sub = read_forecast(file, box);
  const double read_box_s = seconds_since(t0);
  const double held_box = static_cast<double>((sub.u_mps.size() + sub.v_mps.size()) * sizeof(float)) / 1048576.0;
  std::printf("| read a mission box (1/16 of the area, depths <= 100 m) | %.2f | %.0f | %.0f |\n",
              read_box_s, held_box, rss_mib().second);

  const double lon_mid = 0.5 * (*box.lon_min_deg + *box.lon_max_deg) - 360.0;
  const double lat_mid = 0.5 * (*box.lat_min_deg + *box.lat_max_deg);
  const LocalCartesianMapping map(lon_mid, lat_mid);
  const double half_m = 0.04 * nlon * 0.1 * 111000.0 * std::cos(lat_mid * kPi / 180.0);
  const Rect bounds{-half_m, half_m, -half_m, half_m};
  GriddedFieldOptions go;
  go.epoch_unix_s = 1717200000.0;
  t0 = BenchClock::now();
  const GriddedField field(sub, DepthBand{0.0, 100.0}, map, bounds, go);
  const double build_s = seconds_since(t0);
  std::printf("| build one dive-profile field (band 0-100 m) | %.2f | %.1f | - |\n\n", build_s,
              static_cast<double>(field.stored_bytes()) / 1048576.0);

  // Interpolated current-model calls on one core: random points, and a local walk like an edge's.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(bounds.x_min, bounds.x_max), uy(bounds.y_min, bounds.y_max),
      ut(0.0, 40.0 * 3600.0);
  constexpr std::size_t kPts = 4096;
  std::vector<double> xs(kPts), ys(kPts), ts(kPts);
  for (std::size_t i = 0; i < kPts; ++i) {
    xs[i] = ux(rng);
    ys[i] = uy(rng);
    ts[i] = ut(rng);
  }
  const std::size_t n = quick ? 1'000'000 : 10'000'000;
  double sink = 0.0;
  std::size_t ok = 0;
  t0 = BenchClock::now();
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 c;
    const std::size_t k = i & (kPts - 1);
    if (field.velocity(xs[k], ys[k], ts[k], c) == FieldStatus::ok) {
      sink += c.x();
      ++ok;
    }
  }
  const double rnd_s = seconds_since(t0);
  t0 = BenchClock::now();
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 c;
    const std::size_t k = (i >> 6) & (kPts - 1);
    const double f = static_cast<double>(i & 63) * 30.0;  // 64 samples 30 m apart
    if (field.velocity(xs[k] + f, ys[k], ts[k] + f, c) == FieldStatus::ok) sink += c.y();
  }
  const double walk_s = seconds_since(t0);
  const MeanderingJet jet;
  t0 = BenchClock::now();
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 c;
    const std::size_t k = i & (kPts - 1);
    jet.velocity(xs[k] * 1e-4, ys[k] * 1e-4, ts[k] * 1e-4, c);
    sink += c.x();
  }
  const double jet_s = seconds_since(t0);
  std::printf("| current model, one core | calls | calls per second |\n|---|---:|---:|\n");
  std::printf("| gridded forecast, random points (%.0f %% water) | %zu | %.3g |\n",
              100.0 * double(ok) / double(n), n, double(n) / rnd_s);
  std::printf("| gridded forecast, along-edge walk | %zu | %.3g |\n", n, double(n) / walk_s);
  std::printf("| analytic jet | %zu | %.3g |\n", n, double(n) / jet_s);
  if (sink == 12345.678) std::printf("#\n");
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// bench forecast FILE: one read of an existing file, as `meander plan` reads it

/// A finite number from all of `text`, or nullopt.
std::optional<double> finite_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end == text.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string join_text(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

int bad_bench_argument(const std::string& what) {
  std::fprintf(stderr, "meander: bench forecast: %s\n", what.c_str());
  return kExitBadInput;
}

std::size_t stored_type_bytes(const std::string& type) {
  if (type == "byte" || type == "ubyte") return 1;
  if (type == "short" || type == "ushort") return 2;
  if (type == "int" || type == "uint" || type == "float") return 4;
  return 8;
}

/// Values in the chunks the read touched per value kept (1: every decompressed value is kept);
/// NaN when not chunked or not recorded.
double chunk_read_factor(const VariableStorage& v) {
  if (!v.chunked) return std::numeric_limits<double>::quiet_NaN();
  double touched = 1.0, kept = 1.0;
  for (const auto& d : v.dims) {
    if (d.kept == 0 || d.chunks_touched == 0) return std::numeric_limits<double>::quiet_NaN();
    touched *= static_cast<double>(d.chunks_touched) * static_cast<double>(d.chunk);
    kept *= static_cast<double>(d.kept);
  }
  return touched / kept;
}

/// Bytes of one row of time chunks over the chunks the read touched (what the reader holds
/// packed per block); 0 when not chunked or not recorded.
double chunk_row_bytes(const VariableStorage& v) {
  if (!v.chunked) return 0.0;
  double bytes = static_cast<double>(stored_type_bytes(v.type));
  for (const auto& d : v.dims) {
    if (d.chunks_touched == 0) return 0.0;
    bytes *= d.axis == "time" ? static_cast<double>(d.chunk)
                              : static_cast<double>(d.chunks_touched) * static_cast<double>(d.chunk);
  }
  return bytes;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

int bench_forecast_file(const BenchOptions& o) {
  namespace fs = std::filesystem;
  ForecastReadOptions read;
  std::vector<std::string> subset;
  if (!o.box.empty()) {
    std::vector<double> v;
    std::stringstream in(o.box);
    for (std::string part; std::getline(in, part, ',');) {
      const auto x = finite_number(part);
      if (!x) return bad_bench_argument("--box: '" + part + "' in '" + o.box + "' is not a finite number (expected LON0,LAT0,LON1,LAT1 in degrees)");
      v.push_back(*x);
    }
    if (v.size() != 4 || o.box.back() == ',')
      return bad_bench_argument("--box: '" + o.box + "' has " + std::to_string(v.size()) +
                                " numbers; expected four, LON0,LAT0,LON1,LAT1 in degrees");
    if (v[1] < -90.0 || v[1] > 90.0 || v[3] < -90.0 || v[3] > 90.0)
      return bad_bench_argument("--box: latitudes must lie in [-90, 90] (got " + o.box + ")");
    if (v[1] > v[3]) return bad_bench_argument("--box: LAT0 > LAT1 (got " + o.box + "; the box is LON0,LAT0,LON1,LAT1, south-west corner first)");
    if (std::abs(v[0]) > 360.0 || std::abs(v[2]) > 360.0)
      return bad_bench_argument("--box: longitudes must lie in [-360, 360] (got " + o.box + ")");
    read.lon_min_deg = v[0];
    read.lat_min_deg = v[1];
    read.lon_max_deg = v[2];
    read.lat_max_deg = v[3];
    subset.push_back("box " + o.box);
  }
  if (!o.depth_max.empty()) {
    const auto d = finite_number(o.depth_max);
    if (!d || *d < 0.0)
      return bad_bench_argument("--depth-max: '" + o.depth_max + "' is not a depth (a finite number of metres >= 0)");
    read.depth_max_m = *d;
    subset.push_back("depths <= " + o.depth_max + " m");
  }
  std::optional<double> hours;
  if (!o.hours.empty()) {
    hours = finite_number(o.hours);
    if (!hours || *hours <= 0.0)
      return bad_bench_argument("--hours: '" + o.hours + "' is not a duration (a finite number of hours > 0)");
    subset.push_back("the first " + o.hours + " h");
  }
  std::error_code ec;
  if (!fs::is_regular_file(o.file, ec))
    return bad_bench_argument(o.file + ": " + (fs::exists(o.file, ec) ? "not a regular file" : "no such file"));
  const double file_mib = static_cast<double>(fs::file_size(o.file, ec)) / 1048576.0;

  ForecastGrid g;
  double read_s = 0.0, rss_before = 0.0;
  try {
    if (hours) {  // from the file's first time (a cheap read of its time axis, not timed)
      const auto span = forecast_series_time_span({o.file}, read);
      read.time_min_s = span.first;
      read.time_max_s = span.first + *hours * 3600.0;
    }
    rss_before = peak_rss_mib();
    const auto t0 = BenchClock::now();
    g = read_forecast_series({o.file}, read);  // as meander plan reads (read_forecast_snapshot)
    read_s = seconds_since(t0);
  } catch (const ForecastError& e) {
    std::fprintf(stderr, "meander: bench forecast: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    return bad_bench_argument(e.what());
  }
  const double rss_peak = peak_rss_mib();
  std::printf("# meander bench forecast %s\n# machine: %s\n", o.file.c_str(), machine_description().c_str());
  const std::size_t values = g.u_mps.size() + g.v_mps.size();
  const double kept_bytes =
      static_cast<double>((values + g.u_err_mps.size() + g.v_err_mps.size()) * sizeof(float) +
                          (g.nx() + g.ny() + g.nz() + g.nt()) * sizeof(double));
  std::printf("# %s; one read with read_forecast_series, as `meander plan` reads its files\n\n",
              subset.empty() ? "the whole file" : join_text(subset, ", ").c_str());
  std::printf("file         %s (%.1f MiB)\n", o.file.c_str(), file_mib);
  std::printf("provider     %s\n", g.provider.empty() ? "(not named in the file)" : g.provider.c_str());
  std::printf("run          %s\n", std::isfinite(g.run_time_s) ? iso8601_utc(g.run_time_s).c_str() : "(not given in the file)");
  std::printf("kept         %zu times x %zu depths x %zu latitudes x %zu longitudes per component%s\n", g.nt(),
              g.nz(), g.ny(), g.nx(), g.u_err_mps.empty() ? "" : ", with error variables");
  std::printf("             times %s .. %s, depths %g .. %g m\n", iso8601_utc(g.time_s.front()).c_str(),
              iso8601_utc(g.time_s.back()).c_str(), g.depth_m.front(), g.depth_m.back());
  std::printf("read         %.3f s\n", read_s);
  std::printf("bytes kept   %.1f MiB (float velocities and coordinates)\n", kept_bytes / 1048576.0);
  std::printf("values/s     %.3g (u and v values kept per second of reading)\n",
              read_s > 0.0 ? static_cast<double>(values) / read_s : 0.0);
  std::printf("peak RSS     %.0f MiB (getrusage; %.0f MiB before the read)\n\n", rss_peak, rss_before);

  std::printf("| variable | type | dimensions (file order) | chunks | compression | decompressed per value kept | "
              "decompressed in all | one time-chunk row |\n");
  std::printf("|---|---|---|---|---|---:|---:|---:|\n");
  double worst = 0.0, worst_mib = 0.0;
  const VariableStorage* worst_var = nullptr;
  for (const VariableStorage& v : g.velocity_storage) {
    std::string dims, chunks;
    std::size_t kept = 1;
    for (const auto& d : v.dims) {
      dims += (dims.empty() ? "" : ", ") + d.name + " " + std::to_string(d.length);
      chunks += (chunks.empty() ? "" : " x ") + std::to_string(d.chunk);
      kept *= std::max<std::size_t>(d.kept, 1);
    }
    std::string compression = v.deflate_level > 0 ? "deflate " + std::to_string(v.deflate_level) : "none";
    if (v.shuffle) compression += ", shuffle";
    const double factor = chunk_read_factor(v);
    const double row = chunk_row_bytes(v);
    const double mib = std::isfinite(factor) ? factor * static_cast<double>(kept * stored_type_bytes(v.type)) / 1048576.0 : 0.0;
    char f[32] = "-", r[32] = "-", t[32] = "-";
    if (std::isfinite(factor)) {
      std::snprintf(f, sizeof f, "%.2f", factor);
      std::snprintf(t, sizeof t, "%.1f MiB", mib);
    }
    if (row > 0.0) std::snprintf(r, sizeof r, "%.1f MiB", row / 1048576.0);
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %s |\n", v.name.c_str(), v.type.c_str(), dims.c_str(),
                v.chunked ? chunks.c_str() : "contiguous", compression.c_str(), f, t, r);
    if (std::isfinite(factor) && factor > worst) {
      worst = factor;
      worst_mib = mib;
      worst_var = &v;
    }
  }
  if (g.velocity_storage.empty()) std::printf("| (storage not recorded for this layout) | | | | | | | |\n");
  std::printf("\n");
  // Bad: several values decompressed per value kept, and enough of them to matter.
  if (worst_var && worst > 4.0 && worst_mib > 256.0) {
    std::printf("verdict      badly chunked for this subset: %s decompresses %.1f values for every value kept\n"
                "             (%.0f MiB in all); ask the server for the mission's box and times only, or rechunk\n"
                "             the file (nccopy -c) so that a chunk spans few times and no more than the box\n",
                worst_var->name.c_str(), worst, worst_mib);
  } else if (worst_var && worst > 4.0) {
    std::printf("verdict      chunks larger than this subset (%s decompresses %.1f values per value kept), but only\n"
                "             %.1f MiB in all: harmless at this size\n",
                worst_var->name.c_str(), worst, worst_mib);
  } else if (worst_var) {
    std::printf("verdict      well chunked for this subset (at most %.1f values decompressed per value kept)\n",
                std::max(worst, 1.0));
  } else {
    std::printf("verdict      not chunked: the reader reads the kept values directly\n");
  }
  return kExitOk;
}

}  // namespace

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  std::string s = model + ", " + std::to_string(std::thread::hardware_concurrency()) +
                  " hardware threads, g++ " + __VERSION__;
#ifdef NDEBUG
  s += ", release build";
#else
  s += ", debug build";
#endif
  return s;
}

int run_bench(const BenchOptions& o) {
  const bool file_options = !o.box.empty() || !o.depth_max.empty() || !o.hours.empty();
  if (!o.file.empty() && o.which != "forecast") {
    std::fprintf(stderr, "meander: bench %s: takes no FILE (got '%s'; only `bench forecast FILE` reads a file)\n",
                 o.which.c_str(), o.file.c_str());
    return kExitBadInput;
  }
  if (file_options && o.file.empty()) {
    std::fprintf(stderr, "meander: bench %s: --box, --depth-max and --hours need a forecast FILE "
                         "(meander bench forecast FILE [--box LON0,LAT0,LON1,LAT1] [--depth-max M] [--hours H])\n",
                 o.which.c_str());
    return kExitBadInput;
  }
  if (!o.file.empty() && o.quick) {
    std::fprintf(stderr, "meander: bench forecast: --quick is for the synthetic benchmark; FILE is read once anyway\n");
    return kExitBadInput;
  }
  if (o.which == "paper") return bench_paper(o.quick);
  if (o.which == "throughput") return bench_throughput(o.quick);
  if (o.which == "accuracy") return bench_accuracy(o.quick);
  if (o.which == "forecast") return o.file.empty() ? bench_forecast(o.quick) : bench_forecast_file(o);
  if (o.which == "actors") return bench_actors(o.quick);
  std::fprintf(stderr, "meander: bench: unknown benchmark '%s'\n", o.which.c_str());
  return kExitBadInput;
}

}  // namespace meander::app
