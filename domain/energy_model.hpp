#pragma once
/// A Slocum-like glider energy model: how much battery energy a plan needs, and whether the
/// energy that is left covers it with a reserve to spare. docs/energy.md gives the model, the
/// assumptions behind the default figures, and how the battery monitor uses it.
///
/// Pure and stateless: no clock, no I/O, thread-safe (every function reads its arguments only).
///
/// The model has two loads:
/// - the hotel load `hotel_w` (CPU, sensors, communications averaged), drawn all the time;
/// - the buoyancy pump, `pump_j_per_dive` per dive cycle. A cycle is one dive to
///   `dive_depth_m` and one climb back at `vertical_speed_mps`, so it lasts
///   2 * dive_depth_m / vertical_speed_mps seconds.
///
/// Energy over a duration T (s): E = (hotel_w * T + pump_j_per_dive * T / cycle_s) / 3600 Wh.
/// The number of cycles is continuous (a fraction of a cycle costs a fraction of the pump
/// energy): the model is a rate, not a dive log.
///
/// Plans are in the planning frame's time units; `seconds_per_time_unit` converts (1 when the
/// planning frame is in seconds, 1e4 for the 10 km / 1 m/s frame of docs/forecasts.md).

#include "search.hpp"

namespace meander {

/// Defaults are order-of-magnitude figures for a 200 m-class electric Slocum glider flying
/// 100 m yos (assumptions, not vendor data; docs/energy.md says where they come from).
/// Replace them with the vehicle's own figures from its logs.
struct GliderEnergyModel {
  /// Continuous hotel load: CPU, sensors, averaged communications (W, >= 0).
  /// Slocum hotel loads are typically 0.5 to 1 W depending on the science payload.
  double hotel_w = 0.75;
  /// Buoyancy-pump energy per dive cycle (one inflection at depth), J (>= 0). Typically 50 to
  /// 150 J for a 100 m pump at 100 m.
  double pump_j_per_dive = 100.0;
  /// Depth of each dive (m, > 0).
  double dive_depth_m = 100.0;
  /// Dive and climb rate (m/s, > 0). Slocum: about 0.1 to 0.2 m/s.
  double vertical_speed_mps = 0.15;
  /// Energy that must stay in the battery at the end of any plan (Wh, >= 0): mission policy.
  double reserve_wh = 100.0;
  /// Seconds per planning time unit (> 0).
  double seconds_per_time_unit = 1.0;

  /// Throws std::invalid_argument naming the first field that is not finite or out of range.
  void validate() const;

  /// Duration of one dive cycle (dive + climb), s.
  double cycle_s() const noexcept { return 2.0 * dive_depth_m / vertical_speed_mps; }

  /// Dive cycles flown in `seconds`: seconds / cycle_s() (fractional). Throws
  /// std::invalid_argument for a negative or non-finite duration.
  double dives_for_duration(double seconds) const;

  /// Energy (Wh) to fly `seconds`: hotel plus pump. Same preconditions as dives_for_duration.
  double energy_for_duration_wh(double seconds) const;

  /// Energy (Wh) to fly plan `r` from its departure to its arrival at the goal: the upper end
  /// of the robust arrival interval when `worst_case`, the lower end otherwise (they are equal
  /// for nominal algorithms). Throws std::invalid_argument when `r` is not a found route with a
  /// finite arrival no earlier than its departure: a plan that is not a route has no energy.
  double plan_energy_wh(const SearchResult& r, bool worst_case) const;
};

/// The result of checking the remaining energy against a plan.
struct EnergyCheck {
  double remaining_wh = 0.0;  ///< battery energy left, as read
  double needed_wh = 0.0;     ///< the plan's worst-case energy
  double margin_wh = 0.0;     ///< remaining_wh - reserve_wh - needed_wh
  bool sufficient = false;    ///< margin_wh >= 0
};

/// Checks `remaining_wh` against the worst-case energy of plan `r`. Throws
/// std::invalid_argument when the model is invalid, `remaining_wh` is not finite or negative,
/// or `r` is not a found route (see GliderEnergyModel::plan_energy_wh).
EnergyCheck check_energy(const GliderEnergyModel& model, double remaining_wh,
                         const SearchResult& r);

}  // namespace meander
