// Tests of the netCDF forecast reader (config/netcdf_forecast.hpp). Every fixture is written with
// the netCDF-C API (directly, or through write_synthetic_forecast) into a temporary directory.

#include <netcdf.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "config/netcdf_forecast.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using meander::ForecastError;
using meander::ForecastGrid;
using meander::ForecastReadOptions;
using meander::parse_cf_time_units;
using meander::read_forecast;
using meander::read_forecast_series;
using meander::SyntheticForecastSpec;
using meander::write_synthetic_forecast;

constexpr double kUnix2000 = 946684800.0;   // 2000-01-01T00:00:00Z
constexpr double kUnix1950 = -631152000.0;  // 1950-01-01T00:00:00Z
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A fresh directory under the system temp dir, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() / ("meander_forecast_tests_" + std::to_string(::getpid()) +
                                         "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------------------------
// A declarative fixture writer over netCDF-C
// ---------------------------------------------------------------------------------------------

void nc_ok(int status, const std::string& what) {
  if (status != NC_NOERR) throw std::runtime_error("fixture: " + what + ": " + nc_strerror(status));
}

struct NumAtt {
  std::string name;
  nc_type type;
  std::vector<double> values;
};

struct VarSpec {
  std::string name;
  nc_type type = NC_DOUBLE;
  std::vector<std::string> dims;
  std::map<std::string, std::string> text;
  std::vector<NumAtt> num;
  std::vector<double> data;  ///< in the variable's dimension order; empty = not written
};

struct FileSpec {
  std::vector<std::pair<std::string, std::size_t>> dims;  ///< length 0 = unlimited
  std::vector<VarSpec> vars;
  std::map<std::string, std::string> global_text;
  int format = NC_NETCDF4;
  std::string unlimited;  ///< a dimension defined as unlimited, written with its listed length

  VarSpec& var(const std::string& name) {
    for (auto& v : vars)
      if (v.name == name) return v;
    throw std::logic_error("fixture: no variable " + name);
  }
  std::size_t dim_len(const std::string& name) const {
    for (const auto& d : dims)
      if (d.first == name) return d.second;
    throw std::logic_error("fixture: no dimension " + name);
  }
  void remove_var(const std::string& name) {
    for (auto it = vars.begin(); it != vars.end(); ++it)
      if (it->name == name) {
        vars.erase(it);
        return;
      }
  }
};

void write_file(const std::string& path, const FileSpec& spec) {
  int id = -1;
  nc_ok(nc_create(path.c_str(), NC_CLOBBER | spec.format, &id), "create " + path);
  std::map<std::string, int> dimids;
  for (const auto& d : spec.dims) {
    int dimid = -1;
    const bool unlimited = d.second == 0 || d.first == spec.unlimited;
    nc_ok(nc_def_dim(id, d.first.c_str(), unlimited ? NC_UNLIMITED : d.second, &dimid),
          "dim " + d.first);
    dimids[d.first] = dimid;
  }
  std::vector<int> varids;
  for (const auto& v : spec.vars) {
    std::vector<int> dims;
    for (const auto& d : v.dims) dims.push_back(dimids.at(d));
    int varid = -1;
    nc_ok(
        nc_def_var(id, v.name.c_str(), v.type, static_cast<int>(dims.size()), dims.data(), &varid),
        "var " + v.name);
    for (const auto& [name, value] : v.text)
      nc_ok(nc_put_att_text(id, varid, name.c_str(), value.size(), value.c_str()), name);
    for (const auto& a : v.num)
      nc_ok(nc_put_att_double(id, varid, a.name.c_str(), a.type, a.values.size(), a.values.data()),
            a.name);
    varids.push_back(varid);
  }
  for (const auto& [name, value] : spec.global_text)
    nc_ok(nc_put_att_text(id, NC_GLOBAL, name.c_str(), value.size(), value.c_str()), name);
  nc_ok(nc_enddef(id), "enddef");
  for (std::size_t k = 0; k < spec.vars.size(); ++k) {
    const auto& v = spec.vars[k];
    if (v.data.empty()) continue;
    std::vector<std::size_t> start(v.dims.size(), 0);
    std::vector<std::size_t> count;
    std::size_t total = 1;
    for (const auto& d : v.dims) {
      const std::size_t len = spec.dim_len(d);
      if (len == 0) throw std::logic_error("fixture: data over an empty unlimited dimension");
      count.push_back(len);
      total *= len;
    }
    if (total != v.data.size())
      throw std::logic_error("fixture: " + v.name + " data size " + std::to_string(v.data.size()) +
                             " != " + std::to_string(total));
    nc_ok(nc_put_vara_double(id, varids[k], start.data(), count.data(), v.data.data()),
          "put " + v.name);
  }
  nc_ok(nc_close(id), "close");
}

using Index = std::map<std::string, std::size_t>;

/// Values over `dims` (row-major in that order), from a function of the named indices.
std::vector<double> generate(const FileSpec& spec, const std::vector<std::string>& dims,
                             const std::function<double(const Index&)>& f) {
  std::vector<std::size_t> lens;
  std::size_t total = 1;
  for (const auto& d : dims) {
    lens.push_back(spec.dim_len(d));
    total *= lens.back();
  }
  std::vector<double> out;
  out.reserve(total);
  std::vector<std::size_t> idx(dims.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    Index named;
    for (std::size_t d = 0; d < dims.size(); ++d) named[dims[d]] = idx[d];
    out.push_back(f(named));
    for (std::size_t d = dims.size(); d-- > 0;) {
      if (++idx[d] < lens[d]) break;
      idx[d] = 0;
    }
  }
  return out;
}

VarSpec coord(const std::string& name, const std::string& dim, std::vector<double> values,
              std::map<std::string, std::string> text) {
  VarSpec v;
  v.name = name;
  v.type = NC_DOUBLE;
  v.dims = {dim};
  v.text = std::move(text);
  v.data = std::move(values);
  return v;
}

std::vector<double> range(double first, double step, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = first + step * static_cast<double>(i);
  return v;
}

/// The known velocity of the generic fixtures, m/s, from grid indices (time, depth, lat, lon).
double known_u(std::size_t t, std::size_t k, std::size_t j, std::size_t i) {
  return 0.001 * static_cast<double>(i) + 0.01 * static_cast<double>(j) +
         0.1 * static_cast<double>(k) + 0.5 * static_cast<double>(t) - 0.3;
}
double known_v(std::size_t t, std::size_t k, std::size_t j, std::size_t i) {
  return -0.5 * known_u(t, k, j, i) + 0.05;
}

/// A plain CF file: dims (time, depth, lat, lon) = (2, 3, 4, 5), float u/v in m/s.
FileSpec plain_file() {
  FileSpec s;
  s.dims = {{"time", 2}, {"depth", 3}, {"lat", 4}, {"lon", 5}};
  s.vars.push_back(
      coord("time", "time", {0.0, 6.0},
            {{"units", "hours since 2000-01-01 00:00:00"}, {"standard_name", "time"}}));
  s.vars.push_back(
      coord("depth", "depth", {0.0, 10.0, 30.0}, {{"units", "m"}, {"positive", "down"}}));
  s.vars.push_back(coord("lat", "lat", {40.0, 40.5, 41.0, 41.5}, {{"units", "degrees_north"}}));
  s.vars.push_back(
      coord("lon", "lon", {-70.0, -69.5, -69.0, -68.5, -68.0}, {{"units", "degrees_east"}}));
  const std::vector<std::string> dims{"time", "depth", "lat", "lon"};
  for (int c = 0; c < 2; ++c) {
    VarSpec v;
    v.name = c == 0 ? "u" : "v";
    v.type = NC_FLOAT;
    v.dims = dims;
    v.text = {{"units", "m/s"}};
    v.data = generate(s, dims, [c](const Index& x) {
      const auto f = c == 0 ? known_u : known_v;
      return f(x.at("time"), x.at("depth"), x.at("lat"), x.at("lon"));
    });
    s.vars.push_back(v);
  }
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ForecastError& e) {
    return e.what();
  }
  FAIL("expected a ForecastError");
  return {};
}

float as_float(double x) { return static_cast<float>(x); }

// ---------------------------------------------------------------------------------------------
// Layouts
// ---------------------------------------------------------------------------------------------

TEST_CASE("A HYCOM file reads back packed shorts unpacked, with fill values as NaN", "[layout]") {
  TempDir dir;
  const std::string path = dir.file("hycom.nc");
  FileSpec s;
  s.format = NC_64BIT_OFFSET;
  s.dims = {{"time", 2}, {"depth", 2}, {"lat", 3}, {"lon", 4}};
  s.vars.push_back(coord(
      "time", "time", {219144.0, 219147.0},
      {{"units", "hours since 2000-01-01 00:00:00"}, {"calendar", "gregorian"}, {"axis", "T"}}));
  s.vars.push_back(
      coord("depth", "depth", {0.0, 15.0}, {{"units", "m"}, {"positive", "down"}, {"axis", "Z"}}));
  s.vars.push_back(coord("lat", "lat", {20.0, 20.04, 20.08}, {{"units", "degrees_north"}}));
  s.vars.push_back(
      coord("lon", "lon", {280.0, 280.08, 280.16, 280.24}, {{"units", "degrees_east"}}));
  const std::vector<std::string> dims{"time", "depth", "lat", "lon"};
  auto packed = [](const Index& x) {
    const std::size_t n = ((x.at("time") * 2 + x.at("depth")) * 3 + x.at("lat")) * 4 + x.at("lon");
    if (n % 7 == 3) return -30000.0;  // land
    return static_cast<double>(static_cast<long>(n * 37 % 2000) - 1000);
  };
  for (int c = 0; c < 2; ++c) {
    VarSpec v;
    v.name = c == 0 ? "water_u" : "water_v";
    v.type = NC_SHORT;
    v.dims = dims;
    v.text = {
        {"units", "m/s"},
        {"standard_name", c == 0 ? "eastward_sea_water_velocity" : "northward_sea_water_velocity"}};
    v.num = {{"_FillValue", NC_SHORT, {-30000}},
             {"missing_value", NC_SHORT, {-30000}},
             {"scale_factor", NC_FLOAT, {0.001}},
             {"add_offset", NC_FLOAT, {c == 0 ? 0.0 : 0.25}}};
    v.data = generate(s, dims, packed);
    s.vars.push_back(v);
  }
  write_file(path, s);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.nx() == 4);
  REQUIRE(g.ny() == 3);
  REQUIRE(g.nz() == 2);
  REQUIRE(g.nt() == 2);
  CHECK(g.lon_deg[0] == 280.0);  // the file's 0..360 convention is kept
  CHECK(g.lat_deg[2] == Approx(20.08));
  CHECK(g.depth_m[1] == 15.0);
  CHECK(g.time_s[0] == kUnix2000 + 219144.0 * 3600.0);
  CHECK(g.time_s[1] == kUnix2000 + 219147.0 * 3600.0);
  CHECK(g.sources == std::vector<std::string>{path});

  const double scale = static_cast<double>(0.001f);  // the attribute is a float
  const double offset_v = static_cast<double>(0.25f);
  const std::vector<double> raw = s.var("water_u").data;
  std::size_t land = 0;
  for (std::size_t n = 0; n < raw.size(); ++n) {
    if (raw[n] == -30000.0) {
      CHECK(std::isnan(g.u_mps[n]));
      CHECK(std::isnan(g.v_mps[n]));
      ++land;
    } else {
      CHECK(g.u_mps[n] == as_float(raw[n] * scale));
      CHECK(g.v_mps[n] == as_float(raw[n] * scale + offset_v));
    }
  }
  CHECK(land > 0);
  CHECK(g.u_err_mps.empty());
}

const char* const kHycomCdl = R"(netcdf hycom_glby {
dimensions:
	time = 2 ;
	depth = 2 ;
	lat = 2 ;
	lon = 3 ;
variables:
	double time(time) ;
		time:long_name = "Valid Time" ;
		time:units = "hours since 2000-01-01 00:00:00" ;
		time:time_origin = "2000-01-01 00:00:00" ;
		time:calendar = "gregorian" ;
		time:axis = "T" ;
		time:NAVO_code = 13 ;
	double tau(time) ;
		tau:long_name = "Tau" ;
		tau:units = "hours since analysis" ;
		tau:time_origin = "2024-12-31 12:00:00" ;
		tau:NAVO_code = 56 ;
	double depth(depth) ;
		depth:long_name = "Depth" ;
		depth:standard_name = "depth" ;
		depth:units = "m" ;
		depth:positive = "down" ;
		depth:axis = "Z" ;
		depth:NAVO_code = 5 ;
	double lat(lat) ;
		lat:long_name = "Latitude" ;
		lat:units = "degrees_north" ;
		lat:axis = "Y" ;
		lat:NAVO_code = 1 ;
	double lon(lon) ;
		lon:long_name = "Longitude" ;
		lon:units = "degrees_east" ;
		lon:modulo = "360 degrees" ;
		lon:axis = "X" ;
		lon:NAVO_code = 2 ;
	short water_u(time, depth, lat, lon) ;
		water_u:long_name = "Eastward Water Velocity" ;
		water_u:standard_name = "eastward_sea_water_velocity" ;
		water_u:units = "m/s" ;
		water_u:_FillValue = -30000s ;
		water_u:missing_value = -30000s ;
		water_u:scale_factor = 0.001f ;
		water_u:add_offset = 0.f ;
		water_u:NAVO_code = 17 ;
		water_u:actual_range = -0.5f, 1.5f ;
		water_u:cell_methods = "time: mean" ;
	short water_v(time, depth, lat, lon) ;
		water_v:long_name = "Northward Water Velocity" ;
		water_v:standard_name = "northward_sea_water_velocity" ;
		water_v:units = "m/s" ;
		water_v:_FillValue = -30000s ;
		water_v:missing_value = -30000s ;
		water_v:scale_factor = 0.001f ;
		water_v:add_offset = 0.f ;
		water_v:NAVO_code = 18 ;

