#include "apps/report.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace meander {

namespace {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// route.json

// JSON has no inf or nan: an unreachable arrival is null, never a string or a huge number.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json point_json(const Vec2& p) {
  Json j;
  j["x"] = number(p.x());
  j["y"] = number(p.y());
  return j;
}

Json interval_json(double lo, double hi) {
  Json j;
  j["min"] = number(lo);
  j["max"] = number(hi);
  return j;
}

const char* mode_name(ErrorMode m) noexcept {
  return m == ErrorMode::absolute ? "absolute" : "relative";
}

Json problem_json(const PlanningProblem& problem) {
  Json p;
  p["start"] = point_json(problem.start);
  p["goal"] = point_json(problem.goal);
  p["depart_time"] = number(problem.depart_time);
  p["vehicle_speed"] = number(problem.vehicle_speed);
  p["field"] = problem.field ? Json(problem.field->describe()) : Json(nullptr);
  if (problem.graph) {
    const GridGraph& g = *problem.graph;
    Json grid;
    grid["nx"] = g.nx();
    grid["ny"] = g.ny();
    grid["spacing"] = number(g.spacing());
    grid["connectivity"] = g.connectivity();
    Json domain;
    domain["x_min"] = number(g.domain().x_min);
    domain["x_max"] = number(g.domain().x_max);
    domain["y_min"] = number(g.domain().y_min);
    domain["y_max"] = number(g.domain().y_max);
    grid["domain"] = std::move(domain);
    grid["has_land"] = g.has_land();
    p["grid"] = std::move(grid);
  } else {
    p["grid"] = nullptr;
  }
  const UncertaintyModel& u = problem.uncertainty;
  const ErrorBounds& b = u.bounds();
  Json unc;
  unc["description"] = u.describe();
  unc["current_u"] = number(b.current_u);
  unc["current_v"] = number(b.current_v);
  unc["current_mode"] = mode_name(b.current_mode);
  unc["speed"] = number(b.speed);
  unc["speed_mode"] = mode_name(b.speed_mode);
  unc["parameter_sets"] = u.sets().size();
  p["uncertainty"] = std::move(unc);
  p["dphi_max_deg"] = number(problem.search.dphi_max_rad * 180.0 / kPi);
  return p;
}

// ---------------------------------------------------------------------------------------------
// Locale-independent number formatting for the SVG (snprintf follows LC_NUMERIC).

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "0";
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed,
                               decimals);
  std::string s(buf.data(), r.ptr);
  if (s == "-0" || s == "-0.0" || s == "-0.00") s.erase(0, 1);
  return s;
}

/// SVG coordinate: two decimals are a hundredth of a pixel.
std::string px(double v) {
  std::string s = fixed(v, 2);
  // trim trailing zeros to keep the file small
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  return s.empty() ? "0" : s;
}

/// A human-readable value: about four significant digits, no exponent for ordinary magnitudes
/// (times may be dimensionless ~10 or seconds ~1e5).
std::string human(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  const double a = std::abs(v);
  if (a != 0.0 && (a < 1e-3 || a >= 1e9)) {
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v,
                                 std::chars_format::scientific, 3);
    return std::string(buf.data(), r.ptr);
  }
  int decimals = 0;
  if (a > 0.0) decimals = std::max(0, 3 - static_cast<int>(std::floor(std::log10(a))));
  std::string s = fixed(v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // control characters other than tab/newline are not allowed in XML 1.0
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n') {
          out += ' ';
        } else {
          out += ch;
        }
    }
  }
  return out;
}

/// Splits `text` into lines of at most about `max_chars` characters at spaces.
std::vector<std::string> wrap(const std::string& text, std::size_t max_chars) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!line.empty() && line.size() + 1 + w.size() > max_chars) {
      lines.push_back(line);
      line.clear();
    }
    if (!line.empty()) line += ' ';
    line += w;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// ---------------------------------------------------------------------------------------------
// Colour

struct Rgb {
  double r, g, b;
};

