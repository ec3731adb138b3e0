#pragma once
/// Zermelo's time-optimal steering: extremals of the minimum-time problem for a vehicle of
/// constant speed through water in a time-varying current, by shooting. Used by the continuous
/// refinement (route_refine.hpp) to seed its waypoints with the nominal continuous optimum near
/// the graph route; the seed is then costed by the search's own edge model like any route.
///
/// State (x, y, heading th): x' = V cos th + u, y' = V sin th + v, and Zermelo's navigation
/// equation th' = sin^2 th v_x + sin th cos th (u_x - v_y) - cos^2 th u_y (zermelo_heading_rate,
/// search.hpp), integrated with classical RK4 at a fixed step.
///
/// Pure: no clocks, files or threads.

#include "current_field.hpp"
#include "geometry.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace meander {

/// One sample of a Zermelo trajectory.
struct ZermeloSample {
  double t = 0.0;   ///< time (time units)
  Vec2 p{0.0, 0.0}; ///< position (planning frame)
  double heading_rad = 0.0;
};

/// One shot: the trajectory from a start with one initial heading, and how it passes the goal.
struct ZermeloShot {
  /// False when the trajectory left the field's coverage (or met land or missing data) before
  /// its closest approach to the goal could be known; the rest is then meaningless.
  bool valid = false;
  std::vector<ZermeloSample> track;  ///< every step, up to the closest approach and a little past
  double closest_distance = 0.0;     ///< to the goal (length units)
  double closest_time = 0.0;         ///< when (interpolated within the step)
  Vec2 closest_point{0.0, 0.0};
  std::size_t closest_step = 0;      ///< track[closest_step] -> track[closest_step + 1] holds it
  /// closest_distance, signed: positive when the goal lies left of the track there.
  double miss = 0.0;
};

/// Integrates from `start` at `depart` with initial heading `heading_rad` in steps of `dt` up to
/// `t_max`, and finds the closest approach to `goal`. Adds its current-model calls to `cmc`.
ZermeloShot zermelo_shot(const CurrentField& field, double speed, const Vec2& start,
                         double depart, double heading_rad, const Vec2& goal, double dt,
                         double t_max, std::uint64_t& cmc);

/// The Zermelo extremal from `start` through `goal` whose initial heading is nearest
/// `seed_heading_rad`: brackets the signed miss around the seed (steps doubling from 0.005
/// rad, at most `max_shots` shots in all) and closes it by the Illinois method until the miss is
/// below `tolerance` (length units). nullopt when no bracket or no hit is found.
std::optional<ZermeloShot> zermelo_extremal(const CurrentField& field, double speed,
                                            const Vec2& start, double depart, const Vec2& goal,
                                            double seed_heading_rad, double dt, double t_max,
                                            double tolerance, int max_shots, std::uint64_t& cmc);

}  // namespace meander
