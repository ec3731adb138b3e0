// No lost routes (issue 9), as properties over many random problems:
// - the route begins exactly at the mission's start and ends at its goal, every leg (the
//   connectors included) clear of the graph's land, whatever the spacing and connectivity;
// - adding a dive profile never loses a route and never makes the nominal arrival later;
// - widening the uncertainty box never narrows the arrival interval;
// - on small problems with time-gated feasibility, a route is found (with holding) whenever a
//   brute-force search over the time-expanded graph finds one; without holding, earlier
//   arrivals lose routes (the mechanism of "more options, fewer routes").
#include "domain/fields.hpp"
#include "domain/grid_graph.hpp"
#include "domain/keep_out.hpp"
#include "domain/planner.hpp"
#include "domain/route_refine.hpp"
#include "domain/search.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <set>

using namespace meander;

namespace {

/// A smooth, time-varying field: a sum of drifting Gaussian eddies, |c| <= peak everywhere.
class EddyField final : public CurrentField {
 public:
  struct Eddy {
    Vec2 centre;
    Vec2 drift;
    double radius;
    double strength;  // signed peak swirl speed
  };
  EddyField(std::vector<Eddy> eddies, Vec2 mean) : eddies_(std::move(eddies)), mean_(mean) {
    max_ = mean_.norm();
    for (const auto& e : eddies_) max_ += std::abs(e.strength);
  }
  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override {
    out = mean_;
    for (const auto& e : eddies_) {
      const Vec2 d = Vec2(x, y) - (e.centre + t * e.drift);
      const double r2 = d.squaredNorm() / (e.radius * e.radius);
      // swirl speed strength * (r / R) * exp(0.5 (1 - r^2 / R^2)) peaks at |strength| at r = R
      const double s = e.strength * std::exp(0.5 * (1.0 - r2)) / e.radius;
      out += s * Vec2(-d.y(), d.x());
    }
    return FieldStatus::ok;
  }
  double max_speed() const noexcept override { return max_; }
  double time_scale() const noexcept override { return 2.0; }
  std::string describe() const override { return "random eddies"; }

 private:
  std::vector<Eddy> eddies_;
  Vec2 mean_;
  double max_ = 0.0;
};

std::shared_ptr<const CurrentField> random_eddies(std::mt19937& rng, const Rect& box, double peak) {
  std::uniform_real_distribution<double> ux(box.x_min, box.x_max), uy(box.y_min, box.y_max),
      u01(0.0, 1.0);
  std::vector<EddyField::Eddy> eddies;
  const int n = 2 + static_cast<int>(u01(rng) * 3);
  for (int k = 0; k < n; ++k)
    eddies.push_back({Vec2(ux(rng), uy(rng)), Vec2(0.3 * (u01(rng) - 0.5), 0.3 * (u01(rng) - 0.5)),
                      0.8 + 1.5 * u01(rng), (u01(rng) < 0.5 ? -1.0 : 1.0) * peak / n});
  return std::make_shared<EddyField>(eddies, Vec2(0.0, 0.0));
}

/// Random rectangles of land on the graph (never over the start or the goal's own cell).
void random_land(std::mt19937& rng, GridGraph& g, const Vec2& start, const Vec2& goal) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Rect& d = g.domain();
  std::vector<Rect> rects;
  for (int k = 0; k < 3; ++k) {
    const double w = (0.05 + 0.2 * u01(rng)) * (d.x_max - d.x_min);
    const double h = (0.05 + 0.3 * u01(rng)) * (d.y_max - d.y_min);
    const double x = d.x_min + u01(rng) * (d.x_max - d.x_min - w);
    const double y = d.y_min + u01(rng) * (d.y_max - d.y_min - h);
    const Rect r{x, x + w, y, y + h};
    if (r.contains(start) || r.contains(goal)) continue;
    rects.push_back(r);
  }
  g.mark_land([&](const Vec2& c) {
    return std::any_of(rects.begin(), rects.end(), [&](const Rect& r) { return r.contains(c); });
  });
}

