#include "config/netcdf_forecast.hpp"
#include "config/roms_forecast.hpp"
#include "domain/utc_time.hpp"
#include "config/forecast_provider.hpp"

#include <dlfcn.h>
#include <netcdf.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>
#include <type_traits>
#include <utility>

namespace meander {

ForecastError::ForecastError(std::string file, std::string item, const std::string& reason)
    : std::runtime_error(item.empty() ? file + ": " + reason : file + ": " + item + ": " + reason),
      file_(std::move(file)),
      item_(std::move(item)) {}

namespace {

// netCDF-C keeps global state (open-file table, HDF5 error stacks) without locks, so every entry
// point holds this mutex for as long as it makes nc_* calls.
std::mutex& netcdf_mutex() {
  static std::mutex mutex;
  return mutex;
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// No ocean current comes near this; a larger value means an undeclared fill value or wrong units,
// which must not reach the planner as a real current.
constexpr double kMaxPlausibleSpeedMps = 20.0;

// ---------------------------------------------------------------------------------------------
// Text helpers
// ---------------------------------------------------------------------------------------------

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// ---------------------------------------------------------------------------------------------
// Calendar arithmetic (no timegm: it depends on the process time zone and on the C library)
// ---------------------------------------------------------------------------------------------

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (H. Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, std::int64_t m, std::int64_t d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

// Days from 1970-01-01 to y-m-d in the Julian calendar (via the Julian day number; y >= 1).
std::int64_t days_from_julian(std::int64_t y, std::int64_t m, std::int64_t d) {
  const std::int64_t a = (14 - m) / 12;
  const std::int64_t yy = y + 4800 - a;
  const std::int64_t mm = m + 12 * a - 3;
  const std::int64_t jdn = d + (153 * mm + 2) / 5 + 365 * yy + yy / 4 - 32083;
  return jdn - 2440588;
}

int days_in_month(int y, int m, bool julian) {
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = julian ? (y % 4 == 0) : ((y % 4 == 0 && y % 100 != 0) || y % 400 == 0);
  return m == 2 && leap ? 29 : kDays[m - 1];
}

enum class Calendar { mixed_gregorian, proleptic_gregorian, julian };

// The Julian calendar is a real calendar: every Julian date is one day (Julian day number), so
// a reference in it and a fixed-length unit map to UTC exactly. The model calendars below have
// dates that are not days (360_day's 30 February) or skip days (noleap), so a time in them is
// not an instant a planner can use without guessing.
Calendar parse_calendar(const std::string& calendar) {
  const std::string c = lower(trim(calendar));
  if (c.empty() || c == "standard" || c == "gregorian") return Calendar::mixed_gregorian;
  if (c == "proleptic_gregorian") return Calendar::proleptic_gregorian;
  if (c == "julian") return Calendar::julian;
  if (c == "noleap" || c == "365_day" || c == "all_leap" || c == "366_day" || c == "360_day" ||
      c == "none") {
    throw std::invalid_argument("calendar '" + calendar +
                                "' cannot be mapped to UTC: its dates are not the days of the "
                                "real calendar (supported: standard, gregorian, "
                                "proleptic_gregorian, julian)");
  }
  throw std::invalid_argument("unknown calendar '" + calendar +
                              "' (supported: standard, gregorian, proleptic_gregorian, julian)");
}

// Parses "YYYY-MM-DD[( |T)hh[:mm[:ss[.fff]]]][ ][zone]" into seconds since the unix epoch.
double parse_timestamp(const std::string& text, Calendar calendar) {
  const std::string s = trim(text);
  std::size_t i = 0;
  auto bad = [&](const std::string& why) -> std::invalid_argument {
    return std::invalid_argument("bad reference time '" + s + "': " + why);
  };
  auto read_int = [&](std::size_t max_digits, const char* what) {
    std::size_t n = 0;
    long value = 0;
    while (i < s.size() && n < max_digits && std::isdigit(static_cast<unsigned char>(s[i]))) {
      value = value * 10 + (s[i] - '0');
      ++i;
      ++n;
    }
    if (n == 0) throw bad(std::string("expected ") + what);
    return static_cast<int>(value);
  };
  auto expect = [&](char c, const char* what) {
    if (i >= s.size() || s[i] != c) throw bad(std::string("expected ") + what);
    ++i;
  };

  const int year = read_int(4, "a year (YYYY-MM-DD)");
  expect('-', "'-' after the year");
  const int month = read_int(2, "a month");
  expect('-', "'-' after the month");
  const int day = read_int(2, "a day");
  int hour = 0;
  int minute = 0;
  double second = 0.0;
  if (i + 1 < s.size() && (s[i] == 'T' || s[i] == 't' || s[i] == ' ') &&
      std::isdigit(static_cast<unsigned char>(s[i + 1]))) {
    ++i;
    hour = read_int(2, "an hour");
    if (i < s.size() && s[i] == ':') {
      ++i;
      minute = read_int(2, "minutes");
      if (i < s.size() && s[i] == ':') {
        ++i;
        second = read_int(2, "seconds");
        if (i < s.size() && s[i] == '.') {
          ++i;
          double scale = 0.1;
          if (i >= s.size() || !std::isdigit(static_cast<unsigned char>(s[i])))
            throw bad("expected digits after '.'");
          while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
            second += scale * (s[i] - '0');
            scale *= 0.1;
            ++i;
          }
        }
      }
    }
  }
  while (i < s.size() && s[i] == ' ') ++i;
  double offset_s = 0.0;
  if (i < s.size()) {
    const std::string rest = lower(s.substr(i));
    if (rest == "z" || rest == "utc" || rest == "gmt") {
      i = s.size();
    } else if (s[i] == '+' || s[i] == '-') {
      const double sign = s[i] == '-' ? -1.0 : 1.0;
      ++i;
      const std::size_t start = i;
      int zh = read_int(2, "zone hours");
      int zm = 0;
      if (i < s.size() && s[i] == ':') {
        ++i;
        zm = read_int(2, "zone minutes");
      } else if (i < s.size() && i - start == 2) {
        zm = read_int(2, "zone minutes");
      }
      if (zh > 23 || zm > 59) throw bad("zone offset out of range");
      offset_s = sign * (zh * 3600.0 + zm * 60.0);
    }
    if (i != s.size()) throw bad("unexpected text '" + s.substr(i) + "'");
  }
  if (month < 1 || month > 12) throw bad("month out of range");
  if (year < 1) throw bad("years before 0001 are not supported");
  const bool julian = calendar == Calendar::julian ||
                      (calendar == Calendar::mixed_gregorian &&
                       (year < 1582 || (year == 1582 && (month < 10 || (month == 10 && day < 15)))));
  if (day < 1 || day > days_in_month(year, month, julian)) throw bad("day out of range");
  if (calendar == Calendar::mixed_gregorian && year == 1582 && month == 10 && day > 4 && day < 15)
    throw bad("1582-10-05..14 do not exist in the standard calendar");
  if (hour > 23 || minute > 59 || second >= 61.0) throw bad("time of day out of range");
  const std::int64_t days =
      julian ? days_from_julian(year, month, day) : days_from_civil(year, month, day);
  return static_cast<double>(days) * 86400.0 + hour * 3600.0 + minute * 60.0 + second - offset_s;
}

double unit_seconds(const std::string& unit_text) {
  const std::string u = lower(trim(unit_text));
  if (u == "s" || u == "sec" || u == "secs" || u == "second" || u == "seconds") return 1.0;
  if (u == "ms" || u == "msec" || u == "msecs" || u == "millisecond" || u == "milliseconds")
    return 1e-3;
  if (u == "min" || u == "mins" || u == "minute" || u == "minutes") return 60.0;
  if (u == "h" || u == "hr" || u == "hrs" || u == "hour" || u == "hours") return 3600.0;
  if (u == "d" || u == "day" || u == "days") return 86400.0;
  if (u == "week" || u == "weeks") return 604800.0;
  if (u == "month" || u == "months" || u == "year" || u == "years" || u == "yr" || u == "yrs")
    throw std::invalid_argument("time unit '" + unit_text +
                                "' has no fixed length in seconds; not supported");
  throw std::invalid_argument("unknown time unit '" + unit_text +
                              "' (expected seconds, minutes, hours or days)");
}

// ---------------------------------------------------------------------------------------------
// Units of velocity and depth
// ---------------------------------------------------------------------------------------------

// Factor to m/s, or 0 when the unit is not a velocity unit we know.
double velocity_unit_scale(const std::string& units) {
  const std::string u = lower(trim(units));
  // Spellings differ only in the length word and the separator before the time part.
  // clang-format off
  static const std::pair<const char*, double> lengths[] = {
      {"m", 1.0},           {"meter", 1.0},         {"meters", 1.0},       {"metre", 1.0},
      {"metres", 1.0},      {"cm", 0.01},           {"centimeter", 0.01},  {"centimeters", 0.01},
      {"centimetre", 0.01}, {"centimetres", 0.01},  {"mm", 0.001},         {"millimeter", 0.001},
      {"millimeters", 0.001}, {"millimetre", 0.001}, {"millimetres", 0.001}};
  static const char* const times[] = {"/s",   "/sec", "/second", "/seconds", " per second",
                                      " s-1", ".s-1", "*s-1",    "s-1",      " s^-1",
                                      ".s^-1", " s**-1", " sec-1", " second-1"};
  // clang-format on
  for (const auto& length : lengths) {
    for (const char* time : times) {
      if (u == std::string(length.first) + time) return length.second;
    }
  }
  return 0.0;
}

double length_unit_scale(const std::string& units) {
  const std::string u = lower(trim(units));
  if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return 1.0;
  if (u == "km" || u == "kilometer" || u == "kilometers" || u == "kilometre" || u == "kilometres")
    return 1000.0;
  if (u == "cm" || u == "centimeter" || u == "centimeters") return 0.01;
  return 0.0;
}

bool is_lon_unit(const std::string& units) {
  const std::string u = lower(trim(units));
  return u == "degrees_east" || u == "degree_east" || u == "degrees_e" || u == "degree_e" ||
         u == "degreese" || u == "degreee";
}

bool is_lat_unit(const std::string& units) {
  const std::string u = lower(trim(units));
  return u == "degrees_north" || u == "degree_north" || u == "degrees_n" || u == "degree_n" ||
         u == "degreesn" || u == "degreen";
}

bool is_plain_degree_unit(const std::string& units) {
  const std::string u = lower(trim(units));
  return u == "degrees" || u == "degree" || u == "deg";
}

// ---------------------------------------------------------------------------------------------
// netCDF access
// ---------------------------------------------------------------------------------------------

std::string nc_message(int status) { return nc_strerror(status); }

// HDF5 keeps its "print errors" switch per thread in thread-safe builds, and netCDF-C turns it
// off only on the thread that initialised the library: on any other thread (an actor's), every
// netCDF-4 open prints HDF5-DIAG traces of harmless probes to stderr. Turn it off on each
// thread, looking the function up at run time so there is no link or header dependency on HDF5
// (and nothing happens when netCDF was built without it).
void quiet_hdf5_diagnostics_on_this_thread() {
  thread_local bool done = false;
  if (done) return;
  done = true;
  void* symbol = dlsym(RTLD_DEFAULT, "H5Eset_auto2");
  if (symbol == nullptr) return;
  using SetAuto =
      int (*)(std::int64_t, void*, void*);  // herr_t H5Eset_auto2(hid_t, H5E_auto2_t, void*)
  SetAuto set_auto = nullptr;
  std::memcpy(&set_auto, &symbol, sizeof set_auto);
  set_auto(0 /* H5E_DEFAULT */, nullptr, nullptr);
}

/// What in a classic-format (CDF-1, CDF-2, CDF-5) header would crash or exhaust netCDF-C 4.9's
/// nc_open rather than fail it, found by fuzzing (docs/hardening.md): a variable or attribute
/// type the format does not have (NC_STRING, 12, has size 0 and nc_open divides by it:
/// SIGFPE, which would kill the daemon), and a count or name length larger than the file
/// (nc_open allocates what it says before reading), or a header cut by the end of the file.
/// Checked before nc_open; nullopt when the header has none of these or is not a classic header.
std::optional<std::string> classic_header_defect(const std::string& path) {
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return std::nullopt;
  bool ok = true;
  std::uint64_t at = 0;
  auto read = [&](int bytes) -> std::uint64_t {
    unsigned char b[8] = {};
    if (!ok || !in.read(reinterpret_cast<char*>(b), bytes)) {
      ok = false;
      return 0;
    }
    at += static_cast<std::uint64_t>(bytes);
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | b[i];  // big-endian
    return v;
  };
  auto skip = [&](std::uint64_t n) {
    if (!ok) return;
    if (n > file_size - std::min(at, file_size) || !in.seekg(static_cast<std::streamoff>(n), std::ios::cur)) ok = false;
    at += n;
  };
  if (read(1) != 'C' || read(1) != 'D' || read(1) != 'F') return std::nullopt;
  const std::uint64_t version = read(1);
  if (version != 1 && version != 2 && version != 5) return std::nullopt;
  const int count_bytes = version == 5 ? 8 : 4;
  const int offset_bytes = version == 1 ? 4 : 8;
  const std::uint64_t max_type = version == 5 ? 11 : 6;  // NC_UINT64 / NC_DOUBLE
  std::optional<std::string> defect;
  // A count of items of at least `item_bytes` each that the rest of the file cannot hold.
  auto count = [&](const char* what, std::uint64_t item_bytes) -> std::uint64_t {
    const std::uint64_t n = read(count_bytes);
    if (ok && !defect && n > (file_size - std::min(at, file_size)) / item_bytes) {
      defect = std::string(what) + " count " + std::to_string(n) + " does not fit in the file's " +
               std::to_string(file_size) + " bytes";
      ok = false;
    }
    return n;
  };
  auto type = [&](const char* what) -> std::uint64_t {
    const std::uint64_t t = read(4);
    if (ok && !defect && (t < 1 || t > max_type)) {
      defect = std::string(what) + " type " + std::to_string(t) + " does not exist in the CDF-" +
               std::to_string(version) + " format";
      ok = false;
    }
    return t;
  };
  auto pad4 = [](std::uint64_t n) { return (n + 3) / 4 * 4; };
  auto name = [&]() { skip(pad4(count("name length", 1))); };
  auto attributes = [&]() {
    read(4);  // tag (0x0C, or 0 when absent)
    const std::uint64_t n = count("attribute", 12);
    for (std::uint64_t a = 0; ok && a < n; ++a) {
      name();
      const std::uint64_t t = type("attribute");
      const std::uint64_t width = t == 1 || t == 2 || t == 7 ? 1 : t == 3 || t == 8 ? 2 : t == 6 || t >= 10 ? 8 : 4;
      skip(pad4(width * count("attribute value", width)));
    }
  };
  read(count_bytes);  // numrecs
  read(4);            // dimensions: tag
  const std::uint64_t ndims = count("dimension", 8);
  for (std::uint64_t d = 0; ok && d < ndims; ++d) {
    name();
    read(count_bytes);  // length
  }
  attributes();
  read(4);  // variables: tag
  const std::uint64_t nvars = count("variable", 16);
  for (std::uint64_t k = 0; ok && k < nvars; ++k) {
    name();
    const std::uint64_t nd = count("variable dimension", static_cast<std::uint64_t>(count_bytes));
    skip(nd * static_cast<std::uint64_t>(count_bytes));
    attributes();
    type("variable");
    read(count_bytes);   // vsize
    read(offset_bytes);  // begin
  }
  // A header that runs past the end of the file: netCDF-C 4.9 then reads beyond it and takes
  // what it finds for counts and lengths (a fuzzing finding: a 154-byte file made nc_open ask
  // for 3.5 GB). No classic file is shorter than its own header.
  if (!ok && !defect)
    defect = "the header is cut: it describes more than the file's " + std::to_string(file_size) + " bytes hold";
  return defect;
}

/// The smallest size a classic-format (CDF-1, CDF-2, CDF-5) file must have, from its header:
/// netCDF-C reads a truncated classic file without complaint and returns zeros past the end.
/// nullopt when the header cannot be parsed here (netCDF-C opened it, so it is not checked).
std::optional<std::uint64_t> classic_required_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  bool ok = static_cast<bool>(in);
  auto read = [&](int bytes) -> std::uint64_t {
    unsigned char b[8] = {};
    if (!ok || !in.read(reinterpret_cast<char*>(b), bytes)) {
      ok = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | b[i];  // big-endian
    return v;
  };
  auto pad4 = [](std::uint64_t n) { return (n + 3) / 4 * 4; };
  auto skip = [&](std::uint64_t n) {
    if (ok && !in.seekg(static_cast<std::streamoff>(n), std::ios::cur)) ok = false;
  };
  if (read(1) != 'C' || read(1) != 'D' || read(1) != 'F') return std::nullopt;
  const std::uint64_t version = read(1);
  if (version != 1 && version != 2 && version != 5) return std::nullopt;
  const int count_bytes = version == 5 ? 8 : 4;   // nelems, lengths, dimids, vsize, numrecs
  const int offset_bytes = version == 1 ? 4 : 8;  // begin
  const std::uint64_t numrecs = read(count_bytes);
  const std::uint64_t streaming = version == 5 ? ~std::uint64_t{0} : 0xFFFFFFFFull;
  if (numrecs == streaming) return std::nullopt;
  constexpr std::uint64_t kMaxItems = 10000000;
  auto type_size = [](std::uint64_t t) -> std::uint64_t {
    switch (t) {
      case 1:
      case 2:
      case 7:
        return 1;
      case 3:
      case 8:
        return 2;
      case 4:
      case 5:
      case 9:
        return 4;
      case 6:
      case 10:
      case 11:
        return 8;
      default:
        return 0;
    }
  };
  auto name = [&]() { skip(pad4(read(count_bytes))); };
  auto attributes = [&]() {
    const std::uint64_t tag = read(4);
    const std::uint64_t n = read(count_bytes);
    if ((tag != 0x0C && !(tag == 0 && n == 0)) || n > kMaxItems) ok = false;
    for (std::uint64_t a = 0; ok && a < n; ++a) {
      name();
      const std::uint64_t size = type_size(read(4));
      const std::uint64_t count = read(count_bytes);
      if (size == 0) ok = false;
      skip(pad4(size * count));
    }
  };

  std::vector<std::uint64_t> dims;
  {
    const std::uint64_t tag = read(4);
    const std::uint64_t n = read(count_bytes);
    if ((tag != 0x0A && !(tag == 0 && n == 0)) || n > kMaxItems) return std::nullopt;
    for (std::uint64_t d = 0; ok && d < n; ++d) {
      name();
      dims.push_back(read(count_bytes));
    }
  }
  attributes();
  struct Var {
    bool record;
    std::uint64_t bytes;  ///< whole variable, or one record of it
    std::uint64_t begin;
  };
  std::vector<Var> vars;
  {
    const std::uint64_t tag = read(4);
    const std::uint64_t n = read(count_bytes);
    if ((tag != 0x0B && !(tag == 0 && n == 0)) || n > kMaxItems) return std::nullopt;
    for (std::uint64_t k = 0; ok && k < n; ++k) {
      name();
      const std::uint64_t nd = read(count_bytes);
      if (nd > 1024) return std::nullopt;
      Var v{false, 1, 0};
      for (std::uint64_t d = 0; ok && d < nd; ++d) {
        const std::uint64_t id = read(count_bytes);
        if (id >= dims.size()) return std::nullopt;
        if (d == 0 && dims[id] == 0)
          v.record = true;
        else
          v.bytes *= dims[id];
      }
      attributes();
      v.bytes *= type_size(read(4));
      read(count_bytes);  // vsize: clamped for huge variables, so recomputed above
      v.begin = read(offset_bytes);
      vars.push_back(v);
    }
  }
  if (!ok) return std::nullopt;
  // One record holds every record variable padded to 4 bytes, unless there is only one.
  std::uint64_t recsize = 0;
  std::size_t nrec = 0;
  for (const auto& v : vars)
    if (v.record) {
      recsize += pad4(v.bytes);
      ++nrec;
    }
  if (nrec == 1)
    for (const auto& v : vars)
      if (v.record) recsize = v.bytes;
  std::uint64_t required = 0;
  for (const auto& v : vars) {
    if (!v.record)
      required = std::max(required, v.begin + v.bytes);
    else if (numrecs > 0)
      required = std::max(required, v.begin + (numrecs - 1) * recsize + v.bytes);
  }
  return required;
}

/// netCDF-C's read buffer for classic-format files (the `chunksize` of nc__open).
constexpr std::size_t kClassicIoBlockBytes = std::size_t{64} << 10;

/// An open netCDF file; every failure becomes a ForecastError naming the file.
class NcFile {
 public:
  explicit NcFile(std::string path) : path_(std::move(path)) {
    quiet_hdf5_diagnostics_on_this_thread();
    if (const auto defect = classic_header_defect(path_))
      throw ForecastError(path_, "", "not a valid netCDF file (corrupt or truncated): its header's " + *defect);
    // Classic-format data is read through netCDF-C's own buffer, a read() and an lseek() per
    // buffer: the default (8 KiB) costs 150 000 system calls per GB, 64 KiB an eighth of that
    // (a whole-variable read twice as fast) and over-reads little for a small box. netCDF-4
    // files ignore the hint.
    std::size_t io_block = kClassicIoBlockBytes;
    const int status = nc__open(path_.c_str(), NC_NOWRITE, &io_block, &id_);
    if (status != NC_NOERR) {
      id_ = -1;
      std::string reason = "cannot open as netCDF: " + nc_message(status);
      if (status == NC_EHDFERR) reason += " (a truncated or corrupt netCDF-4 file?)";
      throw ForecastError(path_, "", reason);
    }
    int format = 0;
    check(nc_inq_format(id_, &format), "", "cannot inquire the format");
    if (format == NC_FORMAT_CLASSIC || format == NC_FORMAT_64BIT_OFFSET ||
        format == NC_FORMAT_CDF5) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(path_, ec);
      const auto required = classic_required_size(path_);
      if (!ec && required && size < *required) {
        nc_close(id_);
        id_ = -1;
        throw ForecastError(path_, "",
                            "truncated: the file has " + std::to_string(size) +
                                " bytes but its header describes " + std::to_string(*required) +
                                " (an interrupted download?)");
      }
    }
  }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  ~NcFile() {
    if (id_ >= 0) nc_close(id_);
  }

  int id() const noexcept { return id_; }
  const std::string& path() const noexcept { return path_; }

  [[noreturn]] void fail(const std::string& item, const std::string& reason) const {
    throw ForecastError(path_, item, reason);
  }
  void check(int status, const std::string& item, const std::string& doing) const {
    if (status != NC_NOERR) fail(item, doing + ": " + nc_message(status));
  }

 private:
  std::string path_;
  int id_ = -1;
};

struct VarMeta {
  int id = -1;
  std::string name;
  nc_type type = NC_NAT;
  std::vector<int> dims;
};

VarMeta var_meta(const NcFile& f, int varid) {
  char name[NC_MAX_NAME + 1] = {};
  int ndims = 0;
  VarMeta v;
  v.id = varid;
  f.check(nc_inq_var(f.id(), varid, name, &v.type, &ndims, nullptr, nullptr),
          "variable #" + std::to_string(varid), "cannot inquire variable");
  v.name = name;
  v.dims.resize(static_cast<std::size_t>(ndims));
  if (ndims > 0) f.check(nc_inq_vardimid(f.id(), varid, v.dims.data()), v.name, "dimensions");
  return v;
}

std::optional<VarMeta> find_var(const NcFile& f, const std::string& name) {
  int varid = -1;
  if (name.empty() || nc_inq_varid(f.id(), name.c_str(), &varid) != NC_NOERR) return std::nullopt;
  return var_meta(f, varid);
}

int var_count(const NcFile& f) {
  int n = 0;
  f.check(nc_inq_nvars(f.id(), &n), "", "cannot count variables");
  return n;
}

std::string dim_name(const NcFile& f, int dimid) {
  char name[NC_MAX_NAME + 1] = {};
  f.check(nc_inq_dimname(f.id(), dimid, name), "dimension #" + std::to_string(dimid), "name");
  return name;
}

std::size_t dim_len(const NcFile& f, int dimid) {
  std::size_t len = 0;
  f.check(nc_inq_dimlen(f.id(), dimid, &len), "dimension " + dim_name(f, dimid), "length");
  return len;
}

std::string att_item(const NcFile& f, int varid, const std::string& att) {
  if (varid == NC_GLOBAL) return ":" + att;
  return var_meta(f, varid).name + ":" + att;
}

bool is_numeric(nc_type t) { return t >= NC_BYTE && t <= NC_UINT64 && t != NC_CHAR; }

std::optional<nc_type> att_type(const NcFile& f, int varid, const char* att) {
  nc_type type = NC_NAT;
  std::size_t len = 0;
  const int status = nc_inq_att(f.id(), varid, att, &type, &len);
  if (status == NC_ENOTATT) return std::nullopt;
  f.check(status, att_item(f, varid, att), "cannot inquire attribute");
  return type;
}

/// A text attribute; nullopt when absent. A numeric attribute where text is expected is an error.
std::optional<std::string> text_att(const NcFile& f, int varid, const char* att) {
  nc_type type = NC_NAT;
  std::size_t len = 0;
  const int status = nc_inq_att(f.id(), varid, att, &type, &len);
  if (status == NC_ENOTATT) return std::nullopt;
  const std::string item = att_item(f, varid, att);
  f.check(status, item, "cannot inquire attribute");
  if (type == NC_CHAR) {
    std::string s(len, '\0');
    if (len > 0) f.check(nc_get_att_text(f.id(), varid, att, s.data()), item, "cannot read");
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  if (type == NC_STRING) {
    std::vector<char*> strings(len, nullptr);
    if (len == 0) return std::string();
    f.check(nc_get_att_string(f.id(), varid, att, strings.data()), item, "cannot read");
    std::string s = strings[0] ? strings[0] : "";
    nc_free_string(len, strings.data());
    return s;
  }
  f.fail(item, "must be text");
}

/// A numeric attribute as doubles; nullopt when absent. Text where numbers are expected is an
/// error.
std::optional<std::vector<double>> num_att(const NcFile& f, int varid, const char* att) {
  nc_type type = NC_NAT;
  std::size_t len = 0;
  const int status = nc_inq_att(f.id(), varid, att, &type, &len);
  if (status == NC_ENOTATT) return std::nullopt;
  const std::string item = att_item(f, varid, att);
  f.check(status, item, "cannot inquire attribute");
  if (!is_numeric(type)) f.fail(item, "must be numeric");
  if (len == 0) f.fail(item, "is empty");
  std::vector<double> values(len);
  f.check(nc_get_att_double(f.id(), varid, att, values.data()), item, "cannot read");
  return values;
}

/// A text attribute used for discovery only: absent or not text reads as "", so an odd
/// attribute on some unrelated variable cannot make a file unreadable.
std::string text_att_or(const NcFile& f, int varid, const char* att) {
  const auto type = att_type(f, varid, att);
  if (!type || (*type != NC_CHAR && *type != NC_STRING)) return "";
  return text_att(f, varid, att).value_or("");
}

// ---------------------------------------------------------------------------------------------
// Coordinate classification
// ---------------------------------------------------------------------------------------------

enum class Axis { x, y, z, t, none };

const char* axis_label(Axis a) {
  switch (a) {
    case Axis::x:
      return "longitude";
    case Axis::y:
      return "latitude";
    case Axis::z:
      return "depth";
    case Axis::t:
      return "time";
    case Axis::none:
      break;
  }
  return "unknown";
}

Axis axis_from_name(const std::string& name) {
  const std::string n = lower(name);
  if (n == "lon" || n == "longitude" || n == "nav_lon") return Axis::x;
  if (n == "lat" || n == "latitude" || n == "nav_lat") return Axis::y;
  if (n == "depth" || n == "z" || n == "lev" || n == "deptht") return Axis::z;
  if (n == "time" || n == "time_counter" || n == "mt") return Axis::t;
  return Axis::none;
}

struct AxisGuess {
  Axis axis = Axis::none;
  std::string unsupported;  ///< non-empty: the variable marks a layout we refuse
};

/// Which axis a coordinate variable describes: `axis`, then `standard_name`, `units`,
/// `positive`, then its name.
AxisGuess classify(const NcFile& f, const VarMeta& v) {
  AxisGuess g;
  const std::string sn = lower(trim(text_att_or(f, v.id, "standard_name")));
  const std::string units = text_att_or(f, v.id, "units");
  const std::string axis = lower(trim(text_att_or(f, v.id, "axis")));
  const std::string positive = lower(trim(text_att_or(f, v.id, "positive")));
  const bool has_formula = att_type(f, v.id, "formula_terms").has_value();

  if (sn == "grid_longitude" || sn == "grid_latitude") {
    g.unsupported = "rotated grid: " + in_quotes(v.name) + " has standard_name " + sn;
    return g;
  }
  if (sn == "projection_x_coordinate" || sn == "projection_y_coordinate") {
    g.unsupported = "projected grid: " + in_quotes(v.name) + " has standard_name " + sn;
    return g;
  }
  if (has_formula || sn.find("ocean_s_coordinate") != std::string::npos ||
      sn.find("ocean_sigma") != std::string::npos ||
      sn.find("ocean_double_sigma") != std::string::npos) {
    g.unsupported = "terrain-following or dimensionless vertical coordinate " + in_quotes(v.name);
    return g;
  }

  if (axis == "x")
    g.axis = Axis::x;
  else if (axis == "y")
    g.axis = Axis::y;
  else if (axis == "z")
    g.axis = Axis::z;
  else if (axis == "t")
    g.axis = Axis::t;
  else if (sn == "longitude")
    g.axis = Axis::x;
  else if (sn == "latitude")
    g.axis = Axis::y;
  else if (sn == "depth" || sn == "height" || sn == "altitude" || sn == "depth_below_geoid")
    g.axis = Axis::z;
  else if (sn == "time")
    g.axis = Axis::t;
  else if (is_lon_unit(units))
    g.axis = Axis::x;
  else if (is_lat_unit(units))
    g.axis = Axis::y;
  else if (lower(units).find(" since ") != std::string::npos)
    g.axis = Axis::t;
  else if (positive == "up" || positive == "down")
    g.axis = Axis::z;
  else
    g.axis = axis_from_name(v.name);

  // A horizontal axis in metres is a projection, not a longitude/latitude grid.
  if ((g.axis == Axis::x || g.axis == Axis::y) && !trim(units).empty() && !is_lon_unit(units) &&
      !is_lat_unit(units) && !is_plain_degree_unit(units)) {
    g.unsupported = "projected grid: " + in_quotes(v.name) + " has units " + in_quotes(units) +
                    " (expected degrees_east/degrees_north)";
  }
  return g;
}

// ---------------------------------------------------------------------------------------------
// Layout of a velocity variable
// ---------------------------------------------------------------------------------------------

struct DimRole {
  int dimid = -1;
  std::string name;
  std::size_t len = 0;
  Axis axis = Axis::none;  ///< none: a length-1 dimension without meaning, read at index 0
  std::optional<VarMeta> coord;
};

struct VarLayout {
  VarMeta var;
  std::vector<DimRole> dims;  ///< in the variable's own dimension order

  const DimRole* role(Axis a) const {
    for (const auto& d : dims)
      if (d.axis == a) return &d;
    return nullptr;
  }
  std::string describe() const {
    std::vector<std::string> parts;
    for (const auto& d : dims) parts.push_back(d.name + "=" + std::to_string(d.len));
    return "(" + join(parts, ", ") + ")";
  }
};

std::vector<std::string> coordinates_att(const NcFile& f, const VarMeta& v) {
  return split_words(text_att_or(f, v.id, "coordinates"));
}

void check_grid_mapping(const NcFile& f, const VarMeta& v) {
  const auto mapping = text_att(f, v.id, "grid_mapping");
  if (!mapping || trim(*mapping).empty()) return;
  // CF 1.7 allows "crs: x y" forms; the first word names the mapping variable either way.
  std::string name = split_words(*mapping).front();
  if (!name.empty() && name.back() == ':') name.pop_back();
  const auto mv = find_var(f, name);
  if (!mv) f.fail(v.name + ":grid_mapping", "names " + in_quotes(name) + ", which does not exist");
  const std::string kind = lower(trim(text_att_or(f, mv->id, "grid_mapping_name")));
  if (kind == "latitude_longitude") return;
  f.fail(v.name, "unsupported layout: grid mapping " + in_quotes(name) + " is " +
                     (kind.empty() ? std::string("unnamed") : kind) +
                     " (only regular latitude_longitude grids are supported)");
}

void check_not_staggered_roms(const NcFile& f, const VarMeta& v) {
  for (int dimid : v.dims) {
    const std::string n = lower(dim_name(f, dimid));
    if (starts_with(n, "xi_") || starts_with(n, "eta_")) {
      f.fail(v.name, "unsupported layout: staggered ROMS-style grid (dimension " +
                         in_quotes(dim_name(f, dimid)) + ")");
    }
  }
}

bool is_horizontal_coordinate(const NcFile& f, const VarMeta& c) {
  const std::string sn = lower(trim(text_att_or(f, c.id, "standard_name")));
  const std::string units = text_att_or(f, c.id, "units");
  const Axis by_name = axis_from_name(c.name);
  return sn == "longitude" || sn == "latitude" || is_lon_unit(units) || is_lat_unit(units) ||
         by_name == Axis::x || by_name == Axis::y;
}

std::string dims_text(const NcFile& f, const VarMeta& v) {
  std::vector<std::string> names;
  for (int d : v.dims) names.push_back(dim_name(f, d));
  return "(" + join(names, ", ") + ")";
}

void check_not_curvilinear(const NcFile& f, const VarMeta& v) {
  auto refuse = [&](const VarMeta& c) {
    f.fail(v.name, "unsupported layout: curvilinear grid: coordinate " + in_quotes(c.name) +
                       " is " + std::to_string(c.dims.size()) + "-D " + dims_text(f, c) +
                       " (only 1-D longitude and latitude are supported)");
  };
  for (const auto& name : coordinates_att(f, v)) {
    const auto c = find_var(f, name);
    if (c && c->dims.size() >= 2 && is_horizontal_coordinate(f, *c)) refuse(*c);
  }
  // Files without a `coordinates` attribute (NEMO nav_lon(y, x), ...): any multi-dimensional
  // longitude/latitude over the velocity's own dimensions.
  const int n = var_count(f);
  for (int id = 0; id < n; ++id) {
    const VarMeta c = var_meta(f, id);
    if (c.dims.size() < 2 || c.id == v.id) continue;
    const bool over_v = std::all_of(c.dims.begin(), c.dims.end(), [&](int d) {
      return std::find(v.dims.begin(), v.dims.end(), d) != v.dims.end();
    });
    if (over_v && is_horizontal_coordinate(f, c)) refuse(c);
  }
}

VarLayout analyse_variable(const NcFile& f, const VarMeta& v) {
  if (!is_numeric(v.type)) f.fail(v.name, "is not numeric");
  if (v.dims.size() < 2) {
    f.fail(v.name, "has " + std::to_string(v.dims.size()) +
                       " dimensions; a velocity needs at least longitude and latitude");
  }
  check_grid_mapping(f, v);
  check_not_staggered_roms(f, v);
  check_not_curvilinear(f, v);

  const auto coords = coordinates_att(f, v);
  VarLayout layout;
  layout.var = v;
  for (int dimid : v.dims) {
    DimRole role;
    role.dimid = dimid;
    role.name = dim_name(f, dimid);
    role.len = dim_len(f, dimid);
    if (role.len == 0) f.fail(v.name, "dimension " + in_quotes(role.name) + " is empty");

    // The NUG coordinate variable (same name, 1-D over the dimension), else a 1-D auxiliary
    // coordinate named in the `coordinates` attribute.
    if (auto c = find_var(f, role.name)) {
      if (c->dims.size() != 1 || c->dims[0] != dimid) {
        if (c->dims.size() >= 2 && is_horizontal_coordinate(f, *c)) {
          f.fail(v.name, "unsupported layout: curvilinear grid: coordinate " + in_quotes(c->name) +
                             " is " + std::to_string(c->dims.size()) + "-D " + dims_text(f, *c));
        }
        f.fail(c->name, "has the name of dimension " + in_quotes(role.name) +
                            " but is not a 1-D variable over it " + dims_text(f, *c));
      }
      role.coord = c;
    } else {
      for (const auto& name : coords) {
        auto aux = find_var(f, name);
        if (aux && aux->dims.size() == 1 && aux->dims[0] == dimid) {
          role.coord = aux;
          break;
        }
      }
    }

    if (role.coord) {
      const AxisGuess g = classify(f, *role.coord);
      if (!g.unsupported.empty()) f.fail(v.name, "unsupported layout: " + g.unsupported);
      role.axis = g.axis;
    }
    if (role.axis == Axis::none || !role.coord) {
      if (role.len == 1) {
        role.axis = Axis::none;
      } else if (!role.coord && axis_from_name(role.name) != Axis::none) {
        f.fail(v.name, "dimension " + in_quotes(role.name) + " (length " +
                           std::to_string(role.len) + ") has no coordinate variable");
      } else {
        f.fail(v.name, "unrecognised dimension " + in_quotes(role.name) + " (length " +
                           std::to_string(role.len) +
                           "): expected longitude, latitude, depth or time");
      }
    }
    for (const auto& other : layout.dims) {
      if (other.axis != Axis::none && other.axis == role.axis) {
        f.fail(v.name, "dimensions " + in_quotes(other.name) + " and " + in_quotes(role.name) +
                           " both look like " + axis_label(role.axis));
      }
    }
    layout.dims.push_back(role);
  }
  for (Axis a : {Axis::x, Axis::y}) {
    if (!layout.role(a)) {
      f.fail(v.name, std::string("no ") + axis_label(a) + " dimension among " + dims_text(f, v));
    }
  }
  return layout;
}

// ---------------------------------------------------------------------------------------------
// Velocity variable discovery
// ---------------------------------------------------------------------------------------------

struct ComponentSearch {
  const char* what;                         ///< "eastward velocity"
  std::vector<std::string> standard_names;  ///< in priority order
  std::vector<std::string> names;           ///< in priority order
};

const ComponentSearch kEast{
    "eastward velocity",
    {"eastward_sea_water_velocity", "surface_eastward_sea_water_velocity", "sea_water_x_velocity"},
    {"water_u", "uo", "u"}};
const ComponentSearch kNorth{"northward velocity",
                             {"northward_sea_water_velocity",
                              "surface_northward_sea_water_velocity", "sea_water_y_velocity"},
                             {"water_v", "vo", "v"}};

/// The component's variable; nullopt when the file has none (`absent`, when given, says what was
/// looked for, as the error find_component throws would). Ambiguity is always an error.
std::optional<VarMeta> find_component_if_any(const NcFile& f, const std::string& override_name,
                                             const ComponentSearch& search,
                                             std::pair<std::string, std::string>* absent = nullptr) {
  if (!override_name.empty()) {
    if (auto v = find_var(f, override_name)) return *v;
    if (absent)
      *absent = {override_name,
                 std::string("variable not found (requested as the ") + search.what + ")"};
    return std::nullopt;
  }
  const int n = var_count(f);
  std::vector<VarMeta> all;
  for (int id = 0; id < n; ++id) all.push_back(var_meta(f, id));
  for (const auto& sn : search.standard_names) {
    std::vector<VarMeta> matches;
    for (const auto& v : all) {
      if (v.dims.size() >= 2 && lower(trim(text_att_or(f, v.id, "standard_name"))) == sn)
        matches.push_back(v);
    }
    if (matches.size() == 1) return matches[0];
    if (matches.size() > 1) {
      // Several variables share the standard name (e.g. total and tidal): a usual name decides.
      for (const auto& name : search.names)
        for (const auto& m : matches)
          if (m.name == name) return m;
      std::vector<std::string> names;
      for (const auto& m : matches) names.push_back(m.name);
      f.fail(search.what, "ambiguous: " + join(names, ", ") + " all have standard_name " + sn +
                              "; choose one explicitly");
    }
  }
  for (const auto& name : search.names) {
    if (auto v = find_var(f, name)) return *v;
  }
  if (absent)
    *absent = {search.what, "no variable found: searched standard_name " +
                                join(search.standard_names, ", ") + " and names " +
                                join(search.names, ", ")};
  return std::nullopt;
}

/// The velocity components one file of a series holds, and what pairs a file holding only one
/// of them with the file holding the other (docs/forecasts.md, "u and v in separate files").
struct PartInfo {
  bool has_u = true;  ///< a file holding both components (or a ROMS file) has both set
  bool has_v = true;
  std::string u_name, v_name;  ///< the variables found ("" for a missing component)
  /// For a missing component: the item and reason find_component would have thrown.
  std::pair<std::string, std::string> u_absent, v_absent;
  std::vector<double> times_s;  ///< the file's whole time axis (files holding one component)
  std::optional<double> run_time_s;
};

// ---------------------------------------------------------------------------------------------
// Packing, fill values and units of a data variable
// ---------------------------------------------------------------------------------------------

double type_default_fill(nc_type t, bool& has) {
  has = true;
  switch (t) {
    case NC_SHORT:
      return NC_FILL_SHORT;
    case NC_USHORT:
      return NC_FILL_USHORT;
    case NC_INT:
      return NC_FILL_INT;
    case NC_UINT:
      return NC_FILL_UINT;
    case NC_INT64:
      return static_cast<double>(NC_FILL_INT64);
    case NC_UINT64:
      return static_cast<double>(NC_FILL_UINT64);
    case NC_FLOAT:
      return static_cast<double>(NC_FILL_FLOAT);
    case NC_DOUBLE:
      return NC_FILL_DOUBLE;
    default:
      break;  // bytes: the NUG advises against treating the default as missing
  }
  has = false;
  return 0.0;
}

// A fill value compares equal to data only in the variable's own type.
double in_var_type(double x, nc_type t) {
  return t == NC_FLOAT ? static_cast<double>(static_cast<float>(x)) : x;
}

struct Packing {
  double scale = 1.0;
  double offset = 0.0;
  double unit_to_si = 1.0;
  std::vector<double> missing;  ///< packed values meaning "no data"
  double packed_min = -kInf;
  double packed_max = kInf;
  double unpacked_min = -kInf;
  double unpacked_max = kInf;
  /// `_Unsigned = "true"` on a signed integer variable: its bits are read as the unsigned type
  /// of the same width, and so are _FillValue, missing_value and valid_* of the variable's type.
  bool is_unsigned = false;
};

// Bits of the signed integer types that `_Unsigned` may reinterpret; 0 for every other type.
int signed_integer_bits(nc_type t) {
  switch (t) {
    case NC_BYTE:
      return 8;
    case NC_SHORT:
      return 16;
    case NC_INT:
      return 32;
    case NC_INT64:
      return 64;
    default:
      return 0;
  }
}

// A value of a signed integer type read as the unsigned type of the same width.
double as_unsigned(double x, int bits) { return x < 0.0 ? x + std::ldexp(1.0, bits) : x; }

Packing packing_for(const NcFile& f, const VarMeta& v) {
  Packing p;
  const auto units = text_att(f, v.id, "units");
  if (!units || trim(*units).empty()) {
    f.fail(v.name + ":units", "missing; velocity units must be stated (m/s, cm/s, ...)");
  }
  p.unit_to_si = velocity_unit_scale(*units);
  if (p.unit_to_si == 0.0) {
    f.fail(v.name + ":units",
           "unsupported velocity unit " + in_quotes(*units) + " (expected m/s, m s-1, cm/s, ...)");
  }
  // netCDF-C's classic convention for unsigned data in formats without unsigned types (and
  // what netCDF-Java, xarray and netCDF4-python honour): a signed byte/short/int/int64 holding
  // unsigned values. Their bits are the unsigned type's; so are those of the variable's own
  // _FillValue, missing_value and valid_* (NUG). Unsigned types need no flag; on a float or
  // double the flag is meaningless and refused rather than ignored.
  const int unsigned_bits = signed_integer_bits(v.type);
  if (const auto u = text_att(f, v.id, "_Unsigned"); u && lower(trim(*u)) == "true") {
    if (v.type == NC_FLOAT || v.type == NC_DOUBLE)
      f.fail(v.name + ":_Unsigned", "is set on a floating-point variable; it applies only to "
                                    "integer variables (byte, short, int)");
    p.is_unsigned = unsigned_bits > 0;
  }
  // An attribute in the variable's own (signed) type, read as the unsigned type when flagged.
  auto own_type_value = [&](const char* att, double x) {
    return p.is_unsigned && att_type(f, v.id, att) == v.type ? as_unsigned(x, unsigned_bits) : x;
  };
  std::optional<nc_type> packed_type;
  if (const auto s = num_att(f, v.id, "scale_factor")) {
    p.scale = (*s)[0];
    packed_type = att_type(f, v.id, "scale_factor");
    if (!std::isfinite(p.scale) || p.scale == 0.0)
      f.fail(v.name + ":scale_factor", "must be finite and non-zero (got " + fmt(p.scale) + ")");
  }
  if (const auto o = num_att(f, v.id, "add_offset")) {
    p.offset = (*o)[0];
    if (!packed_type) packed_type = att_type(f, v.id, "add_offset");
    if (!std::isfinite(p.offset))
      f.fail(v.name + ":add_offset", "must be finite (got " + fmt(p.offset) + ")");
  }
  if (const auto fill = num_att(f, v.id, "_FillValue")) {
    p.missing.push_back(own_type_value("_FillValue", in_var_type((*fill)[0], v.type)));
  } else {
    bool has = false;
    const double d = type_default_fill(v.type, has);
    // The default fill netCDF-C writes is the signed type's; its bits read unsigned.
    if (has) p.missing.push_back(p.is_unsigned ? as_unsigned(d, unsigned_bits) : d);
  }
  if (const auto mv = num_att(f, v.id, "missing_value")) {
    for (double m : *mv) p.missing.push_back(own_type_value("missing_value", in_var_type(m, v.type)));
  }
  // valid_* are in the packed type per CF; netCDF-Java's rule: an attribute of the scale_factor
  // type on a packed integer variable was written unpacked.
  auto apply_valid = [&](const char* att, double* lo, double* hi) {
    const auto values = num_att(f, v.id, att);
    if (!values) return;
    const bool unpacked =
        packed_type && att_type(f, v.id, att) == packed_type && *packed_type != v.type;
    double& min_ref = unpacked ? p.unpacked_min : p.packed_min;
    double& max_ref = unpacked ? p.unpacked_max : p.packed_max;
    if (lo && hi) {
      if (values->size() != 2) f.fail(v.name + ":" + att, "must have two values");
      min_ref = own_type_value(att, (*values)[0]);
      max_ref = own_type_value(att, (*values)[1]);
    } else if (lo) {
      min_ref = own_type_value(att, (*values)[0]);
    } else {
      max_ref = own_type_value(att, (*values)[0]);
    }
  };
  double dummy = 0.0;
  if (att_type(f, v.id, "valid_range")) {
    apply_valid("valid_range", &dummy, &dummy);
  } else {
    apply_valid("valid_min", &dummy, nullptr);
    apply_valid("valid_max", nullptr, &dummy);
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Coordinates and the selected hyperslab
// ---------------------------------------------------------------------------------------------

/// A contiguous block of file indices along one axis and where it lands in the output.
struct Run {
  std::size_t start = 0;  ///< first file index
  std::size_t count = 1;
  bool reversed = false;       ///< the file stores this block descending
  std::size_t out_offset = 0;  ///< output index of the block's first (smallest) value
};

struct AxisSelection {
  std::vector<double> values;  ///< ascending output coordinates
  std::vector<Run> runs;       ///< one run, or two for a longitude box across a global seam
};

/// Coordinate values in file order, ascending or descending.
struct FileAxis {
  std::vector<double> sorted;  ///< ascending
  bool descending = false;
  std::size_t n = 0;  ///< points in the file

  Run run_for(std::size_t m0, std::size_t m1, std::size_t out_offset) const {
    Run r;
    r.count = m1 - m0 + 1;
    r.reversed = descending;
    r.start = descending ? n - 1 - m1 : m0;
    r.out_offset = out_offset;
    return r;
  }
  AxisSelection select(std::size_t m0, std::size_t m1) const {
    AxisSelection s;
    s.values.assign(sorted.begin() + static_cast<std::ptrdiff_t>(m0),
                    sorted.begin() + static_cast<std::ptrdiff_t>(m1) + 1);
    s.runs.push_back(run_for(m0, m1, 0));
    return s;
  }
};

std::vector<double> read_coordinate_values(const NcFile& f, const VarMeta& c) {
  if (!is_numeric(c.type)) f.fail(c.name, "coordinate is not numeric");
  std::size_t n = 1;
  for (int d : c.dims) n *= dim_len(f, d);
  std::vector<double> values(n);
  if (n > 0) f.check(nc_get_var_double(f.id(), c.id, values.data()), c.name, "cannot read");
  const auto scale = num_att(f, c.id, "scale_factor");
  const auto offset = num_att(f, c.id, "add_offset");
  std::vector<double> missing;
  if (const auto fill = num_att(f, c.id, "_FillValue"))
    missing.push_back(in_var_type((*fill)[0], c.type));
  if (const auto mv = num_att(f, c.id, "missing_value"))
    for (double m : *mv) missing.push_back(in_var_type(m, c.type));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i]))
      f.fail(c.name, "coordinate value " + std::to_string(i) + " is " + fmt(values[i]));
    for (double m : missing)
      if (values[i] == m)
        f.fail(c.name, "coordinate value " + std::to_string(i) + " is the fill value " + fmt(m));
    if (scale) values[i] *= (*scale)[0];
    if (offset) values[i] += (*offset)[0];
  }
  return values;
}

/// Checks strict monotonicity and returns the ascending view.
FileAxis make_file_axis(const NcFile& f, const std::string& name, std::vector<double> v,
                        bool is_longitude) {
  FileAxis a;
  a.n = v.size();
  if (v.size() >= 2) {
    a.descending = v[1] < v[0];
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      const double step = v[i + 1] - v[i];
      if (step == 0.0) {
        f.fail(name, "repeated coordinate value " + fmt(v[i]) + " at indices " + std::to_string(i) +
                         " and " + std::to_string(i + 1));
      }
      if ((step < 0.0) != a.descending) {
        if (is_longitude && std::abs(step) > 180.0) {
          f.fail(name, "longitudes jump from " + fmt(v[i]) + " to " + fmt(v[i + 1]) + " at index " +
                           std::to_string(i) +
                           ": a grid crossing the dateline (or Greenwich) of its own convention "
                           "is not supported; longitudes must be strictly monotonic");
        }
        f.fail(name, "coordinate is not strictly monotonic: value " + std::to_string(i) + " is " +
                         fmt(v[i]) + ", value " + std::to_string(i + 1) + " is " + fmt(v[i + 1]));
      }
    }
  }
  if (a.descending) std::reverse(v.begin(), v.end());
  a.sorted = std::move(v);
  return a;
}

