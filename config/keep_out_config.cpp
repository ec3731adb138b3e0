// graph.keep_out: inline polygons and GeoJSON (RFC 7946) files -> keep-out zones in the
// planning frame (see keep_out_yaml.hpp, docs/config.md).
#include "config/keep_out_yaml.hpp"

#include "config/geodesy.hpp"
#include "config/number_text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace meander {

namespace {

using config_text::format_number;
using config_text::got;
using namespace yaml;

/// A ring of (lon, lat) degrees or planning-frame points.
using Ring = std::vector<Vec2>;
/// A polygon: its outer ring then its holes.
using Rings = std::vector<Ring>;

double lon_near(double lon, double ref) { return lon + 360.0 * std::round((ref - lon) / 360.0); }

/// A lon/lat ring -> the planning frame: each edge (closing edge included) densified along the
/// WGS84 geodesic to at most kKeepOutDensify_m, every point mapped.
Ring to_planning(const MissionConfig& m, const Ring& lonlat) {
  const GeoMissionConfig& g = m.geo;
  Ring out;
  const std::size_t n = lonlat.size();
  const bool closed = n >= 2 && lonlat.front() == lonlat.back();
  const std::size_t edges = closed ? n - 1 : n;
  for (std::size_t k = 0; k < edges; ++k) {
    const Vec2 a = lonlat[k], b = lonlat[(k + 1) % n];
    const double lon_a = lon_near(a.x(), g.origin_lon_deg);
    const double lon_b = lon_near(b.x(), lon_a);  // the short way round
    for (const auto& [lon, lat] : geodesic_points(lon_a, a.y(), lon_b, b.y(), kKeepOutDensify_m)) {
      double x = 0.0, y = 0.0;
      g.mapping->to_planar(lon, lat, x, y);
      out.emplace_back(x, y);
    }
  }
  return out;
}

/// A list of at least 3 finite numbers.
std::vector<double> read_coordinates(const Reader& r, const YAML::Node& n, const std::string& key,
                                     const char* what) {
  if (!n.IsSequence() || n.size() < 3)
    r.fail(key, std::string("must be a list of at least 3 ") + what + " (got " + describe(n) + ")", &n);
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(r.number(n[i], index_key(key, i)));
  return out;
}

// ---------------------------------------------------------------------------------------------
// GeoJSON

/// One zone of a GeoJSON file: a name and polygons of lon/lat rings.
struct GeoZone {
  std::string name;
  std::vector<Rings> polygons;
};

class GeoJsonReader {
 public:
  GeoJsonReader(const Reader& r, const YAML::Node& node, std::string key, std::string path)
      : r_(r), node_(node), key_(std::move(key)), path_(std::move(path)) {}

