// The layers of plot.svg (moved out of report.cpp's plot_svg; the drawing is unchanged).
#include "apps/plot_layers.hpp"

#include "domain/utc_time.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

FieldSamples sample_field(const CurrentField* field, const MapView& view, double t) {
  const Rect& dom = view.box;
  const double dx = dom.x_max - dom.x_min;
  const double dy = dom.y_max - dom.y_min;
  const double aspect = view.aspect();
  const GeoFrame* geo = view.geo;
  FieldSamples f;
  f.ncols = 120;
  f.nrows = std::clamp(static_cast<int>(std::lround(f.ncols * aspect)), 4, 240);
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
  f.acols = 20;
  f.arows = std::clamp(static_cast<int>(std::lround(f.acols * aspect)), 2, 40);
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
  for (int r = 0; r < nrows; ++r) {
    const double y_top = ay(dom.y_min + (r + 1) * dy / nrows);
    int c = 0;
    while (c < ncols) {
      const double s = f.speed[static_cast<std::size_t>(r) * ncols + c];
      if (std::isnan(s)) {
        ++c;
        continue;
      }
      const std::string colour = viridis(s / f.cmax);
      int e = c + 1;
      while (e < ncols) {
        const double s2 = f.speed[static_cast<std::size_t>(r) * ncols + e];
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

void draw_keep_out(Canvas& svg, const MapPanel& map, const KeepOutSet& zones, const GeoFrame* geo) {
  if (zones.empty()) return;
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  o << "<g id=\"keep-out\" clip-path=\"url(#map-clip)\">\n";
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
      if (d.empty()) continue;
      o << "<path d=\"" << d << "\" fill=\"url(#keep-out-hatch)\" fill-rule=\"evenodd\" "
        << "stroke=\"#b0006a\" stroke-width=\"1.6\" stroke-linejoin=\"round\"/>\n";
    }
    if (!(u_min <= u_max)) continue;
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

void draw_route(Canvas& svg, const MapPanel& map, const std::vector<Waypoint>& path) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  svg::Points pts;
  for (const Waypoint& w : path) {
    double u = 0.0, v = 0.0;
    if (map.view.to_map(w.position, u, v)) pts.emplace_back(ax(u), ay(v));
  }
  const std::string attr = points_attr(pts);
  o << "<g id=\"route\" clip-path=\"url(#map-clip)\" fill=\"none\" stroke-linejoin=\"round\" "
       "stroke-linecap=\"round\">\n";
  o << "<polyline points=\"" << attr << "\" stroke=\"#000000\" stroke-width=\"5\" "
       "stroke-opacity=\"0.85\"/>\n";
  o << "<polyline points=\"" << attr << "\" stroke=\"" << kRouteRed
    << "\" stroke-width=\"2.6\"/>\n";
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

void draw_map_axes(Canvas& svg, const MapPanel& map) {
  auto& o = svg.out();
  const Axis ax = map.ax(), ay = map.ay();
  const Rect& dom = map.view.box;
  const bool geo = map.view.geo != nullptr;
  const double map_x0 = map.x0, map_x1 = map.x1(), map_y0 = map.y0, map_y1 = map.y1();
  o << "<rect x=\"" << px(map_x0) << "\" y=\"" << px(map_y0) << "\" width=\"" << px(map.w)
    << "\" height=\"" << px(map.h) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  const std::string unit = geo ? "\u00b0" : "";
  const Ticks tx = nice_ticks(dom.x_min, dom.x_max, std::max(3, static_cast<int>(map.w / 80)));
  for (const double v : tx.values) {
    const double x = ax(v);
    svg.line(x, map_y1, x, map_y1 + 5, "#000000", 1);
    svg.text(x, map_y1 + 18, tick_label(v, tx) + unit, "middle", 11.0);
  }
  svg.text(0.5 * (map_x0 + map_x1), map_y1 + 36, geo ? "longitude (\u00b0E)" : "x (east)",
           "middle", 12.0);
  const Ticks ty = nice_ticks(dom.y_min, dom.y_max, std::max(3, static_cast<int>(map.h / 70)));
  for (const double v : ty.values) {
    const double y = ay(v);
    svg.line(map_x0 - 5, y, map_x0, y, "#000000", 1);
    svg.text(map_x0 - 8, y + 4, tick_label(v, ty) + unit, "end", 11.0);
  }
  const double ly = 0.5 * (map_y0 + map_y1);
  o << "<text x=\"18\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
    << "transform=\"rotate(-90 18 " << px(ly) << ")\">"
    << (geo ? "latitude (\u00b0N)" : "y (north)") << "</text>\n";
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

void draw_legend(Canvas& svg, double bx, double y, bool geo, bool planning_grid, bool keep_out) {
  auto& o = svg.out();
  double ly = y;
  auto legend_text = [&](const std::string& s) { svg.text(bx + 26, ly + 4, s, "start", 11.0); };
  o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
    << "\" y2=\"" << px(ly) << "\" stroke=\"#000000\" stroke-width=\"5\" "
    << "stroke-linecap=\"round\"/>\n";
  o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
    << "\" y2=\"" << px(ly) << "\" stroke=\"" << kRouteRed << "\" stroke-width=\"2.6\" "
    << "stroke-linecap=\"round\"/>\n";
  legend_text("route");
  ly += 20;
  o << "<circle cx=\"" << px(bx + 9) << "\" cy=\"" << px(ly) << "\" r=\"5.5\" fill=\"#ffffff\" "
    << "stroke=\"#000000\" stroke-width=\"2\"/>\n";
  legend_text("start");
  ly += 20;
  o << "<polygon points=\"" << star_points(bx + 9, ly, 8.0, 3.4)
    << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1.3\"/>\n";
  legend_text("goal");
  ly += 20;
  svg.rect(bx + 2, ly - 6, 14, 12, kLandGrey, " stroke=\"#000000\" stroke-width=\"0.5\"");
  legend_text(geo ? "land" : "land (grid)");
  ly += 20;
  svg.rect(bx + 2, ly - 6, 14, 12, kNoDataGrey, " stroke=\"#000000\" stroke-width=\"0.5\"");
  legend_text("no current data");
  ly += 20;
  o << "<polygon points=\"" << px(bx) << ',' << px(ly - 0.8) << ' ' << px(bx + 11) << ','
    << px(ly - 0.8) << ' ' << px(bx + 11) << ',' << px(ly - 3.5) << ' ' << px(bx + 18) << ','
    << px(ly) << ' ' << px(bx + 11) << ',' << px(ly + 3.5) << ' ' << px(bx + 11) << ','
    << px(ly + 0.8) << ' ' << px(bx) << ',' << px(ly + 0.8)
    << "\" fill=\"#ffffff\" stroke=\"#1a1a1a\" stroke-width=\"0.6\"/>\n";
  legend_text("current");
  if (planning_grid) {
    ly += 20;
    o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
      << "\" y2=\"" << px(ly) << "\" stroke=\"#555555\" stroke-width=\"1.4\" "
      << "stroke-dasharray=\"6 4\"/>\n";
    legend_text("planning grid");
  }
  if (keep_out) {
    ly += 20;
    svg.rect(bx + 2, ly - 6, 14, 12, "url(#keep-out-hatch)",
             " stroke=\"#b0006a\" stroke-width=\"1.4\"");
    legend_text("keep-out zone");
  }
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
  if (geo) panel_title += ", hours after departure " + utc_or_unknown(*geo, t0_s);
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
  for (const double v : ty.values) {  // light grid
    svg.line(panel_x0, pt_axis(v), panel_x1, pt_axis(v), "#e3e3e3", 1);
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
  for (const double v : ty.values) {
    svg.line(panel_x0 - 5, pt_axis(v), panel_x0, pt_axis(v), "#000000", 1);
    svg.text(panel_x0 - 8, pt_axis(v) + 4, tick_label(v, ty), "end", 11.0);
  }
  const Ticks tx = nice_ticks(0.0, n_last, std::min(10, static_cast<int>(n_last)));
  for (const double v : tx.values) {
    if (std::abs(v - std::round(v)) > 1e-9) continue;  // integer waypoint indices only
    svg.line(px_axis(v), py1, px_axis(v), py1 + 5, "#000000", 1);
    svg.text(px_axis(v), py1 + 18, fixed(v, 0), "middle", 11.0);
  }
  svg.text(0.5 * (panel_x0 + panel_x1), py1 + 36, "waypoint index (0 = start)", "middle", 12.0);
  const double ly = 0.5 * (py0 + py1);
  o << "<text x=\"18\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
    << "transform=\"rotate(-90 18 " << px(ly) << ")\">"
    << (geo ? "hours after departure" : "time") << "</text>\n";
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