/// Indices [m0, m1] of the points inside [lo, hi] plus one point of margin each side; when no
/// point is inside, the two points bracketing the interval (or the nearest end point).
std::pair<std::size_t, std::size_t> select_with_margin(const std::vector<double>& s, double lo,
                                                       double hi) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  const std::ptrdiff_t first_in = std::lower_bound(s.begin(), s.end(), lo) - s.begin();
  const std::ptrdiff_t last_in = (std::upper_bound(s.begin(), s.end(), hi) - s.begin()) - 1;
  const std::ptrdiff_t m0 = std::clamp<std::ptrdiff_t>(first_in - 1, 0, n - 1);
  const std::ptrdiff_t m1 = std::clamp<std::ptrdiff_t>(last_in + 1, m0, n - 1);
  return {static_cast<std::size_t>(m0), static_cast<std::size_t>(m1)};
}

struct Selections {
  AxisSelection x, y, z, t;
};

/// A longitude axis across the seam of its own convention (350, 352, .., 358, 0, 2, .., 10 in a
/// 0..360 file; 170, .., 180, -178, .., -170 in a -180..180 file) unwrapped by a whole turn after
/// the seam (350 .. 370; 170 .. 190), in file order. One crossing only, and strictly monotonic
/// once unwrapped; anything else is an error naming the variable. A step of more than 180
/// degrees is the seam: no grid is that coarse.
void unwrap_seam(const NcFile& f, const std::string& name, std::vector<double>& v) {
  std::optional<std::size_t> seam;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    if (!(std::abs(v[i + 1] - v[i]) > 180.0)) continue;
    if (seam) {
      f.fail(name, "longitudes jump by more than 180 degrees twice, from " + fmt(v[*seam]) +
                       " to " + fmt(v[*seam + 1]) + " at index " + std::to_string(*seam) +
                       " and from " + fmt(v[i]) + " to " + fmt(v[i + 1]) + " at index " +
                       std::to_string(i) +
                       ": a longitude axis may cross the seam of its convention once");
    }
    seam = i;
  }
  if (!seam) return;
  const double from = v[*seam], to = v[*seam + 1];
  const double turn = to < from ? 360.0 : -360.0;
  for (std::size_t k = *seam + 1; k < v.size(); ++k) v[k] += turn;
  const bool descending = v[1] < v[0];
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const double step = v[i + 1] - v[i];
    if (step != 0.0 && (step < 0.0) == descending) continue;
    f.fail(name, "longitudes cross the seam from " + fmt(from) + " to " + fmt(to) + " at index " +
                     std::to_string(*seam) +
                     " but are not strictly monotonic once unwrapped (a whole turn added after "
                     "the seam): value " + std::to_string(i) + " is " + fmt(v[i]) + ", value " +
                     std::to_string(i + 1) + " is " + fmt(v[i + 1]));
  }
}

