#include "config/mission_config.hpp"

#include "config/number_text.hpp"
#include "config/field_sources.hpp"
#include "config/geodesy.hpp"
#include "config/keep_out_yaml.hpp"
#include "config/mission_yaml.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

namespace meander {

namespace {

// ---------------------------------------------------------------------------------------------
// Text helpers

using config_text::format_number;
using config_text::got;

using namespace yaml;  // Reader, describe, join, child_key, ... (config/yaml_reader.hpp)


// ---------------------------------------------------------------------------------------------
// Sections

const std::vector<std::string> kSections{"field",  "vehicle", "uncertainty", "domain",
                                         "graph",  "search",  "cost",        "robust",
                                         "mission", "scan",   "outputs",     "runtime",
                                         "energy",  "daemon"};
/// `lon` shifted by whole turns to lie within 180 degrees of `ref`: compares longitudes written
/// in different conventions (0..360 and -180..180) and across the antimeridian.
double lon_near(double lon, double ref) { return lon + 360.0 * std::round((ref - lon) / 360.0); }

/// The section `name` of the root: required sections must be non-empty maps, optional ones may
/// be absent or empty (every key takes its default).
Section section(const Reader& r, const YAML::Node& root, const std::string& name,
                const std::vector<std::string>& keys, bool required) {
  const YAML::Node n = root[name];
  if (!n.IsDefined() || n.IsNull()) {
    if (required)
      r.fail(name, std::string(n.IsDefined() ? "required section is empty" : "required section is missing") +
                       " (keys: " + join(keys) + ")",
             n.IsDefined() ? &n : nullptr);
    return Section(r, YAML::Node(YAML::NodeType::Undefined), name);
  }
  r.check_keys(n, name, keys, "unknown key");
  return Section(r, n, name);
}

void read_field(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const YAML::Node n = root["field"];
  if (!n.IsDefined() || n.IsNull())
    r.fail("field", std::string("required section is ") + (n.IsDefined() ? "empty" : "missing") +
                        " (keys: kind, then the keys of that kind)",
           n.IsDefined() ? &n : nullptr);
  if (!n.IsMap())
    r.fail("field", "must be a map of keys (kind, ...), got " + describe(n), &n);
  // The field's kind, its keys and their reading: the registry (config/field_sources.hpp).
  if (read_field_map(r, n, m.field).geographic) m.geo.enabled = true;
}

// ---------------------------------------------------------------------------------------------
// Plausible ranges. A geographic mission is in metres, seconds and m/s, so a value far outside
// what gliders do is most likely a unit slip (cm/s for m/s, a percentage for a fraction, hours
// for seconds); it is an error with a guess at the slip, and a documented key lets a real
// outlier through. Planar (dimensionless) missions get none of these, except the relative
// uncertainty bounds, which are fractions in every frame.

constexpr double kGliderSpeedMin = 0.01, kGliderSpeedMax = 2.5;  // m/s (gliders fly 0.1-1.5)
constexpr double kSpacingMin = 10.0;                              // m
constexpr double kHoldMin = 60.0;                                 // s
constexpr double kAbsCurrentErrorMax = 3.0;                       // m/s
constexpr double kForecastSigmaMax = 10.0;                        // standard deviations

bool inside(double v, double lo, double hi) { return v >= lo && v <= hi; }

/// `flag: true` when the optional boolean key is present and true.
bool allowed(const Reader& r, const Section& s, const std::string& k) {
  return s.has(k) && r.boolean(s.find(k), s.key(k));
}

void read_vehicle(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "vehicle", {"speed", "allow_unusual_speed"}, true);
  m.vehicle_speed = s.required_number("speed", "speed through water, velocity units, > 0");
  s.check(m.vehicle_speed > 0.0, "speed", "must be > 0" + got(m.vehicle_speed));
  const bool unusual = allowed(r, s, "allow_unusual_speed");
  const double v = m.vehicle_speed;
  if (m.geo.enabled && !unusual && !inside(v, kGliderSpeedMin, kGliderSpeedMax)) {
    std::string why = format_number(v) + " m/s is no glider speed (gliders fly 0.1-1.5 m/s; a " +
                      "geographic mission takes " + format_number(kGliderSpeedMin) + "-" +
                      format_number(kGliderSpeedMax) + " m/s)";
    if (inside(v / 100.0, kGliderSpeedMin, kGliderSpeedMax))
      why += "; " + format_number(v / 100.0) + " m/s, given in cm/s?";
    else if (inside(v / 1000.0, kGliderSpeedMin, kGliderSpeedMax))
      why += "; " + format_number(v / 1000.0) + " m/s, given in mm/s?";
    s.check(false, "speed", why + " (vehicle.allow_unusual_speed: true accepts it)");
  }
}

// ---------------------------------------------------------------------------------------------
// uncertainty.current_mode ensemble / calibrated (config/uncertainty_calibration.hpp,
// docs/uncertainty.md): the keys only; the files are read by finish_data_uncertainty (the
// parser's last step, calibrated) and by the forecast snapshot (ensemble).

/// One file or a series of files, resolved against the mission's folder.
std::vector<std::string> read_files(const Reader& r, const YAML::Node& n, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& [item, item_key] : r.one_or_more(n, key, "a file name", "file names"))
    out.push_back(r.resolve_path(r.text(item, item_key)));
  return out;
}

/// `pairs` / `holdout`: a list of {forecast: FILES, analysis: FILES}.
std::vector<ForecastPairConfig> read_pairs(const Reader& r, const YAML::Node& list, const std::string& key,
                                           bool required) {
  if (!list.IsSequence() || (required && list.size() == 0))
    r.fail(key, "must be a" + std::string(required ? " non-empty" : "") +
                    " list of {forecast: FILE, analysis: FILE} pairs (got " + describe(list) + ")",
           &list);
  std::vector<ForecastPairConfig> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item_key = index_key(key, i);
    const YAML::Node item = list[i];
    r.check_keys(item, item_key, {"forecast", "analysis"}, "unknown key (a pair is {forecast, analysis})");
    const Section ps(r, item, item_key);
    ForecastPairConfig p;
    p.key = item_key;
    p.forecast = read_files(r, ps.require("forecast", "the forecast file(s) of the pair"), ps.key("forecast"));
    p.analysis = read_files(r, ps.require("analysis", "the analysis file(s): the truth at the forecast's times"),
                            ps.key("analysis"));
    out.push_back(std::move(p));
  }
  return out;
}