/// Clearance of a segment against the graph's land cells by dense sampling, knowing nothing of
/// the traversal: a sample strictly inside a land cell (not on its boundary) is a violation.
bool sampled_clear(const GridGraph& g, const Vec2& a, const Vec2& b) {
  const double h = g.spacing();
  const int n = 4000;
  for (int k = 1; k < n; ++k) {
    const Vec2 p = a + (b - a) * (double(k) / n);
    const double gx = (p.x() - g.domain().x_min) / h, gy = (p.y() - g.domain().y_min) / h;
    const double fx = gx - std::floor(gx), fy = gy - std::floor(gy);
    if (fx < 1e-7 || fx > 1 - 1e-7 || fy < 1e-7 || fy > 1 - 1e-7) continue;  // on a line
    const auto ci = static_cast<std::int64_t>(std::floor(gx));
    const auto cj = static_cast<std::int64_t>(std::floor(gy));
    if (ci + 1 >= g.nx() || cj + 1 >= g.ny()) continue;  // strip beyond the last vertex
    if (g.land_cell(ci, cj)) return false;
  }
  return true;
}

PlanningProblem base_problem(std::shared_ptr<const CurrentField> field,
                             std::shared_ptr<const GridGraph> graph, double speed, Algorithm a) {
  PlanningProblem p;
  p.field = std::move(field);
  p.graph = std::move(graph);
  p.vehicle_speed = speed;
  p.search.algorithm = a;
  p.cost.max_substep_time_fraction = 0.0;
  return p;
}

/// Random land on a grid of 0.5, 0.37 or 0.29 spacing and 8, 16 or 32 neighbours (cycling with
/// `trial`), random eddies, a start on the west side and a goal on the east side, a 10 % / 5 %
/// box; `robust` on odd trials, A*TVE on even ones.
PlanningProblem random_land_problem(std::mt19937& rng, const Rect& box, int trial,
                                    Algorithm robust) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double spacing = std::array<double, 3>{0.5, 0.37, 0.29}[trial % 3];
  const int conn = std::array<int, 3>{8, 16, 32}[(trial / 3) % 3];
  const Algorithm alg = trial % 2 ? robust : Algorithm::astar_tve;
  const Vec2 start(0.2 + 1.5 * u01(rng), 0.2 + 4.6 * u01(rng));
  const Vec2 goal(6.3 + 1.5 * u01(rng), 0.2 + 4.6 * u01(rng));
  auto graph = std::make_shared<GridGraph>(box, spacing, conn);
  random_land(rng, *graph, start, goal);
  PlanningProblem p = base_problem(random_eddies(rng, box, 0.5), graph, 1.0, alg);
  p.uncertainty =
      UncertaintyModel(ErrorBounds{0.1, 0.1, ErrorMode::relative, 0.05, ErrorMode::relative}, {});
  p.start = start;
  p.goal = goal;
  return p;
}

}  // namespace

TEST_CASE("a route begins at the mission's start and ends at its goal, every leg clear of land",
          "[search][connectors][property]") {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Rect box{0.0, 8.0, 0.0, 5.0};
  int found = 0, legs = 0, walled = 0, tried = 0;
  for (int trial = 0; trial < 120; ++trial) {
    PlanningProblem p = random_land_problem(rng, box, trial, Algorithm::rastar_tve);
    const GridGraph* graph = p.graph.get();
    const Vec2 start = p.start, goal = p.goal;
    const double spacing = graph->spacing();
    const int conn = graph->connectivity();
    ++tried;
    const SearchResult r = run_search(p);
    INFO("trial " << trial << " spacing " << spacing << " conn " << conn << ": " << r.message);
    if (r.status == SearchStatus::invalid_start || r.status == SearchStatus::invalid_goal) {
      ++walled;
      CHECK(r.message.find("walled off") != std::string::npos);
      continue;
    }
    if (r.status != SearchStatus::found) continue;
    ++found;
    REQUIRE(r.path.size() >= 2);
    CHECK(r.path.front().position == start);
    CHECK(r.path.back().position == goal);
    CHECK(r.path.front().arrival.lo == p.depart_time);
    CHECK(r.path.back().arrival.lo == r.arrival.lo);
    CHECK(r.path.back().arrival.hi == r.arrival.hi);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      INFO("leg " << k);
      REQUIRE(sampled_clear(*graph, r.path[k - 1].position, r.path[k].position));
      CHECK(r.path[k].arrival.hi >= r.path[k - 1].arrival.hi);
      ++legs;
    }
  }
  std::cout << "connectors: " << found << " of " << tried << " routes found (" << walled
            << " start or goal walled off), " << legs << " legs clear\n";
  CHECK(found >= 80);
}

