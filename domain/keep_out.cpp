#include "keep_out.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace meander {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Rect segment_box(const Vec2& a, const Vec2& b) {
  return Rect{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()),
              std::max(a.y(), b.y())};
}

/// Closed boxes `r` grown by `m` and `s` overlap.
bool boxes_meet(const Rect& r, const Rect& s, double m) {
  return r.x_min <= s.x_max + m && s.x_min <= r.x_max + m && r.y_min <= s.y_max + m &&
         s.y_min <= r.y_max + m;
}

/// Distance from p to segment a -> b, and the closest point on it.
double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b, Vec2& closest) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  double t = l2 > 0.0 ? (p - a).dot(d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  closest = t == 1.0 ? b : a + t * d;
  return (p - closest).norm();
}

std::string zone_label(const KeepOutZone& z, std::size_t i) {
  return z.name.empty() ? "keep-out zone " + std::to_string(i) : "keep-out zone '" + z.name + "'";
}

}  // namespace

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p, const Vec2& q,
                        Vec2* closest) noexcept {
  // A proper crossing (each segment's ends strictly on both sides of the other's line): 0 at
  // the crossing. Every other case (apart, touching, collinear) has its minimum at an end
  // point of one of the two segments.
  const double o1 = cross(b - a, p - a), o2 = cross(b - a, q - a);
  const double o3 = cross(q - p, a - p), o4 = cross(q - p, b - p);
  if (((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) &&
      ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))) {
    if (closest != nullptr) *closest = a + (b - a) * (o3 / (o3 - o4));
    return 0.0;
  }
  Vec2 c, best_c = a;
  double best = point_segment_distance(a, p, q, c);
  double d = point_segment_distance(b, p, q, c);
  if (d < best) {
    best = d;
    best_c = b;
  }
  d = point_segment_distance(p, a, b, c);
  if (d < best) {
    best = d;
    best_c = c;
  }
  d = point_segment_distance(q, a, b, c);
  if (d < best) {
    best = d;
    best_c = c;
  }
  if (closest != nullptr) *closest = best_c;
  return best;
}

bool KeepOutZone::closed_during(double t0, double t1) const noexcept {
  if (closed.empty()) return true;
  for (const ClosedWindow& w : closed)
    if (w.from <= t1 && t0 < w.to) return true;
  return false;
}

KeepOutSet::KeepOutSet(std::vector<KeepOutZone> zones) : zones_(std::move(zones)) {
  for (std::size_t zi = 0; zi < zones_.size(); ++zi) {
    KeepOutZone& z = zones_[zi];
    const std::string label = zone_label(z, zi);
    if (z.polygons.empty()) throw std::invalid_argument(label + ": has no polygon");
    if (!(std::isfinite(z.buffer) && z.buffer >= 0.0))
      throw std::invalid_argument(label + ": the buffer must be finite and >= 0");
    for (const ClosedWindow& w : z.closed)
      if (!(w.from < w.to))
        throw std::invalid_argument(label + ": a closed window must have from < to");
    if (!z.closed.empty()) has_timed_ = true;

    Index ix;
    ix.box = Rect{kInf, -kInf, kInf, -kInf};
    double scale = 1.0;
    for (std::size_t pi = 0; pi < z.polygons.size(); ++pi) {
      KeepOutPolygon& poly = z.polygons[pi];
      Poly out;
      out.box = Rect{kInf, -kInf, kInf, -kInf};
      auto add_ring = [&](std::vector<Vec2>& ring, const std::string& what) {
        if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
        for (const Vec2& p : ring)
          if (!(std::isfinite(p.x()) && std::isfinite(p.y())))
            throw std::invalid_argument(label + ": " + what + " has a non-finite point");
        if (ring.size() < 3)
          throw std::invalid_argument(label + ": " + what + " has fewer than 3 points");
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const Vec2& p = ring[k];
          out.edges.push_back({p, ring[(k + 1) % ring.size()]});
          out.box.x_min = std::min(out.box.x_min, p.x());
          out.box.x_max = std::max(out.box.x_max, p.x());
          out.box.y_min = std::min(out.box.y_min, p.y());
          out.box.y_max = std::max(out.box.y_max, p.y());
          scale = std::max({scale, std::abs(p.x()), std::abs(p.y())});
        }
      };
      const std::string pname = "polygon " + std::to_string(pi);
      add_ring(poly.outer, pname + "'s outer ring");
      for (std::size_t h = 0; h < poly.holes.size(); ++h)
        add_ring(poly.holes[h], pname + "'s hole " + std::to_string(h));
      ix.box.x_min = std::min(ix.box.x_min, out.box.x_min);
      ix.box.x_max = std::max(ix.box.x_max, out.box.x_max);
      ix.box.y_min = std::min(ix.box.y_min, out.box.y_min);
      ix.box.y_max = std::max(ix.box.y_max, out.box.y_max);
      ix.polys.push_back(std::move(out));
    }
    ix.eps = 1e-12 * scale;
    // The bucket index: horizontal bands of about 8 edges each; an edge is listed in every
    // band its y-range (grown by eps) meets.
    for (Poly& p : ix.polys) {
      const double height = p.box.y_max - p.box.y_min;
      const std::size_t nb =
          height > 0.0 ? std::clamp<std::size_t>(p.edges.size() / 8, 1, 1024) : 1;
      p.band_y0 = p.box.y_min;
      p.band_h = height > 0.0 ? height / static_cast<double>(nb) : 1.0;
      p.bands.assign(nb, {});
      for (std::size_t e = 0; e < p.edges.size(); ++e) {
        const double lo = std::min(p.edges[e].p.y(), p.edges[e].q.y()) - ix.eps;
        const double hi = std::max(p.edges[e].p.y(), p.edges[e].q.y()) + ix.eps;
        const auto band = [&](double y) {
          const double f = std::floor((y - p.band_y0) / p.band_h);
          return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(nb - 1)));
        };
        for (std::size_t k = band(lo); k <= band(hi); ++k) p.bands[k].push_back(e);
      }
    }
    index_.push_back(std::move(ix));
  }
}