// global attributes:
		:classification_level = "UNCLASSIFIED" ;
		:distribution_statement = "Approved for public release. Distribution unlimited." ;
		:institution = "Fleet Numerical Meteorology and Oceanography Center" ;
		:source = "HYCOM archive file" ;
		:Conventions = "CF-1.6 NAVO_netcdf_v1.1" ;
data:
 time = 219156, 219159 ;
 tau = 12, 15 ;
 depth = 0, 2 ;
 lat = 26.5, 26.54 ;
 lon = 273.6, 273.68, 273.76 ;
 water_u = 100, 200, -30000, 101, 201, -30000, 150, 250, -30000, 151, 251, -30000,
           110, 210, -30000, 111, 211, -30000, 160, 260, -30000, 161, 261, -30000 ;
 water_v = -50, -60, -30000, -51, -61, -30000, -55, -65, -30000, -56, -66, -30000,
           -52, -62, -30000, -53, -63, -30000, -57, -67, -30000, -58, -68, -30000 ;
}
)";

TEST_CASE("A HYCOM header as served by THREDDS, built from CDL with ncgen, reads", "[layout]") {
#ifndef MEANDER_NCGEN
  WARN("ncgen not found at configure time; CDL fixture skipped");
#else
  TempDir dir;
  const std::string cdl = dir.file("hycom.cdl");
  const std::string path = dir.file("hycom_glby.nc");
  std::ofstream(cdl) << kHycomCdl;
  const std::string command = std::string(MEANDER_NCGEN) + " -k nc4 -o '" + path + "' '" + cdl + "'";
  REQUIRE(std::system(command.c_str()) == 0);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.nx() == 3);
  REQUIRE(g.nt() == 2);
  CHECK(g.lon_deg == std::vector<double>{273.6, 273.68, 273.76});
  CHECK(g.time_s[1] == kUnix2000 + 219159.0 * 3600.0);
  const double scale = static_cast<double>(0.001f);
  CHECK(g.u_mps[g.index(0, 0, 0, 0)] == as_float(100 * scale));
  CHECK(g.u_mps[g.index(1, 1, 1, 1)] == as_float(261 * scale));
  CHECK(g.v_mps[g.index(0, 1, 0, 1)] == as_float(-65 * scale));
  CHECK(std::isnan(g.u_mps[g.index(0, 0, 0, 2)]));  // the land column
  CHECK(std::isnan(g.v_mps[g.index(1, 1, 1, 2)]));
#endif
}

TEST_CASE("A Copernicus file reads back floats, with 1e20 fill and NaN as missing", "[layout]") {
  TempDir dir;
  const std::string path = dir.file("cmems.nc");
  FileSpec s;
  s.dims = {{"time", 3}, {"depth", 2}, {"latitude", 3}, {"longitude", 4}};
  s.vars.push_back(coord("time", "time", {613608.0, 613609.0, 613610.0},
                         {{"units", "hours since 1950-01-01"}, {"standard_name", "time"}}));
  s.vars.push_back(coord("depth", "depth", {0.494, 1.541},
                         {{"units", "m"}, {"positive", "down"}, {"standard_name", "depth"}}));
  s.vars.push_back(coord("latitude", "latitude", {35.0, 35.083, 35.167},
                         {{"units", "degrees_north"}, {"standard_name", "latitude"}}));
  s.vars.push_back(coord("longitude", "longitude", {-10.0, -9.917, -9.833, -9.75},
                         {{"units", "degrees_east"}, {"standard_name", "longitude"}}));
  const std::vector<std::string> dims{"time", "depth", "latitude", "longitude"};
  for (int c = 0; c < 2; ++c) {
    VarSpec v;
    v.name = c == 0 ? "uo" : "vo";
    v.type = NC_FLOAT;
    v.dims = dims;
    v.text = {
        {"units", "m s-1"},
        {"standard_name", c == 0 ? "eastward_sea_water_velocity" : "northward_sea_water_velocity"}};
    v.num = {{"_FillValue", NC_FLOAT, {1e20}}};
    v.data = generate(s, dims, [&](const Index& x) {
      if (x.at("longitude") == 0 && x.at("latitude") == 0) return 1e20;
      if (c == 1 && x.at("longitude") == 3 && x.at("latitude") == 2) return kNaN;
      const auto f = c == 0 ? known_u : known_v;
      return f(x.at("time"), x.at("depth"), x.at("latitude"), x.at("longitude"));
    });
    s.vars.push_back(v);
  }
  write_file(path, s);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.nx() == 4);
  REQUIRE(g.nt() == 3);
  CHECK(g.lon_deg.front() == -10.0);
  CHECK(g.time_s[0] == kUnix1950 + 613608.0 * 3600.0);
  for (std::size_t t = 0; t < 3; ++t)
    for (std::size_t k = 0; k < 2; ++k)
      for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t i = 0; i < 4; ++i) {
          const std::size_t n = g.index(t, k, j, i);
          if ((i == 0 && j == 0) || (i == 3 && j == 2)) {
            CHECK(std::isnan(g.u_mps[n]));  // a point missing in v is missing in u as well
            CHECK(std::isnan(g.v_mps[n]));
          } else {
            CHECK(g.u_mps[n] == as_float(known_u(t, k, j, i)));
            CHECK(g.v_mps[n] == as_float(known_v(t, k, j, i)));
          }
        }
}

TEST_CASE("Any dimension order and oddly named coordinates are identified by their attributes",
          "[layout]") {
  TempDir dir;
  const std::string path = dir.file("odd.nc");
  FileSpec s;
  s.dims = {{"ex", 5}, {"why", 4}, {"zed", 3}, {"tee", 2}};
  s.vars.push_back(coord("ex", "ex", range(10.0, 0.25, 5), {{"axis", "X"}}));
  s.vars.push_back(coord("why", "why", range(-5.0, 0.25, 4), {{"axis", "Y"}}));
  s.vars.push_back(coord("zed", "zed", {5.0, 10.0, 20.0}, {{"axis", "Z"}, {"units", "meters"}}));
  s.vars.push_back(coord("tee", "tee", {0.0, 30.0},
                         {{"axis", "T"}, {"units", "minutes since 2000-01-01T00:00:00Z"}}));
  const std::vector<std::string> dims{"ex", "why", "zed", "tee"};  // lon fastest is last here
  for (int c = 0; c < 2; ++c) {
    VarSpec v;
    v.name = c == 0 ? "east" : "north";
    v.type = NC_DOUBLE;
    v.dims = dims;
    v.text = {{"units", "meter/second"},
              {"standard_name", c == 0 ? "surface_eastward_sea_water_velocity"
                                       : "surface_northward_sea_water_velocity"}};
    v.data = generate(s, dims, [c](const Index& x) {
      const auto f = c == 0 ? known_u : known_v;
      return f(x.at("tee"), x.at("zed"), x.at("why"), x.at("ex"));
    });
    s.vars.push_back(v);
  }
  write_file(path, s);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.nx() == 5);
  REQUIRE(g.ny() == 4);
  REQUIRE(g.nz() == 3);
  REQUIRE(g.nt() == 2);
  CHECK(g.time_s[1] == kUnix2000 + 1800.0);
  for (std::size_t t = 0; t < 2; ++t)
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t i = 0; i < 5; ++i) {
          CHECK(g.u_mps[g.index(t, k, j, i)] == as_float(known_u(t, k, j, i)));
          CHECK(g.v_mps[g.index(t, k, j, i)] == as_float(known_v(t, k, j, i)));
        }
}

TEST_CASE("A surface variable without depth or time dimensions reads as one level and one slice",
          "[layout]") {
  TempDir dir;
  const std::string path = dir.file("surface.nc");
  FileSpec s;
  s.dims = {{"lon", 3}, {"lat", 2}};
  s.vars.push_back(coord("lat", "lat", {1.0, 2.0}, {{"units", "degrees_north"}}));
  s.vars.push_back(coord("lon", "lon", {5.0, 6.0, 7.0}, {{"units", "degrees_east"}}));
  VarSpec t;
  t.name = "time";
  t.dims = {};
  t.text = {{"units", "days since 2000-01-01"}, {"standard_name", "time"}};
  t.data = {2.0};
  s.vars.push_back(t);
  for (int c = 0; c < 2; ++c) {
    VarSpec v;
    v.name = c == 0 ? "u" : "v";
    v.type = NC_FLOAT;
    v.dims = {"lon", "lat"};  // transposed 2-D
    v.text = {{"units", "cm/s"}, {"coordinates", "time"}};
    v.data = generate(s, v.dims, [c](const Index& x) {
      return (c == 0 ? 10.0 : -10.0) * static_cast<double>(x.at("lon") + 3 * x.at("lat"));
    });
    s.vars.push_back(v);
  }
  write_file(path, s);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.nx() == 3);
  REQUIRE(g.ny() == 2);
  REQUIRE(g.nz() == 1);
  REQUIRE(g.nt() == 1);
  CHECK(g.depth_m[0] == 0.0);
  CHECK(g.time_s[0] == kUnix2000 + 2.0 * 86400.0);  // from the scalar time coordinate
  for (std::size_t j = 0; j < 2; ++j)
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(g.u_mps[g.index(0, 0, j, i)] == as_float(0.1 * static_cast<double>(i + 3 * j)));
      CHECK(g.v_mps[g.index(0, 0, j, i)] == as_float(-0.1 * static_cast<double>(i + 3 * j)));
    }
}

TEST_CASE("Several variables with one standard name are told apart by the usual names",
          "[layout]") {
  TempDir dir;
  const std::string path = dir.file("merged.nc");
  FileSpec s = plain_file();
  s.var("u").name = "uo";
  s.var("uo").text["standard_name"] = "eastward_sea_water_velocity";
  VarSpec tide = s.var("uo");
  tide.name = "utotal";
  for (double& x : tide.data) x = 1.0;
  s.vars.push_back(tide);
  write_file(path, s);
  CHECK(read_forecast(path).u_mps[0] == as_float(known_u(0, 0, 0, 0)));  // uo, not utotal

  s.var("uo").name = "ua";
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }), Contains("ambiguous") &&
                                                         Contains("ua, utotal") &&
                                                         Contains("eastward_sea_water_velocity"));
}

TEST_CASE("A repeated seam column (-180 and 180) is dropped", "[layout]") {
  TempDir dir;
  const std::string path = dir.file("seam.nc");
  FileSpec s = plain_file();
  s.var("lon").data = {-180.0, -90.0, 0.0, 90.0, 180.0};
  write_file(path, s);
  const ForecastGrid g = read_forecast(path);
  CHECK(g.lon_deg == std::vector<double>{-180.0, -90.0, 0.0, 90.0});
  CHECK(g.u_mps[g.index(1, 2, 3, 3)] == as_float(known_u(1, 2, 3, 3)));
  CHECK(g.u_mps.size() == 2 * 3 * 4 * 4);
}

TEST_CASE("A descending latitude axis is flipped together with the data", "[layout]") {
  TempDir dir;
  const std::string path = dir.file("descending.nc");
  FileSpec s = plain_file();
  s.var("lat").data = {41.5, 41.0, 40.5, 40.0};  // file row j holds what plain_file has at 3-j
  write_file(path, s);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.lat_deg == std::vector<double>{40.0, 40.5, 41.0, 41.5});
  for (std::size_t t = 0; t < 2; ++t)
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t i = 0; i < 5; ++i)
          CHECK(g.u_mps[g.index(t, k, j, i)] == as_float(known_u(t, k, 3 - j, i)));

  SECTION("and a subset of it picks the right rows") {
    ForecastReadOptions o;
    o.lat_min_deg = 41.2;
    o.lat_max_deg = 41.6;  // inside: 41.5; margin: 41.0
    const ForecastGrid sub = read_forecast(path, o);
    REQUIRE(sub.lat_deg == std::vector<double>{41.0, 41.5});
    for (std::size_t j = 0; j < 2; ++j)
      CHECK(sub.u_mps[sub.index(1, 2, j, 4)] == as_float(known_u(1, 2, 1 - j, 4)));
  }
}

TEST_CASE("Heights with positive up become depths positive down, in ascending order", "[layout]") {
  TempDir dir;
  const std::string path = dir.file("heights.nc");
  FileSpec s = plain_file();
  s.var("depth").data = {-30.0, -10.0, 0.0};
  s.var("depth").text = {{"units", "m"}, {"positive", "up"}};
  write_file(path, s);

  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.depth_m == std::vector<double>{0.0, 10.0, 30.0});
  CHECK(g.u_mps[g.index(0, 0, 1, 1)] == as_float(known_u(0, 2, 1, 1)));
  CHECK(g.u_mps[g.index(0, 2, 1, 1)] == as_float(known_u(0, 0, 1, 1)));
}

TEST_CASE("Velocities in cm/s are converted to m/s", "[units]") {
  TempDir dir;
  const std::string path = dir.file("cms.nc");
  FileSpec s = plain_file();
  for (const char* name : {"u", "v"}) {
    s.var(name).text["units"] = "cm s-1";
    for (double& x : s.var(name).data) x *= 100.0;
  }
  write_file(path, s);
  const ForecastGrid g = read_forecast(path);
  CHECK(g.u_mps[g.index(1, 2, 3, 4)] ==
        as_float(static_cast<double>(as_float(known_u(1, 2, 3, 4) * 100.0)) * 0.01));
}