TEST_CASE("a refined route is never later than the graph route and never crosses land or a "
          "keep-out zone", "[refine][property]") {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Rect box{0.0, 8.0, 0.0, 5.0};
  int found = 0, improved = 0, legs = 0;
  for (int trial = 0; trial < 150; ++trial) {
    PlanningProblem p = random_land_problem(rng, box, trial, Algorithm::rzastar_tve);
    const GridGraph* graph = p.graph.get();
    const Vec2 start = p.start, goal = p.goal;
    const double spacing = graph->spacing();
    const int conn = graph->connectivity();
    // A keep-out triangle in the middle, with a buffer, clear of the start and the goal.
    const Vec2 c(2.5 + 3.0 * u01(rng), 0.5 + 4.0 * u01(rng));
    const double rad = 0.3 + 0.6 * u01(rng);
    KeepOutZone zone;
    zone.name = "triangle";
    zone.buffer = 0.1 * u01(rng);
    zone.polygons.push_back(
        {{c + Vec2(rad, 0.0), c + Vec2(-0.5 * rad, 0.87 * rad), c + Vec2(-0.5 * rad, -0.87 * rad)},
         {}});
    auto zones = std::make_shared<KeepOutSet>(std::vector<KeepOutZone>{zone});
    if (zones->segment_open(start, start, 0.0, 0.0) && zones->segment_open(goal, goal, 0.0, 0.0))
      p.keep_out = zones;
    const SearchResult g = run_search(p);
    if (g.status != SearchStatus::found) continue;
    ++found;
    const SearchResult r = refine_route(p, g);
    INFO("trial " << trial << " spacing " << spacing << " conn " << conn);
    REQUIRE(r.refinement);
    // Never later: worst case, and no later best case when the worst case ties.
    CHECK(r.arrival.hi <= g.arrival.hi);
    if (r.arrival.hi == g.arrival.hi) CHECK(r.arrival.lo <= g.arrival.lo);
    CHECK(r.refinement->improved == (r.arrival.hi < g.arrival.hi));
    improved += r.refinement->improved ? 1 : 0;
    CHECK(r.path.front().position == start);
    CHECK(r.path.back().position == goal);
    CHECK(r.path.back().arrival.hi == r.arrival.hi);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      INFO("leg " << k);
      const Waypoint& a = r.path[k - 1];
      const Waypoint& b = r.path[k];
      REQUIRE(sampled_clear(*graph, a.position, b.position));
      if (p.keep_out) CHECK(p.keep_out->segment_open(a.position, b.position, a.arrival.lo, b.arrival.hi));
      CHECK(b.arrival.lo <= b.arrival.hi);
      CHECK(b.arrival.hi >= a.arrival.hi);
      ++legs;
    }
  }
  std::cout << "refinement: " << improved << " of " << found << " routes improved, " << legs
            << " refined legs clear of land and keep-out\n";
  CHECK(found >= 80);
  CHECK(improved >= found / 2);
}

TEST_CASE("GridGraph::segment_clear answers for grid edges exactly what neighbour() does",
          "[graph][connectors][property]") {
  std::mt19937 rng(5);
  for (const int conn : {8, 16, 32}) {
    GridGraph g(Rect{0.0, 12.0, 0.0, 9.0}, 1.0, conn);
    random_land(rng, g, Vec2(-1, -1), Vec2(-1, -1));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int k = 0; k < 60; ++k) {  // a few more cells
      g.set_land_cell(std::uint32_t(u01(rng) * 11), std::uint32_t(u01(rng) * 8), true);
    }
    int blocked = 0;
    for (VertexId v = 0; v < g.vertex_count(); ++v)
      for (int k = 0; k < g.connectivity(); ++k) {
        const auto& o = g.offsets()[k];
        const std::int64_t i = g.col(v) + o.dx, j = g.row(v) + o.dy;
        if (i < 0 || j < 0 || i >= g.nx() || j >= g.ny()) continue;
        const VertexId w = g.id(std::uint32_t(i), std::uint32_t(j));
        const bool edge = g.neighbour(v, k) != kNoVertex;
        INFO("conn " << conn << " v " << v << " k " << k);
        REQUIRE(g.segment_clear(g.position(v), g.position(w)) == edge);
        blocked += edge ? 0 : 1;
      }
    CHECK(blocked > 0);
  }
}

