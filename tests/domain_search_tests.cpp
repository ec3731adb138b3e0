#include "domain/fields.hpp"
#include "domain/paper_problem.hpp"
#include "domain/search.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace meander;

namespace {

/// The paper's problem on a coarse grid (21 x 17 vertices, spacing 0.5) from SP1.
PlanningProblem small_jet_problem(Algorithm a, double variance = 0.0) {
  return paper_problem(a, paper_starts()[0].position, variance, 0.5);
}

/// Brute-force time-dependent Dijkstra, written independently of Search: no heap, no pruning,
/// the unvisited vertex of least d+ is found by a linear scan and every edge out of it is
/// costed with the same ufunc. Returns the label of every vertex.
std::vector<Interval> brute_force_dijkstra(const PlanningProblem& p, bool robust) {
  const GridGraph& g = *p.graph;
  const EdgeCostModel m(*p.field, p.vehicle_speed, p.cost, p.robust);
  const UncertaintyModel um = robust ? p.uncertainty : UncertaintyModel();
  std::vector<Interval> d(g.vertex_count());
  std::vector<bool> done(g.vertex_count(), false);
  d[*g.nearest_vertex(p.start)] = {p.depart_time, p.depart_time};
  for (;;) {
    VertexId u = kNoVertex;
    for (VertexId v = 0; v < g.vertex_count(); ++v)
      if (!done[v] && d[v].finite() && (u == kNoVertex || d[v].hi < d[u].hi)) u = v;
    if (u == kNoVertex) return d;
    done[u] = true;
    for (int k = 0; k < g.connectivity(); ++k) {
      const VertexId v = g.neighbour(u, k);
      if (v == kNoVertex || done[v]) continue;
      CostCounters c;
      const Interval a = m.robust_arrival(g.position(u), g.position(v), d[u], um, c);
      if (a.hi < d[v].hi) d[v] = a;
    }
  }
}

/// Label-correcting earliest arrival without waiting (time-dependent Bellman-Ford): relaxes
/// every edge until nothing changes. In a FIFO network it equals Dijkstra; where edges are
/// passable only at some times it can be earlier, which no Dijkstra-type search can see.
std::vector<Interval> label_correcting(const PlanningProblem& p) {
  const GridGraph& g = *p.graph;
  const EdgeCostModel m(*p.field, p.vehicle_speed, p.cost, p.robust);
  std::vector<Interval> d(g.vertex_count());
  d[*g.nearest_vertex(p.start)] = {p.depart_time, p.depart_time};
  for (bool changed = true; changed;) {
    changed = false;
    for (VertexId u = 0; u < g.vertex_count(); ++u) {
      if (!d[u].finite()) continue;
      for (int k = 0; k < g.connectivity(); ++k) {
        const VertexId v = g.neighbour(u, k);
        if (v == kNoVertex) continue;
        CostCounters c;
        const Interval a = m.robust_arrival(g.position(u), g.position(v), d[u], UncertaintyModel(), c);
        if (a.hi < d[v].hi - 1e-12) {
          d[v] = a;
          changed = true;
        }
      }
    }
  }
  return d;
}

bool same_result(const SearchResult& a, const SearchResult& b) {
  if (a.status != b.status || a.path.size() != b.path.size()) return false;
  for (std::size_t i = 0; i < a.path.size(); ++i)
    if (a.path[i].vertex != b.path[i].vertex || a.path[i].arrival.lo != b.path[i].arrival.lo ||
        a.path[i].arrival.hi != b.path[i].arrival.hi)
      return false;
  return a.counters.cfc == b.counters.cfc && a.counters.cmc == b.counters.cmc &&
         a.counters.rcfc == b.counters.rcfc && a.counters.expanded == b.counters.expanded;
}

}  // namespace

TEST_CASE("algorithm names round-trip and traits follow Tables I and II", "[search]") {
  for (Algorithm a : all_algorithms()) CHECK(parse_algorithm(name(a)) == a);
  CHECK(parse_algorithm("rza*tve") == Algorithm::rzastar_tve);
  CHECK(parse_algorithm("zastar_tve") == Algorithm::zastar_tve);
  CHECK_FALSE(parse_algorithm("dijkstra").has_value());
  CHECK_FALSE(traits(Algorithm::tve).stop_at_goal);
  CHECK_FALSE(traits(Algorithm::rtve).stop_at_goal);
  CHECK(traits(Algorithm::rzastar_tve).robust);
  CHECK(traits(Algorithm::rzastar_tve).astar);
  CHECK(traits(Algorithm::rzastar_tve).zermelo);
}

