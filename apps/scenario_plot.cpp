// scenario.svg: planned against flown, events marked (the layers of plot.svg reused).
#include "apps/scenario_plot.hpp"

#include "apps/plot_layers.hpp"
#include "apps/svg_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meander {

namespace {

using svg::Axis;
using svg::human;
using svg::px;

bool finite_point(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

/// The map's view: geographic the frame's box (else the tracks' box in degrees), planar the
/// domain (else the tracks' box), padded a little when it is the tracks' own.
plot::MapView scenario_view(const ScenarioPlotData& d) {
  plot::MapView view;
  view.geo = d.geo.mapping ? &d.geo : nullptr;
  Rect box{kInfinity, -kInfinity, kInfinity, -kInfinity};
  auto grow = [&](const Vec2& p) {
    double u = 0.0, v = 0.0;
    if (!view.to_map(p, u, v)) return;
    box.x_min = std::min(box.x_min, u);
    box.x_max = std::max(box.x_max, u);
    box.y_min = std::min(box.y_min, v);
    box.y_max = std::max(box.y_max, v);
  };
  const Rect given = view.geo ? Rect{d.geo.lon_min_deg, d.geo.lon_max_deg, d.geo.lat_min_deg,
                                     d.geo.lat_max_deg}
                              : d.domain;
  if (given.valid()) {
    box = given;
  } else {
    grow(d.start);
    grow(d.goal);
    if (d.fallback) grow(*d.fallback);
    for (const auto& p : d.plans)
      for (const Vec2& q : p.path) grow(q);
    for (const auto& q : d.flown) grow(q.p);
    if (!(box.x_min <= box.x_max && box.y_min <= box.y_max)) box = Rect{0.0, 1.0, 0.0, 1.0};
    const double pad = 0.08 * std::max({box.x_max - box.x_min, box.y_max - box.y_min, 1e-6});
    box = Rect{box.x_min - pad, box.x_max + pad, box.y_min - pad, box.y_max + pad};
  }
  view.box = box;
  if (view.geo) {
    const double lat_mid_rad = 0.5 * (box.y_min + box.y_max) * kPi / 180.0;
    view.u_scale = std::max(std::cos(lat_mid_rad), 0.05);
  }
  return view;
}

svg::Points to_pixels(const plot::MapPanel& map, const std::vector<Vec2>& pts) {
  const Axis ax = map.ax(), ay = map.ay();
  svg::Points out;
  for (const Vec2& p : pts) {
    double u = 0.0, v = 0.0;
    if (map.view.to_map(p, u, v)) out.emplace_back(ax(u), ay(v));
  }
  return out;
}

const char* mark_colour(const std::string& kind) {
  if (kind == "forecast") return "#0a84ff";
  if (kind == "fallback") return "#ff9f0a";
  if (kind == "drift_began" || kind == "drift_ended") return "#bf5af2";
  if (kind == "goal") return "#ffd60a";
  if (kind == "fix") return "#8e8e93";
  if (kind == "end") return "#000000";
  return "#5e5e5e";
}

}  // namespace

std::string plot_scenario_svg(const ScenarioPlotData& d) {
  const GeoFrame* geo = d.geo.mapping ? &d.geo : nullptr;
  plot::MapPanel map;
  map.view = scenario_view(d);
  const double aspect = map.view.aspect();
  constexpr double kMarginLeft = 72.0, kMaxMapW = 700.0, kMaxMapH = 560.0, kSideW = 330.0;
  double map_w = std::min(kMaxMapW, kMaxMapH / aspect);
  double map_h = std::max(map_w * aspect, 60.0);
  const double width = kMarginLeft + map_w + kSideW;
  map.x0 = kMarginLeft;
  map.y0 = 78.0;
  map.w = map_w;
  map.h = map_h;
  const double list_h = 40.0 + 15.0 * static_cast<double>(std::min<std::size_t>(d.events.size(), 30));
  const double height = std::max(map.y1() + 56.0, map.y0 + 300.0 + list_h);

  svg::Canvas svg;
  plot::begin_document(svg, width, height, map);
  auto& o = svg.out();
  svg.text(map.x0, 26, "scenario: " + d.title, "start", 16.0, " font-weight=\"bold\"");
  const auto lines = svg::wrap(d.outcome, static_cast<std::size_t>((width - map.x0 - 20) / 6.5));
  for (std::size_t k = 0; k < lines.size() && k < 2; ++k)
    svg.text(map.x0, 46 + 15.0 * static_cast<double>(k), lines[k], "start", 12.0, " fill=\"#333333\"");

  // Background: the current, land, graticule.
  plot::FieldSamples field = plot::sample_field(d.field, map.view, d.field_time);
  const std::vector<plot::Ring> land =
      plot::land_rings(map.view, geo ? d.field : nullptr, d.graph);
  field.arrows.erase(std::remove_if(field.arrows.begin(), field.arrows.end(),
                                    [&land](const plot::FieldSamples::Arrow& a) {
                                      return plot::inside_rings(land, a.u, a.v);
                                    }),
                     field.arrows.end());
  plot::draw_speed(svg, map, field);
  plot::draw_land(svg, map, land);
  if (geo) plot::draw_graticule(svg, map);
  plot::draw_arrows(svg, map, field);

  // The flown track: runs between jumps solid, the jumps dashed.
  o << "<g id=\"flown\" clip-path=\"url(#map-clip)\" fill=\"none\" stroke-linejoin=\"round\" "
       "stroke-linecap=\"round\">\n";
  {
    std::vector<std::vector<Vec2>> runs(1);
    std::vector<std::pair<Vec2, Vec2>> jumps;
    for (std::size_t k = 0; k < d.flown.size(); ++k) {
      const auto& q = d.flown[k];
      if (!finite_point(q.p)) continue;
      if (q.jump && !runs.back().empty()) {
        jumps.emplace_back(runs.back().back(), q.p);
        runs.emplace_back();
      }
      runs.back().push_back(q.p);
    }
    for (const auto& run : runs) {
      const svg::Points pts = to_pixels(map, run);
      if (pts.size() < 2) continue;
      o << "<polyline points=\"" << svg::points_attr(pts)
        << "\" stroke=\"#ffffff\" stroke-width=\"6\" stroke-opacity=\"0.9\"/>\n";
      o << "<polyline class=\"flown\" points=\"" << svg::points_attr(pts)
        << "\" stroke=\"#0040dd\" stroke-width=\"3.4\"/>\n";
    }
    for (const auto& [a, b] : jumps) {
      const svg::Points pts = to_pixels(map, {a, b});
      if (pts.size() == 2)
        o << "<polyline class=\"jump\" points=\"" << svg::points_attr(pts)
          << "\" stroke=\"#0040dd\" stroke-width=\"1.6\" stroke-dasharray=\"3 3\"/>\n";
    }
  }
  o << "</g>\n";
  // Plans: every one followed, over the flown track, the last on top.
  o << "<g id=\"planned\" clip-path=\"url(#map-clip)\" fill=\"none\" stroke-linejoin=\"round\" "
       "stroke-linecap=\"round\">\n";
  for (std::size_t k = 0; k < d.plans.size(); ++k) {
    const auto& p = d.plans[k];
    const svg::Points pts = to_pixels(map, p.path);
    if (pts.size() < 2) continue;
    const bool last = k + 1 == d.plans.size();
    const char* colour = p.to_fallback ? "#ff9f0a" : svg::kRouteRed;
    if (last) {  // over the flown track, which follows it
      o << "<polyline class=\"plan-last\" points=\"" << svg::points_attr(pts) << "\" stroke=\""
        << colour << "\" stroke-width=\"1.4\"/>\n";
    } else {
      o << "<polyline class=\"plan\" points=\"" << svg::points_attr(pts) << "\" stroke=\"" << colour
        << "\" stroke-width=\"1.2\" stroke-opacity=\"0.6\" stroke-dasharray=\"5 3\"/>\n";
    }
  }
  o << "</g>\n";
  plot::draw_start_goal(svg, map, d.start, d.goal);
  if (d.fallback) {
    double u = 0.0, v = 0.0;
    if (map.view.to_map(*d.fallback, u, v)) {
      const double x = map.ax()(u), y = map.ay()(v);
      o << "<rect id=\"fallback\" x=\"" << px(x - 6) << "\" y=\"" << px(y - 6)
        << "\" width=\"12\" height=\"12\" fill=\"#ff9f0a\" stroke=\"#000000\" stroke-width=\"1.6\" "
           "transform=\"rotate(45 "
        << px(x) << ' ' << px(y) << ")\"/>\n";
    }
  }
  // Events: numbered markers; the list beside the map says what each is.
  o << "<g id=\"events\" font-size=\"9\" font-weight=\"bold\" text-anchor=\"middle\">\n";
  std::vector<std::pair<double, double>> placed;  // markers drawn, pixels
  for (std::size_t k = 0; k < d.events.size(); ++k) {
    double u = 0.0, v = 0.0;
    if (!map.view.to_map(d.events[k].p, u, v)) continue;
    const double x = map.ax()(u), y0 = map.ay()(v);
    double y = y0 - 12.0;  // above the point, a tick down to it; stacked when events share it
    while (std::any_of(placed.begin(), placed.end(), [&](const std::pair<double, double>& q) {
      return std::hypot(q.first - x, q.second - y) < 12.0;
    }))
      y -= 15.0;
    placed.emplace_back(x, y);
    if (y0 - y > 13.0) svg.line(x, y + 7, x, y0 - 5, "#000000", 0.8);
    const char* c = mark_colour(d.events[k].kind);
    svg.line(x, y + 7, x, y + 12, "#000000", 1);
    o << "<circle class=\"event\" cx=\"" << px(x) << "\" cy=\"" << px(y) << "\" r=\"7\" fill=\"" << c
      << "\" stroke=\"#ffffff\" stroke-width=\"1.2\"/>\n";
    const bool dark_text = d.events[k].kind == "goal" || d.events[k].kind == "fallback";
    o << "<text x=\"" << px(x) << "\" y=\"" << px(y + 3.2) << "\" fill=\""
      << (dark_text ? "#000000" : "#ffffff") << "\">" << (k + 1) << "</text>\n";
  }
  o << "</g>\n";
  plot::draw_map_axes(svg, map);
  if (geo) plot::draw_scale_and_north(svg, map);

  // Side column: colour bar, legend, event list.
  const double sx = map.x1() + 22;
  double sy = map.y0;
  if (d.field) {
    sy = plot::draw_colour_bar(svg, map, field.cmax, d.field_label, -12) + 26;
  } else {
    sy += 8;
  }
  auto legend_line = [&](const char* colour, double w, const char* dash, const std::string& label) {
    svg.line(sx - 2, sy, sx + 22, sy, colour, w, dash);
    svg.text(sx + 28, sy + 4, label, "start", 11.0);
    sy += 18;
  };
  svg.line(sx - 2, sy, sx + 22, sy, "#b0b0b0", 5.5);
  legend_line("#0040dd", 2.8, "", "flown (simulated glider)");
  legend_line(svg::kRouteRed, 1.4, "", "last plan followed");
  legend_line(svg::kRouteRed, 1.3, " stroke-dasharray=\"5 3\"", "earlier plans");
  legend_line("#ff9f0a", 2.2, "", "plan to the fallback");
  if (d.fallback) {
    o << "<rect x=\"" << px(sx + 4) << "\" y=\"" << px(sy - 5) << "\" width=\"10\" height=\"10\" "
      << "fill=\"#ff9f0a\" stroke=\"#000000\" stroke-width=\"1.4\" transform=\"rotate(45 "
      << px(sx + 9) << ' ' << px(sy) << ")\"/>\n";
    svg.text(sx + 28, sy + 4, "fallback point", "start", 11.0);
    sy += 18;
  }
  sy += 8;
  svg.text(sx - 2, sy, "events", "start", 12.0, " font-weight=\"bold\"");
  sy += 16;
  const std::size_t shown = std::min<std::size_t>(d.events.size(), 30);
  for (std::size_t k = 0; k < shown; ++k) {
    const auto& e = d.events[k];
    o << "<circle cx=\"" << px(sx + 5) << "\" cy=\"" << px(sy - 4) << "\" r=\"6\" fill=\""
      << mark_colour(e.kind) << "\"/>\n";
    const bool dark_text = e.kind == "goal" || e.kind == "fallback";
    svg.text(sx + 5, sy - 1, std::to_string(k + 1), "middle", 8.0,
             dark_text ? " font-weight=\"bold\"" : " font-weight=\"bold\" fill=\"#ffffff\"");
    std::string when = geo ? plot::utc_text(*geo, e.t) : "t=" + human(e.t);
    if (geo && when.size() >= 16) when = when.substr(5, 11) + "Z";  // "06-02T18:00Z"
    std::string text = e.text;
    if (text.size() > 44) {  // cut on a UTF-8 character boundary
      std::size_t cut = 43;
      while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
      text = text.substr(0, cut) + "\u2026";
    }
    svg.text(sx + 16, sy, when + "  " + text, "start", 10.0);
    sy += 15;
  }
  if (d.events.size() > shown)
    svg.text(sx + 16, sy, "+" + std::to_string(d.events.size() - shown) + " more in events.jsonl",
             "start", 10.0, " fill=\"#555555\"");
  plot::end_document(svg);
  return svg.str();
}

}  // namespace meander