TEST_CASE("Velocity units that are unknown or missing are rejected naming variable and unit",
          "[units]") {
  TempDir dir;
  const std::string path = dir.file("knots.nc");
  FileSpec s = plain_file();
  SECTION("unknown") {
    s.var("u").text["units"] = "knots";
    write_file(path, s);
    const std::string msg = error_of([&] { read_forecast(path); });
    CHECK_THAT(msg, Contains(path) && Contains("u:units") && Contains("'knots'"));
  }
  SECTION("missing") {
    s.var("v").text.erase("units");
    write_file(path, s);
    const std::string msg = error_of([&] { read_forecast(path); });
    CHECK_THAT(msg, Contains(path) && Contains("v:units") && Contains("missing"));
  }
}

TEST_CASE("valid_range on packed values marks out-of-range data missing", "[units]") {
  TempDir dir;
  const std::string path = dir.file("valid.nc");
  FileSpec s = plain_file();
  for (const char* name : {"u", "v"}) {
    s.var(name).type = NC_SHORT;
    s.var(name).num = {{"scale_factor", NC_FLOAT, {0.001}}, {"valid_range", NC_SHORT, {-500, 500}}};
    for (double& x : s.var(name).data) x = std::round(x * 1000.0);
  }
  write_file(path, s);
  const ForecastGrid g = read_forecast(path);
  for (std::size_t n = 0; n < g.u_mps.size(); ++n) {
    const double raw_u = s.var("u").data[n];
    const double raw_v = s.var("v").data[n];
    if (std::abs(raw_u) > 500 || std::abs(raw_v) > 500) {
      CHECK(std::isnan(g.u_mps[n]));
    } else {
      CHECK(g.u_mps[n] == as_float(raw_u * static_cast<double>(0.001f)));
    }
  }
}

TEST_CASE("Error standard deviation variables are read on the velocity grid", "[layout]") {
  TempDir dir;
  const std::string path = dir.file("errors.nc");
  FileSpec s = plain_file();
  for (const char* name : {"u_std", "v_std"}) {
    VarSpec e = s.var("u");
    e.name = name;
    for (double& x : e.data) x = std::abs(x) * 0.5;
    s.vars.push_back(e);
  }
  write_file(path, s);
  ForecastReadOptions o;
  o.u_err_var = "u_std";
  o.v_err_var = "v_std";
  const ForecastGrid g = read_forecast(path, o);
  REQUIRE(g.u_err_mps.size() == g.u_mps.size());
  CHECK(g.u_err_mps[g.index(1, 1, 1, 1)] == as_float(std::abs(known_u(1, 1, 1, 1)) * 0.5));
  CHECK(g.v_err_mps[g.index(0, 2, 3, 0)] == as_float(std::abs(known_u(0, 2, 3, 0)) * 0.5));

  o.v_err_var = "nope";
  CHECK_THAT(error_of([&] { read_forecast(path, o); }), Contains("nope") && Contains("not found"));
}

// ---------------------------------------------------------------------------------------------
// CF time
// ---------------------------------------------------------------------------------------------

TEST_CASE("CF time units give seconds per unit and the reference epoch in unix seconds", "[time]") {
  using P = std::pair<double, double>;
  CHECK(parse_cf_time_units("hours since 2000-01-01 00:00:00") == P{3600.0, kUnix2000});
  CHECK(parse_cf_time_units("hours since 2000-01-01") == P{3600.0, kUnix2000});
  CHECK(parse_cf_time_units("days since 1950-01-01") == P{86400.0, kUnix1950});
  CHECK(parse_cf_time_units("seconds since 1970-01-01T00:00:00Z") == P{1.0, 0.0});
  CHECK(parse_cf_time_units("  Hours Since 2000-1-1 0:0:0  ") == P{3600.0, kUnix2000});
  CHECK(parse_cf_time_units("minutes since 2020-02-29 12:30:15.5") == P{60.0, 1582979415.5});
  CHECK(parse_cf_time_units("days since 1900-12-31 00:00:00") == P{86400.0, -2177539200.0});
  CHECK(parse_cf_time_units("d since 2000-01-01 UTC") == P{86400.0, kUnix2000});
  CHECK(parse_cf_time_units("s since 2000-01-01T00:00:00.000000000") == P{1.0, kUnix2000});
  for (const char* unit : {"s", "sec", "secs", "second", "seconds"})
    CHECK(parse_cf_time_units(std::string(unit) + " since 1970-01-01").first == 1.0);
  for (const char* unit : {"min", "mins", "minute", "minutes"})
    CHECK(parse_cf_time_units(std::string(unit) + " since 1970-01-01").first == 60.0);
  for (const char* unit : {"h", "hr", "hrs", "hour", "hours"})
    CHECK(parse_cf_time_units(std::string(unit) + " since 1970-01-01").first == 3600.0);
  for (const char* unit : {"d", "day", "days"})
    CHECK(parse_cf_time_units(std::string(unit) + " since 1970-01-01").first == 86400.0);
}

TEST_CASE("CF time references honour time zone offsets", "[time]") {
  CHECK(parse_cf_time_units("hours since 2000-01-01 00:00:00 +02:00").second == kUnix2000 - 7200.0);
  CHECK(parse_cf_time_units("hours since 2000-01-01T02:00:00+02:00").second == kUnix2000);
  CHECK(parse_cf_time_units("hours since 2000-01-01T00:00:00Z").second == kUnix2000);
  CHECK(parse_cf_time_units("hrs since 2000-01-01T06:00:00+0530").second == 946686600.0);
  // The CF conventions' own example.
  CHECK(parse_cf_time_units("seconds since 1992-10-8 15:15:42.5 -6:00").second == 718578942.5);
  CHECK(parse_cf_time_units("hours since 2000-01-01 00:00 -06").second == kUnix2000 + 21600.0);
}

TEST_CASE("CF calendars that cannot be mapped to UTC are rejected", "[time]") {
  for (const char* cal :
       {"noleap", "365_day", "all_leap", "366_day", "360_day", "none", "martian"}) {
    CHECK_THROWS_WITH(parse_cf_time_units("days since 2000-01-01", cal), Contains(cal));
  }
  for (const char* cal : {"standard", "gregorian", "proleptic_gregorian", "", "Gregorian"})
    CHECK(parse_cf_time_units("days since 2000-01-01", cal).second == kUnix2000);
  // The standard calendar is Julian before 1582-10-15; proleptic_gregorian is not.
  const double gregorian_start = parse_cf_time_units("days since 1582-10-15").second;
  CHECK(parse_cf_time_units("days since 1582-10-04").second == gregorian_start - 86400.0);
  CHECK(parse_cf_time_units("days since 1582-10-04", "proleptic_gregorian").second ==
        gregorian_start - 11.0 * 86400.0);
  CHECK_THROWS_AS(parse_cf_time_units("days since 1582-10-10"), std::invalid_argument);
}

TEST_CASE("Malformed CF time units are rejected with a reason", "[time]") {
  CHECK_THROWS_WITH(parse_cf_time_units("months since 2000-01-01"), Contains("no fixed length"));
  CHECK_THROWS_WITH(parse_cf_time_units("years since 2000-01-01"), Contains("no fixed length"));
  CHECK_THROWS_WITH(parse_cf_time_units("fortnights since 2000-01-01"),
                    Contains("unknown time unit"));
  CHECK_THROWS_WITH(parse_cf_time_units("hours after 2000-01-01"), Contains("since"));
  CHECK_THROWS_WITH(parse_cf_time_units("hours since analysis"), Contains("year"));
  CHECK_THROWS_WITH(parse_cf_time_units("hours since 2000-13-01"), Contains("month"));
  CHECK_THROWS_WITH(parse_cf_time_units("hours since 2001-02-29"), Contains("day"));
  CHECK_THROWS_WITH(parse_cf_time_units("hours since 2000-01-01 25:00:00"),
                    Contains("time of day"));
  CHECK_THROWS_WITH(parse_cf_time_units("hours since 2000-01-01 00:00:00 CET"),
                    Contains("unexpected text"));
  CHECK_NOTHROW(parse_cf_time_units("hours since 2000-02-29"));
}

TEST_CASE("A time axis in a non-UTC calendar is refused naming the variable", "[time][bad]") {
  TempDir dir;
  const std::string path = dir.file("noleap.nc");
  FileSpec s = plain_file();
  s.var("time").text["calendar"] = "noleap";
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("time:calendar") && Contains("noleap"));
}

// ---------------------------------------------------------------------------------------------
// Series
// ---------------------------------------------------------------------------------------------

SyntheticForecastSpec series_spec(double start_hours, int ntimes, double u_mps,
                                  const std::string& run_time) {
  SyntheticForecastSpec spec;
  spec.layout = SyntheticForecastSpec::Layout::copernicus;
  spec.lon0_deg = -10.0;
  spec.lon1_deg = -9.0;
  spec.lat0_deg = 40.0;
  spec.lat1_deg = 41.0;
  spec.nlon = 3;
  spec.nlat = 3;
  spec.depths_m = {0.0, 20.0};
  spec.ntimes = ntimes;
  spec.dt_hours = 12.0;
  spec.time_units = "hours since 2020-01-01 00:00:00";
  spec.start_hours = start_hours;
  spec.velocity_mps = [u_mps](double, double, double, double) {
    return std::make_pair(u_mps, 0.0);
  };
  spec.run_time = run_time;
  return spec;
}

const double kUnix2020 = 1577836800.0;

TEST_CASE("Consecutive files of a series are joined in time", "[series]") {
  TempDir dir;
  const std::string a = dir.file("a.nc");
  const std::string b = dir.file("b.nc");
  write_synthetic_forecast(a, series_spec(0.0, 2, 0.1, ""));
  write_synthetic_forecast(b, series_spec(24.0, 3, 0.2, ""));
  const ForecastGrid g = read_forecast_series({a, b});
  REQUIRE(g.nt() == 5);
  CHECK(g.time_s == std::vector<double>{kUnix2020, kUnix2020 + 43200.0, kUnix2020 + 86400.0,
                                        kUnix2020 + 129600.0, kUnix2020 + 172800.0});
  CHECK(g.u_mps[g.index(1, 1, 2, 2)] == 0.1f);
  CHECK(g.u_mps[g.index(2, 0, 0, 0)] == 0.2f);
  CHECK(g.u_mps.size() == 5 * 2 * 3 * 3);
  CHECK(g.sources == std::vector<std::string>{a, b});
}

TEST_CASE("A newer forecast run replaces the overlapping times of an older one", "[series]") {
  TempDir dir;
  const std::string older = dir.file("run1.nc");
  const std::string newer = dir.file("run2.nc");
  SECTION("judged by the run time attribute, whatever the list order") {
    write_synthetic_forecast(older, series_spec(0.0, 5, 0.1, "2020-01-01 00:00:00"));   // 0..48 h
    write_synthetic_forecast(newer, series_spec(24.0, 5, 0.2, "2020-01-02 00:00:00"));  // 24..72 h
    const ForecastGrid g = read_forecast_series({newer, older});
    REQUIRE(g.nt() == 7);
    CHECK(g.time_s.front() == kUnix2020);
    CHECK(g.time_s.back() == kUnix2020 + 72.0 * 3600.0);
    for (std::size_t t = 0; t < 7; ++t)
      CHECK(g.u_mps[g.index(t, 0, 1, 1)] == (t < 2 ? 0.1f : 0.2f));
    CHECK(g.sources == std::vector<std::string>{older, newer});
  }
  SECTION("judged by list order when the files carry no run time") {
    write_synthetic_forecast(older, series_spec(0.0, 5, 0.1, ""));
    write_synthetic_forecast(newer, series_spec(24.0, 5, 0.2, ""));
    const ForecastGrid later_wins = read_forecast_series({older, newer});
    CHECK(later_wins.u_mps[later_wins.index(3, 0, 0, 0)] == 0.2f);
    const ForecastGrid reversed = read_forecast_series({newer, older});
    REQUIRE(reversed.nt() == 7);
    // `older` is last in the list, so it is the newer run: it keeps 0..48 h.
    CHECK(reversed.u_mps[reversed.index(4, 0, 0, 0)] == 0.1f);
    CHECK(reversed.u_mps[reversed.index(5, 0, 0, 0)] == 0.2f);
  }
  SECTION("HYCOM runs are judged by tau:time_origin") {
    SyntheticForecastSpec s1 = series_spec(0.0, 5, 0.1, "2020-01-01 00:00:00");
    SyntheticForecastSpec s2 = series_spec(24.0, 5, 0.2, "2020-01-02 00:00:00");
    s1.layout = s2.layout = SyntheticForecastSpec::Layout::hycom;
    write_synthetic_forecast(older, s1);
    write_synthetic_forecast(newer, s2);
    const ForecastGrid g = read_forecast_series({newer, older});
    CHECK(g.u_mps[g.index(2, 0, 0, 0)] == as_float(200 * static_cast<double>(0.001f)));
    CHECK(g.u_mps[g.index(1, 0, 0, 0)] == as_float(100 * static_cast<double>(0.001f)));
  }
}