/// The data-derived current modes: true (and m.data_uncertainty filled) when current_mode is
/// ensemble or calibrated.
bool read_data_uncertainty(const Reader& r, const Section& s, MissionConfig& m) {
  using Source = DataUncertaintyConfig::Source;
  DataUncertaintyConfig& d = m.data_uncertainty;
  d = DataUncertaintyConfig{};
  const std::string mode = s.has("current_mode") ? r.text(s.find("current_mode"), s.key("current_mode")) : "";
  if (mode == "ensemble") d.source = Source::ensemble;
  if (mode == "calibrated") d.source = Source::calibrated;
  for (const auto& [k, src] : {std::pair{"ensemble", Source::ensemble}, std::pair{"calibration", Source::calibrated}})
    s.check(!s.has(k) || d.source == src, k,
            std::string("only means something with current_mode: ") +
                (src == Source::ensemble ? "ensemble" : "calibrated"));
  if (d.source == Source::none) return false;
  const std::string what = d.source == Source::ensemble ? "the ensemble" : "the forecast/analysis pairs";
  s.check(m.field.kind == FieldConfig::Kind::forecast, "current_mode",
          mode + " needs a forecast mission (field.kind forecast): the bounds come from forecast files");
  // ensemble: current, current_u, current_v multiply the half-width (default 1), as sigmas do
  // in current_mode forecast; calibrated bounds are what they are.
  if (d.source == Source::calibrated)
    for (const char* k : {"current", "current_u", "current_v"})
      s.check(!s.has(k), k,
              std::string("is derived from ") + what + " with current_mode " + mode + "; remove it");
  if (d.source == Source::ensemble) {
    s.check(m.field.forecast.u_err_var.empty(), "current_mode",
            "ensemble puts the members' spread where the file's error variables would go: drop "
            "field.u_err_var and field.v_err_var (or plan on them with current_mode forecast)");
    const YAML::Node n = s.require("ensemble", "{members: [FILE, ...], statistic: envelope | quantile}");
    const std::string key = s.key("ensemble");
    r.check_keys(n, key, {"members", "statistic", "quantile"});
    const Section es(r, n, key);
    EnsembleConfig& e = d.ensemble;
    const YAML::Node members = es.require("members", "the ensemble members' files, one entry per member");
    if (!members.IsSequence() || members.size() == 0)
      r.fail(es.key("members"),
             "must be a non-empty list of member files, one entry (a file or a list of files) per member (got " +
                 describe(members) + ")",
             &members);
    for (std::size_t i = 0; i < members.size(); ++i)
      e.members.push_back(read_files(r, members[i], index_key(es.key("members"), i)));
    if (es.has("statistic")) {
      const YAML::Node sn = es.find("statistic");
      const std::string v = r.text(sn, es.key("statistic"));
      if (v == "envelope")
        e.statistic = EnsembleConfig::Statistic::envelope;
      else if (v == "quantile")
        e.statistic = EnsembleConfig::Statistic::quantile;
      else
        r.fail(es.key("statistic"), "must be envelope or quantile (got '" + v + "')", &sn);
    }
    es.check(!es.has("quantile") || e.statistic == EnsembleConfig::Statistic::quantile, "quantile",
             "only means something with statistic: quantile");
    e.quantile = es.number("quantile", e.quantile);
    es.check(e.quantile > 0.0 && e.quantile <= 1.0, "quantile",
             "must lie in (0, 1] (a fraction: 0.9 is the 90 % quantile)" + got(e.quantile) +
                 (e.quantile > 1.0 && e.quantile <= 100.0 ? "; " + format_number(e.quantile / 100.0) + "?"
                                                         : std::string()));
  } else {
    const YAML::Node n = s.require("calibration", "{pairs: [{forecast: FILE, analysis: FILE}, ...], coverage: 0.95}");
    const std::string key = s.key("calibration");
    r.check_keys(n, key, {"pairs", "coverage", "holdout", "window", "method", "error_model"});
    const Section cs(r, n, key);
    CalibrationConfig& c = d.calibration;
    if (cs.has("pairs") == cs.has("error_model"))
      r.fail(key,
             cs.has("pairs") ? "give pairs (forecast/analysis files) or error_model (a random error model), not both"
                             : "needs pairs: [{forecast: FILE, analysis: FILE}, ...] (or error_model: {rms, "
                               "length_scale_km, time_scale_h})",
             &n);
    if (cs.has("pairs")) {
      c.pairs = read_pairs(r, cs.find("pairs"), cs.key("pairs"), true);
      if (cs.has("holdout")) c.holdout = read_pairs(r, cs.find("holdout"), cs.key("holdout"), false);
    } else {
      cs.check(!cs.has("holdout"), "holdout",
               "only means something with pairs (an error_model holds out fields with error_model.holdout)");
      const YAML::Node en = cs.find("error_model");
      const std::string ek = cs.key("error_model");
      r.check_keys(en, ek, {"rms", "length_scale_km", "time_scale_h", "realisations", "holdout", "seed",
                            "divergence_free"});
      const Section es(r, en, ek);
      ErrorModelConfig e;
      e.rms = es.required_number("rms", "the error's RMS per component, m/s, > 0");
      es.check(e.rms > 0.0 && e.rms <= kAbsCurrentErrorMax, "rms",
               "must lie in (0, " + format_number(kAbsCurrentErrorMax) + "] m/s" + got(e.rms) +
                   (e.rms > kAbsCurrentErrorMax ? "; " + format_number(e.rms / 100.0) + " m/s, given in cm/s?"
                                                : std::string()));
      const double L = es.required_number("length_scale_km", "the error's decorrelation length, km, > 0");
      es.check(L > 0.0 && std::isfinite(L), "length_scale_km", "must be > 0" + got(L));
      const double T = es.required_number("time_scale_h", "the error's decorrelation time, h, > 0");
      es.check(T > 0.0 && std::isfinite(T), "time_scale_h", "must be > 0" + got(T));
      e.length_scale_m = 1000.0 * L;
      e.time_scale_s = 3600.0 * T;
      const auto count = [&](const char* k, double fallback, double lo) {
        const double v = es.number(k, fallback);
        es.check(v >= lo && v <= 1000.0 && v == std::floor(v), k,
                 "must be a whole number in [" + format_number(lo) + ", 1000]" + got(v));
        return static_cast<int>(v);
      };
      e.realisations = count("realisations", e.realisations, 1.0);
      e.holdout = count("holdout", e.holdout, 0.0);
      const double seed = es.number("seed", 1.0);
      es.check(seed >= 0.0 && seed <= 2147483647.0 && seed == std::floor(seed), "seed",
               "must be a whole number in [0, 2147483647]" + got(seed));
      e.seed = static_cast<std::uint64_t>(seed);
      if (es.has("divergence_free")) e.divergence_free = r.boolean(es.find("divergence_free"), es.key("divergence_free"));
      c.error_model = e;
    }
    c.coverage = cs.number("coverage", c.coverage);
    cs.check(c.coverage > 0.0 && c.coverage < 1.0, "coverage",
             "must lie in (0, 1) (the fraction of errors the bound covers: 0.95)" + got(c.coverage) +
                 (c.coverage > 1.0 && c.coverage < 100.0 ? "; " + format_number(c.coverage / 100.0) + " for " +
                                                               format_number(c.coverage) + " %?"
                                                         : std::string()));
    if (cs.has("method")) {
      const YAML::Node mn = cs.find("method");
      const std::string v = r.text(mn, cs.key("method"));
      if (v == "linear")
        c.method = QuantileMethod::linear;
      else if (v == "conformal")
        c.method = QuantileMethod::conformal;
      else
        r.fail(cs.key("method"),
               "must be linear (numpy's default quantile) or conformal (the ceil((n + 1) q)-th smallest error) (got '" +
                   v + "')",
               &mn);
    }
    if (cs.has("window")) {
      const YAML::Node wn = cs.find("window");
      const std::string wk = cs.key("window");
      if (!wn.IsMap())
        r.fail(wk, "must be {length_km: L, time_h: T}: the track the error is averaged along (got " + describe(wn) + ")",
               &wn);
      r.check_keys(wn, wk, {"length_km", "time_h"});
      const Section ws(r, wn, wk);
      const double L = ws.required_number("length_km", "the track's length, km, >= 0 (about the route's)");
      ws.check(L >= 0.0 && std::isfinite(L), "length_km", "must be >= 0" + got(L));
      const double T = ws.required_number("time_h", "the time the track is flown in, h, >= 0 (about the trip's)");
      ws.check(T >= 0.0 && std::isfinite(T), "time_h", "must be >= 0" + got(T));
      c.window.length_m = 1000.0 * L;
      c.window.time_s = 3600.0 * T;
    }
  }
  return true;
}

