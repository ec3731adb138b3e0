#pragma once
/// How config/ writes numbers into messages (internal): 12 significant digits, as the user is
/// most likely to have typed them ("0.3", "2000", "1e-05").

#include <sstream>
#include <string>

namespace meander::config_text {

inline std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

/// " (got <v>)", the tail of a range error.
inline std::string got(double v) { return " (got " + format_number(v) + ")"; }

}  // namespace meander::config_text
