// libFuzzer harness: the `daemon:` section parser (parse_daemon_config), without touching the
// file system (prepare_daemon_paths is not called). ConfigError is its documented failure;
// anything else is a finding.
#include "config/daemon_config.hpp"
#include "config/mission_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const meander::DaemonConfig d = meander::parse_daemon_config(meander::fuzz::text_of(data, size),
                                                                 "fuzz/mission.yaml", "/nonexistent/fuzz");
    (void)meander::is_forecast_name(d, "hycom_2024060100.nc");
  } catch (const meander::ConfigError&) {
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_daemon_yaml", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_daemon_yaml");
  }
  return 0;
}
