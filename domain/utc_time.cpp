#include "utc_time.hpp"

#include <cmath>
#include <cstdio>

namespace meander {

std::string iso8601_utc(double unix_s) {
  const auto secs = static_cast<long long>(std::llround(unix_s));
  // Civil from days (H. Hinnant's algorithm).
  long long days = secs >= 0 ? secs / 86400 : (secs - 86399) / 86400;
  const long long rem = secs - days * 86400;
  days += 719468;
  const long long era = (days >= 0 ? days : days - 146096) / 146097;
  const long long doe = days - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  const long long d = doy - (153 * mp + 2) / 5 + 1;
  const long long mo = mp < 10 ? mp + 3 : mp - 9;
  const long long y = yoe + era * 400 + (mo <= 2 ? 1 : 0);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lldT%02lld:%02lld:%02lldZ", y, mo, d, rem / 3600,
                (rem % 3600) / 60, rem % 60);
  return buf;
}

}  // namespace meander
