// Geographic missions planned from forecast files: parsing, building, every mission-level bad
// input, and planning on a file that samples the analytic jet against the jet itself.
#include "config/geodesy.hpp"
#include "config/mission_config.hpp"
#include "config/problem_builder.hpp"
#include "config/netcdf_forecast.hpp"
#include "domain/fields.hpp"
#include "domain/gridded_field.hpp"

#include <netcdf.h>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace meander;
namespace fs = std::filesystem;

namespace {

constexpr double kJune1 = 1717200000.0;  // 2024-06-01T00:00:00Z

/// A scratch directory with one small HYCOM-layout forecast: 1/20 degree over
/// [-74, -73] x [39, 40], depths 0, 10, 50 m, 49 hourly times from 2024-06-01T00Z, a uniform
/// eastward 0.1 m/s current, land west of -73.8 and the sea floor at 30 m east of -73.2.
struct Scratch {
  fs::path dir;
  fs::path nc;
  Scratch() {
    dir = fs::temp_directory_path() / ("meander_forecast_mission_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    nc = dir / "forecast.nc";
    SyntheticForecastSpec s;
    s.layout = SyntheticForecastSpec::Layout::hycom;
    s.lon0_deg = -74.0;
    s.lon1_deg = -73.0;
    s.lat0_deg = 39.0;
    s.lat1_deg = 40.0;
    s.nlon = 21;
    s.nlat = 21;
    s.depths_m = {0.0, 10.0, 50.0};
    s.ntimes = 49;
    s.time_units = "hours since 2000-01-01 00:00:00";
    s.start_hours = (kJune1 - 946684800.0) / 3600.0;
    s.velocity_mps = [](double lon, double, double depth, double) {
      if (lon > -73.2 && depth > 30.0) return std::pair<double, double>{std::nan(""), std::nan("")};
      return std::pair<double, double>{0.1, 0.0};
    };
    s.is_land = [](double lon, double) { return lon < -73.8; };
    write_synthetic_forecast(nc.string(), s);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path write_mission(const std::string& yaml) const {
    const fs::path p = dir / "mission.yaml";
    std::ofstream(p) << yaml;
    return p;
  }
};

std::string mission(const std::string& field_extra = "", const std::string& start = "{ lon: -73.6, lat: 39.5 }",
                    const std::string& goal = "{ lon: -73.3, lat: 39.5 }",
                    const std::string& departure = "\"2024-06-01T02:00:00Z\"",
                    const std::string& domain = "{ lon: [-73.75, -73.05], lat: [39.2, 39.8] }") {
  return "field: { kind: forecast, files: [forecast.nc]" + field_extra + " }\n"
         "vehicle: { speed: 0.3 }\n"
         "domain: " + domain + "\n"
         "graph: { spacing: 2000, connectivity: 16 }\n"
         "search: { algorithm: A*TVE }\n"
         "mission: { start: " + start + ", goal: " + goal + ", departure_time: " + departure + " }\n";
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a geographic mission is planned in metres about its origin", "[forecast-mission]") {
  const Scratch s;
  const MissionConfig m = load_mission_config(s.write_mission(mission()).string());
  REQUIRE(m.geo.enabled);
  CHECK(m.field.forecast.files.at(0) == (s.dir / "forecast.nc").string());  // relative to the config
  CHECK(m.geo.origin_lon_deg == Approx(-73.4));
  CHECK(m.geo.origin_lat_deg == Approx(39.5));
  CHECK(m.geo.depart_unix_s == kJune1 + 7200.0);
  CHECK(m.departure_time == 0.0);
  // Start 0.2 degrees west of the origin at 39.5 N: about 17.2 km.
  CHECK(m.start.x() == Approx(-0.2 * 111320.0 * std::cos(39.5 * kPi / 180.0)).epsilon(0.01));
  CHECK(std::abs(m.start.y()) < 50.0);
  CHECK(m.domain.contains(m.start));
  CHECK(m.domain.contains(m.goal));

  const PlanningProblem p = make_problem(m);
  REQUIRE(p.field != nullptr);
  CHECK(p.dive_profiles.empty());
  CHECK_FALSE(p.graph->has_land());  // the box lies east of the coast at -73.8
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  // 0.3 m/s through water plus 0.1 m/s following current between the snapped vertices.
  const double dist = (r.path.back().position - r.path.front().position).norm();
  CHECK(r.arrival.hi == Approx(dist / 0.4).epsilon(0.02));
  const GeoFrame f = geo_frame(m);
  REQUIRE(f.mapping);
  CHECK(f.epoch_unix_s == kJune1 + 7200.0);
}

TEST_CASE("the forecast's land masks the graph", "[forecast-mission]") {
  const Scratch s;
  const MissionConfig m = load_mission_config(
      s.write_mission(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }",
                              "\"2024-06-01T02:00:00Z\"", "{ lon: [-73.95, -73.05], lat: [39.2, 39.8] }"))
          .string());
  const PlanningProblem p = make_problem(m);
  REQUIRE(p.graph->has_land());
  double lon, lat;
  for (VertexId v = 0; v < p.graph->vertex_count(); ++v) {
    m.geo.mapping->to_geographic(p.graph->position(v).x(), p.graph->position(v).y(), lon, lat);
    if (lon < -73.87) CHECK(p.graph->vertex_in_land(v));  // a grid cell west of the coast
    if (lon > -73.7) CHECK_FALSE(p.graph->vertex_in_land(v));
  }
}

TEST_CASE("a geographic box can be given in metres about an origin", "[forecast-mission]") {
  const Scratch s;
  const MissionConfig m = load_mission_config(
      s.write_mission(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }",
                              "\"2024-06-01T02:00:00Z\"",
                              "{ x: [-20000, 20000], y: [-15000, 15000], origin: [-73.45, 39.5] }"))
          .string());
  CHECK(m.domain.x_min == -20000.0);
  CHECK(m.geo.lon_min_deg < -73.6);
  CHECK(m.geo.lon_max_deg > -73.3);
  CHECK(run_search(make_problem(m)).status == SearchStatus::found);
}

