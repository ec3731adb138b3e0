// The layers of plot.svg, scan.svg and scenario.svg: field, smooth land, graticule, route and markers.
#include "apps/plot_layers.hpp"

#include "domain/gridded_field.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <limits>
#include <unordered_map>

namespace meander::plot {

using svg::Axis;
using svg::Canvas;
using svg::fixed;
using svg::human;
using svg::kLandGrey;
using svg::kNoDataGrey;
using svg::kRouteRed;
using svg::nice_ticks;
using svg::points_attr;
using svg::px;
using svg::star_points;
using svg::tick_label;
using svg::Ticks;
using svg::viridis;

namespace {

bool finite_point(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// iso8601_utc prints four-digit years; outside them (and for non-finite times) there is no
// honest UTC string.
constexpr double kUtcMin_unix_s = -62167219200.0;  // 0000-01-01T00:00:00Z
constexpr double kUtcMax_unix_s = 253402300799.0;  // 9999-12-31T23:59:59Z

/// Calls f(ci, ce, cj) for every run of land cells [ci, ce) along grid row cj.
template <class F>
void for_each_land_run(const GridGraph& g, F&& f) {
  for (std::uint32_t cj = 0; cj + 1 < g.ny(); ++cj) {
    std::uint32_t ci = 0;
    while (ci + 1 < g.nx()) {
      if (!g.land_cell(ci, cj)) {
        ++ci;
        continue;
      }
      std::uint32_t ce = ci + 1;
      while (ce + 1 < g.nx() && g.land_cell(ce, cj)) ++ce;
      f(ci, ce, cj);
      ci = ce;
    }
  }
}

/// The rectangle drawn: the graph's domain, else a box around start, goal and route.
Rect plot_domain(const PlanningProblem& problem, const SearchResult& result) {
  if (problem.graph && problem.graph->domain().valid()) return problem.graph->domain();
  Rect r{kInfinity, -kInfinity, kInfinity, -kInfinity};
  auto grow = [&r](const Vec2& p) {
    if (!(std::isfinite(p.x()) && std::isfinite(p.y()))) return;
    r.x_min = std::min(r.x_min, p.x());
    r.x_max = std::max(r.x_max, p.x());
    r.y_min = std::min(r.y_min, p.y());
    r.y_max = std::max(r.y_max, p.y());
  };
  grow(problem.start);
  grow(problem.goal);
  for (const Waypoint& w : result.path) grow(w.position);
  if (!(std::isfinite(r.x_min) && std::isfinite(r.y_min))) return Rect{0.0, 1.0, 0.0, 1.0};
  const double pad = 0.1 * std::max({r.x_max - r.x_min, r.y_max - r.y_min, 1e-6});
  return Rect{r.x_min - pad, r.x_max + pad, r.y_min - pad, r.y_max + pad};
}

/// The geographic box drawn: the frame's box, else the bounding box of the planar plot domain's
/// outline mapped to degrees.
Rect geo_box(const GeoFrame& geo, const Rect& planar) {
  const Rect given{geo.lon_min_deg, geo.lon_max_deg, geo.lat_min_deg, geo.lat_max_deg};
  if (given.valid()) return given;
  Rect r{kInfinity, -kInfinity, kInfinity, -kInfinity};
  constexpr int kSteps = 32;
  for (int k = 0; k <= kSteps; ++k) {
    const double f = static_cast<double>(k) / kSteps;
    const double x = planar.x_min + f * (planar.x_max - planar.x_min);
    const double y = planar.y_min + f * (planar.y_max - planar.y_min);
    for (const Vec2& p : {Vec2{x, planar.y_min}, Vec2{x, planar.y_max}, Vec2{planar.x_min, y},
                          Vec2{planar.x_max, y}}) {
      double lon_deg = 0.0, lat_deg = 0.0;
      lon_lat(geo, p, lon_deg, lat_deg);
      if (!(std::isfinite(lon_deg) && std::isfinite(lat_deg))) continue;
      r.x_min = std::min(r.x_min, lon_deg);
      r.x_max = std::max(r.x_max, lon_deg);
      r.y_min = std::min(r.y_min, lat_deg);
      r.y_max = std::max(r.y_max, lat_deg);
    }
  }
  if (r.valid()) return r;
  return Rect{geo.origin_lon_deg - 0.5, geo.origin_lon_deg + 0.5, geo.origin_lat_deg - 0.5,
              geo.origin_lat_deg + 0.5};
}

/// The drawn direction (du, dv) in map units of planning-frame velocity `c` at (x, y), map
/// coordinates (u, v): `c` itself for a planar map; geographically (east, north) with east
/// stretched by u_scale / cos(lat). False where the mapping cannot say.
bool map_direction(const MapView& view, double x, double y, double v_lat, const Vec2& c,
                   double& du, double& dv) {
  du = c.x();
  dv = c.y();
  if (!view.geo) return true;
  const double to_x_rad = view.geo->mapping->east_to_x_angle_rad(x, y);
  const double cos_lat = std::cos(v_lat * kPi / 180.0);
  if (!std::isfinite(to_x_rad) || !(cos_lat > 1e-6)) return false;
  // (x, y) = R(a) (e, n), so (e, n) = R(-a) (x, y)
  const double east = c.x() * std::cos(to_x_rad) + c.y() * std::sin(to_x_rad);
  const double north = -c.x() * std::sin(to_x_rad) + c.y() * std::cos(to_x_rad);
  du = east * view.u_scale / cos_lat;
  dv = north;
  return true;
}

/// The points of an arrow of pixel length `len` centred on (cx, cy) along unit (ux, uy).
svg::Points arrow_points(double cx, double cy, double ux, double uy, double len, double sw) {
  const double nx = -uy, ny = ux;
  const double head = std::min(0.4 * len, 7.0);
  const double hw = std::max(0.45 * head, 1.6);  // head half-width
  const double tx = cx - 0.5 * len * ux, ty = cy - 0.5 * len * uy;    // tail
  const double px_ = cx + 0.5 * len * ux, py_ = cy + 0.5 * len * uy;  // tip
  const double bx = px_ - head * ux, by = py_ - head * uy;            // head base
  return {{tx + sw * nx, ty + sw * ny}, {bx + sw * nx, by + sw * ny}, {bx + hw * nx, by + hw * ny},
          {px_, py_},                   {bx - hw * nx, by - hw * ny}, {bx - sw * nx, by - sw * ny},
          {tx - sw * nx, ty - sw * ny}};
}

/// UTC text of planning time t_s, "?" when there is none.
std::string utc_or_unknown(const GeoFrame& geo, double t_s) {
  const std::string s = utc_text(geo, t_s);
  return s.empty() ? std::string("?") : s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Map projection

void lon_lat(const GeoFrame& geo, const Vec2& p, double& lon_deg, double& lat_deg) {
  lon_deg = lat_deg = std::numeric_limits<double>::quiet_NaN();
  if (std::isfinite(p.x()) && std::isfinite(p.y()))
    geo.mapping->to_geographic(p.x(), p.y(), lon_deg, lat_deg);
}

std::string utc_text(const GeoFrame& geo, double t_s) {
  const double unix_s = geo.epoch_unix_s + t_s;
  if (!(unix_s >= kUtcMin_unix_s && unix_s <= kUtcMax_unix_s)) return {};
  return iso8601_utc(unix_s);
}

bool MapView::to_map(const Vec2& p, double& u, double& v) const {
  if (!geo) {
    u = p.x();
    v = p.y();
    return finite_point(p);
  }
  lon_lat(*geo, p, u, v);
  return std::isfinite(u) && std::isfinite(v);
}

bool MapView::to_planning(double u, double v, double& x, double& y) const {
  if (!geo) {
    x = u;
    y = v;
    return true;
  }
  geo->mapping->to_planar(u, v, x, y);
  return std::isfinite(x) && std::isfinite(y);
}

double MapView::aspect() const {
  const double dx = box.x_max - box.x_min;
  const double dy = box.y_max - box.y_min;
  // geographic: true shape at the mid latitude, width / height = dlon cos(lat_mid) / dlat
  return geo ? dy / (dx * u_scale) : dy / dx;
}

MapView plan_view(const PlanningProblem& problem, const SearchResult& result, const GeoFrame* geo) {
  MapView view;
  view.geo = geo;
  view.box = plot_domain(problem, result);
  if (geo) {
    view.box = geo_box(*geo, view.box);
    const double lat_mid_rad = 0.5 * (view.box.y_min + view.box.y_max) * kPi / 180.0;
    view.u_scale = std::max(std::cos(lat_mid_rad), 0.05);  // a box at a pole stays drawable
  }
  return view;
}

void begin_document(Canvas& svg, double width, double height, const MapPanel& map) {
  auto& o = svg.out();
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << px(width)
    << "\" height=\"" << px(height) << "\" viewBox=\"0 0 " << px(width) << ' ' << px(height)
    << "\" font-family=\"sans-serif\">\n";
  o << "<defs><clipPath id=\"map-clip\"><rect x=\"" << px(map.x0) << "\" y=\"" << px(map.y0)
    << "\" width=\"" << px(map.w) << "\" height=\"" << px(map.h)
    << "\"/></clipPath></defs>\n";
  svg.rect(0, 0, width, height, "#ffffff");
}

void end_document(Canvas& svg) { svg.out() << "</svg>\n"; }

// ---------------------------------------------------------------------------------------------
// Current field

bool FieldSamples::has_field_land() const {
  return std::find(kind.begin(), kind.end(), static_cast<unsigned char>(kFieldLand)) != kind.end();
}

FieldSamples sample_field(const CurrentField* field, const MapView& view, double t, int columns,
                          int arrow_columns) {
  const Rect& dom = view.box;
  const double dx = dom.x_max - dom.x_min;
  const double dy = dom.y_max - dom.y_min;
  const double aspect = view.aspect();
  const GeoFrame* geo = view.geo;
  FieldSamples f;
  f.ncols = std::clamp(columns, 4, 600);
  f.nrows = std::clamp(static_cast<int>(std::lround(f.ncols * aspect)), 4, 2 * f.ncols);
  const int ncols = f.ncols, nrows = f.nrows;
  f.speed.assign(static_cast<std::size_t>(ncols) * nrows, std::numeric_limits<double>::quiet_NaN());
  f.kind.assign(f.speed.size(), FieldSamples::kNoData);
  double vmax = 0.0;
  if (field) {
    for (int r = 0; r < nrows; ++r)
      for (int c = 0; c < ncols; ++c) {
        const double u = dom.x_min + (c + 0.5) * dx / ncols;
        const double w = dom.y_min + (r + 0.5) * dy / nrows;
        double x = 0.0, y = 0.0;
        if (!view.to_planning(u, w, x, y)) continue;
        Vec2 v{0.0, 0.0};
        const FieldStatus status = field->velocity(x, y, t, v);
        const std::size_t i = static_cast<std::size_t>(r) * ncols + c;
        if (status == FieldStatus::ok && finite_point(v)) {
          const double s = v.norm();
          f.speed[i] = s;
          f.kind[i] = FieldSamples::kCurrent;
          vmax = std::max(vmax, s);
        } else if (status == FieldStatus::land) {
          f.kind[i] = FieldSamples::kFieldLand;
        }
      }
  }
  // Arrows on a coarser lattice, sampled at their own points. (du, dv) is the arrow's direction
  // in map units drawn to scale: the velocity itself in the planar frame; geographically the
  // velocity turned back to (east, north), with east stretched by 1 / cos(lat) (a degree of
  // longitude is that much shorter) and shrunk by the drawn u_scale.
  f.acols = std::clamp(arrow_columns, 2, 100);
  f.arows = std::clamp(static_cast<int>(std::lround(f.acols * aspect)), 2, 2 * f.acols);
  const int acols = f.acols, arows = f.arows;
  if (field) {
    for (int r = 0; r < arows; ++r)
      for (int c = 0; c < acols; ++c) {
        const double u = dom.x_min + (c + 0.5) * dx / acols;
        const double w = dom.y_min + (r + 0.5) * dy / arows;
        double x = 0.0, y = 0.0;
        if (!view.to_planning(u, w, x, y)) continue;
        Vec2 v{0.0, 0.0};
        if (field->velocity(x, y, t, v) != FieldStatus::ok || !finite_point(v)) continue;
        FieldSamples::Arrow a{u, w, v.norm(), v.x(), v.y()};
        if (geo) {
          const double to_x_rad = geo->mapping->east_to_x_angle_rad(x, y);
          const double cos_lat = std::cos(w * kPi / 180.0);
          if (!std::isfinite(to_x_rad) || !(cos_lat > 1e-6)) continue;
          // (x, y) = R(a) (e, n), so (e, n) = R(-a) (x, y)
          const double east = v.x() * std::cos(to_x_rad) + v.y() * std::sin(to_x_rad);
          const double north = -v.x() * std::sin(to_x_rad) + v.y() * std::cos(to_x_rad);
          a.du = east * view.u_scale / cos_lat;
          a.dv = north;
        }
        f.arrows.push_back(a);
        vmax = std::max(vmax, a.speed);
      }
  }
  // Nice upper end of the colour scale so the bar's top tick is labelled.
  double cmax = vmax > 0.0 ? vmax : 1.0;
  {
    const Ticks tk = nice_ticks(0.0, cmax, 5);
    if (tk.values.size() >= 2) {
      const double step = tk.values[1] - tk.values[0];
      cmax = std::ceil(cmax / step - 1e-9) * step;
    }
  }
  f.cmax = cmax;
  return f;
}

void draw_speed(Canvas& svg, const MapPanel& map, const FieldSamples& f) {
  auto& o = svg.out();
  const Rect& dom = map.view.box;
  const double dy = dom.y_max - dom.y_min;
  const Axis ay = map.ay();
  const int ncols = f.ncols, nrows = f.nrows;
  svg.rect(map.x0, map.y0, map.w, map.h, kNoDataGrey);
  o << "<g id=\"speed\" shape-rendering=\"crispEdges\">\n";
  const double cw = map.w / ncols, ch = map.h / nrows;
  // The coastline (draw_land) is smooth and the field's land cells are not: cells the field
  // calls land within a few raster cells of water take the nearest water's colour, so no grey
  // notches show between the two. Further inland the land polygon covers them.
  std::vector<double> speed = f.speed;
  if (map.view.geo && f.kind.size() == speed.size()) {
    constexpr int kReach = 4;
    for (int r = 0; r < nrows; ++r)
      for (int c = 0; c < ncols; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * ncols + c;
        if (f.kind[i] != FieldSamples::kFieldLand) continue;
        int best = kReach * kReach + 1;
        for (int dr = -kReach; dr <= kReach; ++dr)
          for (int dc = -kReach; dc <= kReach; ++dc) {
            const int rr = r + dr, cc = c + dc, d2 = dr * dr + dc * dc;
            if (rr < 0 || cc < 0 || rr >= nrows || cc >= ncols || d2 >= best) continue;
            const std::size_t j = static_cast<std::size_t>(rr) * ncols + cc;
            if (f.kind[j] != FieldSamples::kCurrent) continue;
            best = d2;
            speed[i] = f.speed[j];
          }
      }
  }
  for (int r = 0; r < nrows; ++r) {
    const double y_top = ay(dom.y_min + (r + 1) * dy / nrows);
    int c = 0;
    while (c < ncols) {
      const double s = speed[static_cast<std::size_t>(r) * ncols + c];
      if (std::isnan(s)) {
        ++c;
        continue;
      }
      const std::string colour = viridis(s / f.cmax);
      int e = c + 1;
      while (e < ncols) {
        const double s2 = speed[static_cast<std::size_t>(r) * ncols + e];
        if (std::isnan(s2) || viridis(s2 / f.cmax) != colour) break;
        ++e;
      }
      // overlap neighbours by a fraction of a pixel so no seams show between cells
      svg.rect(map.x0 + c * cw, y_top, (e - c) * cw + 0.4, ch + 0.4, colour);
      c = e;
    }
  }
  o << "</g>\n";
}

void draw_arrows(Canvas& svg, const MapPanel& map, const FieldSamples& f) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  const bool geo = map.view.geo != nullptr;
  const double cell_px = std::min(map.w / f.acols, map.h / f.arows);
  const double max_len = 0.9 * cell_px;
  o << "<g id=\"arrows\" fill=\"#ffffff\" fill-opacity=\"0.92\" stroke=\"#1a1a1a\" "
       "stroke-width=\"0.6\" stroke-linejoin=\"round\">\n";
  for (const FieldSamples::Arrow& a : f.arrows) {
    const double s = a.speed;
    const double len = max_len * s / f.cmax;
    if (!(len >= 2.0)) continue;  // too weak to show a direction
    const double dn = geo ? std::hypot(a.du, a.dv) : s;
    if (!(dn > 0.0)) continue;
    const double ux = a.du / dn, uy = -a.dv / dn;  // SVG y points down
    const double nx = -uy, ny = ux;
    const double cx = ax(a.u), cy = ay(a.v);
    const double head = std::min(0.4 * len, 7.0);
    const double hw = std::max(0.45 * head, 1.6);  // head half-width
    const double sw = 0.8;                         // shaft half-width
    const double tx = cx - 0.5 * len * ux, ty = cy - 0.5 * len * uy;  // tail
    const double px_ = cx + 0.5 * len * ux, py_ = cy + 0.5 * len * uy;  // tip
    const double bx = px_ - head * ux, by = py_ - head * uy;            // head base
    const svg::Points pts{
        {tx + sw * nx, ty + sw * ny}, {bx + sw * nx, by + sw * ny}, {bx + hw * nx, by + hw * ny},
        {px_, py_},                   {bx - hw * nx, by - hw * ny}, {bx - sw * nx, by - sw * ny},
        {tx - sw * nx, ty - sw * ny}};
    o << "<polygon points=\"" << points_attr(pts) << "\"/>\n";
  }
  o << "</g>\n";
}

// ---------------------------------------------------------------------------------------------
// Land and grid

std::vector<Ring> contour_rings(const std::vector<double>& values, int ncols, int nrows,
                                double level, double outside) {
  std::vector<Ring> rings;
  if (ncols <= 0 || nrows <= 0 || values.size() != static_cast<std::size_t>(ncols) * nrows)
    return rings;
  // The lattice is taken one node wider all round (i in [-1, ncols], j in [-1, nrows]), those
  // nodes `outside`: every crossing then lies on an edge shared by exactly two cells.
  auto val = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= ncols || j >= nrows) return outside;
    const double v = values[static_cast<std::size_t>(j) * ncols + i];
    return std::isnan(v) ? outside : v;
  };
  auto above = [&](int i, int j) { return val(i, j) >= level; };
  const std::int64_t W = ncols + 2;
  // edge id: node (i, j) and direction (0: to (i + 1, j), 1: to (i, j + 1))
  auto edge_id = [W](int i, int j, int dir) {
    return ((static_cast<std::int64_t>(j) + 1) * W + (i + 1)) * 2 + dir;
  };
  auto edge_point = [&](std::int64_t id) {
    const int dir = static_cast<int>(id % 2);
    const std::int64_t n = id / 2;
    const int i = static_cast<int>(n % W) - 1, j = static_cast<int>(n / W) - 1;
    const int i2 = dir == 0 ? i + 1 : i, j2 = dir == 0 ? j : j + 1;
    const double a = val(i, j), b = val(i2, j2);
    double f = (b != a) ? (level - a) / (b - a) : 0.5;
    f = std::clamp(f, 0.0, 1.0);
    return std::make_pair(i + f * (i2 - i), j + f * (j2 - j));
  };
  struct Segment {
    std::int64_t a, b;
  };
  std::vector<Segment> segs;
  for (int j = -1; j < nrows; ++j)
    for (int i = -1; i < ncols; ++i) {
      const int code = (above(i, j) ? 1 : 0) | (above(i + 1, j) ? 2 : 0) |
                       (above(i + 1, j + 1) ? 4 : 0) | (above(i, j + 1) ? 8 : 0);
      if (code == 0 || code == 15) continue;
      const std::int64_t bottom = edge_id(i, j, 0), top = edge_id(i, j + 1, 0);
      const std::int64_t left = edge_id(i, j, 1), right = edge_id(i + 1, j, 1);
      const bool centre_above =
          0.25 * (val(i, j) + val(i + 1, j) + val(i + 1, j + 1) + val(i, j + 1)) >= level;
      auto add = [&segs](std::int64_t a, std::int64_t b) { segs.push_back({a, b}); };
      switch (code) {
        case 1: case 14: add(left, bottom); break;
        case 2: case 13: add(bottom, right); break;
        case 3: case 12: add(left, right); break;
        case 4: case 11: add(right, top); break;
        case 6: case 9: add(bottom, top); break;
        case 7: case 8: add(left, top); break;
        case 5:  // bl and tr above
          if (centre_above) { add(bottom, right); add(top, left); }
          else { add(left, bottom); add(right, top); }
          break;
        case 10:  // br and tl above
          if (centre_above) { add(left, bottom); add(right, top); }
          else { add(bottom, right); add(top, left); }
          break;
        default: break;
      }
    }
  // Each crossing joins exactly two segments: walk them into rings.
  std::unordered_map<std::int64_t, std::array<std::int32_t, 2>> at;
  at.reserve(segs.size() * 2);
  for (std::size_t k = 0; k < segs.size(); ++k)
    for (const std::int64_t e : {segs[k].a, segs[k].b}) {
      auto it = at.find(e);
      if (it == at.end()) at.emplace(e, std::array<std::int32_t, 2>{static_cast<std::int32_t>(k), -1});
      else it->second[1] = static_cast<std::int32_t>(k);
    }
  std::vector<bool> used(segs.size(), false);
  for (std::size_t k0 = 0; k0 < segs.size(); ++k0) {
    if (used[k0]) continue;
    Ring ring;
    std::size_t k = k0;
    std::int64_t from = segs[k0].a;
    while (true) {
      used[k] = true;
      ring.push_back(edge_point(from));
      const std::int64_t to = segs[k].a == from ? segs[k].b : segs[k].a;
      const auto& pair = at[to];
      const std::int32_t next = pair[0] == static_cast<std::int32_t>(k) ? pair[1] : pair[0];
      if (next < 0 || used[static_cast<std::size_t>(next)]) break;
      k = static_cast<std::size_t>(next);
      from = to;
    }
    if (ring.size() >= 3) rings.push_back(std::move(ring));
  }
  return rings;
}

namespace {

/// Moving average of a row-major raster over (2 ku + 1) x (2 kv + 1) samples (separable),
/// edges replicated.
std::vector<double> box_filter(const std::vector<double>& in, int nc, int nr, int ku, int kv) {
  std::vector<double> tmp(in.size()), out(in.size());
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      double s = 0.0;
      for (int d = -ku; d <= ku; ++d) s += in[static_cast<std::size_t>(j) * nc + std::clamp(i + d, 0, nc - 1)];
      tmp[static_cast<std::size_t>(j) * nc + i] = s / (2 * ku + 1);
    }
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      double s = 0.0;
      for (int d = -kv; d <= kv; ++d) s += tmp[static_cast<std::size_t>(std::clamp(j + d, 0, nr - 1)) * nc + i];
      out[static_cast<std::size_t>(j) * nc + i] = s / (2 * kv + 1);
    }
  return out;
}