TEST_CASE("Files of a series on different grids are rejected naming both files", "[series][bad]") {
  TempDir dir;
  const std::string a = dir.file("a.nc");
  const std::string b = dir.file("b.nc");
  write_synthetic_forecast(a, series_spec(0.0, 2, 0.1, ""));
  SyntheticForecastSpec other = series_spec(24.0, 2, 0.1, "");
  other.nlon = 4;
  write_synthetic_forecast(b, other);
  CHECK_THAT(error_of([&] {
               read_forecast_series({a, b});
             }),
             Contains(a) && Contains(b) && Contains("longitude"));
  CHECK_THROWS_AS(read_forecast_series({}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Bad input: every one a ForecastError naming the file and what is wrong
// ---------------------------------------------------------------------------------------------

TEST_CASE("A truncated file is reported, not read", "[bad]") {
  TempDir dir;
  for (auto layout :
       {SyntheticForecastSpec::Layout::hycom, SyntheticForecastSpec::Layout::copernicus}) {
    const std::string path = dir.file("truncated.nc");
    SyntheticForecastSpec spec = series_spec(0.0, 4, 0.1, "");
    spec.layout = layout;
    spec.nlon = spec.nlat = 20;
    write_synthetic_forecast(path, spec);
    const auto size = fs::file_size(path);
    SECTION(std::string(layout == SyntheticForecastSpec::Layout::hycom ? "classic" : "netCDF-4") +
            " file cut in half") {
      fs::resize_file(path, size / 2);
      const std::string msg = error_of([&] { read_forecast(path); });
      CHECK_THAT(msg, Contains(path) && (Contains("truncated") || Contains("cannot open")));
    }
    if (layout == SyntheticForecastSpec::Layout::hycom) {
      SECTION("classic file missing only its last bytes") {
        fs::resize_file(path, size - 1);
        CHECK_THAT(
            error_of([&] { read_forecast(path); }),
            Contains(path) && Contains("truncated: the file has " + std::to_string(size - 1)));
      }
      SECTION("the intact classic file reads") { CHECK(read_forecast(path).nt() == 4); }
    }
  }
}

TEST_CASE("The classic size check accepts intact files and catches a missing last byte", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("classic.nc");
  for (int format : {0, NC_64BIT_OFFSET, NC_64BIT_DATA}) {
    for (const char* unlimited : {"", "time"}) {
      FileSpec s = plain_file();
      s.format = format;
      s.unlimited = unlimited;  // record variables: time, u and v (padded records)
      s.var("u").type = NC_SHORT;
      for (double& x : s.var("u").data) x = std::round(x * 100.0);
      s.var("u").text["units"] = "cm/s";
      write_file(path, s);
      INFO("format " << format << ", unlimited '" << unlimited << "'");
      CHECK(read_forecast(path).u_mps.size() == 2 * 3 * 4 * 5);
      fs::resize_file(path, fs::file_size(path) - 1);
      CHECK_THAT(error_of([&] { read_forecast(path); }), Contains("truncated"));
    }
  }
}

/// A CDF-1 file by hand: dimension x (2), variable u(x) of type `u_type` (6 is NC_DOUBLE) with
/// `natts` attributes declared and none written (0: well formed), then u's 16 bytes.
std::string classic_bytes(std::uint32_t u_type, std::uint32_t natts = 0) {
  std::string b;
  auto u32 = [&](std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) b.push_back(static_cast<char>((v >> shift) & 0xFF));
  };
  b += "CDF";
  b.push_back('\x01');
  u32(0);                                   // numrecs
  u32(0x0A); u32(1); u32(1); b.append("x\0\0\0", 4); u32(2);  // dimensions: x = 2
  u32(0); u32(0);                           // no global attributes
  u32(0x0B); u32(1); u32(1); b.append("u\0\0\0", 4);       // variables: u
  u32(1); u32(0);                           // u(x)
  u32(natts == 0 ? 0 : 0x0C); u32(natts);   // u's attributes
  u32(u_type); u32(16);                     // type, vsize
  u32(static_cast<std::uint32_t>(b.size() + 4));  // begin: right after the header
  b.append(16, '\0');
  return b;
}

TEST_CASE("A classic header netCDF-C would crash or choke on is a ForecastError, not a crash", "[bad]") {
  // Fuzzing findings (docs/hardening.md): netCDF-C 4.9.0's nc_open divides by the size of a
  // variable's type, 0 for NC_STRING (12) in a classic file: SIGFPE, which killed the daemon
  // on one corrupt forecast file (ncdump crashes the same way). And it allocates whatever
  // count a header gives before reading what it counts.
  TempDir dir;
  const std::string path = dir.file("corrupt_header.nc");
  std::ofstream(path, std::ios::binary) << classic_bytes(6);
  CHECK_THAT(error_of([&] { read_forecast(path); }), !Contains("not a valid netCDF file"));  // well formed
  for (std::uint32_t type : {12u, 0u, 7u, 1000u}) {
    INFO("type " << type);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << classic_bytes(type);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("not a valid netCDF file") &&
                   Contains("variable type " + std::to_string(type) + " does not exist in the CDF-1 format"));
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << classic_bytes(6, 0x40000000u);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains("attribute count 1073741824 does not fit in the file's"));
}

TEST_CASE("Longitudes far beyond any turn are an error, not an endless normalisation", "[bad]") {
  // Fuzzing finding (fuzz_netcdf, an hour's run; docs/hardening.md): a longitude of -1e300 (a
  // bad scale_factor does it) made the reader add 360 for ever, hanging plan and daemon alike.
  TempDir dir;
  const std::string path = dir.file("huge_lon.nc");
  // Narrow grids far out: 1e17 is 2.8e14 turns of 360 from anything (spacing 16, one ulp there).
  for (const std::vector<double>& lon :
       {std::vector<double>{-1e17, -1e17 + 16, -1e17 + 32, -1e17 + 48, -1e17 + 64},
        std::vector<double>{1e17, 1e17 + 16, 1e17 + 32, 1e17 + 48, 1e17 + 64},
        std::vector<double>{-2000.0, -1999.5, -1999.0, -1998.5, -1998.0}}) {
    FileSpec s = plain_file();
    s.var("lon").data = lon;
    write_file(path, s);
    INFO("lon " << lon.front() << " .. " << lon.back());
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("lon") && Contains("are not degrees east"));
    ForecastReadOptions o;
    o.lon_min_deg = -69.5;
    o.lon_max_deg = -68.5;
    CHECK_THAT(error_of([&] { read_forecast(path, o); }), Contains("are not degrees east"));
  }
  // Wide ones are refused by their span, as before.
  FileSpec wide = plain_file();
  wide.var("lon").data = {-1e300, -69.5, -69.0, -68.5, -68.0};
  write_file(path, wide);
  CHECK_THAT(error_of([&] { read_forecast(path); }), Contains("more than 360"));
  // A grid a turn or two away is still read (0..360 and -540.. conventions exist).
  FileSpec s = plain_file();
  s.var("lon").data = {290.0, 290.5, 291.0, 291.5, 292.0};
  write_file(path, s);
  CHECK(read_forecast(path).lon_deg.size() == 5);
}

TEST_CASE("A classic file cut inside its header is a ForecastError, at every cut", "[bad]") {
  // Fuzzing finding (fuzz_netcdf, an hour's run; docs/hardening.md): a 154-byte file whose
  // header runs past its end made netCDF-C 4.9's nc_open take what lay beyond for a name length
  // and ask for 3.5 GB. Every cut of a well-formed header must be refused before nc_open.
  TempDir dir;
  const std::string path = dir.file("cut_header.nc");
  const std::string whole = classic_bytes(6);
  const std::size_t header = whole.size() - 16;  // the data are the last 16 bytes
  for (std::size_t n = 4; n < header; ++n) {
    INFO("cut at byte " << n << " of a " << header << "-byte header");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << whole.substr(0, n);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("not a valid netCDF file") &&
                   (Contains("the header is cut: it describes more than the file's " + std::to_string(n) + " bytes hold") ||
                    Contains("does not fit in the file's " + std::to_string(n) + " bytes")));
  }
  // The finding itself, as the fuzzer saved it.
  const unsigned char found[] = {
      0x43, 0x44, 0x46, 0x01, 0, 0, 0, 0, 0, 0, 0, 0x0a, 0, 0, 0, 0x04, 0, 0, 0, 0x04, 't', 'i', 'm', 'e',
      0, 0, 0, 0x02, 0, 0, 0, 0x74};
  std::string bytes(reinterpret_cast<const char*>(found), sizeof found);
  bytes.append(116, 'x');
  bytes.append("\x00\x00\xd0\x28", 4);  // its length; the file ends before the next name
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  CHECK_THAT(error_of([&] { read_forecast(path); }), Contains("the header is cut"));
}

TEST_CASE("A file that is not netCDF is reported", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("notes.nc");
  std::ofstream(path) << "this is not a forecast\n";
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("cannot open as netCDF"));
  CHECK_THAT(error_of([&] { read_forecast(dir.file("absent.nc")); }), Contains("absent.nc"));
}

TEST_CASE("Missing velocity variables are reported with the names searched", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("novel.nc");
  FileSpec s = plain_file();
  s.var("u").name = "speed";
  write_file(path, s);
  const std::string msg = error_of([&] { read_forecast(path); });
  CHECK_THAT(msg, Contains(path) && Contains("eastward velocity") &&
                      Contains("eastward_sea_water_velocity") && Contains("water_u") &&
                      Contains("uo"));
  ForecastReadOptions o;
  o.u_var = "speed";
  CHECK(read_forecast(path, o).nx() == 5);  // an override finds it
  o.u_var = "zonal";
  CHECK_THAT(error_of([&] { read_forecast(path, o); }), Contains("zonal") && Contains("not found"));
}

TEST_CASE("u and v of different shapes are reported", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("shapes.nc");
  FileSpec s = plain_file();
  VarSpec& v = s.var("v");
  v.dims = {"time", "lat", "lon"};
  v.data.resize(2 * 4 * 5);
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("v: shape mismatch") && Contains("depth=3"));
}

TEST_CASE("A coordinate that is not strictly monotonic is reported by name", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("zigzag.nc");
  FileSpec s = plain_file();
  SECTION("out of order") {
    s.var("lon").data = {-70.0, -69.5, -69.8, -68.5, -68.0};
    write_file(path, s);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("lon: coordinate is not strictly monotonic"));
  }
  SECTION("repeated") {
    s.var("time").data = {6.0, 6.0};
    write_file(path, s);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("time: repeated coordinate value"));
  }
  SECTION("crossing the seam twice, or zig-zagging across it") {
    s.var("lon").data = {179.0, 179.5, -180.0, 179.8, -179.0};
    write_file(path, s);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("lon: longitudes jump by more than 180 degrees twice") &&
                   Contains("from 179.5 to -180 at index 1") && Contains("from -180 to 179.8 at index 2"));
    s.var("lon").data = {179.0, 179.5, -180.0, -179.5, -179.8};
    write_file(path, s);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("lon: longitudes cross the seam from 179.5 to -180") &&
                   Contains("not strictly monotonic once unwrapped"));
  }
}

TEST_CASE("A file whose velocities are all fill values is reported", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("land.nc");
  FileSpec s = plain_file();
  for (const char* name : {"u", "v"}) {
    s.var(name).num = {{"_FillValue", NC_FLOAT, {-999.0}}};
    for (double& x : s.var(name).data) x = -999.0;
  }
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("u: contains no valid data"));
}

TEST_CASE("A NaN among the coordinates is reported", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("nan.nc");
  FileSpec s = plain_file();
  s.var("lat").data[2] = kNaN;
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("lat: coordinate value 2 is nan"));
}

TEST_CASE("An empty dimension is reported", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("empty.nc");
  FileSpec s = plain_file();
  s.dims[0].second = 0;  // unlimited time with no records
  for (auto& v : s.vars) v.data.clear();
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("dimension 'time' is empty"));
}

TEST_CASE("A velocity with an unrecognised dimension is reported", "[bad]") {
  TempDir dir;
  const std::string path = dir.file("ensemble.nc");
  FileSpec s = plain_file();
  s.dims.push_back({"member", 3});
  for (const char* name : {"u", "v"}) {
    s.var(name).dims.insert(s.var(name).dims.begin(), "member");
    const auto one = s.var(name).data;
    s.var(name).data.clear();
    for (int m = 0; m < 3; ++m)
      s.var(name).data.insert(s.var(name).data.end(), one.begin(), one.end());
  }
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("unrecognised dimension 'member' (length 3)"));
}

TEST_CASE("An implausible speed (an undeclared fill value) is reported, not planned with",
          "[bad]") {
  TempDir dir;
  const std::string path = dir.file("undeclared.nc");
  FileSpec s = plain_file();
  s.var("u").data[7] = -9999.0;
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("u: implausible velocity -9999"));
}

TEST_CASE("A curvilinear grid with 2-D latitude and longitude is refused", "[bad][unsupported]") {
  TempDir dir;
  const std::string path = dir.file("curvilinear.nc");
  FileSpec s;
  s.dims = {{"time", 1}, {"y", 3}, {"x", 4}};
  s.vars.push_back(coord("time", "time", {0.0}, {{"units", "hours since 2000-01-01"}}));
  for (const char* name : {"lat", "lon"}) {
    VarSpec c;
    c.name = name;
    c.dims = {"y", "x"};
    c.text = {{"units", name[1] == 'a' ? "degrees_north" : "degrees_east"}};
    c.data = generate(s, c.dims,
                      [](const Index& x) { return static_cast<double>(x.at("x") + x.at("y")); });
    s.vars.push_back(c);
  }
  for (const char* name : {"u", "v"}) {
    VarSpec v;
    v.name = name;
    v.type = NC_FLOAT;
    v.dims = {"time", "y", "x"};
    v.text = {{"units", "m/s"}, {"coordinates", "lon lat"}};
    v.data.assign(12, 0.1);
    s.vars.push_back(v);
  }
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains(path) && Contains("unsupported layout: curvilinear grid") &&
                 Contains("'lon' is 2-D"));
  // Without a coordinates attribute the 2-D coordinates are still found.
  for (const char* name : {"u", "v"}) s.var(name).text.erase("coordinates");
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }), Contains("curvilinear grid"));
}

