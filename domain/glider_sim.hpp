#pragma once
/// A simulated glider for scripted scenarios (`meander scenario`, docs/scenarios.md): it flies
/// the current plan's waypoints through a "true" current field, which may differ from the
/// forecast the plan was made with, and drains its battery by the energy model.
///
/// Pure: no clock, no files, no threads. Time is the planning frame's time (time units),
/// positions are planning-frame positions (length units), velocities length per time unit.
///
/// How the glider flies (the model is deliberately simple and documented in docs/scenarios.md):
/// - It heads for the next waypoint with the track-keeping heading (track_keeping_heading in
///   search.hpp) at its nominal speed through water: the crab angle that cancels the cross
///   current on the straight line from where it is to the waypoint, recomputed at every RK4
///   stage. Its ground track is therefore the straight line to the waypoint whenever it can
///   hold it.
/// - When it cannot hold that line (the cross current is at least its speed, or the current
///   along the line is so strong against it that it makes no headway) it *drifts*: it points
///   straight at the waypoint at full speed and the current carries it where it will. Drift is
///   a status and a pair of events (began, ended), never an error.
/// - A waypoint counts as reached within `arrival_tolerance`; the glider then turns to the
///   next. Steps are shortened so that the glider lands on a waypoint instead of overshooting
///   it. Reaching the last waypoint is `goal_reached`; the simulator then stays there.
/// - Without a track (no plan yet) it does not swim: it drifts with the current.
/// - Where the true field cannot answer (outside its coverage or times, land) the simulator
///   stops before the step that would use it: status `field_unavailable`.

#include "current_field.hpp"
#include "energy_model.hpp"
#include "search.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace meander {

/// c'(x, y, t) = scale * c(x, y, t) + offset: a field that differs from another one by a
/// systematic error (the "truth" of a scenario against its forecast). Immutable and
/// thread-safe like every CurrentField.
class PerturbedField final : public CurrentField {
 public:
  /// Throws std::invalid_argument for a null base or a non-finite scale or offset.
  PerturbedField(std::shared_ptr<const CurrentField> base, double scale, Vec2 offset_velocity);

  FieldStatus velocity(double x, double y, double t, Vec2& out) const noexcept override;
  double max_speed() const noexcept override;
  double time_scale() const noexcept override { return base_->time_scale(); }
  double gradient_step() const noexcept override { return base_->gradient_step(); }
  std::string describe() const override;

 private:
  std::shared_ptr<const CurrentField> base_;
  double scale_;
  Vec2 offset_;
};

/// Settings of the simulated glider.
struct GliderSimSettings {
  double speed = 0.0;              ///< nominal speed through water (velocity units, > 0)
  double max_step = 0.0;           ///< longest integration step (time units, > 0)
  double arrival_tolerance = 0.0;  ///< a waypoint is reached within this distance (length, > 0)

  /// Throws std::invalid_argument naming the first field that is not finite or out of range.
  void validate() const;
};

/// The waypoints the glider flies, in order; the last one is where the track ends (the goal).
struct GliderTrack {
  std::vector<Vec2> waypoints;
  /// Per waypoint: which of the simulator's fields (dive profiles) the leg into it is flown
  /// in. Empty: field 0 for every leg. Otherwise the same size as `waypoints`.
  std::vector<int> profiles;
};

/// The track of a plan: its waypoints after the start vertex (the glider is near it already
/// and heads straight for the next one), each with the dive profile the plan chose for the leg
/// into it (-1 or out of range: profile 0), then `goal` itself when it lies farther than
/// `tolerance` from the plan's last vertex (the search ends at the vertex nearest the goal).
/// A plan of one vertex gives the track [goal]. Throws std::invalid_argument when `plan` is not
/// a found route with a path.
GliderTrack track_from_plan(const SearchResult& plan, const Vec2& goal, double tolerance);

/// What happened during advance(), in time order.
struct SimEvent {
  enum class Kind {
    waypoint_reached,   ///< `waypoint` (index into the track) reached
    goal_reached,       ///< the track's last waypoint reached; the glider stops there
    drift_began,        ///< from here on it cannot hold the line to waypoint `waypoint`
    drift_ended,        ///< it holds the line again
    field_unavailable,  ///< the true field answered `field_status` here; the glider stops
  };
  Kind kind = Kind::waypoint_reached;
  double time = 0.0;
  Vec2 position{0.0, 0.0};
  std::size_t waypoint = 0;
  FieldStatus field_status = FieldStatus::ok;
};
/// The snake_case name, e.g. "waypoint_reached" (as scenario logs write it).
const char* to_string(SimEvent::Kind k) noexcept;
template <>
std::optional<SimEvent::Kind> from_string<SimEvent::Kind>(std::string_view text) noexcept;