/// `in` (nc x nr) with `pad` more nodes on every side holding the nearest edge value.
std::vector<double> pad_replicate(const std::vector<double>& in, int nc, int nr, int pad) {
  const int NC = nc + 2 * pad, NR = nr + 2 * pad;
  std::vector<double> out(static_cast<std::size_t>(NC) * NR);
  for (int j = 0; j < NR; ++j)
    for (int i = 0; i < NC; ++i)
      out[static_cast<std::size_t>(j) * NC + i] =
          in[static_cast<std::size_t>(std::clamp(j - pad, 0, nr - 1)) * nc + std::clamp(i - pad, 0, nc - 1)];
  return out;
}

}  // namespace

std::vector<Ring> land_rings(const MapView& view, const CurrentField* field, const GridGraph* g) {
  std::vector<Ring> out;
  if (!view.geo) {
    if (!g || !g->has_land() || g->nx() < 2 || g->ny() < 2) return out;
    const int nc = static_cast<int>(g->nx()) - 1, nr = static_cast<int>(g->ny()) - 1;
    std::vector<double> mask(static_cast<std::size_t>(nc) * nr, 0.0);
    for (int j = 0; j < nr; ++j)
      for (int i = 0; i < nc; ++i)
        if (g->land_cell(i, j)) mask[static_cast<std::size_t>(j) * nc + i] = 1.0;
    constexpr int kPad = 2;
    const auto rings = contour_rings(pad_replicate(mask, nc, nr, kPad), nc + 2 * kPad, nr + 2 * kPad, 0.5);
    const double h = g->spacing();
    const Rect& d = g->domain();
    for (const Ring& r : rings) {
      Ring m;
      m.reserve(r.size());
      for (const auto& [i, j] : r)
        m.emplace_back(d.x_min + (i - kPad + 0.5) * h, d.y_min + (j - kPad + 0.5) * h);
      out.push_back(std::move(m));
    }
    return out;
  }
  const bool grid_land = g && g->has_land();
  if (!field && !grid_land) return out;
  const Rect& box = view.box;
  const double dx = box.x_max - box.x_min, dy = box.y_max - box.y_min;
  const double aspect = view.aspect();
  const int nc = aspect <= 1.0 ? 300 : std::clamp(static_cast<int>(std::lround(300 / aspect)), 40, 300);
  const int nr = std::clamp(static_cast<int>(std::lround(nc * aspect)), 40, 300);
  const double du = dx / nc, dv = dy / nr;
  std::vector<double> mask(static_cast<std::size_t>(nc) * nr, 0.0);
  bool any = false;
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      const double u = box.x_min + (i + 0.5) * du, v = box.y_min + (j + 0.5) * dv;
      double x = 0.0, y = 0.0;
      if (!view.to_planning(u, v, x, y)) continue;
      bool land = false;
      if (field) {
        Vec2 c{0.0, 0.0};
        land = field->velocity(x, y, 0.0, c) == FieldStatus::land;
        if (!land) {
          // the plot's field time may be outside the forecast: ask at its first time too
          const auto* gf = dynamic_cast<const GriddedField*>(field);
          land = gf && gf->is_land(x, y);
        }
      }
      if (!land && grid_land) {  // off the grid is no land here (land_cell says it is)
        const double h = g->spacing();
        const double ci = std::floor((x - g->domain().x_min) / h);
        const double cj = std::floor((y - g->domain().y_min) / h);
        land = ci >= 0 && cj >= 0 && ci + 1 < g->nx() && cj + 1 < g->ny() &&
               g->land_cell(static_cast<std::int64_t>(ci), static_cast<std::int64_t>(cj));
      }
      if (land) {
        mask[static_cast<std::size_t>(j) * nc + i] = 1.0;
        any = true;
      }
    }
  if (!any) return out;
  // One forecast cell wide box filter: the cell mask interpolated bilinearly.
  int ku = 0, kv = 0;
  if (field) {  // a GriddedField, or a field wrapping one (a scenario's scaled truth)
    const double cell_m = 20.0 * field->gradient_step();
    const double lat_mid_rad = 0.5 * (box.y_min + box.y_max) * kPi / 180.0;
    const double m_per_deg = 111195.0;
    const double cell_v = cell_m / m_per_deg;
    const double cell_u = cell_m / (m_per_deg * std::max(std::cos(lat_mid_rad), 0.05));
    if (cell_m > 0.0 && std::isfinite(cell_u) && std::isfinite(cell_v)) {
      ku = std::clamp(static_cast<int>(std::lround(0.5 * cell_u / du)), 0, 40);
      kv = std::clamp(static_cast<int>(std::lround(0.5 * cell_v / dv)), 0, 40);
    }
  }
  if (ku > 0 || kv > 0) mask = box_filter(mask, nc, nr, ku, kv);
  const int pad = 2;
  const auto rings = contour_rings(pad_replicate(mask, nc, nr, pad), nc + 2 * pad, nr + 2 * pad, 0.5);
  for (const Ring& r : rings) {
    Ring m;
    m.reserve(r.size());
    for (const auto& [i, j] : r) m.emplace_back(box.x_min + (i - pad + 0.5) * du, box.y_min + (j - pad + 0.5) * dv);
    out.push_back(std::move(m));
  }
  return out;
}