TEST_CASE("A staggered grid is refused", "[bad][unsupported]") {
  TempDir dir;
  const std::string path = dir.file("staggered.nc");
  SECTION("ROMS-style xi_u/eta_v dimensions") {
    FileSpec s;
    s.dims = {{"ocean_time", 1}, {"eta_u", 3}, {"xi_u", 3}, {"eta_v", 2}, {"xi_v", 4}};
    s.vars.push_back(
        coord("ocean_time", "ocean_time", {0.0}, {{"units", "seconds since 2000-01-01"}}));
    VarSpec u;
    u.name = "u";
    u.type = NC_FLOAT;
    u.dims = {"ocean_time", "eta_u", "xi_u"};
    u.text = {{"units", "meter second-1"}};
    u.data.assign(9, 0.0);
    VarSpec v = u;
    v.name = "v";
    v.dims = {"ocean_time", "eta_v", "xi_v"};
    v.data.assign(8, 0.0);
    s.vars = {s.vars[0], u, v};
    write_file(path, s);
    CHECK_THAT(error_of([&] { read_forecast(path); }),
               Contains(path) && Contains("u: unsupported layout: staggered") && Contains("eta_u"));
  }
  SECTION("u and v on different longitude coordinates") {
    FileSpec s = plain_file();
    s.dims.push_back({"lon_u", 5});
    s.vars.push_back(coord("lon_u", "lon_u", {-69.75, -69.25, -68.75, -68.25, -67.75},
                           {{"units", "degrees_east"}}));
    s.var("u").dims[3] = "lon_u";
    write_file(path, s);
    CHECK_THAT(
        error_of([&] { read_forecast(path); }),
        Contains(path) && Contains("unsupported layout: staggered grid") && Contains("'lon_u'"));
  }
}

TEST_CASE("A rotated pole grid is refused", "[bad][unsupported]") {
  TempDir dir;
  const std::string path = dir.file("rotated.nc");
  FileSpec s = plain_file();
  VarSpec crs;
  crs.name = "rotated_pole";
  crs.type = NC_INT;
  crs.text = {{"grid_mapping_name", "rotated_latitude_longitude"}};
  s.vars.push_back(crs);
  s.var("u").text["grid_mapping"] = "rotated_pole";
  write_file(path, s);
  CHECK_THAT(error_of([&] { read_forecast(path); }), Contains(path) &&
                                                         Contains("u: unsupported layout") &&
                                                         Contains("rotated_latitude_longitude"));
}

// ---------------------------------------------------------------------------------------------
// Subsetting
// ---------------------------------------------------------------------------------------------

/// A regular grid: lon lon0 + i (nx points), lat 0..ny-1, 5 depths, 10 hourly times.
FileSpec grid_file(double lon0, std::size_t nx, std::size_t ny) {
  FileSpec s;
  s.dims = {{"time", 10}, {"depth", 5}, {"lat", ny}, {"lon", nx}};
  s.vars.push_back(
      coord("time", "time", range(0.0, 1.0, 10), {{"units", "hours since 2000-01-01"}}));
  s.vars.push_back(coord("depth", "depth", {0.0, 10.0, 20.0, 50.0, 100.0},
                         {{"units", "m"}, {"positive", "down"}}));
  s.vars.push_back(coord("lat", "lat", range(0.0, 1.0, ny), {{"units", "degrees_north"}}));
  s.vars.push_back(coord("lon", "lon", range(lon0, 1.0, nx), {{"units", "degrees_east"}}));
  const std::vector<std::string> dims{"time", "depth", "lat", "lon"};
  for (int c = 0; c < 2; ++c) {
    VarSpec v;
    v.name = c == 0 ? "u" : "v";
    v.type = NC_FLOAT;
    v.dims = dims;
    v.text = {{"units", "m/s"}};
    v.data = generate(s, dims, [c](const Index& x) {
      return (c == 0 ? 1.0 : -1.0) *
             (0.001 * static_cast<double>(x.at("lon")) + 0.01 * static_cast<double>(x.at("lat")) +
              0.1 * static_cast<double>(x.at("depth")) + 0.2 * static_cast<double>(x.at("time")));
    });
    s.vars.push_back(v);
  }
  return s;
}

/// Checks that every point of `sub` holds the value `full` has at the same coordinates.
void check_same_values(const ForecastGrid& full, const ForecastGrid& sub) {
  auto find = [](const std::vector<double>& axis, double x, double period) {
    for (std::size_t i = 0; i < axis.size(); ++i) {
      const double d = period > 0 ? std::remainder(axis[i] - x, period) : axis[i] - x;
      if (std::abs(d) < 1e-9) return i;
    }
    FAIL("coordinate " << x << " not in the full grid");
    return std::size_t{0};
  };
  for (std::size_t t = 0; t < sub.nt(); ++t)
    for (std::size_t k = 0; k < sub.nz(); ++k)
      for (std::size_t j = 0; j < sub.ny(); ++j)
        for (std::size_t i = 0; i < sub.nx(); ++i) {
          const std::size_t n = full.index(
              find(full.time_s, sub.time_s[t], 0), find(full.depth_m, sub.depth_m[k], 0),
              find(full.lat_deg, sub.lat_deg[j], 0), find(full.lon_deg, sub.lon_deg[i], 360.0));
          REQUIRE(sub.u_mps[sub.index(t, k, j, i)] == full.u_mps[n]);
          REQUIRE(sub.v_mps[sub.index(t, k, j, i)] == full.v_mps[n]);
        }
}

TEST_CASE("A bounding box, depth limit and time window read only that region plus one cell",
          "[subset]") {
  TempDir dir;
  const std::string path = dir.file("region.nc");
  write_file(path, grid_file(0.0, 20, 10));
  const ForecastGrid full = read_forecast(path);
  ForecastReadOptions o;
  o.lon_min_deg = 5.5;
  o.lon_max_deg = 8.2;
  o.lat_min_deg = 2.0;
  o.lat_max_deg = 4.0;
  o.depth_max_m = 15.0;
  o.time_min_s = kUnix2000 + 2 * 3600.0;
  o.time_max_s = kUnix2000 + 4 * 3600.0;
  const ForecastGrid g = read_forecast(path, o);
  CHECK(g.lon_deg == std::vector<double>{5.0, 6.0, 7.0, 8.0, 9.0});
  CHECK(g.lat_deg == std::vector<double>{1.0, 2.0, 3.0, 4.0, 5.0});
  CHECK(g.depth_m == std::vector<double>{0.0, 10.0, 20.0});
  CHECK(g.time_s == std::vector<double>{kUnix2000 + 3600.0, kUnix2000 + 7200.0, kUnix2000 + 10800.0,
                                        kUnix2000 + 14400.0, kUnix2000 + 18000.0});
  CHECK(g.u_mps.size() == 5 * 3 * 5 * 5);
  check_same_values(full, g);

  SECTION("a box given in the other longitude convention") {
    const std::string west = dir.file("west.nc");
    write_file(west, grid_file(-80.0, 21, 10));  // -80..-60
    ForecastReadOptions w;
    w.lon_min_deg = 285.0;
    w.lon_max_deg = 290.0;
    const ForecastGrid gw = read_forecast(west, w);
    CHECK(gw.lon_deg == range(-76.0, 1.0, 8));
    check_same_values(read_forecast(west), gw);
  }
  SECTION("a box outside the file") {
    ForecastReadOptions far;
    far.lat_min_deg = 50.0;
    far.lat_max_deg = 51.0;
    CHECK_THAT(error_of([&] { read_forecast(path, far); }),
               Contains(path) && Contains("lat: latitude box") && Contains("does not overlap"));
  }
  SECTION("a time window after the forecast keeps its last slice") {
    ForecastReadOptions late;
    late.time_min_s = kUnix2000 + 100 * 3600.0;
    late.time_max_s = kUnix2000 + 200 * 3600.0;
    const ForecastGrid gl = read_forecast(path, late);
    CHECK(gl.time_s == std::vector<double>{kUnix2000 + 9 * 3600.0});
  }
  SECTION("inconsistent options") {
    ForecastReadOptions half;
    half.lon_min_deg = 3.0;
    CHECK_THROWS_AS(read_forecast(path, half), std::invalid_argument);
    ForecastReadOptions nan;
    nan.depth_max_m = kNaN;
    CHECK_THROWS_AS(read_forecast(path, nan), std::invalid_argument);
  }
}

TEST_CASE("A box across the seam of a global 0..360 file is read in two parts", "[subset]") {
  TempDir dir;
  const std::string path = dir.file("global.nc");
  write_file(path, grid_file(0.0, 360, 3));
  const ForecastGrid full = read_forecast(path);
  ForecastReadOptions o;
  o.lon_min_deg = -2.0;
  o.lon_max_deg = 2.0;
  const ForecastGrid g = read_forecast(path, o);
  CHECK(g.lon_deg == range(-3.0, 1.0, 7));
  check_same_values(full, g);
  o.lon_min_deg = 358.0;  // the same box in the file's own convention
  o.lon_max_deg = 2.0;
  CHECK(read_forecast(path, o).lon_deg == range(-3.0, 1.0, 7));
}

// ---------------------------------------------------------------------------------------------
// u and v in separate files (issue 11): a series pairs a u-file with the v-file of its times
// ---------------------------------------------------------------------------------------------

/// `s` without the variable `drop`: a file holding one velocity component.
FileSpec without(FileSpec s, const std::string& drop) {
  s.remove_var(drop);
  return s;
}

/// Same axes, and every value the same float (or NaN in both).
void check_identical(const ForecastGrid& a, const ForecastGrid& b) {
  CHECK(a.lon_deg == b.lon_deg);
  CHECK(a.lat_deg == b.lat_deg);
  CHECK(a.depth_m == b.depth_m);
  CHECK(a.time_s == b.time_s);
  auto same = [](const std::vector<float>& x, const std::vector<float>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!(x[i] == y[i] || (std::isnan(x[i]) && std::isnan(y[i])))) return false;
    return true;
  };
  CHECK(same(a.u_mps, b.u_mps));
  CHECK(same(a.v_mps, b.v_mps));
  CHECK(same(a.u_err_mps, b.u_err_mps));
  CHECK(same(a.v_err_mps, b.v_err_mps));
}

/// plain_file() as run `run` ("" = no run time) with times `times` (hours since 2000-01-01)
/// and velocities offset by `du`.
FileSpec run_file(const std::vector<double>& times, double du, const std::string& run) {
  FileSpec s = plain_file();
  s.var("time").data = times;
  for (const char* c : {"u", "v"})
    for (double& x : s.var(c).data) x += du;
  if (!run.empty()) s.global_text["bulletin_date"] = run;
  return s;
}

/// Writes `s` whole (name.nc) and split (name_u.nc, name_v.nc); returns the three paths.
std::tuple<std::string, std::string, std::string> write_split(const TempDir& dir,
                                                              const std::string& name,
                                                              const FileSpec& s) {
  const std::string whole = dir.file(name + ".nc"), u = dir.file(name + "_u.nc"),
                    v = dir.file(name + "_v.nc");
  write_file(whole, s);
  write_file(u, without(s, "v"));
  write_file(v, without(s, "u"));
  return {whole, u, v};
}

TEST_CASE("u and v in separate files read as one forecast, in either order", "[split]") {
  TempDir dir;
  FileSpec s = plain_file();
  s.var("u").data[7] = kNaN;  // missing in the u-file only: land for both components
  std::string whole, u, v;  // not a structured binding: lambdas capture them
  std::tie(whole, u, v) = write_split(dir, "a", s);
  const ForecastGrid ref = read_forecast(whole);
  REQUIRE(std::isnan(ref.v_mps[7]));
  for (const auto& files : {std::vector<std::string>{u, v}, std::vector<std::string>{v, u}}) {
    const ForecastGrid g = read_forecast_series(files);
    check_identical(ref, g);
    CHECK(g.sources == std::vector<std::string>{u, v});  // the u-file first
  }
  SECTION("a box, a depth limit and a time window read the same region of both files") {
    ForecastReadOptions o;
    o.lon_min_deg = 290.4;  // the other convention
    o.lon_max_deg = 291.1;
    o.lat_min_deg = 40.6;
    o.lat_max_deg = 40.9;
    o.depth_max_m = 5.0;
    o.time_min_s = o.time_max_s = kUnix2000;
    const ForecastGrid g = read_forecast_series({u, v}, o);
    check_identical(read_forecast(whole, o), g);
    CHECK(g.nx() == 4);
  }
  SECTION("names given with u_var and v_var, and error variables, each from its own file") {
    FileSpec e = s;
    for (const char* name : {"u_std", "v_std"}) {
      VarSpec x = e.var("u");
      x.name = name;
      for (double& y : x.data) y = std::isnan(y) ? 0.01 : std::abs(y) * 0.5;
      e.vars.push_back(x);
    }
    e.var("u").name = "zonal";
    e.var("v").name = "merid";
    write_file(whole, e);
    write_file(u, without(without(e, "merid"), "v_std"));
    write_file(v, without(without(e, "zonal"), "u_std"));
    ForecastReadOptions o;
    o.u_var = "zonal";
    o.v_var = "merid";
    o.u_err_var = "u_std";
    o.v_err_var = "v_std";
    const ForecastGrid g = read_forecast_series({v, u}, o);
    check_identical(read_forecast(whole, o), g);
    REQUIRE(!g.v_err_mps.empty());
    // A file of one component lacks the other's override: that is how it is told apart.
    CHECK_THAT(error_of([&] { read_forecast(u, o); }),
               Contains(u) && Contains("merid: variable not found (requested as the northward"));
  }
  SECTION("a file holding one component is no forecast on its own") {
    CHECK_THAT(error_of([&] { read_forecast(u); }),
               Contains(u) && Contains("northward velocity: no variable found"));
  }
  SECTION("forecast_series_time_span reads either component's times") {
    const auto span = meander::forecast_series_time_span({v});
    CHECK(span.first == kUnix2000);
    CHECK(span.second == kUnix2000 + 6 * 3600.0);
    CHECK(meander::forecast_series_time_span({u, v}) == span);
  }
}

