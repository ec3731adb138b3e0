// The simulated glider of scripted scenarios (see glider_sim.hpp for the contract and
// docs/scenarios.md for the model).

#include "glider_sim.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace meander {

namespace {

bool finite(const Vec2& v) noexcept { return std::isfinite(v.x()) && std::isfinite(v.y()); }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

/// Halvings of a step whose later RK4 stages leave the field's coverage before the simulator
/// gives up and reports the field unavailable where it is.
constexpr int kMaxStepHalvings = 30;

}  // namespace

// ---------------------------------------------------------------------------------------------

PerturbedField::PerturbedField(std::shared_ptr<const CurrentField> base, double scale,
                               Vec2 offset_velocity)
    : base_(std::move(base)), scale_(scale), offset_(std::move(offset_velocity)) {
  require(base_ != nullptr, "PerturbedField: no base field");
  require(std::isfinite(scale_), "PerturbedField: scale must be finite");
  require(finite(offset_), "PerturbedField: offset must be finite");
}

FieldStatus PerturbedField::velocity(double x, double y, double t, Vec2& out) const noexcept {
  Vec2 c;
  const FieldStatus s = base_->velocity(x, y, t, c);
  if (s == FieldStatus::ok) out = scale_ * c + offset_;
  return s;
}

double PerturbedField::max_speed() const noexcept {
  return std::abs(scale_) * base_->max_speed() + offset_.norm();
}

std::string PerturbedField::describe() const {
  std::ostringstream os;
  os.precision(6);
  os << scale_ << " x (" << base_->describe() << ") + (" << offset_.x() << ", " << offset_.y() << ")";
  return os.str();
}

// ---------------------------------------------------------------------------------------------

void GliderSimSettings::validate() const {
  require(std::isfinite(speed) && speed > 0.0, "glider simulation: speed must be finite and > 0");
  require(std::isfinite(max_step) && max_step > 0.0,
          "glider simulation: max_step must be finite and > 0");
  require(std::isfinite(arrival_tolerance) && arrival_tolerance > 0.0,
          "glider simulation: arrival_tolerance must be finite and > 0");
}

GliderTrack track_from_plan(const SearchResult& plan, const Vec2& goal, double tolerance) {
  require(plan.status == SearchStatus::found && !plan.path.empty(),
          std::string("track_from_plan: the plan is not a route (status ") + to_string(plan.status) + ")");
  require(finite(goal), "track_from_plan: the goal is not finite");
  GliderTrack t;
  int last_profile = 0;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    t.waypoints.push_back(plan.path[i].position);
    last_profile = std::max(0, plan.path[i].profile);
    t.profiles.push_back(last_profile);
  }
  const Vec2 last = plan.path.back().position;
  if (t.waypoints.empty() || (goal - last).norm() > tolerance) {
    t.waypoints.push_back(goal);
    t.profiles.push_back(last_profile);
  }
  return t;
}

const char* to_string(SimEvent::Kind k) noexcept {
  switch (k) {
    case SimEvent::Kind::waypoint_reached: return "waypoint_reached";
    case SimEvent::Kind::goal_reached: return "goal_reached";
    case SimEvent::Kind::drift_began: return "drift_began";
    case SimEvent::Kind::drift_ended: return "drift_ended";
    case SimEvent::Kind::field_unavailable: return "field_unavailable";
  }
  return "?";
}

const char* to_string(SimStatus s) noexcept {
  switch (s) {
    case SimStatus::en_route: return "en_route";
    case SimStatus::drifting: return "drifting";
    case SimStatus::no_track: return "no_track";
    case SimStatus::goal_reached: return "goal_reached";
    case SimStatus::field_unavailable: return "field_unavailable";
  }
  return "?";
}

template <>
std::optional<SimEvent::Kind> from_string<SimEvent::Kind>(std::string_view text) noexcept {
  using K = SimEvent::Kind;
  for (auto k : {K::waypoint_reached, K::goal_reached, K::drift_began, K::drift_ended,
                 K::field_unavailable})
    if (text == to_string(k)) return k;
  return std::nullopt;
}

