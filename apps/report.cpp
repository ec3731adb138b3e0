#include "apps/report.hpp"

#include "apps/operator_outputs.hpp"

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

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// route.json

// JSON has no inf or nan: an unreachable arrival is null, never a string or a huge number.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// ---------------------------------------------------------------------------------------------
// Geographic missions

/// The frame to write geographically: a GeoFrame without a mapping cannot place anything on the
/// Earth, so it is treated as absent (planar output) rather than half-filled.
const GeoFrame* usable(const GeoFrame* geo) noexcept { return geo && geo->mapping ? geo : nullptr; }

// iso8601_utc prints four-digit years; outside them (and for non-finite times) there is no
// honest UTC string, so JSON gets null like every other unrepresentable number.
constexpr double kUtcMin_unix_s = -62167219200.0;  // 0000-01-01T00:00:00Z
constexpr double kUtcMax_unix_s = 253402300799.0;  // 9999-12-31T23:59:59Z

/// UTC of planning time t_s (seconds after the frame's epoch); empty when not representable.
std::string utc_text(const GeoFrame& geo, double t_s) {
  const double unix_s = geo.epoch_unix_s + t_s;
  if (!(unix_s >= kUtcMin_unix_s && unix_s <= kUtcMax_unix_s)) return {};
  return iso8601_utc(unix_s);
}

Json utc_json(const GeoFrame& geo, double t_s) {
  const std::string s = utc_text(geo, t_s);
  return s.empty() ? Json(nullptr) : Json(s);
}

/// Planning-frame point -> WGS84 degrees (NaN where the mapping has no image).
void lon_lat(const GeoFrame& geo, const Vec2& p, double& lon_deg, double& lat_deg) {
  lon_deg = lat_deg = std::numeric_limits<double>::quiet_NaN();
  if (std::isfinite(p.x()) && std::isfinite(p.y()))
    geo.mapping->to_geographic(p.x(), p.y(), lon_deg, lat_deg);
}

Json point_json(const Vec2& p, const GeoFrame* geo = nullptr) {
  Json j;
  j["x"] = number(p.x());
  j["y"] = number(p.y());
  if (geo) {
    double lon_deg = 0.0, lat_deg = 0.0;
    lon_lat(*geo, p, lon_deg, lat_deg);
    j["lon"] = number(lon_deg);
    j["lat"] = number(lat_deg);
  }
  return j;
}

Json interval_json(double lo, double hi) {
  Json j;
  j["min"] = number(lo);
  j["max"] = number(hi);
  return j;
}

// TODO(merge): use to_string(ErrorMode) from domain/uncertainty.hpp
const char* mode_name(ErrorMode m) noexcept {
  switch (m) {
    case ErrorMode::relative: return "relative";
    case ErrorMode::absolute: return "absolute";
    case ErrorMode::forecast: return "forecast";
  }
  return "unknown";
}