TEST_CASE("Split pairs join in time as whole files do: a newer run replaces the overlap",
          "[split][series]") {
  TempDir dir;
  SECTION("judged by their run times, whatever the list order") {
    std::string a, a_u, a_v;  // not a structured binding: lambdas capture them
    std::tie(a, a_u, a_v) = write_split(dir, "a", run_file({0.0, 6.0}, 0.0, "2000-01-01 00:00:00"));
    std::string b, b_u, b_v;  // not a structured binding: lambdas capture them
    std::tie(b, b_u, b_v) = write_split(dir, "b", run_file({6.0, 12.0}, 0.25, "2000-01-01 06:00:00"));
    const ForecastGrid ref = read_forecast_series({a, b});
    REQUIRE(ref.nt() == 3);
    CHECK(ref.u_mps[ref.index(1, 0, 0, 0)] == as_float(known_u(0, 0, 0, 0) + 0.25));  // from b
    const ForecastGrid g = read_forecast_series({b_v, a_u, b_u, a_v});
    check_identical(ref, g);
    CHECK(g.sources == std::vector<std::string>{a_u, a_v, b_u, b_v});
    CHECK(g.run_time_s == ref.run_time_s);
    check_identical(ref, read_forecast_series({b_u, a, b_v}));  // a whole file and a pair
  }
  SECTION("judged by list order (of each pair's later file) without run times") {
    std::string a, a_u, a_v;  // not a structured binding: lambdas capture them
    std::tie(a, a_u, a_v) = write_split(dir, "a", run_file({0.0, 6.0}, 0.0, ""));
    std::string b, b_u, b_v;  // not a structured binding: lambdas capture them
    std::tie(b, b_u, b_v) = write_split(dir, "b", run_file({6.0, 12.0}, 0.25, ""));
    check_identical(read_forecast_series({a, b}), read_forecast_series({a_u, a_v, b_u, b_v}));
    check_identical(read_forecast_series({b, a}), read_forecast_series({b_u, b_v, a_v, a_u}));
    check_identical(read_forecast_series({a, b}), read_forecast_series({a_u, b_v, a_v, b_u}));
  }
}

TEST_CASE("A split forecast whose files do not pair is a ForecastError naming them and why",
          "[split][bad]") {
  TempDir dir;
  std::string a, a_u, a_v;  // not a structured binding: lambdas capture them
  std::tie(a, a_u, a_v) = write_split(dir, "a", run_file({0.0, 6.0}, 0.0, "2000-01-01 00:00:00"));
  std::string b, b_u, b_v;  // not a structured binding: lambdas capture them
  std::tie(b, b_u, b_v) = write_split(dir, "b", run_file({6.0, 12.0}, 0.25, "2000-01-01 06:00:00"));
  SECTION("a u-file without any v-file") {
    const std::string msg = error_of([&] { read_forecast_series({a_u}); });
    CHECK_THAT(msg, Contains(a_u + ": northward velocity: no variable found") &&
                        Contains("this file holds only the eastward velocity ('u')") &&
                        Contains("no other file of the series holds the northward velocity") &&
                        Contains("2 times 2000-01-01T00:00:00Z .. 2000-01-01T06:00:00Z"));
  }
  SECTION("a v-file among whole files") {
    CHECK_THAT(error_of([&] { read_forecast_series({b, a_v}); }),
               Contains(a_v + ": eastward velocity: no variable found") &&
                   Contains("holds only the northward velocity ('v')"));
  }
  SECTION("a u-file and a v-file of other times") {
    CHECK_THAT(error_of([&] { read_forecast_series({a_u, b_v}); }),
               Contains(a_u + ": northward velocity: not in this file") && Contains(b_v) &&
                   Contains("cannot be its partner: their times differ (2 times "
                            "2000-01-01T00:00:00Z .. 2000-01-01T06:00:00Z against 2 times "
                            "2000-01-01T06:00:00Z .. 2000-01-01T12:00:00Z)"));
  }
  SECTION("a u-file and a v-file of the same times but another run") {
    const std::string other = dir.file("other_run_v.nc");
    write_file(other, without(run_file({0.0, 6.0}, 0.0, "2000-01-01 06:00:00"), "u"));
    CHECK_THAT(error_of([&] { read_forecast_series({a_u, other}); }),
               Contains(a_u) && Contains(other) &&
                   Contains("their runs differ (run 2000-01-01T00:00:00Z against run "
                            "2000-01-01T06:00:00Z)"));
  }
  SECTION("a pair on different grids") {
    FileSpec moved = without(run_file({0.0, 6.0}, 0.0, "2000-01-01 00:00:00"), "u");
    for (double& y : moved.var("lat").data) y += 0.1;
    const std::string moved_v = dir.file("moved_v.nc");
    write_file(moved_v, moved);
    CHECK_THAT(error_of([&] { read_forecast_series({a_u, moved_v}); }),
               Contains(moved_v + ": latitude: grid differs from its eastward partner " + a_u) &&
                   Contains("must share one grid"));
  }
  SECTION("two u-files for the same times cannot be told apart") {
    const std::string twin = dir.file("a_u_again.nc");
    fs::copy_file(a_u, twin);
    CHECK_THAT(error_of([&] { read_forecast_series({a_u, twin, a_v}); }),
               Contains(a_v + ": v: holds only the northward velocity ('v'), and " + a_u + " and " +
                        twin + " both hold only the eastward velocity for its times") &&
                   Contains("cannot tell which one is its partner"));
    const std::string twin_v = dir.file("a_v_again.nc");
    fs::copy_file(a_v, twin_v);
    CHECK_THAT(error_of([&] { read_forecast_series({a_u, a_v, twin_v}); }),
               Contains(a_u + ": u: holds only the eastward velocity ('u'), and " + a_v + " and " +
                        twin_v + " both hold only the northward velocity"));
  }
  SECTION("a pair without a point where both components are valid") {
    FileSpec s = run_file({0.0, 6.0}, 0.0, "");
    for (std::size_t n = 0; n < s.var("u").data.size(); ++n)
      (n % 5 < 3 ? s.var("u") : s.var("v")).data[n] = kNaN;
    std::string w, w_u, w_v;  // not a structured binding: lambdas capture them
    std::tie(w, w_u, w_v) = write_split(dir, "disjoint", s);
    CHECK_THAT(error_of([&] { read_forecast_series({w_u, w_v}); }),
               Contains(w_u + ": u: has no valid value where " + w_v + " has a northward velocity"));
  }
}

TEST_CASE("group_forecast_series pairs files from their headers, listing lone ones", "[split]") {
  TempDir dir;
  std::string a, a_u, a_v;  // not a structured binding: lambdas capture them
  std::tie(a, a_u, a_v) = write_split(dir, "a", run_file({0.0, 6.0}, 0.0, ""));
  std::string b, b_u, b_v;  // not a structured binding: lambdas capture them
  std::tie(b, b_u, b_v) = write_split(dir, "b", run_file({6.0, 12.0}, 0.0, ""));
  const meander::ForecastSeriesGroups g = meander::group_forecast_series({a_u, b, a_v, b_v});
  CHECK(g.groups == std::vector<std::vector<std::string>>{{b}, {a_u, a_v}});
  CHECK(g.unpaired == std::vector<std::string>{b_v});
  const std::string twin = dir.file("twin.nc");
  fs::copy_file(a_u, twin);
  CHECK_THAT(error_of([&] { meander::group_forecast_series({a_u, twin, a_v}); }),
             Contains("cannot tell which one is its partner"));
  CHECK_THAT(error_of([&] { meander::group_forecast_series({dir.file("missing.nc")}); }),
             Contains("cannot open as netCDF"));
}

// ---------------------------------------------------------------------------------------------
// Regional longitude axes across the seam of their own convention (issue 11), written by
// python3-netcdf4 (tests/data/write_seam_forecast.py)
// ---------------------------------------------------------------------------------------------

#ifdef MEANDER_TEST_PYTHON
const char* const kSeamPython = MEANDER_TEST_PYTHON;
#else
const char* const kSeamPython = "";
#endif

/// Writes the seam file and its seamless twin of `kind`; false when python is missing.
bool write_seam_files(const std::string& kind, const std::string& seam, const std::string& plain) {
  if (std::string(kSeamPython).empty()) return false;
  const std::string cmd = std::string(kSeamPython) + " " + MEANDER_SEAM_WRITER + " " + kind + " " +
                          seam + " " + plain + " > /dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return true;
}

TEST_CASE("A global axis written from its middle (180 .. 359, 0 .. 179) reads as a global grid",
          "[seam]") {
  TempDir dir;
  const std::string plain = dir.file("global.nc"), rotated = dir.file("rotated.nc");
  FileSpec s = grid_file(0.0, 360, 3);
  write_file(plain, s);
  const std::vector<std::string> dims{"time", "depth", "lat", "lon"};
  for (double& x : s.var("lon").data) x = std::fmod(x + 180.0, 360.0);
  for (int c = 0; c < 2; ++c)
    s.var(c == 0 ? "u" : "v").data = generate(s, dims, [c](const Index& x) {
      const double i = static_cast<double>((x.at("lon") + 180) % 360);  // grid_file's value there
      return (c == 0 ? 1.0 : -1.0) * (0.001 * i + 0.01 * static_cast<double>(x.at("lat")) +
                                      0.1 * static_cast<double>(x.at("depth")) +
                                      0.2 * static_cast<double>(x.at("time")));
    });
  write_file(rotated, s);
  const ForecastGrid g = read_forecast(rotated);
  CHECK(g.lon_deg == range(-180.0, 1.0, 360));
  check_same_values(read_forecast(plain), g);
  for (const auto& [west, east] : {std::pair{-2.0, 2.0}, std::pair{178.0, 182.0}, std::pair{10.0, 20.0}}) {
    CAPTURE(west, east);
    ForecastReadOptions o;
    o.lon_min_deg = west;
    o.lon_max_deg = east;
    check_identical(read_forecast(plain, o), read_forecast(rotated, o));
  }
}