bool inside_rings(const std::vector<Ring>& rings, double u, double v) noexcept {
  bool in = false;
  for (const Ring& r : rings)
    for (std::size_t k = 0, j = r.empty() ? 0 : r.size() - 1; k < r.size(); j = k++) {
      const auto& [ui, vi] = r[k];
      const auto& [uj, vj] = r[j];
      if ((vi > v) != (vj > v) && u < (uj - ui) * (v - vi) / (vj - vi) + ui) in = !in;
    }
  return in;
}

void draw_land(Canvas& svg, const MapPanel& map, const std::vector<Ring>& rings) {
  if (rings.empty()) return;
  const Axis ax = map.ax(), ay = map.ay();
  std::string d;
  for (const Ring& r : rings) {
    for (std::size_t k = 0; k < r.size(); ++k)
      d += (k == 0 ? "M" : "L") + px(ax(r[k].first)) + "," + px(ay(r[k].second));
    d += "Z";
  }
  svg.out() << "<g id=\"land\" clip-path=\"url(#map-clip)\">\n<path d=\"" << d << "\" fill=\""
            << svg::kLandFill << "\" fill-rule=\"evenodd\" stroke=\"" << svg::kCoastStroke
            << "\" stroke-width=\"1.1\" stroke-linejoin=\"round\"/>\n</g>\n";
}

