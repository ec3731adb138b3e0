#include "grid_graph.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace meander {

namespace {

std::vector<std::pair<int, int>> primitive_offsets(int connectivity) {
  // The first quadrant's generators (dx > 0, dy >= 0), mirrored into all four quadrants.
  std::vector<std::pair<int, int>> q;
  q = {{1, 0}, {1, 1}};
  if (connectivity >= 16) q.insert(q.end(), {{2, 1}, {1, 2}});
  if (connectivity >= 32) q.insert(q.end(), {{3, 1}, {3, 2}, {2, 3}, {1, 3}});
  std::vector<std::pair<int, int>> all;
  for (auto [dx, dy] : q) {
    all.push_back({dx, dy});
    all.push_back({-dy, dx});
    all.push_back({-dx, -dy});
    all.push_back({dy, -dx});
  }
  return all;
}

}  // namespace

GridGraph::GridGraph(const Rect& domain, double spacing, int connectivity)
    : domain_(domain), h_(spacing) {
  if (!domain.valid()) throw std::invalid_argument("grid: domain must be finite with positive extent");
  if (!(std::isfinite(spacing) && spacing > 0.0))
    throw std::invalid_argument("grid: spacing must be finite and > 0");
  if (connectivity != 8 && connectivity != 16 && connectivity != 32)
    throw std::invalid_argument("grid: connectivity must be 8, 16 or 32 (got " +
                                std::to_string(connectivity) + ")");
  const double fx = std::floor((domain.x_max - domain.x_min) / spacing + 1e-9) + 1.0;
  const double fy = std::floor((domain.y_max - domain.y_min) / spacing + 1e-9) + 1.0;
  if (fx < 2.0 || fy < 2.0)
    throw std::invalid_argument("grid: spacing leaves fewer than 2 vertices along an axis");
  if (fx * fy > 2147483648.0)
    throw std::invalid_argument("grid: more than 2^31 vertices; use a coarser spacing");
  nx_ = static_cast<std::uint32_t>(fx);
  ny_ = static_cast<std::uint32_t>(fy);

  auto offs = primitive_offsets(connectivity);
  std::sort(offs.begin(), offs.end(), [](auto a, auto b) {
    return std::atan2(a.second, a.first) < std::atan2(b.second, b.first);
  });
  for (auto [dx, dy] : offs) {
    offsets_.push_back({dx, dy, std::hypot(dx, dy), std::atan2(dy, dx)});
    std::vector<CellRef> cells;
    const bool axis = dx == 0 || dy == 0;
    if (axis) {
      // The two cells on either side of the unit edge.
      if (dy == 0) {
        const int cx = dx > 0 ? 0 : -1;
        cells = {{cx, 0}, {cx, -1}};
      } else {
        const int cy = dy > 0 ? 0 : -1;
        cells = {{0, cy}, {-1, cy}};
      }
    } else {
      // Cells whose open interior the open segment (0,0)-(dx,dy) crosses.
      for (int cx = std::min(0, dx); cx < std::max(0, dx); ++cx)
        for (int cy = std::min(0, dy); cy < std::max(0, dy); ++cy) {
          double tx0 = double(cx) / dx, tx1 = double(cx + 1) / dx;
          double ty0 = double(cy) / dy, ty1 = double(cy + 1) / dy;
          if (tx0 > tx1) std::swap(tx0, tx1);
          if (ty0 > ty1) std::swap(ty0, ty1);
          const double lo = std::max({0.0, tx0, ty0}), hi = std::min({1.0, tx1, ty1});
          if (hi - lo > 1e-12) cells.push_back({cx, cy});
        }
    }
    crossed_.push_back(std::move(cells));
    axis_.push_back(axis);
  }
  land_.assign((static_cast<std::uint64_t>(nx_ - 1) * (ny_ - 1) + 63) / 64, 0);
}