AxisSelection select_longitude(const NcFile& f, const std::string& name, std::vector<double> raw,
                               const ForecastReadOptions& o) {
  unwrap_seam(f, name, raw);
  FileAxis a = make_file_axis(f, name, std::move(raw), true);
  std::vector<double>& s = a.sorted;
  // A repeated seam column (-180 and 180, or 0 and 360) would make the grid span 360 degrees.
  std::size_t n = s.size();
  if (n >= 2 && std::abs(s[n - 1] - s[0] - 360.0) < 1e-6) --n;
  if (s[n - 1] - s[0] >= 360.0) {
    f.fail(name, "longitudes span " + fmt(s[n - 1] - s[0]) + " degrees (more than 360)");
  }
  // Degrees east lie within a few turns of 0. Beyond that the shift below would never end
  // (1e300 + 360 == 1e300: a fuzzing finding, docs/hardening.md); such values are no longitudes.
  constexpr double kMaxLongitude_deg = 1080.0;
  if (!(std::abs(s[0]) <= kMaxLongitude_deg && std::abs(s[n - 1]) <= kMaxLongitude_deg)) {
    f.fail(name, "longitudes " + fmt(s[0]) + ".." + fmt(s[n - 1]) +
                     " are not degrees east (beyond +-" + fmt(kMaxLongitude_deg) +
                     "; check units, scale_factor and add_offset)");
  }
  // Bring the file's range into [-180, 360) without changing its convention when it already is.
  double shift = 0.0;
  while (s[0] + shift < -180.0) shift += 360.0;
  while (s[n - 1] + shift >= 360.0) shift -= 360.0;
  if (s[0] + shift < -180.0) {
    f.fail(name, "longitudes " + fmt(s[0]) + ".." + fmt(s[n - 1]) +
                     " cannot be expressed within [-180, 360)");
  }
  for (double& x : s) x += shift;

  // Which sorted indices to keep: the whole axis unless a box is asked for.
  // run_for maps sorted indices to file indices with the file's full length, so a dropped
  // seam column (the last sorted value) is simply never read.
  auto whole = [&]() { return a.select(0, n - 1); };
  if (!o.lon_min_deg) return whole();

  const double west = *o.lon_min_deg;
  double width = *o.lon_max_deg - west;
  while (width < 0.0) width += 360.0;
  if (width >= 360.0) return whole();

  const double mean_step = n >= 2 ? (s[n - 1] - s[0]) / static_cast<double>(n - 1) : 360.0;
  const bool global = n >= 3 && (s[0] + 360.0 - s[n - 1]) <= 1.5 * mean_step;
  std::vector<double> kept(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n));

  if (!global) {
    // Shift the box by whole turns to where it overlaps the file most.
    double best_overlap = -kInf;
    double best_west = west;
    for (int k = -2; k <= 2; ++k) {
      const double w = west + 360.0 * k;
      const double overlap = std::min(w + width, kept.back()) - std::max(w, kept.front());
      if (overlap > best_overlap) {
        best_overlap = overlap;
        best_west = w;
      }
    }
    if (best_overlap < 0.0) {
      f.fail(name, "longitude box " + fmt(west) + ".." + fmt(*o.lon_max_deg) +
                       " does not overlap the file's longitudes " + fmt(kept.front()) + ".." +
                       fmt(kept.back()));
    }
    const auto [m0, m1] = select_with_margin(kept, best_west, best_west + width);
    return a.select(m0, m1);
  }

  // Global axis: index the longitudes periodically, k -> kept[k mod n] + 360 floor(k / n).
  const auto nn = static_cast<std::ptrdiff_t>(n);
  auto ext = [&](std::ptrdiff_t k) {
    const std::ptrdiff_t q = k >= 0 ? k / nn : -((-k + nn - 1) / nn);
    return kept[static_cast<std::size_t>(k - q * nn)] + 360.0 * static_cast<double>(q);
  };
  double w = kept.front() + std::fmod(west - kept.front(), 360.0);
  if (w < kept.front()) w += 360.0;
  const double e = w + width;
  std::ptrdiff_t lo = 0;
  while (ext(lo) < w) ++lo;
  std::ptrdiff_t hi = lo - 1;
  while (hi + 1 < 2 * nn && ext(hi + 1) <= e) ++hi;
  lo -= 1;
  hi += 1;
  if (hi - lo + 1 >= nn) return whole();

  AxisSelection sel;
  for (std::ptrdiff_t k = lo; k <= hi; ++k) sel.values.push_back(ext(k));
  double out_shift = 0.0;
  if (sel.values.back() >= 360.0) out_shift = -360.0;
  if (sel.values.front() + out_shift < -180.0) out_shift += 360.0;
  for (double& x : sel.values) x += out_shift;
  // A box wider than 180 degrees across both seams fits no single convention: read everything.
  if (sel.values.front() < -180.0 || sel.values.back() >= 360.0) return whole();
  // Split the periodic range at the seam into runs of file indices.
  std::ptrdiff_t k = lo;
  while (k <= hi) {
    const std::ptrdiff_t q = k >= 0 ? k / nn : -((-k + nn - 1) / nn);
    const std::ptrdiff_t block_end = std::min(hi, (q + 1) * nn - 1);
    const auto m0 = static_cast<std::size_t>(k - q * nn);
    const auto m1 = static_cast<std::size_t>(block_end - q * nn);
    sel.runs.push_back(a.run_for(m0, m1, static_cast<std::size_t>(k - lo)));
    k = block_end + 1;
  }
  return sel;
}