TEST_CASE("A longitude axis across its own seam reads as the same data written without it",
          "[seam]") {
  TempDir dir;
  struct Case {
    const char* kind;
    double first, last;                                 // the read axis
    std::vector<std::pair<double, double>> boxes;       // lon_min, lon_max
  };
  const std::vector<Case> cases{
      {"greenwich", -10.0, 10.0, {{-2.0, 2.0}, {358.0, 2.0}, {355.0, 365.0}, {1.0, 3.0}, {352.0, 354.0}, {-8.0, -6.0}}},
      {"greenwich-descending", -10.0, 10.0, {{-2.0, 2.0}, {358.0, 2.0}, {1.0, 3.0}}},
      {"antimeridian", 170.0, 190.0, {{178.0, 182.0}, {178.0, -178.0}, {-179.0, -175.0}, {171.0, 175.0}}}};
  for (const Case& c : cases) {
    CAPTURE(c.kind);
    const std::string seam = dir.file(std::string(c.kind) + "_seam.nc");
    const std::string plain = dir.file(std::string(c.kind) + "_plain.nc");
    if (!write_seam_files(c.kind, seam, plain)) {
      WARN("/usr/bin/python3 with netCDF4 and numpy not found: seam file tests skipped");
      return;
    }
    const ForecastGrid g = read_forecast(seam);
    REQUIRE(g.nx() == 81);
    CHECK(g.lon_deg.front() == c.first);
    CHECK(g.lon_deg.back() == c.last);
    check_identical(read_forecast(plain), g);
    std::size_t land = 0;
    for (float x : g.u_mps) land += std::isnan(x);
    CHECK(land == 72 * 3 * 3 * 5);  // the island: 3 latitudes x 5 longitudes
    for (const auto& [west, east] : c.boxes) {
      CAPTURE(west, east);
      ForecastReadOptions o;
      o.lon_min_deg = west;
      o.lon_max_deg = east;
      o.lat_min_deg = 50.0;
      o.lat_max_deg = 51.0;
      const ForecastGrid s = read_forecast(seam, o);
      check_identical(read_forecast(plain, o), s);
      double w = east - west;
      w -= 360.0 * std::floor(w / 360.0);
      CHECK(s.nx() == static_cast<std::size_t>(std::lround(w / 0.25)) + 3);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Synthetic files
// ---------------------------------------------------------------------------------------------

TEST_CASE("Synthetic forecasts round-trip through the reader in both layouts", "[synthetic]") {
  TempDir dir;
  SyntheticForecastSpec spec;
  spec.lon0_deg = 300.0;
  spec.lon1_deg = 302.0;
  spec.lat0_deg = 30.0;
  spec.lat1_deg = 28.0;  // written descending
  spec.nlon = 5;
  spec.nlat = 3;
  spec.depths_m = {0.0, 50.0, 200.0};
  spec.ntimes = 4;
  spec.dt_hours = 3.0;
  spec.time_units = "hours since 2000-01-01 00:00:00";
  spec.start_hours = 175320.0;  // 2020-01-01
  auto velocity = [](double lon, double lat, double depth, double unix_s) {
    const double tide = std::sin((unix_s - 1577836800.0) / 44712.0 * 6.283185307179586);
    return std::make_pair(0.3 + 0.1 * (lon - 300.0) - 0.001 * depth + 0.05 * tide,
                          -0.2 + 0.05 * (lat - 28.0));
  };
  spec.velocity_mps = velocity;
  spec.is_land = [](double lon, double lat) { return lon > 301.9 && lat > 29.9; };

  for (auto layout :
       {SyntheticForecastSpec::Layout::hycom, SyntheticForecastSpec::Layout::copernicus}) {
    spec.layout = layout;
    const bool hycom = layout == SyntheticForecastSpec::Layout::hycom;
    if (!hycom) {
      spec.lon0_deg = -60.0;
      spec.lon1_deg = -58.0;
      spec.time_units = "hours since 1950-01-01";
      spec.start_hours = 613608.0;  // 2020-01-01
      spec.velocity_mps = [velocity](double lon, double lat, double depth, double t) {
        return velocity(lon + 360.0, lat, depth, t);
      };
      spec.is_land = [](double lon, double lat) { return lon > -58.1 && lat > 29.9; };
    }
    const std::string path = dir.file(hycom ? "synthetic_hycom.nc" : "synthetic_cmems.nc");
    write_synthetic_forecast(path, spec);
    const ForecastGrid g = read_forecast(path);
    REQUIRE(g.nx() == 5);
    REQUIRE(g.ny() == 3);
    REQUIRE(g.nz() == 3);
    REQUIRE(g.nt() == 4);
    CHECK(g.lon_deg.front() == Approx(hycom ? 300.0 : -60.0));
    CHECK(g.lat_deg == std::vector<double>{28.0, 29.0, 30.0});
    CHECK(g.time_s[0] == 1577836800.0);
    CHECK(g.time_s[3] == 1577836800.0 + 9 * 3600.0);
    const double tol = hycom ? 0.0005 + 1e-6 : 1e-6;
    for (std::size_t t = 0; t < 4; ++t)
      for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t j = 0; j < 3; ++j)
          for (std::size_t i = 0; i < 5; ++i) {
            const std::size_t n = g.index(t, k, j, i);
            if (i == 4 && j == 2) {
              CHECK(std::isnan(g.u_mps[n]));
              continue;
            }
            const double lon = hycom ? g.lon_deg[i] : g.lon_deg[i] + 360.0;
            const auto uv = velocity(lon, g.lat_deg[j], g.depth_m[k], g.time_s[t]);
            CHECK(std::abs(g.u_mps[n] - uv.first) <= tol);
            CHECK(std::abs(g.v_mps[n] - uv.second) <= tol);
          }
  }
}

TEST_CASE("Concurrent reads from several threads are serialised and agree", "[threads]") {
  TempDir dir;
  const std::string path = dir.file("shared.nc");
  write_synthetic_forecast(path, series_spec(0.0, 3, 0.1, ""));
  const ForecastGrid reference = read_forecast(path);
  std::vector<ForecastGrid> results(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < results.size(); ++k)
    threads.emplace_back([&, k] { results[k] = read_forecast(path); });
  for (auto& t : threads) t.join();
  for (const auto& r : results) CHECK(r.u_mps == reference.u_mps);
}

}  // namespace

TEST_CASE("forecast_series_time_span gives the files' whole span whatever the time window") {
  TempDir dir;
  const std::string a = dir.file("a.nc"), b = dir.file("b.nc");
  write_synthetic_forecast(a, series_spec(0.0, 4, 0.1, ""));    // 2020-01-01T00Z .. 01-02T12Z
  write_synthetic_forecast(b, series_spec(24.0, 4, 0.2, ""));   // 2020-01-02T00Z .. 01-03T12Z
  const double t2020 = 1577836800.0;
  ForecastReadOptions o;
  o.time_min_s = t2020 + 30.0 * 86400.0;  // a month after both: each file keeps its last slice
  const ForecastGrid g = read_forecast_series({a, b}, o);
  CHECK(g.nt() == 2);
  CHECK(g.time_s.front() == Approx(t2020 + 36.0 * 3600.0));
  const auto span = meander::forecast_series_time_span({a, b}, o);
  CHECK(span.first == Approx(t2020));
  CHECK(span.second == Approx(t2020 + 60.0 * 3600.0));
  CHECK_THROWS_AS(meander::forecast_series_time_span({dir.file("none.nc")}), ForecastError);
}

// ---------------------------------------------------------------------------------------------
// Chunk-aligned reading in the file's own type (issue 11) against a per-value reference
// ---------------------------------------------------------------------------------------------

namespace {

/// A packed, chunked, deflated file: dims (time, depth, lat, lon) = (30, 3, 6, 9), latitudes
/// north to south, u/v of `type` (`_Unsigned` short when `unsigned_short`), with fill values,
/// missing values, out-of-range and NaN data sprinkled in.
struct PackedFileSpec {
  nc_type type = NC_SHORT;
  bool unsigned_short = false;
  std::vector<std::size_t> chunks;  ///< (time, depth, lat, lon)
};

constexpr std::size_t kPt = 30, kPz = 3, kPy = 6, kPx = 9;

void write_packed_file(const std::string& path, const PackedFileSpec& p) {
  int id = -1;
  nc_ok(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &id), "create");
  int dt, dz, dy, dx;
  nc_ok(nc_def_dim(id, "time", NC_UNLIMITED, &dt), "time");
  nc_ok(nc_def_dim(id, "depth", kPz, &dz), "depth");
  nc_ok(nc_def_dim(id, "lat", kPy, &dy), "lat");
  nc_ok(nc_def_dim(id, "lon", kPx, &dx), "lon");
  auto coord_var = [&](const char* name, int dim, const char* units) {
    int v;
    nc_ok(nc_def_var(id, name, NC_DOUBLE, 1, &dim, &v), name);
    nc_ok(nc_put_att_text(id, v, "units", std::strlen(units), units), name);
    return v;
  };
  const int vt = coord_var("time", dt, "hours since 2020-01-01");
  const int vz = coord_var("depth", dz, "m");
  const int vy = coord_var("lat", dy, "degrees_north");
  const int vx = coord_var("lon", dx, "degrees_east");
  const int dims[4] = {dt, dz, dy, dx};
  const bool packed = p.type != NC_FLOAT;
  const double scale = p.unsigned_short ? 1e-4 : 0.001, offset = p.unsigned_short ? -3.0 : 0.05;
  int uv[2];
  for (int c = 0; c < 2; ++c) {
    const char* name = c == 0 ? "u" : "v";
    nc_ok(nc_def_var(id, name, p.type, 4, dims, &uv[c]), name);
    nc_ok(nc_def_var_chunking(id, uv[c], NC_CHUNKED, p.chunks.data()), "chunking");
    nc_ok(nc_def_var_deflate(id, uv[c], 1, 1, 4), "deflate");
    nc_ok(nc_put_att_text(id, uv[c], "units", 3, "m/s"), "units");
    if (packed) {
      const float sf = static_cast<float>(scale), ao = static_cast<float>(offset);
      nc_ok(nc_put_att_float(id, uv[c], "scale_factor", NC_FLOAT, 1, &sf), "scale_factor");
      nc_ok(nc_put_att_float(id, uv[c], "add_offset", NC_FLOAT, 1, &ao), "add_offset");
    }
    if (p.unsigned_short) {
      nc_ok(nc_put_att_text(id, uv[c], "_Unsigned", 4, "true"), "_Unsigned");
      const short fill = -1, missing = -2;  // 65535 and 65534 unsigned
      nc_ok(nc_put_att_short(id, uv[c], "_FillValue", NC_SHORT, 1, &fill), "_FillValue");
      nc_ok(nc_put_att_short(id, uv[c], "missing_value", NC_SHORT, 1, &missing), "missing_value");
      const short range[2] = {100, -100};  // 100 .. 65436 unsigned
      nc_ok(nc_put_att_short(id, uv[c], "valid_range", NC_SHORT, 2, range), "valid_range");
    } else if (p.type == NC_SHORT) {
      const short fill = -30000, missing = -29999;
      nc_ok(nc_put_att_short(id, uv[c], "_FillValue", NC_SHORT, 1, &fill), "_FillValue");
      nc_ok(nc_put_att_short(id, uv[c], "missing_value", NC_SHORT, 1, &missing), "missing_value");
      const short range[2] = {-15000, 15000};
      nc_ok(nc_put_att_short(id, uv[c], "valid_range", NC_SHORT, 2, range), "valid_range");
    } else if (p.type == NC_INT) {
      const int fill = -2000000000;
      nc_ok(nc_put_att_int(id, uv[c], "_FillValue", NC_INT, 1, &fill), "_FillValue");
      const float vmax = 1.5f;  // of the scale_factor type: unpacked (netCDF-Java's rule)
      nc_ok(nc_put_att_float(id, uv[c], "valid_max", NC_FLOAT, 1, &vmax), "valid_max");
    } else {
      const float fill = 1e20f;
      nc_ok(nc_put_att_float(id, uv[c], "_FillValue", NC_FLOAT, 1, &fill), "_FillValue");
    }
  }
  nc_ok(nc_enddef(id), "enddef");
  const std::vector<double> t = range(0.0, 1.0, kPt), z{0.0, 10.0, 50.0},
                            y = range(41.5, -0.25, kPy), x = range(-70.0, 0.25, kPx);
  const std::size_t s0 = 0, ct = kPt, cz = kPz, cy = kPy, cx = kPx;
  nc_ok(nc_put_vara_double(id, vt, &s0, &ct, t.data()), "time");
  nc_ok(nc_put_vara_double(id, vz, &s0, &cz, z.data()), "depth");
  nc_ok(nc_put_vara_double(id, vy, &s0, &cy, y.data()), "lat");
  nc_ok(nc_put_vara_double(id, vx, &s0, &cx, x.data()), "lon");
  const std::size_t n = kPt * kPz * kPy * kPx;
  for (int c = 0; c < 2; ++c) {
    std::vector<double> values(n);  // packed values (stored type's range), as doubles
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t i = q % kPx, j = q / kPx % kPy, k = q / (kPx * kPy) % kPz,
                        l = q / (kPx * kPy * kPz);
      const double u = 0.9 * std::sin(0.37 * static_cast<double>(q) + c) + 0.01 * static_cast<double>(l);
      double packed_u = packed ? std::round((u - offset) / scale) : u;
      if ((i + 2 * j + c) % 11 == 0) packed_u = 1e30;  // fill marker, below
      if ((i + k + l) % 13 == 5) packed_u = 2e30;      // missing_value / NaN marker
      if ((i * j + l) % 17 == 3) packed_u = 3e30;      // outside the valid range
      values[q] = packed_u;
    }
    const std::size_t start[4] = {0, 0, 0, 0}, count[4] = {kPt, kPz, kPy, kPx};
    if (p.type == NC_FLOAT) {
      std::vector<float> data(n);
      for (std::size_t q = 0; q < n; ++q)
        data[q] = values[q] == 1e30   ? 1e20f
                  : values[q] == 2e30 ? std::numeric_limits<float>::quiet_NaN()
                  : values[q] == 3e30 ? -0.0f
                                      : static_cast<float>(values[q]);
      nc_ok(nc_put_vara_float(id, uv[c], start, count, data.data()), "put");
    } else if (p.type == NC_INT) {
      std::vector<int> data(n);
      for (std::size_t q = 0; q < n; ++q)
        data[q] = values[q] == 1e30   ? -2000000000
                  : values[q] == 2e30 ? -2000000000
                  : values[q] == 3e30 ? 1800  // 1.85 m/s > valid_max
                                      : static_cast<int>(values[q]);
      nc_ok(nc_put_vara_int(id, uv[c], start, count, data.data()), "put");
    } else {
      std::vector<short> data(n);
      for (std::size_t q = 0; q < n; ++q) {
        if (p.unsigned_short) {
          const double unsigned_value = values[q] == 1e30   ? 65535.0
                                        : values[q] == 2e30 ? 65534.0
                                        : values[q] == 3e30 ? 50.0
                                                            : values[q];
          const auto bits = static_cast<std::uint16_t>(unsigned_value);
          std::memcpy(&data[q], &bits, sizeof(short));
        } else {
          data[q] = values[q] == 1e30   ? short{-30000}
                    : values[q] == 2e30 ? short{-29999}
                    : values[q] == 3e30 ? short{16000}
                                        : static_cast<short>(values[q]);
        }
      }
      nc_ok(nc_put_vara_short(id, uv[c], start, count, data.data()), "put");
    }
  }
  nc_ok(nc_close(id), "close");
}