ErrorMode read_mode(const Reader& r, const Section& s, const std::string& k) {
  if (!s.has(k)) return ErrorMode::relative;
  const YAML::Node n = s.find(k);
  const std::string v = r.text(n, s.key(k));
  // forecast-error bounds exist for the currents only
  if (const auto mode = from_string<ErrorMode>(v); mode && (*mode != ErrorMode::forecast || k == "current_mode"))
    return *mode;
  r.fail(s.key(k),
         std::string("must be relative") +
             (k == "current_mode" ? ", absolute, forecast, ensemble or calibrated" : " or absolute") +
             " (got '" + v + "')",
         &n);
}

void read_uncertainty(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "uncertainty",
                            {"current", "current_u", "current_v", "speed", "current_mode",
                             "speed_mode", "interior_points", "allow_unusual", "ensemble",
                             "calibration"},
                            false);
  ErrorBounds& e = m.errors;
  e = ErrorBounds{};
  const auto bound = [&](const std::string& k, double fallback) {
    const double v = s.number(k, fallback);
    s.check(v >= 0.0, k, "must be >= 0" + got(v));
    return v;
  };
  const double current = bound("current", 0.0);
  e.current_u = bound("current_u", current);
  e.current_v = bound("current_v", current);
  e.speed = bound("speed", 0.0);
  // current_mode ensemble / calibrated: bounds from data (read_data_uncertainty, below).
  if (read_data_uncertainty(r, s, m)) {
    const bool ensemble = m.data_uncertainty.source == DataUncertaintyConfig::Source::ensemble;
    // ensemble: the half-width is the grid's error, taken once (sigma 1); calibrated: the
    // bounds come from finish_data_uncertainty.
    e.current_mode = ensemble ? ErrorMode::forecast : ErrorMode::absolute;
    const double scale = ensemble ? s.number("current", 1.0) : 0.0;  // ensemble: a multiplier, 1
    e.current_u = ensemble ? s.number("current_u", scale) : 0.0;
    e.current_v = ensemble ? s.number("current_v", scale) : 0.0;
  } else
    e.current_mode = read_mode(r, s, "current_mode");
  e.speed_mode = read_mode(r, s, "speed_mode");
  if (e.current_mode == ErrorMode::forecast && m.data_uncertainty.source == DataUncertaintyConfig::Source::none)
    s.check(m.field.kind == FieldConfig::Kind::forecast && !m.field.forecast.u_err_var.empty(),
            "current_mode",
            "forecast needs a forecast field with error variables (field.u_err_var, field.v_err_var)");
  // Bounds far outside what a forecast's error can be: a percentage for a fraction, cm/s for
  // m/s, or sigmas that are no box.
  if (!allowed(r, s, "allow_unusual"))
    for (const char* k : {"current", "current_u", "current_v"}) {
      if (!s.has(k)) continue;
      const double v = s.number(k, 0.0);
      const std::string hint = " (uncertainty.allow_unusual: true accepts it)";
      if (e.current_mode == ErrorMode::relative && v > 1.0)
        s.check(false, k,
                format_number(v) + " is relative (a fraction of the local current, current_mode " +
                    "relative): " + format_number(v / 100.0) + " for " + format_number(v) +
                    " %? A bound above 1 lets the current reverse" + hint);
      if (e.current_mode == ErrorMode::absolute && m.geo.enabled && v > kAbsCurrentErrorMax)
        s.check(false, k,
                format_number(v) + " m/s is no current error (current_mode absolute is in m/s, " +
                    "at most " + format_number(kAbsCurrentErrorMax) + "); " + format_number(v / 100.0) +
                    " m/s, given in cm/s?" + hint);
      if (e.current_mode == ErrorMode::forecast && v > kForecastSigmaMax)
        s.check(false, k,
                format_number(v) + " standard deviations of the forecast's error is no box " +
                    "(current_mode forecast: 2 is a 2-sigma box; at most " +
                    format_number(kForecastSigmaMax) + ")" + hint);
    }
  if (e.speed_mode == ErrorMode::relative)
    s.check(e.speed < 1.0, "speed",
            "a relative speed bound must be < 1, or the vehicle could stop" + got(e.speed) +
                (e.speed < 100.0 ? "; " + format_number(e.speed / 100.0) + " for " +
                                       format_number(e.speed) + " %?"
                                 : std::string()));
  else
    s.check(e.speed < m.vehicle_speed, "speed",
            "an absolute speed bound must be less than vehicle.speed (" +
                format_number(m.vehicle_speed) + "), or the vehicle could stop" + got(e.speed));

  m.interior_points.clear();
  if (s.has("interior_points")) {
    const YAML::Node list = s.find("interior_points");
    const std::string key = s.key("interior_points");
    if (!list.IsSequence() && !list.IsNull())
      r.fail(key, "must be a list of [s_u, s_v, s_speed] points (got " + describe(list) + ")",
             &list);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item_key = index_key(key, i);
      const auto q = r.numbers(list[i], item_key, 3, "[s_u, s_v, s_speed]");
      for (std::size_t c = 0; c < 3; ++c)
        if (!(q[c] >= -1.0 && q[c] <= 1.0)) {
          const YAML::Node component = list[i][c];
          r.fail(index_key(item_key, c), "must lie in [-1, 1]" + got(q[c]), &component);
        }
      m.interior_points.push_back({q[0], q[1], q[2]});
    }
  }
}

/// A [min, max] pair with max > min (or >= when `allow_equal`).
std::pair<double, double> read_range(const Reader& r, const YAML::Node& n, const std::string& key,
                                     bool allow_equal = false) {
  const auto v = r.numbers(n, key, 2, "[min, max]");
  if (!(allow_equal ? v[1] >= v[0] : v[1] > v[0]))
    r.fail(key,
           std::string("must be [min, max] with max ") + (allow_equal ? ">=" : ">") + " min (got [" +
               format_number(v[0]) + ", " + format_number(v[1]) + "])",
           &n);
  return {v[0], v[1]};
}

Rect read_rect(const Reader& r, const Section& s) {
  const auto x = read_range(r, s.require("x", "[x_min, x_max]"), s.key("x"));
  const auto y = read_range(r, s.require("y", "[y_min, y_max]"), s.key("y"));
  return Rect{x.first, x.second, y.first, y.second};
}

std::string rect_text(const Rect& b) {
  return "x [" + format_number(b.x_min) + ", " + format_number(b.x_max) + "], y [" +
         format_number(b.y_min) + ", " + format_number(b.y_max) + "]";
}