AxisSelection select_latitude(const NcFile& f, const std::string& name, std::vector<double> raw,
                              const ForecastReadOptions& o) {
  for (double y : raw) {
    if (y < -90.0 || y > 90.0) f.fail(name, "latitude " + fmt(y) + " outside [-90, 90]");
  }
  const FileAxis a = make_file_axis(f, name, std::move(raw), false);
  if (!o.lat_min_deg) return a.select(0, a.n - 1);
  if (*o.lat_max_deg < a.sorted.front() || *o.lat_min_deg > a.sorted.back()) {
    f.fail(name, "latitude box " + fmt(*o.lat_min_deg) + ".." + fmt(*o.lat_max_deg) +
                     " does not overlap the file's latitudes " + fmt(a.sorted.front()) + ".." +
                     fmt(a.sorted.back()));
  }
  const auto [m0, m1] = select_with_margin(a.sorted, *o.lat_min_deg, *o.lat_max_deg);
  return a.select(m0, m1);
}

/// Depth in metres positive down from a vertical coordinate, whatever its sign convention.
std::vector<double> depth_values(const NcFile& f, const VarMeta& c, std::vector<double> raw) {
  const auto units = text_att(f, c.id, "units");
  if (!units || trim(*units).empty())
    f.fail(c.name + ":units", "missing; depth units must be stated (m)");
  const double to_m = length_unit_scale(*units);
  if (to_m == 0.0)
    f.fail(c.name + ":units", "unsupported depth unit " + in_quotes(*units) + " (expected m)");
  const std::string positive = lower(trim(text_att_or(f, c.id, "positive")));
  const std::string sn = lower(trim(text_att_or(f, c.id, "standard_name")));
  bool up = false;
  if (positive == "up")
    up = true;
  else if (positive == "down")
    up = false;
  else if (!positive.empty())
    f.fail(c.name + ":positive", "must be 'up' or 'down' (got " + in_quotes(positive) + ")");
  else if (sn == "height" || sn == "altitude")
    up = true;
  else if (sn != "depth" &&
           std::all_of(raw.begin(), raw.end(), [](double z) { return z <= 0.0; }) &&
           std::any_of(raw.begin(), raw.end(), [](double z) { return z < 0.0; }))
    f.fail(c.name,
           "negative vertical coordinates without a 'positive' attribute: direction "
           "is ambiguous");
  for (double& z : raw) z = (up ? -z : z) * to_m;
  return raw;
}

AxisSelection select_depth(const NcFile& f, const VarMeta& c, std::vector<double> raw,
                           const ForecastReadOptions& o) {
  const FileAxis a = make_file_axis(f, c.name, depth_values(f, c, std::move(raw)), false);
  if (!o.depth_max_m) return a.select(0, a.n - 1);
  const auto& s = a.sorted;
  const std::ptrdiff_t last_in =
      (std::upper_bound(s.begin(), s.end(), *o.depth_max_m) - s.begin()) - 1;
  const auto m1 = static_cast<std::size_t>(
      std::clamp<std::ptrdiff_t>(last_in + 1, 0, static_cast<std::ptrdiff_t>(a.n) - 1));
  return a.select(0, m1);
}

std::vector<double> time_values(const NcFile& f, const VarMeta& c, std::vector<double> raw) {
  const auto units = text_att(f, c.id, "units");
  if (!units || trim(*units).empty())
    f.fail(c.name + ":units", "missing; time units must be '<unit> since <reference>'");
  const std::string calendar = text_att_or(f, c.id, "calendar");
  std::pair<double, double> parsed;
  try {
    parse_calendar(calendar);
  } catch (const std::invalid_argument& e) {
    f.fail(c.name + ":calendar", e.what());
  }
  try {
    parsed = parse_cf_time_units(*units, calendar);
  } catch (const std::invalid_argument& e) {
    f.fail(c.name + ":units", e.what());
  }
  for (double& t : raw) t = parsed.second + t * parsed.first;
  return raw;
}

AxisSelection select_time(const NcFile& f, const VarMeta& c, std::vector<double> raw,
                          const ForecastReadOptions& o) {
  const FileAxis a = make_file_axis(f, c.name, time_values(f, c, std::move(raw)), false);
  if (!o.time_min_s && !o.time_max_s) return a.select(0, a.n - 1);
  const auto [m0, m1] =
      select_with_margin(a.sorted, o.time_min_s.value_or(-kInf), o.time_max_s.value_or(kInf));
  return a.select(m0, m1);
}

/// A scalar coordinate (0-D variable) for an axis the velocity has no dimension for.
std::optional<VarMeta> scalar_coordinate(const NcFile& f, const VarMeta& v, Axis axis) {
  std::vector<VarMeta> candidates;
  for (const auto& name : coordinates_att(f, v))
    if (auto c = find_var(f, name); c && c->dims.empty()) candidates.push_back(*c);
  const int n = var_count(f);
  for (int id = 0; id < n; ++id) {
    VarMeta c = var_meta(f, id);
    if (c.dims.empty()) candidates.push_back(c);
  }
  for (const auto& c : candidates) {
    const AxisGuess g = classify(f, c);
    if (g.unsupported.empty() && g.axis == axis && is_numeric(c.type)) return c;
  }
  return std::nullopt;
}

AxisSelection single(double value) {
  AxisSelection s;
  s.values = {value};
  s.runs = {Run{}};
  return s;
}