TEST_CASE("dive profiles become one field each and the route records them", "[forecast-mission]") {
  const Scratch s;
  const MissionConfig m =
      load_mission_config(s.write_mission(mission(", dive_profiles: [[0, 10], [0, 50]]")).string());
  const PlanningProblem p = make_problem(m);
  REQUIRE(p.dive_profiles.size() == 2);
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  // The deep band has no data east of -73.2 but the route stays west of it; both bands carry the
  // same current, so ties go to the first.
  for (std::size_t i = 1; i < r.path.size(); ++i) CHECK(r.path[i].profile == 0);
}

TEST_CASE("mission-level bad input names the key and the forecast", "[forecast-mission]") {
  const Scratch s;
  auto fails = [&](const std::string& yaml) {
    return error_of([&] { make_problem(load_mission_config(s.write_mission(yaml).string())); });
  };
  // Start on land (west of -73.8) inside the box.
  std::string e = fails(mission("", "{ lon: -73.85, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }",
                                "\"2024-06-01T02:00:00Z\"", "{ lon: [-73.95, -73.05], lat: [39.2, 39.8] }"));
  CHECK(e.find("mission.start: lies on land") != std::string::npos);
  CHECK(e.find("forecast.nc") != std::string::npos);
  // Goal outside the forecast's coverage (the box reaches past the grid's east edge).
  e = fails(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -72.95, lat: 39.5 }",
                    "\"2024-06-01T02:00:00Z\"", "{ lon: [-73.75, -72.9], lat: [39.2, 39.8] }"));
  CHECK(e.find("mission.goal: lies outside the forecast's coverage") != std::string::npos);
  // Departure before and after the forecast.
  e = fails(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }", "\"2024-05-30T00:00:00Z\""));
  CHECK(e.find("mission.departure_time: 2024-05-30T00:00:00Z is outside the forecast's times") !=
        std::string::npos);
  e = fails(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }", "\"2024-06-04T00:00:00Z\""));
  CHECK(e.find("outside the forecast's times") != std::string::npos);
  // ... unless the last slice is held on purpose.
  CHECK(fails(mission(", hold_last_slice: true", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }",
                      "\"2024-06-04T00:00:00Z\"")) == "");
  // A time that is not ISO 8601.
  e = fails(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }", "\"tomorrow\""));
  CHECK(e.find("mission.departure_time: must be a UTC time in ISO 8601") != std::string::npos);
  // A dive profile whose top lies below every depth of the file (a bottom there is flown to
  // the floor or the deepest level with data).
  e = fails(mission(", dive_profiles: [[0, 10], [100, 500]]"));
  CHECK(e.find("field.dive_profiles[1]") != std::string::npos);
  CHECK(e.find("its top lies below the deepest level") != std::string::npos);
  CHECK(fails(mission(", dive_profiles: [[0, 10], [0, 500]]")) == "");
  // A missing forecast file.
  e = fails("field: { kind: forecast, files: [nowhere.nc] }\n" + mission().substr(mission().find('\n') + 1));
  CHECK(e.find("nowhere.nc") != std::string::npos);
  // Planar keys in a geographic mission, and a start given as a list.
  e = fails(mission("", "[-73.6, 39.5]"));
  CHECK(e.find("mission.start") != std::string::npos);
  e = fails(mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }", "\"2024-06-01T02:00:00Z\"",
                    "{ lon: [-73.75, -73.05], y: [39.2, 39.8] }"));
  CHECK(e.find("domain") != std::string::npos);
  // Start outside the box.
  e = fails(mission("", "{ lon: -73.9, lat: 39.5 }"));
  CHECK(e.find("mission.start: (lon -73.9, lat 39.5) lies outside the domain") != std::string::npos);
}

