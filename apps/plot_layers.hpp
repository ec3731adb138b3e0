#pragma once
/// The layers plot.svg is composed of, each drawn onto an svg::Canvas from what it needs: a map
/// panel (planning frame or longitude/latitude) with the current field (colour and arrows), land,
/// the route, start and goal markers, axes and frame, a colour bar and legend; the title block;
/// and the arrival-interval panel. plot_svg (report.cpp) composes them; plots to come (departure
/// scan, scenario track, small multiples) reuse them. Pure text output, thread-safe.

#include "apps/svg_canvas.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/keep_out.hpp"
#include "domain/search.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace meander::plot {

// ---------------------------------------------------------------------------------------------
// Map projection

/// Planning-frame point -> WGS84 degrees (NaN where the mapping has no image). `geo.mapping` set.
void lon_lat(const GeoFrame& geo, const Vec2& p, double& lon_deg, double& lat_deg);

/// UTC (ISO 8601) of planning time t_s (seconds after the frame's epoch); empty outside the
/// four-digit years or when not finite.
std::string utc_text(const GeoFrame& geo, double t_s);

/// The map's coordinates (u, v): planning-frame x, y, or with a GeoFrame longitude and latitude
/// in degrees.
struct MapView {
  const GeoFrame* geo = nullptr;  ///< null: planar; else its mapping must be set
  Rect box;                       ///< the area drawn, in map coordinates
  double u_scale = 1.0;  ///< drawn length of one u unit over one v unit: cos(mid latitude) for geo

  /// Planning-frame point -> map coordinates; false when it has no image.
  bool to_map(const Vec2& p, double& u, double& v) const;
  /// Map coordinates -> planning-frame point; false when it has no image.
  bool to_planning(double u, double v, double& x, double& y) const;
  /// Drawn height over width of the box.
  double aspect() const;
};

/// The view of a plan: the graph's domain (else a box around start, goal and route); with `geo`
/// the frame's geographic box (else the domain's outline mapped to degrees), true shape at its
/// mid latitude.
MapView plan_view(const PlanningProblem& problem, const SearchResult& result, const GeoFrame* geo);

/// A map drawn into the pixel rectangle [x0, x1] x [y0, y1], north up, clipped by the
/// document's "map-clip" path (begin_document).
struct MapPanel {
  MapView view;
  double x0 = 0.0, y0 = 0.0, w = 0.0, h = 0.0;  ///< pixels: top left corner, size
  double x1() const { return x0 + w; }
  double y1() const { return y0 + h; }
  svg::Axis ax() const { return {view.box.x_min, view.box.x_max, x0, x0 + w}; }
  svg::Axis ay() const { return {view.box.y_min, view.box.y_max, y0 + h, y0}; }
};

/// The XML header, the <svg> element of `width` x `height` pixels, the map's clip path and a
/// white background. end_document closes it.
void begin_document(svg::Canvas& svg, double width, double height, const MapPanel& map);
void end_document(svg::Canvas& svg);

// ---------------------------------------------------------------------------------------------
// Current field

/// The current at one time sampled over a map: |c| on a raster of cell centres (the field's land
/// status kept), and arrows on a coarser lattice sampled at their own points.
struct FieldSamples {
  enum CellKind : unsigned char { kNoData, kCurrent, kFieldLand };
  struct Arrow {
    double u, v;    ///< map coordinates of the arrow's centre
    double speed;   ///< |c|
    double du, dv;  ///< drawn direction in map units (not normalised)
  };
  int ncols = 0, nrows = 0;   ///< raster, row 0 at the bottom
  std::vector<double> speed;  ///< |c| per cell, NaN where not kCurrent
  std::vector<unsigned char> kind;
  int acols = 0, arows = 0;   ///< arrow lattice
  std::vector<Arrow> arrows;
  double cmax = 1.0;          ///< top of the colour scale: a tick at or above the largest |c|
  bool has_field_land() const;
};

