// The operator files of a geographic plan as OutputWriters: the GIS files (three GeoJSON layers,
// GPX, KML), the Slocum goto list (thinned to the cap, the start dropped: the glider is there)
// and the MOOS-IvP points string.
#include "apps/output_writer.hpp"

#include "domain/gridded_field.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace meander {

namespace {

/// The route in WGS84 and UTC.
std::vector<GeoWaypoint> geo_route(const SearchResult& r, const GeoFrame& geo) {
  std::vector<GeoWaypoint> out;
  for (const auto& w : r.path) {
    GeoWaypoint g;
    geo.mapping->to_geographic(w.position.x(), w.position.y(), g.lon_deg, g.lat_deg);
    g.t_min_unix_s = geo.epoch_unix_s + w.arrival.lo;
    g.t_max_unix_s = geo.epoch_unix_s + w.arrival.hi;
    g.dive_profile = w.profile;
    g.hold_s = w.hold;  // geographic missions plan in seconds
    out.push_back(g);
  }
  return out;
}

/// The waypoints sent to the glider: the route thinned to the goto cap, the start dropped, the
/// last replaced by the goal itself (the route ends at the grid vertex nearest the goal, within
/// spacing / sqrt 2). Every thinned leg keeps clear of land (GriddedField::segment_clear) in
/// every dive profile flown on the route legs it replaces, and out of every keep-out zone
/// closed during the leg's span (problem.keep_out); when the cap cannot be met so, the
/// writer throws naming outputs.goto_max_waypoints (the cap is a firmware limit, never
/// exceeded). The final hop from the goal vertex to the goal itself is not checked (the goal
/// connector, issue 9).
struct SentRoute {
  std::vector<GeoWaypoint> route;        ///< the whole route, WGS84
  std::vector<GeoWaypoint> goto_points;  ///< for the goto list
  std::vector<std::size_t> goto_route_index;  ///< the route vertex each goto point stands for
  std::vector<Vec2> moos_m;              ///< the same points in planning metres
};

SentRoute sent_route(const PlanOutputContext& ctx) {
  const GeoFrame& geo = *ctx.geographic();
  const SearchResult& r = ctx.result;
  SentRoute s;
  s.route = geo_route(r, geo);
  std::vector<Vec2> xy;
  for (const auto& w : r.path) xy.push_back(w.position);
  std::vector<std::size_t> keep;
  try {
    keep = thin_route_clear_of_land(r.path, profile_fields(ctx.problem),
                                    ctx.outputs.goto_options.max_waypoints + 1,
                                    ctx.problem.keep_out.get());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        "outputs.goto_max_waypoints " + std::to_string(ctx.outputs.goto_options.max_waypoints) +
        ": the goto list cannot keep every leg clear of land and keep-out zones (" + e.what() +
        ", the start included); raise the cap (the firmware's limit allowing) or plan a simpler route");
  }
  for (std::size_t k = 1; k < keep.size(); ++k) {
    s.goto_points.push_back(s.route[keep[k]]);
    s.goto_route_index.push_back(keep[k]);
    s.moos_m.push_back(xy[keep[k]]);
  }
  Vec2 goal_lonlat{0.0, 0.0};
  if (ctx.goal_lonlat_deg) {
    goal_lonlat = *ctx.goal_lonlat_deg;
  } else {
    geo.mapping->to_geographic(ctx.problem.goal.x(), ctx.problem.goal.y(), goal_lonlat.x(),
                               goal_lonlat.y());
  }
  // The mission's goal in the mission box's convention (180.4 in a box across the
  // antimeridian, 285.5 in a 0..360 box): sent in [-180, 180], as the route's points are.
  s.goto_points.back().lon_deg = std::remainder(goal_lonlat.x(), 360.0);
  s.goto_points.back().lat_deg = goal_lonlat.y();
  s.moos_m.back() = ctx.goal_m ? *ctx.goal_m : ctx.problem.goal;
  return s;
}

