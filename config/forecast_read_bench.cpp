// forecast_read_bench: times one read_forecast of a file (or of a box, depth limit and time
// window of it) for scripts/bench_forecast_read.sh, which runs it under /usr/bin/time -v next
// to netCDF4-python and xarray reading the same subset. Not installed; not a test.
//
//   forecast_read_bench FILE [LON_MIN LON_MAX LAT_MIN LAT_MAX [DEPTH_MAX_M [T_MIN_S T_MAX_S]]]
//
// Prints one line: seconds, points held, valid points and a checksum of the valid values
// (float sum in double, for comparing readers).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "config/netcdf_forecast.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 6 && argc != 7 && argc != 9) {
    std::fprintf(stderr,
                 "usage: forecast_read_bench FILE [LON_MIN LON_MAX LAT_MIN LAT_MAX [DEPTH_MAX_M "
                 "[T_MIN_S T_MAX_S]]]\n");
    return 2;
  }
  meander::ForecastReadOptions o;
  if (argc >= 6) {
    o.lon_min_deg = std::atof(argv[2]);
    o.lon_max_deg = std::atof(argv[3]);
    o.lat_min_deg = std::atof(argv[4]);
    o.lat_max_deg = std::atof(argv[5]);
  }
  if (argc >= 7) o.depth_max_m = std::atof(argv[6]);
  if (const char* b = std::getenv("FORECAST_READ_BLOCK_BYTES"))  // ForecastReadOptions::read_block_bytes
    o.read_block_bytes = static_cast<std::size_t>(std::atoll(b));
  if (argc >= 9) {
    o.time_min_s = std::atof(argv[7]);
    o.time_max_s = std::atof(argv[8]);
  }
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const meander::ForecastGrid g = meander::read_forecast(argv[1], o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t valid = 0;
    double sum = 0.0;
    for (std::size_t i = 0; i < g.u_mps.size(); ++i)
      if (!std::isnan(g.u_mps[i])) {
        ++valid;
        sum += static_cast<double>(g.u_mps[i]) + static_cast<double>(g.v_mps[i]);
      }
    std::printf("seconds %.3f points %zu valid %zu checksum %.6e shape %zux%zux%zux%zu\n", s,
                g.u_mps.size(), valid, sum, g.nt(), g.nz(), g.ny(), g.nx());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forecast_read_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
