#pragma once
/// Mission configuration: the YAML file format of `meander plan`, parsed into typed settings
/// (MissionConfig). Parsing only: config/problem_builder.hpp turns a MissionConfig into the
/// PlanningProblem and forecast snapshots, config/forecast_snapshot.hpp reads forecast files.
/// docs/config.md documents every key; `meander plan --example-config` prints a commented example.

#include "config/geodesy.hpp"
#include "config/uncertainty_calibration.hpp"
#include "domain/departure_scan.hpp"
#include "domain/energy_model.hpp"
#include "domain/fields.hpp"
#include "domain/forecast_id.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/gridded_field.hpp"
#include "domain/keep_out.hpp"
#include "domain/search.hpp"

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meander {

/// A configuration that cannot be used. what() reads "<file>: <key>: <reason>", for example
/// "mission.yaml: graph.connectivity: must be 8, 16 or 32 (got 12) (line 5)". Errors about the
/// file as a whole (unreadable, empty, YAML syntax) have an empty key and read "<file>: <reason>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, const std::string& reason)
      : std::runtime_error(key.empty() ? file + ": " + reason : file + ": " + key + ": " + reason),
        file_(std::move(file)),
        key_(std::move(key)) {}
  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// A gridded forecast from netCDF files (field kind `forecast`).
struct ForecastFieldConfig {
  std::vector<std::string> files;  ///< paths as resolved against the config file's folder
  std::string u_var, v_var;        ///< velocity variable overrides; empty: discovered
  std::string u_err_var, v_err_var;  ///< optional error standard-deviation variables
  bool hold_last_slice = false;    ///< hold the first/last time outside the forecast
  /// With hold_last_slice: the longest (hours, >= 0) the departure (or, for a forecast that
  /// arrives under way, the vehicle's time) may lie outside the forecast's times; further out
  /// is an error, as a slice that old is no forecast. `field.hold_limit_h`.
  double hold_limit_h = 24.0;
  /// A first depth level at most this deep (metres, >= 0) stands for the water above it, so a
  /// band may start at the surface; see GriddedFieldOptions::surface_layer_m.
  /// `field.surface_layer_m`. 3 m: Copernicus global (0.49 m), Mediterranean (1.02 m) and
  /// HYCOM (0 m) first levels all qualify.
  double surface_layer_m = 3.0;
  /// Depth bands a glider may fly (metres, positive down); each edge takes the fastest.
  std::vector<DepthBand> dive_profiles{DepthBand{0.0, 0.0}};
  double table_spacing_m = 500.0;  ///< planar -> geographic lookup table spacing
  /// A profile deeper than the water is flown to the floor less this (metres, >= 0); see
  /// GriddedFieldOptions::altimeter_margin_m.
  double altimeter_margin_m = GriddedFieldOptions{}.altimeter_margin_m;
  /// Least water (metres, >= 0) a profile cut by the floor must leave below its top, else the
  /// column is land for it; see GriddedFieldOptions::min_water_m.
  double min_water_m = GriddedFieldOptions{}.min_water_m;
};

/// Which current field to plan in, and its parameters.
struct FieldConfig {
  /// The YAML key `field.kind`; to_string gives the YAML spelling ("meandering_jet", ...).
  enum class Kind { meandering_jet, uniform, linear, forecast };
  Kind kind = Kind::meandering_jet;
  MeanderingJetParams jet;           ///< kind meandering_jet
  Vec2 velocity{0.0, 0.0};           ///< kind uniform: (u, v); kind linear: c0
  Eigen::Matrix2d gradient = Eigen::Matrix2d::Zero();  ///< kind linear: [[du_dx, du_dy], [dv_dx, dv_dy]]
  Vec2 origin{0.0, 0.0};             ///< kind linear: p0
  ForecastFieldConfig forecast;      ///< kind forecast
  Rect bounds;                       ///< kind linear: coverage; the parser sets it to the domain
};

/// `field.kind` as written in YAML: "meandering_jet", "uniform", "linear", "forecast".
const char* to_string(FieldConfig::Kind k) noexcept;
/// The inverse of to_string; nullopt for any other text.
std::optional<FieldConfig::Kind> field_kind_from_string(std::string_view text) noexcept;

/// A geographic mission (field kind `forecast`): WGS84 box, start and goal, UTC departure. The
/// planning frame is a local tangent plane in metres about `origin`, time is seconds after the
/// departure.
struct GeoMissionConfig {
  bool enabled = false;
  double lon_min_deg = 0.0, lon_max_deg = 0.0, lat_min_deg = 0.0, lat_max_deg = 0.0;
  double origin_lon_deg = 0.0, origin_lat_deg = 0.0;
  Vec2 start_lonlat{0.0, 0.0};
  Vec2 goal_lonlat{0.0, 0.0};
  double depart_unix_s = 0.0;
  std::shared_ptr<const GeoMapping> mapping;  ///< planning metres <-> WGS84
  /// graph.forbidden in a geographic mission: {lon: [min, max], lat: [min, max]} rectangles,
  /// stored as Rect{lon_min, lon_max, lat_min, lat_max}.
  std::vector<Rect> forbidden_lonlat;
};

/// One keep-out zone of `graph.keep_out` as built from the config: planning frame, field time.
struct KeepOutConfig {
  /// Polygons in the planning frame (lon/lat rings densified along the geodesic to <= 500 m
  /// per edge and mapped through the mission's GeoMapping), buffer in length units (metres in
  /// a geographic mission), closed windows in field time (seconds after the departure in a
  /// geographic mission).
  KeepOutZone zone;
  std::string key;   ///< where it was given: "graph.keep_out[1]"
  std::string file;  ///< the GeoJSON file it was read from (resolved path); empty: inline
};

/// Operator outputs of geographic missions (section `outputs`).
struct OutputConfig {
  int goto_max_waypoints = 8;         ///< cap on the goto file's num_waypoints (>= 2)
  double goto_wpt_dist_m = 100.0;     ///< list_when_wpt_dist (m, > 0)
  int goto_initial_wpt = 0;           ///< initial_wpt: 0..N-1, -1 after last achieved, -2 closest
  int goto_num_legs_to_run = -2;      ///< -2 traverse once, -1 loop, N > 0 legs
  std::string goto_file = "goto_l10.ma";  ///< file name of the goto list
  MoosGrid moos_grid = MoosGrid::utm;  ///< local grid of moos_points.txt (MOOS-IvP's own: UTM)
};

/// How the actor runtime runs a mission (section `runtime`; `meander scenario`, `meander daemon`
/// and PlannerRuntime read it, `meander plan` ignores it).
struct RuntimeConfig {
  int threads = 2;          ///< CAF scheduler threads (scheduler.max-threads), 1..64
  int costing_workers = 0;  ///< costing pool workers, 0..256; 0: as many as `threads`
  int slice_expansions = 32;  ///< expansions per coordinator slice (preemption granularity), 1..100000
  /// Speculative look-ahead expansions per costing round (CoordinatorSettings), -1..1024:
  /// -1 automatic (kDefaultLookaheadExpansions, 8), 0 off.
  int lookahead_expansions = -1;

  /// The worker count actually used: `costing_workers`, or `threads` when 0.
  int workers() const noexcept { return costing_workers > 0 ? costing_workers : threads; }
  /// The look-ahead actually used: `lookahead_expansions`, or kDefaultLookaheadExpansions when -1.
  int lookahead() const noexcept {
    return lookahead_expansions >= 0 ? lookahead_expansions
                                     : static_cast<int>(kDefaultLookaheadExpansions);
  }
};

/// The glider energy model and the battery fallback (section `energy`, docs/energy.md).
struct EnergyConfig {
  bool enabled = false;     ///< false: no battery monitoring (readings are ignored)
  GliderEnergyModel model;  ///< energy.hotel_w, ... (validated)
  /// The recovery point the battery monitor diverts to, planning frame (inside the domain, not
  /// on a land rectangle). In YAML {x, y} for planar missions, {lon, lat} for geographic ones.
  Vec2 fallback{0.0, 0.0};
  Vec2 fallback_lonlat{0.0, 0.0};  ///< geographic missions: the fallback as given (degrees)
};

/// A whole mission, as read from YAML. Units: the planning frame's (dimensionless for the
/// analytic fields).
struct MissionConfig {
  std::string source;                ///< file name, or "<embedded default mission>"
  FieldConfig field;
  double vehicle_speed = 0.5;        ///< vehicle.speed
  ErrorBounds errors;                ///< uncertainty.*
  /// uncertainty.current_mode ensemble / calibrated: the members or pairs, and (calibrated) what
  /// the parser derived from them; `errors` then holds the box as planned (forecast at sigma 1,
  /// or absolute m/s). config/uncertainty_calibration.hpp.
  DataUncertaintyConfig data_uncertainty;
  std::vector<ParameterPoint> interior_points;  ///< uncertainty.interior_points
  Rect domain;                       ///< domain.x, domain.y
  double spacing = 0.1;              ///< graph.spacing
  int connectivity = 16;             ///< graph.connectivity
  std::vector<Rect> forbidden;       ///< graph.forbidden: land rectangles
  std::vector<KeepOutConfig> keep_out;  ///< graph.keep_out: one entry per zone
  /// The same zones validated and indexed for the searches (null when there are none).
  std::shared_ptr<const KeepOutSet> keep_out_set;
  SearchSettings search;             ///< search.* (but search.refine)
  RefineSettings refine;             ///< search.refine -> refine.enabled (the rest: defaults)
  CostSettings cost;                 ///< cost.*
  RobustSettings robust;             ///< robust.*
  Vec2 start{0.0, 0.0};              ///< mission.start
  Vec2 goal{0.0, 0.0};               ///< mission.goal
  double departure_time = 0.0;       ///< mission.departure_time
  ScanSettings scan;                 ///< scan.* (used by `meander scan`)
  GeoMissionConfig geo;              ///< geographic missions only (field kind forecast)
  OutputConfig outputs;              ///< outputs.*
  RuntimeConfig runtime;             ///< runtime.* (actor runtime only)
  EnergyConfig energy;               ///< energy.* (actor runtime only)
  // Section `daemon` is accepted here but read by config/daemon_config.cpp (docs/daemon.md).
};

/// Reads and validates a YAML mission file. Throws ConfigError naming the file, the key and the
/// reason for: an unreadable file, YAML syntax errors, unknown keys, wrong types, missing
/// required keys, values out of range, start or goal outside the domain.
MissionConfig load_mission_config(const std::string& path);

/// The same for YAML text; `source_name` is used in error messages.
MissionConfig parse_mission_config(const std::string& yaml_text, const std::string& source_name);

/// The embedded default mission (the example: jet, RZA*TVE, SP1 to the goal).
const std::string& default_mission_yaml();

/// A commented example configuration listing every key with its default.
const std::string& example_config_yaml();

/// Seconds since 1970-01-01T00:00:00Z of an ISO 8601 UTC time ("2024-06-01T06:00:00Z",
/// "2024-06-01 06:00", "2024-06-01T06:00:00+02:00"). Throws std::invalid_argument.
double parse_utc(const std::string& text);

}  // namespace meander