TEST_CASE("TVE equals a brute-force time-dependent Dijkstra at every vertex", "[search]") {
  const PlanningProblem p = small_jet_problem(Algorithm::tve);
  Search s(p);
  REQUIRE(s.step(0) == SearchStatus::found);
  const auto ref = brute_force_dijkstra(p, false);
  int reached = 0;
  for (VertexId v = 0; v < p.graph->vertex_count(); ++v) {
    CHECK(s.label(v).finite() == ref[v].finite());
    if (!ref[v].finite()) continue;
    ++reached;
    CHECK(s.label(v).hi == Approx(ref[v].hi).epsilon(1e-12));
  }
  CHECK(reached > 250);
}

TEST_CASE("no search arrives earlier than the label-correcting optimum", "[search]") {
  const PlanningProblem p = small_jet_problem(Algorithm::tve);
  Search s(p);
  REQUIRE(s.step(0) == SearchStatus::found);
  const auto lc = label_correcting(p);
  for (VertexId v = 0; v < p.graph->vertex_count(); ++v) {
    if (s.label(v).finite()) REQUIRE(lc[v].finite());
    if (s.label(v).finite()) CHECK(s.label(v).hi >= lc[v].hi - 1e-12);
  }
}

TEST_CASE("RTVE's worst-case arrival equals a brute-force robust Dijkstra", "[search][robust]") {
  const PlanningProblem p = small_jet_problem(Algorithm::rtve, 0.05);
  Search s(p);
  REQUIRE(s.step(0) == SearchStatus::found);
  const auto ref = brute_force_dijkstra(p, true);
  for (VertexId v = 0; v < p.graph->vertex_count(); ++v) {
    REQUIRE(s.label(v).finite() == ref[v].finite());
    if (ref[v].finite()) CHECK(s.label(v).hi == Approx(ref[v].hi).epsilon(1e-12));
  }
}

TEST_CASE("every search variant agrees with the brute force on small grids", "[search]") {
  for (double variance : {0.0, 0.05}) {
    const auto ref = brute_force_dijkstra(small_jet_problem(Algorithm::tve, variance), variance > 0);
    for (Algorithm a : all_algorithms()) {
      const bool robust = traits(a).robust;
      if (!robust && variance > 0) continue;
      const PlanningProblem p = small_jet_problem(a, variance);
      const auto goal = *p.graph->nearest_vertex(p.goal);
      const auto r_ref = robust ? brute_force_dijkstra(p, true)[goal] : ref[goal];
      const SearchResult r = run_search(p);
      INFO(name(a) << " variance " << variance);
      REQUIRE(r.status == SearchStatus::found);
      if (!traits(a).zermelo) {
        // A* with an admissible heuristic is exact.
        CHECK(r.arrival.hi == Approx(r_ref.hi).epsilon(1e-12));
      } else {
        // The Zermelo cone may prune the optimum; stated tolerance 2 %.
        CHECK(r.arrival.hi >= r_ref.hi - 1e-9);
        CHECK(r.arrival.hi <= r_ref.hi * 1.02);
      }
      CHECK(r.path.front().vertex == *p.graph->nearest_vertex(p.start));
      CHECK(r.path.back().vertex == goal);
    }
  }
}

TEST_CASE("still water: TVE finds the shortest grid path at the vehicle's speed", "[search]") {
  PlanningProblem p = small_jet_problem(Algorithm::tve);
  p.field = std::make_shared<UniformField>(Vec2{0, 0});
  p.graph = std::make_shared<GridGraph>(Rect{0, 4, -2, 2}, 0.25, 16);
  p.start = {0, 0};
  p.goal = {3, 1};  // (12, 4) grid steps of 0.25
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  // With 16 neighbours the shortest lattice path is 4 x (2,1) + 4 x (1,0).
  const double h = 0.25;
  CHECK(r.arrival.hi == Approx((4 * std::sqrt(5.0) + 4) * h / 0.5).epsilon(1e-12));
  p.graph = std::make_shared<GridGraph>(Rect{0, 4, -2, 2}, 0.25, 32);
  CHECK(run_search(p).arrival.hi == Approx(std::hypot(3.0, 1.0) / 0.5).epsilon(1e-12));
}