void draw_grid_land(Canvas& svg, const MapPanel& map, const GridGraph& g) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  const double h = g.spacing();
  o << "<g id=\"land\" clip-path=\"url(#map-clip)\" shape-rendering=\"crispEdges\">\n";
  for_each_land_run(g, [&](std::uint32_t ci, std::uint32_t ce, std::uint32_t cj) {
    const double x0 = ax(g.domain().x_min + ci * h);
    const double x1 = ax(g.domain().x_min + ce * h);
    const double y0 = ay(g.domain().y_min + (cj + 1) * h);
    const double y1 = ay(g.domain().y_min + cj * h);
    svg.rect(x0, y0, x1 - x0 + 0.3, y1 - y0 + 0.3, kLandGrey);
  });
  o << "</g>\n";
}

void draw_geo_land(Canvas& svg, const MapPanel& map, const FieldSamples& f, const GridGraph* graph) {
  const bool field_land = f.has_field_land();
  const bool grid_land = graph && graph->has_land();
  if (!(field_land || grid_land)) return;
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  const Rect& dom = map.view.box;
  const double dy = dom.y_max - dom.y_min;
  const int ncols = f.ncols, nrows = f.nrows;
  const double cw = map.w / ncols, ch = map.h / nrows;
  o << "<g id=\"land\" clip-path=\"url(#map-clip)\" fill=\"" << kLandGrey << "\">\n";
  o << "<g shape-rendering=\"crispEdges\">\n";
  for (int r = 0; r < nrows; ++r) {
    const double y_top = ay(dom.y_min + (r + 1) * dy / nrows);
    const std::size_t row = static_cast<std::size_t>(r) * ncols;
    for (int c = 0; c < ncols;) {
      if (f.kind[row + c] != FieldSamples::kFieldLand) {
        ++c;
        continue;
      }
      int e = c + 1;
      while (e < ncols && f.kind[row + e] == FieldSamples::kFieldLand) ++e;
      o << "<rect x=\"" << px(map.x0 + c * cw) << "\" y=\"" << px(y_top) << "\" width=\""
        << px((e - c) * cw + 0.4) << "\" height=\"" << px(ch + 0.4) << "\"/>\n";
      c = e;
    }
  }
  o << "</g>\n";
  if (grid_land) {
    const GridGraph& g = *graph;
    const double h = g.spacing();
    const Rect& gd = g.domain();
    // a hairline of the fill hides the anti-aliased seams between neighbouring rows
    o << "<g stroke=\"" << kLandGrey << "\" stroke-width=\"0.5\" stroke-linejoin=\"round\">\n";
    for_each_land_run(g, [&](std::uint32_t ci, std::uint32_t ce, std::uint32_t cj) {
      // lower edge west to east, upper edge back, through every cell corner
      svg::Points pts;
      bool ok = true;
      for (int side = 0; side < 2 && ok; ++side) {
        const double y = gd.y_min + (cj + side) * h;
        for (std::uint32_t k = 0; k <= ce - ci && ok; ++k) {
          const std::uint32_t ck = side == 0 ? ci + k : ce - k;
          double u = 0.0, w = 0.0;
          ok = map.view.to_map(Vec2{gd.x_min + ck * h, y}, u, w);
          pts.emplace_back(ax(u), ay(w));
        }
      }
      if (ok) o << "<polygon points=\"" << points_attr(pts) << "\"/>\n";
    });
    o << "</g>\n";
  }
  o << "</g>\n";
}

namespace {

/// The keep-out layer's zones (`shapes`) and their labels (`labels`), in one group.
void keep_out_layer(Canvas& svg, const MapPanel& map, const KeepOutSet& zones, const GeoFrame* geo,
                    bool shapes, bool labels) {
  if (zones.empty()) return;
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  o << "<g id=\"" << (shapes ? "keep-out" : "keep-out-labels") << "\" clip-path=\"url(#map-clip)\">\n";
  if (shapes)
    o << "<defs><pattern id=\"keep-out-hatch\" patternUnits=\"userSpaceOnUse\" width=\"7\" "
       "height=\"7\" patternTransform=\"rotate(45)\"><rect width=\"7\" height=\"7\" "
       "fill=\"#ffffff\" fill-opacity=\"0.25\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"7\" "
       "stroke=\"#b0006a\" stroke-width=\"2\"/></pattern></defs>\n";
  auto when = [geo](double t) {
    if (!std::isfinite(t)) return std::string(t < 0 ? "always" : "ever");
    if (geo == nullptr) return human(t);
    std::string s = utc_text(*geo, t);
    if (s.size() > 4 && s.compare(s.size() - 4, 4, ":00Z") == 0) s.replace(s.size() - 4, 4, "Z");
    return s.empty() ? human(t) + " s" : s;
  };
  for (const KeepOutZone& z : zones.zones()) {
    double u_min = kInfinity, u_max = -kInfinity, v_min = kInfinity, v_max = -kInfinity;
    for (const KeepOutPolygon& poly : z.polygons) {
      std::string d;
      auto ring = [&](const std::vector<Vec2>& r) {
        bool first = true;
        for (const Vec2& p : r) {
          double u = 0.0, v = 0.0;
          if (!map.view.to_map(p, u, v)) continue;
          d += (first ? "M" : "L") + px(ax(u)) + "," + px(ay(v));
          first = false;
          u_min = std::min(u_min, u);
          u_max = std::max(u_max, u);
          v_min = std::min(v_min, v);
          v_max = std::max(v_max, v);
        }
        if (!first) d += "Z";
      };
      ring(poly.outer);
      for (const auto& h : poly.holes) ring(h);
      if (d.empty() || !shapes) continue;
      o << "<path d=\"" << d << "\" fill=\"url(#keep-out-hatch)\" fill-rule=\"evenodd\" "
        << "stroke=\"#b0006a\" stroke-width=\"1.6\" stroke-linejoin=\"round\"/>\n";
    }
    if (!(u_min <= u_max) || !labels) continue;
    // Below the zone, so the label never hides what it names: the name (and buffer), then the
    // first closed window.
    std::vector<std::string> lines{z.name};
    if (z.buffer > 0.0) lines.front() += " (+" + human(z.buffer) + (geo ? " m" : "") + " buffer)";
    if (!z.closed.empty()) {
      lines.push_back("closed " + when(z.closed.front().from) + " to " + when(z.closed.front().to));
      if (z.closed.size() > 1) lines.back() += " +" + std::to_string(z.closed.size() - 1) + " more";
    }
    const double cx = ax(0.5 * (u_min + u_max));
    double cy = ay(v_min) + 13.0;
    for (const std::string& line : lines) {
      svg.text(cx, cy, line, "middle", 10.0,
               " font-weight=\"bold\" fill=\"#5c0037\" stroke=\"#ffffff\" stroke-width=\"3\" "
               "paint-order=\"stroke\"");
      cy += 12.0;
    }
  }
  o << "</g>\n";
}

}  // namespace

void draw_keep_out(Canvas& svg, const MapPanel& map, const KeepOutSet& zones, const GeoFrame* geo,
                   bool labels) {
  keep_out_layer(svg, map, zones, geo, true, labels);
}

void draw_keep_out_labels(Canvas& svg, const MapPanel& map, const KeepOutSet& zones,
                          const GeoFrame* geo) {
  keep_out_layer(svg, map, zones, geo, false, true);
}