TEST_CASE("adding a dive profile never loses a route and never makes the nominal arrival later",
          "[search][profiles][property]") {
  // FIFO fields (the vehicle is faster than any current, so no edge's feasibility changes in
  // time): the earliest-arrival search is exact, and a second profile can only add options.
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Rect box{0.0, 8.0, 0.0, 5.0};
  int compared = 0, earlier = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Vec2 start(0.3 + u01(rng), 0.3 + 4.4 * u01(rng));
    const Vec2 goal(6.7 + u01(rng), 0.3 + 4.4 * u01(rng));
    auto graph = std::make_shared<GridGraph>(box, 0.4, trial % 2 ? 16 : 8);
    random_land(rng, *graph, start, goal);
    auto a = random_eddies(rng, box, 0.7), b = random_eddies(rng, box, 0.7);
    for (const Algorithm alg : {Algorithm::tve, Algorithm::astar_tve}) {
      PlanningProblem one = base_problem(a, graph, 1.0, alg);
      one.start = start;
      one.goal = goal;
      one.dive_profiles = {a};
      PlanningProblem two = one;
      two.dive_profiles = {a, b};
      const SearchResult r1 = run_search(one), r2 = run_search(two);
      INFO("trial " << trial << " " << name(alg) << ": " << r1.message << " / " << r2.message);
      if (r1.status == SearchStatus::found) {
        REQUIRE(r2.status == SearchStatus::found);
        CHECK(r2.arrival.hi <= r1.arrival.hi * (1.0 + 1e-9));
        ++compared;
        earlier += r2.arrival.hi < r1.arrival.hi * (1.0 - 1e-6) ? 1 : 0;
      }
    }
  }
  std::cout << "profiles: " << compared << " routes compared, " << earlier
            << " earlier with the second profile\n";
  CHECK(compared >= 80);
  CHECK(earlier > 0);
}

TEST_CASE("widening the uncertainty box never narrows the arrival interval",
          "[search][robust][property]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Rect box{0.0, 8.0, 0.0, 5.0};
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Vec2 start(0.3 + u01(rng), 0.3 + 4.4 * u01(rng));
    const Vec2 goal(6.7 + u01(rng), 0.3 + 4.4 * u01(rng));
    auto graph = std::make_shared<GridGraph>(box, 0.5, 16);
    random_land(rng, *graph, start, goal);
    auto f = random_eddies(rng, box, 0.6);
    PlanningProblem narrow = base_problem(f, graph, 1.0, Algorithm::rastar_tve);
    narrow.start = start;
    narrow.goal = goal;
    const double e = 0.02 + 0.1 * u01(rng);
    narrow.uncertainty =
        UncertaintyModel(ErrorBounds{e, e, ErrorMode::relative, e / 2, ErrorMode::relative}, {});
    PlanningProblem wide = narrow;
    wide.uncertainty = UncertaintyModel(
        ErrorBounds{2 * e, 2 * e, ErrorMode::relative, e, ErrorMode::relative}, {});
    const SearchResult rn = run_search(narrow), rw = run_search(wide);
    INFO("trial " << trial << ": " << rn.message << " / " << rw.message);
    if (rw.status != SearchStatus::found) continue;
    REQUIRE(rn.status == SearchStatus::found);
    CHECK(rw.arrival.hi >= rn.arrival.hi * (1.0 - 1e-9));
    CHECK(rw.arrival.width() >= rn.arrival.width() * (1.0 - 1e-9));
    ++compared;
  }
  CHECK(compared >= 30);
}