void read_domain(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  if (!m.geo.enabled) {
    const Section s = section(r, root, "domain", {"x", "y"}, true);
    m.domain = read_rect(r, s);
    return;
  }
  // A forecast mission: a WGS84 box, or a box in metres about `origin`, planned in metres on
  // the tangent plane about `origin`.
  const Section s = section(r, root, "domain", {"lon", "lat", "x", "y", "origin"}, true);
  GeoMissionConfig& g = m.geo;
  const bool metric = s.has("x") || s.has("y");
  if (metric) {
    s.check(!s.has("lon") && !s.has("lat"), s.has("lon") ? "lon" : "lat",
            "give the box either as lon/lat or as x/y metres about origin, not both");
    m.domain = read_rect(r, s);
    const auto o = r.numbers(s.require("origin", "[lon, lat] of the planning frame's origin, degrees"),
                             s.key("origin"), 2, "[lon, lat]");
    s.check(o[0] >= -180.0 && o[0] <= 360.0 && o[1] > -89.0 && o[1] < 89.0, "origin",
            "must be a longitude in [-180, 360] and a latitude in (-89, 89)");
    g.origin_lon_deg = o[0];
    g.origin_lat_deg = o[1];
    g.mapping = std::make_shared<LocalCartesianMapping>(o[0], o[1]);
    g.lon_min_deg = g.lat_min_deg = 1e300;
    g.lon_max_deg = g.lat_max_deg = -1e300;
    for (int i = 0; i <= 64; ++i) {
      const double f = i / 64.0;
      const Rect& d = m.domain;
      const double xs = d.x_min + f * (d.x_max - d.x_min), ys = d.y_min + f * (d.y_max - d.y_min);
      for (auto [x, y] : {std::pair{xs, d.y_min}, std::pair{xs, d.y_max}, std::pair{d.x_min, ys},
                          std::pair{d.x_max, ys}}) {
        double lon, lat;
        g.mapping->to_geographic(x, y, lon, lat);
        lon = lon_near(lon, o[0]);  // the origin's convention, continuous across any seam
        g.lon_min_deg = std::min(g.lon_min_deg, lon);
        g.lon_max_deg = std::max(g.lon_max_deg, lon);
        g.lat_min_deg = std::min(g.lat_min_deg, lat);
        g.lat_max_deg = std::max(g.lat_max_deg, lat);
      }
    }
    s.check(std::isfinite(g.lon_min_deg) && g.lon_max_deg - g.lon_min_deg < 180.0 &&
                g.lat_min_deg > -89.0 && g.lat_max_deg < 89.0,
            "x", "the box is too large for a tangent-plane mission");
    return;
  }
  const auto lon = read_range(r, s.require("lon", "[lon_min, lon_max], degrees east"), s.key("lon"));
  const auto lat = read_range(r, s.require("lat", "[lat_min, lat_max], degrees north"), s.key("lat"));
  s.check(lon.first >= -180.0 && lon.second <= 360.0 && lon.second - lon.first < 180.0, "lon",
          "must lie within [-180, 360] and span less than 180 degrees");
  s.check(lat.first > -89.0 && lat.second < 89.0, "lat", "must lie within (-89, 89) degrees");
  g.lon_min_deg = lon.first;
  g.lon_max_deg = lon.second;
  g.lat_min_deg = lat.first;
  g.lat_max_deg = lat.second;
  g.origin_lon_deg = 0.5 * (lon.first + lon.second);
  g.origin_lat_deg = 0.5 * (lat.first + lat.second);
  if (s.has("origin")) {
    const auto o = r.numbers(s.find("origin"), s.key("origin"), 2, "[lon, lat]");
    s.check(o[0] >= lon.first && o[0] <= lon.second && o[1] >= lat.first && o[1] <= lat.second,
            "origin", "must lie inside the domain's lon/lat box");
    g.origin_lon_deg = o[0];
    g.origin_lat_deg = o[1];
  }
  g.mapping = std::make_shared<LocalCartesianMapping>(g.origin_lon_deg, g.origin_lat_deg);
  // The planning rectangle: the bounding box of the projected lon/lat box's outline.
  Rect b{1e300, -1e300, 1e300, -1e300};
  for (int i = 0; i <= 64; ++i) {
    const double f = i / 64.0;
    const double lo_f = lon.first + f * (lon.second - lon.first);
    const double la_f = lat.first + f * (lat.second - lat.first);
    for (auto [lo, la] : {std::pair{lo_f, lat.first}, std::pair{lo_f, lat.second},
                          std::pair{lon.first, la_f}, std::pair{lon.second, la_f}}) {
      double x, y;
      g.mapping->to_planar(lo, la, x, y);
      b.x_min = std::min(b.x_min, x);
      b.x_max = std::max(b.x_max, x);
      b.y_min = std::min(b.y_min, y);
      b.y_max = std::max(b.y_max, y);
    }
  }
  m.domain = b;
}

/// Vertices per axis exactly as GridGraph computes them.
double grid_count(double extent, double spacing) { return std::floor(extent / spacing + 1e-9) + 1.0; }

void read_graph(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "graph",
                            {"spacing", "connectivity", "forbidden", "keep_out", "allow_unusual_spacing"}, true);
  m.spacing = s.required_number(
      "spacing", m.geo.enabled ? "distance between grid vertices, metres, > 0"
                               : "distance between grid vertices, length units, > 0");
  s.check(m.spacing > 0.0, "spacing", "must be > 0" + got(m.spacing));
  if (m.geo.enabled && m.spacing < kSpacingMin && !allowed(r, s, "allow_unusual_spacing")) {
    std::string why = format_number(m.spacing) + " m is finer than any forecast resolves (a " +
                      "geographic mission's spacing is in metres, at least " +
                      format_number(kSpacingMin) + ")";
    why += m.spacing < 1.0 ? "; " + format_number(m.spacing) + " degrees is about " +
                                 format_number(std::round(m.spacing * 111.32)) + " km: given in degrees?"
                           : "; " + format_number(m.spacing * 1000.0) + " m, given in km?";
    s.check(false, "spacing", why + " (graph.allow_unusual_spacing: true accepts it)");
  }
  const double nx = grid_count(m.domain.x_max - m.domain.x_min, m.spacing);
  const double ny = grid_count(m.domain.y_max - m.domain.y_min, m.spacing);
  const std::string grid = "a grid of " + format_number(nx) + " x " + format_number(ny) + " vertices";
  s.check(nx >= 2.0 && ny >= 2.0, "spacing",
          format_number(m.spacing) + " is too large for the domain: it gives " + grid +
              ", and at least 2 per axis are needed");
  s.check(nx * ny <= 2147483648.0, "spacing",
          format_number(m.spacing) + " is too small for the domain: it gives " + grid +
              ", more than the 2^31 supported");
  // A search keeps 29 bytes of labels per vertex; refuse what cannot fit in memory here.
  s.check(nx * ny * 29.0 <= 8.0 * 1073741824.0, "spacing",
          format_number(m.spacing) + " gives " + grid + ", whose search labels would need " +
              format_number(std::round(nx * ny * 29.0 / 1073741824.0)) +
              " GiB (at most 8 GiB; use a coarser spacing)");

  const double connectivity = s.number("connectivity", 16.0);
  s.check(connectivity == 8.0 || connectivity == 16.0 || connectivity == 32.0, "connectivity",
          "must be 8, 16 or 32" + got(connectivity));
  m.connectivity = static_cast<int>(connectivity);

  m.forbidden.clear();
  if (s.has("forbidden")) {
    const YAML::Node list = s.find("forbidden");
    const std::string key = s.key("forbidden");
    if (!list.IsSequence() && !list.IsNull())
      r.fail(key, "must be a list of rectangles {x: [min, max], y: [min, max]} (got " +
                      describe(list) + ")",
             &list);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item_key = index_key(key, i);
      const YAML::Node item = list[i];
      if (m.geo.enabled) {
        r.check_keys(item, item_key, {"lon", "lat"}, "unknown key (a geographic mission uses lon, lat)");
        const Section is(r, item, item_key);
        const auto lo = read_range(r, is.require("lon", "[lon_min, lon_max]"), is.key("lon"));
        const auto la = read_range(r, is.require("lat", "[lat_min, lat_max]"), is.key("lat"));
        m.geo.forbidden_lonlat.push_back(Rect{lo.first, lo.second, la.first, la.second});
      } else {
        r.check_keys(item, item_key, {"x", "y"}, "unknown key");
        m.forbidden.push_back(read_rect(r, Section(r, item, item_key)));
      }
    }
  }
  // Keep-out zones (config/keep_out_config.cpp); windows are shifted once the departure is read.
  read_keep_out(r, s.find("keep_out"), s.key("keep_out"), m);
}

