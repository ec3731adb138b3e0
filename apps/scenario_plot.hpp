#pragma once
/// scenario.svg: a scenario run as a map (`meander scenario FILE --out DIR`): the plans the
/// glider was given and the track it flew, with the run's events marked. Pure text output,
/// thread-safe.

#include "domain/current_field.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/geometry.hpp"
#include "domain/grid_graph.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meander {

/// What the scenario runner records for the picture. Positions are planning-frame, times
/// mission times (seconds for a geographic mission).
struct ScenarioPlotData {
  std::string title;    ///< the scenario's name
  std::string outcome;  ///< e.g. "goal: arrived at the goal ..."
  GeoFrame geo;         ///< mapping null: planar
  Rect domain;          ///< planar: the mission's domain (invalid: a box round the tracks)
  /// The background: the current at `field_time` (null: none), e.g. the truth at the start.
  const CurrentField* field = nullptr;
  double field_time = 0.0;
  std::string field_label;       ///< what the background is, for the colour bar's title
  const GridGraph* graph = nullptr;  ///< planar land (null: none)
  Vec2 start{0.0, 0.0};
  Vec2 goal{0.0, 0.0};
  std::optional<Vec2> fallback;

  /// One plan the glider followed, at the time it was given.
  struct Plan {
    double t = 0.0;
    std::vector<Vec2> path;
    bool to_fallback = false;
    std::uint64_t forecast_version = 0;
  };
  std::vector<Plan> plans;

  /// The simulated glider's positions in time order (start, waypoints reached, surfacings,
  /// events); `jump` marks a position fix that moved it (drawn as a dashed hop).
  struct TrackPoint {
    double t = 0.0;
    Vec2 p{0.0, 0.0};
    bool jump = false;
  };
  std::vector<TrackPoint> flown;

  /// An event on the map: `kind` one of "forecast", "fallback", "drift_began", "drift_ended",
  /// "goal", "fix", "end" (others are drawn as "event"); `text` its line in the event list.
  struct Mark {
    double t = 0.0;
    Vec2 p{0.0, 0.0};
    std::string kind;
    std::string text;
  };
  std::vector<Mark> events;
};

/// The map (planar x, y or, with geo.mapping, longitude/latitude with the graticule, scale bar
/// and north arrow of plot.svg), the background current with its colour bar, land, every plan
/// followed (earlier ones thin and dashed, the last one solid red; a plan to the fallback in
/// orange), the flown track (thick blue over a white casing), start, goal and fallback, and the
/// events as numbered markers listed (time, text) beside the map. Valid XML for any data.
std::string plot_scenario_svg(const ScenarioPlotData& d);

}  // namespace meander