void draw_grid_boundary(Canvas& svg, const MapPanel& map, const GridGraph& g) {
  const Axis ax = map.ax(), ay = map.ay();
  const Rect& gd = g.domain();
  constexpr int kSteps = 24;
  svg::Points pts;
  const std::array<Vec2, 5> corners{Vec2{gd.x_min, gd.y_min}, Vec2{gd.x_max, gd.y_min},
                                    Vec2{gd.x_max, gd.y_max}, Vec2{gd.x_min, gd.y_max},
                                    Vec2{gd.x_min, gd.y_min}};
  for (std::size_t side = 0; side + 1 < corners.size(); ++side)
    for (int k = 0; k < kSteps; ++k) {
      const Vec2 p = corners[side] + (corners[side + 1] - corners[side]) *
                                         (static_cast<double>(k) / kSteps);
      double u = 0.0, w = 0.0;
      if (map.view.to_map(p, u, w)) pts.emplace_back(ax(u), ay(w));
    }
  if (pts.size() >= 3) {
    svg.out() << "<polygon id=\"grid-boundary\" clip-path=\"url(#map-clip)\" points=\""
              << points_attr(pts) << "\" fill=\"none\" stroke=\"#ffffff\" stroke-width=\"1.2\" "
              << "stroke-dasharray=\"6 4\" stroke-opacity=\"0.9\"/>\n";
  }
}

// ---------------------------------------------------------------------------------------------
// Route, markers, axes, legend

const char* profile_colour(std::size_t k) noexcept {
  static constexpr std::array<const char*, 6> kPalette{"#ff3b30", "#ff9f0a", "#f5f5f5",
                                                       "#ff2dd1", "#64d2ff", "#30d158"};
  return kPalette[k % kPalette.size()];
}

void draw_route(Canvas& svg, const MapPanel& map, const std::vector<Waypoint>& path,
                const std::vector<std::string>* leg_colours) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  svg::Points pts;
  std::vector<int> profile;  // per drawn point: the profile of the leg into it
  for (const Waypoint& w : path) {
    double u = 0.0, v = 0.0;
    if (map.view.to_map(w.position, u, v)) {
      pts.emplace_back(ax(u), ay(v));
      profile.push_back(w.profile);
    }
  }
  const std::string attr = points_attr(pts);
  o << "<g id=\"route\" clip-path=\"url(#map-clip)\" fill=\"none\" stroke-linejoin=\"round\" "
       "stroke-linecap=\"round\">\n";
  o << "<polyline points=\"" << attr << "\" stroke=\"#000000\" stroke-width=\"5\" "
       "stroke-opacity=\"0.85\"/>\n";
  if (leg_colours && !leg_colours->empty() && pts.size() >= 2) {
    // runs of legs in one profile, each one polyline in its colour
    std::size_t k = 1;
    while (k < pts.size()) {
      const int p = profile[k];
      std::size_t e = k + 1;
      while (e < pts.size() && profile[e] == p) ++e;
      const svg::Points run(pts.begin() + static_cast<std::ptrdiff_t>(k - 1),
                            pts.begin() + static_cast<std::ptrdiff_t>(e));
      const std::string colour =
          p >= 0 && static_cast<std::size_t>(p) < leg_colours->size() ? (*leg_colours)[p] : kRouteRed;
      o << "<polyline class=\"leg\" data-profile=\"" << p << "\" points=\"" << points_attr(run)
        << "\" stroke=\"" << colour << "\" stroke-width=\"2.6\"/>\n";
      k = e;
    }
  } else {
    o << "<polyline points=\"" << attr << "\" stroke=\"" << kRouteRed
      << "\" stroke-width=\"2.6\"/>\n";
  }
  if (pts.size() <= 400) {
    o << "<g fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"0.6\">\n";
    for (std::size_t k = 1; k + 1 < pts.size(); ++k)
      o << "<circle cx=\"" << px(pts[k].first) << "\" cy=\"" << px(pts[k].second)
        << "\" r=\"1.7\"/>\n";
    o << "</g>\n";
  }
  o << "</g>\n";
}

void draw_start_goal(Canvas& svg, const MapPanel& map, const Vec2& start, const Vec2& goal) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  double su = 0.0, sv = 0.0;
  if (map.view.to_map(start, su, sv)) {
    o << "<circle id=\"start\" cx=\"" << px(ax(su)) << "\" cy=\"" << px(ay(sv))
      << "\" r=\"6.5\" fill=\"#ffffff\" stroke=\"#000000\" "
      << "stroke-width=\"2\"/>\n";
  }
  double gu = 0.0, gv = 0.0;
  if (map.view.to_map(goal, gu, gv)) {
    o << "<polygon id=\"goal\" points=\"" << star_points(ax(gu), ay(gv), 10.0, 4.2)
      << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1.6\" "
         "stroke-linejoin=\"round\"/>\n";
  }
}

void draw_leg_currents(Canvas& svg, const MapPanel& map, const std::vector<Waypoint>& path,
                       const std::vector<const CurrentField*>& fields, double cmax) {
  if (path.size() < 2 || fields.empty() || !(cmax > 0.0)) return;
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  auto mid = [](const Interval& a) { return 0.5 * (a.lo + a.hi); };
  constexpr double kSpacingPx = 44.0, kMinLenPx = 11.0, kMaxLenPx = 32.0, kOffsetPx = 13.0;
  o << "<g id=\"leg-currents\" clip-path=\"url(#map-clip)\" fill=\"#000000\" stroke=\"#ffffff\" "
       "stroke-width=\"0.9\" stroke-linejoin=\"round\">\n";
  double since_px = kSpacingPx;  // distance from the last arrow's leg middle; the first leg gets one
  double prev_half_px = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Waypoint& a = path[k - 1];
    const Waypoint& b = path[k];
    double ua = 0.0, va = 0.0, ub = 0.0, vb = 0.0;
    if (!map.view.to_map(a.position, ua, va) || !map.view.to_map(b.position, ub, vb)) continue;
    const double half_px = 0.5 * std::hypot(ax(ub) - ax(ua), ay(vb) - ay(va));
    since_px += prev_half_px + half_px;
    prev_half_px = half_px;
    if (since_px < kSpacingPx) continue;
    const Vec2 m = 0.5 * (a.position + b.position);
    const double t = 0.5 * (mid(a.arrival) + a.hold + mid(b.arrival));
    const CurrentField* f =
        b.profile >= 0 && static_cast<std::size_t>(b.profile) < fields.size() ? fields[b.profile] : fields[0];
    Vec2 c{0.0, 0.0};
    double um = 0.0, vm = 0.0;
    if (!f || !std::isfinite(t) || f->velocity(m.x(), m.y(), t, c) != FieldStatus::ok ||
        !finite_point(c) || !map.view.to_map(m, um, vm))
      continue;
    double du = 0.0, dv = 0.0;
    // at least kMinLenPx so the direction shows however weak the current
    const double len = kMinLenPx + (kMaxLenPx - kMinLenPx) * std::min(1.0, c.norm() / cmax);
    if (!map_direction(map.view, m.x(), m.y(), vm, c, du, dv) || !(c.norm() > 1e-9)) continue;
    const double dn = std::hypot(du, dv);
    if (!(dn > 0.0)) continue;
    // beside the leg (to the left of the direction of travel), not over it
    double lx = ax(ub) - ax(ua), ly = ay(vb) - ay(va);
    const double ln = std::hypot(lx, ly);
    double ox = 0.0, oy = 0.0;
    if (ln > 0.0) {
      lx /= ln;
      ly /= ln;
      ox = ly * kOffsetPx;
      oy = -lx * kOffsetPx;
    }
    o << "<polygon points=\""
      << points_attr(arrow_points(ax(um) + ox, ay(vm) + oy, du / dn, -dv / dn, len, 1.2)) << "\"/>\n";
    since_px = 0.0;
  }
  o << "</g>\n";
}

void draw_goto_markers(Canvas& svg, const MapPanel& map, const std::vector<Vec2>& goto_m) {
  if (goto_m.empty()) return;
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  o << "<g id=\"goto\" font-size=\"9\" font-weight=\"bold\" text-anchor=\"middle\">\n";
  for (std::size_t k = 0; k < goto_m.size(); ++k) {
    double u = 0.0, v = 0.0;
    if (!map.view.to_map(goto_m[k], u, v)) continue;
    double x = ax(u), y = ay(v);
    const bool goal = k + 1 == goto_m.size();
    if (goal) {  // beside the goal's star, not over it
      x += 15.0;
      y -= 13.0;
    }
    o << "<circle class=\"goto\" cx=\"" << px(x) << "\" cy=\"" << px(y)
      << "\" r=\"7.5\" fill=\"#0b3d91\" stroke=\"#ffffff\" stroke-width=\"1.4\"/>\n";
    o << "<text x=\"" << px(x) << "\" y=\"" << px(y + 3.2) << "\" fill=\"#ffffff\">" << k
      << "</text>\n";
  }
  o << "</g>\n";
}

std::string dms_label(double deg, bool is_lat, bool whole_degrees) {
  if (!std::isfinite(deg)) return "?";
  const char hemi = is_lat ? (deg > 0 ? 'N' : 'S') : (deg > 0 ? 'E' : 'W');
  long total_min = std::lround(std::abs(deg) * 60.0);
  const long d = total_min / 60, m = total_min % 60;
  std::string s = std::to_string(d) + "\u00b0";
  if (!whole_degrees || m != 0) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%02ld", m);
    s += std::string(buf) + "\u2032";
  }
  if (total_min != 0) s += hemi;
  return s;
}

