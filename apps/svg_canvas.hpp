#pragma once
/// A small SVG canvas and the pieces plots are built from: locale-independent number text,
/// XML escaping, word wrapping, the viridis colour scale, "nice" axis ticks and linear axes.
/// Pure text formatting; every function is thread-safe.

#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace meander::svg {

/// `v` with `decimals` digits after the point, never "-0"; "0" when not finite.
std::string fixed(double v, int decimals);

/// An SVG coordinate (pixels): two decimals, trailing zeros trimmed.
std::string px(double v);

/// A human-readable value: about four significant digits, no exponent for ordinary magnitudes
/// (times may be dimensionless ~10 or seconds ~1e5); "nan", "inf", "-inf".
std::string human(double v);

/// `s` with XML's five special characters escaped and control characters (other than tab and
/// newline) replaced by spaces.
std::string xml_escape(const std::string& s);

/// Splits `text` into lines of at most about `max_chars` characters at spaces.
std::vector<std::string> wrap(const std::string& text, std::size_t max_chars);

/// Viridis colour ("#rrggbb") of s in [0, 1] (clamped; NaN: 0), quantised to 64 levels so
/// neighbouring raster cells of the same colour can be merged into one rect.
std::string viridis(double s);

constexpr const char* kLandGrey = "#8a8a8a";
constexpr const char* kNoDataGrey = "#c8c8c8";
constexpr const char* kRouteRed = "#ff3b30";
constexpr const char* kLandFill = "#e2d6b4";    ///< land on the map: chart buff
constexpr const char* kCoastStroke = "#4d3f22"; ///< the coastline drawn round it

/// Ticks at 1, 2, 2.5 or 5 times a power of ten.
struct Ticks {
  std::vector<double> values;
  int decimals = 0;  ///< digits after the point that tell the ticks apart
};

/// Ticks covering [lo, hi] with about `target` steps; none for non-finite bounds.
Ticks nice_ticks(double lo, double hi, int target);

/// A tick's label: fixed with the ticks' decimals, human() for extreme magnitudes.
std::string tick_label(double v, const Ticks& t);

/// Linear map of a data interval [d0, d1] onto a pixel interval [p0, p1] (p1 < p0 flips: y up).
struct Axis {
  double d0, d1, p0, p1;
  double operator()(double d) const noexcept {
    return d1 == d0 ? 0.5 * (p0 + p1) : p0 + (d - d0) / (d1 - d0) * (p1 - p0);
  }
};

/// Pixel points (x, y).
using Points = std::vector<std::pair<double, double>>;

/// "x1,y1 x2,y2 ..." for a points attribute.
std::string points_attr(const Points& pts);

/// The points of a five-pointed star about (cx, cy), pointing up.
std::string star_points(double cx, double cy, double r_out, double r_in);

/// An SVG document being written: elements are appended in drawing order.
class Canvas {
 public:
  std::ostringstream& out() { return out_; }
  void text(double x, double y, const std::string& s, const char* anchor = "start",
            double size = 12.0, const char* extra = "");
  void line(double x1, double y1, double x2, double y2, const char* stroke, double width,
            const char* extra = "");
  void rect(double x, double y, double w, double h, const std::string& fill,
            const char* extra = "");
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

}  // namespace meander::svg
