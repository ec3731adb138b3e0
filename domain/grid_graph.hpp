#pragma once
/// The search graph: a regular grid over a rectangle, generated implicitly.

#include "geometry.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace meander {

using VertexId = std::uint32_t;
constexpr VertexId kNoVertex = 0xffffffffu;

/// A regular grid of vertices (x_min + i h, y_min + j h), i in [0, nx), j in [0, ny), with 8, 16
/// or 32 neighbours per vertex. Edges are never stored: neighbour k of vertex (i, j) is
/// (i + dx_k, j + dy_k). A vertex costs one bit of land mask per cell and nothing else, so a
/// 1000 x 1000 grid takes about 125 kB here (searches add their own per-vertex labels).
///
/// Land: the grid's (nx - 1) x (ny - 1) cells can be marked forbidden. An edge that passes
/// through the interior of a forbidden cell is not an edge; an edge that runs along a grid line
/// is forbidden only when the cells on both sides of it are (so a route may follow a coast).
/// Every neighbour offset is a primitive lattice vector, so no edge passes through a vertex.
///
/// Thread-safety: immutable after the land mask is set; const members are safe concurrently.
class GridGraph {
 public:
  struct Offset {
    int dx;
    int dy;
    double length;     ///< in grid-spacing units
    double angle_rad;  ///< direction, counter-clockwise from +x
  };

  /// Throws std::invalid_argument for an invalid domain, a non-positive spacing, a grid with
  /// fewer than 2 vertices per axis or more than 2^31 vertices, or connectivity not 8, 16 or 32.
  /// nx = floor((x_max - x_min) / spacing + 1e-9) + 1 (likewise ny): the grid starts at the
  /// domain's lower-left corner and never leaves the domain.
  GridGraph(const Rect& domain, double spacing, int connectivity);

  std::uint32_t nx() const noexcept { return nx_; }
  std::uint32_t ny() const noexcept { return ny_; }
  std::uint32_t vertex_count() const noexcept { return nx_ * ny_; }
  double spacing() const noexcept { return h_; }
  int connectivity() const noexcept { return static_cast<int>(offsets_.size()); }
  const Rect& domain() const noexcept { return domain_; }
  const std::vector<Offset>& offsets() const noexcept { return offsets_; }

  VertexId id(std::uint32_t i, std::uint32_t j) const noexcept { return j * nx_ + i; }
  std::uint32_t col(VertexId v) const noexcept { return v % nx_; }
  std::uint32_t row(VertexId v) const noexcept { return v / nx_; }
  Vec2 position(VertexId v) const noexcept {
    return {domain_.x_min + col(v) * h_, domain_.y_min + row(v) * h_};
  }

  /// The vertex nearest to p, or nullopt when p is outside the domain or not finite.
  std::optional<VertexId> nearest_vertex(const Vec2& p) const noexcept;

  /// Neighbour k of v, or kNoVertex when it would lie off the grid or the edge is forbidden.
  VertexId neighbour(VertexId v, int k) const noexcept;

  /// Marks every cell whose centre satisfies `is_land(centre)` as forbidden.
  template <class Pred>
  void mark_land(Pred is_land) {
    for (std::uint32_t j = 0; j + 1 < ny_; ++j)
      for (std::uint32_t i = 0; i + 1 < nx_; ++i) {
        const Vec2 c{domain_.x_min + (i + 0.5) * h_, domain_.y_min + (j + 0.5) * h_};
        if (is_land(c)) set_land_cell(i, j, true);
      }
  }
  void set_land_cell(std::uint32_t ci, std::uint32_t cj, bool land);
  bool land_cell(std::int64_t ci, std::int64_t cj) const noexcept;
  bool has_land() const noexcept { return land_count_ > 0; }
  /// True when every cell around v is land: no edge can touch v.
  bool vertex_in_land(VertexId v) const noexcept;

  /// Exact clearance of an arbitrary straight segment a -> b (planning frame) against the land
  /// cells, by the rule the grid's own edges follow: false when the open segment enters the
  /// interior of a land cell, or runs along a grid line with land (or the domain's outside) on
  /// both sides; touching a land cell's corner or edge is clear. For a grid edge it answers
  /// exactly what neighbour() does. False when a or b lies outside the domain or is not
  /// finite. Used for the start and goal connectors, which are not grid edges.
  bool segment_clear(const Vec2& a, const Vec2& b) const noexcept;

  /// The grid vertices within `radius` (planning units, inclusive) of p, nearest first (ties:
  /// lower id first); empty when p is outside the domain or not finite.
  std::vector<VertexId> vertices_near(const Vec2& p, double radius) const;

 private:
  struct CellRef {
    int cx, cy;
  };
  bool edge_blocked(std::uint32_t i, std::uint32_t j, int k) const noexcept;

  Rect domain_;
  double h_;
  std::uint32_t nx_, ny_;
  std::vector<Offset> offsets_;
  // cells crossed by offset k relative to the edge's start vertex; for axis edges the two cells
  // beside it (blocked only when both are land)
  std::vector<std::vector<CellRef>> crossed_;
  std::vector<bool> axis_;
  std::vector<std::uint64_t> land_;  // bitset over cells
  std::uint64_t land_count_ = 0;
};

}  // namespace meander
