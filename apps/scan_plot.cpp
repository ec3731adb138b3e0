// scan.svg: travel time against departure time, the optimum marked.
#include "apps/scan_plot.hpp"

#include "apps/plot_layers.hpp"
#include "apps/svg_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace meander {

namespace {

using svg::Axis;
using svg::human;
using svg::px;

bool finite_interval(const Interval& a) { return std::isfinite(a.lo) && std::isfinite(a.hi); }

}  // namespace

std::string plot_scan_svg(const ScanResult& r, const ScanSettings& s, const GeoFrame* geo_in,
                          const std::string& title) {
  const GeoFrame* geo = geo_in && geo_in->mapping ? geo_in : nullptr;
  const std::string nbsp = "\u00a0";
  constexpr double kWidth = 900.0, kHeight = 520.0;
  constexpr double x0 = 84.0, x1 = kWidth - 40.0, y0 = 92.0, y1 = kHeight - 86.0;
  // Times: geographic seconds shown as UTC (departures) and hours (travel); planar as they are.
  const double scale = geo ? 3600.0 : 1.0;
  const std::string unit = geo ? nbsp + "h" : std::string();

  svg::Canvas svg;
  plot::MapPanel frame;  // the clip path of begin_document: the plotting area
  frame.x0 = x0;
  frame.y0 = y0;
  frame.w = x1 - x0;
  frame.h = y1 - y0;
  plot::begin_document(svg, kWidth, kHeight, frame);
  auto& o = svg.out();

  // Horizontal: the window (and every departure searched).
  double d_lo = s.window_begin, d_hi = s.window_end;
  for (const ScanPoint& p : r.curve) {
    if (!std::isfinite(p.depart)) continue;
    d_lo = std::min(d_lo, p.depart);
    d_hi = std::max(d_hi, p.depart);
  }
  if (!(std::isfinite(d_lo) && std::isfinite(d_hi))) d_lo = d_hi = 0.0;
  if (d_hi <= d_lo) {
    const double pad = std::max(std::abs(d_lo) * 0.01, geo ? 3600.0 : 1.0);
    d_lo -= pad;
    d_hi += pad;
  }
  // Vertical: the travel times [lo, hi] of the departures with a route, padded (not from 0:
  // what matters is how they differ).
  double t_lo = kInfinity, t_hi = -kInfinity;
  std::size_t found = 0;
  for (const ScanPoint& p : r.curve) {
    if (p.status != SearchStatus::found || !finite_interval(p.arrival)) continue;
    ++found;
    t_lo = std::min(t_lo, (p.arrival.lo - p.depart) / scale);
    t_hi = std::max(t_hi, (p.arrival.hi - p.depart) / scale);
  }
  if (!(t_lo <= t_hi)) {
    t_lo = 0.0;
    t_hi = 1.0;
  }
  const double t_pad = t_hi > t_lo ? 0.12 * (t_hi - t_lo) : std::max(0.05 * std::abs(t_hi), 1e-3);
  const double y_bottom = std::max(0.0, t_lo - t_pad), y_top = t_hi + t_pad;
  svg::Ticks ty = svg::nice_ticks(y_bottom, y_top, 6);
  ty.values.erase(std::remove_if(ty.values.begin(), ty.values.end(),
                                 [&](double v) { return v < y_bottom - 1e-12 || v > y_top + 1e-12; }),
                  ty.values.end());
  const Axis ax{d_lo, d_hi, x0, x1};
  const Axis ay{y_bottom, y_top, y1, y0};

  // Title and the optimum in words.
  svg.text(x0, 28, title, "start", 16.0, " font-weight=\"bold\"");
  auto when = [geo](double t) {
    if (!geo) return "t = " + human(t);
    const std::string u = plot::utc_text(*geo, t);
    return u.empty() ? human(t / 3600.0) + " h" : u;
  };
  std::string line = "departure window " + when(s.window_begin) + " to " + when(s.window_end) + ", " +
                     std::to_string(r.curve.size()) + " departures searched, " +
                     std::to_string(found) + " with a route";
  if (r.cancelled) line += " (cancelled)";
  svg.text(x0, 48, line, "start", 12.0, " fill=\"#333333\"");
  const ScanPoint* best = r.best && *r.best < r.curve.size() ? &r.curve[*r.best] : nullptr;
  if (best && finite_interval(best->arrival)) {
    const std::string opt = "optimum: depart " + when(best->depart) + ", travel time [" +
                            human((best->arrival.lo - best->depart) / scale) + ", " +
                            human((best->arrival.hi - best->depart) / scale) + "]" + unit +
                            ", arrival " + when(best->arrival.hi) + " at the latest";
    svg.text(x0, 66, opt, "start", 12.0, " fill=\"#7a5a00\" font-weight=\"bold\"");
  } else {
    svg.text(x0, 66, "no departure in the window has a route", "start", 12.0,
             " fill=\"#a61b1b\" font-weight=\"bold\"");
  }

  // Grid and axes.
  for (const double v : ty.values) svg.line(x0, ay(v), x1, ay(v), "#e3e3e3", 1);
  std::vector<plot::UtcTick> utc;
  if (geo) utc = plot::utc_ticks(*geo, d_lo, d_hi, 8);
  const svg::Ticks tx = svg::nice_ticks(d_lo, d_hi, 8);
  if (geo && !utc.empty()) {
    for (const plot::UtcTick& u : utc) svg.line(ax(u.t_s), y0, ax(u.t_s), y1, "#ececec", 1);
  }
  // the window itself, lightly shaded
  svg.rect(ax(s.window_begin), y0, std::max(ax(s.window_end) - ax(s.window_begin), 1.0), y1 - y0,
           "#3e4a89", " fill-opacity=\"0.05\"");

  if (r.curve.empty()) {
    svg.text(0.5 * (x0 + x1), 0.5 * (y0 + y1), "no departures searched", "middle", 14.0,
             " fill=\"#555555\"");
  }
  // The band between the least and the worst-case travel time, over runs of departures with a
  // route (a departure without one breaks it).
  o << "<g id=\"scan-band\" clip-path=\"url(#map-clip)\">\n";
  std::vector<std::vector<const ScanPoint*>> runs(1);
  for (const ScanPoint& p : r.curve) {
    if (p.status == SearchStatus::found && finite_interval(p.arrival)) {
      runs.back().push_back(&p);
    } else if (!runs.back().empty()) {
      runs.emplace_back();
    }
  }
  for (const auto& run : runs) {
    if (run.empty()) continue;
    svg::Points lo, hi;
    for (const ScanPoint* p : run) {
      lo.emplace_back(ax(p->depart), ay((p->arrival.lo - p->depart) / scale));
      hi.emplace_back(ax(p->depart), ay((p->arrival.hi - p->depart) / scale));
    }
    svg::Points band = hi;
    band.insert(band.end(), lo.rbegin(), lo.rend());
    if (run.size() >= 2) {
      o << "<polygon points=\"" << svg::points_attr(band)
        << "\" fill=\"#3e4a89\" fill-opacity=\"0.22\" stroke=\"none\"/>\n";
      o << "<polyline class=\"travel-max\" points=\"" << svg::points_attr(hi)
        << "\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.8\"/>\n";
      o << "<polyline class=\"travel-min\" points=\"" << svg::points_attr(lo)
        << "\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.8\"/>\n";
    }
    for (std::size_t k = 0; k < run.size(); ++k) {
      svg.line(lo[k].first, lo[k].second, hi[k].first, hi[k].second, "#3e4a89", 1.2);
      o << "<circle cx=\"" << px(hi[k].first) << "\" cy=\"" << px(hi[k].second)
        << "\" r=\"2.6\" fill=\"#d62728\"/>\n";
      o << "<circle cx=\"" << px(lo[k].first) << "\" cy=\"" << px(lo[k].second)
        << "\" r=\"2.6\" fill=\"#1f77b4\"/>\n";
    }
  }
  o << "</g>\n";
  // Departures without a route: crosses on the time axis.
  o << "<g id=\"scan-no-route\" stroke=\"#777777\" stroke-width=\"1.6\">\n";
  for (const ScanPoint& p : r.curve) {
    if (p.status == SearchStatus::found && finite_interval(p.arrival)) continue;
    if (!std::isfinite(p.depart)) continue;
    const double x = ax(p.depart), y = y1 - 8;
    o << "<line x1=\"" << px(x - 4) << "\" y1=\"" << px(y - 4) << "\" x2=\"" << px(x + 4)
      << "\" y2=\"" << px(y + 4) << "\"/><line x1=\"" << px(x - 4) << "\" y1=\"" << px(y + 4)
      << "\" x2=\"" << px(x + 4) << "\" y2=\"" << px(y - 4) << "\"/>\n";
  }
  o << "</g>\n";
  // The optimum.
  if (best && finite_interval(best->arrival)) {
    const double x = ax(best->depart);
    const double y = ay((best->arrival.hi - best->depart) / scale);
    o << "<g id=\"optimum\">\n";
    svg.line(x, y0, x, y1, "#b8860b", 1.4, " stroke-dasharray=\"5 3\"");
    o << "<polygon points=\"" << svg::star_points(x, y, 10.0, 4.2)
      << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1.4\" stroke-linejoin=\"round\"/>\n";
    const bool right = x < 0.7 * (x0 + x1);
    svg.text(right ? x + 14 : x - 14, y0 + 16, "optimum", right ? "start" : "end", 12.0,
             " font-weight=\"bold\" fill=\"#7a5a00\"");
    o << "</g>\n";
  }

  // Frame, ticks, labels.
  o << "<rect x=\"" << px(x0) << "\" y=\"" << px(y0) << "\" width=\"" << px(x1 - x0)
    << "\" height=\"" << px(y1 - y0) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  for (const double v : ty.values) {
    svg.line(x0 - 5, ay(v), x0, ay(v), "#000000", 1);
    svg.text(x0 - 8, ay(v) + 4, svg::tick_label(v, ty), "end", 11.0);
  }
  if (geo && !utc.empty()) {
    for (const plot::UtcTick& u : utc) {
      svg.line(ax(u.t_s), y1, ax(u.t_s), y1 + 5, "#000000", 1);
      svg.text(ax(u.t_s), y1 + 18, u.label, "middle", 10.5);
    }
    for (const plot::UtcTick& u : utc) {  // hours after the first departure
      const double h = (u.t_s - d_lo) / 3600.0;
      svg.text(ax(u.t_s), y1 + 33, "+" + human(h) + nbsp + "h", "middle", 9.5, " fill=\"#555555\"");
    }
    svg.text(0.5 * (x0 + x1), y1 + 54, "departure (UTC; second row: hours after the first departure)",
             "middle", 12.0);
  } else {
    for (const double v : tx.values) {
      svg.line(ax(v), y1, ax(v), y1 + 5, "#000000", 1);
      svg.text(ax(v), y1 + 18, svg::tick_label(v, tx), "middle", 11.0);
    }
    svg.text(0.5 * (x0 + x1), y1 + 40, "departure time", "middle", 12.0);
  }
  const double ly = 0.5 * (y0 + y1);
  o << "<text x=\"22\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
    << "transform=\"rotate(-90 22 " << px(ly) << ")\">"
    << (geo ? "travel time (h)" : "travel time") << "</text>\n";
  // Legend, bottom right.
  const double by = kHeight - 14;
  double bx = x1 - 430;
  svg.line(bx, by - 4, bx + 18, by - 4, "#d62728", 2);
  svg.text(bx + 22, by, "worst case (arrival max)", "start", 11.0);
  bx += 160;
  svg.line(bx, by - 4, bx + 18, by - 4, "#1f77b4", 2);
  svg.text(bx + 22, by, "least (arrival min)", "start", 11.0);
  bx += 130;
  o << "<polygon points=\"" << svg::star_points(bx + 6, by - 4, 7.0, 3.0)
    << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  svg.text(bx + 16, by, "optimum", "start", 11.0);
  bx += 70;
  svg.text(bx, by, "\u00d7 no route", "start", 11.0, " fill=\"#555555\"");
  plot::end_document(svg);
  return svg.str();
}

}  // namespace meander