TEST_CASE("planning on a file sampling the jet matches planning on the jet", "[forecast-mission]") {
  // The jet in metres: length unit 10 km, velocity unit 1 m/s, time unit 1e4 s, on the tangent
  // plane about (-73.5, 39.0) with x = 1e4 (X - 5), y = 1e4 Y. The file samples it every
  // 0.01 degree (about 0.09 length units) and 0.3 time units.
  const fs::path dir = fs::temp_directory_path() / ("meander_jet_file_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto map = std::make_shared<LocalCartesianMapping>(-73.5, 39.0);
  const MeanderingJet jet;
  SyntheticForecastSpec s;
  s.layout = SyntheticForecastSpec::Layout::copernicus;
  s.lon0_deg = -74.15;
  s.lon1_deg = -72.85;
  s.lat0_deg = 38.6;
  s.lat1_deg = 39.4;
  s.nlon = 131;
  s.nlat = 81;
  s.depths_m = {0.0};
  s.ntimes = 60;
  s.dt_hours = 3000.0 / 3600.0;
  s.time_units = "hours since 2024-06-01 00:00:00";
  s.velocity_mps = [&](double lon, double lat, double, double t) {
    double x, y;
    map->to_planar(lon, lat, x, y);
    Vec2 c;
    jet.velocity(x / 1e4 + 5.0, y / 1e4, (t - kJune1) / 1e4, c);
    const double a = map->east_to_x_angle_rad(x, y);
    return std::pair<double, double>{c.x() * std::cos(a) + c.y() * std::sin(a),
                                     -c.x() * std::sin(a) + c.y() * std::cos(a)};
  };
  write_synthetic_forecast((dir / "jet.nc").string(), s);
  double lon_s, lat_s, lon_g, lat_g;
  map->to_geographic(-40000.0, -30000.0, lon_s, lat_s);  // SP1 (1, -3)
  map->to_geographic(40000.0, 30000.0, lon_g, lat_g);    // goal (9, 3)
  char yaml[1024];
  std::snprintf(yaml, sizeof yaml,
                "field: { kind: forecast, files: [jet.nc] }\n"
                "vehicle: { speed: 0.5 }\n"
                "domain: { x: [-50000, 50000], y: [-40000, 40000], origin: [-73.5, 39.0] }\n"
                "graph: { spacing: 2000, connectivity: 16 }\n"
                "search: { algorithm: ZA*TVE }\n"
                "cost: { max_substep_time_fraction: 2 }\n"
                "mission: { start: { lon: %.10f, lat: %.10f }, goal: { lon: %.10f, lat: %.10f },\n"
                "           departure_time: \"2024-06-01T00:00:00Z\" }\n",
                lon_s, lat_s, lon_g, lat_g);
  std::ofstream(dir / "jet.yaml") << yaml;
  const SearchResult file_route = run_search(make_problem(load_mission_config((dir / "jet.yaml").string())));

  PlanningProblem analytic;
  analytic.field = std::make_shared<MeanderingJet>();
  analytic.graph = std::make_shared<GridGraph>(Rect{0, 10, -4, 4}, 0.2, 16);
  analytic.vehicle_speed = 0.5;
  analytic.search.algorithm = Algorithm::zastar_tve;
  analytic.start = {1, -3};
  analytic.goal = {9, 3};
  const SearchResult jet_route = run_search(analytic);
  REQUIRE(file_route.status == SearchStatus::found);
  REQUIRE(jet_route.status == SearchStatus::found);
  const double file_units = file_route.arrival.hi / 1e4;
  INFO("file " << file_units << " vs jet " << jet_route.arrival.hi);
  WARN("jet sampled in a file: travel time " << file_units << " units against " << jet_route.arrival.hi
       << " on the analytic jet");
  CHECK(file_units == Approx(jet_route.arrival.hi).epsilon(0.01));
  // The same vertices, up to a couple of local swaps.
  REQUIRE(file_route.path.size() > 10);
  double worst = 0.0;
  for (const auto& w : file_route.path) {
    const Vec2 q(w.position.x() / 1e4 + 5.0, w.position.y() / 1e4);
    double best = 1e9;
    for (const auto& v : jet_route.path) best = std::min(best, (v.position - q).norm());
    worst = std::max(worst, best);
  }
  CHECK(worst <= 0.5);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST_CASE("a packed HYCOM file interpolates like an independent bilinear-linear computation",
          "[forecast-mission]") {
  // File: 0.05 degree grid over [-74, -73] x [39, 40] (0..360 longitudes), hourly, packed shorts
  // (scale 0.001) with land (fill -30000) west of -73.8. Query: the planning frame about
  // (-73.4, 39.5). Expected: unpack the four corners by hand, bilinear in lon/lat, linear in
  // time, rotate (east, north) into the plane.
  const Scratch s;  // writes its own file; we write another with a richer field
  const fs::path nc = s.dir / "packed.nc";
  auto f = [](double lon, double lat, double t) {
    const double h = (t - kJune1) / 3600.0;
    return std::pair<double, double>{0.2 * std::sin(3.0 * lon) + 0.05 * h, 0.1 * std::cos(4.0 * lat) - 0.01 * h};
  };
  SyntheticForecastSpec spec;
  spec.layout = SyntheticForecastSpec::Layout::hycom;
  spec.lon0_deg = 286.0;
  spec.lon1_deg = 287.0;
  spec.lat0_deg = 39.0;
  spec.lat1_deg = 40.0;
  spec.nlon = 21;
  spec.nlat = 21;
  spec.depths_m = {0.0};
  spec.ntimes = 6;
  spec.start_hours = (kJune1 - 946684800.0) / 3600.0;
  spec.velocity_mps = [&](double lon, double lat, double, double t) { return f(lon - 360.0, lat, t); };
  spec.is_land = [](double lon, double) { return lon - 360.0 < -73.8; };
  write_synthetic_forecast(nc.string(), spec);

  const ForecastGrid grid = read_forecast(nc.string());
  const LocalCartesianMapping map(-73.4, 39.5);
  GriddedFieldOptions o;
  o.epoch_unix_s = kJune1;
  const GriddedField field(grid, DepthBand{0, 0}, map, Rect{-40000, 40000, -50000, 50000}, o);
  auto packed = [&](double lon, double lat, double t, int c) {
    const auto uv = f(lon, lat, t);
    const double v = c == 0 ? uv.first : uv.second;
    return std::round(v / 0.001) * static_cast<double>(0.001f);
  };
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(-30000, 30000), uy(-45000, 45000), ut(0, 5 * 3600.0);
  for (int n = 0; n < 2000; ++n) {
    const double x = ux(rng), y = uy(rng), t = ut(rng);
    double lon, lat;
    map.to_geographic(x, y, lon, lat);  // east of -73.76: every corner is water
    const double fi = (lon + 74.0) / 0.05, fj = (lat - 39.0) / 0.05;
    const int i = static_cast<int>(std::floor(fi)), j = static_cast<int>(std::floor(fj));
    const double wi = fi - i, wj = fj - j;
    const int k = static_cast<int>(std::floor(t / 3600.0));
    const double wt = t / 3600.0 - k;
    Vec2 c;
    REQUIRE(field.velocity(x, y, t, c) == FieldStatus::ok);
    double en[2];
    for (int comp = 0; comp < 2; ++comp) {
      auto at = [&](int tk) {
        const double t_k = kJune1 + 3600.0 * tk;
        const double lon0 = -74.0 + 0.05 * i, lat0 = 39.0 + 0.05 * j;
        const double a = packed(lon0, lat0, t_k, comp), b = packed(lon0 + 0.05, lat0, t_k, comp);
        const double cc = packed(lon0, lat0 + 0.05, t_k, comp), d = packed(lon0 + 0.05, lat0 + 0.05, t_k, comp);
        return (1 - wj) * ((1 - wi) * a + wi * b) + wj * ((1 - wi) * cc + wi * d);
      };
      en[comp] = (1 - wt) * at(k) + wt * at(k + 1);
    }
    const double a = map.east_to_x_angle_rad(x, y);
    CHECK(c.x() == Approx(en[0] * std::cos(a) - en[1] * std::sin(a)).margin(2e-6));
    CHECK(c.y() == Approx(en[0] * std::sin(a) + en[1] * std::cos(a)).margin(2e-6));
  }
  // West of -73.8 the file holds fill values: land, never interpolated.
  int land = 0;
  for (double y = -40000; y <= 40000; y += 5000) {
    Vec2 c;
    land += field.velocity(-39000.0, y, 1800.0, c) == FieldStatus::land;
  }
  CHECK(land == 17);
}

TEST_CASE("forecast error variables set the robust box point by point", "[forecast-mission]") {
  const Scratch s;
  // Add error standard deviations (0.05 m/s everywhere) to the scratch forecast.
  int nc = 0;
  REQUIRE(nc_open(s.nc.c_str(), NC_WRITE, &nc) == NC_NOERR);
  REQUIRE(nc_redef(nc) == NC_NOERR);
  int u_id = 0, ndims = 0, dims[NC_MAX_VAR_DIMS];
  REQUIRE(nc_inq_varid(nc, "water_u", &u_id) == NC_NOERR);
  REQUIRE(nc_inq_varndims(nc, u_id, &ndims) == NC_NOERR);
  REQUIRE(nc_inq_vardimid(nc, u_id, dims) == NC_NOERR);
  int eu = 0, ev = 0;
  REQUIRE(nc_def_var(nc, "u_std", NC_FLOAT, ndims, dims, &eu) == NC_NOERR);
  REQUIRE(nc_def_var(nc, "v_std", NC_FLOAT, ndims, dims, &ev) == NC_NOERR);
  for (int id : {eu, ev}) REQUIRE(nc_put_att_text(nc, id, "units", 3, "m/s") == NC_NOERR);
  REQUIRE(nc_enddef(nc) == NC_NOERR);
  std::size_t total = 1;
  for (int d = 0; d < ndims; ++d) {
    std::size_t len = 0;
    nc_inq_dimlen(nc, dims[d], &len);
    total *= len;
  }
  const std::vector<float> err(total, 0.05f);
  REQUIRE(nc_put_var_float(nc, eu, err.data()) == NC_NOERR);
  REQUIRE(nc_put_var_float(nc, ev, err.data()) == NC_NOERR);
  REQUIRE(nc_close(nc) == NC_NOERR);

  auto plan = [&](const std::string& field_extra, const std::string& uncertainty) {
    std::string y = mission(field_extra);
    y.replace(y.find("search: { algorithm: A*TVE }"), 28, "search: { algorithm: RA*TVE }\nuncertainty: " + uncertainty);
    return run_search(make_problem(load_mission_config(s.write_mission(y).string())));
  };
  const SearchResult by_file = plan(", u_err_var: u_std, v_err_var: v_std", "{ current: 2, current_mode: forecast }");
  const SearchResult fixed = plan("", "{ current: 0.1, current_mode: absolute }");
  const SearchResult nominal = plan("", "{ current: 0 }");
  REQUIRE(by_file.status == SearchStatus::found);
  REQUIRE(fixed.status == SearchStatus::found);
  // Two standard deviations of 0.05 m/s is a 0.1 m/s box; the conservative rotation into the
  // plane (under a degree here) can only widen it a little.
  CHECK(by_file.arrival.hi >= fixed.arrival.hi - 1e-6);
  CHECK(by_file.arrival.hi <= fixed.arrival.hi * 1.03);
  CHECK(by_file.arrival.lo <= nominal.arrival.hi);
  CHECK(by_file.arrival.hi > nominal.arrival.hi);
}

TEST_CASE("a route that outlasts the forecast says so", "[forecast-mission]") {
  const Scratch s;  // 46 h of forecast after the departure; at 0.02 m/s in a 0.1 m/s following
                    // current the 26 km take 60 h
  std::string y = mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }",
                          "\"2024-06-01T02:00:00Z\"");
  y.replace(y.find("vehicle: { speed: 0.3 }"), 23, "vehicle: { speed: 0.02 }");
  const SearchResult r = run_search(make_problem(load_mission_config(s.write_mission(y).string())));
  CHECK(r.status == SearchStatus::no_route);
  INFO(r.message);
  CHECK(r.counters.past_coverage > 0);
  CHECK(r.no_route_kind == "coverage_ended");
  CHECK(r.message.find("time coverage ended before the route could be finished") !=
        std::string::npos);
  CHECK(r.message.find("nominal arrival estimate") != std::string::npos);
}

