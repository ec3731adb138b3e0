#pragma once
/// Operator formats for real missions: GeoJSON (RFC 7946), GPX 1.1 and KML 2.2 (gis_outputs.cpp), the
/// Slocum `goto_lNN.ma` waypoint file, and the MOOS-IvP `points=` string. Pure text formatting:
/// coordinates come in already converted (longitude/latitude in WGS84 degrees, planar metres
/// about the mission origin).

#include "domain/current_field.hpp"
#include "domain/geometry.hpp"
#include "domain/keep_out.hpp"
#include "domain/search.hpp"
#include "domain/utc_time.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace meander {

/// One waypoint of a route in geographic coordinates with its arrival interval.
struct GeoWaypoint {
  double lon_deg = 0.0;        ///< WGS84 longitude, [-180, 180]
  double lat_deg = 0.0;        ///< WGS84 latitude, [-90, 90]
  double t_min_unix_s = 0.0;   ///< earliest arrival, seconds since 1970-01-01T00:00:00Z
  double t_max_unix_s = 0.0;   ///< latest arrival
  int dive_profile = -1;       ///< index of the depth band flown on the leg into it, -1: none
  double hold_s = 0.0;         ///< seconds held here before the next leg (0: none)
};

/// What the GIS files (GeoJSON, GPX, KML) say about the plan besides its points.
struct RouteMeta {
  std::string algorithm;       ///< "RZA*TVE"
  std::string status;          ///< "found"
  double depart_unix_s = 0.0;  ///< the departure, seconds since 1970-01-01T00:00:00Z
  /// The forecast the plan was made on (the daemon's label, else the field's description);
  /// empty: not written.
  std::string forecast;
  /// The depth band of each dive profile ("0-30 m"), by index; a profile without one is
  /// written by its index only.
  std::vector<std::string> dive_bands;
  /// When the plan was made (GPX metadata time), seconds since 1970-01-01T00:00:00Z; NaN: the
  /// departure (writers are pure: no clock).
  double plan_unix_s = std::numeric_limits<double>::quiet_NaN();
};

/// One point of the goto list as the GIS files show it, in upload order: the start (where the
/// glider is; not in the goto file) first, then the goto file's waypoints, the goal last.
struct GotoPoint {
  enum class Role { start, waypoint, goal };
  GeoWaypoint at;               ///< where (the goal's own position for the last) and the arrival
                                ///< interval of the route vertex it stands for
  std::size_t route_index = 0;  ///< that vertex's index in the route
  Role role = Role::waypoint;
};
/// "start", "waypoint", "goal".
const char* to_string(GotoPoint::Role role) noexcept;

// The GIS files. GDAL reads one GeoJSON file as one layer of one geometry type, so the route,
// its waypoints and the goto list are three files (docs/gis.md): each converts with ogr2ogr to
// GPX, Shapefile (property names fit its 10 characters) and KML. RFC 7946: [lon, lat] in WGS84,
// 7 decimals (~1 cm), no crs member; properties flat (strings, numbers, null); times ISO 8601
// UTC. Every function throws std::invalid_argument, saying which point and why, for fewer than
// two route points (one for the goto list), a coordinate that is not finite or out of range, or a
// time that is not finite or an interval with t_min > t_max.

/// route.geojson: a FeatureCollection of one LineString Feature through every route waypoint,
/// properties name, status, algorithm, depart_utc, t_min_utc and t_max_utc (the arrival
/// interval at the goal), waypoints (the count), forecast.
std::string geojson_route(const std::vector<GeoWaypoint>& route, const RouteMeta& meta);

/// route_waypoints.geojson: one Point Feature per route waypoint, properties index, name
/// ("WP0", ...), t_min_utc, t_max_utc, dive_prof (index of the profile flown on the leg into it,
/// null at the start), dive_band ("0-30 m", null when unknown), hold_s.
std::string geojson_route_waypoints(const std::vector<GeoWaypoint>& route, const RouteMeta& meta);

/// goto_waypoints.geojson: one Point Feature per goto point in upload order, properties index
/// (0: the start), name ("start", "G0", "G1", ...), role, goto_wpt (the Slocum list index, as
/// initial_wpt counts, null for the start), route_idx, t_min_utc, t_max_utc, slocum_lon and
/// slocum_lat (the goto file's [-]DDDMM.MMMM text, null for the start).
std::string geojson_goto_waypoints(const std::vector<GotoPoint>& points, const RouteMeta& meta);