/// Samples `field` (may be null: nothing sampled) at time t over the view, the raster `columns`
/// cells wide, the arrows `arrow_columns`, rows in proportion to the view's aspect. Geographically each cell
/// centre's longitude and latitude are mapped into the planning frame, where the field lives,
/// and the arrows turned back to (east, north), east stretched by 1 / cos(lat).
FieldSamples sample_field(const CurrentField* field, const MapView& view, double t,
                          int columns = 120, int arrow_columns = 20);

/// Layer: the no-data background, then |c| in viridis with runs of equal colour merged. On a
/// geographic map the field's land cells within 4 raster cells of water take the nearest
/// water's colour (the smooth coastline of draw_land lies over them).
void draw_speed(svg::Canvas& svg, const MapPanel& map, const FieldSamples& f);

/// Layer: current arrows, length proportional to speed, the strongest ~0.9 of the lattice spacing.
void draw_arrows(svg::Canvas& svg, const MapPanel& map, const FieldSamples& f);

// ---------------------------------------------------------------------------------------------
// Land and grid

/// A closed ring of points; the last point joins the first (not repeated).
using Ring = std::vector<std::pair<double, double>>;

/// Marching squares: the closed rings where the lattice `values` (ncols x nrows nodes, row-major,
/// row 0 first; node (i, j) at lattice coordinates (i, j)) crosses `level`, the crossing on
/// each lattice edge interpolated linearly. Nodes beyond the lattice count as `outside` (which
/// must be below `level`), so every ring closes, at the latest half way to the first node
/// beyond the edge; NaN counts as below. Saddle cells are split by the mean of their corners.
/// The region at or above `level` is the inside of the rings under the even-odd rule.
std::vector<Ring> contour_rings(const std::vector<double>& values, int ncols, int nrows,
                                double level, double outside = 0.0);

/// The land of a map as smooth closed rings in map coordinates (even-odd: holes are water).
///
/// Planar (view.geo null): the grid's land cells, contoured at 0.5 over the cells' centres.
/// Geographic: a raster of about 300 x 300 points over the view, land where the field says
/// `land` (the planner's land cells of the forecast) or the grid has a land cell; the raster is
/// box-filtered over one forecast cell (20 gradient_step()s: a GriddedField's smaller
/// spacing), which is bilinear interpolation of the forecast's cell mask, and contoured at 0.5.
/// Either way the mask is extended past the view's edges with its edge values before it is
/// contoured, so land running off the map is closed outside it (the clip hides the closing)
/// and no coastline is drawn along the frame. A straight coast lies on the cell edges; convex
/// corners are cut and concave ones filled by up to about 0.3 of a cell.
std::vector<Ring> land_rings(const MapView& view, const CurrentField* field, const GridGraph* g);

/// Whether map point (u, v) lies inside `rings` under the even-odd rule (on land).
bool inside_rings(const std::vector<Ring>& rings, double u, double v) noexcept;

/// Layer: land rings filled (chart buff) with a coastline stroke, clipped to the map. Nothing
/// for no rings.
void draw_land(svg::Canvas& svg, const MapPanel& map, const std::vector<Ring>& rings);

/// Layer: the grid's land cells, merged along rows (planar maps).
void draw_grid_land(svg::Canvas& svg, const MapPanel& map, const GridGraph& g);

/// Layer (geographic maps): cells the field calls land, then the grid's land cells (`g` may be
/// null), each run of cells along a grid row mapped corner by corner. Nothing without land.
void draw_geo_land(svg::Canvas& svg, const MapPanel& map, const FieldSamples& f, const GridGraph* g);

/// Layer: keep-out zones, each polygon (holes open) hatched in magenta with a solid outline and
/// labelled at its box's centre with the zone's name, its buffer ("+500 m buffer", metres when
/// `geo`, else length units) and its first closed window (UTC with `geo`, else field time; "+N
/// more" when it has several). The buffer itself is noted, not drawn. Nothing for an empty set.
/// With `labels` false the labels are left to draw_keep_out_labels (drawn later, over the
/// route and markers, so nothing hides them).
void draw_keep_out(svg::Canvas& svg, const MapPanel& map, const KeepOutSet& zones,
                   const GeoFrame* geo, bool labels = true);