TEST_CASE("robust searches reduce to their nominal forms at zero variance", "[search][robust]") {
  const std::pair<Algorithm, Algorithm> pairs[] = {{Algorithm::tve, Algorithm::rtve},
                                                  {Algorithm::astar_tve, Algorithm::rastar_tve},
                                                  {Algorithm::ztve, Algorithm::rztve},
                                                  {Algorithm::zastar_tve, Algorithm::rzastar_tve}};
  for (auto [n, r] : pairs) {
    INFO(name(n));
    CHECK(same_result(run_search(small_jet_problem(n)), run_search(small_jet_problem(r, 0.0))));
  }
}

TEST_CASE("the robust interval contains the nominal arrival along the route", "[search][robust]") {
  for (Algorithm a : {Algorithm::rtve, Algorithm::rzastar_tve}) {
    const PlanningProblem p = paper_problem(a, {1, 1}, 0.05);
    const SearchResult r = run_search(p);
    REQUIRE(r.status == SearchStatus::found);
    const EdgeCostModel m(*p.field, p.vehicle_speed);
    double t = p.depart_time;
    CostCounters c;
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      t += m.travel_time(r.path[i - 1].position, r.path[i].position, t, Perturbation{}, c);
      CHECK(t >= r.path[i].arrival.lo - 1e-9);
      CHECK(t <= r.path[i].arrival.hi + 1e-9);
    }
    CHECK(r.arrival.width() > 0.0);
  }
}

TEST_CASE("waypoint intervals are the robust cost chained along the route", "[search][robust]") {
  const PlanningProblem p = paper_problem(Algorithm::rzastar_tve, {1, -3}, 0.05);
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  const Search s(p);
  Interval d{p.depart_time, p.depart_time};
  CostCounters c;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    d = s.cost_model().robust_arrival(r.path[i - 1].position, r.path[i].position, d,
                                      s.uncertainty(), c);
    CHECK(d.lo == Approx(r.path[i].arrival.lo).epsilon(1e-12));
    CHECK(d.hi == Approx(r.path[i].arrival.hi).epsilon(1e-12));
  }
}

TEST_CASE("the interval widens as the variance grows", "[search][robust]") {
  double prev_width = -1.0, prev_hi = 0.0;
  for (double v : {0.0, 0.025, 0.05, 0.10}) {
    const SearchResult r = run_search(paper_problem(Algorithm::rzastar_tve, {1, 1}, v));
    REQUIRE(r.status == SearchStatus::found);
    CHECK(r.arrival.width() > prev_width);
    CHECK(r.arrival.hi > prev_hi);
    prev_width = r.arrival.width();
    prev_hi = r.arrival.hi;
  }
}

TEST_CASE("RZA*TVE costs far fewer edges than RTVE for the same route", "[search][robust]") {
  const SearchResult full = run_search(paper_problem(Algorithm::rtve, {1, -3}, 0.05));
  const SearchResult fast = run_search(paper_problem(Algorithm::rzastar_tve, {1, -3}, 0.05));
  REQUIRE(full.status == SearchStatus::found);
  REQUIRE(fast.status == SearchStatus::found);
  CHECK(fast.counters.cfc * 6 < full.counters.cfc);
  CHECK(fast.arrival.hi == Approx(full.arrival.hi).epsilon(0.01));
}

TEST_CASE("slicing a search does not change its result", "[search]") {
  for (Algorithm a : all_algorithms()) {
    const PlanningProblem p = small_jet_problem(a, 0.05);
    const SearchResult whole = run_search(p);
    for (std::size_t slice : {1u, 7u, 100u}) {
      INFO(name(a) << " slice " << slice);
      CHECK(same_result(whole, run_search(p, {}, slice)));
    }
  }
}

