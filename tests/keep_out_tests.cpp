// The keep-out predicate (domain/keep_out.hpp): exact unit cases, and a property test against a
// dense-sampling reference with its own point-in-polygon and distance.
#include "domain/keep_out.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using meander::ClosedWindow;
using meander::KeepOutPolygon;
using meander::KeepOutSet;
using meander::KeepOutZone;
using meander::Vec2;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

KeepOutZone zone(const std::string& name, std::vector<Vec2> outer, double buffer = 0.0,
                 std::vector<std::vector<Vec2>> holes = {}, std::vector<ClosedWindow> closed = {}) {
  KeepOutZone z;
  z.name = name;
  z.polygons.push_back(KeepOutPolygon{std::move(outer), std::move(holes)});
  z.buffer = buffer;
  z.closed = std::move(closed);
  return z;
}

std::vector<Vec2> square(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

bool open(const KeepOutSet& s, Vec2 a, Vec2 b, double t0 = 0.0, double t1 = 0.0) {
  return s.segment_open(a, b, t0, t1);
}

// ---- the reference: its own even-odd point-in-polygon and point-to-polygon distance -------

double ref_point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

std::vector<std::pair<Vec2, Vec2>> ref_edges(const KeepOutPolygon& poly) {
  std::vector<std::pair<Vec2, Vec2>> out;
  auto ring = [&](const std::vector<Vec2>& r) {
    for (std::size_t k = 0; k < r.size(); ++k) out.emplace_back(r[k], r[(k + 1) % r.size()]);
  };
  ring(poly.outer);
  for (const auto& h : poly.holes) ring(h);
  return out;
}

double ref_boundary_distance(const KeepOutPolygon& poly, const Vec2& p) {
  double d = kInf;
  for (const auto& [a, b] : ref_edges(poly)) d = std::min(d, ref_point_segment(p, a, b));
  return d;
}

bool ref_even_odd(const KeepOutPolygon& poly, const Vec2& p) {
  bool in = false;
  for (const auto& [a, b] : ref_edges(poly)) {
    if ((a.y() <= p.y() && b.y() > p.y()) || (b.y() <= p.y() && a.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

/// Strictly inside (off the boundary by more than `tol`).
bool ref_strictly_inside(const KeepOutPolygon& poly, const Vec2& p, double tol = 1e-12) {
  return ref_boundary_distance(poly, p) > tol && ref_even_odd(poly, p);
}

/// Distance from p to the closed polygon area.
double ref_area_distance(const KeepOutPolygon& poly, const Vec2& p) {
  const double d = ref_boundary_distance(poly, p);
  return ref_even_odd(poly, p) ? 0.0 : d;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Exact cases

TEST_CASE("a segment through a keep-out square is blocked, one beside it is open", "[keep_out]") {
  const KeepOutSet s({zone("farm", square(0, 0, 2, 2))});
  CHECK_FALSE(open(s, {-1, 1}, {3, 1}));
  CHECK(open(s, {-1, 3}, {3, 3}));
  CHECK_FALSE(open(s, {0.5, 0.5}, {1.5, 1.5}));  // wholly inside
  const auto hit = s.first_blocking({-1, 1}, {3, 1}, 0, 0);
  REQUIRE(hit);
  CHECK(s.zones()[hit.zone].name == "farm");
  CHECK(hit.witness.x() > 0.0);
  CHECK(hit.witness.x() < 2.0);
  CHECK(hit.witness.y() == 1.0);
}

TEST_CASE("touching a zone's boundary is not entering it", "[keep_out]") {
  const KeepOutSet s({zone("farm", square(0, 0, 2, 2))});
  CHECK(open(s, {-1, 1}, {1, 3}));       // grazes the vertex (0, 2)
  CHECK(open(s, {-1, 0}, {3, 0}));       // runs along the bottom edge and beyond
  CHECK(open(s, {0, 0}, {2, 0}));        // exactly the bottom edge
  CHECK(open(s, {1, -1}, {1, 0}));       // ends on the bottom edge
  CHECK(open(s, {2, 2}, {3, 5}));        // starts on a corner, leaves outward
  CHECK(open(s, {0, 2}, {2, 2}));        // along the top edge
  CHECK(open(s, {-1, -1}, {0, 0}));      // ends at a corner from outside
  CHECK_FALSE(open(s, {1, -1}, {1, 0.001}));   // 1 mm past the edge
  CHECK_FALSE(open(s, {-1, -1}, {0.001, 0.001}));  // past the corner
  CHECK_FALSE(open(s, {0, 0}, {2, 2}));  // corner to corner: the diagonal is inside
  CHECK_FALSE(open(s, {0, 1}, {2, 1}));  // edge to edge through the interior
}

TEST_CASE("a corner cut between would-be samples is found", "[keep_out]") {
  // y = x + 1.99 cuts the corner (0, 2) of the square over x in (0, 0.01): a piece 0.014 long,
  // at most 0.005 deep, on a segment 2.1 long.
  const KeepOutSet s({zone("farm", square(0, 0, 2, 2))});
  const Vec2 a{-1, 0.99}, b{0.5, 2.49};
  CHECK_FALSE(open(s, a, b));
  // 50 evenly spaced samples (0.042 apart) all miss it: sampling would not have found it.
  const KeepOutPolygon sq{square(0, 0, 2, 2), {}};
  int inside = 0;
  for (int k = 0; k <= 50; ++k) inside += ref_strictly_inside(sq, a + (b - a) * (k / 50.0));
  CHECK(inside == 0);
  // Parallel to it, just off the corner: open.
  CHECK(open(s, {-1, 1.0}, {0.5, 2.5}));  // y = x + 2 touches the corner only
}

TEST_CASE("a buffer blocks at less than its distance, not at exactly it", "[keep_out]") {
  const KeepOutSet s({zone("lane", square(0, 0, 2, 2), 1.0)});
  CHECK(open(s, {-5, 3}, {5, 3}));              // exactly 1 above the top edge
  CHECK_FALSE(open(s, {-5, 2.999}, {5, 2.999}));
  CHECK(open(s, {3, -5}, {3, 5}));              // exactly 1 right of the east edge
  CHECK_FALSE(open(s, {2.9990, -5}, {2.9990, 5}));
  CHECK(open(s, {2.75, 2.75}, {4, 4}));        // 0.75 sqrt 2 = 1.06 from the corner
  CHECK_FALSE(open(s, {2.5, 2.5}, {4, 4}));    // 0.71 from the corner
  CHECK_FALSE(open(s, {0, 0}, {2, 2}));
  // The witness is a point of the segment within the buffer.
  const auto hit = s.first_blocking({-5, 2.5}, {5, 2.5}, 0, 0);
  REQUIRE(hit);
  CHECK(hit.witness.y() == 2.5);
  CHECK(hit.witness.x() >= 0.0);
  CHECK(hit.witness.x() <= 2.0);
}

TEST_CASE("holes are open water, their edges boundary", "[keep_out]") {
  const KeepOutSet s({zone("ring", square(0, 0, 10, 10), 0.0, {square(4, 4, 6, 6)})});
  CHECK(open(s, {4.5, 4.5}, {5.5, 5.5}));   // inside the hole
  CHECK(open(s, {4, 4}, {6, 4}));           // along the hole's edge
  CHECK(open(s, {5, 5}, {5, 4}));           // from the hole to its edge
  CHECK(open(s, {4, 4}, {6, 6}));           // the hole's diagonal, corner to corner
  CHECK_FALSE(open(s, {5, 5}, {5, 8}));     // out of the hole into the zone
  CHECK_FALSE(open(s, {5, 5}, {5, 12}));    // right across
  CHECK(s.zone_at({5, 5}, 0) == -1);
  CHECK(s.zone_at({2, 2}, 0) == 0);
  CHECK(s.zone_at({0, 5}, 0) == -1);        // on the outer boundary
  // With a buffer the hole shrinks: its centre is 1 from the hole's edges.
  const KeepOutSet b({zone("ring", square(0, 0, 10, 10), 1.0, {square(4, 4, 6, 6)})});
  CHECK(open(b, {5, 5}, {5, 5}));
  CHECK(b.zone_at({5, 5}, 0) == -1);
  CHECK(b.zone_at({5, 4.9}, 0) == 0);
}

TEST_CASE("time windows close a zone only when they meet the traversal", "[keep_out]") {
  const KeepOutSet s({zone("exercise", square(0, 0, 2, 2), 0.0, {}, {{100, 200}, {500, 600}})});
  REQUIRE(s.has_timed_zones());
  const Vec2 a{-1, 1}, b{3, 1};
  CHECK(open(s, a, b, 0, 50));        // before
  CHECK(open(s, a, b, 0, 99.9));
  CHECK_FALSE(open(s, a, b, 50, 100));  // arrives as it closes
  CHECK_FALSE(open(s, a, b, 150, 160));
  CHECK_FALSE(open(s, a, b, 0, 1000));  // spans both windows
  CHECK(open(s, a, b, 200, 300));     // it reopened at 200
  CHECK(open(s, a, b, 300, 499));
  CHECK_FALSE(open(s, a, b, 599, 700));
  CHECK(s.zone_at({1, 1}, 199) == 0);
  CHECK(s.zone_at({1, 1}, 200) == -1);
  // The static part ignores timed zones; the timed part only looks at them.
  CHECK(s.open_of_permanent_zones(a, b));
  CHECK_FALSE(s.open_of_timed_zones(a, b, 150, 150));
  const KeepOutSet always({zone("farm", square(0, 0, 2, 2))});
  CHECK_FALSE(always.has_timed_zones());
  CHECK_FALSE(always.open_of_permanent_zones(a, b));
  CHECK(always.open_of_timed_zones(a, b, 0, 1));
}

TEST_CASE("the first blocking zone is named", "[keep_out]") {
  const KeepOutSet s({zone("north", square(0, 4, 2, 6)), zone("south", square(0, 0, 2, 2)),
                      zone("later", square(0, -4, 2, -2), 0.0, {}, {{1000, 2000}})});
  CHECK(s.zones()[s.first_blocking({1, -1}, {1, 5}, 0, 0).zone].name == "north");
  CHECK(s.zones()[s.first_blocking({1, -1}, {1, 1}, 0, 0).zone].name == "south");
  CHECK_FALSE(s.first_blocking({1, -3}, {1, -1}, 0, 10));
  CHECK(s.zones()[s.first_blocking({1, -3}, {1, -1}, 0, 1500).zone].name == "later");
}

TEST_CASE("multipolygons, non-convex rings and many edges", "[keep_out]") {
  // A U open to the north: x [0, 3], y [0, 3], the slot x (1, 2), y (1, 3] is water.
  const std::vector<Vec2> u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  KeepOutZone z = zone("u", u);
  z.polygons.push_back(KeepOutPolygon{square(10, 0, 11, 1), {}});
  const KeepOutSet s({z});
  CHECK(open(s, {1.5, 3.5}, {1.5, 1}));       // down the slot to its floor
  CHECK(open(s, {1, 3}, {2, 3}));             // across the slot's mouth, vertex to vertex
  CHECK(open(s, {1, 1}, {2, 1}));             // along the slot's floor
  CHECK(open(s, {1, 2}, {2, 2}));             // across the slot between its walls
  CHECK_FALSE(open(s, {0.5, 2}, {2.5, 2}));   // through both arms
  CHECK_FALSE(open(s, {10.5, -1}, {10.5, 0.5}));  // the second polygon
  CHECK(open(s, {4, -1}, {9, 2}));

  // A 2000-gon circle of radius 10 (the bucket index is in use).
  std::vector<Vec2> circle;
  for (int k = 0; k < 2000; ++k)
    circle.emplace_back(10 * std::cos(2 * meander::kPi * k / 2000), 10 * std::sin(2 * meander::kPi * k / 2000));
  const KeepOutSet c({zone("circle", circle)});
  CHECK_FALSE(open(c, {-20, 0.3}, {20, 0.3}));
  CHECK_FALSE(open(c, {0, 0}, {0.1, 0.1}));
  CHECK(open(c, {-20, 10.01}, {20, 10.01}));
  CHECK(open(c, {11, -20}, {11, 20}));
  CHECK_FALSE(open(c, {9.99, -1}, {9.99, 1}));  // inside the chord near (10, 0)
}

TEST_CASE("invalid zones are rejected naming the zone", "[keep_out]") {
  auto what = [](std::vector<KeepOutZone> zs) {
    try {
      KeepOutSet s(std::move(zs));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(what({zone("tiny", {{0, 0}, {1, 0}, {0, 0}})}),
             Catch::Contains("'tiny'") && Catch::Contains("fewer than 3 points"));
  CHECK_THAT(what({zone("nan", {{0, 0}, {1, std::nan("")}, {0, 1}})}),
             Catch::Contains("'nan'") && Catch::Contains("non-finite"));
  CHECK_THAT(what({zone("neg", square(0, 0, 1, 1), -1.0)}),
             Catch::Contains("'neg'") && Catch::Contains("buffer"));
  CHECK_THAT(what({zone("win", square(0, 0, 1, 1), 0.0, {}, {{5, 5}})}),
             Catch::Contains("'win'") && Catch::Contains("from < to"));
  CHECK_THAT(what({zone("hole", square(0, 0, 4, 4), 0.0, {{{1, 1}, {2, 1}}})}),
             Catch::Contains("'hole'") && Catch::Contains("hole 0"));
  KeepOutZone none;
  none.name = "empty";
  CHECK_THAT(what({none}), Catch::Contains("'empty'") && Catch::Contains("no polygon"));
  // A closing point equal to the first is dropped; a square written closed is fine.
  auto closed_ring = square(0, 0, 1, 1);
  closed_ring.push_back(closed_ring.front());
  CHECK(what({zone("closed", closed_ring)}) == "no error");
}

// ---------------------------------------------------------------------------------------------
// Property: the predicate against dense sampling

TEST_CASE("the predicate agrees with dense sampling on random polygons and segments",
          "[keep_out][property]") {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int blocked = 0, open_count = 0, sampled_hits = 0, missed_by_sampling = 0, cases = 0;
  for (int poly_i = 0; poly_i < 120; ++poly_i) {
    // A random star-shaped polygon about (5, 5), sometimes on an integer lattice (exact
    // touches and collinear edges), sometimes with a hole, sometimes with a buffer.
    const bool lattice = poly_i % 3 == 0;
    const int n = 3 + static_cast<int>(U(rng) * 30);
    std::vector<Vec2> outer;
    for (int k = 0; k < n; ++k) {
      const double ang = 2 * meander::kPi * (k + 0.8 * U(rng)) / n;
      const double r = 1.0 + 3.0 * U(rng);
      Vec2 p(5 + r * std::cos(ang), 5 + r * std::sin(ang));
      if (lattice) p = Vec2(std::round(p.x()), std::round(p.y()));
      outer.push_back(p);
    }
    std::vector<std::vector<Vec2>> holes;
    if (poly_i % 4 == 1) holes.push_back({{4.6, 4.6}, {5.4, 4.6}, {5.4, 5.4}, {4.6, 5.4}});
    const double buffer = poly_i % 5 == 2 ? 0.3 * U(rng) : poly_i % 5 == 4 ? 1.0 : 0.0;
    KeepOutZone z = zone("p" + std::to_string(poly_i), outer, buffer, holes);
    KeepOutSet set;
    try {
      set = KeepOutSet({z});
    } catch (const std::invalid_argument&) {
      continue;  // a lattice ring rounded to fewer than 3 points
    }
    const KeepOutPolygon& poly = set.zones()[0].polygons[0];
    for (int s = 0; s < 100; ++s) {
      Vec2 a, b;
      const int kind = s % 4;
      auto rnd = [&] { return Vec2(10 * U(rng), 10 * U(rng)); };
      auto vertex = [&] {
        const auto m = poly.outer.size();
        return poly.outer[static_cast<std::size_t>(U(rng) * static_cast<double>(m)) % m];
      };
      if (kind == 0) {
        a = rnd();
        b = rnd();
      } else if (kind == 1) {  // vertex to vertex (chords, edges, diagonals)
        a = vertex();
        b = vertex();
      } else if (kind == 2) {  // through a vertex, or shifted off it by up to 1e-4
        const Vec2 d = rnd() - Vec2(5, 5);
        const Vec2 v = vertex() + (s % 8 == 2 ? Vec2(0, 0) : Vec2(-d.y(), d.x()).normalized() *
                                                                 (2e-4 * (U(rng) - 0.5)));
        a = v - d * U(rng);
        b = v + d * U(rng);
      } else {  // short segments near the boundary
        a = vertex() + Vec2(U(rng) - 0.5, U(rng) - 0.5) * 0.4;
        b = a + Vec2(U(rng) - 0.5, U(rng) - 0.5) * 0.6;
      }
      if (lattice && kind == 0) {
        a = Vec2(std::round(a.x()), std::round(a.y()));
        b = Vec2(std::round(b.x()), std::round(b.y()));
      }
      ++cases;
      const auto hit = set.first_blocking(a, b, 0, 0);
      // Dense sampling: 2001 points.
      bool sampled = false;
      for (int k = 0; k <= 2000 && !sampled; ++k) {
        const Vec2 p = a + (b - a) * (k / 2000.0);
        sampled = buffer > 0.0 ? ref_area_distance(poly, p) < buffer - 1e-9
                               : ref_strictly_inside(poly, p, 1e-9);
      }
      INFO("polygon " << poly_i << " buffer " << buffer << " segment (" << a.x() << ", " << a.y()
                      << ") -> (" << b.x() << ", " << b.y() << ")");
      if (sampled) {
        ++sampled_hits;
        CHECK(hit);  // sampling found a point inside: the predicate must block
      }
      if (hit) {
        ++blocked;
        if (!sampled) ++missed_by_sampling;
        // The witness lies on the segment and inside (or within the buffer).
        CHECK(ref_point_segment(hit.witness, a, b) < 1e-9);
        if (buffer > 0.0)
          CHECK(ref_area_distance(poly, hit.witness) < buffer + 1e-9);
        else
          CHECK(ref_strictly_inside(poly, hit.witness, 0.0));
      } else {
        ++open_count;
      }
    }
  }
  INFO(cases << " cases: " << blocked << " blocked, " << open_count << " open, " << sampled_hits
             << " found by sampling, " << missed_by_sampling << " blocked but missed by sampling");
  CHECK(cases > 10000);
  CHECK(blocked > 2000);
  CHECK(open_count > 2000);
  CHECK(missed_by_sampling > 0);  // the cases sampling could not see
}