/// The goto list as the GIS files show it: the start, then the goto file's points.
std::vector<GotoPoint> goto_points(const SentRoute& s) {
  std::vector<GotoPoint> out;
  out.push_back({s.route.front(), 0, GotoPoint::Role::start});
  for (std::size_t k = 0; k < s.goto_points.size(); ++k) {
    const bool last = k + 1 == s.goto_points.size();
    out.push_back({s.goto_points[k], s.goto_route_index[k],
                   last ? GotoPoint::Role::goal : GotoPoint::Role::waypoint});
  }
  return out;
}

/// "0-30 m", "15 m".
std::string band_text(const DepthBand& b) {
  char buf[64];
  if (b.top_m == b.bottom_m) {
    std::snprintf(buf, sizeof buf, "%g m", b.top_m);
  } else {
    std::snprintf(buf, sizeof buf, "%g-%g m", b.top_m, b.bottom_m);
  }
  return buf;
}

/// The GIS files' description of the plan.
RouteMeta route_meta(const PlanOutputContext& ctx) {
  const GeoFrame& geo = *ctx.geographic();
  RouteMeta m;
  m.algorithm = name(ctx.result.algorithm);
  m.status = to_string(ctx.result.status);
  m.depart_unix_s = geo.epoch_unix_s + ctx.result.depart_time;
  if (ctx.publication) {
    m.forecast = ctx.publication->forecast.label;
    m.plan_unix_s = ctx.publication->published_unix_s;
  } else if (ctx.problem.field) {
    // The first profile's description; its depth band is that profile's, not the plan's.
    m.forecast = ctx.problem.field->describe();
    for (const char* cut : {", band ", ", depth "}) {
      const auto at = m.forecast.find(cut);
      if (at != std::string::npos) m.forecast.erase(at);
    }
  }
  for (const auto& f : ctx.problem.dive_profiles) {
    const auto* g = dynamic_cast<const GriddedField*>(f.get());
    m.dive_bands.push_back(g ? band_text(g->band()) : std::string());
  }
  return m;
}

/// Operator files exist for geographic missions with a found route of at least two waypoints
/// (start and goal on one vertex: nothing to fly).
class OperatorWriter : public OutputWriter {
 public:
  bool applies(const PlanOutputContext& ctx) const override {
    return ctx.geographic() && ctx.result.status == SearchStatus::found &&
           ctx.result.path.size() >= 2;
  }
  bool operator_file() const noexcept override { return true; }
};

class GeojsonWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "route.geojson"; }
  std::string render(const PlanOutputContext& ctx) const override {
    return geojson_route(geo_route(ctx.result, *ctx.geographic()), route_meta(ctx));
  }
};

class RouteWaypointsGeojsonWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "route_waypoints.geojson"; }
  std::string render(const PlanOutputContext& ctx) const override {
    return geojson_route_waypoints(geo_route(ctx.result, *ctx.geographic()), route_meta(ctx));
  }
};

class GotoGeojsonWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "goto_waypoints.geojson"; }
  std::string render(const PlanOutputContext& ctx) const override {
    return geojson_goto_waypoints(goto_points(sent_route(ctx)), route_meta(ctx));
  }
};

class GpxWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "route.gpx"; }
  std::string render(const PlanOutputContext& ctx) const override {
    const SentRoute s = sent_route(ctx);
    return gpx_route(s.route, goto_points(s), route_meta(ctx));
  }
};

class KmlWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "route.kml"; }
  std::string render(const PlanOutputContext& ctx) const override {
    const SentRoute s = sent_route(ctx);
    return kml_route(s.route, goto_points(s), route_meta(ctx));
  }
};

class SlocumGotoWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext& ctx) const override { return ctx.outputs.goto_file; }
  std::string render(const PlanOutputContext& ctx) const override {
    const SentRoute s = sent_route(ctx);
    std::string comment =
        std::string("meander ") + name(ctx.result.algorithm) + " route, departing " +
        iso8601_utc(ctx.geographic()->epoch_unix_s) + ", arrival " +
        iso8601_utc(s.route.back().t_min_unix_s) + " .. " + iso8601_utc(s.route.back().t_max_unix_s) +
        "\n" + std::to_string(s.goto_points.size()) + " of " + std::to_string(s.route.size() - 1) +
        " route waypoints (shape-preserving thinning); the last is the mission goal";
    // A goto list cannot hold: a plan that needs holds says so where the pilot looks.
    const GeoFrame& geo = *ctx.geographic();
    for (std::size_t k = 0; k < ctx.result.path.size(); ++k) {
      const Waypoint& w = ctx.result.path[k];
      if (!(w.hold > 0.0)) continue;
      double lon = 0.0, lat = 0.0;
      geo.mapping->to_geographic(w.position.x(), w.position.y(), lon, lat);
      char line[200];
      std::snprintf(line, sizeof line,
                    "\nWARNING: this plan HOLDS %.2f h at route waypoint %zu (lon %.5f, lat %.5f) "
                    "from %s; the goto list does not: hold (loiter) there by hand",
                    w.hold / 3600.0, k, lon, lat, iso8601_utc(geo.epoch_unix_s + w.arrival.hi).c_str());
      comment += line;
    }
    return slocum_goto(s.goto_points, ctx.outputs.goto_options, comment);
  }
};

/// moos_points.txt: two `//` comment lines (the origin as MOOS's LatOrigin/LongOrigin, and the
/// grid the numbers are in), then the points= update. With MoosGrid::utm (the default) the
/// goto points' WGS84 positions in MOOS-IvP's own UTM local grid (MoosUtmGrid); with
/// MoosGrid::tangent the planning-frame metres, which are not MOOS's grid (docs/gis.md).
class MoosPointsWriter final : public OperatorWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "moos_points.txt"; }
  std::string render(const PlanOutputContext& ctx) const override {
    const GeoFrame& geo = *ctx.geographic();
    // MOOS reads LongOrigin in [-180, 180].
    double lon0 = std::remainder(geo.origin_lon_deg, 360.0);
    if (lon0 == -180.0) lon0 = 180.0;
    const SentRoute s = sent_route(ctx);
    char line[320];
    std::snprintf(line, sizeof line, "// LatOrigin = %.7f, LongOrigin = %.7f\n", geo.origin_lat_deg, lon0);
    std::string text = line;
    if (ctx.outputs.moos_grid == MoosGrid::tangent) {
      text += "// grid: tangent (Meander's planning frame, the WGS84 tangent plane at the origin; "
              "NOT MOOS-IvP's UTM grid: docs/gis.md)\n";
      return text + moos_points(s.moos_m) + "\n";
    }
    try {
      const MoosUtmGrid grid(lon0, geo.origin_lat_deg);
      std::vector<Vec2> xy;
      for (const auto& p : s.goto_points) {
        double x = 0.0, y = 0.0;
        grid.to_local(p.lon_deg, p.lat_deg, x, y);
        xy.emplace_back(x, y);
      }
      std::snprintf(line, sizeof line,
                    "// grid: utm (MOOS-IvP's LatLong2LocalUTM: WGS84 UTM zone %s easting/northing "
                    "minus the origin's %.2f E, %.2f N)\n",
                    grid.zone_text().c_str(), grid.origin_easting_m(), grid.origin_northing_m());
      return text + line + moos_points(xy) + "\n";
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("outputs.moos_grid utm: ") + e.what() +
                               "; use outputs.moos_grid: tangent");
    }
  }
};

}  // namespace

std::unique_ptr<const OutputWriter> make_geojson_writer() { return std::make_unique<GeojsonWriter>(); }
std::unique_ptr<const OutputWriter> make_route_waypoints_geojson_writer() {
  return std::make_unique<RouteWaypointsGeojsonWriter>();
}
std::unique_ptr<const OutputWriter> make_goto_geojson_writer() { return std::make_unique<GotoGeojsonWriter>(); }
std::unique_ptr<const OutputWriter> make_gpx_writer() { return std::make_unique<GpxWriter>(); }
std::unique_ptr<const OutputWriter> make_kml_writer() { return std::make_unique<KmlWriter>(); }
std::unique_ptr<const OutputWriter> make_slocum_goto_writer() { return std::make_unique<SlocumGotoWriter>(); }
std::unique_ptr<const OutputWriter> make_moos_points_writer() { return std::make_unique<MoosPointsWriter>(); }

}  // namespace meander