namespace {

/// Time-gated feasibility: a strip a < x < b where, until `open_at`, a cross current of three
/// times the vehicle's speed flows north (no edge across it can be flown); afterwards, and
/// everywhere outside the strip, the profile's own uniform current.
class GateField final : public CurrentField {
 public:
  GateField(double a, double b, double open_at, Vec2 base, double blocked_speed)
      : a_(a), b_(b), open_(open_at), base_(base), blocked_(blocked_speed) {}
  FieldStatus velocity(double x, double, double t, Vec2& out) const noexcept override {
    out = (x > a_ && x < b_ && t < open_) ? Vec2(0.0, blocked_) : base_;
    return FieldStatus::ok;
  }
  double max_speed() const noexcept override { return std::max(base_.norm(), blocked_); }
  double time_scale() const noexcept override { return 1.0; }
  std::string describe() const override { return "gate"; }

 private:
  double a_, b_, open_;
  Vec2 base_;
  double blocked_;
};

/// Brute force over the time-expanded graph: states (vertex, time bin of width dt); from each
/// state the edges are costed at the earliest time found in it, and a later arrival in another
/// bin is a state of its own (no vertex keeps only its earliest arrival). No holds. Returns the
/// earliest arrival at the goal vertex found, +inf when none.
double brute_force(const PlanningProblem& p, double dt, double horizon) {
  const GridGraph& g = *p.graph;
  EdgeCostModel model(profile_fields(p), p.vehicle_speed, p.cost, p.robust);
  const UncertaintyModel nominal;
  const VertexId s = *g.nearest_vertex(p.start), goal = *g.nearest_vertex(p.goal);
  std::map<std::pair<VertexId, long>, double> best;  // state -> earliest time in it
  std::set<std::pair<double, std::pair<VertexId, long>>> open;
  auto push = [&](VertexId v, double t) {
    if (!(t < horizon)) return;
    const std::pair<VertexId, long> key{v, static_cast<long>(std::floor(t / dt))};
    auto it = best.find(key);
    if (it != best.end() && it->second <= t) return;
    if (it != best.end()) open.erase({it->second, key});
    best[key] = t;
    open.insert({t, key});
  };
  push(s, p.depart_time);
  double arrival = kInfinity;
  CostCounters c;
  while (!open.empty()) {
    const auto [t, key] = *open.begin();
    open.erase(open.begin());
    const VertexId u = key.first;
    if (u == goal) arrival = std::min(arrival, t);
    for (int k = 0; k < g.connectivity(); ++k) {
      const VertexId v = g.neighbour(u, k);
      if (v == kNoVertex) continue;
      const EdgeCost e = model.robust_cost(g.position(u), g.position(v), {t, t}, nominal, c);
      if (e.arrival.finite()) push(v, e.arrival.hi);
    }
  }
  return arrival;
}

}  // namespace

