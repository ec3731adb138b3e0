#pragma once
/// UTC time formatting without the C library's time zone state.

#include <string>

namespace meander {

/// "2024-06-01T12:00:00Z" for seconds since 1970-01-01T00:00:00Z, rounded to the nearest whole
/// second (proleptic Gregorian calendar, no leap seconds, as POSIX time).
std::string iso8601_utc(double unix_s);

}  // namespace meander