TEST_CASE("longitudes may be written in either convention", "[forecast-mission]") {
  const Scratch s;  // the file is -180..180
  // A 0..360 box, a -180..180 start, a 0..360 goal and a 0..360 land rectangle on the way.
  const std::string base = mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: 286.7, lat: 39.5 }",
                                   "\"2024-06-01T02:00:00Z\"", "{ lon: [286.25, 286.95], lat: [39.2, 39.8] }");
  const MissionConfig open = load_mission_config(s.write_mission(base).string());
  const PlanningProblem p_open = make_problem(open);
  CHECK(p_open.graph->nx() < 40);  // the reader kept the box, not the whole axis
  const SearchResult r_open = run_search(p_open);
  REQUIRE(r_open.status == SearchStatus::found);
  std::string walled = base;
  walled.replace(walled.find("graph: { spacing: 2000, connectivity: 16 }"), 42,
                 "graph: { spacing: 2000, connectivity: 16, forbidden: [{ lon: [286.5, 286.55], lat: [39.2, 39.8] }] }");
  const SearchResult r_walled = run_search(make_problem(load_mission_config(s.write_mission(walled).string())));
  CHECK(r_walled.status == SearchStatus::no_route);
}

TEST_CASE("water in any dive profile is water, whatever the profiles' order", "[forecast-mission]") {
  // East of -73.2 the 50 m level is missing: the floor is taken at 10 m, so the 20-50 m band
  // (its top below the floor) is land there and only the surface band flies.
  const Scratch s;
  const std::string y = mission(", dive_profiles: [[20, 50], [0, 0]]", "{ lon: -73.15, lat: 39.5 }",
                                "{ lon: -73.4, lat: 39.5 }");
  const PlanningProblem p = make_problem(load_mission_config(s.write_mission(y).string()));
  const SearchResult r = run_search(p);
  REQUIRE(r.status == SearchStatus::found);
  CHECK(r.path[1].profile == 1);  // the first leg, east of -73.2, can only fly the shallow band
}