GeoTicks geo_ticks(double lo, double hi, int target) {
  GeoTicks t;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || hi <= lo) return t;
  static constexpr std::array<double, 13> kStepsMin{1, 2, 5, 10, 15, 20, 30, 60, 120, 300, 600, 900, 1800};
  double step_min = kStepsMin.back();
  for (const double st : kStepsMin) {
    const double n = std::floor(hi * 60.0 / st + 1e-9) - std::ceil(lo * 60.0 / st - 1e-9) + 1;
    if (n <= std::max(target, 2)) {
      step_min = st;
      break;
    }
  }
  t.whole_degrees = step_min >= 60.0;
  for (double k = std::ceil(lo * 60.0 / step_min - 1e-9); k * step_min <= hi * 60.0 + 1e-9; k += 1.0)
    t.values.push_back(k * step_min / 60.0);
  return t;
}

void draw_graticule(Canvas& svg, const MapPanel& map) {
  if (!map.view.geo) return;
  const Axis ax = map.ax(), ay = map.ay();
  const Rect& b = map.view.box;
  auto& o = svg.out();
  o << "<g id=\"graticule\" clip-path=\"url(#map-clip)\" stroke=\"#ffffff\" stroke-opacity=\"0.45\" "
       "stroke-width=\"0.7\">\n";
  for (const double v : geo_ticks(b.x_min, b.x_max, std::max(3, static_cast<int>(map.w / 90))).values)
    svg.line(ax(v), map.y0, ax(v), map.y1(), "#ffffff", 0.7);
  for (const double v : geo_ticks(b.y_min, b.y_max, std::max(3, static_cast<int>(map.h / 70))).values)
    svg.line(map.x0, ay(v), map.x1(), ay(v), "#ffffff", 0.7);
  o << "</g>\n";
}

double draw_scale_and_north(Canvas& svg, const MapPanel& map) {
  if (!map.view.geo) return 0.0;
  auto& o = svg.out();
  const Rect& b = map.view.box;
  const double lat_mid_rad = 0.5 * (b.y_min + b.y_max) * kPi / 180.0;
  const double km_per_px = (b.x_max - b.x_min) * 111.195 * std::cos(lat_mid_rad) / map.w;
  if (!(km_per_px > 0.0) || !std::isfinite(km_per_px)) return 0.0;
  // the largest 1, 2, 5 x 10^n km no longer than a fifth of the map
  const double target_km = 0.2 * map.w * km_per_px;
  const double p10 = std::pow(10.0, std::floor(std::log10(target_km)));
  double len_km = p10;
  for (const double m : {2.0, 5.0, 10.0})
    if (m * p10 <= target_km) len_km = m * p10;
  const double len_px = len_km / km_per_px;
  const double x0 = map.x0 + 14.0, y0 = map.y1() - 16.0;
  o << "<g id=\"scale-bar\">\n";
  svg.rect(x0 - 8, y0 - 20, len_px + 44, 30, "#ffffff", " fill-opacity=\"0.8\" rx=\"3\"");
  for (int k = 0; k < 4; ++k)
    svg.rect(x0 + k * len_px / 4, y0 - 3, len_px / 4, 6, k % 2 == 0 ? "#000000" : "#ffffff",
             " stroke=\"#000000\" stroke-width=\"0.8\"");
  svg.text(x0, y0 - 7, "0", "middle", 10.0);
  svg.text(x0 + len_px, y0 - 7, human(len_km) + " km", "start", 10.0);
  o << "</g>\n";
  // north arrow, upper right inside the map
  const double nx = map.x1() - 22.0, ny = map.y0 + 16.0;
  o << "<g id=\"north-arrow\">\n";
  svg.rect(nx - 13, ny - 8, 26, 44, "#ffffff", " fill-opacity=\"0.8\" rx=\"3\"");
  o << "<polygon points=\"" << px(nx) << ',' << px(ny + 4) << ' ' << px(nx + 7) << ',' << px(ny + 30)
    << ' ' << px(nx) << ',' << px(ny + 24) << "\" fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  o << "<polygon points=\"" << px(nx) << ',' << px(ny + 4) << ' ' << px(nx - 7) << ',' << px(ny + 30)
    << ' ' << px(nx) << ',' << px(ny + 24) << "\" fill=\"#000000\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  svg.text(nx, ny + 3, "N", "middle", 10.0, " font-weight=\"bold\"");
  o << "</g>\n";
  return len_km;
}

void draw_map_axes(Canvas& svg, const MapPanel& map) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  const Rect& dom = map.view.box;
  const bool geo = map.view.geo != nullptr;
  const double map_x0 = map.x0, map_x1 = map.x1(), map_y0 = map.y0, map_y1 = map.y1();
  o << "<rect x=\"" << px(map_x0) << "\" y=\"" << px(map_y0) << "\" width=\"" << px(map.w)
    << "\" height=\"" << px(map.h) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  if (geo) {
    const GeoTicks tx = geo_ticks(dom.x_min, dom.x_max, std::max(3, static_cast<int>(map.w / 90)));
    for (const double v : tx.values) {
      const double x = ax(v);
      svg.line(x, map_y1, x, map_y1 + 5, "#000000", 1);
      svg.text(x, map_y1 + 18, dms_label(v, false, tx.whole_degrees), "middle", 11.0);
    }
    svg.text(0.5 * (map_x0 + map_x1), map_y1 + 36, "longitude", "middle", 12.0);
    const GeoTicks ty = geo_ticks(dom.y_min, dom.y_max, std::max(3, static_cast<int>(map.h / 70)));
    for (const double v : ty.values) {
      const double y = ay(v);
      svg.line(map_x0 - 5, y, map_x0, y, "#000000", 1);
      svg.text(map_x0 - 8, y + 4, dms_label(v, true, ty.whole_degrees), "end", 11.0);
    }
  } else {
    const Ticks tx = nice_ticks(dom.x_min, dom.x_max, std::max(3, static_cast<int>(map.w / 80)));
    for (const double v : tx.values) {
      const double x = ax(v);
      svg.line(x, map_y1, x, map_y1 + 5, "#000000", 1);
      svg.text(x, map_y1 + 18, tick_label(v, tx), "middle", 11.0);
    }
    svg.text(0.5 * (map_x0 + map_x1), map_y1 + 36, "x (east)", "middle", 12.0);
    const Ticks ty = nice_ticks(dom.y_min, dom.y_max, std::max(3, static_cast<int>(map.h / 70)));
    for (const double v : ty.values) {
      const double y = ay(v);
      svg.line(map_x0 - 5, y, map_x0, y, "#000000", 1);
      svg.text(map_x0 - 8, y + 4, tick_label(v, ty), "end", 11.0);
    }
  }
  const double ly = 0.5 * (map_y0 + map_y1);
  const double lx = geo ? 12.0 : 18.0;  // degree-and-minute labels are wider
  o << "<text x=\"" << px(lx) << "\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
    << "transform=\"rotate(-90 " << px(lx) << ' ' << px(ly) << ")\">"
    << (geo ? "latitude" : "y (north)") << "</text>\n";
}

double draw_colour_bar(Canvas& svg, const MapPanel& map, double cmax, const std::string& label,
                       double label_dx) {
  auto& o = svg.out();
  const double bx = map.x1() + 22, bw = 16;
  const double by0 = map.y0 + 24, bh = std::min(260.0, std::max(90.0, map.h - 150.0));
  svg.text(bx + label_dx, map.y0 + 8, label, "start", 11.0);
  const int steps = 64;
  o << "<g shape-rendering=\"crispEdges\">\n";
  for (int k = 0; k < steps; ++k) {
    const double s = (k + 0.5) / steps;
    const double y = by0 + bh - (k + 1) * bh / steps;
    svg.rect(bx, y, bw, bh / steps + 0.4, viridis(s));
  }
  o << "</g>\n";
  o << "<rect x=\"" << px(bx) << "\" y=\"" << px(by0) << "\" width=\"" << px(bw)
    << "\" height=\"" << px(bh) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"0.8\"/>\n";
  const Ticks tc = nice_ticks(0.0, cmax, 5);
  for (const double v : tc.values) {
    const double y = by0 + bh - v / cmax * bh;
    svg.line(bx + bw, y, bx + bw + 4, y, "#000000", 1);
    svg.text(bx + bw + 7, y + 4, tick_label(v, tc), "start", 11.0);
  }
  return by0 + bh;
}

