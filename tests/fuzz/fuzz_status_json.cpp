// libFuzzer harness: status.json read back on restart (parse_resume_state), for a planar and for
// a geographic mission. The reader is documented total: nothing may escape it at all.
#include "apps/daemon_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <cmath>
#include <memory>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const meander::GeoFrame planar;
  static const meander::GeoFrame geo = meander::fuzz::geographic_frame();
  try {
    const std::string text = meander::fuzz::text_of(data, size);
    for (const meander::GeoFrame* f : {&planar, &geo}) {
      meander::daemon::ResumeState r;
      (void)meander::daemon::parse_resume_state(text, *f, r);
    }
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_status_json", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_status_json");
  }
  return 0;
}