TEST_CASE("a departure at the forecast's last time is refused", "[forecast-mission]") {
  const Scratch s;  // hourly times up to 2024-06-03T00:00Z
  const std::string y = mission("", "{ lon: -73.6, lat: 39.5 }", "{ lon: -73.3, lat: 39.5 }",
                                "\"2024-06-03T00:00:00Z\"");
  const std::string e = error_of([&] { make_problem(load_mission_config(s.write_mission(y).string())); });
  CHECK(e.find("mission.departure_time: 2024-06-03T00:00:00Z is outside the forecast's times") !=
        std::string::npos);
}

TEST_CASE("the altimeter margin and minimum water are read, checked and reach the fields",
          "[forecast-mission][floor]") {
  const Scratch s;
  MissionConfig m = load_mission_config(s.write_mission(mission()).string());
  CHECK(m.field.forecast.altimeter_margin_m == 10.0);
  CHECK(m.field.forecast.min_water_m == 5.0);
  m = load_mission_config(
      s.write_mission(mission(", altimeter_margin_m: 2.5, min_water_m: 0")).string());
  CHECK(m.field.forecast.altimeter_margin_m == 2.5);
  CHECK(m.field.forecast.min_water_m == 0.0);
  auto parse_error = [&](const std::string& extra) {
    return error_of([&] { load_mission_config(s.write_mission(mission(extra)).string()); });
  };
  CHECK(parse_error(", altimeter_margin_m: -1").find("field.altimeter_margin_m: must be >= 0 (got -1)") !=
        std::string::npos);
  CHECK(parse_error(", altimeter_margin_m: ten").find("field.altimeter_margin_m: must be a number") !=
        std::string::npos);
  CHECK(parse_error(", altimeter_margin_m: [1]").find("field.altimeter_margin_m") != std::string::npos);
  CHECK(parse_error(", min_water_m: -0.5").find("field.min_water_m: must be >= 0 (got -0.5)") !=
        std::string::npos);
  CHECK(parse_error(", min_water_m: \"5\"").find("field.min_water_m: must be a number") != std::string::npos);
  CHECK(parse_error(", min_water_m: .nan").find("field.min_water_m") != std::string::npos);
  // East of -73.2 the floor is taken at 10 m (the 50 m level is missing). A 0-50 m band leaves
  // 10 - 10 = 0 m there: land by default, water without a margin or a minimum.
  const std::string east = mission(", dive_profiles: [[0, 50]]", "{ lon: -73.15, lat: 39.5 }",
                                   "{ lon: -73.4, lat: 39.5 }");
  const std::string e = error_of([&] { make_problem(load_mission_config(s.write_mission(east).string())); });
  CHECK(e.find("mission.start: lies on land") != std::string::npos);
  const std::string no_margin = mission(", dive_profiles: [[0, 50]], altimeter_margin_m: 0",
                                        "{ lon: -73.15, lat: 39.5 }", "{ lon: -73.4, lat: 39.5 }");
  CHECK(run_search(make_problem(load_mission_config(s.write_mission(no_margin).string()))).status ==
        SearchStatus::found);
  const std::string no_minimum = mission(", dive_profiles: [[0, 50]], min_water_m: 0",
                                         "{ lon: -73.15, lat: 39.5 }", "{ lon: -73.4, lat: 39.5 }");
  CHECK(run_search(make_problem(load_mission_config(s.write_mission(no_minimum).string()))).status ==
        SearchStatus::found);
}

