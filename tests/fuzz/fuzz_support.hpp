#pragma once
/// Shared pieces of the libFuzzer harnesses (tests/fuzz/, docs/hardening.md). A harness feeds
/// one input to one parser; an exception the parser documents is an expected outcome, anything
/// else escaping (or a sanitizer report, a crash, a time-out) is a finding: report() prints it
/// and aborts, so libFuzzer saves the input as crash-<sha1>.

#include "config/geodesy.hpp"
#include "domain/geo_mapping.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <typeinfo>

namespace meander::fuzz {

/// The input as a string (parsers take std::string; embedded NULs stay).
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A finding: an exception the parser does not document.
[[noreturn]] inline void report(const char* harness, const std::exception& e) {
  std::fprintf(stderr, "%s: undocumented exception %s escaped: %s\n", harness, typeid(e).name(), e.what());
  std::abort();
}
[[noreturn]] inline void report_unknown(const char* harness) {
  std::fprintf(stderr, "%s: a non-std::exception escaped\n", harness);
  std::abort();
}

/// The geographic frame the daemon harnesses parse against: a tangent plane on the NJ shelf,
/// departing 2024-06-01T06:00:00Z.
inline meander::GeoFrame geographic_frame() {
  meander::GeoFrame f;
  f.mapping = std::make_shared<meander::LocalCartesianMapping>(-73.7, 39.3);
  f.epoch_unix_s = 1717221600.0;  // 2024-06-01T06:00:00Z
  f.origin_lon_deg = -73.7;
  f.origin_lat_deg = 39.3;
  return f;
}

}  // namespace meander::fuzz
