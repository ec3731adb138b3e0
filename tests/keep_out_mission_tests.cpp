// Keep-out zones in the edge costs, the searches and the operator files' thinning: random
// planar missions whose every route leg and thinned leg is checked against every zone with an
// independent exact test (convex clipping and segment distances written here).
#include "apps/operator_outputs.hpp"
#include "apps/output_writer.hpp"
#include "apps/report.hpp"
#include "domain/edge_cost.hpp"
#include "domain/fields.hpp"
#include "domain/keep_out.hpp"
#include "domain/route_refine.hpp"
#include "domain/search.hpp"
#include "test_mappings.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace meander;

namespace {

KeepOutZone convex_zone(const std::string& name, std::vector<Vec2> ring, double buffer = 0.0,
                        std::vector<ClosedWindow> closed = {}) {
  KeepOutZone z;
  z.name = name;
  z.polygons.push_back(KeepOutPolygon{std::move(ring), {}});
  z.buffer = buffer;
  z.closed = std::move(closed);
  return z;
}

/// Convex hull, counter-clockwise (Andrew's monotone chain).
std::vector<Vec2> hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// ---- the independent reference for convex counter-clockwise rings -------------------------

/// Length of a -> b strictly inside the convex CCW ring (Cyrus-Beck clipping).
double inside_length(const std::vector<Vec2>& ring, const Vec2& a, const Vec2& b) {
  double lo = 0.0, hi = 1.0;
  const Vec2 d = b - a;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2 p = ring[k], q = ring[(k + 1) % ring.size()];
    // inside: cross(q - p, x - p) > 0 along x = a + t d: f0 + t f1 > 0
    const double f0 = cross(q - p, a - p), f1 = cross(q - p, d);
    if (f1 == 0.0) {
      if (f0 <= 0.0) return 0.0;
    } else if (f1 > 0.0) {
      lo = std::max(lo, -f0 / f1);
    } else {
      hi = std::min(hi, -f0 / f1);
    }
  }
  return hi > lo ? (hi - lo) * d.norm() : 0.0;
}

double point_seg(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - a - t * d).norm();
}

/// Distance from a -> b to the closed convex CCW ring's area.
double area_distance(const std::vector<Vec2>& ring, const Vec2& a, const Vec2& b) {
  auto in_closed = [&](const Vec2& x) {
    for (std::size_t k = 0; k < ring.size(); ++k)
      if (cross(ring[(k + 1) % ring.size()] - ring[k], x - ring[k]) < 0) return false;
    return true;
  };
  if (in_closed(a) || in_closed(b) || inside_length(ring, a, b) > 0.0) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2 p = ring[k], q = ring[(k + 1) % ring.size()];
    const double s1 = cross(b - a, p - a), s2 = cross(b - a, q - a);
    const double s3 = cross(q - p, a - p), s4 = cross(q - p, b - p);
    if (s1 * s2 < 0 && s3 * s4 < 0) return 0.0;
    d = std::min({d, point_seg(a, p, q), point_seg(b, p, q), point_seg(p, a, b), point_seg(q, a, b)});
  }
  return d;
}

/// How far a -> b, flown over [t0, t1], violates zone z: metres inside (buffer 0) or metres
/// short of the buffer; 0 when clear or the zone is open then.
double violation(const KeepOutZone& z, const Vec2& a, const Vec2& b, double t0, double t1) {
  if (!z.closed_during(t0, t1)) return 0.0;
  const auto& ring = z.polygons.front().outer;
  if (z.buffer > 0.0) return std::max(0.0, z.buffer - area_distance(ring, a, b));
  return inside_length(ring, a, b);
}