Selections build_selections(const NcFile& f, const VarLayout& u, const ForecastReadOptions& o) {
  Selections sel;
  const DimRole* x = u.role(Axis::x);
  const DimRole* y = u.role(Axis::y);
  sel.x = select_longitude(f, x->coord->name, read_coordinate_values(f, *x->coord), o);
  sel.y = select_latitude(f, y->coord->name, read_coordinate_values(f, *y->coord), o);
  if (const DimRole* z = u.role(Axis::z)) {
    sel.z = select_depth(f, *z->coord, read_coordinate_values(f, *z->coord), o);
  } else if (auto c = scalar_coordinate(f, u.var, Axis::z)) {
    sel.z = single(depth_values(f, *c, read_coordinate_values(f, *c)).at(0));
  } else {
    sel.z = single(0.0);
  }
  if (const DimRole* t = u.role(Axis::t)) {
    sel.t = select_time(f, *t->coord, read_coordinate_values(f, *t->coord), o);
  } else if (auto c = scalar_coordinate(f, u.var, Axis::t)) {
    sel.t = single(time_values(f, *c, read_coordinate_values(f, *c)).at(0));
  } else {
    sel.t = single(0.0);  // steady field; documented: the time is nominal
  }
  return sel;
}

/// The whole time axis of the file's velocity `lay` (unix seconds, file order): its time
/// coordinate, a scalar time coordinate, or {0} for a steady field.
std::vector<double> file_times(const NcFile& f, const VarLayout& lay) {
  if (const DimRole* r = lay.role(Axis::t))
    return time_values(f, *r->coord, read_coordinate_values(f, *r->coord));
  if (auto c = scalar_coordinate(f, lay.var, Axis::t))
    return time_values(f, *c, read_coordinate_values(f, *c));
  return {0.0};
}

/// u and v (or a velocity and its error) must lie on the same grid.
void check_same_grid(const NcFile& f, const VarLayout& a, const VarLayout& b, bool error_var) {
  bool same_axes = true;
  for (Axis axis : {Axis::x, Axis::y, Axis::z, Axis::t}) {
    const DimRole* ra = a.role(axis);
    const DimRole* rb = b.role(axis);
    if ((ra == nullptr) != (rb == nullptr)) same_axes = false;
  }
  if (!same_axes) {
    f.fail(b.var.name, "shape mismatch: " + in_quotes(a.var.name) + " has dimensions " +
                           a.describe() + " but " + in_quotes(b.var.name) + " has " + b.describe());
  }
  for (Axis axis : {Axis::x, Axis::y, Axis::z, Axis::t}) {
    const DimRole* ra = a.role(axis);
    const DimRole* rb = b.role(axis);
    if (!ra || ra->dimid == rb->dimid) continue;
    const bool same_values = ra->len == rb->len && read_coordinate_values(f, *ra->coord) ==
                                                       read_coordinate_values(f, *rb->coord);
    if (same_values) continue;
    if (error_var) {
      f.fail(b.var.name, "is not on the grid of " + in_quotes(a.var.name) + ": " +
                             axis_label(axis) + " dimension " + in_quotes(rb->name) + " vs " +
                             in_quotes(ra->name));
    }
    f.fail(b.var.name, std::string("unsupported layout: staggered grid: ") + in_quotes(a.var.name) +
                           " uses " + axis_label(axis) + " dimension " + in_quotes(ra->name) +
                           " (length " + std::to_string(ra->len) + ") and " +
                           in_quotes(b.var.name) + " uses " + in_quotes(rb->name) + " (length " +
                           std::to_string(rb->len) + ")");
  }
}

// ---------------------------------------------------------------------------------------------
// Reading data: chunk-aligned blocks of time slices in the file's own type
// ---------------------------------------------------------------------------------------------

// Memory for one block of packed values (per variable, besides the float output). A block is
// one row of the file's time chunks whenever it fits, so every chunk is read
// and decompressed once: slice-by-slice reads of a file chunked 240 times deep decompressed
// each chunk 240 times (issue 11).
constexpr std::size_t kBlockBudgetBytes = std::size_t{32} << 20;
// Largest chunk cache the reader asks for when a chunk row does not fit one block.
constexpr std::size_t kChunkCacheCapBytes = std::size_t{256} << 20;

/// The CF rules of one variable, applied per value by `unpack_row` (docs/forecasts.md).
struct Unpacker {
  static constexpr std::size_t kFastMissing = 4;
  double scale = 1.0, offset = 0.0, unit_to_si = 1.0;
  double packed_min = -kInf, packed_max = kInf;
  double unpacked_min = -kInf, unpacked_max = kInf;
  double missing[kFastMissing];  ///< padded with NaN, which equals nothing
  std::vector<double> more_missing;
  bool is_error = false;

  explicit Unpacker(const Packing& p, bool error)
      : scale(p.scale),
        offset(p.offset),
        unit_to_si(p.unit_to_si),
        packed_min(p.packed_min),
        packed_max(p.packed_max),
        unpacked_min(p.unpacked_min),
        unpacked_max(p.unpacked_max),
        is_error(error) {
    for (std::size_t i = 0; i < kFastMissing; ++i)
      missing[i] = i < p.missing.size() ? p.missing[i] : std::numeric_limits<double>::quiet_NaN();
    if (p.missing.size() > kFastMissing)
      more_missing.assign(p.missing.begin() + kFastMissing, p.missing.end());
  }
};

// The per-value rules, in the order docs/forecasts.md gives, as branch-free arithmetic so that
// contiguous rows vectorise. Bit for bit what the slice-by-slice reader computed: the packed
// value exactly as a double, `p * scale + offset` then `* unit` in double (this file is built
// with -ffp-contract=off), one rounding to float; a missing value is the float quiet NaN.
// A kept value that is implausible (or a negative error) is written as +inf, which no kept
// value can be; returns true when the row holds one, and the caller finds it and reports it.
// (Selects in double and a marker instead of a flag: GCC vectorises neither a bool reduction
// nor a float select under a double mask at SSE2.)
template <class T>
void unpack_values(const T* __restrict in, std::ptrdiff_t stride, std::size_t n,
                   float* __restrict out, const Unpacker& k) {
  const double scale = k.scale, offset = k.offset, unit = k.unit_to_si;
  const double pmin = k.packed_min, pmax = k.packed_max;
  const double umin = k.unpacked_min, umax = k.unpacked_max;
  const double m0 = k.missing[0], m1 = k.missing[1], m2 = k.missing[2], m3 = k.missing[3];
  // Plausible: |value| <= 20 m/s; an error standard deviation must also be >= 0.
  const double lowest = k.is_error ? 0.0 : -kMaxPlausibleSpeedMps;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double marker = kInf;
  // Bitwise | (not ||): no control flow in the loop.
  auto one = [&](double raw) {
    const bool packed_bad = !(raw >= pmin) | !(raw <= pmax) | (raw == m0) | (raw == m1) |
                            (raw == m2) | (raw == m3);
    const double unpacked = raw * scale + offset;
    const bool missing = packed_bad | (unpacked < umin) | (unpacked > umax);
    const double value = unpacked * unit;
    const bool bad = !(value <= kMaxPlausibleSpeedMps) | !(value >= lowest);
    const double kept = bad ? marker : value;
    return static_cast<float>(missing ? nan : kept);
  };
  if (stride == 1) {
    for (std::size_t i = 0; i < n; ++i) out[i] = one(static_cast<double>(in[i]));
  } else {
    for (std::size_t i = 0; i < n; ++i)
      out[i] = one(static_cast<double>(in[static_cast<std::ptrdiff_t>(i) * stride]));
  }
}

/// Whether a row holds the implausible-value marker (+inf): its bits compared as integers, an
/// or-reduction that vectorises (std::find, which stops at the first, does not).
inline bool has_marker(const float* out, std::size_t n) {
  constexpr std::uint32_t kInfBits = 0x7f800000u;
  std::uint32_t any = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, out + i, sizeof bits);
    any |= static_cast<std::uint32_t>(bits == kInfBits);
  }
  return any != 0;
}

/// Every value of a packed type of at most 16 bits, unpacked once (by unpack_row itself, so bit
/// for bit what unpacking each value gives): a large read then costs one look-up per value
/// instead of the double-precision rules (at SSE2, 2 values per vector, about 4 ns a value).
struct UnpackTable {
  std::vector<float> values;  ///< indexed by the packed value's bits (as the unsigned type)
  bool has_marker = false;    ///< some value is implausible (+inf in `values`)
};

template <class T>
constexpr bool kTableType = std::is_integral_v<T> && sizeof(T) <= 2;

template <class T>
bool unpack_row(const T* in, std::ptrdiff_t stride, std::size_t n, float* out, const Unpacker& k,
                const UnpackTable* table = nullptr) {
  if constexpr (kTableType<T>) {
    if (table) {
      using U = std::make_unsigned_t<T>;
      const float* t = table->values.data();
      for (std::size_t i = 0; i < n; ++i)
        out[i] = t[static_cast<U>(in[static_cast<std::ptrdiff_t>(i) * stride])];
      return table->has_marker && has_marker(out, n);
    }
  }
  unpack_values(in, stride, n, out, k);
  if (!k.more_missing.empty()) {  // more than four missing values: rare, so not vectorised
    for (std::size_t i = 0; i < n; ++i) {
      const double raw = static_cast<double>(in[static_cast<std::ptrdiff_t>(i) * stride]);
      if (std::find(k.more_missing.begin(), k.more_missing.end(), raw) != k.more_missing.end())
        out[i] = kNaNf;
    }
  }
  return has_marker(out, n);
}

// The first implausible kept value of a row whose unpack_row returned true, in row order (the
// order of the error the slice-by-slice reader reported); npos when the extra missing values
// removed it.
template <class T>
std::size_t first_implausible(const T* in, std::ptrdiff_t stride, std::size_t n, const Unpacker& k,
                              double& value_out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double raw = static_cast<double>(in[static_cast<std::ptrdiff_t>(i) * stride]);
    if (std::isnan(raw) || raw < k.packed_min || raw > k.packed_max) continue;
    if (std::find(std::begin(k.missing), std::end(k.missing), raw) != std::end(k.missing)) continue;
    if (std::find(k.more_missing.begin(), k.more_missing.end(), raw) != k.more_missing.end())
      continue;
    const double unpacked = raw * k.scale + k.offset;
    if (unpacked < k.unpacked_min || unpacked > k.unpacked_max) continue;
    const double value = unpacked * k.unit_to_si;
    if (!(std::abs(value) <= kMaxPlausibleSpeedMps) || (k.is_error && value < 0.0)) {
      value_out = value;
      return i;
    }
  }
  return static_cast<std::size_t>(-1);
}

/// The table of `T` when the read is large enough to pay for it (four reads of every value).
template <class T>
std::optional<UnpackTable> unpack_table(const Unpacker& k, std::size_t values_read) {
  if constexpr (kTableType<T>) {
    using U = std::make_unsigned_t<T>;
    constexpr std::size_t kSize = std::size_t{1} << (8 * sizeof(T));
    if (values_read < 4 * kSize) return std::nullopt;
    std::vector<T> all(kSize);
    for (std::size_t i = 0; i < kSize; ++i) all[i] = static_cast<T>(static_cast<U>(i));
    UnpackTable t;
    t.values.resize(kSize);
    t.has_marker = unpack_row(all.data(), 1, kSize, t.values.data(), k);
    return t;
  } else {
    (void)k;
    (void)values_read;
    return std::nullopt;
  }
}

std::size_t next_prime(std::size_t n) {
  auto prime = [](std::size_t x) {
    if (x < 2) return false;
    for (std::size_t d = 2; d * d <= x; ++d)
      if (x % d == 0) return false;
    return true;
  };
  while (!prime(n)) ++n;
  return n;
}

/// The hyperslab of one x run over file times [t0, t0 + nt) and where each axis lies in it.
struct Slab {
  std::vector<std::size_t> start, count;
  std::size_t sx = 0, sy = 0, sz = 0, st = 0;  ///< strides in the slab buffer, elements
  std::size_t elems = 1;
};

Slab slab_for(const VarLayout& lay, const Run& xrun, const Run& yrun, const Run& zrun,
              std::size_t t0, std::size_t nt) {
  const std::size_t ndims = lay.dims.size();
  Slab s;
  s.start.assign(ndims, 0);
  s.count.assign(ndims, 1);
  for (std::size_t d = 0; d < ndims; ++d) {
    switch (lay.dims[d].axis) {
      case Axis::x:
        s.start[d] = xrun.start;
        s.count[d] = xrun.count;
        break;
      case Axis::y:
        s.start[d] = yrun.start;
        s.count[d] = yrun.count;
        break;
      case Axis::z:
        s.start[d] = zrun.start;
        s.count[d] = zrun.count;
        break;
      case Axis::t:
        s.start[d] = t0;
        s.count[d] = nt;
        break;
      case Axis::none:
        break;
    }
  }
  for (std::size_t d = ndims; d-- > 0;) {
    switch (lay.dims[d].axis) {
      case Axis::x:
        s.sx = s.elems;
        break;
      case Axis::y:
        s.sy = s.elems;
        break;
      case Axis::z:
        s.sz = s.elems;
        break;
      case Axis::t:
        s.st = s.elems;
        break;
      default:
        break;
    }
    s.elems *= s.count[d];
  }
  return s;
}

/// The first touch of fresh memory (a page fault per 4 KiB page) is most of the cost of a
/// whole-file read, so, as numpy does for large arrays, the grid and the blocks of packed values
/// ask for transparent huge pages before they are first written (a hint: refused or
/// unsupported, nothing changes but the speed).
void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t b = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t e = (begin + bytes) & ~(kHuge - 1);
  if (e > b) (void)madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/// An empty `out` with room for `n` floats, which read_typed appends: the grid is written once,
/// not filled with NaN first.
void reserve_grid(std::vector<float>& out, std::size_t n) {
  std::vector<float>().swap(out);
  out.reserve(n);
  advise_huge_pages(out.data(), n * sizeof(float));
}

/// A block of packed values for nc_get_vara to fill: not zeroed first (netCDF-C writes every
/// value it returns), and on huge pages when large.
template <class T>
class PackedBlock {
 public:
  T* data(std::size_t n) {
    if (n > capacity_) {
      values_.reset();
      values_.reset(new T[n]);
      capacity_ = n;
      advise_huge_pages(values_.get(), n * sizeof(T));
    }
    return values_.get();
  }
  const T* data() const { return values_.get(); }

 private:
  std::unique_ptr<T[]> values_;
  std::size_t capacity_ = 0;
};