/// The state after advance().
enum class SimStatus {
  en_route,           ///< reached the requested time holding its track
  drifting,           ///< reached the requested time, but is drifting (cannot hold the track)
  no_track,           ///< reached the requested time without a track (drifting with the current)
  goal_reached,       ///< reached the end of its track (at SimResult::time, maybe before t1)
  field_unavailable,  ///< stopped where the true field cannot answer (at SimResult::time)
};
/// The snake_case name, e.g. "en_route".
const char* to_string(SimStatus s) noexcept;
template <>
std::optional<SimStatus> from_string<SimStatus>(std::string_view text) noexcept;

struct SimResult {
  SimStatus status = SimStatus::en_route;
  double time = 0.0;                ///< where the simulation stopped (t1 unless it ended early)
  Vec2 position{0.0, 0.0};
  std::vector<SimEvent> events;     ///< in time order
  double ground_distance = 0.0;     ///< length flown over ground during this call
  double drift_duration = 0.0;      ///< time spent drifting during this call
  std::size_t steps = 0;            ///< integration steps taken
};

/// The simulated glider. Not thread-safe: one owner drives it.
class GliderSimulator {
 public:
  /// `fields`: the true field per dive profile (at least one, none null). Throws
  /// std::invalid_argument for bad settings, no fields, a null field, or a start that is not
  /// finite.
  GliderSimulator(std::vector<std::shared_ptr<const CurrentField>> fields, GliderSimSettings settings,
                  double start_time, Vec2 start_position);

  /// Follows `track` from now, heading for its first waypoint. An empty track clears it. A
  /// drift carries over: the first step on the new track ends it (drift_ended) if the glider
  /// can hold the new track, and does not report it again if not.
  /// Throws std::invalid_argument when `profiles` is neither empty nor one per waypoint.
  void follow(GliderTrack track);
  /// Drops the track: the glider drifts with the current until it gets a new one (drifting()
  /// keeps its last value; without a track there is no track to hold).
  void clear_track() noexcept;
  /// Puts the glider at `position` (a position fix that disagrees with the simulation: the fix
  /// is the truth). The track and the time stay. Throws std::invalid_argument for non-finite
  /// coordinates.
  void set_position(const Vec2& position);

  /// Flies from time() to `t1` (>= time(); throws std::invalid_argument otherwise), or until the
  /// goal is reached or the field cannot answer. After goal_reached or field_unavailable the
  /// glider stays put and further calls return the same status without moving (until follow()
  /// gives a new track, or set_position() moves it off unusable water).
  SimResult advance(double t1);

  double time() const noexcept { return time_; }
  const Vec2& position() const noexcept { return position_; }
  bool has_track() const noexcept { return !track_.waypoints.empty(); }
  const GliderTrack& track() const noexcept { return track_; }
  /// Index of the waypoint it is heading for (== track().waypoints.size() once arrived).
  std::size_t next_waypoint() const noexcept { return next_; }
  bool drifting() const noexcept { return drifting_; }
  bool arrived() const noexcept { return arrived_; }
  const GliderSimSettings& settings() const noexcept { return settings_; }

 private:
  /// Ground velocity at (p, t) heading for `target` (null: no track) in field `f`; sets `drift`
  /// when the line cannot be held. Returns false (and `status`) when the field cannot answer.
  /// `e_ref` is the direction used where p is (numerically) on the target.
  bool ground_velocity(const CurrentField& f, const Vec2& p, double t, const Vec2* target,
                       const Vec2& e_ref, Vec2& vg, bool& drift, FieldStatus& status) const noexcept;
  /// One RK4 step of `dt` from the current state; false (and `status`) if a stage failed.
  bool rk4_step(const CurrentField& f, const Vec2* target, const Vec2& e_ref, const Vec2& k1,
                double dt, Vec2& p_out, FieldStatus& status) const noexcept;
  const CurrentField& leg_field() const noexcept;

  std::vector<std::shared_ptr<const CurrentField>> fields_;
  GliderSimSettings settings_;
  double time_;
  Vec2 position_;
  GliderTrack track_;
  std::size_t next_ = 0;
  bool drifting_ = false;
  bool arrived_ = false;
  bool blocked_ = false;  // field unavailable at the current position and time
  FieldStatus blocked_status_ = FieldStatus::ok;
};

/// Battery energy after flying from `t0_time` to `t1_time` (time units) at the model's constant
/// power (GliderEnergyModel::energy_for_duration_wh, converted with seconds_per_time_unit).
struct BatteryDrain {
  double remaining_wh = 0.0;  ///< never below 0
  bool exhausted = false;     ///< the battery ran flat on the way
  double exhausted_time = 0.0;  ///< when (time units), if exhausted
};

/// Throws std::invalid_argument for an invalid model, a negative or non-finite energy, or
/// t1_time < t0_time.
BatteryDrain drain_battery(const GliderEnergyModel& model, double remaining_wh, double t0_time,
                           double t1_time);

}  // namespace meander