Json problem_json(const PlanningProblem& problem, const GeoFrame* geo) {
  Json p;
  p["frame"] = geo ? "geographic" : "planar";
  if (geo) {
    Json origin;
    origin["lon"] = number(geo->origin_lon_deg);
    origin["lat"] = number(geo->origin_lat_deg);
    p["origin"] = std::move(origin);
    Json box;
    box["lon_min"] = number(geo->lon_min_deg);
    box["lon_max"] = number(geo->lon_max_deg);
    box["lat_min"] = number(geo->lat_min_deg);
    box["lat_max"] = number(geo->lat_max_deg);
    p["box"] = std::move(box);
  }
  p["start"] = point_json(problem.start, geo);
  p["goal"] = point_json(problem.goal, geo);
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

/// The map panel's coordinates (u, v): planning-frame x, y, or with a GeoFrame longitude and
/// latitude in degrees.
struct MapView {
  const GeoFrame* geo = nullptr;
  Rect box;              ///< the area drawn, in map coordinates
  double u_scale = 1.0;  ///< drawn length of one u unit over one v unit: cos(mid latitude) for geo

  /// Planning-frame point -> map coordinates; false when it has no image.
  bool to_map(const Vec2& p, double& u, double& v) const {
    if (!geo) {
      u = p.x();
      v = p.y();
      return finite_point(p);
    }
    lon_lat(*geo, p, u, v);
    return std::isfinite(u) && std::isfinite(v);
  }
  /// Map coordinates -> planning-frame point; false when it has no image.
  bool to_planning(double u, double v, double& x, double& y) const {
    if (!geo) {
      x = u;
      y = v;
      return true;
    }
    geo->mapping->to_planar(u, v, x, y);
    return std::isfinite(x) && std::isfinite(y);
  }
};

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

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string route_json(const PlanningProblem& problem, const SearchResult& result,
                       double wall_time_s, const GeoFrame* geo_in,
                       const PublicationStamp* publication) {
  const GeoFrame* geo = usable(geo_in);
  // The profile index means something only when there was a choice of depth bands.
  const bool several_profiles = problem.dive_profiles.size() > 1;
  Json j;
  j["status"] = to_string(result.status);
  j["algorithm"] = name(result.algorithm);
  j["departure_time"] = number(result.depart_time);
  if (geo) j["departure_utc"] = utc_json(*geo, result.depart_time);
  j["arrival_time"] = interval_json(result.arrival.lo, result.arrival.hi);
  if (geo) {
    j["arrival_time"]["min_utc"] = utc_json(*geo, result.arrival.lo);
    j["arrival_time"]["max_utc"] = utc_json(*geo, result.arrival.hi);
  }
  // inf - finite stays inf and becomes null; inf - inf would be nan, also null
  j["travel_time"] =
      interval_json(result.arrival.lo - result.depart_time, result.arrival.hi - result.depart_time);
  if (!result.message.empty()) j["message"] = result.message;
  Json waypoints = Json::array();
  for (const Waypoint& w : result.path) {
    Json wp;
    wp["x"] = number(w.position.x());
    wp["y"] = number(w.position.y());
    if (geo) {
      double lon_deg = 0.0, lat_deg = 0.0;
      lon_lat(*geo, w.position, lon_deg, lat_deg);
      wp["lon"] = number(lon_deg);
      wp["lat"] = number(lat_deg);
    }
    wp["t_min"] = number(w.arrival.lo);
    wp["t_max"] = number(w.arrival.hi);
    if (geo) {
      wp["t_min_utc"] = utc_json(*geo, w.arrival.lo);
      wp["t_max_utc"] = utc_json(*geo, w.arrival.hi);
    }
    if (several_profiles && w.profile >= 0) wp["dive_profile"] = w.profile;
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
  j["problem"] = problem_json(problem, geo);
  if (publication) {
    Json d;
    d["plan_number"] = publication->plan_number;
    d["published_utc"] = iso8601_utc(publication->published_unix_s);
    d["forecast_version"] = publication->forecast_version;
    d["forecast_label"] = publication->forecast_label;
    d["to_fallback"] = publication->to_fallback;
    d["pid"] = publication->pid;
    j["daemon"] = std::move(d);
  }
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

std::string plot_svg(const PlanningProblem& problem, const SearchResult& result,
                     const GeoFrame* geo_in) {
  const GeoFrame* geo = usable(geo_in);
  MapView view;
  view.geo = geo;
  view.box = plot_domain(problem, result);
  if (geo) {
    view.box = geo_box(*geo, view.box);
    const double lat_mid_rad = 0.5 * (view.box.y_min + view.box.y_max) * kPi / 180.0;
    view.u_scale = std::max(std::cos(lat_mid_rad), 0.05);  // a box at a pole stays drawable
  }
  const Rect& dom = view.box;
  const double dx = dom.x_max - dom.x_min;
  const double dy = dom.y_max - dom.y_min;
  // geographic: true shape at the mid latitude, width / height = dlon cos(lat_mid) / dlat
  const double aspect = geo ? dy / (dx * view.u_scale) : dy / dx;

  // Layout (pixels). The map keeps the domain's aspect ratio.
  constexpr double kMarginLeft = 72.0;
  constexpr double kMaxMapW = 760.0;
  constexpr double kMaxMapH = 600.0;
  constexpr double kSideW = 150.0;  // colour bar and legend
  double map_w = std::min(kMaxMapW, kMaxMapH / aspect);
  double map_h = map_w * aspect;
  if (map_h < 60.0) map_h = 60.0;  // a very long thin domain: keep a visible strip
  const double width = std::max(kMarginLeft + map_w + kSideW, 640.0);

  // Geographic missions: times are seconds after the frame's epoch, shown as UTC and hours.
  auto utc = [geo](double t_s) {
    const std::string s = utc_text(*geo, t_s);
    return s.empty() ? std::string("?") : s;
  };
  // a no-break space keeps a value and its unit on one line when the summary wraps
  const std::string nbsp = "\u00a0";
  auto hours = [&nbsp](double dt_s) { return human(dt_s / 3600.0) + nbsp + "h"; };

  // Header: title, one summary line, then wrapped detail lines (field, uncertainty, message).
  const bool has_route = !result.path.empty();
  const double t = problem.depart_time;
  std::string title = std::string(name(result.algorithm)) + " \u2014 " + to_string(result.status);
  if (has_route && result.arrival.finite()) {
    if (geo) {
      title += ", arrival [" + utc(result.arrival.lo) + ", " + utc(result.arrival.hi) + "]";
    } else {
      title += ", arrival [" + human(result.arrival.lo) + ", " + human(result.arrival.hi) + "]";
    }
  } else {
    title += ", no route";
  }
  std::string summary =
      geo ? "current speed and direction at departure " + utc(t)
          : "current speed |c| and direction at departure t = " + human(t);
  if (has_route && result.arrival.finite()) {
    const double lo = result.arrival.lo - result.depart_time;
    const double hi = result.arrival.hi - result.depart_time;
    summary += geo ? "; travel time [" + hours(lo) + ", " + hours(hi) + "]"
                   : "; travel time [" + human(lo) + ", " + human(hi) + "]";
  }
  summary += "; vehicle speed " + human(problem.vehicle_speed);
  if (geo) summary += nbsp + "m/s";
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

  // Sample |c| at the departure time on the raster (cell centres). Geographic: the centre's
  // longitude and latitude are mapped into the planning frame, where the field lives.
  enum CellKind : unsigned char { kNoData, kCurrent, kFieldLand };
  const int ncols = 120;
  const int nrows = std::clamp(static_cast<int>(std::lround(ncols * aspect)), 4, 240);
  std::vector<double> speed(static_cast<std::size_t>(ncols) * nrows,
                            std::numeric_limits<double>::quiet_NaN());
  std::vector<unsigned char> kind(speed.size(), kNoData);
  double vmax = 0.0;
  if (problem.field) {
    for (int r = 0; r < nrows; ++r)
      for (int c = 0; c < ncols; ++c) {
        const double u = dom.x_min + (c + 0.5) * dx / ncols;
        const double w = dom.y_min + (r + 0.5) * dy / nrows;
        double x = 0.0, y = 0.0;
        if (!view.to_planning(u, w, x, y)) continue;
        Vec2 v{0.0, 0.0};
        const FieldStatus status = problem.field->velocity(x, y, t, v);
        const std::size_t i = static_cast<std::size_t>(r) * ncols + c;
        if (status == FieldStatus::ok && finite_point(v)) {
          const double s = v.norm();
          speed[i] = s;
          kind[i] = kCurrent;
          vmax = std::max(vmax, s);
        } else if (status == FieldStatus::land) {
          kind[i] = kFieldLand;
        }
      }
  }
  // Arrows on a coarser lattice, sampled at their own points. (du, dv) is the arrow's direction
  // in map units drawn to scale: the velocity itself in the planar frame; geographically the
  // velocity turned back to (east, north), with east stretched by 1 / cos(lat) (a degree of
  // longitude is that much shorter) and shrunk by the drawn u_scale.
  const int acols = 20;
  const int arows = std::clamp(static_cast<int>(std::lround(acols * aspect)), 2, 40);
  struct Arrow {
    double u, v;    // map coordinates of the arrow's centre
    double speed;   // |c|
    double du, dv;  // drawn direction (not normalised)
  };
  std::vector<Arrow> arrows;
  if (problem.field) {
    for (int r = 0; r < arows; ++r)
      for (int c = 0; c < acols; ++c) {
        const double u = dom.x_min + (c + 0.5) * dx / acols;
        const double w = dom.y_min + (r + 0.5) * dy / arows;
        double x = 0.0, y = 0.0;
        if (!view.to_planning(u, w, x, y)) continue;
        Vec2 v{0.0, 0.0};
        if (problem.field->velocity(x, y, t, v) != FieldStatus::ok || !finite_point(v)) continue;
        Arrow a{u, w, v.norm(), v.x(), v.y()};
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
        arrows.push_back(a);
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

  // Title: "ALGORITHM — status, arrival [t-, t+]". Two UTC instants make it long: shrink the
  // font rather than run past the right edge (bold sans is about 0.6 em a character).
  double title_size = 17.0;
  if (geo) {
    const double chars = static_cast<double>(title.size());
    title_size = std::clamp((width - map_x0 - 10.0) / (0.6 * chars), 12.0, 17.0);
  }
  svg.text(map_x0, 26, title, "start", title_size, " font-weight=\"bold\"");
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
  if (!geo && problem.graph && problem.graph->has_land()) {
    const GridGraph& g = *problem.graph;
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

  // Geographic land: cells the field calls land, then the grid's land cells, each run of cells
  // along a grid row mapped corner by corner (a planar rectangle is not one in degrees).
  if (geo) {
    const bool field_land =
        std::find(kind.begin(), kind.end(), static_cast<unsigned char>(kFieldLand)) != kind.end();
    const bool grid_land = problem.graph && problem.graph->has_land();
    if (field_land || grid_land) {
      o << "<g id=\"land\" clip-path=\"url(#map-clip)\" fill=\"" << kLandGrey << "\">\n";
      o << "<g shape-rendering=\"crispEdges\">\n";
      for (int r = 0; r < nrows; ++r) {
        const double y_top = ay(dom.y_min + (r + 1) * dy / nrows);
        const std::size_t row = static_cast<std::size_t>(r) * ncols;
        for (int c = 0; c < ncols;) {
          if (kind[row + c] != kFieldLand) {
            ++c;
            continue;
          }
          int e = c + 1;
          while (e < ncols && kind[row + e] == kFieldLand) ++e;
          o << "<rect x=\"" << px(map_x0 + c * cw) << "\" y=\"" << px(y_top) << "\" width=\""
            << px((e - c) * cw + 0.4) << "\" height=\"" << px(ch + 0.4) << "\"/>\n";
          c = e;
        }
      }
      o << "</g>\n";
      if (grid_land) {
        const GridGraph& g = *problem.graph;
        const double h = g.spacing();
        const Rect& gd = g.domain();
        // a hairline of the fill hides the anti-aliased seams between neighbouring rows
        o << "<g stroke=\"" << kLandGrey << "\" stroke-width=\"0.5\" stroke-linejoin=\"round\">\n";
        for_each_land_run(g, [&](std::uint32_t ci, std::uint32_t ce, std::uint32_t cj) {
          // lower edge west to east, upper edge back, through every cell corner
          std::vector<std::pair<double, double>> pts;
          bool ok = true;
          for (int side = 0; side < 2 && ok; ++side) {
            const double y = gd.y_min + (cj + side) * h;
            for (std::uint32_t k = 0; k <= ce - ci && ok; ++k) {
              const std::uint32_t ck = side == 0 ? ci + k : ce - k;
              double u = 0.0, w = 0.0;
              ok = view.to_map(Vec2{gd.x_min + ck * h, y}, u, w);
              pts.emplace_back(ax(u), ay(w));
            }
          }
          if (ok) o << "<polygon points=\"" << points_attr(pts) << "\"/>\n";
        });
        o << "</g>\n";
      }
      o << "</g>\n";
    }
    // The planning grid's outline: where routes can go inside the geographic box.
    if (problem.graph) {
      const Rect& gd = problem.graph->domain();
      constexpr int kSteps = 24;
      std::vector<std::pair<double, double>> pts;
      const std::array<Vec2, 5> corners{Vec2{gd.x_min, gd.y_min}, Vec2{gd.x_max, gd.y_min},
                                        Vec2{gd.x_max, gd.y_max}, Vec2{gd.x_min, gd.y_max},
                                        Vec2{gd.x_min, gd.y_min}};
      for (std::size_t side = 0; side + 1 < corners.size(); ++side)
        for (int k = 0; k < kSteps; ++k) {
          const Vec2 p = corners[side] + (corners[side + 1] - corners[side]) *
                                             (static_cast<double>(k) / kSteps);
          double u = 0.0, w = 0.0;
          if (view.to_map(p, u, w)) pts.emplace_back(ax(u), ay(w));
        }
      if (pts.size() >= 3) {
        o << "<polygon id=\"grid-boundary\" clip-path=\"url(#map-clip)\" points=\""
          << points_attr(pts) << "\" fill=\"none\" stroke=\"#ffffff\" stroke-width=\"1.2\" "
          << "stroke-dasharray=\"6 4\" stroke-opacity=\"0.9\"/>\n";
      }
    }
  }

  // Current arrows: length proportional to speed, the strongest ~0.9 of the lattice spacing.
  {
    const double cell_px = std::min(map_w / acols, map_h / arows);
    const double max_len = 0.9 * cell_px;
    o << "<g id=\"arrows\" fill=\"#ffffff\" fill-opacity=\"0.92\" stroke=\"#1a1a1a\" "
         "stroke-width=\"0.6\" stroke-linejoin=\"round\">\n";
    for (const Arrow& a : arrows) {
      const double s = a.speed;
      const double len = max_len * s / cmax;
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
    for (const Waypoint& w : result.path) {
      double u = 0.0, v = 0.0;
      if (view.to_map(w.position, u, v)) pts.emplace_back(ax(u), ay(v));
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

  // Start (circle) and goal (star).
  double su = 0.0, sv = 0.0;
  if (view.to_map(problem.start, su, sv)) {
    o << "<circle id=\"start\" cx=\"" << px(ax(su)) << "\" cy=\"" << px(ay(sv))
      << "\" r=\"6.5\" fill=\"#ffffff\" stroke=\"#000000\" "
      << "stroke-width=\"2\"/>\n";
  }
  double gu = 0.0, gv = 0.0;
  if (view.to_map(problem.goal, gu, gv)) {
    o << "<polygon id=\"goal\" points=\"" << star_points(ax(gu), ay(gv), 10.0, 4.2)
      << "\" fill=\"#ffd60a\" stroke=\"#000000\" stroke-width=\"1.6\" "
         "stroke-linejoin=\"round\"/>\n";
  }

  // Frame, ticks and labels. Geographic ticks are signed degrees (negative: west, south).
  o << "<rect x=\"" << px(map_x0) << "\" y=\"" << px(map_y0) << "\" width=\"" << px(map_w)
    << "\" height=\"" << px(map_h) << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  {
    const std::string unit = geo ? "\u00b0" : "";
    const Ticks tx = nice_ticks(dom.x_min, dom.x_max, std::max(3, static_cast<int>(map_w / 80)));
    for (const double v : tx.values) {
      const double x = ax(v);
      svg.line(x, map_y1, x, map_y1 + 5, "#000000", 1);
      svg.text(x, map_y1 + 18, tick_label(v, tx) + unit, "middle", 11.0);
    }
    svg.text(0.5 * (map_x0 + map_x1), map_y1 + 36, geo ? "longitude (\u00b0E)" : "x (east)",
             "middle", 12.0);
    const Ticks ty = nice_ticks(dom.y_min, dom.y_max, std::max(3, static_cast<int>(map_h / 70)));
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

  // Colour bar with labelled ticks, then the legend.
  {
    const double bx = map_x1 + 22, bw = 16;
    const double by0 = map_y0 + 24, bh = std::min(260.0, std::max(90.0, map_h - 150.0));
    if (geo) {
      svg.text(bx - 12, map_y0 + 8, "|c| (m/s) at departure", "start", 11.0);
    } else {
      svg.text(bx - 2, map_y0 + 8, "|c| at t = " + human(t), "start", 11.0);
    }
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
    if (geo && problem.graph) {
      ly += 20;
      o << "<line x1=\"" << px(bx - 2) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(bx + 20)
        << "\" y2=\"" << px(ly) << "\" stroke=\"#555555\" stroke-width=\"1.4\" "
        << "stroke-dasharray=\"6 4\"/>\n";
      legend_text("planning grid");
    }
  }

  // --- Arrival intervals along the route (Figure 9) -------------------------------------------
  {
    const double py0 = panel_top, py1 = panel_top + panel_h;
    // Geographic: hours after the departure (times are seconds); planar: the field's own time.
    const double t0_s = std::isfinite(result.depart_time) ? result.depart_time : 0.0;
    auto tv = [geo, t0_s](double time) { return geo ? (time - t0_s) / 3600.0 : time; };
    std::string panel_title = "arrival interval [t\u2212, t+] at each waypoint";
    if (geo) panel_title += ", hours after departure " + utc(t0_s);
    svg.text(panel_x0, py0 - 12, panel_title, "start", 13.0, " font-weight=\"bold\"");
    std::vector<std::size_t> idx;  // waypoints with finite intervals
    double tlo = kInfinity, thi = -kInfinity, wmax = 0.0;
    for (std::size_t k = 0; k < result.path.size(); ++k) {
      const Interval& a = result.path[k].arrival;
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
    } else {
      if (std::isfinite(result.depart_time)) tlo = std::min(tlo, tv(result.depart_time));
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
        lo_pts.emplace_back(x, pt_axis(tv(result.path[k].arrival.lo)));
        hi_pts.emplace_back(x, pt_axis(tv(result.path[k].arrival.hi)));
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
