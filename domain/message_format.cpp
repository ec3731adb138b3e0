#include "message_format.hpp"

#include "utc_time.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace meander {

namespace {
std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

std::string MessageFormat::point(const Vec2& p) const {
  if (!geographic()) return "(" + number(p.x()) + ", " + number(p.y()) + ")";
  double lon = 0.0, lat = 0.0;
  geo->mapping->to_geographic(p.x(), p.y(), lon, lat);
  char buf[96];
  std::snprintf(buf, sizeof buf, "(lon %.5f, lat %.5f)", lon, lat);
  return buf;
}

std::string MessageFormat::time(double t) const {
  if (!geographic()) return number(t);
  if (!std::isfinite(t)) return "never";
  return iso8601_utc(geo->epoch_unix_s + t);
}

std::string MessageFormat::length(double d) const {
  if (!geographic()) return number(d);
  char buf[48];
  if (std::abs(d) >= 1000.0)
    std::snprintf(buf, sizeof buf, "%.1f km", d / 1000.0);
  else
    std::snprintf(buf, sizeof buf, "%.0f m", d);
  return buf;
}

std::string MessageFormat::duration(double d) const {
  if (!geographic()) return number(d);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f h", d / 3600.0);
  return buf;
}

std::string MessageFormat::speed(double v) const {
  if (!geographic()) return number(v);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f m/s", v);
  return buf;
}

}  // namespace meander