  std::vector<GeoZone> read() {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) fail("", "no such file");
    if (!std::filesystem::is_regular_file(path_, ec)) fail("", "is not a regular file");
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail("", "cannot be opened");
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      fail("", std::string("is not valid JSON (") + e.what() + ")");
    }
    std::vector<GeoZone> out;
    const std::string type = type_of(doc, "");
    if (type == "FeatureCollection") {
      const auto it = doc.find("features");
      if (it == doc.end() || !it->is_array()) fail("features", "must be a list of Features");
      for (std::size_t i = 0; i < it->size(); ++i)
        out.push_back(feature((*it)[i], "features[" + std::to_string(i) + "]", i));
      if (out.empty()) fail("features", "holds no Feature");
    } else if (type == "Feature") {
      out.push_back(feature(doc, "", 0));
    } else if (type == "Polygon" || type == "MultiPolygon") {
      out.push_back(GeoZone{default_name(0), geometry(doc, "")});
    } else {
      fail("type", "must be FeatureCollection, Feature, Polygon or MultiPolygon (got '" + type + "')");
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    r_.fail(key_, path_ + (where.empty() ? "" : ": " + where) + ": " + why, &node_);
  }
  static std::string at(const std::string& where, const std::string& k) {
    return where.empty() ? k : where + "." + k;
  }
  std::string default_name(std::size_t i) const {
    return std::filesystem::path(path_).filename().string() + "[" + std::to_string(i) + "]";
  }
  std::string type_of(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_object()) fail(where.empty() ? "the top level" : where, "must be a JSON object");
    const auto it = j.find("type");
    if (it == j.end() || !it->is_string()) fail(at(where, "type"), "must be a GeoJSON type name");
    return it->get<std::string>();
  }

  GeoZone feature(const nlohmann::json& f, const std::string& where, std::size_t i) const {
    const std::string type = type_of(f, where);
    if (type != "Feature") fail(at(where, "type"), "must be Feature (got '" + type + "')");
    GeoZone z;
    z.name = default_name(i);
    const auto props = f.find("properties");
    if (props != f.end() && props->is_object()) {
      const auto name = props->find("name");
      if (name != props->end() && name->is_string() && !name->get<std::string>().empty())
        z.name = name->get<std::string>();
    }
    const auto g = f.find("geometry");
    if (g == f.end() || g->is_null()) fail(at(where, "geometry"), "is missing (a keep-out zone needs a Polygon or MultiPolygon)");
    z.polygons = geometry(*g, at(where, "geometry"));
    return z;
  }

  std::vector<Rings> geometry(const nlohmann::json& g, const std::string& where) const {
    const std::string type = type_of(g, where);
    const auto c = g.find("coordinates");
    const std::string ck = at(where, "coordinates");
    if (type != "Polygon" && type != "MultiPolygon")
      fail(at(where, "type"), "must be Polygon or MultiPolygon (got '" + type + "')");
    if (c == g.end() || !c->is_array() || c->empty()) fail(ck, "must be a non-empty list");
    std::vector<Rings> out;
    if (type == "Polygon") {
      out.push_back(polygon(*c, ck));
    } else {
      for (std::size_t i = 0; i < c->size(); ++i)
        out.push_back(polygon((*c)[i], ck + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  Rings polygon(const nlohmann::json& p, const std::string& where) const {
    if (!p.is_array() || p.empty()) fail(where, "must be a non-empty list of linear rings");
    Rings out;
    for (std::size_t i = 0; i < p.size(); ++i) out.push_back(ring(p[i], where + "[" + std::to_string(i) + "]"));
    return out;
  }

  Ring ring(const nlohmann::json& r, const std::string& where) const {
    if (!r.is_array() || r.size() < 4)
      fail(where, "a linear ring must be a list of at least 4 positions (RFC 7946)");
    Ring out;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string pk = where + "[" + std::to_string(i) + "]";
      const nlohmann::json& q = r[i];
      if (!q.is_array() || q.size() < 2 || q.size() > 3 || !q[0].is_number() || !q[1].is_number())
        fail(pk, "a position must be [longitude, latitude] (or with an altitude)");
      const double lon = q[0].get<double>(), lat = q[1].get<double>();
      if (!(lon >= -180.0 && lon <= 180.0))
        fail(pk, "longitude must lie in [-180, 180]" + got(lon));
      if (!(lat >= -90.0 && lat <= 90.0)) fail(pk, "latitude must lie in [-90, 90]" + got(lat));
      out.emplace_back(lon, lat);
    }
    if (out.front() != out.back())
      fail(where, "a linear ring must be closed: its last position must equal its first");
    return out;
  }

  const Reader& r_;
  const YAML::Node& node_;
  std::string key_;
  std::string path_;
};

/// `closed: [{from, to}, ...]`: UTC (ISO 8601) in a geographic mission, field time in a planar
/// one; absolute (not yet shifted to the departure).
std::vector<ClosedWindow> read_windows(const Reader& r, const Section& is, const MissionConfig& m) {
  std::vector<ClosedWindow> out;
  if (!is.has("closed")) return out;
  const YAML::Node list = is.find("closed");
  const std::string key = is.key("closed");
  const char* shape = m.geo.enabled ? "{from: UTC, to: UTC}" : "{from: time, to: time}";
  if (!list.IsSequence() || list.size() == 0)
    r.fail(key, std::string("must be a non-empty list of windows ") + shape + " (got " + describe(list) + ")",
           &list);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string wk = index_key(key, i);
    const YAML::Node w = list[i];
    r.check_keys(w, wk, {"from", "to"});
    const Section ws(r, w, wk);
    auto time = [&](const char* k) {
      const YAML::Node n = ws.require(k, m.geo.enabled ? "UTC, ISO 8601" : "field time");
      if (!m.geo.enabled) return r.number(n, ws.key(k));
      const std::string text = r.text(n, ws.key(k));
      try {
        return parse_utc(text);
      } catch (const std::invalid_argument& e) {
        r.fail(ws.key(k), std::string("must be a UTC time in ISO 8601 (") + e.what() + ")", &n);
      }
    };
    ClosedWindow cw{time("from"), time("to")};
    if (!(cw.from < cw.to))
      r.fail(wk, "must end after it starts (to later than from)", &w);
    out.push_back(cw);
  }
  return out;
}

}  // namespace