void read_search(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s =
      section(r, root, "search",
              {"algorithm", "dphi_max_deg", "zermelo_steps", "stop_at_goal", "refine",
               "refine_leg_spacings", "refine_work"},
              false);
  m.search = SearchSettings{};
  m.refine = RefineSettings{};
  if (s.has("algorithm")) {
    const YAML::Node n = s.find("algorithm");
    const std::string text = r.text(n, s.key("algorithm"));
    const auto a = parse_algorithm(text);
    if (!a) {
      std::vector<std::string> names;
      for (Algorithm x : all_algorithms()) names.emplace_back(name(x));
      r.fail(s.key("algorithm"), "unknown algorithm '" + text + "' (valid: " + join(names) + ")", &n);
    }
    m.search.algorithm = *a;
  }
  const double dphi_deg = s.number("dphi_max_deg", 30.0);
  s.check(dphi_deg > 0.0 && dphi_deg <= 180.0, "dphi_max_deg",
          "must be > 0 and <= 180 degrees" + got(dphi_deg));
  m.search.dphi_max_rad = dphi_deg * kPi / 180.0;
  m.search.zermelo_steps = s.integer("zermelo_steps", m.search.zermelo_steps, 1, 63);
  if (s.has("stop_at_goal")) m.search.stop_at_goal = r.boolean(s.find("stop_at_goal"), s.key("stop_at_goal"));
  if (s.has("refine")) m.refine.enabled = r.boolean(s.find("refine"), s.key("refine"));
  m.refine.finest_leg_spacings = s.number("refine_leg_spacings", m.refine.finest_leg_spacings);
  s.check(m.refine.finest_leg_spacings >= 0.5 && m.refine.finest_leg_spacings <= 1000.0,
          "refine_leg_spacings",
          "must be >= 0.5 and <= 1000 grid spacings" + got(m.refine.finest_leg_spacings));
  m.refine.work_fraction = s.number("refine_work", m.refine.work_fraction);
  s.check(m.refine.work_fraction > 0.0 && m.refine.work_fraction <= 1000.0, "refine_work",
          "must be > 0 and <= 1000 (times the search's current-model calls)" +
              got(m.refine.work_fraction));
}

void read_cost(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s =
      section(r, root, "cost",
              {"max_substep_length", "min_substeps", "max_substep_time_fraction", "min_ground_speed",
               "max_hold", "hold_step"},
              false);
  m.cost = CostSettings{};
  m.cost.max_substep_length = s.number("max_substep_length", m.cost.max_substep_length);
  s.check(m.cost.max_substep_length >= 0.0, "max_substep_length",
          "must be >= 0 (0 means min_substeps per edge)" + got(m.cost.max_substep_length));
  m.cost.min_substeps = s.integer("min_substeps", m.cost.min_substeps, 1);
  m.cost.max_substep_time_fraction =
      s.number("max_substep_time_fraction", m.cost.max_substep_time_fraction);
  s.check(m.cost.max_substep_time_fraction >= 0.0, "max_substep_time_fraction",
          "must be >= 0 (0 disables the time limit)" + got(m.cost.max_substep_time_fraction));
  m.cost.min_ground_speed = s.number("min_ground_speed", m.cost.min_ground_speed);
  s.check(m.cost.min_ground_speed > 0.0, "min_ground_speed",
          "must be > 0" + got(m.cost.min_ground_speed));
  m.cost.max_hold = s.number("max_hold", m.cost.max_hold);
  s.check(m.cost.max_hold >= 0.0, "max_hold",
          "must be >= 0 (time units; 0 never holds)" + got(m.cost.max_hold));
  if (m.cost.max_hold > 0.0) {
    s.check(s.has("hold_step"), "hold_step", "is required when max_hold > 0");
    m.cost.hold_step = s.number("hold_step", 0.0);
    s.check(m.cost.hold_step > 0.0, "hold_step", "must be > 0" + got(m.cost.hold_step));
    s.check(m.cost.max_hold / m.cost.hold_step <= 64.0 + 1e-9, "hold_step",
            "gives more than 64 holds up to max_hold; use a longer step" + got(m.cost.hold_step));
  } else if (s.has("hold_step")) {
    m.cost.hold_step = s.number("hold_step", 0.0);
    s.check(m.cost.hold_step > 0.0, "hold_step", "must be > 0" + got(m.cost.hold_step));
  }
  // Geographic holds are seconds: a hold under a minute is most likely hours or minutes.
  if (m.geo.enabled)
    for (const char* k : {"max_hold", "hold_step"}) {
      const double v = k == std::string("max_hold") ? m.cost.max_hold : m.cost.hold_step;
      if (s.has(k) && v > 0.0 && v < kHoldMin)
        s.check(false, k,
                format_number(v) + " s is no hold for a glider (seconds in a geographic mission, " +
                    "at least " + format_number(kHoldMin) + "); " + format_number(v * 3600.0) +
                    " s for " + format_number(v) + " h, or " + format_number(v * 60.0) +
                    " s for " + format_number(v) + " min?");
    }
}

void read_robust(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s =
      section(r, root, "robust", {"start_time_spacing_fraction", "max_extra_start_times"}, false);
  m.robust = RobustSettings{};
  m.robust.start_time_spacing_fraction =
      s.number("start_time_spacing_fraction", m.robust.start_time_spacing_fraction);
  s.check(m.robust.start_time_spacing_fraction >= 0.0, "start_time_spacing_fraction",
          "must be >= 0 (0 disables additional start times)" +
              got(m.robust.start_time_spacing_fraction));
  m.robust.max_extra_start_times = s.integer("max_extra_start_times", m.robust.max_extra_start_times, 0);
}

Vec2 read_point(const Reader& r, const Section& s, const std::string& k, const MissionConfig& m) {
  const YAML::Node n = s.require(k, "[x, y] in length units");
  const auto p = r.numbers(n, s.key(k), 2, "[x, y]");
  const Vec2 v(p[0], p[1]);
  const std::string at = "[" + format_number(p[0]) + ", " + format_number(p[1]) + "]";
  if (!m.domain.contains(v))
    r.fail(s.key(k), at + " lies outside the domain (" + rect_text(m.domain) + ")", &n);
  for (std::size_t i = 0; i < m.forbidden.size(); ++i)
    if (m.forbidden[i].contains(v))
      r.fail(s.key(k), at + " lies in the land rectangle graph.forbidden[" + std::to_string(i) + "] (" +
                           rect_text(m.forbidden[i]) + ")",
             &n);
  return v;
}

