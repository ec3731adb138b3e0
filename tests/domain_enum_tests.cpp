// Every domain enum that reaches an output has to_string / from_string<E> that round-trip.
#include "domain/current_field.hpp"
#include "domain/glider_sim.hpp"
#include "domain/search.hpp"
#include "domain/uncertainty.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

using namespace meander;

namespace {

/// The names of the raw values 0, 1, ... of E that have one (to_string gives a name that
/// from_string<E> maps back to the value); stops at the first value without a name.
/// Checks that no value past that point has one either, so the named values are exactly a
/// prefix of the underlying integers (which every enum here is).
template <class E>
std::vector<std::string> round_trip_all() {
  std::vector<std::string> names;
  int first_unnamed = -1;
  for (int raw = 0; raw < 256; ++raw) {
    const E e = static_cast<E>(raw);
    const std::string text = to_string(e);
    const auto back = from_string<E>(text);
    const bool named = back.has_value() && *back == e;
    if (named) {
      INFO("value " << raw << " named '" << text << "' after an unnamed value " << first_unnamed);
      CHECK(first_unnamed < 0);
      names.push_back(text);
    } else if (first_unnamed < 0) {
      first_unnamed = raw;
    }
  }
  return names;
}

template <class E>
void check_enum(const std::vector<std::string>& expected) {
  const std::vector<std::string> names = round_trip_all<E>();
  CHECK(names == expected);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
  CHECK_FALSE(from_string<E>("").has_value());
  CHECK_FALSE(from_string<E>("no such name").has_value());
}

}  // namespace

TEST_CASE("every Algorithm round-trips through its paper name", "[enum]") {
  check_enum<Algorithm>({"TVE", "A*TVE", "ZTVE", "ZA*TVE", "RTVE", "RA*TVE", "RZTVE", "RZA*TVE"});
  CHECK(from_string<Algorithm>("rza*tve") == Algorithm::rzastar_tve);
}

TEST_CASE("every SearchStatus round-trips through its name", "[enum]") {
  check_enum<SearchStatus>(
      {"running", "found", "no_route", "cancelled", "invalid_start", "invalid_goal"});
}

TEST_CASE("every ErrorMode round-trips through the mission file's name for it", "[enum]") {
  check_enum<ErrorMode>({"relative", "absolute", "forecast"});
  CHECK(std::string(to_string(ErrorMode::forecast)) == "forecast");
}

TEST_CASE("every FieldStatus round-trips through its name", "[enum]") {
  check_enum<FieldStatus>({"ok", "outside_space", "outside_time", "land"});
}

TEST_CASE("every simulation event kind and status round-trips through its name", "[enum]") {
  check_enum<SimEvent::Kind>(
      {"waypoint_reached", "goal_reached", "drift_began", "drift_ended", "field_unavailable"});
  check_enum<SimStatus>({"en_route", "drifting", "no_track", "goal_reached", "field_unavailable"});
}