/// route.gpx (GPX 1.1): <metadata> (name, desc, time: meta.plan_unix_s else the departure,
/// bounds), one <wpt> per goto point (time t_max, name, desc, type = role), and one <rte> whose
/// <rtept>s are the route waypoints. GPX has one time per point: <time> is the latest arrival
/// t_max (the worst case), <desc> holds the whole interval, the dive band and the hold. A
/// longitude of 180 is written -180 (GPX's range is [-180, 180)).
std::string gpx_route(const std::vector<GeoWaypoint>& route, const std::vector<GotoPoint>& points,
                      const RouteMeta& meta);

/// route.kml (KML 2.2): a Document holding a LineString Placemark for the route (TimeSpan
/// departure .. t_max at the goal) and a Folder "goto waypoints" of Point Placemarks in upload
/// order (TimeSpan t_min .. t_max); descriptions hold the UTC times.
std::string kml_route(const std::vector<GeoWaypoint>& route, const std::vector<GotoPoint>& points,
                      const RouteMeta& meta);

/// A coordinate in the Slocum format [-]DDDMM.MMMM: degrees x 100 plus decimal minutes, the sign
/// on the whole number (-74.25 -> "-7415.0000"). Minutes are rounded to 1e-4 with carry.
std::string slocum_coordinate(double deg);

struct GotoOptions {
  std::size_t max_waypoints = 8;  ///< cap on num_waypoints (older firmware: 8); >= 2
  int num_legs_to_run = -2;       ///< -2: traverse the list once, -1: loop, N > 0: N legs
  int start_when = 0;             ///< 0: BAW_IMMEDIATELY
  int list_stop_when = 7;         ///< 7: BAW_WHEN_WPT_DIST
  double list_when_wpt_dist_m = 100.0;  ///< waypoint reached within this distance
  int initial_wpt = 0;            ///< 0..N-1, -1: one after the last achieved, -2: closest
};

/// The goto_lNN.ma text for the given waypoints (longitude first), which must already fit the
/// cap (use thin_route). Throws std::invalid_argument for an empty list or too many waypoints.
std::string slocum_goto(const std::vector<GeoWaypoint>& waypoints, const GotoOptions& options,
                        const std::string& comment);

/// Whether the shortcut from point i to point j (i < j) of a polyline may be flown: e.g. it
/// keeps out of land in every dive profile the legs i -> ... -> j it replaces were flown in.
/// Must be true for every original leg (j == i + 1).
using ShortcutClear = std::function<bool(std::size_t i, std::size_t j)>;

/// Shape-preserving thinning: indices (ascending, first and last always kept) of at most
/// `max_points` points of the polyline, chosen greedily as in Douglas-Peucker: start from the
/// end points and repeatedly add the point farthest from the current simplified line until the
/// cap is reached or every remaining point lies within `tolerance_m` of it. Planar metres.
///
/// With `clear` (empty: every shortcut is clear, the plain greedy thinning above), no kept
/// shortcut may fail it: before each greedy addition, a kept shortcut that is not clear is split
/// at its farthest point first (that addition counts against the cap like any other). When
/// that needs more than `max_points`, the fewest points whose every shortcut is clear are
/// taken instead (breadth-first over the clear shortcuts, ties to the farthest reach); when
/// even those exceed the cap, throws std::runtime_error naming the number needed. Throws
/// std::invalid_argument for max_points < 2 (with more than 2 points).
std::vector<std::size_t> thin_route(const std::vector<Vec2>& xy_m, std::size_t max_points,
                                    double tolerance_m = 0.0, const ShortcutClear& clear = {});

/// The thinning the operator files use: thin_route over the planning positions of a found
/// route's `path` to at most `max_points`, a shortcut i -> j allowed only when it is clear
/// (CurrentField::segment_clear) in the field of every dive profile flown on the legs it
/// replaces (path[i + 1 .. j].profile; a profile index `fields` does not have: every field).
/// Whichever of those profiles the glider flies on the shortcut, it keeps off land. With
/// `keep_out` (null: none) a shortcut is also refused when a keep-out zone closed at some time
/// of its span [path[i].arrival.lo, path[j].arrival.hi] blocks it (KeepOutSet's exact
/// predicate). `fields`: the plan's profile fields (profile_fields(problem)); `keep_out`: the
/// plan's zones (problem.keep_out). Throws as thin_route.
std::vector<std::size_t> thin_route_clear_of_land(const std::vector<Waypoint>& path,
                                                  const std::vector<const CurrentField*>& fields,
                                                  std::size_t max_points,
                                                  const KeepOutSet* keep_out);

/// The MOOS-IvP waypoint update "points=x1,y1:x2,y2:..." in local metres (one decimal), in
/// whichever grid the caller converted to (moos_points.txt: MOOS's UTM grid by default,
/// outputs.moos_grid; config/geodesy.hpp MoosUtmGrid).
std::string moos_points(const std::vector<Vec2>& xy_m);

}  // namespace meander