/// A geographic point {lon: .., lat: ..} inside the mission box and outside land rectangles;
/// returns (lon, lat) and writes the planning-frame position to `xy`.
Vec2 read_geo_point(const Reader& r, const Section& s, const std::string& k, const MissionConfig& m,
                    Vec2& xy) {
  const YAML::Node n = s.require(k, "{lon: degrees east, lat: degrees north}");
  const std::string key = s.key(k);
  r.check_keys(n, key, {"lon", "lat"}, "unknown key");
  const Section ps(r, n, key);
  const auto& g = m.geo;
  // Either longitude convention: compared in the box's own.
  const double lon = lon_near(ps.required_number("lon", "degrees east"), 0.5 * (g.lon_min_deg + g.lon_max_deg));
  const double lat = ps.required_number("lat", "degrees north");
  const std::string at = "(lon " + format_number(lon) + ", lat " + format_number(lat) + ")";
  double px, py;
  g.mapping->to_planar(lon, lat, px, py);
  if (!(lon >= g.lon_min_deg && lon <= g.lon_max_deg && lat >= g.lat_min_deg && lat <= g.lat_max_deg) ||
      !m.domain.contains({px, py}))
    r.fail(key, at + " lies outside the domain (lon [" + format_number(g.lon_min_deg) + ", " +
                    format_number(g.lon_max_deg) + "], lat [" + format_number(g.lat_min_deg) + ", " +
                    format_number(g.lat_max_deg) + "])",
           &n);
  for (std::size_t i = 0; i < g.forbidden_lonlat.size(); ++i) {
    const Rect& f = g.forbidden_lonlat[i];
    if (f.contains({lon_near(lon, 0.5 * (f.x_min + f.x_max)), lat}))
      r.fail(key, at + " lies in the land rectangle graph.forbidden[" + std::to_string(i) + "]", &n);
  }
  double x, y;
  g.mapping->to_planar(lon, lat, x, y);
  xy = Vec2(x, y);
  return Vec2(lon, lat);
}

void read_mission(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "mission", {"start", "goal", "departure_time"}, true);
  if (!m.geo.enabled) {
    m.start = read_point(r, s, "start", m);
    m.goal = read_point(r, s, "goal", m);
    m.departure_time = s.number("departure_time", 0.0);
    return;
  }
  m.geo.start_lonlat = read_geo_point(r, s, "start", m, m.start);
  m.geo.goal_lonlat = read_geo_point(r, s, "goal", m, m.goal);
  const YAML::Node d = s.require("departure_time", "UTC, ISO 8601, e.g. 2024-06-01T06:00:00Z");
  const std::string text = r.text(d, s.key("departure_time"));
  try {
    m.geo.depart_unix_s = parse_utc(text);
  } catch (const std::invalid_argument& e) {
    r.fail(s.key("departure_time"), std::string("must be a UTC time in ISO 8601 (") + e.what() + ")", &d);
  }
  m.departure_time = 0.0;  // planning time is seconds after the departure
}

void read_outputs(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "outputs",
                            {"goto_max_waypoints", "goto_wpt_dist_m", "goto_initial_wpt",
                             "goto_num_legs_to_run", "goto_file", "moos_grid"},
                            false);
  OutputConfig& o = m.outputs;
  o = OutputConfig{};
  o.goto_max_waypoints = s.integer("goto_max_waypoints", o.goto_max_waypoints, 2, 1000);
  o.goto_wpt_dist_m = s.number("goto_wpt_dist_m", o.goto_wpt_dist_m);
  s.check(o.goto_wpt_dist_m > 0.0, "goto_wpt_dist_m", "must be > 0" + got(o.goto_wpt_dist_m));
  o.goto_initial_wpt = s.integer("goto_initial_wpt", o.goto_initial_wpt, -2, 999);
  o.goto_num_legs_to_run = s.integer("goto_num_legs_to_run", o.goto_num_legs_to_run, -2, 1000);
  s.check(o.goto_num_legs_to_run != 0, "goto_num_legs_to_run", "must be -2, -1 or > 0 (got 0)");
  if (s.has("goto_file")) {
    o.goto_file = r.text(s.find("goto_file"), s.key("goto_file"));
    s.check(o.goto_file.find('/') == std::string::npos && o.goto_file != "." && o.goto_file != "..",
            "goto_file", "must be a file name, not a path");
  }
  if (s.has("moos_grid")) {
    const YAML::Node n = s.find("moos_grid");
    const std::string text = r.text(n, s.key("moos_grid"));
    const auto grid = parse_moos_grid(text);
    if (!grid) r.fail(s.key("moos_grid"), "must be utm or tangent (got '" + text + "')", &n);
    o.moos_grid = *grid;
  }
  if (m.geo.enabled && o.moos_grid == MoosGrid::utm) {
    // MOOS's UTM grid must place every point of the domain (its corners and edge midpoints
    // reach farthest from the origin's zone), or moos_points.txt could not be written.
    const std::string why = std::string(s.has("moos_grid") ? "" : "utm (the default): ") +
                            "MOOS-IvP's UTM grid cannot hold this mission (";
    try {
      const MoosUtmGrid grid(m.geo.origin_lon_deg, m.geo.origin_lat_deg);
      const Rect& d = m.domain;
      for (const double fx : {0.0, 0.5, 1.0})
        for (const double fy : {0.0, 0.5, 1.0}) {
          double lon = 0.0, lat = 0.0, x = 0.0, y = 0.0;
          m.geo.mapping->to_geographic(d.x_min + fx * (d.x_max - d.x_min), d.y_min + fy * (d.y_max - d.y_min),
                                       lon, lat);
          grid.to_local(lon, lat, x, y);
        }
    } catch (const std::invalid_argument& e) {
      const YAML::Node n = s.find("moos_grid");
      r.fail(s.key("moos_grid"), why + e.what() + "); use outputs.moos_grid: tangent", &n);
    }
  }
}

void read_scan(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "scan", {"window", "steps", "refine_levels", "refine_steps"}, false);
  m.scan = ScanSettings{};
  if (s.has("window")) {
    const auto w = read_range(r, s.find("window"), s.key("window"), true);
    m.scan.window_begin = w.first;
    m.scan.window_end = w.second;
  }
  m.scan.steps = s.integer("steps", m.scan.steps, 1);
  s.check(m.scan.steps >= 2 || m.scan.window_end == m.scan.window_begin, "steps",
          "must be >= 2 when scan.window has a positive width (got " + std::to_string(m.scan.steps) + ")");
  m.scan.refine_levels = s.integer("refine_levels", m.scan.refine_levels, 0);
  m.scan.refine_steps = s.integer("refine_steps", m.scan.refine_steps, 1);
}

void read_runtime(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "runtime",
                            {"threads", "costing_workers", "slice_expansions", "lookahead_expansions"},
                            false);
  RuntimeConfig& c = m.runtime;
  c = RuntimeConfig{};
  c.threads = s.integer("threads", c.threads, 1, 64);
  c.costing_workers = s.integer("costing_workers", c.costing_workers, 0, 256);
  c.slice_expansions = s.integer("slice_expansions", c.slice_expansions, 1, 100000);
  c.lookahead_expansions = s.integer("lookahead_expansions", c.lookahead_expansions, -1, 1024);
}

