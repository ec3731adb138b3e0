// libFuzzer harness: the keep-out GeoJSON reader (graph.keep_out[].file, config/keep_out_config.cpp)
// reached the way a user reaches it: the input is written as zones.geojson next to a fixed
// geographic mission, which is then loaded. ConfigError is the reader's documented failure;
// anything else escaping, a crash, a sanitizer report or a hang is a finding.
#include "config/mission_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace {

/// A geographic mission on the NJ shelf whose only keep-out zone is the fuzzed file, with a
/// buffer so the buffered-distance code runs too (the forecast file is not read by the parser).
const char* const kMission =
    "field: { kind: forecast, files: [forecast.nc] }\n"
    "vehicle: { speed: 0.3 }\n"
    "domain: { lon: [-74, -73], lat: [39, 40] }\n"
    "graph:\n"
    "  spacing: 2000\n"
    "  keep_out: [ { file: zones.geojson, buffer_m: 500 } ]\n"
    "mission: { start: { lon: -73.9, lat: 39.5 }, goal: { lon: -73.1, lat: 39.5 },\n"
    "           departure_time: \"2024-06-01T06:00:00Z\" }\n";

/// One scratch folder per fuzzing process (libFuzzer -jobs runs several).
const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("meander_fuzz_keepout_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::ofstream(d / "mission.yaml") << kMission;
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& dir = folder();
  {
    std::ofstream out(dir / "zones.geojson", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)meander::load_mission_config((dir / "mission.yaml").string());
  } catch (const meander::ConfigError&) {
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_keepout_geojson", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_keepout_geojson");
  }
  return 0;
}