bool KeepOutSet::inside(const Poly& poly, double eps, const Vec2& p, bool strict) const noexcept {
  if (!boxes_meet(poly.box, Rect{p.x(), p.x(), p.y(), p.y()}, eps)) return false;
  const double f = std::floor((p.y() - poly.band_y0) / poly.band_h);
  const auto k = static_cast<std::size_t>(
      std::clamp(f, 0.0, static_cast<double>(poly.bands.size() - 1)));
  bool odd = false;
  for (const std::size_t e : poly.bands[k]) {
    const Edge& g = poly.edges[e];
    if (boxes_meet(segment_box(g.p, g.q), Rect{p.x(), p.x(), p.y(), p.y()}, eps)) {
      Vec2 c;
      if (point_segment_distance(p, g.p, g.q, c) <= eps) return !strict;  // on the boundary
    }
    // Crossing number of the ray to +x (half-open in y: each vertex counted once).
    if ((g.p.y() > p.y()) != (g.q.y() > p.y())) {
      const double x = g.p.x() + (p.y() - g.p.y()) / (g.q.y() - g.p.y()) * (g.q.x() - g.p.x());
      if (x > p.x()) odd = !odd;
    }
  }
  return odd;
}

bool KeepOutSet::poly_blocks(const Poly& poly, double eps, double buffer, const Vec2& a,
                             const Vec2& b, Vec2* witness) const noexcept {
  const Rect sb = segment_box(a, b);
  const auto band_range = [&](double lo, double hi, std::size_t& k0, std::size_t& k1) {
    const double last = static_cast<double>(poly.bands.size() - 1);
    k0 = static_cast<std::size_t>(std::clamp(std::floor((lo - poly.band_y0) / poly.band_h), 0.0, last));
    k1 = static_cast<std::size_t>(std::clamp(std::floor((hi - poly.band_y0) / poly.band_h), 0.0, last));
  };

  if (buffer > 0.0) {
    // Distance to the closed area < buffer: 0 when a lies in it, else the nearest ring edge
    // (a segment reaching the area from outside crosses or touches a ring).
    if (!(sb.x_min < poly.box.x_max + buffer && poly.box.x_min < sb.x_max + buffer &&
          sb.y_min < poly.box.y_max + buffer && poly.box.y_min < sb.y_max + buffer))
      return false;  // the boxes are at least `buffer` apart
    if (inside(poly, eps, a, false)) {
      if (witness != nullptr) *witness = a;
      return true;
    }
    std::size_t k0, k1;
    band_range(sb.y_min - buffer, sb.y_max + buffer, k0, k1);
    for (std::size_t k = k0; k <= k1; ++k)
      for (const std::size_t e : poly.bands[k]) {
        const Edge& g = poly.edges[e];
        if (!boxes_meet(segment_box(g.p, g.q), sb, buffer)) continue;
        Vec2 c;
        if (segment_distance(a, b, g.p, g.q, &c) < buffer) {
          if (witness != nullptr) *witness = c;
          return true;
        }
      }
    return false;
  }

  // Buffer 0: does the segment enter the interior? Cut it at every point where it meets a ring;
  // each open piece between cuts lies wholly inside, outside or along a ring, so its midpoint
  // decides (pieces along a ring edge are boundary: not entering).
  if (!(sb.x_min < poly.box.x_max && poly.box.x_min < sb.x_max && sb.y_min < poly.box.y_max &&
        poly.box.y_min < sb.y_max))
    return false;  // at most touching the polygon's box
  const Vec2 d = b - a;
  const double L = d.norm();
  if (L <= eps) {
    if (!inside(poly, eps, a, true)) return false;
    if (witness != nullptr) *witness = a;
    return true;
  }
  const Vec2 u = d / L;
  // Cut parameters along a -> b (allocated only for segments that reach the polygon's box).
  std::vector<double> ts{0.0, 1.0};
  std::vector<std::pair<double, double>> along;  // pieces lying on a ring edge
  std::size_t k0, k1;
  band_range(sb.y_min - eps, sb.y_max + eps, k0, k1);
  const double t_eps = eps / L;
  for (std::size_t k = k0; k <= k1; ++k)
    for (const std::size_t e : poly.bands[k]) {
      const Edge& g = poly.edges[e];
      if (!boxes_meet(segment_box(g.p, g.q), sb, eps)) continue;
      const double dp = cross(u, g.p - a), dq = cross(u, g.q - a);  // signed distances to the line
      const bool p_on = std::abs(dp) <= eps, q_on = std::abs(dq) <= eps;
      if (p_on && q_on) {  // collinear: the overlap is boundary
        const double tp = u.dot(g.p - a) / L, tq = u.dot(g.q - a) / L;
        const double lo = std::max(0.0, std::min(tp, tq)), hi = std::min(1.0, std::max(tp, tq));
        if (lo <= hi) {
          ts.push_back(lo);
          ts.push_back(hi);
          along.emplace_back(lo, hi);
        }
        continue;
      }
      if ((dp > eps && dq > eps) || (dp < -eps && dq < -eps)) continue;  // one side of the line
      const Vec2 x = p_on ? g.p : q_on ? g.q : Vec2(g.p + (g.q - g.p) * (dp / (dp - dq)));
      const double t = u.dot(x - a) / L;
      if (t >= -t_eps && t <= 1.0 + t_eps) ts.push_back(std::clamp(t, 0.0, 1.0));
    }
  std::sort(ts.begin(), ts.end());
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if ((ts[i + 1] - ts[i]) * L <= eps) continue;
    const double tm = 0.5 * (ts[i] + ts[i + 1]);
    if (std::any_of(along.begin(), along.end(),
                    [tm](const auto& r) { return r.first <= tm && tm <= r.second; }))
      continue;
    const Vec2 m = a + tm * d;
    if (inside(poly, eps, m, true)) {
      if (witness != nullptr) *witness = m;
      return true;
    }
  }
  return false;
}

