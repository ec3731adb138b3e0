// libFuzzer harness: the netCDF forecast reader (read_forecast) on small files. Two kinds of
// input (docs/hardening.md):
// - a classic netCDF file ("CDF\1", "CDF\2", "CDF\5"): written to a temporary file as it is
//   and opened. The seeds are tiny HYCOM- and Copernicus-layout files made with ncgen from the
//   CDL in tests/fuzz/netcdf/, so mutations land in the header (dimensions, types, attributes).
// - anything else: an edit script for a valid base file written with the netCDF-C API. Each
//   edit sets one attribute that the reader interprets (units, calendar, scale_factor,
//   _FillValue, valid_range, standard_name, positive, ...) on one variable or the file, with a
//   fuzzed type and value, or renames a variable or dimension. This reaches the attribute
//   logic far faster than byte flips.
// HDF5-based files (netCDF-4, "\x89HDF") are not fed to the reader: their parsing is HDF5's
// own, uninstrumented code, not Meander's. Classic headers that crash netCDF-C's nc_open are
// the reader's to refuse (classic_header_defect in config/netcdf_forecast.cpp, two findings). ForecastError is the reader's documented failure;
// anything else escaping is a finding.
#include "config/netcdf_forecast.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <fuzzer/FuzzedDataProvider.h>
#include <netcdf.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

const std::string& temp_path() {
  static const std::string path = [] {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/meander-fuzz-netcdf-" + std::to_string(getpid()) + ".nc";
  }();
  return path;
}

struct Cleanup {
  ~Cleanup() { std::remove(temp_path().c_str()); }
} cleanup;