/// Layer: draw_keep_out's labels alone, in a group "keep-out-labels".
void draw_keep_out_labels(svg::Canvas& svg, const MapPanel& map, const KeepOutSet& zones,
                          const GeoFrame* geo);

/// Layer (geographic maps): the planning grid's outline, dashed white.
void draw_grid_boundary(svg::Canvas& svg, const MapPanel& map, const GridGraph& g);

// ---------------------------------------------------------------------------------------------
// Route, markers, axes, legend

/// Layer: the route, a red line over a dark casing, with the inner waypoints as dots (at most 400).
/// With `leg_colours` (one per dive profile; a leg flies the profile of the waypoint it ends
/// at), each leg is drawn in its profile's colour instead of red.
void draw_route(svg::Canvas& svg, const MapPanel& map, const std::vector<Waypoint>& path,
                const std::vector<std::string>* leg_colours = nullptr);

/// The colour of dive profile k on the map (a fixed palette, cycling).
const char* profile_colour(std::size_t k) noexcept;

/// Layer: the current each leg is flown in: an arrow (black, white edged, beside the leg to the
/// left of the direction of travel) at the middle of every leg whose middle is at least ~44 px
/// along the route from the last arrow, sampled in the
/// leg's dive-profile field (`fields[path[k].profile]`, else `fields[0]`) at the leg's nominal
/// mid time (the mean of the mid-points of its ends' arrival intervals, the hold at its start
/// added). Length 11 px plus up to 21 px more at `cmax`. Nothing for fewer than two
/// waypoints or no fields.
void draw_leg_currents(svg::Canvas& svg, const MapPanel& map, const std::vector<Waypoint>& path,
                       const std::vector<const CurrentField*>& fields, double cmax);

/// Layer: the goto waypoints actually uploaded (planning metres, upload order, the goal last),
/// as numbered markers "0", "1", ... (the GIS files' G0, G1, ...); the goal's number beside
/// the goal star.
void draw_goto_markers(svg::Canvas& svg, const MapPanel& map, const std::vector<Vec2>& goto_m);

/// Layer: start (circle) and goal (star), where they have an image.
void draw_start_goal(svg::Canvas& svg, const MapPanel& map, const Vec2& start, const Vec2& goal);

/// Degrees and minutes of a latitude (`is_lat`) or longitude, e.g. 39.3333 -> "39°20′N",
/// -74.1667 -> "74°10′W"; whole degrees without minutes when `whole_degrees` ("39°N"). Minutes
/// are rounded to the nearest, with carry; 0 has no hemisphere letter.
std::string dms_label(double deg, bool is_lat, bool whole_degrees = false);

/// Graticule ticks over [lo, hi] degrees at a step of 1, 2, 5, 10, 15, 20 or 30 minutes or 1, 2,
/// 5, 10, 15, 30 degrees, the smallest giving at most `target` ticks.
struct GeoTicks {
  std::vector<double> values;  ///< degrees
  bool whole_degrees = false;  ///< the step is whole degrees: labels without minutes
};
GeoTicks geo_ticks(double lo, double hi, int target);

/// Layer (geographic maps): the lon/lat graticule, thin white lines at the axes' ticks.
void draw_graticule(svg::Canvas& svg, const MapPanel& map);

/// Layer: the map's frame, ticks and axis labels: planar x, y; geographic degrees and minutes
/// (39°20′N, 74°10′W) at the graticule's ticks.
void draw_map_axes(svg::Canvas& svg, const MapPanel& map);

/// Layer (geographic maps): a scale bar of a round length in km (1, 2, 5 x 10^n, about a
/// fifth of the map's width, true at the map's mid latitude) at the lower left, and a north
/// arrow at the upper right of the map. Returns the bar's length in km (0: not drawn).
double draw_scale_and_north(svg::Canvas& svg, const MapPanel& map);

