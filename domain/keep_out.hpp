#pragma once
/// Keep-out zones (wind farms, shipping lanes, protected areas, exercise areas): polygons in the
/// planning frame, each with an optional buffer and optional time windows during which it is
/// closed, and the exact test that a straight segment stays out of them. Pure: the config
/// layer reads GeoJSON/YAML and maps lon/lat into the planning frame (config/problem_builder).

#include "geometry.hpp"

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace meander {

/// A time window during which a zone is closed: [from, to) in field time units (seconds after
/// the departure in a geographic mission). from < to; either may be infinite.
struct ClosedWindow {
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
};

/// One polygon: an outer ring and its holes, planning-frame points (length units). A ring is
/// implicitly closed (a last point equal to the first is dropped on construction). Inside is
/// the even-odd rule over all rings: for a valid polygon (holes inside the outer ring, rings
/// neither crossing nor sharing edges) that is inside the outer ring and outside every hole.
/// Self-touching or self-crossing rings are accepted and mean what the even-odd rule says.
struct KeepOutPolygon {
  std::vector<Vec2> outer;
  std::vector<std::vector<Vec2>> holes;
};

/// A named keep-out zone.
struct KeepOutZone {
  std::string name;                       ///< for messages and the plot
  std::vector<KeepOutPolygon> polygons;   ///< at least one
  double buffer = 0.0;                    ///< length units, finite, >= 0
  std::vector<ClosedWindow> closed;       ///< empty: always closed

  /// Whether the zone is closed at some time of the closed interval [t0, t1] (t0 <= t1):
  /// always when it has no windows, else when some window [from, to) meets it
  /// (from <= t1 and t0 < to).
  bool closed_during(double t0, double t1) const noexcept;
  /// True when the zone has no time windows (closed at every time).
  bool always_closed() const noexcept { return closed.empty(); }
};

/// What blocks a segment: the zone (index into zones()) and a witness, a point of the segment
/// inside the zone's polygon area (buffer 0) or within less than the buffer of it.
struct KeepOutHit {
  int zone = -1;       ///< -1: nothing blocks
  Vec2 witness{0.0, 0.0};
  explicit operator bool() const noexcept { return zone >= 0; }
};

/// An immutable set of keep-out zones with the exact segment predicate.
///
/// The predicate: a zone blocks the straight segment a -> b when it is closed during the
/// segment's traversal interval [t0, t1] and
/// - buffer 0: the segment enters the interior of one of the zone's polygons. Touching the
///   boundary (grazing a vertex, running along an edge, ending on it) is not entering;
/// - buffer > 0: the segment's distance to the zone's polygon area (closed: boundary
///   included) is less than the buffer. Exactly the buffer away is open.
/// The test is exact, not sampled: the segment is cut at every point where it meets a ring
/// (exact segment-segment intersection) and each piece is classified by point-in-polygon at
/// its midpoint; distances are exact segment-segment distances. Touches within
/// 1e-12 x max(1, the zone's largest coordinate) count as touches (rounding), so a segment
/// said to be open enters no zone deeper than that.
///
/// Cost: one bounding-box test per zone and polygon, then only the ring edges in the
/// horizontal bands (a coarse bucket index per polygon) the segment's box spans.
///
/// Thread-safety: immutable after construction; every const member may be called from many
/// threads at once.
class KeepOutSet {
 public:
  KeepOutSet() = default;
  /// Validates and indexes `zones`. Throws std::invalid_argument naming the zone for: no
  /// polygon, a ring of fewer than 3 points (after dropping a closing duplicate), a non-finite
  /// point, a negative or non-finite buffer, a window with from >= to or NaN.
  explicit KeepOutSet(std::vector<KeepOutZone> zones);

  const std::vector<KeepOutZone>& zones() const noexcept { return zones_; }
  bool empty() const noexcept { return zones_.empty(); }
  /// True when some zone has time windows (so the check depends on times).
  bool has_timed_zones() const noexcept { return has_timed_; }

  /// True when no zone closed during [t0, t1] blocks a -> b.
  bool segment_open(const Vec2& a, const Vec2& b, double t0, double t1) const noexcept {
    return !first_blocking(a, b, t0, t1);
  }
  /// The first zone (in order) closed during [t0, t1] that blocks a -> b, with a witness.
  KeepOutHit first_blocking(const Vec2& a, const Vec2& b, double t0, double t1) const noexcept;
  /// Only the zones without windows (closed at every time): the static part of the test,
  /// which needs no times.
  bool open_of_permanent_zones(const Vec2& a, const Vec2& b) const noexcept;
  /// Only the zones with windows, closed during [t0, t1].
  bool open_of_timed_zones(const Vec2& a, const Vec2& b, double t0, double t1) const noexcept;
  /// The first zone closed at time t that contains p: p strictly inside a polygon (buffer 0)
  /// or less than the buffer from it. -1 when none.
  int zone_at(const Vec2& p, double t) const noexcept;

  /// Whether zone `z` (ignoring its windows) blocks a -> b; a point of a -> b that
  /// proves it in `witness` (when not null) when it does.
  bool zone_blocks(std::size_t z, const Vec2& a, const Vec2& b, Vec2* witness = nullptr) const noexcept;

 private:
  struct Edge {
    Vec2 p, q;
  };
  struct Poly {
    Rect box;                                   // of every ring point
    std::vector<Edge> edges;                    // every ring's edges
    double band_y0 = 0.0, band_h = 1.0;         // horizontal bands of the bucket index
    std::vector<std::vector<std::size_t>> bands;  // edge indices per band
  };
  struct Index {
    Rect box;
    double eps = 0.0;  // touch tolerance (length units)
    std::vector<Poly> polys;
  };
  bool poly_blocks(const Poly& poly, double eps, double buffer, const Vec2& a, const Vec2& b,
                   Vec2* witness) const noexcept;
  /// Even-odd inside test; `strict`: points within eps of an edge are outside, else inside.
  bool inside(const Poly& poly, double eps, const Vec2& p, bool strict) const noexcept;

  std::vector<KeepOutZone> zones_;
  std::vector<Index> index_;
  bool has_timed_ = false;
};

/// Exact Euclidean distance between segments a -> b and p -> q (either may be a point), and on
/// a -> b the point closest to p -> q in `closest` (when not null).
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p, const Vec2& q,
                        Vec2* closest = nullptr) noexcept;

}  // namespace meander