std::optional<VertexId> GridGraph::nearest_vertex(const Vec2& p) const noexcept {
  if (!p.allFinite() || !domain_.contains(p)) return std::nullopt;
  const double fi = std::round((p.x() - domain_.x_min) / h_);
  const double fj = std::round((p.y() - domain_.y_min) / h_);
  const auto i = static_cast<std::uint32_t>(std::clamp(fi, 0.0, double(nx_ - 1)));
  const auto j = static_cast<std::uint32_t>(std::clamp(fj, 0.0, double(ny_ - 1)));
  return id(i, j);
}

void GridGraph::set_land_cell(std::uint32_t ci, std::uint32_t cj, bool land) {
  if (ci + 1 >= nx_ || cj + 1 >= ny_) throw std::out_of_range("grid: land cell off the grid");
  const std::uint64_t bit = static_cast<std::uint64_t>(cj) * (nx_ - 1) + ci;
  const std::uint64_t mask = std::uint64_t{1} << (bit % 64);
  const bool was = (land_[bit / 64] & mask) != 0;
  if (land && !was) {
    land_[bit / 64] |= mask;
    ++land_count_;
  } else if (!land && was) {
    land_[bit / 64] &= ~mask;
    --land_count_;
  }
}

bool GridGraph::land_cell(std::int64_t ci, std::int64_t cj) const noexcept {
  // Off the grid counts as land: an edge along the domain's border is forbidden when the one
  // cell beside it inside the grid is.
  if (ci < 0 || cj < 0 || ci + 1 >= nx_ || cj + 1 >= ny_) return true;
  const std::uint64_t bit = static_cast<std::uint64_t>(cj) * (nx_ - 1) + ci;
  return (land_[bit / 64] >> (bit % 64)) & 1u;
}

bool GridGraph::vertex_in_land(VertexId v) const noexcept {
  if (land_count_ == 0) return false;
  const std::int64_t i = col(v), j = row(v);
  return land_cell(i, j) && land_cell(i - 1, j) && land_cell(i, j - 1) && land_cell(i - 1, j - 1);
}

bool GridGraph::edge_blocked(std::uint32_t i, std::uint32_t j, int k) const noexcept {
  const auto& cells = crossed_[k];
  if (axis_[k])
    return land_cell(std::int64_t(i) + cells[0].cx, std::int64_t(j) + cells[0].cy) &&
           land_cell(std::int64_t(i) + cells[1].cx, std::int64_t(j) + cells[1].cy);
  for (const auto& c : cells)
    if (land_cell(std::int64_t(i) + c.cx, std::int64_t(j) + c.cy)) return true;
  return false;
}

VertexId GridGraph::neighbour(VertexId v, int k) const noexcept {
  const std::int64_t i = col(v), j = row(v);
  const std::int64_t ni = i + offsets_[k].dx, nj = j + offsets_[k].dy;
  if (ni < 0 || nj < 0 || ni >= nx_ || nj >= ny_) return kNoVertex;
  if (land_count_ > 0 && edge_blocked(std::uint32_t(i), std::uint32_t(j), k)) return kNoVertex;
  return id(std::uint32_t(ni), std::uint32_t(nj));
}

