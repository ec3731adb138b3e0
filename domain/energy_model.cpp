// The glider energy model (see energy_model.hpp for the contract, docs/energy.md for the model).

#include "energy_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace meander {

namespace {

constexpr double kJoulesPerWh = 3600.0;

void require(bool ok, const char* field, const char* rule, double value) {
  if (!ok)
    throw std::invalid_argument(std::string("energy model: ") + field + " must be " + rule +
                                " (got " + std::to_string(value) + ")");
}

void require_duration(double seconds) {
  require(std::isfinite(seconds) && seconds >= 0.0, "duration_s", "finite and >= 0", seconds);
}

}  // namespace

void GliderEnergyModel::validate() const {
  // `!(x < 0)` alone would let NaN through, hence isfinite first.
  require(std::isfinite(hotel_w) && hotel_w >= 0.0, "hotel_w", "finite and >= 0", hotel_w);
  require(std::isfinite(pump_j_per_dive) && pump_j_per_dive >= 0.0, "pump_j_per_dive",
          "finite and >= 0", pump_j_per_dive);
  require(std::isfinite(dive_depth_m) && dive_depth_m > 0.0, "dive_depth_m", "finite and > 0",
          dive_depth_m);
  require(std::isfinite(vertical_speed_mps) && vertical_speed_mps > 0.0, "vertical_speed_mps",
          "finite and > 0", vertical_speed_mps);
  require(std::isfinite(reserve_wh) && reserve_wh >= 0.0, "reserve_wh", "finite and >= 0",
          reserve_wh);
  require(std::isfinite(seconds_per_time_unit) && seconds_per_time_unit > 0.0,
          "seconds_per_time_unit", "finite and > 0", seconds_per_time_unit);
}

double GliderEnergyModel::dives_for_duration(double seconds) const {
  require_duration(seconds);
  return seconds / cycle_s();
}

double GliderEnergyModel::energy_for_duration_wh(double seconds) const {
  require_duration(seconds);
  return (hotel_w * seconds + pump_j_per_dive * dives_for_duration(seconds)) / kJoulesPerWh;
}

double GliderEnergyModel::plan_energy_wh(const SearchResult& r, bool worst_case) const {
  if (r.status != SearchStatus::found)
    throw std::invalid_argument(std::string("energy model: the plan is not a route (status ") +
                                to_string(r.status) + ")");
  const double arrival = worst_case ? r.arrival.hi : r.arrival.lo;
  if (!std::isfinite(arrival) || !std::isfinite(r.depart_time) || arrival < r.depart_time)
    throw std::invalid_argument("energy model: the plan's arrival (" + std::to_string(arrival) +
                                ") is not finite or before its departure (" +
                                std::to_string(r.depart_time) + ")");
  return energy_for_duration_wh((arrival - r.depart_time) * seconds_per_time_unit);
}

EnergyCheck check_energy(const GliderEnergyModel& model, double remaining_wh,
                         const SearchResult& r) {
  model.validate();
  require(std::isfinite(remaining_wh) && remaining_wh >= 0.0, "remaining_wh", "finite and >= 0",
          remaining_wh);
  EnergyCheck c;
  c.remaining_wh = remaining_wh;
  c.needed_wh = model.plan_energy_wh(r, /*worst_case=*/true);
  c.margin_wh = remaining_wh - model.reserve_wh - c.needed_wh;
  c.sufficient = c.margin_wh >= 0.0;
  return c;
}

}  // namespace meander