void read_keep_out(const Reader& r, const YAML::Node& list, const std::string& key, MissionConfig& m) {
  m.keep_out.clear();
  m.keep_out_set.reset();
  if (!list.IsDefined() || list.IsNull()) return;
  const char* forms = m.geo.enabled ? "{file: zones.geojson} or {name, lon: [..], lat: [..]}"
                                    : "{name, x: [..], y: [..]}";
  if (!list.IsSequence())
    r.fail(key, std::string("must be a list of keep-out zones ") + forms + " (got " + describe(list) + ")",
           &list);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ik = index_key(key, i);
    const YAML::Node item = list[i];
    r.check_keys(item, ik, {"name", "file", "lon", "lat", "x", "y", "buffer_m", "closed"});
    const Section is(r, item, ik);
    const double buffer = is.number("buffer_m", 0.0);
    is.check(buffer >= 0.0, "buffer_m", "must be >= 0" + got(buffer));
    const std::vector<ClosedWindow> windows = read_windows(r, is, m);
    const std::string name =
        is.has("name") ? r.text(is.find("name"), is.key("name")) : "graph.keep_out[" + std::to_string(i) + "]";
    auto add = [&](const std::string& zone_name, const std::vector<Rings>& polygons, const std::string& file) {
      KeepOutConfig c;
      c.zone.name = zone_name;
      c.zone.buffer = buffer;
      c.zone.closed = windows;
      for (const Rings& rings : polygons) {
        KeepOutPolygon p;
        p.outer = rings.front();
        p.holes.assign(rings.begin() + 1, rings.end());
        c.zone.polygons.push_back(std::move(p));
      }
      c.key = ik;
      c.file = file;
      m.keep_out.push_back(std::move(c));
    };

    if (is.has("file")) {
      for (const char* k : {"lon", "lat", "x", "y", "name"})
        is.check(!is.has(k), k,
                 "a zone read from a file takes its rings and names from the file (give either "
                 "file or an inline polygon)");
      if (!m.geo.enabled)
        is.check(false, "file", "GeoJSON is WGS84 longitude/latitude: it needs a geographic mission (field kind forecast)");
      const YAML::Node fn = is.find("file");
      const std::string path = r.resolve_path(r.text(fn, is.key("file")));
      GeoJsonReader reader(r, fn, is.key("file"), path);
      for (const GeoZone& z : reader.read()) {
        std::vector<Rings> planar;
        for (const Rings& rings : z.polygons) {
          Rings p;
          for (const Ring& ring : rings) p.push_back(to_planning(m, ring));
          planar.push_back(std::move(p));
        }
        add(z.name, planar, path);
      }
      continue;
    }

    const char* ux = m.geo.enabled ? "lon" : "x";
    const char* uy = m.geo.enabled ? "lat" : "y";
    for (const char* k : m.geo.enabled ? std::vector<const char*>{"x", "y"} : std::vector<const char*>{"lon", "lat"})
      is.check(!is.has(k), k,
               m.geo.enabled ? "a geographic mission gives keep-out rings as lon/lat degrees (or a GeoJSON file)"
                             : "a planar mission gives keep-out rings as x/y in the planning frame");
    const YAML::Node nx = is.require(ux, m.geo.enabled ? "ring longitudes, degrees east" : "ring x, length units");
    const YAML::Node ny = is.require(uy, m.geo.enabled ? "ring latitudes, degrees north" : "ring y, length units");
    const auto xs = read_coordinates(r, nx, is.key(ux), m.geo.enabled ? "longitudes" : "x values");
    const auto ys = read_coordinates(r, ny, is.key(uy), m.geo.enabled ? "latitudes" : "y values");
    if (xs.size() != ys.size())
      r.fail(is.key(uy), "must have as many points as " + std::string(ux) + " (" + std::to_string(xs.size()) +
                             ", got " + std::to_string(ys.size()) + ")",
             &ny);
    Ring ring;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      if (m.geo.enabled) {
        if (!(xs[k] >= -180.0 && xs[k] <= 360.0)) {
          const YAML::Node e = nx[k];
          r.fail(index_key(is.key(ux), k), "must be a longitude in [-180, 360]" + got(xs[k]), &e);
        }
        if (!(ys[k] > -89.0 && ys[k] < 89.0)) {
          const YAML::Node e = ny[k];
          r.fail(index_key(is.key(uy), k), "must be a latitude in (-89, 89)" + got(ys[k]), &e);
        }
      }
      ring.emplace_back(xs[k], ys[k]);
    }
    if (m.geo.enabled) ring = to_planning(m, ring);
    add(name, {Rings{ring}}, "");
  }
}