UncertaintyModel robust_model() {
  ErrorBounds e;
  e.current_u = e.current_v = e.speed = 0.05;
  return UncertaintyModel(e, {});
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The edge cost model

TEST_CASE("a permanent zone makes an edge infeasible before any wfunc call", "[keep_out][cost]") {
  const UniformField field(Vec2(0.1, 0.0));
  auto zones = std::make_shared<const KeepOutSet>(
      std::vector<KeepOutZone>{convex_zone("farm", {{4, -1}, {6, -1}, {6, 1}, {4, 1}})});
  const EdgeCostModel plain(field, 1.0);
  const EdgeCostModel kept(field, 1.0, {}, {}, zones);
  const UncertaintyModel nominal;
  CostCounters c0, c1;
  const EdgeCost through = kept.robust_cost({0, 0}, {10, 0}, {0, 0}, nominal, c1);
  CHECK_FALSE(through.arrival.finite());
  CHECK(c1.rcfc == 1);
  CHECK(c1.cfc == 0);
  CHECK(c1.cmc == 0);
  // Beside the zone: exactly the plain model's cost and counters.
  CostCounters c2;
  const EdgeCost beside = kept.robust_cost({0, 2}, {10, 2}, {0, 0}, nominal, c2);
  const EdgeCost ref = plain.robust_cost({0, 2}, {10, 2}, {0, 0}, nominal, c0);
  CHECK(beside.arrival.lo == ref.arrival.lo);
  CHECK(beside.arrival.hi == ref.arrival.hi);
  CHECK(c2.cfc == c0.cfc);
  CHECK(c2.cmc == c0.cmc);
  // An empty set is no set.
  const EdgeCostModel empty(field, 1.0, {}, {}, std::make_shared<const KeepOutSet>());
  CHECK(empty.keep_out() == nullptr);
}

TEST_CASE("a timed zone blocks an edge whose traversal meets its window", "[keep_out][cost]") {
  // Still water, speed 1: the edge (0,0) -> (10,0) takes 10 time units.
  const UniformField still(Vec2(0.0, 0.0));
  auto zones = std::make_shared<const KeepOutSet>(std::vector<KeepOutZone>{
      convex_zone("exercise", {{4, -1}, {6, -1}, {6, 1}, {4, 1}}, 0.0, {{20, 30}})});
  const EdgeCostModel m(still, 1.0, {}, {}, zones);
  const UncertaintyModel nominal;
  CostCounters c;
  CHECK(m.robust_cost({0, 0}, {10, 0}, {0, 0}, nominal, c).arrival.finite());       // [0, 10]
  CHECK_FALSE(m.robust_cost({0, 0}, {10, 0}, {12, 12}, nominal, c).arrival.finite());  // [12, 22]
  CHECK_FALSE(m.robust_cost({0, 0}, {10, 0}, {25, 25}, nominal, c).arrival.finite());
  CHECK(m.robust_cost({0, 0}, {10, 0}, {30, 30}, nominal, c).arrival.finite());     // reopened
  // A robust departure interval [5, 10.5] arrives by 20.5: its latest arrival meets the window.
  CHECK_FALSE(m.robust_cost({0, 0}, {10, 0}, {5, 10.5}, nominal, c).arrival.finite());
  CHECK(m.robust_cost({0, 0}, {10, 0}, {5, 9.5}, nominal, c).arrival.finite());
}

// ---------------------------------------------------------------------------------------------
// Random missions

TEST_CASE("every route leg and every thinned leg keeps out of every keep-out zone",
          "[keep_out][property]") {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Vec2 start(1, 1), goal(9, 9);
  int routes = 0, legs = 0, thinned_legs = 0, unthinnable = 0, no_route = 0;
  int legs_entering_without_zones = 0;
  int refined_legs = 0, refined_improved = 0;
  double worst = 0.0;
  for (int mission = 0; mission < 6; ++mission) {
    // 3 to 5 random convex zones clear of start and goal; every third with a buffer, one
    // mission in two with a zone closed over [3, 8).
    std::vector<KeepOutZone> zones;
    while (zones.size() < 3 + static_cast<std::size_t>(mission % 3)) {
      const Vec2 c(1.5 + 7 * U(rng), 1.5 + 7 * U(rng));
      const double r = 0.6 + 1.2 * U(rng);
      std::vector<Vec2> pts;
      for (int k = 0; k < 7; ++k) {
        const double ang = 2 * kPi * U(rng);
        pts.push_back(c + r * (0.4 + 0.6 * U(rng)) * Vec2(std::cos(ang), std::sin(ang)));
      }
      const double buffer = zones.size() % 3 == 2 ? 0.15 + 0.2 * U(rng) : 0.0;
      std::vector<ClosedWindow> closed;
      if (mission % 2 == 1 && zones.size() == 1) closed.push_back({3.0, 8.0});
      KeepOutZone z = convex_zone("z" + std::to_string(zones.size()), hull(pts), buffer, closed);
      if (area_distance(z.polygons[0].outer, start, start) < buffer + 0.6 ||
          area_distance(z.polygons[0].outer, goal, goal) < buffer + 0.6)
        continue;
      zones.push_back(z);
    }
    auto set = std::make_shared<const KeepOutSet>(zones);
    const bool jet = mission % 2 == 0;
    std::shared_ptr<const CurrentField> field;
    if (jet) {
      field = std::make_shared<const MeanderingJet>();
    } else {
      field = std::make_shared<const UniformField>(Vec2(0.3 * U(rng) - 0.15, 0.3 * U(rng) - 0.15));
    }
    for (const int connectivity : {8, 16, 32}) {
      for (const double spacing : {0.5, 0.25, 0.2}) {
        for (const Algorithm alg : {Algorithm::astar_tve, Algorithm::rzastar_tve}) {
          PlanningProblem p;
          p.field = field;
          p.graph = std::make_shared<const GridGraph>(Rect{0, 10, 0, 10}, spacing, connectivity);
          p.keep_out = set;
          p.vehicle_speed = jet ? 1.5 : 1.0;
          p.uncertainty = robust_model();
          p.search.algorithm = alg;
          p.start = start;
          p.goal = goal;
          const SearchResult r = run_search(p);
          INFO("mission " << mission << " connectivity " << connectivity << " spacing " << spacing
                          << " " << name(alg));
          if (r.status != SearchStatus::found) {
            ++no_route;
            continue;
          }
          ++routes;
          const auto& path = r.path;
          for (std::size_t k = 1; k < path.size(); ++k) {
            ++legs;
            for (const auto& z : zones) {
              const double v = violation(z, path[k - 1].position, path[k].position,
                                         path[k - 1].arrival.lo, path[k].arrival.hi);
              worst = std::max(worst, v);
              CHECK(v <= 1e-9);
            }
          }
          const std::vector<const CurrentField*> fields = profile_fields(p);
          for (const std::size_t cap : {3, 5, 9}) {
            std::vector<std::size_t> keep;
            try {
              keep = thin_route_clear_of_land(path, fields, cap, set.get());
            } catch (const std::runtime_error&) {
              ++unthinnable;  // no list within the cap keeps out: refused, never violated
              continue;
            }
            REQUIRE(keep.size() <= cap);
            for (std::size_t k = 1; k < keep.size(); ++k) {
              ++thinned_legs;
              const Waypoint& a = path[keep[k - 1]];
              const Waypoint& b = path[keep[k]];
              for (const auto& z : zones) {
                const double v = violation(z, a.position, b.position, a.arrival.lo, b.arrival.hi);
                worst = std::max(worst, v);
                CHECK(v <= 1e-9);
              }
            }
          }
          // The product refines the route (search.refine, on by default; issue 14): the refined
          // route keeps out of every zone just as the graph route does.
          const SearchResult refined = refine_route(p, r);
          REQUIRE(refined.status == SearchStatus::found);
          REQUIRE(refined.refinement.has_value());
          if (refined.refinement->improved) ++refined_improved;
          for (std::size_t k = 1; k < refined.path.size(); ++k) {
            ++refined_legs;
            const Waypoint& a = refined.path[k - 1];
            const Waypoint& b = refined.path[k];
            for (const auto& z : zones) {
              const double v = violation(z, a.position, b.position, a.arrival.lo, b.arrival.hi);
              worst = std::max(worst, v);
              CHECK(v <= 1e-9);
            }
          }
          // The same search without zones: its legs do cross them (the check above can fail).
          if (spacing == 0.5) {
            PlanningProblem q = p;
            q.keep_out = nullptr;
            const SearchResult free = run_search(q);
            for (std::size_t k = 1; k < free.path.size(); ++k)
              for (const auto& z : zones)
                if (violation(z, free.path[k - 1].position, free.path[k].position,
                              free.path[k - 1].arrival.lo, free.path[k].arrival.hi) > 1e-9) {
                  ++legs_entering_without_zones;
                  break;
                }
          }
        }
      }
    }
  }
  INFO(refined_legs << " refined legs, " << refined_improved << " routes improved by the refinement");
  INFO(routes << " routes, " << legs << " legs, " << thinned_legs << " thinned legs, "
              << unthinnable << " caps refused, " << no_route << " without route; "
              << legs_entering_without_zones << " legs enter a zone without keep-out");
  CHECK(routes >= 90);
  CHECK(thinned_legs > 500);
  CHECK(worst <= 1e-9);
  CHECK(legs_entering_without_zones > 0);
  CHECK(refined_improved > routes / 4);  // the refined routes checked are not the graph routes
}

TEST_CASE("problems without keep-out zones cost exactly as before", "[keep_out][cost]") {
  // The same search with no set and with an empty set: identical result and counters.
  PlanningProblem p;
  p.field = std::make_shared<const MeanderingJet>();
  p.graph = std::make_shared<const GridGraph>(Rect{0, 10, -4, 4}, 0.25, 16);
  p.vehicle_speed = 0.5;
  p.uncertainty = robust_model();
  p.start = {1, -3};
  p.goal = {9, 3};
  const SearchResult a = run_search(p);
  p.keep_out = std::make_shared<const KeepOutSet>();
  const SearchResult b = run_search(p);
  REQUIRE(a.status == SearchStatus::found);
  CHECK(a.arrival.lo == b.arrival.lo);
  CHECK(a.arrival.hi == b.arrival.hi);
  CHECK(a.counters.rcfc == b.counters.rcfc);
  CHECK(a.counters.cfc == b.counters.cfc);
  CHECK(a.counters.cmc == b.counters.cmc);
  CHECK(a.counters.expanded == b.counters.expanded);
}

TEST_CASE("the goto list never shortcuts through a closed keep-out zone", "[keep_out][operator]") {
  // A U-shaped route round the east, north and west sides of a square zone: every shortcut of
  // two or more legs crosses it, so the goto list needs all 3 points after the start while the
  // zone is closed, and 2 do when it is open.
  auto map = std::make_shared<const meander::test::EquirectangularMapping>(10.0, 40.0);
  const std::vector<Vec2> zone_ring{{500, 500}, {1500, 500}, {1500, 1500}, {500, 1500}};
  PlanningProblem problem;
  problem.field = std::make_shared<const UniformField>(Vec2(0, 0));
  problem.graph = std::make_shared<const GridGraph>(Rect{-1000, 3000, -1000, 3000}, 500.0, 16);
  problem.vehicle_speed = 0.5;
  problem.goal = {0, 1000};
  SearchResult r;
  r.status = SearchStatus::found;
  r.algorithm = Algorithm::astar_tve;
  double t = 0.0;
  for (const Vec2& p : {Vec2(2000, 1000), Vec2(2000, 2000), Vec2(0, 2000), Vec2(0, 1000)}) {
    Waypoint w;
    w.position = p;
    w.arrival = {t, t + 5};
    w.profile = r.path.empty() ? -1 : 0;
    r.path.push_back(w);
    t += 10.0;
  }
  GeoFrame geo;
  geo.mapping = map;
  geo.epoch_unix_s = 1717200000.0;
  const auto writer = make_slocum_goto_writer();
  auto render = [&](std::vector<ClosedWindow> closed, std::size_t cap) {
    problem.keep_out = std::make_shared<const KeepOutSet>(
        std::vector<KeepOutZone>{convex_zone("range", zone_ring, 0.0, std::move(closed))});
    PlanOutputContext ctx(problem, r);
    ctx.geo = &geo;
    ctx.outputs.goto_options.max_waypoints = cap;
    REQUIRE(writer->applies(ctx));
    return writer->render(ctx);
  };
  CHECK(render({}, 3).find("num_waypoints(nodim) 3") != std::string::npos);
  try {
    (void)render({}, 2);
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("outputs.goto_max_waypoints 2") == 0);
    CHECK(std::string(e.what()).find("keep-out zones") != std::string::npos);
  }
  // Closed only after the route's span [0, 35]: open, the shortcut is taken.
  CHECK(render({{100, 200}}, 2).find("num_waypoints(nodim) 2") != std::string::npos);
  // Closing at 34, while the glider is on the last leg [t-(2), t+(3)] = [20, 35]: the start ->
  // north-west corner shortcut (over [0, 25]) is open, the two to the goal are not.
  CHECK(render({{34, 200}}, 2).find("num_waypoints(nodim) 2") != std::string::npos);
  // Closing at 20: every shortcut meets it.
  CHECK_THROWS_AS(render({{20, 200}}, 2), std::runtime_error);
}