// matplotlib's viridis sampled at 10 evenly spaced points; linear interpolation between them is
// within a few levels of the full 256-entry table and keeps its perceptual uniformity.
constexpr std::array<Rgb, 10> kViridis{{
    {0x44, 0x01, 0x54}, {0x48, 0x28, 0x78}, {0x3e, 0x4a, 0x89}, {0x31, 0x68, 0x8e},
    {0x26, 0x82, 0x8e}, {0x1f, 0x9e, 0x89}, {0x35, 0xb7, 0x79}, {0x6d, 0xcd, 0x59},
    {0xb4, 0xde, 0x2c}, {0xfd, 0xe7, 0x25},
}};

std::string hex(const Rgb& c) {
  static const char* digits = "0123456789abcdef";
  std::string s = "#";
  for (const double ch : {c.r, c.g, c.b}) {
    const int v = std::clamp(static_cast<int>(std::lround(ch)), 0, 255);
    s += digits[v >> 4];
    s += digits[v & 15];
  }
  return s;
}

/// Viridis colour of s in [0, 1], quantised to 64 levels so neighbouring raster cells of the
/// same colour can be merged into one rect.
std::string viridis(double s) {
  if (!std::isfinite(s)) s = 0.0;
  s = std::clamp(s, 0.0, 1.0);
  s = std::round(s * 63.0) / 63.0;
  const double x = s * static_cast<double>(kViridis.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), kViridis.size() - 2);
  const double f = x - static_cast<double>(i);
  const Rgb& a = kViridis[i];
  const Rgb& b = kViridis[i + 1];
  return hex({a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)});
}

constexpr const char* kLandGrey = "#8a8a8a";
constexpr const char* kNoDataGrey = "#c8c8c8";
constexpr const char* kRouteRed = "#ff3b30";

// ---------------------------------------------------------------------------------------------
// Axes

/// Ticks at 1, 2, 2.5 or 5 times a power of ten covering [lo, hi] with about `target` steps.
struct Ticks {
  std::vector<double> values;
  int decimals = 0;
};

Ticks nice_ticks(double lo, double hi, int target) {
  Ticks t;
  if (!(std::isfinite(lo) && std::isfinite(hi))) return t;
  if (hi < lo) std::swap(lo, hi);
  double range = hi - lo;
  if (range <= 0.0) range = std::max(std::abs(lo), 1.0);
  const double rough = range / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(rough)));
  const double r = rough / mag;
  double m = 10.0;
  if (r <= 1.0) m = 1.0;
  else if (r <= 2.0) m = 2.0;
  else if (r <= 2.5) m = 2.5;
  else if (r <= 5.0) m = 5.0;
  const double step = m * mag;
  t.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  if (m == 2.5 && step < 10.0) ++t.decimals;  // 2.5, 0.25: one more digit than the magnitude
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int k = 0; k < 100; ++k) {
    const double v = first + k * step;
    if (v > hi + step * 1e-9) break;
    t.values.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return t;
}

std::string tick_label(double v, const Ticks& t) {
  const double a = std::abs(v);
  if (a != 0.0 && (a >= 1e7 || a < 1e-4)) return human(v);
  return fixed(v, std::min(t.decimals, 6));
}

/// Linear map of a data interval onto a pixel interval (the pixel end may be smaller: y flip).
struct Axis {
  double d0, d1, p0, p1;
  double operator()(double d) const noexcept {
    return d1 == d0 ? 0.5 * (p0 + p1) : p0 + (d - d0) / (d1 - d0) * (p1 - p0);
  }
};