TEST_CASE("a 0-1000 m dive profile plans on a shelf forecast (issue 9, case 4)", "[forecast-mission][floor]") {
  // HYCOM's levels to 1000 m over a shelf whose floor deepens from 20 m (-74) to 200 m (-73);
  // every level below the floor is fill. No column has water at 1000 m.
  const fs::path dir = fs::temp_directory_path() / ("meander_floor_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  SyntheticForecastSpec spec;
  spec.layout = SyntheticForecastSpec::Layout::hycom;
  spec.lon0_deg = -74.0;
  spec.lon1_deg = -73.0;
  spec.lat0_deg = 39.0;
  spec.lat1_deg = 40.0;
  spec.nlon = 21;
  spec.nlat = 21;
  spec.depths_m = {0, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40, 45, 50, 60,
                   70, 80, 90, 100, 125, 150, 200, 250, 300, 400, 500, 600, 700, 800, 900, 1000};
  spec.ntimes = 49;
  spec.time_units = "hours since 2000-01-01 00:00:00";
  spec.start_hours = (kJune1 - 946684800.0) / 3600.0;
  spec.velocity_mps = [](double lon, double, double depth, double) {
    if (depth > 20.0 + 180.0 * (lon + 74.0)) return std::pair<double, double>{std::nan(""), std::nan("")};
    return std::pair<double, double>{0.2 - 0.0005 * depth, 0.05};
  };
  spec.is_land = [](double, double) { return false; };
  write_synthetic_forecast((dir / "forecast.nc").string(), spec);
  const fs::path yaml = dir / "mission.yaml";
  std::ofstream(yaml) << mission(", dive_profiles: [[0, 1000]]", "{ lon: -73.8, lat: 39.5 }",
                                 "{ lon: -73.2, lat: 39.5 }", "\"2024-06-01T02:00:00Z\"",
                                 "{ lon: [-73.9, -73.1], lat: [39.2, 39.8] }");
  const PlanningProblem p = make_problem(load_mission_config(yaml.string()));
  CHECK_FALSE(p.graph->has_land());
  const SearchResult r = run_search(p);
  CHECK(r.status == SearchStatus::found);
  // A profile the water is too shallow for everywhere is still refused at the start.
  std::ofstream(yaml) << mission(", dive_profiles: [[0, 1000]], min_water_m: 500", "{ lon: -73.8, lat: 39.5 }",
                                 "{ lon: -73.2, lat: 39.5 }", "\"2024-06-01T02:00:00Z\"",
                                 "{ lon: [-73.9, -73.1], lat: [39.2, 39.8] }");
  const std::string e = error_of([&] { make_problem(load_mission_config(yaml.string())); });
  CHECK(e.find("mission.start: lies on land") != std::string::npos);
  std::error_code ec;
  fs::remove_all(dir, ec);
}
