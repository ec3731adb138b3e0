// `meander bench actors`: the actor runtime on CAF's real multi-threaded scheduler, with
// `scheduler.max-threads` 1 and then 2 (a fresh actor_system per configuration):
//   1. a full RTVE search, synchronous vs the search coordinator over the costing pool;
//   2. a 16-departure RZA*TVE scan, synchronous vs the departure scanner;
//   3. the preemption latency: a newer forecast sent mid-search until the old search is dropped.
// Prints figures (markdown tables); asserts nothing. Every figure is measured.
#include "apps/bench_harness.hpp"
#include "apps/commands.hpp"

#include "actors/costing_pool.hpp"
#include "actors/departure_scanner.hpp"
#include "actors/search_coordinator.hpp"
#include "domain/departure_scan.hpp"
#include "domain/fields.hpp"
#include "domain/paper_problem.hpp"
#include "domain/search.hpp"

#include <caf/all.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace meander::app {

namespace {

using meander::actors::coordinator_status;
using meander::actors::costing_pool_actor;
using meander::actors::departure_scanner_actor;
using meander::actors::forecast_update;
using meander::actors::plan_request;
using meander::actors::plan_result;
using meander::actors::plan_subscriber_actor;
using meander::actors::scan_request;
using meander::actors::search_coordinator_actor;

/// The benchmark problem of issue 2 (domain/paper_problem.hpp): spacing 0.1, 16 neighbours,
/// 5 % relative bounds on u, v and V, start SP1 (1, -3), goal (9, 3), departure 0. Without the
/// continuous refinement (search.refine false): this measures the parallel graph search against
/// run_search, as before issue 14; the refinement runs in the coordinator, not on the pool.
PlanningProblem bench_problem(Algorithm a) {
  PlanningProblem p = paper_problem(a, paper_starts()[0].position, 0.05);
  p.refine.enabled = false;
  return p;
}

ScanSettings bench_scan() {
  ScanSettings s;
  s.window_begin = 0.0;
  s.window_end = 15.0;
  s.steps = 16;
  s.refine_levels = 0;
  return s;
}

/// One actor system on the real scheduler with `threads` worker threads.
struct bench_config : caf::actor_system_config {
  explicit bench_config(std::size_t threads) {
    actors::configure_scheduler(*this, threads);
    actors::register_meander_types(*this);
  }
};

std::string counters_diff(const char* what, const CostCounters& a, const CostCounters& b) {
  std::string d;
  auto one = [&](const char* n, std::uint64_t x, std::uint64_t y) {
    if (x != y)
      d += std::string(what) + "." + n + " " + std::to_string(x) + " vs " + std::to_string(y) + "; ";
  };
  one("rcfc", a.rcfc, b.rcfc);
  one("cfc", a.cfc, b.cfc);
  one("cmc", a.cmc, b.cmc);
  one("expanded", a.expanded, b.expanded);
  one("past_coverage", a.past_coverage, b.past_coverage);
  return d;
}

std::string number_diff(const std::string& what, double a, double b) {
  if (a == b || (std::isnan(a) && std::isnan(b))) return {};
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %.17g vs %.17g; ", what.c_str(), a, b);
  return buf;
}

/// Empty when the results are bit-identical; otherwise the differences.
std::string result_diff(const SearchResult& a, const SearchResult& b) {
  std::string d;
  if (a.status != b.status)
    d += std::string("status ") + to_string(a.status) + " vs " + to_string(b.status) + "; ";
  if (a.algorithm != b.algorithm) d += "algorithm differs; ";
  d += number_diff("depart_time", a.depart_time, b.depart_time);
  d += number_diff("arrival.lo", a.arrival.lo, b.arrival.lo);
  d += number_diff("arrival.hi", a.arrival.hi, b.arrival.hi);
  if (a.path.size() != b.path.size()) {
    d += "path length " + std::to_string(a.path.size()) + " vs " + std::to_string(b.path.size()) +
         "; ";
  } else {
    for (std::size_t i = 0; i < a.path.size(); ++i) {
      const auto& x = a.path[i];
      const auto& y = b.path[i];
      if (x.vertex != y.vertex || x.profile != y.profile || x.arrival.lo != y.arrival.lo ||
          x.arrival.hi != y.arrival.hi) {
        d += "path differs from waypoint " + std::to_string(i) + "; ";
        break;
      }
    }
  }
  d += counters_diff("counters", a.counters, b.counters);
  if (a.message != b.message) d += "message differs; ";
  return d;
}

std::string scan_diff(const ScanResult& a, const ScanResult& b) {
  std::string d;
  if (a.curve.size() != b.curve.size()) {
    d += "curve length " + std::to_string(a.curve.size()) + " vs " +
         std::to_string(b.curve.size()) + "; ";
  } else {
    for (std::size_t i = 0; i < a.curve.size(); ++i) {
      const ScanPoint& x = a.curve[i];
      const ScanPoint& y = b.curve[i];
      const std::string at = "curve[" + std::to_string(i) + "]";
      std::string p;
      if (x.status != y.status) p += at + ".status differs; ";
      p += number_diff(at + ".depart", x.depart, y.depart);
      p += number_diff(at + ".arrival.lo", x.arrival.lo, y.arrival.lo);
      p += number_diff(at + ".arrival.hi", x.arrival.hi, y.arrival.hi);
      p += number_diff(at + ".travel_time", x.travel_time, y.travel_time);
      p += counters_diff(at.c_str(), x.counters, y.counters);
      if (!p.empty()) {
        d += p;
        break;
      }
    }
  }
  if (a.best != b.best) d += "best departure differs; ";
  d += counters_diff("total", a.total, b.total);
  if (a.cancelled != b.cancelled) d += "cancelled differs; ";
  return d;
}

/// Drops every plan (the preemption trials only look at the coordinator's counters).
plan_subscriber_actor::behavior_type discard_plans() {
  return {[](const plan_result&) {}};
}

/// The coordinator's status, or nothing on an error or after 10 s.
std::optional<coordinator_status> status_of(caf::scoped_actor& self,
                                            const search_coordinator_actor& coordinator) {
  std::optional<coordinator_status> out;
  self->request(coordinator, std::chrono::seconds(10), caf::get_atom::value)
      .receive([&](coordinator_status& s) { out = s; }, [&](caf::error&) {});
  return out;
}

double percentile(std::vector<double> v, double q) {  // nearest rank
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size(), std::max<std::size_t>(1, rank)) - 1];
}