bool KeepOutSet::zone_blocks(std::size_t z, const Vec2& a, const Vec2& b,
                             Vec2* witness) const noexcept {
  if (z >= zones_.size()) return false;
  const Index& ix = index_[z];
  const double buffer = zones_[z].buffer;
  if (!boxes_meet(ix.box, segment_box(a, b), buffer + ix.eps)) return false;
  for (const Poly& p : ix.polys)
    if (poly_blocks(p, ix.eps, buffer, a, b, witness)) return true;
  return false;
}

KeepOutHit KeepOutSet::first_blocking(const Vec2& a, const Vec2& b, double t0,
                                      double t1) const noexcept {
  KeepOutHit hit;
  for (std::size_t z = 0; z < zones_.size(); ++z) {
    if (!zones_[z].closed_during(t0, t1)) continue;
    if (zone_blocks(z, a, b, &hit.witness)) {
      hit.zone = static_cast<int>(z);
      return hit;
    }
  }
  return hit;
}

bool KeepOutSet::open_of_permanent_zones(const Vec2& a, const Vec2& b) const noexcept {
  for (std::size_t z = 0; z < zones_.size(); ++z)
    if (zones_[z].always_closed() && zone_blocks(z, a, b)) return false;
  return true;
}

bool KeepOutSet::open_of_timed_zones(const Vec2& a, const Vec2& b, double t0,
                                     double t1) const noexcept {
  if (!has_timed_) return true;
  for (std::size_t z = 0; z < zones_.size(); ++z)
    if (!zones_[z].always_closed() && zones_[z].closed_during(t0, t1) && zone_blocks(z, a, b))
      return false;
  return true;
}

int KeepOutSet::zone_at(const Vec2& p, double t) const noexcept {
  return first_blocking(p, p, t, t).zone;
}

}  // namespace meander
