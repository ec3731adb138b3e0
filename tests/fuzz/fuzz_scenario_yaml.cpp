// libFuzzer harness: the scenario YAML parser (parse_scenario_config). Paths in the text resolve
// against config/scenarios/ of the source tree, so the seeds' mission and forecast files exist.
// ConfigError is its documented failure; anything else is a finding.
#include "config/mission_config.hpp"
#include "config/scenario_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)meander::parse_scenario_config(meander::fuzz::text_of(data, size),
                                         MEANDER_SOURCE_DIR "/config/scenarios/fuzz.yaml");
  } catch (const meander::ConfigError&) {
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_scenario_yaml", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_scenario_yaml");
  }
  return 0;
}