class Svg {
 public:
  std::ostringstream& out() { return out_; }
  void text(double x, double y, const std::string& s, const char* anchor = "start",
            double size = 12.0, const char* extra = "") {
    out_ << "<text x=\"" << px(x) << "\" y=\"" << px(y) << "\" font-size=\"" << px(size)
         << "\" text-anchor=\"" << anchor << "\"" << extra << ">" << xml_escape(s) << "</text>\n";
  }
  void line(double x1, double y1, double x2, double y2, const char* stroke, double width,
            const char* extra = "") {
    out_ << "<line x1=\"" << px(x1) << "\" y1=\"" << px(y1) << "\" x2=\"" << px(x2)
         << "\" y2=\"" << px(y2) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << px(width)
         << "\"" << extra << "/>\n";
  }
  void rect(double x, double y, double w, double h, const std::string& fill,
            const char* extra = "") {
    out_ << "<rect x=\"" << px(x) << "\" y=\"" << px(y) << "\" width=\"" << px(w)
         << "\" height=\"" << px(h) << "\" fill=\"" << fill << "\"" << extra << "/>\n";
  }

 private:
  std::ostringstream out_;
};

std::string points_attr(const std::vector<std::pair<double, double>>& pts) {
  std::string s;
  for (const auto& [x, y] : pts) {
    if (!s.empty()) s += ' ';
    s += px(x);
    s += ',';
    s += px(y);
  }
  return s;
}