TEST_CASE("more dive profiles lose a gated route without holding and keep it with holding",
          "[search][holds]") {
  // Profile 0 flies in still water; profile 1 has a following current and reaches the gate at
  // x in (4.05, 4.95) before it opens at t = 3 (profile 0 only gets there at t = 4).
  const Rect box{0.0, 8.0, 0.0, 2.0};
  auto graph = std::make_shared<GridGraph>(box, 1.0, 8);
  auto slow = std::make_shared<GateField>(4.05, 4.95, 3.0, Vec2(0.0, 0.0), 3.0);
  auto fast = std::make_shared<GateField>(4.05, 4.95, 3.0, Vec2(0.8, 0.0), 3.0);
  PlanningProblem one = base_problem(slow, graph, 1.0, Algorithm::astar_tve);
  one.start = Vec2(0.0, 1.0);
  one.goal = Vec2(8.0, 1.0);
  one.dive_profiles = {slow};
  one.cost.max_substep_length = 0.02;  // wfunc samples the gate finely (see the brute force)
  PlanningProblem two = one;
  two.dive_profiles = {slow, fast};

  const SearchResult r1 = run_search(one);
  REQUIRE(r1.status == SearchStatus::found);
  CHECK(r1.arrival.hi == Approx(8.0).epsilon(1e-9));
  const SearchResult r2 = run_search(two);
  INFO(r2.message);
  CHECK(r2.status == SearchStatus::no_route);
  CHECK(r2.no_route_kind == "cross_current");
  CHECK(r2.message.find("cost.max_hold") != std::string::npos);

  // solve() (meander plan) tries holding by itself when a no_route came from edges that could
  // not be flown at the times tried, and says so.
  const SearchResult auto_held = solve(two);
  INFO(auto_held.message);
  REQUIRE(auto_held.status == SearchStatus::found);
  CHECK(auto_held.message.find("found only by holding") != std::string::npos);
  CHECK(auto_held.arrival.hi <= r1.arrival.hi);
  // A steady field: nothing changes in time, no holds are tried.
  PlanningProblem steady = one;
  steady.field = steady.dive_profiles[0] = std::make_shared<UniformField>(Vec2(0.0, 0.0));
  CHECK_FALSE(automatic_holds(steady).has_value());
  REQUIRE(automatic_holds(two).has_value());
  CHECK(automatic_holds(two)->hold_step == Approx(0.25));

  two.cost.max_hold = 2.0;
  two.cost.hold_step = 0.25;
  const SearchResult r3 = run_search(two);
  INFO(r3.message);
  REQUIRE(r3.status == SearchStatus::found);
  CHECK(r3.arrival.hi <= r1.arrival.hi);
  CHECK(r3.counters.holds > 0);
  double held = 0.0;
  for (const auto& w : r3.path) held += w.hold;
  CHECK(held > 0.0);
  CHECK(held <= 2.0);
  // A hold happens where the vehicle can keep station: not inside the gate strip.
  for (const auto& w : r3.path)
    if (w.hold > 0.0) CHECK(!(w.position.x() > 4.05 && w.position.x() < 4.95));
}

TEST_CASE("with holding, a route is found whenever a brute force over the time-expanded graph "
          "finds one", "[search][holds][property]") {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int brute_found = 0, lost_without = 0, tried = 0;
  double max_later = -kInfinity;
  for (int trial = 0; trial < 60; ++trial) {
    const double w = 6.0 + std::floor(3 * u01(rng));
    const Rect box{0.0, w, 0.0, 3.0};
    auto graph = std::make_shared<GridGraph>(box, 1.0, trial % 2 ? 16 : 8);
    random_land(rng, *graph, Vec2(0.0, 1.0), Vec2(w, 1.0));
    const double a = 1.05 + std::floor(u01(rng) * (w - 3.0));
    const double open_at = 0.5 + 4.0 * u01(rng);
    std::vector<std::shared_ptr<const CurrentField>> profiles;
    const int np = 1 + static_cast<int>(u01(rng) * 3);
    for (int k = 0; k < np; ++k)
      profiles.push_back(std::make_shared<GateField>(
          a, a + 0.9, open_at, Vec2(0.9 * (u01(rng) - 0.3), 0.4 * (u01(rng) - 0.5)), 3.0));
    PlanningProblem p = base_problem(profiles.front(), graph, 1.0,
                                     trial % 3 ? Algorithm::astar_tve : Algorithm::tve);
    p.cost.max_substep_length = 0.25;
    p.dive_profiles = profiles;
    p.start = Vec2(0.0, 1.0);  // vertices, as the brute force needs
    p.goal = Vec2(w, 1.0);
    ++tried;
    const double brute = brute_force(p, 0.05, 40.0);
    const SearchResult plain = run_search(p);
    PlanningProblem held = p;
    held.cost.max_hold = 8.0;
    held.cost.hold_step = 0.125;
    const SearchResult r = run_search(held);
    INFO("trial " << trial << " brute " << brute << ": " << r.message);
    if (!(brute < kInfinity)) {
      // Holding only adds ways to fly an edge; it cannot invent a route through land.
      continue;
    }
    ++brute_found;
    REQUIRE(r.status == SearchStatus::found);
    // Not asserted, measured: the hold lattice may leave up to a step after the gate opens, and
    // wfunc sees the gate only at its samples, so a departure just before the opening may look
    // feasible to one and not the other.
    max_later = std::max(max_later, r.arrival.hi - brute);
    if (plain.status != SearchStatus::found) ++lost_without;
  }
  std::cout << "holds: brute force found " << brute_found << " of " << tried
            << " gated routes; the search found all of them with holding, and lost "
            << lost_without << " without; the search's arrival minus the brute force's: at most "
            << max_later << "\n";
  CHECK(brute_found >= 30);
  CHECK(lost_without > 0);
}