double draw_legend(Canvas& svg, double bx, double y, const LegendItems& it) {
  auto& o = svg.out();
  double ly = y;
  auto legend_text = [&](const std::string& t) { svg.text(bx + 26, ly + 4, t, "start", 11.0); };
  auto route_line = [&](const std::string& colour) {
    o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
      << "\" y2=\"" << px(ly) << "\" stroke=\"#000000\" stroke-width=\"5\" "
      << "stroke-linecap=\"round\"/>\n";
    o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
      << "\" y2=\"" << px(ly) << "\" stroke=\"" << colour << "\" stroke-width=\"2.6\" "
      << "stroke-linecap=\"round\"/>\n";
  };
  if (it.dive_bands.empty()) {
    route_line(kRouteRed);
    legend_text("route");
  } else {
    svg.text(bx - 2, ly + 4, "route, by dive band:", "start", 11.0);
    for (const auto& [label, colour] : it.dive_bands) {
      ly += 18;
      route_line(colour);
      legend_text(label);
    }
  }
  ly += 20;
  o << "<circle cx=\"" << px(bx + 9) << "\" cy=\"" << px(ly) << "\" r=\"5.5\" fill=\"#ffffff\" "
    << "stroke=\"#000000\" stroke-width=\"2\"/>\n";
  legend_text("start");
  ly += 20;
  o << "<polygon points=\"" << star_points(bx + 9, ly, 8.0, 3.4)
    << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1.3\"/>\n";
  legend_text("goal");
  if (it.goto_points) {
    ly += 20;
    o << "<circle cx=\"" << px(bx + 9) << "\" cy=\"" << px(ly) << "\" r=\"7\" fill=\"#0b3d91\" "
      << "stroke=\"#ffffff\" stroke-width=\"1.2\"/>\n";
    svg.text(bx + 9, ly + 3.2, "0", "middle", 9.0, " font-weight=\"bold\" fill=\"#ffffff\"");
    legend_text("goto waypoint Gn");
  }
  ly += 20;
  svg.rect(bx + 2, ly - 6, 14, 12, svg::kLandFill,
           " stroke=\"#4d3f22\" stroke-width=\"1\"");
  legend_text(it.geographic ? "land, coastline" : "land (grid)");
  ly += 20;
  svg.rect(bx + 2, ly - 6, 14, 12, kNoDataGrey, " stroke=\"#000000\" stroke-width=\"0.5\"");
  legend_text("no current data");
  ly += 20;
  o << "<polygon points=\"" << points_attr(arrow_points(bx + 9, ly, 1.0, 0.0, 18.0, 0.8))
    << "\" fill=\"#ffffff\" stroke=\"#1a1a1a\" stroke-width=\"0.6\"/>\n";
  legend_text("current at departure");
  if (it.leg_currents) {
    ly += 20;
    o << "<polygon points=\"" << points_attr(arrow_points(bx + 9, ly, 1.0, 0.0, 18.0, 1.1))
      << "\" fill=\"#000000\" stroke=\"#ffffff\" stroke-width=\"0.9\"/>\n";
    legend_text("leg current, as flown");
  }
  if (it.planning_grid) {
    ly += 20;
    o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
      << "\" y2=\"" << px(ly) << "\" stroke=\"#555555\" stroke-width=\"1.4\" "
      << "stroke-dasharray=\"6 4\"/>\n";
    legend_text("planning grid");
  }
  if (it.keep_out) {
    ly += 20;
    svg.rect(bx + 2, ly - 6, 14, 12, "url(#keep-out-hatch)",
             " stroke=\"#b0006a\" stroke-width=\"1.4\"");
    legend_text("keep-out zone");
  }
  return ly + 14;
}

void draw_legend(Canvas& svg, double bx, double y, bool geo, bool planning_grid, bool keep_out) {
  LegendItems it;
  it.geographic = geo;
  it.planning_grid = planning_grid;
  it.keep_out = keep_out;
  draw_legend(svg, bx, y, it);
}

bool position_at(const std::vector<Waypoint>& path, double t, Vec2& out) {
  if (path.empty()) return false;
  auto mid = [](const Interval& a) { return 0.5 * (a.lo + a.hi); };
  out = path.front().position;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double t0 = mid(path[k - 1].arrival) + path[k - 1].hold, t1 = mid(path[k].arrival);
    if (!(std::isfinite(t0) && std::isfinite(t1))) continue;
    if (t < t0) return true;  // before this leg: where the last one ended (or the start)
    if (t <= t1) {
      const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
      out = path[k - 1].position + f * (path[k].position - path[k - 1].position);
      return true;
    }
    out = path[k].position;
  }
  return true;
}

double draw_small_multiples(Canvas& svg, const MapPanel& map, double x0, double y0, double w,
                            const CurrentField* field, const std::vector<Ring>& land,
                            const std::vector<Waypoint>& path, const std::vector<double>& times,
                            const std::vector<std::string>& labels, double cmax) {
  if (times.empty() || !(w > 0.0) || !(map.w > 0.0)) return 0.0;
  auto& o = svg.out();
  const double gap = 14.0;
  const std::size_t n = times.size();
  const double pw = (w - gap * static_cast<double>(n - 1)) / static_cast<double>(n);
  const double s = pw / map.w;  // each panel is the map scaled by s
  const double ph = map.h * s;
  const Axis ax = map.ax(), ay = map.ay();
  svg::Points route;
  for (const Waypoint& wp : path) {
    double u = 0.0, v = 0.0;
    if (map.view.to_map(wp.position, u, v)) route.emplace_back(ax(u), ay(v));
  }
  o << "<g id=\"small-multiples\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    const double px0 = x0 + static_cast<double>(k) * (pw + gap);
    FieldSamples f = sample_field(field, map.view, times[k], 36, 10);
    f.cmax = cmax;
    f.arrows.erase(std::remove_if(f.arrows.begin(), f.arrows.end(),
                                  [&land](const FieldSamples::Arrow& a) { return inside_rings(land, a.u, a.v); }),
                   f.arrows.end());
    o << "<g class=\"snapshot\" transform=\"translate(" << px(px0 - map.x0 * s) << ' '
      << px(y0 - map.y0 * s) << ") scale(" << svg::fixed(s, 5) << ")\">\n";
    draw_speed(svg, map, f);
    draw_land(svg, map, land);
    draw_arrows(svg, map, f);
    if (route.size() >= 2) {
      const double lw = 1.6 / s;
      o << "<polyline points=\"" << points_attr(route) << "\" fill=\"none\" stroke=\"#000000\" "
        << "stroke-width=\"" << px(lw * 1.9) << "\" stroke-opacity=\"0.7\" stroke-linejoin=\"round\"/>\n";
      o << "<polyline points=\"" << points_attr(route) << "\" fill=\"none\" stroke=\"" << kRouteRed
        << "\" stroke-width=\"" << px(lw) << "\" stroke-linejoin=\"round\"/>\n";
    }
    Vec2 at{0.0, 0.0};
    double u = 0.0, v = 0.0;
    if (position_at(path, times[k], at) && map.view.to_map(at, u, v)) {
      o << "<circle class=\"glider\" cx=\"" << px(ax(u)) << "\" cy=\"" << px(ay(v)) << "\" r=\""
        << px(4.5 / s) << "\" fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"" << px(1.5 / s)
        << "\"/>\n";
    }
    o << "<rect x=\"" << px(map.x0) << "\" y=\"" << px(map.y0) << "\" width=\"" << px(map.w)
      << "\" height=\"" << px(map.h) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\""
      << px(1.0 / s) << "\"/>\n";
    o << "</g>\n";
    svg.text(px0, y0 - 5, k < labels.size() ? labels[k] : std::string(), "start", 10.5);
  }
  o << "</g>\n";
  return ph;
}

// ---------------------------------------------------------------------------------------------
// Title and interval panel

void draw_title(Canvas& svg, double x, const std::string& title, double title_size,
                const std::string& summary, const std::vector<TextLine>& details) {
  svg.text(x, 26, title, "start", title_size, " font-weight=\"bold\"");
  svg.text(x, 46, summary, "start", 12.0, " fill=\"#333333\"");
  for (std::size_t k = 0; k < details.size(); ++k) {
    const std::string fill = " fill=\"" + std::string(details[k].second) + "\"";
    svg.text(x, 63 + 15.0 * static_cast<double>(k), details[k].first, "start", 11.0, fill.c_str());
  }
}

std::vector<UtcTick> utc_ticks(const GeoFrame& geo, double t0_s, double t1_s, int target) {
  std::vector<UtcTick> out;
  if (!(std::isfinite(t0_s) && std::isfinite(t1_s)) || t1_s < t0_s) return out;
  const double u0 = geo.epoch_unix_s + t0_s, u1 = geo.epoch_unix_s + t1_s;
  if (!(u0 >= kUtcMin_unix_s && u1 <= kUtcMax_unix_s)) return out;
  static constexpr std::array<double, 7> kStepsH{1, 2, 3, 6, 12, 24, 48};
  double step_s = kStepsH.back() * 3600.0;
  for (const double h : kStepsH) {
    const double st = h * 3600.0;
    if (std::floor(u1 / st) - std::ceil(u0 / st) + 1 <= std::max(target, 2)) {
      step_s = st;
      break;
    }
  }
  static constexpr std::array<const char*, 12> kMonths{"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                                       "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  for (double u = std::ceil(u0 / step_s) * step_s; u <= u1 + 1e-6; u += step_s) {
    const std::time_t tt = static_cast<std::time_t>(std::llround(u));
    std::tm tm{};
    if (!gmtime_r(&tt, &tm)) continue;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s %d %02dZ", kMonths[static_cast<std::size_t>(tm.tm_mon) % 12],
                  tm.tm_mday, tm.tm_hour);
    out.push_back({u - geo.epoch_unix_s, buf});
  }
  return out;
}