void write_bytes(const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(temp_path().c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

const char* const kAttributes[] = {
    "units",         "calendar",   "scale_factor", "add_offset",     "_FillValue",
    "missing_value", "valid_min",  "valid_max",    "valid_range",    "standard_name",
    "positive",      "axis",       "time_origin",  "forecast_reference_time", "bulletin_date",
    "coordinates",   "grid_mapping", "long_name",  "formula_terms",  "modulo"};
const char* const kTexts[] = {
    "m/s", "cm/s", "m s-1", "knots", "degrees_east", "degrees_north", "degrees", "m", "km",
    "hours since 2000-01-01 00:00:00", "days since 1950-01-01", "seconds since 1970-01-01T00:00:00Z",
    "months since 2000-01-01", "hours since 2000-13-45", "hours since", "since", "noleap", "360_day",
    "gregorian", "standard", "proleptic_gregorian", "julian", "down", "up", "X", "Y", "Z", "T",
    "eastward_sea_water_velocity", "northward_sea_water_velocity", "sea_water_x_velocity",
    "latitude", "longitude", "depth", "time", "forecast_reference_time", "2024-06-01T00:00:00Z",
    "2024-06-01 00:00:00", "", "lat lon", "ocean_s_coordinate"};
const char* const kNames[] = {"time", "depth", "lat", "lon", "water_u", "water_v", "tau", "uo", "vo",
                              "latitude", "longitude", "x", "y", "u", "v"};

/// The base file: HYCOM layout, time 2 x depth 2 x lat 2 x lon 3, shorts packed by 0.001.
/// Returns the variable ids in `vars` (time, depth, lat, lon, water_u, water_v).
bool write_base(int& nc, std::vector<int>& vars, std::vector<int>& dims) {
  if (nc_create(temp_path().c_str(), NC_CLOBBER, &nc) != NC_NOERR) return false;
  const char* dnames[] = {"time", "depth", "lat", "lon"};
  const std::size_t lens[] = {2, 2, 2, 3};
  dims.assign(4, 0);
  vars.assign(6, 0);
  for (int i = 0; i < 4; ++i) nc_def_dim(nc, dnames[i], lens[i], &dims[i]);
  for (int i = 0; i < 4; ++i) nc_def_var(nc, dnames[i], NC_DOUBLE, 1, &dims[i], &vars[i]);
  nc_def_var(nc, "water_u", NC_SHORT, 4, dims.data(), &vars[4]);
  nc_def_var(nc, "water_v", NC_SHORT, 4, dims.data(), &vars[5]);
  auto text = [&](int v, const char* a, const char* t) { nc_put_att_text(nc, v, a, std::strlen(t), t); };
  text(vars[0], "units", "hours since 2000-01-01 00:00:00");
  text(vars[0], "calendar", "gregorian");
  text(vars[1], "units", "m");
  text(vars[1], "positive", "down");
  text(vars[2], "units", "degrees_north");
  text(vars[3], "units", "degrees_east");
  for (int v : {vars[4], vars[5]}) {
    text(v, "units", "m/s");
    text(v, "standard_name", v == vars[4] ? "eastward_sea_water_velocity" : "northward_sea_water_velocity");
    const short fill = -30000;
    const float scale = 0.001f;
    nc_put_att_short(nc, v, "_FillValue", NC_SHORT, 1, &fill);
    nc_put_att_short(nc, v, "missing_value", NC_SHORT, 1, &fill);
    nc_put_att_float(nc, v, "scale_factor", NC_FLOAT, 1, &scale);
  }
  return true;
}

void put_data(int nc, const std::vector<int>& vars, FuzzedDataProvider& in) {
  const double time[] = {219156, 219159}, depth[] = {0, 2}, lat[] = {26.5, 26.54},
               lon[] = {273.6, 273.68, 273.76};
  nc_put_var_double(nc, vars[0], time);
  nc_put_var_double(nc, vars[1], depth);
  nc_put_var_double(nc, vars[2], lat);
  nc_put_var_double(nc, vars[3], lon);
  short u[24], v[24];
  for (int i = 0; i < 24; ++i) {
    u[i] = static_cast<short>(100 + i);
    v[i] = static_cast<short>(-50 - i);
  }
  if (in.ConsumeBool()) {  // a few fuzzed samples (fill, extremes)
    for (int k = 0; k < 4; ++k) u[in.ConsumeIntegralInRange<int>(0, 23)] = in.ConsumeIntegral<short>();
  }
  nc_put_var_short(nc, vars[4], u);
  nc_put_var_short(nc, vars[5], v);
}

void write_edited(FuzzedDataProvider& in) {
  int nc = -1;
  std::vector<int> vars, dims;
  if (!write_base(nc, vars, dims)) std::abort();
  const int edits = in.ConsumeIntegralInRange<int>(0, 8);
  for (int e = 0; e < edits && in.remaining_bytes() > 0; ++e) {
    const int target = in.ConsumeIntegralInRange<int>(-1, 5);
    const int var = target < 0 ? NC_GLOBAL : vars[target];
    const int what = in.ConsumeIntegralInRange<int>(0, 9);
    if (what == 9) {  // rename a variable or a dimension
      const std::string name = in.ConsumeBool() ? kNames[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kNames) - 1)]
                                                : in.ConsumeRandomLengthString(16);
      if (name.empty()) continue;
      if (in.ConsumeBool() || target < 0)
        nc_rename_dim(nc, dims[in.ConsumeIntegralInRange<int>(0, 3)], name.c_str());
      else
        nc_rename_var(nc, var, name.c_str());
      continue;
    }
    const std::string att = in.ConsumeBool() ? kAttributes[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kAttributes) - 1)]
                                             : in.ConsumeRandomLengthString(24);
    if (att.empty()) continue;
    const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(1, 3);
    switch (what) {
      case 0: case 1: case 2: {  // text, usually a known value
        const std::string t = what < 2 ? kTexts[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kTexts) - 1)]
                                       : in.ConsumeRandomLengthString(48);
        nc_put_att_text(nc, var, att.c_str(), t.size(), t.data());
        break;
      }
      case 3: case 4: {
        std::vector<double> x(n);
        for (double& d : x) d = in.ConsumeBool() ? in.ConsumeFloatingPoint<double>()
                                                 : static_cast<double>(in.ConsumeIntegralInRange<int>(-40000, 40000));
        nc_put_att_double(nc, var, att.c_str(), NC_DOUBLE, n, x.data());
        break;
      }
      case 5: case 6: {
        std::vector<float> x(n);
        for (float& f : x) f = in.ConsumeFloatingPoint<float>();
        nc_put_att_float(nc, var, att.c_str(), NC_FLOAT, n, x.data());
        break;
      }
      case 7: {
        std::vector<short> x(n);
        for (short& s : x) s = in.ConsumeIntegral<short>();
        nc_put_att_short(nc, var, att.c_str(), NC_SHORT, n, x.data());
        break;
      }
      default: {
        std::vector<int> x(n);
        for (int& i : x) i = in.ConsumeIntegral<int>();
        nc_put_att_int(nc, var, att.c_str(), NC_INT, n, x.data());
        break;
      }
    }
  }
  if (nc_enddef(nc) == NC_NOERR) put_data(nc, vars, in);
  nc_close(nc);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= 4 && std::memcmp(data, "\x89HDF", 4) == 0) return 0;  // HDF5's parser, not ours
  if (size >= 3 && std::memcmp(data, "CDF", 3) == 0) {
    write_bytes(data, size);
  } else {
    FuzzedDataProvider in(data, size);
    write_edited(in);
  }
  try {
    const meander::ForecastGrid g = meander::read_forecast(temp_path());
    (void)g;
  } catch (const meander::ForecastError&) {
  } catch (const std::exception& e) {
    meander::fuzz::report("fuzz_netcdf", e);
  } catch (...) {
    meander::fuzz::report_unknown("fuzz_netcdf");
  }
  return 0;
}
