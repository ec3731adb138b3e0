// The SVG canvas and plot pieces (moved out of report.cpp unchanged).
#include "apps/svg_canvas.hpp"

#include "domain/geometry.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace meander::svg {

namespace {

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

}  // namespace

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

void Canvas::text(double x, double y, const std::string& s, const char* anchor, double size,
                  const char* extra) {
  out_ << "<text x=\"" << px(x) << "\" y=\"" << px(y) << "\" font-size=\"" << px(size)
       << "\" text-anchor=\"" << anchor << "\"" << extra << ">" << xml_escape(s) << "</text>\n";
}

void Canvas::line(double x1, double y1, double x2, double y2, const char* stroke, double width,
                  const char* extra) {
  out_ << "<line x1=\"" << px(x1) << "\" y1=\"" << px(y1) << "\" x2=\"" << px(x2)
       << "\" y2=\"" << px(y2) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << px(width)
       << "\"" << extra << "/>\n";
}

void Canvas::rect(double x, double y, double w, double h, const std::string& fill,
                  const char* extra) {
  out_ << "<rect x=\"" << px(x) << "\" y=\"" << px(y) << "\" width=\"" << px(w)
       << "\" height=\"" << px(h) << "\" fill=\"" << fill << "\"" << extra << "/>\n";
}

std::string points_attr(const Points& pts) {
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
  Points pts;
  for (int k = 0; k < 10; ++k) {
    const double r = (k % 2 == 0) ? r_out : r_in;
    const double a = -kPi / 2.0 + k * kPi / 5.0;
    pts.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return points_attr(pts);
}

}  // namespace meander::svg