/// What one thread configuration measured.
struct ConfigRun {
  std::size_t threads = 0;
  std::size_t scheduler_workers = 0;  ///< as reported by the running scheduler
  double search_s = std::nan("");
  std::size_t lookahead = 0;
  coordinator_status coordinator;  ///< after the RTVE runs (counters summed over the reps)
  std::string search_check = "not measured";
  double scan_s = std::nan("");
  std::string scan_check = "not measured";
  std::vector<double> latencies_ms;
  int finished_early = 0;  ///< trials whose search ended before the update (discarded)
  double max_delay_ms = 0.0;
  std::vector<std::string> failures;
};

/// The full RTVE search, best of `reps`, run in turn synchronously and through the coordinator
/// on each thread count (sync, 1, 2, sync, 1, 2, ...), every actor system alive throughout and
/// idle between its turns: a slow spell of this shared machine then hits every configuration
/// alike instead of biasing the ratios. Fills each run's search figures; returns the
/// synchronous best.
double interleaved_search(std::vector<ConfigRun>& runs, int reps, const PlanningProblem& rtve,
                          const SearchResult& rtve_want) {
  struct Rig {
    explicit Rig(std::size_t threads) : cfg(threads), sys(cfg), self(sys) {}
    bench_config cfg;
    caf::actor_system sys;
    caf::scoped_actor self;
    costing_pool_actor pool;
    search_coordinator_actor coordinator;
    BestTime best;
    std::uint64_t version = 0;
  };
  std::vector<std::unique_ptr<Rig>> rigs;
  for (ConfigRun& r : runs) {
    auto rig = std::make_unique<Rig>(r.threads);
    r.scheduler_workers = rig->sys.scheduler().num_workers();
    rig->pool = actors::spawn_costing_pool(rig->sys, r.threads);
    actors::CoordinatorSettings cs;
    cs.ranges = r.threads;
    cs.lookahead_expansions = kDefaultLookaheadExpansions;
    r.lookahead = cs.lookahead_expansions;
    rig->coordinator = actors::spawn_search_coordinator(
        rig->sys, cs, rig->pool, caf::actor_cast<plan_subscriber_actor>(rig->self));
    rigs.push_back(std::move(rig));
  }
  BestTime sync_best;
  for (int i = 0; i < reps; ++i) {
    auto t0 = BenchClock::now();
    const SearchResult again = run_search(rtve);
    sync_best.add(seconds_since(t0));
    if (!result_diff(again, rtve_want).empty()) std::printf("# run_search is not repeatable\n");
    for (std::size_t k = 0; k < rigs.size(); ++k) {
      Rig& rig = *rigs[k];
      ConfigRun& out = runs[k];
      if (!out.failures.empty() || (i > 0 && out.search_check != "identical")) continue;
      t0 = BenchClock::now();
      rig.self->send(rig.coordinator, plan_request{++rig.version, rtve});
      rig.self->receive(
          [&](plan_result& r) {
            rig.best.add(seconds_since(t0));
            const std::string d = result_diff(r.result, rtve_want);
            out.search_check = d.empty() ? "identical" : d;
          },
          caf::after(std::chrono::minutes(10)) >> [&] {
            out.failures.push_back("coordinator search timed out after 10 min");
          });
    }
  }
  for (std::size_t k = 0; k < rigs.size(); ++k) {
    Rig& rig = *rigs[k];
    if (rig.best.measured()) runs[k].search_s = rig.best.s;
    if (const auto st = status_of(rig.self, rig.coordinator)) runs[k].coordinator = *st;
    caf::anon_send_exit(rig.coordinator, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(rig.pool, caf::exit_reason::user_shutdown);
  }
  return sync_best.s;  // ~Rig: the scoped actor goes first, then ~actor_system waits for the rest
}

ConfigRun run_config(std::size_t threads, int search_reps, int reps, int trials,
                     const PlanningProblem& rtve, const SearchResult& rtve_want,
                     const PlanningProblem& rza, const ScanResult& scan_want, std::uint64_t seed,
                     ConfigRun out = {}) {
  out.threads = threads;
  bench_config cfg(threads);
  caf::actor_system sys(cfg);
  out.scheduler_workers = sys.scheduler().num_workers();
  std::uint64_t version = 0;

  // 1. The full RTVE search through the coordinator and a pool of `threads` workers (measured
  // by interleaved_search instead when search_reps is 0).
  if (search_reps > 0) {
    caf::scoped_actor self{sys};
    const costing_pool_actor pool = actors::spawn_costing_pool(sys, threads);
    actors::CoordinatorSettings cs;
    cs.ranges = threads;
    cs.lookahead_expansions = kDefaultLookaheadExpansions;
    out.lookahead = cs.lookahead_expansions;
    const search_coordinator_actor coordinator = actors::spawn_search_coordinator(
        sys, cs, pool, caf::actor_cast<plan_subscriber_actor>(self));
    BestTime best;
    for (int i = 0; i < search_reps; ++i) {
      const auto t0 = BenchClock::now();
      self->send(coordinator, plan_request{++version, rtve});
      bool got = false;
      self->receive(
          [&](plan_result& r) {
            got = true;
            best.add(seconds_since(t0));
            const std::string d = result_diff(r.result, rtve_want);
            out.search_check = d.empty() ? "identical" : d;
          },
          caf::after(std::chrono::minutes(10)) >> [&] {
            out.failures.push_back("coordinator search timed out after 10 min");
          });
      if (!got) break;
      if (out.search_check != "identical") break;
    }
    if (best.measured()) out.search_s = best.s;
    if (const auto st = status_of(self, coordinator)) out.coordinator = *st;
    caf::anon_send_exit(coordinator, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(pool, caf::exit_reason::user_shutdown);
  }

  // 2. The 16-departure scan on the departure scanner with `threads` search workers.
  {
    caf::scoped_actor self{sys};
    actors::ScannerSettings ss;
    ss.workers = threads;
    const departure_scanner_actor scanner = actors::spawn_departure_scanner(sys, ss);
    BestTime best;
    for (int i = 0; i < reps; ++i) {
      const auto t0 = BenchClock::now();
      bool ok = false;
      self->request(scanner, std::chrono::minutes(20), scan_request{rza, bench_scan()})
          .receive(
              [&](ScanResult& r) {
                ok = true;
                best.add(seconds_since(t0));
                const std::string d = scan_diff(r, scan_want);
                out.scan_check = d.empty() ? "identical" : d;
              },
              [&](caf::error& e) {
                out.failures.push_back("departure scan failed: " + sys.render(e));
              });
      if (!ok || out.scan_check != "identical") break;
    }
    if (best.measured()) out.scan_s = best.s;
    caf::anon_send_exit(scanner, caf::exit_reason::user_shutdown);
  }

  // 3. Preemption latency: a newer forecast at a random point of a running RTVE search.
  {
    caf::scoped_actor self{sys};
    const costing_pool_actor pool = actors::spawn_costing_pool(sys, threads);
    actors::CoordinatorSettings cs;
    cs.ranges = threads;
    const search_coordinator_actor coordinator =
        actors::spawn_search_coordinator(sys, cs, pool, sys.spawn(discard_plans));
    MeanderingJetParams jp;
    jp.B0 = 1.21;  // the "newer forecast": a slightly different jet
    const auto newer = std::make_shared<const MeanderingJet>(jp);
    // Updates land at random points of a search, never after its end.
    out.max_delay_ms = std::isnan(out.search_s) ? 200.0 : std::min(200.0, 800.0 * out.search_s);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> delay_ms(0.0, out.max_delay_ms);
    int attempts = 0;
    while (static_cast<int>(out.latencies_ms.size()) < trials && attempts < 3 * trials) {
      ++attempts;
      const auto before = status_of(self, coordinator);
      if (!before) {
        out.failures.push_back("coordinator status request failed");
        break;
      }
      self->send(coordinator, plan_request{++version, rtve});
      // Wait until the fresh search is running.
      std::optional<coordinator_status> running;
      const auto wait0 = BenchClock::now();
      while (seconds_since(wait0) < 30.0) {
        auto s = status_of(self, coordinator);
        if (!s) break;
        if (s->searches_started > before->searches_started && s->running) {
          running = s;
          break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (!running) {
        out.failures.push_back("a fresh search did not start within 30 s");
        break;
      }
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay_ms(rng)));
      const auto t0 = BenchClock::now();
      self->send(coordinator, forecast_update{++version, newer, {}, nullptr});
      // Same sender, so the coordinator handles the update before this request: the first
      // reply already shows the old search dropped (or, if it had ended, not).
      std::optional<coordinator_status> after;
      while (seconds_since(t0) < 30.0) {
        auto s = status_of(self, coordinator);
        if (!s) break;
        if (s->generation > running->generation) {
          after = s;
          break;
        }
      }
      const double ms = 1e3 * seconds_since(t0);
      if (!after) {
        out.failures.push_back("the forecast update was not handled within 30 s");
        break;
      }
      if (after->searches_abandoned > running->searches_abandoned)
        out.latencies_ms.push_back(ms);
      else
        ++out.finished_early;
    }
    caf::anon_send_exit(coordinator, caf::exit_reason::user_shutdown);
    caf::anon_send_exit(pool, caf::exit_reason::user_shutdown);
  }
  return out;  // ~actor_system waits for every actor spawned above
}

std::string seconds_text(double s) {
  if (std::isnan(s)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::string ratio_text(double num, double den) {
  if (std::isnan(num) || std::isnan(den) || den <= 0.0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2fx", num / den);
  return buf;
}

std::string overhead_text(double actor_s, double sync_s) {
  if (std::isnan(actor_s) || std::isnan(sync_s) || sync_s <= 0.0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * (actor_s - sync_s) / sync_s);
  return buf;
}

}  // namespace

int bench_actors(bool quick) {
  const int reps = quick ? 1 : 5;
  const int trials = quick ? 10 : 50;
  std::printf("# meander bench actors\n# machine: %s\n", machine_description().c_str());
  std::printf("# jet defaults, domain [0,10]x[-4,4], spacing 0.1, 16 neighbours, V=0.5, 5 %% relative\n"
              "# bounds on u, v and V, start (1,-3), goal (9,3), departure 0; CAF %d.%d.%d work-stealing\n"
              "# scheduler, one actor_system per thread count (scheduler.max-threads); wall time =\n"
              "# best of %d. RTVE: synchronous, 1-thread and 2-thread runs taken in turn; scan:\n"
              "# synchronous best of %d, half before and half after the actor runs\n\n",
              CAF_MAJOR_VERSION, CAF_MINOR_VERSION, CAF_PATCH_VERSION, reps, 2 * reps);
  std::fflush(stdout);

  const PlanningProblem rtve = bench_problem(Algorithm::rtve);
  const PlanningProblem rza = bench_problem(Algorithm::rzastar_tve);

  const SearchResult rtve_want = run_search(rtve);  // the reference (and a warm-up)
  ScanResult scan_want;
  BestTime sync_scan;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = BenchClock::now();
    scan_want = scan_departures(rza, bench_scan());
    sync_scan.add(seconds_since(t0));
  }

  std::vector<ConfigRun> runs(2);
  runs[0].threads = 1;
  runs[1].threads = 2;
  const double sync_search_s = interleaved_search(runs, reps, rtve, rtve_want);
  for (ConfigRun& r : runs)
    r = run_config(r.threads, 0, reps, trials, rtve, rtve_want, rza, scan_want, 1000 + r.threads, r);
  // The synchronous runs again after the actor runs, so that neither side gets the warm-up.
  for (int i = 0; i < reps; ++i) {
    const auto t0 = BenchClock::now();
    const ScanResult scan_again = scan_departures(rza, bench_scan());
    sync_scan.add(seconds_since(t0));
    if (!scan_diff(scan_again, scan_want).empty()) std::printf("# scan_departures is not repeatable\n");
  }
  const double sync_scan_s = sync_scan.s;
  const ConfigRun& one = runs[0];
  const ConfigRun& two = runs[1];

  std::printf("## Full RTVE search: synchronous core vs coordinator + costing pool\n\n");
  std::printf("search: %s, %llu expanded, %llu robust edge costings, arrival [%.3f, %.3f]\n\n",
              to_string(rtve_want.status),
              static_cast<unsigned long long>(rtve_want.counters.expanded),
              static_cast<unsigned long long>(rtve_want.counters.rcfc), rtve_want.arrival.lo,
              rtve_want.arrival.hi);
  std::printf("# look-ahead: besides the expansion the search waits for, up to N queued ones are\n"
              "# costed in the same round and their costs used when the vertex is expanded with the\n"
              "# same label; a second round is kept in flight while the coordinator works through\n"
              "# the first (the runtime's automatic setting, the same for 1 and 2 threads)\n\n");
  std::printf("| run | scheduler threads | costing workers | look-ahead | wall s | vs synchronous | rounds | look-ahead used / costed | result vs synchronous |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
  std::printf("| synchronous run_search | - | - | - | %s | - | - | - | - |\n", seconds_text(sync_search_s).c_str());
  for (const auto& r : runs)
    std::printf("| coordinator, %zu thread%s | %zu | %zu | %zu | %s | %s | %llu | %llu / %llu | %s |\n",
                r.threads, r.threads == 1 ? "" : "s", r.scheduler_workers, r.threads, r.lookahead,
                seconds_text(r.search_s).c_str(), overhead_text(r.search_s, sync_search_s).c_str(),
                static_cast<unsigned long long>(r.coordinator.rounds),
                static_cast<unsigned long long>(r.coordinator.speculation_hits),
                static_cast<unsigned long long>(r.coordinator.speculated), r.search_check.c_str());
  std::printf("\n| figure | value |\n|---|---:|\n");
  std::printf("| speed-up, 2 threads vs 1 | %s |\n", ratio_text(one.search_s, two.search_s).c_str());
  std::printf("| 1-thread actor overhead vs synchronous | %s |\n\n",
              overhead_text(one.search_s, sync_search_s).c_str());
  std::fflush(stdout);

  std::printf("## Departure scan: 16 departures over [0, 15], no refinement, RZA*TVE\n\n");
  std::printf("| run | scheduler threads | search workers | wall s | vs synchronous | result vs synchronous |\n");
  std::printf("|---|---:|---:|---:|---:|---|\n");
  std::printf("| synchronous scan_departures | - | - | %s | - | - |\n", seconds_text(sync_scan_s).c_str());
  for (const auto& r : runs)
    std::printf("| departure scanner, %zu thread%s | %zu | %zu | %s | %s | %s |\n", r.threads,
                r.threads == 1 ? "" : "s", r.scheduler_workers, r.threads,
                seconds_text(r.scan_s).c_str(), overhead_text(r.scan_s, sync_scan_s).c_str(),
                r.scan_check.c_str());
  std::printf("\n| figure | value |\n|---|---:|\n");
  std::printf("| speed-up, 2 threads vs 1 | %s |\n", ratio_text(one.scan_s, two.scan_s).c_str());
  std::printf("| speed-up, 2 threads vs synchronous | %s |\n\n",
              ratio_text(sync_scan_s, two.scan_s).c_str());
  std::fflush(stdout);

  std::printf("## Preemption latency: newer forecast sent mid-search to old search abandoned\n\n");
  std::printf("# per trial: a fresh RTVE plan_request, wait until the coordinator reports it running,\n"
              "# sleep a random 0..max delay, send forecast_update and time until a get_atom sent right\n"
              "# after it (same sender, so handled after it) reports the search abandoned; trials whose\n"
              "# search had already ended are discarded. 99th percentile by nearest rank.\n\n");
  std::printf("| scheduler threads | trials | discarded (search already ended) | max delay ms | median ms | p99 ms | max ms |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& r : runs) {
    const double mx = r.latencies_ms.empty()
                          ? std::nan("")
                          : *std::max_element(r.latencies_ms.begin(), r.latencies_ms.end());
    std::printf("| %zu | %zu | %d | %.0f | %.3f | %.3f | %.3f |\n", r.threads,
                r.latencies_ms.size(), r.finished_early, r.max_delay_ms,
                percentile(r.latencies_ms, 0.5), percentile(r.latencies_ms, 0.99), mx);
  }
  bool failed = false;
  for (const auto& r : runs)
    for (const auto& f : r.failures) {
      std::printf("\nFAILED (%zu thread%s): %s\n", r.threads, r.threads == 1 ? "" : "s", f.c_str());
      failed = true;
    }
  std::fflush(stdout);
  return failed ? kExitIo : kExitOk;
}

}  // namespace meander::app
