// `meander forecast synth`: deterministic synthetic forecast files for examples and tests.
#include "apps/commands.hpp"
#include "config/geodesy.hpp"
#include "config/netcdf_forecast.hpp"
#include "domain/fields.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <utility>

namespace meander::app {

namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr double kM2PeriodS = 12.42 * 3600.0;

/// Longitude of the New Jersey coast at a latitude (a straight line from Sandy Hook to Cape May).
double coast_lon_deg(double lat_deg) { return -74.0 - 0.62 * (40.2 - lat_deg); }

/// Sea-floor depth (m): a shelf deepening offshore to about 80 m, then the slope.
double bottom_depth_m(double lon_deg, double lat_deg) {
  const double off = lon_deg - coast_lon_deg(lat_deg);  // degrees offshore
  if (off < 1.3) return 8.0 + 55.0 * off;
  return 80.0 + 2000.0 * (off - 1.3);
}

/// A summer shelf circulation: a south-westward along-shelf flow that weakens with depth, an
/// M2 tidal current across the shelf, and an anticyclonic eddy offshore.
std::pair<double, double> nj_shelf_velocity(double lon, double lat, double depth_m, double t_s) {
  if (depth_m > bottom_depth_m(lon, lat)) return {std::nan(""), std::nan("")};
  const double decay = std::exp(-depth_m / 40.0);
  double u = -0.06 * decay, v = -0.05 * decay;
  const double phase = 2.0 * kPiD * t_s / kM2PeriodS;
  u += 0.12 * std::cos(phase) * (0.6 + 0.4 * decay);
  v += -0.07 * std::cos(phase) * (0.6 + 0.4 * decay);
  // Eddy centred at (-72.95, 38.95), radius ~30 km, clockwise, 0.35 m/s peak.
  const double dx_km = (lon + 72.95) * 111.32 * std::cos(38.95 * kPiD / 180.0);
  const double dy_km = (lat - 38.95) * 110.57;
  const double r = std::hypot(dx_km, dy_km) / 30.0;
  const double swirl = 0.35 * r * std::exp(0.5 * (1.0 - r * r)) * std::exp(-depth_m / 150.0);
  if (r > 1e-9) {
    u += swirl * (dy_km / (r * 30.0));
    v += -swirl * (dx_km / (r * 30.0));
  }
  return {u, v};
}

}  // namespace

int run_forecast_synth(const ForecastSynthOptions& o) {
  SyntheticForecastSpec s;
  const auto layout = from_string<SyntheticForecastSpec::Layout>(o.layout);
  if (!layout) {
    std::cerr << "meander: forecast synth: --layout: must be hycom or copernicus (got '" << o.layout << "')\n";
    return kExitBadInput;
  }
  s.layout = *layout;
  // The grid-size options shape the jet only; never drop one silently.
  for (const auto& [name, value] : {std::pair<const char*, int>{"--nlon", o.nlon}, {"--nlat", o.nlat},
                                    {"--ntimes", o.ntimes}}) {
    if (value != 0 && o.kind == "nj-shelf") {
      std::cerr << "meander: forecast synth: " << name
                << ": only --kind jet takes a grid size; the nj-shelf example's grid is fixed (66 x 51 "
                   "points, 12 depths, 121 hourly times)\n";
      return kExitBadInput;
    }
    if (value < 0 || (value == 1 && std::string(name) != "--ntimes")) {
      std::cerr << "meander: forecast synth: " << name << ": must be >= "
                << (std::string(name) == "--ntimes" ? 1 : 2) << " (got " << value << ")\n";
      return kExitBadInput;
    }
  }
  if (o.kind == "nj-shelf") {
    s.lon0_deg = -74.8;
    s.lon1_deg = -72.2;
    s.lat0_deg = 38.3;
    s.lat1_deg = 40.3;
    s.nlon = 66;  // 1/25 degree
    s.nlat = 51;
    s.depths_m = {0, 5, 10, 15, 20, 30, 40, 50, 75, 100, 150, 200};
    s.ntimes = 121;  // five days, hourly
    s.dt_hours = 1.0;
    if (s.layout == SyntheticForecastSpec::Layout::hycom) {
      s.time_units = "hours since 2000-01-01 00:00:00";
      s.start_hours = (1717200000.0 - 946684800.0) / 3600.0;  // 2024-06-01T00:00Z
      s.run_time = "2024-06-01 00:00:00";
      // HYCOM-style 0..360 longitudes.
      s.lon0_deg += 360.0;
      s.lon1_deg += 360.0;
    } else {
      s.time_units = "hours since 1950-01-01";
      s.start_hours = (1717200000.0 + 631152000.0) / 3600.0;
      s.run_time = "2024-06-01 00:00:00";
    }
    s.velocity_mps = [](double lon, double lat, double depth, double t) {
      return nj_shelf_velocity(lon > 180.0 ? lon - 360.0 : lon, lat, depth, t);
    };
    s.is_land = [](double lon, double lat) {
      const double l = lon > 180.0 ? lon - 360.0 : lon;
      return l < coast_lon_deg(lat);
    };
  } else if (o.kind == "jet") {
    // The analytic jet in metres: length unit 10 km, velocity unit 1 m/s, time unit 1e4 s,
    // laid on the tangent plane about (-73.5, 39.0) with x = 10 km * (X - 5), y = 10 km * Y.
    const auto map = std::make_shared<LocalCartesianMapping>(-73.5, 39.0);
    const auto jet = std::make_shared<MeanderingJet>();
    s.lon0_deg = -74.2;
    s.lon1_deg = -72.8;
    s.lat0_deg = 38.6;
    s.lat1_deg = 39.4;
    s.nlon = o.nlon > 0 ? o.nlon : 281;
    s.nlat = o.nlat > 0 ? o.nlat : 161;
    s.depths_m = {0.0};
    s.ntimes = o.ntimes > 0 ? o.ntimes : 101;  // every 0.3 time units = 3000 s
    s.start_hours = 0.0;
    s.velocity_mps = [map, jet](double lon, double lat, double, double t) {
      double x, y;
      map->to_planar(lon, lat, x, y);
      Vec2 c;
      jet->velocity(x / 1e4 + 5.0, y / 1e4, (t - 1717200000.0) / 1e4, c);
      // The jet is defined in the tangent plane's axes; the file holds east/north components.
      const double a = map->east_to_x_angle_rad(x, y);
      return std::pair<double, double>{c.x() * std::cos(a) + c.y() * std::sin(a),
                                       -c.x() * std::sin(a) + c.y() * std::cos(a)};
    };
    s.dt_hours = 3000.0 / 3600.0;
    s.time_units = "hours since 2024-06-01 00:00:00";
  } else {
    std::cerr << "meander: forecast synth: --kind must be nj-shelf or jet (got '" << o.kind << "')\n";
    return kExitBadInput;
  }
  try {
    write_synthetic_forecast(o.out, s);
  } catch (const std::exception& e) {
    std::cerr << "meander: forecast synth: " << e.what() << "\n";
    return kExitIo;
  }
  std::printf("wrote %s (%s layout, %s, %d x %d points, %zu depths, %d times)\n", o.out.c_str(),
              o.layout.c_str(), o.kind.c_str(), s.nlon, s.nlat, s.depths_m.size(), s.ntimes);
  return kExitOk;
}

}  // namespace meander::app
