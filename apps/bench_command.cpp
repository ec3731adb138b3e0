// `meander bench paper | throughput | accuracy`: prints figures; asserts nothing.
#include "apps/commands.hpp"
#include "domain/fields.hpp"
#include "domain/search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace meander::app {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct StartPoint {
  const char* name;
  Vec2 p;
};
const StartPoint kStarts[] = {{"SP1", {1.0, -3.0}}, {"SP2", {1.0, 1.0}}, {"SP3", {4.0, -2.0}},
                              {"SP4", {5.5, 3.0}},  {"SP5", {8.0, -1.0}}};
const Vec2 kGoal{9.0, 3.0};

/// The benchmark problem of issue 2: jet with default parameters, domain [0,10] x [-4,4],
/// speed 0.5, goal (9, 3), departure 0.
PlanningProblem paper_problem(Algorithm a, Vec2 start, double variance, double spacing = 0.1,
                              int connectivity = 16) {
  static const auto jet = std::make_shared<const MeanderingJet>();
  PlanningProblem p;
  p.field = jet;
  p.graph = std::make_shared<const GridGraph>(Rect{0, 10, -4, 4}, spacing, connectivity);
  p.vehicle_speed = 0.5;
  ErrorBounds b;
  b.current_u = b.current_v = b.speed = variance;
  p.uncertainty = UncertaintyModel(b, {});
  p.search.algorithm = a;
  p.start = start;
  p.goal = kGoal;
  p.depart_time = 0.0;
  return p;
}

struct Timed {
  SearchResult r;
  double best_s;
};

Timed timed_search(const PlanningProblem& p, int reps) {
  Timed t{{}, 1e300};
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    t.r = run_search(p);
    t.best_s = std::min(t.best_s, seconds_since(t0));
  }
  return t;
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

int bench_paper(bool quick) {
  const int reps = quick ? 1 : 3;
  const Algorithm robust[] = {Algorithm::rtve, Algorithm::rastar_tve, Algorithm::rztve,
                              Algorithm::rzastar_tve};
  std::printf("# meander bench paper\n# machine: %s\n", machine_description().c_str());
  std::printf("# jet defaults, domain [0,10]x[-4,4], V=0.5, goal (9,3), departure 0, spacing 0.1, "
              "16 neighbours,\n# 5 %% relative variance on u, v and V; wall time = best of %d, one thread\n\n",
              reps);
  std::printf("## Table III: robust methods\n\n");
  std::printf("| method | start | RCFC | CFC | CMC | expanded | wall s | arrival [d-, d+] |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---|\n");
  std::vector<std::vector<SearchResult>> results(4);
  for (int m = 0; m < 4; ++m)
    for (const auto& sp : kStarts) {
      const Timed t = timed_search(paper_problem(robust[m], sp.p, 0.05), reps);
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
    for (int m = 1; m < 4; ++m) {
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
    for (int m = 0; m < 4; ++m) {
      std::printf("| %s | %s |", kStarts[s].name, name(robust[m]));
      for (double v : variances) {
        const SearchResult r = run_search(paper_problem(robust[m], kStarts[s].p, v));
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
      const auto probe = paper_problem(Algorithm::tve, kStarts[0].p, 0.0, h, conn);
      std::printf("| %.2f | %d | %u |", h, conn, probe.graph->vertex_count());
      const auto t0 = Clock::now();
      for (const auto& sp : kStarts) {
        const SearchResult r = run_search(paper_problem(Algorithm::tve, sp.p, 0.0, h, conn));
        if (r.status == SearchStatus::found)
          std::printf(" %.4f |", r.arrival.hi - r.depart_time);
        else
          std::printf(" %s |", to_string(r.status));
      }
      std::printf(" %.3f |\n", seconds_since(t0));
      std::fflush(stdout);
    }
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
    const auto t0 = Clock::now();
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
    const auto t0 = Clock::now();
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
    const auto t0 = Clock::now();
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
    const auto t0 = Clock::now();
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
  for (double len : {0.1, 0.1 * std::sqrt(5.0), 0.2 * std::sqrt(5.0), 0.5})
    for (int n : {1, 2, 4}) {
      CostSettings cs;
      cs.min_substeps = n;
      const EdgeCostModel m(jet, 0.5, cs);
      std::vector<double> errs;
      int disagree = 0;
      CostCounters c, cr;
      for (int i = 0; i < edges; ++i) {
        const Vec2 a{ux(rng), uy(rng)};
        const double ang = ua(rng);
        const Vec2 b = a + len * Vec2{std::cos(ang), std::sin(ang)};
        const double t = ut(rng);
        const double r = ref.travel_time(a, b, t, Perturbation{}, cr);
        const double x = m.travel_time(a, b, t, Perturbation{}, c);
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
  std::printf("\n## Route level: TVE travel time with 1 sub-step per edge against max sub-step 0.005\n\n");
  std::printf("| start | 1 sub-step | sub-steps <= 0.005 | difference |\n|---|---:|---:|---:|\n");
  for (const auto& sp : kStarts) {
    PlanningProblem p = paper_problem(Algorithm::tve, sp.p, 0.0);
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
  if (o.which == "paper") return bench_paper(o.quick);
  if (o.which == "throughput") return bench_throughput(o.quick);
  if (o.which == "accuracy") return bench_accuracy(o.quick);
  std::fprintf(stderr, "meander: bench: unknown benchmark '%s'\n", o.which.c_str());
  return kExitBadInput;
}

}  // namespace meander::app