void finish_keep_out(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  if (m.keep_out.empty()) return;
  const double epoch = m.geo.enabled ? m.geo.depart_unix_s : 0.0;
  std::vector<KeepOutZone> zones;
  for (KeepOutConfig& c : m.keep_out) {
    for (ClosedWindow& w : c.zone.closed) {
      w.from -= epoch;
      w.to -= epoch;
    }
    zones.push_back(c.zone);
  }
  std::shared_ptr<const KeepOutSet> set;
  // The set's own checks (rings of fewer than 3 distinct points, ...), mapped to their key.
  for (std::size_t i = 0; i < zones.size(); ++i) {
    try {
      KeepOutSet one({zones[i]});
    } catch (const std::invalid_argument& e) {
      const KeepOutConfig& c = m.keep_out[i];
      throw ConfigError(r.file(), c.key, (c.file.empty() ? "" : c.file + ": ") + e.what());
    }
  }
  set = std::make_shared<const KeepOutSet>(std::move(zones));
  m.keep_out_set = set;
  const YAML::Node mission = root["mission"];
  for (const char* k : {"start", "goal"}) {
    const bool start = std::string(k) == "start";
    const Vec2 p = start ? m.start : m.goal;
    const int z = set->zone_at(p, m.departure_time);
    if (z < 0) continue;
    const KeepOutConfig& c = m.keep_out[static_cast<std::size_t>(z)];
    const YAML::Node n = mission[k];
    const double buffer = c.zone.buffer;
    const Vec2 given = m.geo.enabled ? (start ? m.geo.start_lonlat : m.geo.goal_lonlat) : p;
    const std::string at =
        m.geo.enabled ? "(lon " + format_number(given.x()) + ", lat " + format_number(given.y()) + ")"
                      : "[" + format_number(given.x()) + ", " + format_number(given.y()) + "]";
    r.fail(std::string("mission.") + k,
           at + " lies in the keep-out zone '" + c.zone.name + "' (" + c.key +
               (buffer > 0.0 ? ", within its buffer of " + format_number(buffer) : "") +
               "), closed at the departure",
           &n);
  }
}

}  // namespace meander
