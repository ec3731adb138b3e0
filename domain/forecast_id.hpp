#pragma once
/// The identity of one forecast a plan was made on: which snapshot (version), what the
/// operator calls it (label), where it came from (files, run time) and what time it covers.
/// Pure data; the runtime, the daemon and the scenario runner carry it from ingestion into plan
/// events, route.json and status.json, so an output can never name one forecast and show another.

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace meander {

struct ForecastId {
  /// 1, 2, 3, ... in the order the runtime accepted snapshots; 0 for a forecast that is not
  /// versioned (the mission's own field in `meander plan`) or was rejected.
  std::uint64_t version = 0;
  /// What logs and outputs call it: the label given with it, else the file names (", "
  /// between them), else the analytic field's kind ("meandering_jet").
  std::string label;
  /// The netCDF files that contributed time slices, oldest run first; empty for an analytic field.
  std::vector<std::string> files;
  /// The newest contributing run's issue time (forecast_reference_time, HYCOM tau:time_origin,
  /// Copernicus bulletin_date), seconds since 1970-01-01T00:00:00Z; NaN when the files do not say.
  double run_unix_s = std::numeric_limits<double>::quiet_NaN();
  /// First and last time the kept slices cover, seconds since 1970-01-01T00:00:00Z; NaN for an
  /// analytic field (defined at every time).
  double coverage_begin_unix_s = std::numeric_limits<double>::quiet_NaN();
  double coverage_end_unix_s = std::numeric_limits<double>::quiet_NaN();
  /// Who made it: the newest contributing run's provider line from its global attributes
  /// ("Naval Oceanographic Office, HYCOM archive file (expt_93.0)"), cleaned and at most 160
  /// bytes (config/forecast_provider.hpp); empty when the files name nobody or for an analytic
  /// field. `provider_attributes`: the attributes it was made from (name, cleaned value).
  std::string provider;
  std::vector<std::pair<std::string, std::string>> provider_attributes;
  /// Warnings from reading it that did not stop it (files of one series naming different
  /// providers), one line each; every output that logs the forecast's loading repeats them.
  std::vector<std::string> warnings;
};

}  // namespace meander