TEST_CASE("plot.svg draws keep-out zones with their names, buffers and windows", "[keep_out][plot]") {
  PlanningProblem p;
  p.field = std::make_shared<const UniformField>(Vec2(0.1, 0));
  p.graph = std::make_shared<const GridGraph>(Rect{0, 10, 0, 10}, 0.5, 16);
  p.vehicle_speed = 1.0;
  p.start = {1, 1};
  p.goal = {9, 9};
  const SearchResult none = run_search(p);
  const std::string plain = plot_svg(p, none, nullptr);
  CHECK(plain.find("id=\"keep-out\"") == std::string::npos);
  CHECK(plain.find("keep-out zone") == std::string::npos);
  p.keep_out = std::make_shared<const KeepOutSet>(std::vector<KeepOutZone>{
      convex_zone("Wind farm", {{4, 4}, {6, 4}, {6, 6}, {4, 6}}, 0.3),
      convex_zone("Range & co", {{7, 1}, {8, 1}, {8, 2}}, 0.0, {{0, 30}, {40, 50}})});
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  const std::string svg = plot_svg(p, r, nullptr);
  CHECK(svg.find("<g id=\"keep-out\"") != std::string::npos);
  CHECK(svg.find("Wind farm (+0.3 buffer)") != std::string::npos);
  CHECK(svg.find("Range &amp; co") != std::string::npos);
  CHECK(svg.find("closed 0 to 30 +1 more") != std::string::npos);
  CHECK(svg.find(">keep-out zone<") != std::string::npos);  // the legend
  // Drawn before the route, so the route stays on top.
  CHECK(svg.find("<g id=\"keep-out\"") < svg.find("<g id=\"route\""));
}