void read_energy(const Reader& r, const YAML::Node& root, MissionConfig& m) {
  const Section s = section(r, root, "energy",
                            {"enabled", "hotel_w", "pump_j_per_dive", "dive_depth_m",
                             "vertical_speed_mps", "reserve_wh", "seconds_per_time_unit", "fallback",
                             "allow_unusual"},
                            false);
  EnergyConfig& e = m.energy;
  e = EnergyConfig{};
  // Absent or empty (`energy:`, `energy: {}`): no battery monitoring, like an empty section
  // meaning all its defaults.
  if (!s.node().IsDefined() || s.node().size() == 0) return;
  e.enabled = s.has("enabled") ? r.boolean(s.find("enabled"), s.key("enabled")) : true;
  GliderEnergyModel& g = e.model;
  const bool unusual = s.has("allow_unusual") && r.boolean(s.find("allow_unusual"), s.key("allow_unusual"));
  const auto at_least = [&](const char* k, double fallback, bool strict) {
    const double v = s.number(k, fallback);
    s.check(strict ? v > 0.0 : v >= 0.0, k, std::string(strict ? "must be > 0" : "must be >= 0") + got(v));
    return v;
  };
  g.hotel_w = at_least("hotel_w", g.hotel_w, false);
  g.pump_j_per_dive = at_least("pump_j_per_dive", g.pump_j_per_dive, false);
  g.dive_depth_m = at_least("dive_depth_m", g.dive_depth_m, true);
  g.vertical_speed_mps = at_least("vertical_speed_mps", g.vertical_speed_mps, true);
  g.reserve_wh = at_least("reserve_wh", g.reserve_wh, false);
  g.seconds_per_time_unit = at_least("seconds_per_time_unit", g.seconds_per_time_unit, true);
  // Glider figures: a hotel load of hundreds of watts is milliwatts, a vertical speed of metres
  // per second centimetres per second.
  if (m.geo.enabled && !unusual) {
    const std::string hint = " (energy.allow_unusual: true accepts it)";
    s.check(g.hotel_w <= 50.0, "hotel_w",
            format_number(g.hotel_w) + " W is no glider hotel load (0.2-5 W, at most 50); " +
                format_number(g.hotel_w / 1000.0) + " W, given in mW?" + hint);
    s.check(g.vertical_speed_mps <= 1.0, "vertical_speed_mps",
            format_number(g.vertical_speed_mps) + " m/s is no glider dive rate (0.1-0.3 m/s, at " +
                "most 1); " + format_number(g.vertical_speed_mps / 100.0) + " m/s, given in cm/s?" + hint);
  }
  if (m.geo.enabled)
    s.check(g.seconds_per_time_unit == 1.0, "seconds_per_time_unit",
            "must be 1 in a geographic mission: its planning time is in seconds" +
                got(g.seconds_per_time_unit));
  // The model's own checks, mapped back to their keys (the checks above should already have
  // caught everything; this keeps the two in step).
  try {
    g.validate();
  } catch (const std::invalid_argument& ex) {
    const std::string what = ex.what();
    for (const char* k : {"hotel_w", "pump_j_per_dive", "dive_depth_m", "vertical_speed_mps",
                          "reserve_wh", "seconds_per_time_unit"})
      if (what.find(k) != std::string::npos) s.check(false, k, what);
    r.fail("energy", what, &s.node());
  }

  if (!e.enabled && !s.has("fallback")) return;
  if (m.geo.enabled) {
    e.fallback_lonlat = read_geo_point(r, s, "fallback", m, e.fallback);
    return;
  }
  const YAML::Node n = s.require("fallback", "the recovery point {x, y}, planning frame");
  const std::string key = s.key("fallback");
  if (n.IsSequence()) {
    e.fallback = read_point(r, s, "fallback", m);
  } else {
    r.check_keys(n, key, {"x", "y"}, "unknown key (a planar mission's fallback is {x, y})");
    const Section ps(r, n, key);
    const Vec2 v(ps.required_number("x", "length units"), ps.required_number("y", "length units"));
    const std::string at = "(x " + format_number(v.x()) + ", y " + format_number(v.y()) + ")";
    if (!m.domain.contains(v))
      r.fail(key, at + " lies outside the domain (" + rect_text(m.domain) + ")", &n);
    for (std::size_t i = 0; i < m.forbidden.size(); ++i)
      if (m.forbidden[i].contains(v))
        r.fail(key, at + " lies in the land rectangle graph.forbidden[" + std::to_string(i) + "] (" +
                        rect_text(m.forbidden[i]) + ")",
               &n);
    e.fallback = v;
  }
}

/// Section `daemon` belongs to `meander daemon` (config/daemon_config.cpp, docs/daemon.md): the
/// mission parser only accepts it (any content), so one file can serve both.

}  // namespace

// ---------------------------------------------------------------------------------------------

namespace {
const char* const kEmptyMissionHint =
    "a mission needs the sections field, vehicle, domain, graph and mission (`meander plan "
    "--example-config` prints an example)";
}  // namespace

MissionConfig parse_mission_config(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = load_document(yaml_text, source_name, "a mission", kEmptyMissionHint);
  return parse_mission_node(root, source_name, std::filesystem::path(source_name).parent_path().string());
}

MissionConfig parse_mission_node(const YAML::Node& root, const std::string& source_name,
                                 const std::string& base_dir) {
  const Reader r(source_name, base_dir);
  if (!root.IsDefined() || root.IsNull())
    throw ConfigError(source_name, "", std::string("is empty: ") + kEmptyMissionHint);
  r.check_keys(root, "", kSections, "unknown section", "sections");

  MissionConfig m;
  m.source = source_name;
  // Order matters: the uncertainty bounds are checked against the vehicle speed, the graph
  // against the domain, and start and goal against the domain and the land.
  read_field(r, root, m);
  read_vehicle(r, root, m);
  read_uncertainty(r, root, m);
  read_domain(r, root, m);
  m.field.bounds = m.domain;
  read_graph(r, root, m);
  read_search(r, root, m);
  read_cost(r, root, m);
  read_robust(r, root, m);
  read_mission(r, root, m);
  finish_keep_out(r, root, m);
  read_scan(r, root, m);
  read_outputs(r, root, m);
  read_runtime(r, root, m);
  read_energy(r, root, m);
  finish_data_uncertainty(m);  // current_mode calibrated: reads the pairs (needs box and depths)
  return m;
}

MissionConfig load_mission_config(const std::string& path) {
  return parse_mission_config(read_config_file(path), path);
}

const std::string& default_mission_yaml() {
  static const std::string text =
      "field:       { kind: meandering_jet, B0: 1.2, epsilon: 0.3, omega: 0.4, theta: 1.5707963, k: 0.84, c: 0.12 }\n"
      "vehicle:     { speed: 0.5 }\n"
      "uncertainty: { current: 0.05, speed: 0.05 }   # relative error variances; 0 means nominal\n"
      "domain:      { x: [0, 10], y: [-4, 4] }\n"
      "graph:       { spacing: 0.1, connectivity: 16 }\n"
      "search:      { algorithm: RZA*TVE, dphi_max_deg: 30 }\n"
      "mission:     { start: [1, -3], goal: [9, 3], departure_time: 0 }\n";
  return text;
}