/// Reads `lay` in the storage type T (the file's type, or its unsigned twin for `_Unsigned`).
template <class T>
void read_typed(const NcFile& f, const VarLayout& lay, const Selections& sel, const Unpacker& k,
                std::size_t block_bytes, std::vector<float>& out) {
  const std::size_t nx = sel.x.values.size();
  const std::size_t ny = sel.y.values.size();
  const std::size_t nz = sel.z.values.size();
  const Run& zrun = sel.z.runs.front();
  const Run& yrun = sel.y.runs.front();
  const Run& trun = sel.t.runs.front();
  const std::size_t ndims = lay.dims.size();

  // The file's chunks along time (1 for contiguous and classic storage).
  std::size_t tdim = ndims;
  for (std::size_t d = 0; d < ndims; ++d)
    if (lay.dims[d].axis == Axis::t) tdim = d;
  int storage = NC_CONTIGUOUS;
  std::vector<std::size_t> chunk(ndims, 1);
  if (nc_inq_var_chunking(f.id(), lay.var.id, &storage, chunk.data()) != NC_NOERR)
    storage = NC_CONTIGUOUS;
  const bool chunked = storage == NC_CHUNKED;
  const std::size_t chunk_t = chunked && tdim < ndims ? std::max<std::size_t>(chunk[tdim], 1) : 1;

  const std::size_t slice_bytes = nx * ny * nz * sizeof(T);
  const std::size_t budget_slices = std::max<std::size_t>(1, block_bytes / slice_bytes);
  // Block length in slices. Blocks end on chunk-row boundaries (file time indices).
  // One chunk row per block (one slice for contiguous storage): the smallest block that
  // decompresses each chunk once keeps memory low and the buffer warm in the CPU caches.
  const bool whole_rows = chunk_t <= budget_slices;
  std::size_t block = chunk_t;
  if (!whole_rows) {
    // A chunk row does not fit: split each row into equal blocks and keep the row's chunks in
    // the cache while its blocks are read, so each is still decompressed once.
    const std::size_t parts = (chunk_t + budget_slices - 1) / budget_slices;
    block = (chunk_t + parts - 1) / parts;
  }
  const bool revisits = chunked && (chunk_t > block || sel.x.runs.size() > 1);
  if (revisits) {
    std::size_t chunk_bytes = sizeof(T), nchunks = 1;
    for (std::size_t d = 0; d < ndims; ++d) {
      const std::size_t c = std::max<std::size_t>(chunk[d], 1);
      chunk_bytes *= c;
      if (d == tdim) continue;
      std::size_t across = 0;
      const auto add_range = [&](std::size_t s0, std::size_t n) {
        across += (s0 + n - 1) / c - s0 / c + 1;
      };
      switch (lay.dims[d].axis) {
        case Axis::x:
          for (const Run& r : sel.x.runs) add_range(r.start, r.count);
          break;
        case Axis::y:
          add_range(yrun.start, yrun.count);
          break;
        case Axis::z:
          add_range(zrun.start, zrun.count);
          break;
        default:
          across = 1;
          break;
      }
      nchunks *= across;
    }
    const std::size_t want = std::min(kChunkCacheCapBytes, nchunks * chunk_bytes + chunk_bytes);
    // A failure only costs speed, never correctness.
    (void)nc_set_var_chunk_cache(f.id(), lay.var.id, want, next_prime(std::max<std::size_t>(1009, 10 * nchunks)),
                                 0.75f);
  }

  // Blocks of file time indices, visited in output time order.
  const std::size_t f0 = trun.start, f1 = trun.start + trun.count;
  std::vector<std::pair<std::size_t, std::size_t>> blocks;
  for (std::size_t b = f0; b < f1;) {
    const std::size_t row_start = b / chunk_t * chunk_t;
    const std::size_t e = whole_rows ? std::min(f1, row_start + block)
                                     : std::min({f1, row_start + chunk_t, b + block});
    blocks.emplace_back(b, e);
    b = e;
  }
  if (trun.reversed) std::reverse(blocks.begin(), blocks.end());

  // Rows are appended in output order (time, depth, latitude, then the x runs by output
  // offset, which tile the row), so every value of the grid is written once.
  std::vector<std::size_t> run_order(sel.x.runs.size());
  std::iota(run_order.begin(), run_order.end(), std::size_t{0});
  std::sort(run_order.begin(), run_order.end(), [&](std::size_t a, std::size_t b) {
    return sel.x.runs[a].out_offset < sel.x.runs[b].out_offset;
  });
  std::size_t tiled = 0;
  for (std::size_t r : run_order) {
    if (sel.x.runs[r].out_offset != tiled) break;
    tiled += sel.x.runs[r].count;
  }
  if (tiled != nx)
    f.fail(lay.var.name, "internal error: the longitude runs do not tile the selected row");
  const std::size_t slice_values = nx * ny * nz;
  const std::optional<UnpackTable> table = unpack_table<T>(k, slice_values * sel.t.values.size());
  const UnpackTable* tab = table ? &*table : nullptr;

  std::vector<PackedBlock<T>> buffers(sel.x.runs.size());
  std::vector<Slab> slabs(sel.x.runs.size());
  for (const auto& block : blocks) {
    const std::size_t b0 = block.first, b1 = block.second;  // (not a structured binding: lambdas below use them, which C++17 forbids)
    for (std::size_t r = 0; r < sel.x.runs.size(); ++r) {
      slabs[r] = slab_for(lay, sel.x.runs[r], yrun, zrun, b0, b1 - b0);
      f.check(nc_get_vara(f.id(), lay.var.id, slabs[r].start.data(), slabs[r].count.data(),
                          buffers[r].data(slabs[r].elems)),
              lay.var.name,
              "cannot read data (time indices " + std::to_string(b0) + ".." +
                  std::to_string(b1 - 1) + ")");
    }
    for (std::size_t i = 0; i < b1 - b0; ++i) {
      const std::size_t ft = trun.reversed ? b1 - 1 - i : b0 + i;
      const std::size_t ot = trun.reversed ? f1 - 1 - ft : ft - f0;
      if (out.size() != ot * slice_values)
        f.fail(lay.var.name, "internal error: time slices out of order");
      // A row, and where each run's values start in the slab buffer.
      auto row_in = [&](std::size_t r, std::size_t oz, std::size_t oy, std::ptrdiff_t& stride) {
        const Run& xrun = sel.x.runs[r];
        const Slab& sl = slabs[r];
        const std::size_t bz = zrun.reversed ? nz - 1 - oz : oz;
        const std::size_t by = yrun.reversed ? ny - 1 - oy : oy;
        const T* in = buffers[r].data() + (ft - b0) * sl.st + bz * sl.sz + by * sl.sy;
        stride = static_cast<std::ptrdiff_t>(sl.sx);
        if (xrun.reversed) {
          in += (xrun.count - 1) * sl.sx;
          stride = -stride;
        }
        return in;
      };
      bool implausible = false;
      for (std::size_t oz = 0; oz < nz; ++oz) {
        for (std::size_t oy = 0; oy < ny; ++oy) {
          const std::size_t at = out.size();
          out.resize(at + nx);  // within the reserved capacity; the row is still in cache
          for (std::size_t r : run_order) {
            std::ptrdiff_t stride = 0;
            const T* in = row_in(r, oz, oy, stride);
            const Run& xrun = sel.x.runs[r];
            implausible |= unpack_row(in, stride, xrun.count, &out[at + xrun.out_offset], k, tab);
          }
        }
      }
      if (!implausible) continue;
      // The first implausible value in the order the slice-by-slice reader met it (run, depth,
      // latitude, longitude).
      for (std::size_t r = 0; r < sel.x.runs.size(); ++r) {
        const Run& xrun = sel.x.runs[r];
        for (std::size_t oz = 0; oz < nz; ++oz) {
          for (std::size_t oy = 0; oy < ny; ++oy) {
            std::ptrdiff_t stride = 0;
            const T* in = row_in(r, oz, oy, stride);
            double value = 0.0;
            const std::size_t ox = first_implausible(in, stride, xrun.count, k, value);
            if (ox == static_cast<std::size_t>(-1)) continue;
            f.fail(lay.var.name,
                   std::string(k.is_error && value < 0.0 ? "negative error standard deviation "
                                                         : "implausible velocity ") +
                       fmt(value) + " m/s at lon " + fmt(sel.x.values[xrun.out_offset + ox]) +
                       ", lat " + fmt(sel.y.values[oy]) + ", depth " + fmt(sel.z.values[oz]) +
                       " m, time " + fmt(sel.t.values[ot]) +
                       " s (an undeclared fill value or wrong units?)");
          }
        }
      }
    }
  }
  if (out.size() != slice_values * sel.t.values.size())
    f.fail(lay.var.name, "internal error: the read left part of the grid unwritten");
}

void read_variable(const NcFile& f, const VarLayout& lay, const Selections& sel, bool is_error,
                   std::size_t block_bytes, std::vector<float>& out) {
  const Packing p = packing_for(f, lay.var);
  const std::size_t nx = sel.x.values.size();
  const std::size_t ny = sel.y.values.size();
  const std::size_t nz = sel.z.values.size();
  const std::size_t nt = sel.t.values.size();
  reserve_grid(out, nt * nz * ny * nx);
  const Unpacker k(p, is_error);
  const bool u = p.is_unsigned;
  const std::size_t bb = block_bytes > 0 ? block_bytes : kBlockBudgetBytes;
  switch (lay.var.type) {
    case NC_BYTE:
      return u ? read_typed<std::uint8_t>(f, lay, sel, k, bb, out)
               : read_typed<std::int8_t>(f, lay, sel, k, bb, out);
    case NC_UBYTE:
      return read_typed<std::uint8_t>(f, lay, sel, k, bb, out);
    case NC_SHORT:
      return u ? read_typed<std::uint16_t>(f, lay, sel, k, bb, out)
               : read_typed<std::int16_t>(f, lay, sel, k, bb, out);
    case NC_USHORT:
      return read_typed<std::uint16_t>(f, lay, sel, k, bb, out);
    case NC_INT:
      return u ? read_typed<std::uint32_t>(f, lay, sel, k, bb, out)
               : read_typed<std::int32_t>(f, lay, sel, k, bb, out);
    case NC_UINT:
      return read_typed<std::uint32_t>(f, lay, sel, k, bb, out);
    case NC_INT64:
      return u ? read_typed<std::uint64_t>(f, lay, sel, k, bb, out)
               : read_typed<std::int64_t>(f, lay, sel, k, bb, out);
    case NC_UINT64:
      return read_typed<std::uint64_t>(f, lay, sel, k, bb, out);
    case NC_FLOAT:
      return read_typed<float>(f, lay, sel, k, bb, out);
    case NC_DOUBLE:
      return read_typed<double>(f, lay, sel, k, bb, out);
    default:
      break;
  }
  // analyse_variable has refused every other type.
  f.fail(lay.var.name, "is not numeric");
}

void validate_options(const ForecastReadOptions& o) {
  auto finite = [](const std::optional<double>& x, const char* name) {
    if (x && !std::isfinite(*x))
      throw std::invalid_argument(std::string("ForecastReadOptions::") + name + " is not finite");
  };
  finite(o.lon_min_deg, "lon_min_deg");
  finite(o.lon_max_deg, "lon_max_deg");
  finite(o.lat_min_deg, "lat_min_deg");
  finite(o.lat_max_deg, "lat_max_deg");
  finite(o.depth_max_m, "depth_max_m");
  finite(o.time_min_s, "time_min_s");
  finite(o.time_max_s, "time_max_s");
  if (o.lon_min_deg.has_value() != o.lon_max_deg.has_value())
    throw std::invalid_argument(
        "ForecastReadOptions: set both lon_min_deg and lon_max_deg or neither");
  if (o.lat_min_deg.has_value() != o.lat_max_deg.has_value())
    throw std::invalid_argument(
        "ForecastReadOptions: set both lat_min_deg and lat_max_deg or neither");
  if (o.lat_min_deg && *o.lat_min_deg > *o.lat_max_deg)
    throw std::invalid_argument("ForecastReadOptions: lat_min_deg > lat_max_deg");
  if (o.time_min_s && o.time_max_s && *o.time_min_s > *o.time_max_s)
    throw std::invalid_argument("ForecastReadOptions: time_min_s > time_max_s");
  if (o.u_err_var.empty() != o.v_err_var.empty())
    throw std::invalid_argument("ForecastReadOptions: set both u_err_var and v_err_var or neither");
}

double parse_run_timestamp(const NcFile& f, const std::string& item, const std::string& text) {
  try {
    return parse_timestamp(text, Calendar::mixed_gregorian);
  } catch (const std::invalid_argument& e) {
    f.fail(item, std::string("cannot parse forecast run time: ") + e.what());
  }
}

std::optional<double> find_run_time(const NcFile& f) {
  const int n = var_count(f);
  for (int id = 0; id < n; ++id) {
    const VarMeta v = var_meta(f, id);
    if (lower(trim(text_att_or(f, v.id, "standard_name"))) != "forecast_reference_time") continue;
    const std::vector<double> t = time_values(f, v, read_coordinate_values(f, v));
    if (t.empty()) continue;
    return *std::max_element(t.begin(), t.end());
  }
  if (const auto tau = find_var(f, "tau")) {
    if (const auto origin = text_att(f, tau->id, "time_origin"))
      return parse_run_timestamp(f, tau->name + ":time_origin", *origin);
  }
  for (const char* att : {"forecast_reference_time", "bulletin_date", "time_origin"}) {
    if (const auto text = text_att(f, NC_GLOBAL, att))
      return parse_run_timestamp(f, std::string(":") + att, *text);
  }
  return std::nullopt;
}

/// The provider from the global attributes (forecast_provider.hpp). Metadata only: an
/// attribute that is absent, numeric, unreadable or longer than kProviderAttributeReadLimit
/// is left out (the last noted as not read), never an error.
ForecastProvider find_provider(const NcFile& f) {
  std::vector<std::pair<std::string, std::string>> raw;
  for (const char* name : provider_attribute_names()) {
    nc_type type = NC_NAT;
    std::size_t len = 0;
    if (nc_inq_att(f.id(), NC_GLOBAL, name, &type, &len) != NC_NOERR) continue;
    if (type != NC_CHAR && type != NC_STRING) continue;
    if (type == NC_CHAR && len > kProviderAttributeReadLimit) {
      raw.emplace_back(name, "(not read: " + std::to_string(len) + " bytes)");
      continue;
    }
    try {
      if (auto text = text_att(f, NC_GLOBAL, name)) raw.emplace_back(name, std::move(*text));
    } catch (const ForecastError&) {
      // unreadable metadata does not make the forecast unreadable
    }
  }
  return describe_provider(raw);
}

const char* storage_type_name(nc_type t) {
  switch (t) {
    case NC_BYTE: return "byte";
    case NC_UBYTE: return "ubyte";
    case NC_SHORT: return "short";
    case NC_USHORT: return "ushort";
    case NC_INT: return "int";
    case NC_UINT: return "uint";
    case NC_INT64: return "int64";
    case NC_UINT64: return "uint64";
    case NC_FLOAT: return "float";
    case NC_DOUBLE: return "double";
    default: return "other";
  }
}

/// How `v` is stored (chunks, deflate) and, with `sel` and `lay`, what of it the read kept.
/// Metadata only: an inquiry that fails reads as contiguous, uncompressed.
VariableStorage velocity_storage(const NcFile& f, const VarMeta& v, const VarLayout* lay,
                                 const Selections* sel) {
  VariableStorage s;
  s.name = v.name;
  s.type = storage_type_name(v.type);
  std::vector<std::size_t> chunks(v.dims.size(), 0);
  int storage = NC_CONTIGUOUS;
  if (!v.dims.empty() && nc_inq_var_chunking(f.id(), v.id, &storage, chunks.data()) != NC_NOERR)
    storage = NC_CONTIGUOUS;
  s.chunked = storage == NC_CHUNKED;
  int shuffle = 0, deflate = 0, level = 0;
  if (nc_inq_var_deflate(f.id(), v.id, &shuffle, &deflate, &level) == NC_NOERR) {
    s.shuffle = shuffle != 0;
    s.deflate_level = deflate ? level : 0;
  }
  for (std::size_t k = 0; k < v.dims.size(); ++k) {
    VariableStorage::Dimension d;
    d.name = dim_name(f, v.dims[k]);
    d.length = dim_len(f, v.dims[k]);
    d.chunk = s.chunked ? chunks[k] : 0;
    const Axis axis = lay && k < lay->dims.size() ? lay->dims[k].axis : Axis::none;
    if (axis != Axis::none) d.axis = axis_label(axis);
    const AxisSelection* a = !sel                ? nullptr
                             : axis == Axis::x   ? &sel->x
                             : axis == Axis::y   ? &sel->y
                             : axis == Axis::z   ? &sel->z
                             : axis == Axis::t   ? &sel->t
                                                 : nullptr;
    if (a) {
      for (const Run& r : a->runs) {
        d.kept += r.count;
        if (d.chunk > 0) d.chunks_touched += (r.start + r.count - 1) / d.chunk - r.start / d.chunk + 1;
      }
    } else if (sel && lay) {
      d.kept = 1;  // a length-1 dimension without meaning, read at index 0
      d.chunks_touched = d.chunk > 0 ? 1 : 0;
    }
    s.dims.push_back(std::move(d));
  }
  return s;
}

struct ReadResult {
  ForecastGrid grid;
  std::optional<double> run_time_s;
};

