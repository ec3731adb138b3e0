// libFuzzer harness: the mission YAML parser (parse_mission_config), and the geographic frame
// built from what it accepts. ConfigError is its documented failure; anything else is a finding.
#include "config/mission_config.hpp"
#include "config/problem_builder.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const meander::MissionConfig m = meander::parse_mission_config(meander::fuzz::text_of(data, size),
                                                                   "fuzz/mission.yaml");
    (void)meander::geo_frame(m);
  } catch (const meander::ConfigError&) {
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_mission_yaml", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_mission_yaml");
  }
  return 0;
}