const std::string& example_config_yaml() {
  static const std::string text = R"(# Meander mission configuration: `meander plan --config FILE`.
# Every key is listed with its default; "required" keys have none (the values shown are the
# embedded default mission's, on a coarser grid so that this example plans in well under a second).
# Units are the planning frame's: dimensionless for the analytic fields. Unknown keys are errors.
# docs/config.md is the full reference.

field:                    # required: the ocean current
  kind: meandering_jet    # required: meandering_jet | uniform | linear
  B0: 1.2                 # mean meander amplitude (length units)
  epsilon: 0.3            # amplitude of the oscillation of B (length units)
  omega: 0.4              # angular frequency of the oscillation of B (rad per time unit)
  theta: 1.5707963267948966  # phase of the oscillation of B (rad)
  k: 0.84                 # wave number of the meander (rad per length unit)
  c: 0.12                 # eastward phase speed of the meander (velocity units)
  # kind: uniform takes   u, v (required, velocity units): c = (u, v) everywhere
  # kind: linear takes    u0, v0, du_dx, du_dy, dv_dx, dv_dy (default 0) and origin: [x, y]
  #                       (default [0, 0]): c(p) = (u0, v0) + A (p - origin) inside the domain

vehicle:                  # required
  speed: 0.5              # required: speed through water (velocity units), > 0
  allow_unusual_speed: false  # geographic missions: true accepts a speed outside 0.01-2.5 m/s

uncertainty:              # optional: the robust algorithms' error bounds; all 0 = nominal
  current: 0.0            # bound on both current components u and v, >= 0
  current_u: 0.0          # bound on u (default: current), >= 0
  current_v: 0.0          # bound on v (default: current), >= 0
  speed: 0.0              # bound on the vehicle speed, >= 0 (relative: < 1)
  current_mode: relative  # relative (fraction of |u|, |v|) | absolute (velocity units)
  speed_mode: relative    # relative (fraction of speed) | absolute (velocity units, < speed)
  interior_points: []     # extra parameter sets [s_u, s_v, s_speed], each in [-1, 1],
                          # e.g. [[0, 0, 0]]; the 8 corners (+-1) are always used
  allow_unusual: false    # true accepts relative bounds > 1 (20 is 2000 %, not 20 %), and in
                          # geographic missions absolute > 3 m/s and forecast > 10 sigma

domain:                   # required: the planning rectangle (length units)
  x: [0, 10]              # required: [x_min, x_max], x_max > x_min
  y: [-4, 4]              # required: [y_min, y_max], y_max > y_min

graph:                    # required: the search grid
  spacing: 0.25           # required: vertex spacing (length units), > 0 (default mission: 0.1)
  connectivity: 16        # neighbours per vertex: 8 | 16 | 32
  allow_unusual_spacing: false  # geographic missions: true accepts a spacing under 10 m
  forbidden: []           # land rectangles, e.g. [{x: [4, 5], y: [-1, 1]}]; grid cells whose
                          # centre lies inside one are never crossed
  keep_out: []            # keep-out zones, e.g. [{name: farm, x: [4, 5, 5, 4], y: [-1, -1, 1, 1],
                          # buffer_m: 0.1, closed: [{from: 0, to: 5}]}]; geographic missions:
                          # {file: zones.geojson} or {name, lon: [..], lat: [..]} (docs/config.md)

search:                   # optional
  algorithm: RZA*TVE      # TVE A*TVE ZTVE ZA*TVE RTVE RA*TVE RZTVE RZA*TVE (any case)
  dphi_max_deg: 30        # Zermelo cone half-width (degrees), 0 < d <= 180
  zermelo_steps: 2        # Heun steps of Zermelo's heading equation per edge, 1 to 63
  # stop_at_goal: true    # absent: the algorithm's own rule (TVE/RTVE search the whole graph)
  refine: true            # polish the graph route continuously after the search (false: off)
  refine_leg_spacings: 2  # refined legs are split down to this many grid spacings, 0.5 to 1000
  refine_work: 1          # refinement budget, x the search's current-model calls, (0, 1000]

cost:                     # optional: how each edge's travel time is integrated
  max_substep_length: 0   # longest RK4 sub-step (length units), >= 0; 0: min_substeps per edge
  min_substeps: 1         # fewest RK4 sub-steps per edge, >= 1
  max_substep_time_fraction: 0.4  # a sub-step longer than this x field time scale is halved; 0: off
  min_ground_speed: 1e-9  # ground speeds at or below this (velocity units, > 0) block an edge
  max_hold: 0             # time units; > 0: an edge blocked now may be flown after holding at
                          # its start (while station can be kept), tried every hold_step
  # hold_step: 0.25       # time units, required when max_hold > 0

robust:                   # optional: extra start times inside a departure interval (eq. (5))
  start_time_spacing_fraction: 0.25  # spacing as a fraction of the field's time scale, >= 0; 0: none
  max_extra_start_times: 8           # cap on extra start times per robust edge, >= 0

mission:                  # required
  start: [1, -3]          # required: [x, y] inside the domain, not on land
  goal: [9, 3]            # required: [x, y] inside the domain, not on land
  departure_time: 0       # departure time (time units), finite

scan:                     # optional: departure-time scan (`meander scan`)
  window: [0, 0]          # [earliest, latest] departure (time units), latest >= earliest
  steps: 9                # departures spread over the window, >= 1 (>= 2 for a wide window)
  refine_levels: 2        # refinement rounds around the best departure, >= 0
  refine_steps: 4         # new departures per refinement round, >= 1

runtime:                  # optional: the actor runtime (meander scenario, meander daemon)
  threads: 2              # CAF scheduler threads, 1 to 64
  costing_workers: 0      # edge-costing workers, 0 to 256; 0: one per thread
  slice_expansions: 32    # expansions per search slice (new data preempts within one), >= 1
  lookahead_expansions: -1  # speculative look-ahead, -1 automatic (8), 0 off

# energy:                 # optional: battery monitoring (meander scenario, meander daemon)
#   hotel_w: 0.75         # continuous hotel load (W), >= 0
#   pump_j_per_dive: 100  # buoyancy-pump energy per dive cycle (J), >= 0
#   dive_depth_m: 100     # depth of each dive (m), > 0
#   vertical_speed_mps: 0.15  # dive and climb rate (m/s), > 0
#   reserve_wh: 100       # energy to keep at the end of any plan (Wh), >= 0
#   seconds_per_time_unit: 1  # seconds per planning time unit (1 in geographic missions)
#   fallback: [2, -3]     # required: the recovery point ({lon, lat} in geographic missions)
#   allow_unusual: false  # geographic missions: true accepts hotel_w > 50 W, vertical_speed_mps > 1
# daemon: ...             # read by `meander daemon` (docs/daemon.md)

# --- A geographic mission plans from forecast files (docs/config.md, docs/forecasts.md). Then:
# field:
#   kind: forecast
#   files: [forecasts/hycom_run1.nc, forecasts/hycom_run2.nc]  # relative to this file
#   # u_var: water_u, v_var: water_v       # overrides; default: discovered
#   # u_err_var: u_std, v_err_var: v_std   # error std-dev variables (current_mode: forecast)
#   # uncertainty.current_mode ensemble | calibrated: the box from member files or from past
#   # forecast/analysis pairs (uncertainty.ensemble / uncertainty.calibration, docs/uncertainty.md)
#   hold_last_slice: false                 # outside the forecast's times: refuse (default)
#   # hold_limit_h: 24                     # with hold_last_slice: at most this far outside (h)
#   dive_profiles: [[0, 50], [0, 100]]     # depth bands (m); each leg flies the fastest
#   surface_layer_m: 3                     # a first level this shallow stands for the surface
#   table_spacing_m: 500
#   altimeter_margin_m: 10                 # a band deeper than the water turns this far off the floor
#   min_water_m: 5                         # ... and needs this much water below its top, else land
# vehicle:  { speed: 0.3 }                 # m/s
# domain:   { lon: [-74.5, -72.9], lat: [38.8, 39.8] }   # or { x: [..], y: [..], origin: [lon, lat] } in m
# graph:    { spacing: 2000, connectivity: 16 }          # metres
# mission:
#   start: { lon: -74.15, lat: 39.45 }
#   goal:  { lon: -73.35, lat: 39.30 }
#   departure_time: "2024-06-01T06:00:00Z"               # UTC, ISO 8601
# outputs:  { goto_max_waypoints: 8, goto_wpt_dist_m: 100, goto_initial_wpt: 0,
#             goto_num_legs_to_run: -2, goto_file: goto_l10.ma,
#             moos_grid: utm }                           # utm (MOOS-IvP's own) or tangent
)";
  return text;
}

// ---------------------------------------------------------------------------------------------

double parse_utc(const std::string& text) {
  // CF's reference-time grammar is exactly the ISO 8601 subset operators write.
  return parse_cf_time_units("seconds since " + text).second;
}

}  // namespace meander