bool GridGraph::segment_clear(const Vec2& a, const Vec2& b) const noexcept {
  if (!a.allFinite() || !b.allFinite() || !domain_.contains(a) || !domain_.contains(b))
    return false;
  if (land_count_ == 0) return true;
  // Grid coordinates: vertex (i, j) at (i, j); cell (ci, cj) is [ci, ci + 1] x [cj, cj + 1].
  const double ax = (a.x() - domain_.x_min) / h_, ay = (a.y() - domain_.y_min) / h_;
  const double bx = (b.x() - domain_.x_min) / h_, by = (b.y() - domain_.y_min) / h_;
  const double dx = bx - ax, dy = by - ay;
  // Parameters where the segment crosses a grid line; between two consecutive ones the open
  // piece lies inside one cell, or on one grid line when the segment is axis-parallel there.
  std::vector<double> ts{0.0, 1.0};
  auto crossings = [&](double p0, double d) {
    if (d == 0.0) return;
    const double lo = std::min(p0, p0 + d), hi = std::max(p0, p0 + d);
    for (double k = std::ceil(lo); k <= hi; k += 1.0) {
      const double t = (k - p0) / d;
      if (t > 0.0 && t < 1.0) ts.push_back(t);
    }
  };
  crossings(ax, dx);
  crossings(ay, dy);
  std::sort(ts.begin(), ts.end());
  constexpr double kOnLine = 1e-9;  // grid units: a coordinate this close to a line is on it
  // Below or left of the grid is outside the domain (land, as for edges); the strip between the
  // last vertex column (row) and the domain's edge has no cells of the grid and is water here
  // (the field's own segment_clear vouches for it).
  const bool strip_x = domain_.x_max > domain_.x_min + (nx_ - 1 + 1e-9) * h_;
  const bool strip_y = domain_.y_max > domain_.y_min + (ny_ - 1 + 1e-9) * h_;
  auto land_at = [&](std::int64_t ci, std::int64_t cj) {
    if (ci < 0 || cj < 0) return true;
    if (ci + 1 >= nx_ || cj + 1 >= ny_)
      return !((ci + 1 < nx_ || strip_x) && (cj + 1 < ny_ || strip_y));
    return land_cell(ci, cj);
  };
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    if (ts[k + 1] - ts[k] <= 1e-12) continue;
    const double tm = 0.5 * (ts[k] + ts[k + 1]);
    const double mx = ax + tm * dx, my = ay + tm * dy;
    const double rx = std::round(mx), ry = std::round(my);
    const bool on_x = std::abs(dx) <= kOnLine && std::abs(mx - rx) <= kOnLine;  // on x = const
    const bool on_y = std::abs(dy) <= kOnLine && std::abs(my - ry) <= kOnLine;  // on y = const
    const auto ci = static_cast<std::int64_t>(std::floor(mx));
    const auto cj = static_cast<std::int64_t>(std::floor(my));
    if (on_x) {
      const auto i = static_cast<std::int64_t>(rx);
      if (land_at(i, cj) && land_at(i - 1, cj)) return false;
    } else if (on_y) {
      const auto j = static_cast<std::int64_t>(ry);
      if (land_at(ci, j) && land_at(ci, j - 1)) return false;
    } else if (land_at(ci, cj)) {
      return false;
    }
  }
  return true;
}

std::vector<VertexId> GridGraph::vertices_near(const Vec2& p, double radius) const {
  std::vector<VertexId> out;
  if (!p.allFinite() || !domain_.contains(p) || !(radius >= 0.0)) return out;
  const double gx = (p.x() - domain_.x_min) / h_, gy = (p.y() - domain_.y_min) / h_;
  const double r = radius / h_;
  const auto i0 = static_cast<std::int64_t>(std::max(0.0, std::ceil(gx - r - 1e-12)));
  const auto i1 = static_cast<std::int64_t>(std::min(double(nx_ - 1), std::floor(gx + r + 1e-12)));
  const auto j0 = static_cast<std::int64_t>(std::max(0.0, std::ceil(gy - r - 1e-12)));
  const auto j1 = static_cast<std::int64_t>(std::min(double(ny_ - 1), std::floor(gy + r + 1e-12)));
  std::vector<std::pair<double, VertexId>> found;
  for (std::int64_t j = j0; j <= j1; ++j)
    for (std::int64_t i = i0; i <= i1; ++i) {
      const double d = std::hypot(double(i) - gx, double(j) - gy);
      if (d <= r * (1.0 + 1e-12)) found.push_back({d, id(std::uint32_t(i), std::uint32_t(j))});
    }
  std::sort(found.begin(), found.end());
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

}  // namespace meander
