#include "domain/grid_graph.hpp"

#include <catch2/catch.hpp>

#include <numeric>
#include <set>

using namespace meander;

namespace {
int count_neighbours(const GridGraph& g, VertexId v) {
  int n = 0;
  for (int k = 0; k < g.connectivity(); ++k) n += g.neighbour(v, k) != kNoVertex;
  return n;
}
}  // namespace

TEST_CASE("the grid covers the domain from its lower-left corner", "[graph]") {
  const GridGraph g(Rect{0, 10, -4, 4}, 0.1, 16);
  CHECK(g.nx() == 101);
  CHECK(g.ny() == 81);
  CHECK(g.vertex_count() == 101u * 81u);
  const VertexId v = *g.nearest_vertex({1.0, -3.0});
  CHECK(g.position(v).x() == Approx(1.0));
  CHECK(g.position(v).y() == Approx(-3.0));
  CHECK_FALSE(g.nearest_vertex({10.5, 0}).has_value());
  CHECK_FALSE(g.nearest_vertex({std::nan(""), 0}).has_value());
}

TEST_CASE("an interior vertex has 8, 16 or 32 distinct primitive neighbours", "[graph]") {
  for (int conn : {8, 16, 32}) {
    const GridGraph g(Rect{0, 10, 0, 10}, 1.0, conn);
    const VertexId v = g.id(5, 5);
    CHECK(count_neighbours(g, v) == conn);
    std::set<std::pair<int, int>> seen;
    for (const auto& o : g.offsets()) {
      CHECK(std::gcd(std::abs(o.dx), std::abs(o.dy)) == 1);
      seen.insert({o.dx, o.dy});
    }
    CHECK(seen.size() == std::size_t(conn));
    CHECK(count_neighbours(g, g.id(0, 0)) < conn);
  }
  CHECK_THROWS_AS(GridGraph(Rect{0, 1, 0, 1}, 0.1, 12), std::invalid_argument);
  CHECK_THROWS_AS(GridGraph(Rect{0, 1, 0, 1}, 2.0, 8), std::invalid_argument);
  CHECK_THROWS_AS(GridGraph(Rect{0, 1, 0, 1}, 0.0, 8), std::invalid_argument);
}

TEST_CASE("a 1000 x 1000 grid is implicit and cheap", "[graph]") {
  const GridGraph g(Rect{0, 999, 0, 999}, 1.0, 32);
  CHECK(g.vertex_count() == 1000000u);
  CHECK(count_neighbours(g, g.id(500, 500)) == 32);
  CHECK(g.neighbour(g.id(500, 500), 0) != kNoVertex);
}

TEST_CASE("no edge crosses a land cell", "[graph][land]") {
  GridGraph g(Rect{0, 4, 0, 4}, 1.0, 16);
  g.set_land_cell(1, 1, true);  // the square [1,2] x [1,2]
  CHECK(g.has_land());
  auto edge = [&](int i, int j, int dx, int dy) {
    for (int k = 0; k < g.connectivity(); ++k)
      if (g.offsets()[k].dx == dx && g.offsets()[k].dy == dy) return g.neighbour(g.id(i, j), k);
    return kNoVertex;
  };
  CHECK(edge(1, 1, 1, 1) == kNoVertex);   // diagonal through the cell
  CHECK(edge(2, 1, -1, 1) == kNoVertex);  // the other diagonal
  CHECK(edge(0, 1, 2, 1) == kNoVertex);   // knight's move through the cell
  CHECK(edge(1, 1, 1, 0) != kNoVertex);   // along the coast: water on the other side
  CHECK(edge(0, 0, 1, 1) != kNoVertex);   // diagonal of a water cell touching the corner
  g.set_land_cell(1, 0, true);
  CHECK(edge(1, 1, 1, 0) == kNoVertex);   // between two land cells
  CHECK_FALSE(g.vertex_in_land(g.id(1, 1)));
  g.set_land_cell(0, 0, true);
  g.set_land_cell(0, 1, true);
  CHECK(g.vertex_in_land(g.id(1, 1)));
  CHECK(count_neighbours(g, g.id(1, 1)) == 0);
}

TEST_CASE("land can be marked from a predicate on cell centres", "[graph][land]") {
  GridGraph g(Rect{0, 10, 0, 10}, 0.5, 8);
  g.mark_land([](const Vec2& c) { return c.x() > 5.0; });
  CHECK(g.land_cell(10, 3));
  CHECK_FALSE(g.land_cell(9, 3));
  CHECK(g.vertex_in_land(*g.nearest_vertex({8, 5})));
  CHECK_FALSE(g.vertex_in_land(*g.nearest_vertex({5, 5})));
}