/// One file. With `part` (a file of a series) the file may hold only one velocity component:
/// the other's grid stays empty and `part` says which it holds (read_forecast_series pairs it).
ReadResult read_one(const std::string& path, const ForecastReadOptions& o, bool want_run_time,
                    PartInfo* part = nullptr) {
  validate_options(o);
  const std::lock_guard<std::mutex> lock(netcdf_mutex());
  const NcFile f(path);
  if (roms::is_roms_layout(f.id())) {  // ROMS (curvilinear, staggered, s-levels): roms_forecast.cpp
    ReadResult r{roms::read_roms_forecast(f.id(), path, o), std::nullopt};
    if (want_run_time) r.run_time_s = find_run_time(f);
    ForecastProvider provider = find_provider(f);
    r.grid.provider = std::move(provider.line);
    r.grid.provider_attributes = std::move(provider.attributes);
    for (const std::string& name : {o.u_var.empty() ? std::string("u") : o.u_var, o.v_var.empty() ? std::string("v") : o.v_var})
      if (const auto var = find_var(f, name)) r.grid.velocity_storage.push_back(velocity_storage(f, *var, nullptr, nullptr));
    return r;
  }

  std::pair<std::string, std::string> u_absent, v_absent;
  const std::optional<VarMeta> u = find_component_if_any(f, o.u_var, kEast, &u_absent);
  const std::optional<VarMeta> v = find_component_if_any(f, o.v_var, kNorth, &v_absent);
  // A file of a series may hold one component (its partner file the other); nothing else may.
  if (!u && (!part || !v)) f.fail(u_absent.first, u_absent.second);
  if (!v && !part) f.fail(v_absent.first, v_absent.second);
  if (u && v && u->id == v->id)
    f.fail(u->name, "found as both the eastward and the northward velocity");
  std::optional<VarLayout> lu, lv;
  if (u) lu = analyse_variable(f, *u);
  if (v) lv = analyse_variable(f, *v);
  if (lu && lv) check_same_grid(f, *lu, *lv, false);
  const VarLayout& grid_of = lu ? *lu : *lv;  // the grid every variable read must share
  std::optional<VarLayout> lue, lve;
  if (!o.u_err_var.empty()) {
    for (const std::string* name : {&o.u_err_var, &o.v_err_var}) {
      // A file holding one component holds that component's error; its partner the other.
      if (!(name == &o.u_err_var ? lu : lv)) continue;
      const auto e = find_var(f, *name);
      if (!e) f.fail(*name, "variable not found (requested as an error standard deviation)");
      VarLayout le = analyse_variable(f, *e);
      check_same_grid(f, grid_of, le, true);
      (name == &o.u_err_var ? lue : lve) = std::move(le);
    }
  }

  const Selections sel = build_selections(f, grid_of, o);
  ReadResult r;
  ForecastGrid& g = r.grid;
  g.lon_deg = sel.x.values;
  g.lat_deg = sel.y.values;
  g.depth_m = sel.z.values;
  g.time_s = sel.t.values;
  if (lu) read_variable(f, *lu, sel, false, o.read_block_bytes, g.u_mps);
  if (lv) read_variable(f, *lv, sel, false, o.read_block_bytes, g.v_mps);
  if (lue) read_variable(f, *lue, sel, true, o.read_block_bytes, g.u_err_mps);
  if (lve) read_variable(f, *lve, sel, true, o.read_block_bytes, g.v_err_mps);
  // Land is land for both components: a point with one component missing has no current.
  // (A file holding one component is masked when it is paired with its partner.)
  std::size_t valid = 0;
  if (lu && lv) {
    for (std::size_t i = 0; i < g.u_mps.size(); ++i) {
      if (std::isnan(g.u_mps[i]) || std::isnan(g.v_mps[i])) {
        g.u_mps[i] = kNaNf;
        g.v_mps[i] = kNaNf;
      } else {
        ++valid;
      }
    }
  } else {
    const std::vector<float>& c = lu ? g.u_mps : g.v_mps;
    valid = static_cast<std::size_t>(
        std::count_if(c.begin(), c.end(), [](float x) { return !std::isnan(x); }));
  }
  if (valid == 0) {
    const bool u_empty =
        lu && std::all_of(g.u_mps.begin(), g.u_mps.end(), [](float x) { return std::isnan(x); });
    f.fail(!lv || u_empty ? u->name : v->name,
           "contains no valid data in the selected region (every value is fill, missing or NaN)");
  }
  if (part) {
    part->has_u = lu.has_value();
    part->has_v = lv.has_value();
    part->u_name = u ? u->name : std::string();
    part->v_name = v ? v->name : std::string();
    part->u_absent = u_absent;
    part->v_absent = v_absent;
    if (!lu || !lv) part->times_s = file_times(f, grid_of);
  }
  g.sources = {path};
  if (want_run_time) r.run_time_s = find_run_time(f);
  ForecastProvider provider = find_provider(f);
  g.provider = std::move(provider.line);
  g.provider_attributes = std::move(provider.attributes);
  g.velocity_storage.clear();  // the components this file holds (a split file: one)
  if (u && lu) g.velocity_storage.push_back(velocity_storage(f, *u, &*lu, &sel));
  if (v && lv) g.velocity_storage.push_back(velocity_storage(f, *v, &*lv, &sel));
  return r;
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

class NcWriter {
 public:
  NcWriter(std::string path, int mode) : path_(std::move(path)) {
    quiet_hdf5_diagnostics_on_this_thread();
    check(nc_create(path_.c_str(), mode, &id_), "", "cannot create");
  }
  NcWriter(const NcWriter&) = delete;
  NcWriter& operator=(const NcWriter&) = delete;
  ~NcWriter() {
    if (id_ >= 0) nc_close(id_);
  }
  void close() {
    const int id = id_;
    id_ = -1;
    check(nc_close(id), "", "cannot close");
  }
  int id() const noexcept { return id_; }
  void check(int status, const std::string& item, const std::string& doing) {
    if (status != NC_NOERR) throw ForecastError(path_, item, doing + ": " + nc_message(status));
  }
  int dim(const char* name, std::size_t len) {
    int d = -1;
    check(nc_def_dim(id_, name, len, &d), std::string("dimension ") + name, "cannot define");
    return d;
  }
  int var(const char* name, nc_type type, const std::vector<int>& dims) {
    int v = -1;
    check(nc_def_var(id_, name, type, static_cast<int>(dims.size()), dims.data(), &v), name,
          "cannot define");
    return v;
  }
  void text(int varid, const char* att, const std::string& value) {
    check(nc_put_att_text(id_, varid, att, value.size(), value.c_str()), att, "cannot write");
  }

 private:
  std::string path_;
  int id_ = -1;
};

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    v[static_cast<std::size_t>(i)] = n == 1 ? a : a + (b - a) * i / (n - 1);
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------------------------

std::pair<double, double> parse_cf_time_units(const std::string& units,
                                              const std::string& calendar) {
  const Calendar cal = parse_calendar(calendar);
  const std::string u = trim(units);
  const std::string lu = lower(u);
  const auto pos = lu.find(" since ");
  if (pos == std::string::npos)
    throw std::invalid_argument("time units '" + units + "' are not '<unit> since <reference>'");
  const double per_unit = unit_seconds(u.substr(0, pos));
  const double reference = parse_timestamp(u.substr(pos + 7), cal);
  return {per_unit, reference};
}

ForecastGrid read_forecast(const std::string& path, const ForecastReadOptions& options) {
  return read_one(path, options, false).grid;
}

namespace {

// ---------------------------------------------------------------------------------------------
// u and v in separate files: pairing the files of a series that hold one component each
// ---------------------------------------------------------------------------------------------

constexpr double kSameTimeS = 1.0;  ///< times (and run times) this close are one time

bool same_values(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= tol)) return false;
  return true;
}

/// Both runs known and different: files of two runs. A file without a run time matches any.
bool same_run(const std::optional<double>& a, const std::optional<double>& b) {
  return !a || !b || std::abs(*a - *b) <= kSameTimeS;
}

std::string times_text(const std::vector<double>& t) {
  if (t.empty()) return "no times";
  if (t.size() == 1) return "1 time, " + iso8601_utc(t.front());
  return std::to_string(t.size()) + " times " + iso8601_utc(t.front()) + " .. " +
         iso8601_utc(t.back());
}

std::string run_text(const std::optional<double>& r) {
  return r ? "run " + iso8601_utc(*r) : std::string("no run time");
}

/// "holds only the eastward velocity ('uo')"
std::string holds_only(const PartInfo& p) {
  return p.has_u ? "holds only the eastward velocity (" + in_quotes(p.u_name) + ")"
                 : "holds only the northward velocity (" + in_quotes(p.v_name) + ")";
}

/// The units of a series in list order (of each unit's last file): one file holding both
/// components, or a u-file and then the v-file of the same times and run. A file holding one
/// component whose partner is not in the list is an error naming it and the missing component,
/// or, with `unpaired`, listed there. Two candidates for one partner are always an error.
std::vector<std::vector<std::size_t>> pair_components(const std::vector<std::string>& paths,
                                                      const std::vector<PartInfo>& info,
                                                      std::vector<std::size_t>* unpaired) {
  const std::size_t n = paths.size();
  auto lone = [&](std::size_t i, bool east) {
    return (east ? info[i].has_u : info[i].has_v) && !(east ? info[i].has_v : info[i].has_u);
  };
  auto fits = [&](std::size_t a, std::size_t b) {
    return same_values(info[a].times_s, info[b].times_s, kSameTimeS) &&
           same_run(info[a].run_time_s, info[b].run_time_s);
  };
  auto candidates = [&](std::size_t i, bool east) {  // files of component `east` fitting i
    std::vector<std::size_t> c;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && lone(j, east) && fits(i, j)) c.push_back(j);
    return c;
  };
  auto cannot_tell = [&](std::size_t i, const std::vector<std::size_t>& c) {
    const PartInfo& p = info[i];
    const std::string other = p.has_u ? "northward" : "eastward";
    throw ForecastError(paths[i], p.has_u ? p.u_name : p.v_name,
                        holds_only(p) + ", and " + paths[c[0]] + " and " + paths[c[1]] +
                            " both hold only the " + other + " velocity for its times (" +
                            times_text(p.times_s) + ", " + run_text(p.run_time_s) +
                            "): cannot tell which one is its partner; list only one of them");
  };
  std::vector<std::ptrdiff_t> partner(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!lone(i, true)) continue;
    const auto vs = candidates(i, false);
    if (vs.size() > 1) cannot_tell(i, vs);
    if (vs.empty()) continue;
    const auto us = candidates(vs[0], true);
    if (us.size() > 1) cannot_tell(vs[0], us);
    partner[i] = static_cast<std::ptrdiff_t>(vs[0]);
    partner[vs[0]] = static_cast<std::ptrdiff_t>(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (info[i].has_u == info[i].has_v || partner[i] >= 0) continue;
    if (unpaired) {
      unpaired->push_back(i);
      continue;
    }
    const PartInfo& p = info[i];
    const auto& absent = p.has_u ? p.v_absent : p.u_absent;
    const std::string other = p.has_u ? "northward" : "eastward";
    // The nearest thing to a partner: a file of the other component left without one.
    for (std::size_t j = 0; j < n; ++j) {
      if (!lone(j, !p.has_u) || partner[j] >= 0) continue;
      const PartInfo& q = info[j];
      const std::string why =
          !same_values(p.times_s, q.times_s, kSameTimeS)
              ? "their times differ (" + times_text(p.times_s) + " against " +
                    times_text(q.times_s) + ")"
              : "their runs differ (" + run_text(p.run_time_s) + " against " +
                    run_text(q.run_time_s) + ")";
      throw ForecastError(paths[i], absent.first,
                          "not in this file, which " + holds_only(p) + "; " + paths[j] + " " +
                              holds_only(q) + " but cannot be its partner: " + why +
                              "; the u and v files of a split forecast must have the same times "
                              "and run");
    }
    throw ForecastError(paths[i], absent.first,
                        absent.second + "; this file " + holds_only(p) +
                            " and no other file of the series holds the " + other +
                            " velocity for its times (" + times_text(p.times_s) + ", " +
                            run_text(p.run_time_s) +
                            "): list the file with the " + other + " velocity of the same run");
  }
  std::vector<std::vector<std::size_t>> units;
  for (std::size_t i = 0; i < n; ++i) {
    if (info[i].has_u && info[i].has_v) {
      units.push_back({i});
    } else if (partner[i] >= 0 && static_cast<std::size_t>(partner[i]) < i) {
      const auto j = static_cast<std::size_t>(partner[i]);
      units.push_back(info[i].has_u ? std::vector<std::size_t>{i, j} : std::vector<std::size_t>{j, i});
    }
  }
  return units;
}

/// The header facts pair_components needs, without reading any velocity.
PartInfo probe_part(const std::string& path, const ForecastReadOptions& o) {
  const std::lock_guard<std::mutex> lock(netcdf_mutex());
  const NcFile f(path);
  PartInfo p;
  if (roms::is_roms_layout(f.id())) return p;
  const std::optional<VarMeta> u = find_component_if_any(f, o.u_var, kEast, &p.u_absent);
  const std::optional<VarMeta> v = find_component_if_any(f, o.v_var, kNorth, &p.v_absent);
  if (!u && !v) f.fail(p.u_absent.first, p.u_absent.second);
  p.has_u = u.has_value();
  p.has_v = v.has_value();
  p.u_name = u ? u->name : std::string();
  p.v_name = v ? v->name : std::string();
  if (u && v) return p;
  p.times_s = file_times(f, analyse_variable(f, u ? *u : *v));
  p.run_time_s = find_run_time(f);
  return p;
}

/// A u-file's grid and its v-file's joined into one forecast (the u-file's grid, the v-file's
/// northward velocity), land where either is missing.
ReadResult join_pair(const std::string& u_path, ReadResult u, const PartInfo& ui,
                     const std::string& v_path, ReadResult v) {
  ForecastGrid& g = u.grid;
  const ForecastGrid& h = v.grid;
  const char* what = nullptr;
  if (!same_values(h.lon_deg, g.lon_deg, 1e-6))
    what = "longitude";
  else if (!same_values(h.lat_deg, g.lat_deg, 1e-6))
    what = "latitude";
  else if (!same_values(h.depth_m, g.depth_m, 1e-3))
    what = "depth";
  else if (!same_values(h.time_s, g.time_s, kSameTimeS))
    what = "time";
  if (what) {
    auto dims = [](const ForecastGrid& x) {
      return std::to_string(x.nx()) + "x" + std::to_string(x.ny()) + "x" + std::to_string(x.nz()) +
             "x" + std::to_string(x.nt());
    };
    throw ForecastError(v_path, what,
                        "grid differs from its eastward partner " + u_path + " (" + dims(h) +
                            " vs " + dims(g) + " lon x lat x depth x time, from " +
                            fmt(h.lon_deg.front()) + ", " + fmt(h.lat_deg.front()) + " vs " +
                            fmt(g.lon_deg.front()) + ", " + fmt(g.lat_deg.front()) +
                            "); the u and v files of a split forecast must share one grid");
  }
  g.v_mps = std::move(v.grid.v_mps);
  g.v_err_mps = std::move(v.grid.v_err_mps);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < g.u_mps.size(); ++i) {
    if (std::isnan(g.u_mps[i]) || std::isnan(g.v_mps[i])) {
      g.u_mps[i] = kNaNf;
      g.v_mps[i] = kNaNf;
    } else {
      ++valid;
    }
  }
  if (valid == 0)
    throw ForecastError(u_path, ui.u_name,
                        "has no valid value where " + v_path +
                            " has a northward velocity (every point of the selected region is "
                            "missing in one of the two files)");
  g.sources = {u_path, v_path};
  if (!u.run_time_s) u.run_time_s = v.run_time_s;
  if (g.provider.empty()) {  // the pair's provider: the u-file's, else the v-file's
    g.provider = h.provider;
    g.provider_attributes = h.provider_attributes;
  }
  for (const VariableStorage& st : h.velocity_storage) g.velocity_storage.push_back(st);
  return u;
}

}  // namespace

ForecastSeriesGroups group_forecast_series(const std::vector<std::string>& paths,
                                           const ForecastReadOptions& options) {
  std::vector<PartInfo> info;
  info.reserve(paths.size());
  for (const auto& p : paths) info.push_back(probe_part(p, options));
  std::vector<std::size_t> unpaired;
  ForecastSeriesGroups out;
  for (const auto& unit : pair_components(paths, info, &unpaired)) {
    out.groups.emplace_back();
    for (std::size_t i : unit) out.groups.back().push_back(paths[i]);
  }
  for (std::size_t i : unpaired) out.unpaired.push_back(paths[i]);
  return out;
}