TEST_CASE("no route says why: a goal in an enclosed pond, a Zermelo cone that prunes every way",
          "[search][no-route]") {
  const Rect box{0.0, 10.0, 0.0, 10.0};
  auto graph = std::make_shared<GridGraph>(box, 0.5, 16);
  // A ring of land cells around (7.5, 7.5): the pond inside is water the start cannot reach.
  graph->mark_land([](const Vec2& c) {
    const double r = (c - Vec2(7.5, 7.5)).norm();
    return r > 1.2 && r < 2.2;
  });
  auto still = std::make_shared<UniformField>(Vec2(0.0, 0.0));
  PlanningProblem p = base_problem(still, graph, 1.0, Algorithm::astar_tve);
  p.start = Vec2(1.1, 1.3);
  p.goal = Vec2(7.6, 7.4);
  const SearchResult r = solve(p);
  INFO(r.message);
  REQUIRE(r.status == SearchStatus::no_route);
  CHECK(r.no_route_kind == "separated_by_land");
  CHECK(r.message.find("separates the start from the goal") != std::string::npos);
  // Outside the pond the same mission plans.
  p.goal = Vec2(9.6, 2.4);
  CHECK(solve(p).status == SearchStatus::found);

  // A cone of 1 degree keeps almost no edge: ZA*TVE alone finds no route, solve() finds one
  // without the cone and says so.
  PlanningProblem z = base_problem(still, std::make_shared<GridGraph>(box, 0.5, 16), 1.0,
                                   Algorithm::zastar_tve);
  z.start = Vec2(1.0, 1.0);
  z.goal = Vec2(9.0, 4.0);
  z.search.dphi_max_rad = 1.0 * kPi / 180.0;
  const SearchResult pruned = run_search(z);
  REQUIRE(pruned.status == SearchStatus::no_route);
  const SearchResult widened = solve(z);
  INFO(widened.message);
  REQUIRE(widened.status == SearchStatus::found);
  CHECK(widened.message.find("found only without the Zermelo cone") != std::string::npos);
}

TEST_CASE("messages name points in lon/lat and times in UTC in a geographic mission",
          "[search][no-route]") {
  struct Shift final : GeoMapping {  // 1 m = 1e-5 degrees about (-74, 39): enough for a message
    void to_geographic(double x, double y, double& lon, double& lat) const override {
      lon = -74.0 + 1e-5 * x;
      lat = 39.0 + 1e-5 * y;
    }
    void to_planar(double lon, double lat, double& x, double& y) const override {
      x = (lon + 74.0) / 1e-5;
      y = (lat - 39.0) / 1e-5;
    }
    double east_to_x_angle_rad(double, double) const override { return 0.0; }
  };
  auto graph = std::make_shared<GridGraph>(Rect{0.0, 10000.0, 0.0, 10000.0}, 1000.0, 8);
  auto cross = std::make_shared<UniformField>(Vec2(0.0, 1.0));  // 1 m/s north, vehicle 0.3
  PlanningProblem p = base_problem(cross, graph, 0.3, Algorithm::astar_tve);
  p.start = Vec2(500.0, 5000.0);
  p.goal = Vec2(9500.0, 5000.0);
  p.geo.mapping = std::make_shared<Shift>();
  p.geo.epoch_unix_s = 1717221600.0;  // 2024-06-01T06:00:00Z
  const SearchResult r = run_search(p);
  INFO(r.message);
  REQUIRE(r.status == SearchStatus::no_route);
  CHECK(r.message.find("(lon -73.99500, lat 39.05000)") != std::string::npos);
  CHECK(r.message.find("0.30 m/s") != std::string::npos);
  CHECK(r.message.find("2024-06-01T") != std::string::npos);
}