void draw_interval_panel(Canvas& svg, double panel_x0, double panel_x1, double py0, double panel_h,
                         const std::vector<Waypoint>& path, double depart_time, const GeoFrame* geo) {
  auto& o = svg.out();
  // a no-break space keeps a value and its unit on one line
  const std::string nbsp = "\u00a0";
  const double py1 = py0 + panel_h;
  // Geographic: hours after the departure (times are seconds); planar: the field's own time.
  const double t0_s = std::isfinite(depart_time) ? depart_time : 0.0;
  auto tv = [geo, t0_s](double time) { return geo ? (time - t0_s) / 3600.0 : time; };
  std::string panel_title = "arrival interval [t\u2212, t+] at each waypoint";
  if (geo) panel_title += " (UTC; departure " + utc_or_unknown(*geo, t0_s) + ")";
  svg.text(panel_x0, py0 - 12, panel_title, "start", 13.0, " font-weight=\"bold\"");
  std::vector<std::size_t> idx;  // waypoints with finite intervals
  double tlo = kInfinity, thi = -kInfinity, wmax = 0.0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Interval& a = path[k].arrival;
    if (!(std::isfinite(a.lo) && std::isfinite(a.hi))) continue;
    idx.push_back(k);
    tlo = std::min(tlo, tv(a.lo));
    thi = std::max(thi, tv(a.hi));
    wmax = std::max(wmax, tv(a.hi) - tv(a.lo));
  }
  if (idx.empty()) {
    o << "<rect x=\"" << px(panel_x0) << "\" y=\"" << px(py0) << "\" width=\""
      << px(panel_x1 - panel_x0) << "\" height=\"" << px(panel_h)
      << "\" fill=\"#f4f4f4\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
    svg.text(0.5 * (panel_x0 + panel_x1), 0.5 * (py0 + py1), "no route: no arrival intervals",
             "middle", 14.0, " fill=\"#555\"");
    return;
  }
  if (std::isfinite(depart_time)) tlo = std::min(tlo, tv(depart_time));
  if (thi <= tlo) {
    thi = tlo + std::max(1.0, std::abs(tlo) * 1e-3);
  }
  const double pad = 0.04 * (thi - tlo);
  const Ticks tt = nice_ticks(tlo - pad, thi + pad, 5);
  double y_lo = tlo - pad, y_hi = thi + pad;
  if (!tt.values.empty()) {
    const double step = tt.values.size() >= 2 ? tt.values[1] - tt.values[0] : 1.0;
    y_lo = std::min(y_lo, std::floor(tlo / step) * step);
    y_hi = std::max(y_hi, std::ceil(thi / step) * step);
  }
  const Ticks ty = nice_ticks(y_lo, y_hi, 5);
  const double n_last = static_cast<double>(std::max<std::size_t>(path.size() - 1, 1));
  const double inset = 10.0;
  const Axis px_axis{0.0, n_last, panel_x0 + inset, panel_x1 - inset};
  const Axis pt_axis{y_lo, y_hi, py1, py0};

  o << "<rect x=\"" << px(panel_x0) << "\" y=\"" << px(py0) << "\" width=\""
    << px(panel_x1 - panel_x0) << "\" height=\"" << px(panel_h)
    << "\" fill=\"#ffffff\" stroke=\"none\"/>\n";
  // Geographic: UTC on the left (whole hours), hours after departure on the right.
  std::vector<UtcTick> utc;
  if (geo) utc = utc_ticks(*geo, t0_s + y_lo * 3600.0, t0_s + y_hi * 3600.0, 6);
  if (geo && !utc.empty()) {
    for (const UtcTick& u : utc) {  // light grid
      const double y = pt_axis(tv(u.t_s));
      svg.line(panel_x0, y, panel_x1, y, u.label.find(" 00Z") != std::string::npos ? "#c4c4c4" : "#e3e3e3", 1);
    }
  } else {
    for (const double v : ty.values) svg.line(panel_x0, pt_axis(v), panel_x1, pt_axis(v), "#e3e3e3", 1);
  }
  // band between t- and t+
  svg::Points lo_pts, hi_pts;
  for (const std::size_t k : idx) {
    const double x = px_axis(static_cast<double>(k));
    lo_pts.emplace_back(x, pt_axis(tv(path[k].arrival.lo)));
    hi_pts.emplace_back(x, pt_axis(tv(path[k].arrival.hi)));
  }
  svg::Points band = hi_pts;
  band.insert(band.end(), lo_pts.rbegin(), lo_pts.rend());
  o << "<polygon id=\"arrival-band\" points=\"" << points_attr(band)
    << "\" fill=\"#3e4a89\" fill-opacity=\"0.22\" stroke=\"none\"/>\n";
  // one bar per waypoint
  o << "<g stroke=\"#3e4a89\" stroke-width=\"1.2\">\n";
  for (std::size_t m = 0; m < idx.size(); ++m) {
    o << "<line x1=\"" << px(lo_pts[m].first) << "\" y1=\"" << px(lo_pts[m].second)
      << "\" x2=\"" << px(hi_pts[m].first) << "\" y2=\"" << px(hi_pts[m].second) << "\"/>\n";
  }
  o << "</g>\n";
  o << "<polyline id=\"arrival-max\" points=\"" << points_attr(hi_pts)
    << "\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.8\"/>\n";
  o << "<polyline id=\"arrival-min\" points=\"" << points_attr(lo_pts)
    << "\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.8\"/>\n";
  if (idx.size() <= 80) {
    for (std::size_t m = 0; m < idx.size(); ++m) {
      o << "<circle cx=\"" << px(lo_pts[m].first) << "\" cy=\"" << px(lo_pts[m].second)
        << "\" r=\"2.2\" fill=\"#1f77b4\"/>\n";
      o << "<circle cx=\"" << px(hi_pts[m].first) << "\" cy=\"" << px(hi_pts[m].second)
        << "\" r=\"2.2\" fill=\"#d62728\"/>\n";
    }
  }
  // axes
  o << "<rect x=\"" << px(panel_x0) << "\" y=\"" << px(py0) << "\" width=\""
    << px(panel_x1 - panel_x0) << "\" height=\"" << px(panel_h)
    << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  if (geo && !utc.empty()) {
    for (const UtcTick& u : utc) {
      const double y = pt_axis(tv(u.t_s));
      svg.line(panel_x0 - 5, y, panel_x0, y, "#000000", 1);
      svg.text(panel_x0 - 7, y + 4, u.label, "end", 10.0);
    }
    for (const double v : ty.values) {
      svg.line(panel_x1, pt_axis(v), panel_x1 + 5, pt_axis(v), "#000000", 1);
      svg.text(panel_x1 + 8, pt_axis(v) + 4, tick_label(v, ty) + nbsp + "h", "start", 10.0,
               " fill=\"#444444\"");
    }
  } else {
    for (const double v : ty.values) {
      svg.line(panel_x0 - 5, pt_axis(v), panel_x0, pt_axis(v), "#000000", 1);
      svg.text(panel_x0 - 8, pt_axis(v) + 4, tick_label(v, ty), "end", 11.0);
    }
  }
  const Ticks tx = nice_ticks(0.0, n_last, std::min(10, static_cast<int>(n_last)));
  for (const double v : tx.values) {
    if (std::abs(v - std::round(v)) > 1e-9) continue;  // integer waypoint indices only
    svg.line(px_axis(v), py1, px_axis(v), py1 + 5, "#000000", 1);
    svg.text(px_axis(v), py1 + 18, fixed(v, 0), "middle", 11.0);
  }
  if (geo) svg.text(panel_x0, py1 + 36, "waypoint index (0 = start)", "start", 12.0);
  else svg.text(0.5 * (panel_x0 + panel_x1), py1 + 36, "waypoint index (0 = start)", "middle", 12.0);
  const double ly = 0.5 * (py0 + py1);
  if (!geo) {
    o << "<text x=\"18\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 18 " << px(ly) << ")\">time</text>\n";
  } else {
    // the right axis: hours after departure
    const double rx = panel_x1 + 52;
    o << "<text x=\"" << px(rx) << "\" y=\"" << px(ly) << "\" font-size=\"11\" text-anchor=\"middle\" "
      << "fill=\"#444444\" transform=\"rotate(90 " << px(rx) << ' ' << px(ly)
      << ")\">hours after departure</text>\n";
    // legend below the panel, right aligned
    const double by = py1 + 36;
    double bx = panel_x1 - 250;
    svg.line(bx, by - 4, bx + 18, by - 4, "#d62728", 2);
    svg.text(bx + 22, by, "t+", "start", 11.0);
    bx += 46;
    svg.line(bx, by - 4, bx + 18, by - 4, "#1f77b4", 2);
    svg.text(bx + 22, by, "t\u2212", "start", 11.0);
    bx += 46;
    svg.text(bx, by, "max spread " + human(wmax) + nbsp + "h", "start", 11.0);
    return;
  }
  // legend and the final spread, which the band may be too thin to show
  const double lx = panel_x1 + 10;
  svg.line(lx, py0 + 10, lx + 18, py0 + 10, "#d62728", 2);
  svg.text(lx + 22, py0 + 14, "t+", "start", 11.0);
  svg.line(lx, py0 + 28, lx + 18, py0 + 28, "#1f77b4", 2);
  svg.text(lx + 22, py0 + 32, "t\u2212", "start", 11.0);
  svg.text(lx, py0 + 58, "max spread", "start", 11.0);
  svg.text(lx, py0 + 72, geo ? human(wmax) + nbsp + "h" : human(wmax), "start", 11.0);
}

}  // namespace meander::plot