ForecastGrid read_forecast_series(const std::vector<std::string>& in_paths,
                                  const ForecastReadOptions& options) {
  if (in_paths.empty()) throw std::invalid_argument("read_forecast_series: no files");
  std::vector<ReadResult> read;
  std::vector<PartInfo> info(in_paths.size());
  read.reserve(in_paths.size());
  for (std::size_t i = 0; i < in_paths.size(); ++i) {
    read.push_back(read_one(in_paths[i], options, true, &info[i]));
    info[i].run_time_s = read.back().run_time_s;
  }
  // One part per forecast: a file holding both components, or a u-file joined with its v-file.
  // `paths[i]` names part i in messages (its u-file), `files[i]` are all its files.
  std::vector<ReadResult> parts;
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> files;
  for (const auto& unit : pair_components(in_paths, info, nullptr)) {
    if (unit.size() == 1) {
      parts.push_back(std::move(read[unit[0]]));
    } else {
      parts.push_back(join_pair(in_paths[unit[0]], std::move(read[unit[0]]), info[unit[0]],
                                in_paths[unit[1]], std::move(read[unit[1]])));
    }
    paths.push_back(in_paths[unit[0]]);
    files.push_back(parts.back().grid.sources);
  }

  const ForecastGrid& first = parts.front().grid;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const ForecastGrid& g = parts[i].grid;
    const char* what = nullptr;
    if (!same_values(g.lon_deg, first.lon_deg, 1e-6))
      what = "longitude";
    else if (!same_values(g.lat_deg, first.lat_deg, 1e-6))
      what = "latitude";
    else if (!same_values(g.depth_m, first.depth_m, 1e-3))
      what = "depth";
    else if (g.u_err_mps.empty() != first.u_err_mps.empty())
      what = "error variables";
    if (what) {
      throw ForecastError(paths[i], what,
                          "grid differs from " + paths[0] + " (" + std::to_string(g.nx()) + "x" +
                              std::to_string(g.ny()) + "x" + std::to_string(g.nz()) + " vs " +
                              std::to_string(first.nx()) + "x" + std::to_string(first.ny()) + "x" +
                              std::to_string(first.nz()) +
                              "); files of one series must share one grid");
    }
  }

  // Oldest run first: by run time when every file has one, else by list order.
  std::vector<std::size_t> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  const bool all_timed = std::all_of(parts.begin(), parts.end(),
                                     [](const ReadResult& r) { return r.run_time_s.has_value(); });
  if (all_timed) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return *parts[a].run_time_s < *parts[b].run_time_s;
    });
  }

  struct Slice {
    double time_s;
    std::size_t part;
    std::size_t index;
  };
  std::vector<Slice> slices;
  for (std::size_t p : order) {
    const ForecastGrid& g = parts[p].grid;
    const double t0 = g.time_s.front() - kSameTimeS;
    const double t1 = g.time_s.back() + kSameTimeS;
    slices.erase(std::remove_if(slices.begin(), slices.end(),
                                [&](const Slice& s) { return s.time_s >= t0 && s.time_s <= t1; }),
                 slices.end());
    for (std::size_t k = 0; k < g.nt(); ++k) slices.push_back({g.time_s[k], p, k});
    std::stable_sort(slices.begin(), slices.end(),
                     [](const Slice& a, const Slice& b) { return a.time_s < b.time_s; });
  }

  ForecastGrid out;
  out.lon_deg = first.lon_deg;
  out.lat_deg = first.lat_deg;
  out.depth_m = first.depth_m;
  const std::size_t slab = first.nx() * first.ny() * first.nz();
  const bool errors = !first.u_err_mps.empty();
  auto append = [&](std::vector<float>& dst, const std::vector<float>& src, std::size_t k) {
    dst.insert(dst.end(), src.begin() + static_cast<std::ptrdiff_t>(k * slab),
               src.begin() + static_cast<std::ptrdiff_t>((k + 1) * slab));
  };
  std::vector<bool> used(parts.size(), false);
  for (const Slice& s : slices) {
    const ForecastGrid& g = parts[s.part].grid;
    out.time_s.push_back(s.time_s);
    append(out.u_mps, g.u_mps, s.index);
    append(out.v_mps, g.v_mps, s.index);
    if (errors) {
      append(out.u_err_mps, g.u_err_mps, s.index);
      append(out.v_err_mps, g.v_err_mps, s.index);
    }
    used[s.part] = true;
  }
  for (std::size_t p : order)
    if (used[p]) {
      out.sources.insert(out.sources.end(), files[p].begin(), files[p].end());
      if (parts[p].run_time_s && !(*parts[p].run_time_s <= out.run_time_s))
        out.run_time_s = *parts[p].run_time_s;
      // Oldest run first: the last contributing file is the newest run.
      out.provider = parts[p].grid.provider;
      out.provider_attributes = parts[p].grid.provider_attributes;
      out.velocity_storage = parts[p].grid.velocity_storage;
    }
  // Files of one series from different providers: planned on anyway, but worth a warning.
  std::vector<std::size_t> differing;
  for (std::size_t p : order)
    if (!parts[p].grid.provider.empty() &&
        std::none_of(differing.begin(), differing.end(),
                     [&](std::size_t q) { return parts[q].grid.provider == parts[p].grid.provider; }))
      differing.push_back(p);
  if (differing.size() > 1) {
    std::string w = "the files of this series name " + std::to_string(differing.size()) + " different providers:";
    for (std::size_t k = 0; k < differing.size() && k < 4; ++k)
      w += std::string(k ? ";" : "") + " " + paths[differing[k]] + " '" + parts[differing[k]].grid.provider + "'";
    if (differing.size() > 4) w += "; ...";
    w += out.provider.empty() ? std::string() : "; reporting the newest run's, '" + out.provider + "'";
    out.warnings.push_back(clean_metadata_text(w, 1024));
  }
  return out;
}

std::pair<double, double> forecast_series_time_span(const std::vector<std::string>& paths,
                                                    const ForecastReadOptions& options) {
  if (paths.empty()) throw std::invalid_argument("forecast_series_time_span: no files");
  double first = kInf, last = -kInf;
  for (const auto& path : paths) {
    const std::lock_guard<std::mutex> lock(netcdf_mutex());
    const NcFile f(path);
    if (roms::is_roms_layout(f.id())) {
      const auto span = roms::roms_time_span(f.id(), path, options);
      first = std::min(first, span.first);
      last = std::max(last, span.second);
      continue;
    }
    // Either component's time axis: a file of a split forecast holds only one of them.
    std::pair<std::string, std::string> absent;
    auto c = find_component_if_any(f, options.u_var, kEast, &absent);
    if (!c) c = find_component_if_any(f, options.v_var, kNorth);
    if (!c) f.fail(absent.first, absent.second);
    for (double x : file_times(f, analyse_variable(f, *c))) {
      first = std::min(first, x);
      last = std::max(last, x);
    }
  }
  return {first, last};
}

void write_synthetic_forecast(const std::string& path, const SyntheticForecastSpec& spec) {
  if (spec.nlon < 1 || spec.nlat < 1 || spec.ntimes < 1)
    throw std::invalid_argument("write_synthetic_forecast: nlon, nlat and ntimes must be >= 1");
  if (!spec.velocity_mps) throw std::invalid_argument("write_synthetic_forecast: no velocity_mps");
  for (double x : {spec.lon0_deg, spec.lon1_deg, spec.lat0_deg, spec.lat1_deg, spec.dt_hours,
                   spec.start_hours})
    if (!std::isfinite(x))
      throw std::invalid_argument("write_synthetic_forecast: non-finite value");
  if (spec.ntimes > 1 && !(spec.dt_hours > 0.0))
    throw std::invalid_argument("write_synthetic_forecast: dt_hours must be > 0");
  const auto [unit_s, epoch_s] = parse_cf_time_units(spec.time_units);

  const bool hycom = spec.layout == SyntheticForecastSpec::Layout::hycom;
  const std::vector<double> lon = linspace(spec.lon0_deg, spec.lon1_deg, spec.nlon);
  const std::vector<double> lat = linspace(spec.lat0_deg, spec.lat1_deg, spec.nlat);
  std::vector<double> time(static_cast<std::size_t>(spec.ntimes));
  for (std::size_t k = 0; k < time.size(); ++k)
    time[k] = spec.start_hours + static_cast<double>(k) * spec.dt_hours * 3600.0 / unit_s;
  const bool has_depth = !spec.depths_m.empty();
  const std::size_t nz = has_depth ? spec.depths_m.size() : 1;

  const std::lock_guard<std::mutex> lock(netcdf_mutex());
  NcWriter w(path, hycom ? (NC_CLOBBER | NC_64BIT_OFFSET) : (NC_CLOBBER | NC_NETCDF4));
  const int id = w.id();
  const int dt = w.dim("time", hycom ? NC_UNLIMITED : time.size());
  const int dz = has_depth ? w.dim("depth", nz) : -1;
  const int dy = w.dim(hycom ? "lat" : "latitude", lat.size());
  const int dx = w.dim(hycom ? "lon" : "longitude", lon.size());

  const int vt = w.var("time", NC_DOUBLE, {dt});
  w.text(vt, "long_name", hycom ? "Valid Time" : "Time");
  w.text(vt, "standard_name", "time");
  w.text(vt, "units", spec.time_units);
  w.text(vt, "calendar", hycom ? "gregorian" : "standard");
  w.text(vt, "axis", "T");
  int vz = -1;
  if (has_depth) {
    vz = w.var("depth", hycom ? NC_DOUBLE : NC_FLOAT, {dz});
    w.text(vz, "long_name", "Depth");
    w.text(vz, "standard_name", "depth");
    w.text(vz, "units", "m");
    w.text(vz, "positive", "down");
    w.text(vz, "axis", "Z");
  }
  const int vy = w.var(hycom ? "lat" : "latitude", hycom ? NC_DOUBLE : NC_FLOAT, {dy});
  w.text(vy, "long_name", "Latitude");
  w.text(vy, "standard_name", "latitude");
  w.text(vy, "units", "degrees_north");
  w.text(vy, "axis", "Y");
  const int vx = w.var(hycom ? "lon" : "longitude", hycom ? NC_DOUBLE : NC_FLOAT, {dx});
  w.text(vx, "long_name", "Longitude");
  w.text(vx, "standard_name", "longitude");
  w.text(vx, "units", "degrees_east");
  w.text(vx, "axis", "X");

  std::vector<int> data_dims{dt};
  if (has_depth) data_dims.push_back(dz);
  data_dims.push_back(dy);
  data_dims.push_back(dx);
  const char* const names[2] = {hycom ? "water_u" : "uo", hycom ? "water_v" : "vo"};
  const char* const long_names[2] = {"Eastward Water Velocity", "Northward Water Velocity"};
  const char* const standard_names[2] = {"eastward_sea_water_velocity",
                                         "northward_sea_water_velocity"};
  const short kHycomFill = -30000;
  const float kHycomScale = 0.001f;
  const float kHycomOffset = 0.0f;
  const float kCopernicusFill = 1e20f;
  int vars[2] = {-1, -1};
  for (int c = 0; c < 2; ++c) {
    const int var = w.var(names[c], hycom ? NC_SHORT : NC_FLOAT, data_dims);
    vars[c] = var;
    w.text(var, "long_name", long_names[c]);
    w.text(var, "standard_name", standard_names[c]);
    if (hycom) {
      w.text(var, "units", "m/s");
      w.check(nc_put_att_short(id, var, "_FillValue", NC_SHORT, 1, &kHycomFill), names[c], "fill");
      w.check(nc_put_att_short(id, var, "missing_value", NC_SHORT, 1, &kHycomFill), names[c],
              "missing_value");
      w.check(nc_put_att_float(id, var, "scale_factor", NC_FLOAT, 1, &kHycomScale), names[c],
              "scale_factor");
      w.check(nc_put_att_float(id, var, "add_offset", NC_FLOAT, 1, &kHycomOffset), names[c],
              "add_offset");
    } else {
      w.text(var, "units", "m s-1");
      w.check(nc_def_var_deflate(id, var, 1, 1, 1), names[c], "deflate");
      w.check(nc_put_att_float(id, var, "_FillValue", NC_FLOAT, 1, &kCopernicusFill), names[c],
              "fill");
    }
  }
  int vtau = -1;
  if (hycom) {
    vtau = w.var("tau", NC_DOUBLE, {dt});
    w.text(vtau, "long_name", "Tau");
    w.text(vtau, "units", "hours since analysis");
    if (!spec.run_time.empty()) w.text(vtau, "time_origin", spec.run_time);
    w.text(NC_GLOBAL, "Conventions", "CF-1.6 NAVO_netcdf_v1.1");
  } else {
    w.text(NC_GLOBAL, "Conventions", "CF-1.6");
    if (!spec.run_time.empty()) w.text(NC_GLOBAL, "bulletin_date", spec.run_time);
  }
  w.text(NC_GLOBAL, "title", "meander synthetic forecast");
  for (const auto& [name, value] : spec.global_attributes) w.text(NC_GLOBAL, name.c_str(), value);
  w.check(nc_enddef(id), "", "cannot leave define mode");

  const std::size_t nt = time.size();
  w.check(nc_put_var_double(id, vx, lon.data()), "lon", "cannot write");
  w.check(nc_put_var_double(id, vy, lat.data()), "lat", "cannot write");
  if (has_depth) w.check(nc_put_var_double(id, vz, spec.depths_m.data()), "depth", "cannot write");
  {
    const std::size_t start[1] = {0};
    const std::size_t count[1] = {nt};
    w.check(nc_put_vara_double(id, vt, start, count, time.data()), "time", "cannot write");
  }
  if (hycom) {
    double run_s = epoch_s + time.front() * unit_s;
    if (!spec.run_time.empty()) run_s = parse_timestamp(spec.run_time, Calendar::mixed_gregorian);
    std::vector<double> tau(nt);
    for (std::size_t k = 0; k < nt; ++k) tau[k] = (epoch_s + time[k] * unit_s - run_s) / 3600.0;
    const std::size_t start[1] = {0};
    const std::size_t count[1] = {nt};
    w.check(nc_put_vara_double(id, vtau, start, count, tau.data()), "tau", "cannot write");
  }

  const std::size_t slab = nz * lat.size() * lon.size();
  std::vector<short> packed(slab);
  std::vector<float> floats(slab);
  for (std::size_t k = 0; k < nt; ++k) {
    const double unix_s = epoch_s + time[k] * unit_s;
    std::vector<double> us(slab), vs(slab);
    std::vector<bool> land(slab);
    for (std::size_t z = 0; z < nz; ++z)
      for (std::size_t j = 0; j < lat.size(); ++j)
        for (std::size_t i = 0; i < lon.size(); ++i) {
          const std::size_t n = (z * lat.size() + j) * lon.size() + i;
          const double depth = has_depth ? spec.depths_m[z] : 0.0;
          land[n] = spec.is_land && spec.is_land(lon[i], lat[j]);
          const auto uv = spec.velocity_mps(lon[i], lat[j], depth, unix_s);
          us[n] = uv.first;
          vs[n] = uv.second;
        }
    std::vector<std::size_t> start{k};
    std::vector<std::size_t> count{1};
    if (has_depth) {
      start.push_back(0);
      count.push_back(nz);
    }
    start.insert(start.end(), {0, 0});
    count.insert(count.end(), {lat.size(), lon.size()});
    for (int c = 0; c < 2; ++c) {
      const std::vector<double>& src = c == 0 ? us : vs;
      if (hycom) {
        for (std::size_t n = 0; n < slab; ++n) {
          const double q = std::round((src[n] - kHycomOffset) / static_cast<double>(kHycomScale));
          // Land, and a NaN velocity (below the sea floor), are written as the fill value.
          packed[n] = land[n] || std::isnan(src[n])
                          ? kHycomFill
                          : static_cast<short>(std::clamp(q, -29999.0, 32767.0));
        }
        w.check(nc_put_vara_short(id, vars[c], start.data(), count.data(), packed.data()), names[c],
                "cannot write");
      } else {
        for (std::size_t n = 0; n < slab; ++n)
          floats[n] = land[n] || std::isnan(src[n]) ? kCopernicusFill : static_cast<float>(src[n]);
        w.check(nc_put_vara_float(id, vars[c], start.data(), count.data(), floats.data()), names[c],
                "cannot write");
      }
    }
  }
  w.close();
}

const char* to_string(SyntheticForecastSpec::Layout l) noexcept {
  switch (l) {
    case SyntheticForecastSpec::Layout::hycom: return "hycom";
    case SyntheticForecastSpec::Layout::copernicus: return "copernicus";
  }
  return "?";
}

template <>
std::optional<SyntheticForecastSpec::Layout> from_string<SyntheticForecastSpec::Layout>(std::string_view text) noexcept {
  constexpr SyntheticForecastSpec::Layout all[] = {SyntheticForecastSpec::Layout::hycom,
                                                   SyntheticForecastSpec::Layout::copernicus};
  return find_by_name(all, text);
}

}  // namespace meander
