#pragma once
/// Shared pieces of the libFuzzer harnesses (tests/fuzz/, docs/hardening.md). A harness feeds
/// one input to one parser; an exception the parser documents is an expected outcome, anything
/// else escaping (or a sanitizer report, a crash, a time-out) is a finding: report() prints it
/// and aborts, so libFuzzer saves the input as crash-<sha1>.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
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

}  // namespace meander::fuzz