TEST_CASE("expansions costed out of order give the same result as step()", "[search]") {
  const PlanningProblem p = small_jet_problem(Algorithm::rzastar_tve, 0.05);
  const SearchResult reference = run_search(p);
  Search s(p);
  Expansion x;
  std::vector<EdgeCost> arr;
  while (s.next_expansion(x)) {
    arr.assign(x.edges.size(), EdgeCost{});
    CostCounters c1, c2;
    const std::size_t mid = x.edges.size() / 2;
    // second half first, as two workers might finish
    cost_expansion(s.cost_model(), s.uncertainty(), x, mid, x.edges.size(), arr.data(), c2);
    cost_expansion(s.cost_model(), s.uncertainty(), x, 0, mid, arr.data(), c1);
    c1 += c2;
    s.complete_expansion(x, arr.data(), c1);
  }
  CHECK(same_result(reference, s.result()));
}

TEST_CASE("peeking at queued expansions changes nothing and predicts the next ones", "[search]") {
  for (Algorithm a : {Algorithm::rtve, Algorithm::rzastar_tve, Algorithm::astar_tve}) {
    const PlanningProblem p = small_jet_problem(a, 0.05);
    const SearchResult reference = run_search(p);
    Search s(p);
    Expansion x;
    std::vector<Expansion> peeked;
    std::vector<EdgeCost> arr;
    std::size_t checked = 0, predicted = 0, reused_edges = 0;
    std::vector<Expansion> window;  // peeked while the previous expansion was open
    while (s.next_expansion(x)) {
      // Costs computed for a peeked expansion of the same vertex and departure are exactly
      // the costs of the real one: every real edge is among the peeked ones.
      for (const Expansion& w : window) {
        if (w.from != x.from) continue;
        ++checked;
        if (!same_inputs(w, x)) break;
        ++predicted;
        for (std::size_t i = 0; i < x.edges.size(); ++i) {
          const auto it = std::find_if(w.edges.begin(), w.edges.end(),
                                       [&](const Expansion::Edge& e) { return e.to == x.edges[i].to; });
          REQUIRE(it != w.edges.end());
          CostCounters c1, c2;
          const EdgeCost want = cost_edge(s.cost_model(), s.uncertainty(), x, i, c1);
          const EdgeCost got = cost_edge(s.cost_model(), s.uncertainty(), w,
                                         static_cast<std::size_t>(it - w.edges.begin()), c2);
          CHECK(got.arrival.lo == want.arrival.lo);
          CHECK(got.arrival.hi == want.arrival.hi);
          CHECK(c1.cfc == c2.cfc);
          ++reused_edges;
        }
        break;
      }
      s.peek_expansions(6, peeked);
      CHECK(peeked.size() <= 6);
      for (const Expansion& w : peeked) CHECK(w.from != x.from);  // the open one is not queued
      window = peeked;
      arr.assign(x.edges.size(), EdgeCost{});
      CostCounters c;
      cost_expansion(s.cost_model(), s.uncertainty(), x, 0, x.edges.size(), arr.data(), c);
      s.complete_expansion(x, arr.data(), c);
    }
    INFO(name(a));
    CHECK(same_result(reference, s.result()));  // counters included: peeking counts nothing
    CHECK(checked > 10);
    CHECK(predicted > checked / 2);
    CHECK(reused_edges > 0);
  }
}

TEST_CASE("a search can be cancelled cooperatively", "[search]") {
  const PlanningProblem p = small_jet_problem(Algorithm::rtve, 0.05);
  int polls = 0;
  const SearchResult r = run_search(p, [&] { return ++polls > 10; }, 3);
  CHECK(r.status == SearchStatus::cancelled);
  CHECK(r.counters.expanded == 10);
  CHECK(r.path.empty());
  Search s(p);
  s.step(5);
  s.cancel_search();
  CHECK(s.status() == SearchStatus::cancelled);
  CHECK(s.step(0) == SearchStatus::cancelled);
}

TEST_CASE("invalid starts and goals are statuses, not exceptions", "[search]") {
  PlanningProblem p = small_jet_problem(Algorithm::zastar_tve);
  p.start = {-1, 0};
  CHECK(run_search(p).status == SearchStatus::invalid_start);
  p.start = {0.5, -1.5};
  p.goal = {3.5, 9};
  CHECK(run_search(p).status == SearchStatus::invalid_goal);
  auto g = std::make_shared<GridGraph>(Rect{0, 4, -2, 2}, 0.25, 16);
  g->mark_land([](const Vec2& c) { return (c - Vec2{3.5, 1.5}).norm() < 0.4; });
  p.graph = g;
  p.goal = {3.5, 1.5};
  const SearchResult r = run_search(p);
  CHECK(r.status == SearchStatus::invalid_goal);
  CHECK(r.message.find("land") != std::string::npos);
  PlanningProblem bad = p;
  bad.field = nullptr;
  CHECK_THROWS_AS(Search(bad), std::invalid_argument);
}

