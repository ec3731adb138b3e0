// libFuzzer harness: one telemetry line (parse_telemetry_line), for a planar and for a
// geographic mission, after the daemon's line framing (LineBuffer). The parser is documented
// total: nothing may escape it at all.
#include "apps/daemon_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <cmath>
#include <memory>

namespace {


void check(const meander::daemon::TelemetryRecord& r) {
  // Accepted records are usable: finite time, finite position, battery >= 0.
  if (!std::isfinite(r.time)) std::abort();
  if (r.position && !(std::isfinite(r.position->x()) && std::isfinite(r.position->y()))) std::abort();
  if (r.battery_wh && !(*r.battery_wh >= 0.0)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const meander::GeoFrame planar;
  static const meander::GeoFrame geo = meander::fuzz::geographic_frame();
  try {
    const std::string line = meander::fuzz::text_of(data, size);
    for (const meander::GeoFrame* f : {&planar, &geo}) {
      meander::daemon::TelemetryRecord r;
      if (!meander::daemon::parse_telemetry_line(line, *f, r)) check(r);
    }
    meander::daemon::LineBuffer buffer(256);
    std::vector<std::string> lines, errors;
    buffer.feed(line.data(), line.size(), lines, errors);
    lines.push_back(buffer.take_rest());
    for (const std::string& l : lines) {
      meander::daemon::TelemetryRecord r;
      if (!meander::daemon::parse_telemetry_line(l, planar, r)) check(r);
    }
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_telemetry_line", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_telemetry_line");
  }
  return 0;
}