/// Layer: the colour bar for |c| in [0, cmax] right of the map, titled `label` at x offset
/// `label_dx` from the bar. Returns the bar's lower edge (pixels).
double draw_colour_bar(svg::Canvas& svg, const MapPanel& map, double cmax, const std::string& label,
                       double label_dx);

/// What the legend lists besides route, start, goal, land, no current data and current.
struct LegendItems {
  bool geographic = false;
  bool planning_grid = false;  ///< the grid's outline
  bool keep_out = false;       ///< the keep-out hatch
  bool goto_points = false;    ///< numbered goto markers
  bool leg_currents = false;   ///< the current on each leg when flown
  /// One entry per dive profile flown (label, colour); the route's own entry is then "route
  /// (colour: dive band)".
  std::vector<std::pair<std::string, std::string>> dive_bands;
};

/// Layer: the legend below the colour bar (x: the bar's left edge, y: below the bar). Returns
/// the y below its last entry.
double draw_legend(svg::Canvas& svg, double x, double y, const LegendItems& items);
/// The same with route, start, goal, land, no current data, current, with `planning_grid` the
/// grid's outline and with `keep_out` the keep-out hatch.
void draw_legend(svg::Canvas& svg, double x, double y, bool geographic, bool planning_grid,
                 bool keep_out = false);

/// Nominal position along `path` at time t: linear between the waypoints' mid arrival times
/// (holds included); the start before the departure, the last waypoint after arrival. False
/// for an empty path.
bool position_at(const std::vector<Waypoint>& path, double t, Vec2& out);

/// Layer: small multiples, the current over the trip: `times.size()` small copies of `map`'s
/// view in a row from (x0, y0), `w` pixels wide in all, each the field at its time (colours
/// to `cmax`, coarse arrows), the land, the route thin and the glider's nominal position
/// (position_at) as a white dot, titled by `labels[k]`. Each panel is `map` scaled into place
/// (the map's clip path scales with it). Returns the row's height in pixels.
double draw_small_multiples(svg::Canvas& svg, const MapPanel& map, double x0, double y0, double w,
                            const CurrentField* field, const std::vector<Ring>& land,
                            const std::vector<Waypoint>& path, const std::vector<double>& times,
                            const std::vector<std::string>& labels, double cmax);

// ---------------------------------------------------------------------------------------------
// Title and interval panel

/// A line of text with its fill colour.
using TextLine = std::pair<std::string, const char*>;

/// Layer: the title (bold, `title_size` px) at y 26, the summary at 46, then detail lines of
/// 11 px every 15 px from 63, all starting at x.
void draw_title(svg::Canvas& svg, double x, const std::string& title, double title_size,
                const std::string& summary, const std::vector<TextLine>& details);

/// UTC ticks for a time axis: planning times t_s (seconds after geo's epoch) over [t0_s, t1_s]
/// at whole UTC hours, a step of 1, 2, 3, 6, 12, 24 or 48 h giving at most `target` ticks,
/// labelled "Jun 2 06Z" (midnight: "Jun 2 00Z").
struct UtcTick {
  double t_s;
  std::string label;
};
std::vector<UtcTick> utc_ticks(const GeoFrame& geo, double t0_s, double t1_s, int target);

/// Layer: the arrival interval [t-, t+] at every waypoint of `path` (the paper's Figure 9) in
/// the pixel rectangle [x0, x1] x [y0, y0 + h], with its title, axes and legend. With `geo`
/// the time axis is UTC (utc_ticks) on the left with hours after `depart_time` on the right
/// and the legend below, else the field's own time.
/// A path without finite intervals draws a grey "no route" box.
void draw_interval_panel(svg::Canvas& svg, double x0, double x1, double y0, double h,
                         const std::vector<Waypoint>& path, double depart_time, const GeoFrame* geo);

}  // namespace meander::plot