/// The CF rules of docs/forecasts.md applied one value at a time with nc_get_var1_double, on
/// the whole file, output (time, depth, lat ascending, lon); land for both components.
std::pair<std::vector<float>, std::vector<float>> reference_read(const std::string& path) {
  int id = -1;
  nc_ok(nc_open(path.c_str(), NC_NOWRITE, &id), "open");
  std::vector<float> out[2];
  for (int c = 0; c < 2; ++c) {
    int v = -1;
    nc_ok(nc_inq_varid(id, c == 0 ? "u" : "v", &v), "varid");
    nc_type type;
    nc_ok(nc_inq_vartype(id, v, &type), "type");
    auto att = [&](const char* name, std::vector<double>& values) {
      std::size_t len = 0;
      if (nc_inq_attlen(id, v, name, &len) != NC_NOERR) return false;
      values.resize(len);
      nc_ok(nc_get_att_double(id, v, name, values.data()), name);
      return true;
    };
    char flag[8] = {};
    const bool is_unsigned = nc_get_att_text(id, v, "_Unsigned", flag) == NC_NOERR;
    auto own = [&](double x) { return is_unsigned && x < 0 ? x + 65536.0 : x; };
    std::vector<double> a, missing;
    double scale = 1, offset = 0, pmin = -INFINITY, pmax = INFINITY, umin = -INFINITY,
           umax = INFINITY;
    if (att("scale_factor", a)) scale = a[0];
    if (att("add_offset", a)) offset = a[0];
    if (att("_FillValue", a)) missing.push_back(own(type == NC_FLOAT ? double(float(a[0])) : a[0]));
    if (att("missing_value", a)) missing.push_back(own(a[0]));
    if (att("valid_range", a)) {
      pmin = own(a[0]);
      pmax = own(a[1]);
    }
    if (att("valid_max", a)) umax = a[0];  // float on a packed int: unpacked
    out[c].assign(kPt * kPz * kPy * kPx, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t l = 0; l < kPt; ++l)
      for (std::size_t k = 0; k < kPz; ++k)
        for (std::size_t j = 0; j < kPy; ++j)
          for (std::size_t i = 0; i < kPx; ++i) {
            const std::size_t idx[4] = {l, k, kPy - 1 - j, i};  // latitude flipped
            double raw = 0.0;
            if (is_unsigned) {
              short s = 0;
              nc_ok(nc_get_var1_short(id, v, idx, &s), "get");
              raw = static_cast<std::uint16_t>(s);
            } else {
              nc_ok(nc_get_var1_double(id, v, idx, &raw), "get");
            }
            if (std::isnan(raw) || raw < pmin || raw > pmax) continue;
            if (std::find(missing.begin(), missing.end(), raw) != missing.end()) continue;
            const double unpacked = raw * scale + offset;
            if (unpacked < umin || unpacked > umax) continue;
            out[c][((l * kPz + k) * kPy + j) * kPx + i] = static_cast<float>(unpacked);
          }
  }
  nc_close(id);
  for (std::size_t q = 0; q < out[0].size(); ++q)
    if (std::isnan(out[0][q]) || std::isnan(out[1][q]))
      out[0][q] = out[1][q] = std::numeric_limits<float>::quiet_NaN();
  return {out[0], out[1]};
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("Chunk-aligned reads in the packed type equal a per-value reference, bit for bit",
          "[chunks]") {
  TempDir dir;
  const std::vector<std::pair<std::string, PackedFileSpec>> cases{
      {"short, chunks one time deep", {NC_SHORT, false, {1, 3, 6, 9}}},
      {"short, chunks 24 times deep", {NC_SHORT, false, {24, 2, 4, 4}}},
      {"_Unsigned short, chunks one time deep", {NC_SHORT, true, {1, 3, 6, 9}}},
      {"_Unsigned short, chunks 24 times deep", {NC_SHORT, true, {24, 1, 3, 5}}},
      {"int, chunks 24 times deep", {NC_INT, false, {24, 3, 6, 9}}},
      {"float, chunks one time deep", {NC_FLOAT, false, {1, 3, 6, 9}}},
      {"float, chunks 24 times deep", {NC_FLOAT, false, {24, 3, 2, 2}}},
  };
  for (const auto& [name, spec] : cases) {
    SECTION(name) {
      const std::string path = dir.file("packed.nc");
      write_packed_file(path, spec);
      const auto [ru, rv] = reference_read(path);
      std::size_t valid = 0;
      for (float x : ru) valid += std::isnan(x) ? 0 : 1;
      CHECK(valid > ru.size() / 3);
      CHECK(valid < ru.size());
      // The default block, a block smaller than one slice (so a chunk row is split and the
      // chunk cache holds it), and blocks that split a 24-deep row into parts.
      for (std::size_t block_bytes : {std::size_t{0}, std::size_t{1}, std::size_t{2000}}) {
        ForecastReadOptions o;
        o.read_block_bytes = block_bytes;
        const ForecastGrid g = read_forecast(path, o);
        REQUIRE(g.nt() == kPt);
        CHECK(same_bits(g.u_mps, ru));
        CHECK(same_bits(g.v_mps, rv));
        // A box, a depth limit and a time window: the reference's sub-grid.
        o.lon_min_deg = -69.6;
        o.lon_max_deg = -69.1;
        o.lat_min_deg = 40.5;
        o.lat_max_deg = 40.8;
        o.depth_max_m = 5.0;
        o.time_min_s = 1577836800.0 + 5.5 * 3600.0;
        o.time_max_s = 1577836800.0 + 26.5 * 3600.0;
        const ForecastGrid s = read_forecast(path, o);
        REQUIRE(s.nx() == 4);
        REQUIRE(s.ny() == 4);
        REQUIRE(s.nz() == 2);
        REQUIRE(s.nt() == 23);
        std::vector<float> su, sv;
        for (std::size_t l = 5; l < 28; ++l)
          for (std::size_t k = 0; k < 2; ++k)
            for (std::size_t j = 0; j < 4; ++j)
              for (std::size_t i = 1; i < 5; ++i) {
                su.push_back(ru[((l * kPz + k) * kPy + j) * kPx + i]);
                sv.push_back(rv[((l * kPz + k) * kPy + j) * kPx + i]);
              }
        CHECK(same_bits(s.u_mps, su));
        CHECK(same_bits(s.v_mps, sv));
      }
    }
  }
}

TEST_CASE("_Unsigned shorts read as unsigned, with their fill and range read unsigned too",
          "[chunks][units]") {
  TempDir dir;
  const std::string path = dir.file("unsigned.nc");
  FileSpec s = plain_file();
  for (const char* name : {"u", "v"}) {
    VarSpec& v = s.var(name);
    v.type = NC_SHORT;
    v.text["_Unsigned"] = "true";
    v.num = {{"scale_factor", NC_FLOAT, {1e-4}},
             {"add_offset", NC_FLOAT, {-3.0}},
             {"_FillValue", NC_SHORT, {-1.0}}};
    for (double& x : v.data) x = 40000.0 - 65536.0;  // stored -25536, meant 40000
  }
  s.var("u").data[1] = -1.0;  // the fill value, 65535 unsigned
  write_file(path, s);
  const ForecastGrid g = read_forecast(path);
  CHECK(g.u_mps[0] == static_cast<float>(40000.0 * static_cast<double>(1e-4f) +
                                          static_cast<double>(-3.0f)));
  CHECK(g.u_mps[0] == Approx(1.0).margin(1e-6));
  CHECK(std::isnan(g.u_mps[1]));
  CHECK(std::isnan(g.v_mps[1]));
  CHECK(g.v_mps[2] == g.u_mps[0]);

  // On a float the flag has no meaning: refused, naming it.
  FileSpec f = plain_file();
  f.var("u").text["_Unsigned"] = "true";
  write_file(path, f);
  CHECK_THAT(error_of([&] { read_forecast(path); }),
             Contains("u:_Unsigned") && Contains("integer variables"));
}

TEST_CASE("A time axis in the julian calendar is read as Julian dates", "[time]") {
  // Julian 2000-01-01 is Gregorian 2000-01-14; 1900-02-29 exists in the Julian calendar.
  CHECK(parse_cf_time_units("days since 2000-01-01", "julian").second ==
        kUnix2000 + 13.0 * 86400.0);
  CHECK(parse_cf_time_units("days since 1900-02-29", "julian").second ==
        parse_cf_time_units("days since 1900-03-13").second);
  CHECK_THROWS_WITH(parse_cf_time_units("days since 1900-02-30", "julian"), Contains("day"));
  CHECK_THROWS_WITH(parse_cf_time_units("days since 1900-02-29"), Contains("day"));
  TempDir dir;
  const std::string path = dir.file("julian.nc");
  FileSpec s = plain_file();
  s.var("time").text["calendar"] = "julian";
  write_file(path, s);
  const ForecastGrid g = read_forecast(path);
  REQUIRE(g.nt() == 2);
  CHECK(g.time_s[0] == kUnix2000 + 13.0 * 86400.0);
  CHECK(g.time_s[1] == kUnix2000 + 13.0 * 86400.0 + 6.0 * 3600.0);
}

// ---------------------------------------------------------------------------------------------
// Bit identity against netCDF4-python (tests/data/write_packed_reference.py)
// ---------------------------------------------------------------------------------------------

namespace {

/// A grid as netCDF4-python reads and unpacks it (write_packed_reference.py's NAME.expected).
struct ReferenceGrid {
  std::size_t nt = 0, nz = 0, ny = 0, nx = 0;
  std::vector<double> lon, lat, depth, time;
  std::vector<float> u, v;
};

ReferenceGrid read_reference(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  ReferenceGrid r;
  std::uint64_t shape[4] = {};
  in.read(reinterpret_cast<char*>(shape), sizeof shape);
  r.nt = shape[0];
  r.nz = shape[1];
  r.ny = shape[2];
  r.nx = shape[3];
  auto take = [&](auto& v, std::size_t n) {
    v.resize(n);
    in.read(reinterpret_cast<char*>(v.data()),
            static_cast<std::streamsize>(n * sizeof(v[0])));
  };
  take(r.lon, r.nx);
  take(r.lat, r.ny);
  take(r.depth, r.nz);
  take(r.time, r.nt);
  take(r.u, r.nt * r.nz * r.ny * r.nx);
  take(r.v, r.nt * r.nz * r.ny * r.nx);
  REQUIRE(in.good());
  return r;
}

/// The python-written files and their references, written once per run; empty when
/// /usr/bin/python3 with netCDF4 and numpy is missing (the test is then skipped).
std::string packed_reference_dir() {
  static TempDir dir;
  static const std::string ready = [] {
    const std::string python = MEANDER_TEST_PYTHON;
    const std::string cmd = python + " " + MEANDER_PACKED_REFERENCE + " " + dir.file("") +
                            " > /dev/null";
    if (python.empty() || std::system(cmd.c_str()) != 0) return std::string();
    return dir.file("");
  }();
  return ready;
}

/// Index of `x` in `axis` (longitudes compared modulo 360), or fails the test.
std::size_t index_in(const std::vector<double>& axis, double x, bool periodic) {
  for (std::size_t i = 0; i < axis.size(); ++i) {
    double d = x - axis[i];
    if (periodic) d = std::remainder(d, 360.0);
    if (std::abs(d) < 1e-9) return i;
  }
  FAIL("coordinate " << x << " is not in the reference grid");
  return 0;
}

/// The reference's values at the grid points of `g` (a box of the reference grid).
std::pair<std::vector<float>, std::vector<float>> reference_at(const ReferenceGrid& r,
                                                               const ForecastGrid& g) {
  std::vector<std::size_t> it, iz, iy, ix;
  for (double t : g.time_s) it.push_back(index_in(r.time, t, false));
  for (double z : g.depth_m) iz.push_back(index_in(r.depth, z, false));
  for (double y : g.lat_deg) iy.push_back(index_in(r.lat, y, false));
  for (double x : g.lon_deg) ix.push_back(index_in(r.lon, x, true));
  std::vector<float> u, v;
  for (std::size_t l : it)
    for (std::size_t k : iz)
      for (std::size_t j : iy)
        for (std::size_t i : ix) {
          const std::size_t q = ((l * r.nz + k) * r.ny + j) * r.nx + i;
          u.push_back(r.u[q]);
          v.push_back(r.v[q]);
        }
  return {u, v};
}

}  // namespace

TEST_CASE("Packed, unsigned, filled and NaN data read bit for bit as netCDF4-python unpacks them",
          "[python][chunks][units]") {
  const std::string dir = packed_reference_dir();
  if (dir.empty()) {
    WARN("skipped: no /usr/bin/python3 with netCDF4 and numpy");
    return;
  }
  struct Box {
    double lon0, lon1, lat0, lat1, depth_max, t0, t1;
  };
  const double t0 = 1717200000.0;  // 2024-06-01T00Z, the files' time origin
  const std::vector<std::pair<std::string, Box>> cases{
      // Across longitude 0 of a 0..360 global grid: two runs of file columns.
      {"classic", {-12.0, 12.0, 33.0, 40.0, 60.0, t0 + 6.0 * 3600.0, t0 + 27.0 * 3600.0}},
      {"unsigned", {-63.0, -61.0, 41.0, 42.0, 20.0, t0 + 2.0 * 3600.0, t0 + 9.0 * 3600.0}},
      {"floats", {-69.5, -68.8, 38.4, 39.0, 10.0, t0 + 3.0 * 3600.0, t0 + 18.0 * 3600.0}},
  };
  for (const auto& [name, box] : cases) {
    SECTION(name) {
      const ReferenceGrid r = read_reference(dir + "/" + name + ".expected");
      std::size_t valid = 0;
      for (float x : r.u) valid += std::isnan(x) ? 0 : 1;
      CHECK(valid > r.u.size() / 2);  // masked values of every kind, but mostly data
      CHECK(valid < r.u.size() * 9 / 10);
      // The default blocks, blocks smaller than one slice, and blocks of a few slices.
      for (std::size_t block_bytes : {std::size_t{0}, std::size_t{1}, std::size_t{60000}}) {
        ForecastReadOptions o;
        o.read_block_bytes = block_bytes;
        const std::string path = dir + "/" + name + ".nc";
        const ForecastGrid g = read_forecast(path, o);
        REQUIRE(g.nt() == r.nt);
        REQUIRE(g.nz() == r.nz);
        REQUIRE(g.ny() == r.ny);
        REQUIRE(g.nx() == r.nx);
        CHECK(g.lon_deg == r.lon);
        CHECK(g.lat_deg == r.lat);
        CHECK(g.depth_m == r.depth);
        CHECK(g.time_s == r.time);
        CHECK(same_bits(g.u_mps, r.u));
        CHECK(same_bits(g.v_mps, r.v));

        o.lon_min_deg = box.lon0;
        o.lon_max_deg = box.lon1;
        o.lat_min_deg = box.lat0;
        o.lat_max_deg = box.lat1;
        o.depth_max_m = box.depth_max;
        o.time_min_s = box.t0;
        o.time_max_s = box.t1;
        const ForecastGrid s = read_forecast(path, o);
        CHECK(s.nx() < r.nx);
        CHECK(s.ny() < r.ny);
        CHECK(s.nz() < r.nz);
        CHECK(s.nt() < r.nt);
        if (name == "classic") {
          CHECK(s.lon_deg.front() < 0.0);  // the box crosses the file's seam
          CHECK(s.lon_deg.back() > 0.0);
        }
        const auto [su, sv] = reference_at(r, s);
        CHECK(same_bits(s.u_mps, su));
        CHECK(same_bits(s.v_mps, sv));
      }
    }
  }
}