TEST_CASE("a goal walled off by land or by a strong current has no route", "[search]") {
  PlanningProblem p = small_jet_problem(Algorithm::astar_tve);
  auto g = std::make_shared<GridGraph>(Rect{0, 4, -2, 2}, 0.25, 16);
  g->mark_land([](const Vec2& c) { return c.x() > 2.0 && c.x() < 2.5; });
  p.graph = g;
  p.field = std::make_shared<UniformField>(Vec2{0.1, 0.0});
  p.start = {0.5, -1.5};
  p.goal = {3.5, 1.5};
  SearchResult r = run_search(p);
  CHECK(r.status == SearchStatus::no_route);
  CHECK_FALSE(r.message.empty());

  PlanningProblem q = small_jet_problem(Algorithm::tve);
  q.field = std::make_shared<UniformField>(Vec2{-0.8, 0.0});  // head current stronger than V
  r = run_search(q);
  CHECK(r.status == SearchStatus::no_route);
}

TEST_CASE("a route never crosses land", "[search][land]") {
  PlanningProblem p = small_jet_problem(Algorithm::astar_tve);
  const double h = 0.5, y0 = -4.0;
  // An island on the middle of the open-water route.
  const SearchResult open_water = run_search(p);
  REQUIRE(open_water.status == SearchStatus::found);
  const Vec2 island = open_water.path[open_water.path.size() / 2].position;
  auto g = std::make_shared<GridGraph>(Rect{0, 10, -4, 4}, h, 16);
  g->mark_land([&](const Vec2& c) { return (c - island).norm() < 0.6; });
  REQUIRE(g->has_land());
  p.graph = g;
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  CHECK(r.arrival.hi > open_water.arrival.hi);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const Vec2 a = r.path[i - 1].position, b = r.path[i].position;
    for (double f = 0.01; f < 1.0; f += 0.01) {
      const Vec2 q = a + f * (b - a);
      const double gx = q.x() / h, gy = (q.y() - y0) / h;
      const bool on_line = std::abs(gx - std::round(gx)) < 1e-9 || std::abs(gy - std::round(gy)) < 1e-9;
      if (!on_line)
        CHECK_FALSE(g->land_cell(static_cast<std::int64_t>(std::floor(gx)),
                                 static_cast<std::int64_t>(std::floor(gy))));
    }
  }
}

TEST_CASE("the track-keeping heading cancels the cross current", "[search]") {
  const auto h = track_keeping_heading({1, 0}, {0, 0.3}, 0.5);
  REQUIRE(h.has_value());
  CHECK(std::sin(*h) * 0.5 == Approx(-0.3));
  CHECK_FALSE(track_keeping_heading({1, 0}, {0, 0.5}, 0.5).has_value());
  // In a steady uniform current the heading does not turn.
  CHECK(zermelo_heading_rate(0.7, FlowGradient{}) == 0.0);
}

TEST_CASE("a route records the dive profile of every leg", "[search][profiles]") {
  // Surface layer sets east, deep layer sets west: the route east uses the surface, back west
  // the deep band.
  PlanningProblem p = small_jet_problem(Algorithm::astar_tve);
  p.dive_profiles = {std::make_shared<UniformField>(Vec2{0.2, 0}),
                     std::make_shared<UniformField>(Vec2{-0.2, 0})};
  p.start = {1, 0};
  p.goal = {9, 0};
  SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  CHECK(r.path.front().profile == -1);
  for (std::size_t i = 1; i < r.path.size(); ++i) CHECK(r.path[i].profile == 0);
  CHECK(r.arrival.hi == Approx(8.0 / 0.7));
  std::swap(p.start, p.goal);
  r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  for (std::size_t i = 1; i < r.path.size(); ++i) CHECK(r.path[i].profile == 1);
  p.dive_profiles.push_back(nullptr);
  CHECK_THROWS_AS(Search(p), std::invalid_argument);
}