std::string star_points(double cx, double cy, double r_out, double r_in) {
  std::vector<std::pair<double, double>> pts;
  for (int k = 0; k < 10; ++k) {
    const double r = (k % 2 == 0) ? r_out : r_in;
    const double a = -kPi / 2.0 + k * kPi / 5.0;
    pts.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return points_attr(pts);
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

bool finite_point(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string route_json(const PlanningProblem& problem, const SearchResult& result,
                       double wall_time_s) {
  Json j;
  j["status"] = to_string(result.status);
  j["algorithm"] = name(result.algorithm);
  j["departure_time"] = number(result.depart_time);
  j["arrival_time"] = interval_json(result.arrival.lo, result.arrival.hi);
  // inf - finite stays inf and becomes null; inf - inf would be nan, also null
  j["travel_time"] =
      interval_json(result.arrival.lo - result.depart_time, result.arrival.hi - result.depart_time);
  if (!result.message.empty()) j["message"] = result.message;
  Json waypoints = Json::array();
  for (const Waypoint& w : result.path) {
    Json wp;
    wp["x"] = number(w.position.x());
    wp["y"] = number(w.position.y());
    wp["t_min"] = number(w.arrival.lo);
    wp["t_max"] = number(w.arrival.hi);
    waypoints.push_back(std::move(wp));
  }
  j["waypoints"] = std::move(waypoints);
  Json counters;
  counters["rcfc"] = result.counters.rcfc;
  counters["cfc"] = result.counters.cfc;
  counters["cmc"] = result.counters.cmc;
  counters["expanded"] = result.counters.expanded;
  j["counters"] = std::move(counters);
  j["wall_time_s"] = number(wall_time_s);
  j["problem"] = problem_json(problem);
  // replace: a field description with invalid UTF-8 must not make the report throw
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string route_csv(const SearchResult& result) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  // 10 significant digits: sub-millimetre over 1000 km and readable; not a bit-exact round trip
  out.precision(10);
  out << "index,x,y,t_min,t_max\n";
  std::size_t index = 0;
  for (const Waypoint& w : result.path) {
    out << index++ << ',' << w.position.x() << ',' << w.position.y() << ',' << w.arrival.lo << ','
        << w.arrival.hi << '\n';
  }
  return out.str();
}

std::string plot_svg(const PlanningProblem& problem, const SearchResult& result) {
  const Rect dom = plot_domain(problem, result);
  const double dx = dom.x_max - dom.x_min;
  const double dy = dom.y_max - dom.y_min;
  const double aspect = dy / dx;

  // Layout (pixels). The map keeps the domain's aspect ratio.
  constexpr double kMarginLeft = 72.0;
  constexpr double kMaxMapW = 760.0;
  constexpr double kMaxMapH = 600.0;
  constexpr double kSideW = 150.0;  // colour bar and legend
  double map_w = std::min(kMaxMapW, kMaxMapH / aspect);
  double map_h = map_w * aspect;
  if (map_h < 60.0) map_h = 60.0;  // a very long thin domain: keep a visible strip
  const double width = std::max(kMarginLeft + map_w + kSideW, 640.0);

  // Header: title, one summary line, then wrapped detail lines (field, uncertainty, message).
  const bool has_route = !result.path.empty();
  const double t = problem.depart_time;
  std::string title = std::string(name(result.algorithm)) + " \u2014 " + to_string(result.status);
  if (has_route && result.arrival.finite()) {
    title += ", arrival [" + human(result.arrival.lo) + ", " + human(result.arrival.hi) + "]";
  } else {
    title += ", no route";
  }
  std::string summary = "current speed |c| and direction at departure t = " + human(t);
  if (has_route && result.arrival.finite()) {
    summary += "; travel time [" + human(result.arrival.lo - result.depart_time) + ", " +
               human(result.arrival.hi - result.depart_time) + "]";
  }
  summary += "; vehicle speed " + human(problem.vehicle_speed);
  const std::size_t wrap_chars = static_cast<std::size_t>((width - kMarginLeft - 20.0) / 6.0);
  std::vector<std::pair<std::string, const char*>> details;  // text, colour
  {
    const auto lines = wrap(summary, static_cast<std::size_t>(0.9 * static_cast<double>(wrap_chars)));
    summary = lines.empty() ? std::string() : lines.front();
    for (std::size_t k = 1; k < lines.size(); ++k) details.emplace_back(lines[k], "#333333");
  }
  for (const auto& l : wrap(problem.field ? "field: " + problem.field->describe()
                                          : std::string("no current field"),
                            wrap_chars))
    details.emplace_back(l, "#555555");
  if (traits(result.algorithm).robust && !problem.uncertainty.is_nominal())
    for (const auto& l : wrap("uncertainty: " + problem.uncertainty.describe(), wrap_chars))
      details.emplace_back(l, "#555555");
  if (!result.message.empty())
    for (const auto& l : wrap(result.message, wrap_chars)) details.emplace_back(l, "#a61b1b");
  if (details.size() > 6) details.resize(6);
  const double map_top = 66.0 + 15.0 * static_cast<double>(details.size()) + 12.0;
  const double map_x0 = kMarginLeft, map_x1 = kMarginLeft + map_w;
  const double map_y0 = map_top, map_y1 = map_top + map_h;
  const double panel_top = map_y1 + 78.0;
  const double panel_h = 220.0;
  const double panel_x0 = kMarginLeft;
  const double panel_x1 = width - 90.0;
  const double height = panel_top + panel_h + 56.0;

  const Axis ax{dom.x_min, dom.x_max, map_x0, map_x1};
  const Axis ay{dom.y_min, dom.y_max, map_y1, map_y0};  // north up

  // Sample |c| at the departure time on the raster (cell centres).
  const int ncols = 120;
  const int nrows = std::clamp(static_cast<int>(std::lround(ncols * aspect)), 4, 240);
  std::vector<double> speed(static_cast<std::size_t>(ncols) * nrows,
                            std::numeric_limits<double>::quiet_NaN());
  double vmax = 0.0;
  if (problem.field) {
    for (int r = 0; r < nrows; ++r)
      for (int c = 0; c < ncols; ++c) {
        const double x = dom.x_min + (c + 0.5) * dx / ncols;
        const double y = dom.y_min + (r + 0.5) * dy / nrows;
        Vec2 v{0.0, 0.0};
        if (problem.field->velocity(x, y, t, v) == FieldStatus::ok && finite_point(v)) {
          const double s = v.norm();
          speed[static_cast<std::size_t>(r) * ncols + c] = s;
          vmax = std::max(vmax, s);
        }
      }
  }
  // Arrows on a coarser lattice, sampled at their own points.
  const int acols = 20;
  const int arows = std::clamp(static_cast<int>(std::lround(acols * aspect)), 2, 40);
  struct Arrow {
    double x, y;
    Vec2 v;
  };
  std::vector<Arrow> arrows;
  if (problem.field) {
    for (int r = 0; r < arows; ++r)
      for (int c = 0; c < acols; ++c) {
        const double x = dom.x_min + (c + 0.5) * dx / acols;
        const double y = dom.y_min + (r + 0.5) * dy / arows;
        Vec2 v{0.0, 0.0};
        if (problem.field->velocity(x, y, t, v) == FieldStatus::ok && finite_point(v)) {
          arrows.push_back({x, y, v});
          vmax = std::max(vmax, v.norm());
        }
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

  Svg svg;
  auto& o = svg.out();
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << px(width)
    << "\" height=\"" << px(height) << "\" viewBox=\"0 0 " << px(width) << ' ' << px(height)
    << "\" font-family=\"sans-serif\">\n";
  o << "<defs><clipPath id=\"map-clip\"><rect x=\"" << px(map_x0) << "\" y=\"" << px(map_y0)
    << "\" width=\"" << px(map_w) << "\" height=\"" << px(map_h)
    << "\"/></clipPath></defs>\n";
  svg.rect(0, 0, width, height, "#ffffff");

  // Title: "ALGORITHM — status, arrival [t-, t+]".
  svg.text(map_x0, 26, title, "start", 17.0, " font-weight=\"bold\"");
  svg.text(map_x0, 46, summary, "start", 12.0, " fill=\"#333333\"");
  for (std::size_t k = 0; k < details.size(); ++k) {
    const std::string fill = " fill=\"" + std::string(details[k].second) + "\"";
    svg.text(map_x0, 63 + 15.0 * static_cast<double>(k), details[k].first, "start", 11.0,
             fill.c_str());
  }

  // --- Map panel -------------------------------------------------------------------------------
  // No-data background, then the speed raster with runs of equal colour merged.
  svg.rect(map_x0, map_y0, map_w, map_h, kNoDataGrey);
  o << "<g id=\"speed\" shape-rendering=\"crispEdges\">\n";
  const double cw = map_w / ncols, ch = map_h / nrows;
  for (int r = 0; r < nrows; ++r) {
    const double y_top = ay(dom.y_min + (r + 1) * dy / nrows);
    int c = 0;
    while (c < ncols) {
      const double s = speed[static_cast<std::size_t>(r) * ncols + c];
      if (std::isnan(s)) {
        ++c;
        continue;
      }
      const std::string colour = viridis(s / cmax);
      int e = c + 1;
      while (e < ncols) {
        const double s2 = speed[static_cast<std::size_t>(r) * ncols + e];
        if (std::isnan(s2) || viridis(s2 / cmax) != colour) break;
        ++e;
      }
      // overlap neighbours by a fraction of a pixel so no seams show between cells
      svg.rect(map_x0 + c * cw, y_top, (e - c) * cw + 0.4, ch + 0.4, colour);
      c = e;
    }
  }
  o << "</g>\n";

  // Land cells of the grid, merged along rows.
  if (problem.graph && problem.graph->has_land()) {
    const GridGraph& g = *problem.graph;
    const double h = g.spacing();
    o << "<g id=\"land\" clip-path=\"url(#map-clip)\" shape-rendering=\"crispEdges\">\n";
    for (std::uint32_t cj = 0; cj + 1 < g.ny(); ++cj) {
      std::uint32_t ci = 0;
      while (ci + 1 < g.nx()) {
        if (!g.land_cell(ci, cj)) {
          ++ci;
          continue;
        }
        std::uint32_t ce = ci + 1;
        while (ce + 1 < g.nx() && g.land_cell(ce, cj)) ++ce;
        const double x0 = ax(g.domain().x_min + ci * h);
        const double x1 = ax(g.domain().x_min + ce * h);
        const double y0 = ay(g.domain().y_min + (cj + 1) * h);
        const double y1 = ay(g.domain().y_min + cj * h);
        svg.rect(x0, y0, x1 - x0 + 0.3, y1 - y0 + 0.3, kLandGrey);
        ci = ce;
      }
    }
    o << "</g>\n";
  }

  // Current arrows: length proportional to speed, the strongest ~0.9 of the lattice spacing.
  {
    const double cell_px = std::min(map_w / acols, map_h / arows);
    const double max_len = 0.9 * cell_px;
    o << "<g id=\"arrows\" fill=\"#ffffff\" fill-opacity=\"0.92\" stroke=\"#1a1a1a\" "
         "stroke-width=\"0.6\" stroke-linejoin=\"round\">\n";
    for (const Arrow& a : arrows) {
      const double s = a.v.norm();
      const double len = max_len * s / cmax;
      if (!(len >= 2.0)) continue;  // too weak to show a direction
      const double ux = a.v.x() / s, uy = -a.v.y() / s;  // SVG y points down
      const double nx = -uy, ny = ux;
      const double cx = ax(a.x), cy = ay(a.y);
      const double head = std::min(0.4 * len, 7.0);
      const double hw = std::max(0.45 * head, 1.6);  // head half-width
      const double sw = 0.8;                         // shaft half-width
      const double tx = cx - 0.5 * len * ux, ty = cy - 0.5 * len * uy;  // tail
      const double px_ = cx + 0.5 * len * ux, py_ = cy + 0.5 * len * uy;  // tip
      const double bx = px_ - head * ux, by = py_ - head * uy;            // head base
      const std::vector<std::pair<double, double>> pts{
          {tx + sw * nx, ty + sw * ny}, {bx + sw * nx, by + sw * ny}, {bx + hw * nx, by + hw * ny},
          {px_, py_},                   {bx - hw * nx, by - hw * ny}, {bx - sw * nx, by - sw * ny},
          {tx - sw * nx, ty - sw * ny}};
      o << "<polygon points=\"" << points_attr(pts) << "\"/>\n";
    }
    o << "</g>\n";
  }

  // Route: dark casing under a red line, so it reads on every colour of viridis.
  if (has_route) {
    std::vector<std::pair<double, double>> pts;
    for (const Waypoint& w : result.path)
      if (finite_point(w.position)) pts.emplace_back(ax(w.position.x()), ay(w.position.y()));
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

  // Start (circle) and goal (star).
  if (finite_point(problem.start)) {
    o << "<circle id=\"start\" cx=\"" << px(ax(problem.start.x())) << "\" cy=\""
      << px(ay(problem.start.y())) << "\" r=\"6.5\" fill=\"#ffffff\" stroke=\"#000000\" "
      << "stroke-width=\"2\"/>\n";
  }
  if (finite_point(problem.goal)) {
    o << "<polygon id=\"goal\" points=\""
      << star_points(ax(problem.goal.x()), ay(problem.goal.y()), 10.0, 4.2)
      << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1.6\" "
         "stroke-linejoin=\"round\"/>\n";
  }

  // Frame, ticks and labels.
  o << "<rect x=\"" << px(map_x0) << "\" y=\"" << px(map_y0) << "\" width=\"" << px(map_w)
    << "\" height=\"" << px(map_h) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  {
    const Ticks tx = nice_ticks(dom.x_min, dom.x_max, std::max(3, static_cast<int>(map_w / 80)));
    for (const double v : tx.values) {
      const double x = ax(v);
      svg.line(x, map_y1, x, map_y1 + 5, "#000000", 1);
      svg.text(x, map_y1 + 18, tick_label(v, tx), "middle", 11.0);
    }
    svg.text(0.5 * (map_x0 + map_x1), map_y1 + 36, "x (east)", "middle", 12.0);
    const Ticks ty = nice_ticks(dom.y_min, dom.y_max, std::max(3, static_cast<int>(map_h / 70)));
    for (const double v : ty.values) {
      const double y = ay(v);
      svg.line(map_x0 - 5, y, map_x0, y, "#000000", 1);
      svg.text(map_x0 - 8, y + 4, tick_label(v, ty), "end", 11.0);
    }
    const double ly = 0.5 * (map_y0 + map_y1);
    o << "<text x=\"18\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 18 " << px(ly) << ")\">y (north)</text>\n";
  }

  // Colour bar with labelled ticks, then the legend.
  {
    const double bx = map_x1 + 22, bw = 16;
    const double by0 = map_y0 + 24, bh = std::min(260.0, std::max(90.0, map_h - 150.0));
    svg.text(bx - 2, map_y0 + 8, "|c| at t = " + human(t), "start", 11.0);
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

    double ly = by0 + bh + 30;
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
    legend_text("land (grid)");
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
  }

  // --- Arrival intervals along the route (Figure 9) -------------------------------------------
  {
    const double py0 = panel_top, py1 = panel_top + panel_h;
    svg.text(panel_x0, py0 - 12, "arrival interval [t\u2212, t+] at each waypoint", "start", 13.0,
             " font-weight=\"bold\"");
    std::vector<std::size_t> idx;  // waypoints with finite intervals
    double tlo = kInfinity, thi = -kInfinity, wmax = 0.0;
    for (std::size_t k = 0; k < result.path.size(); ++k) {
      const Interval& a = result.path[k].arrival;
      if (!(std::isfinite(a.lo) && std::isfinite(a.hi))) continue;
      idx.push_back(k);
      tlo = std::min(tlo, a.lo);
      thi = std::max(thi, a.hi);
      wmax = std::max(wmax, a.hi - a.lo);
    }
    if (idx.empty()) {
      o << "<rect x=\"" << px(panel_x0) << "\" y=\"" << px(py0) << "\" width=\""
        << px(panel_x1 - panel_x0) << "\" height=\"" << px(panel_h)
        << "\" fill=\"#f4f4f4\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
      svg.text(0.5 * (panel_x0 + panel_x1), 0.5 * (py0 + py1), "no route: no arrival intervals",
               "middle", 14.0, " fill=\"#555\"");
    } else {
      if (std::isfinite(result.depart_time)) tlo = std::min(tlo, result.depart_time);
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
      const double n_last = static_cast<double>(std::max<std::size_t>(result.path.size() - 1, 1));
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
      std::vector<std::pair<double, double>> lo_pts, hi_pts;
      for (const std::size_t k : idx) {
        const double x = px_axis(static_cast<double>(k));
        lo_pts.emplace_back(x, pt_axis(result.path[k].arrival.lo));
        hi_pts.emplace_back(x, pt_axis(result.path[k].arrival.hi));
      }
      std::vector<std::pair<double, double>> band = hi_pts;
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
      svg.text(0.5 * (panel_x0 + panel_x1), py1 + 36, "waypoint index (0 = start)", "middle",
               12.0);
      const double ly = 0.5 * (py0 + py1);
      o << "<text x=\"18\" y=\"" << px(ly) << "\" font-size=\"12\" text-anchor=\"middle\" "
        << "transform=\"rotate(-90 18 " << px(ly) << ")\">time</text>\n";
      // legend and the final spread, which the band may be too thin to show
      const double lx = panel_x1 + 10;
      svg.line(lx, py0 + 10, lx + 18, py0 + 10, "#d62728", 2);
      svg.text(lx + 22, py0 + 14, "t+", "start", 11.0);
      svg.line(lx, py0 + 28, lx + 18, py0 + 28, "#1f77b4", 2);
      svg.text(lx + 22, py0 + 32, "t\u2212", "start", 11.0);
      svg.text(lx, py0 + 58, "max spread", "start", 11.0);
      svg.text(lx, py0 + 72, human(wmax), "start", 11.0);
    }
  }

  o << "</svg>\n";
  return o.str();
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  auto fail = [&](int err, bool remove_tmp) {
    if (remove_tmp) ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(errno, false);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail(err, true);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail(err, true);
  }
  if (::close(fd) != 0) fail(errno, true);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(errno, true);
  // Make the rename itself durable; a failure here leaves a complete file, so it is not an error.
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace meander