template <>
std::optional<SimStatus> from_string<SimStatus>(std::string_view text) noexcept {
  for (auto s : {SimStatus::en_route, SimStatus::drifting, SimStatus::no_track,
                 SimStatus::goal_reached, SimStatus::field_unavailable})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------

GliderSimulator::GliderSimulator(std::vector<std::shared_ptr<const CurrentField>> fields,
                                 GliderSimSettings settings, double start_time, Vec2 start_position)
    : fields_(std::move(fields)),
      settings_(settings),
      time_(start_time),
      position_(std::move(start_position)) {
  settings_.validate();
  require(!fields_.empty(), "glider simulation: no true field");
  for (const auto& f : fields_) require(f != nullptr, "glider simulation: a true field is null");
  require(std::isfinite(time_), "glider simulation: the start time is not finite");
  require(finite(position_), "glider simulation: the start position is not finite");
}

void GliderSimulator::follow(GliderTrack track) {
  require(track.profiles.empty() || track.profiles.size() == track.waypoints.size(),
          "glider simulation: a track needs one profile per waypoint, or none");
  for (const Vec2& w : track.waypoints) require(finite(w), "glider simulation: a waypoint is not finite");
  track_ = std::move(track);
  next_ = 0;
  // drifting_ carries over: the glider is where the current put it, and the next step says
  // whether it can hold the new track (drift_ended) or not (no second drift_began).
  arrived_ = false;
  blocked_ = false;
}

void GliderSimulator::clear_track() noexcept {
  track_ = GliderTrack{};
  next_ = 0;
  arrived_ = false;
  blocked_ = false;
}

void GliderSimulator::set_position(const Vec2& position) {
  require(finite(position), "glider simulation: the position is not finite");
  position_ = position;
  blocked_ = false;
  if (arrived_ && !track_.waypoints.empty() &&
      (track_.waypoints.back() - position_).norm() > settings_.arrival_tolerance) {
    // Moved away from the end of the track: head for its end again.
    arrived_ = false;
    next_ = track_.waypoints.size() - 1;
  }
}

const CurrentField& GliderSimulator::leg_field() const noexcept {
  std::size_t i = 0;
  if (next_ < track_.profiles.size()) {
    const int p = track_.profiles[next_];
    if (p > 0 && static_cast<std::size_t>(p) < fields_.size()) i = static_cast<std::size_t>(p);
  }
  return *fields_[i];
}

bool GliderSimulator::ground_velocity(const CurrentField& f, const Vec2& p, double t,
                                      const Vec2* target, const Vec2& e_ref, Vec2& vg, bool& drift,
                                      FieldStatus& status) const noexcept {
  Vec2 c;
  status = f.velocity(p.x(), p.y(), t, c);
  if (status != FieldStatus::ok) return false;
  drift = false;
  if (target == nullptr) {
    vg = c;
    return true;
  }
  // At (or a rounding error from) the waypoint an RK stage point has no direction of its own:
  // it keeps the step's.
  const Vec2 to = *target - p;
  const double d = to.norm();
  const Vec2 e = d > 1e-9 * settings_.arrival_tolerance ? Vec2(to / d) : e_ref;
  const double V = settings_.speed;
  if (const auto h = track_keeping_heading(e, c, V)) {
    vg = V * Vec2(std::cos(*h), std::sin(*h)) + c;
    if (vg.dot(e) > 0.0) return true;
  }
  // Cannot hold the line (cross current >= speed) or makes no headway along it: point at the
  // waypoint and let the current carry the glider.
  drift = true;
  vg = V * e + c;
  return true;
}

bool GliderSimulator::rk4_step(const CurrentField& f, const Vec2* target, const Vec2& e_ref,
                               const Vec2& k1, double dt, Vec2& p_out,
                               FieldStatus& status) const noexcept {
  bool drift = false;
  Vec2 k2, k3, k4;
  const Vec2& p = position_;
  const double t = time_;
  if (!ground_velocity(f, p + 0.5 * dt * k1, t + 0.5 * dt, target, e_ref, k2, drift, status)) return false;
  if (!ground_velocity(f, p + 0.5 * dt * k2, t + 0.5 * dt, target, e_ref, k3, drift, status)) return false;
  if (!ground_velocity(f, p + dt * k3, t + dt, target, e_ref, k4, drift, status)) return false;
  p_out = p + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return finite(p_out);
}

SimResult GliderSimulator::advance(double t1) {
  require(std::isfinite(t1) && t1 >= time_,
          "glider simulation: advance to a time before the glider's (or not finite)");
  SimResult r;
  auto finish = [&](SimStatus s) {
    r.status = s;
    r.time = time_;
    r.position = position_;
    return r;
  };
  if (arrived_) return finish(SimStatus::goal_reached);
  if (blocked_) return finish(SimStatus::field_unavailable);

  const double tol = settings_.arrival_tolerance;
  const std::size_t n = track_.waypoints.size();
  // The shortest step the simulator takes to land on a waypoint; it guarantees progress in time.
  const double min_step = settings_.max_step * 1e-9;
  while (true) {
    const Vec2* target = nullptr;
    if (n > 0) {
      while (next_ < n && (track_.waypoints[next_] - position_).norm() <= tol) {
        const bool last = next_ + 1 == n;
        r.events.push_back({last ? SimEvent::Kind::goal_reached : SimEvent::Kind::waypoint_reached, time_,
                            position_, next_, FieldStatus::ok});
        ++next_;
      }
      if (next_ == n) {
        arrived_ = true;
        drifting_ = false;
        return finish(SimStatus::goal_reached);
      }
      target = &track_.waypoints[next_];
    }
    if (!(time_ < t1)) break;

    const CurrentField& f = leg_field();
    FieldStatus status = FieldStatus::ok;
    Vec2 k1;
    bool drift = false;
    // The direction to the waypoint (more than the tolerance away, so well defined).
    const Vec2 e_ref = target != nullptr ? Vec2((*target - position_).normalized()) : Vec2(1.0, 0.0);
    if (!ground_velocity(f, position_, time_, target, e_ref, k1, drift, status)) {
      blocked_ = true;
      blocked_status_ = status;
      r.events.push_back({SimEvent::Kind::field_unavailable, time_, position_, next_, status});
      return finish(SimStatus::field_unavailable);
    }
    if (target != nullptr && drift != drifting_) {
      r.events.push_back({drift ? SimEvent::Kind::drift_began : SimEvent::Kind::drift_ended, time_,
                          position_, next_, FieldStatus::ok});
      drifting_ = drift;
    }

    double dt = std::min(settings_.max_step, t1 - time_);
    bool to_t1 = dt == t1 - time_;
    if (target != nullptr && !drift) {
      // Land on the waypoint rather than overshoot it.
      const double d = (*target - position_).norm();
      const double along = k1.dot(e_ref);
      if (along > 0.0 && d < along * dt) {
        dt = std::max(d / along, min_step);
        to_t1 = false;
      }
    }
    Vec2 p_next;
    int halvings = 0;
    while (!rk4_step(f, target, e_ref, k1, dt, p_next, status)) {
      if (++halvings > kMaxStepHalvings) {
        blocked_ = true;
        blocked_status_ = status;
        r.events.push_back({SimEvent::Kind::field_unavailable, time_, position_, next_, status});
        return finish(SimStatus::field_unavailable);
      }
      dt *= 0.5;
      to_t1 = false;
    }
    r.ground_distance += (p_next - position_).norm();
    if (drifting_ && target != nullptr) r.drift_duration += dt;
    position_ = p_next;
    time_ = to_t1 ? t1 : time_ + dt;
    ++r.steps;
  }
  if (n == 0) return finish(SimStatus::no_track);
  return finish(drifting_ ? SimStatus::drifting : SimStatus::en_route);
}

// ---------------------------------------------------------------------------------------------

BatteryDrain drain_battery(const GliderEnergyModel& model, double remaining_wh, double t0_time,
                           double t1_time) {
  model.validate();
  require(std::isfinite(remaining_wh) && remaining_wh >= 0.0,
          "drain_battery: the remaining energy must be finite and >= 0");
  require(std::isfinite(t0_time) && std::isfinite(t1_time) && t1_time >= t0_time,
          "drain_battery: the interval must be finite and not reversed");
  BatteryDrain b;
  if (remaining_wh <= 0.0) {
    b.exhausted = true;
    b.exhausted_time = t0_time;
    return b;
  }
  const double used_wh = model.energy_for_duration_wh((t1_time - t0_time) * model.seconds_per_time_unit);
  if (used_wh >= remaining_wh && used_wh > 0.0) {
    b.exhausted = true;
    // Constant power: the battery empties at the same fraction of the interval.
    b.exhausted_time = t0_time + (remaining_wh / used_wh) * (t1_time - t0_time);
    return b;
  }
  b.remaining_wh = remaining_wh - used_wh;
  return b;
}

}  // namespace meander
