// `meander calibrate` (issue 13, docs/uncertainty.md): the data-derived uncertainty bounds and the
// coverage they reach, without planning.
//
//   meander calibrate --pairs F:A[,F:A...] [--holdout F:A,...] [--coverage 0.95]
//                     [--method linear|conformal] [--window-km L --window-h T] [--config M]
//   meander calibrate --forecast F --members M1,M2,... [--statistic envelope|quantile]
//                     [--quantile 0.9] [--scale 1] [--truths T1,...] [--config M]
//   meander calibrate --config M          (a mission on current_mode calibrated: its derivation)
//
// With --config the files are read over the mission's box and depths (as `meander plan` would),
// else whole. Exit 0, or 2 for bad input (the reason on stderr).
#include "apps/commands.hpp"
#include "config/mission_config.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/uncertainty_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace meander::app {

namespace {

constexpr const char* kTool = "meander calibrate";

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// "F:A,F:A" -> pairs keyed "--pairs[i]".
std::vector<ForecastPairConfig> parse_pairs(const std::string& text, const std::string& option) {
  std::vector<ForecastPairConfig> out;
  for (const std::string& item : split(text, ',')) {
    const auto colon = item.rfind(':');
    const std::string key = option + "[" + std::to_string(out.size()) + "]";
    if (colon == std::string::npos || colon == 0 || colon + 1 == item.size())
      throw ConfigError(kTool, key, "'" + item + "' is no FORECAST:ANALYSIS pair");
    out.push_back({{item.substr(0, colon)}, {item.substr(colon + 1)}, key});
  }
  if (out.empty()) throw ConfigError(kTool, option, "needs at least one FORECAST:ANALYSIS pair");
  return out;
}

std::string pct(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::isfinite(f) ? "%5.1f %%" : "    -  ", 100.0 * f);
  return buf;
}

int calibrate(const CalibrationConfig& c, const ForecastReadOptions& o) {
  const BoundsDerivation d = calibrate_from_pairs(c, o, kTool);
  std::printf("meander calibrate: %zu pair%s, %zu %s per component, coverage target %s\n", d.sources,
              d.sources == 1 ? "" : "s", d.samples, c.window.enabled() ? "windows" : "samples", pct(c.coverage).c_str());
  if (c.window.enabled() || c.method == QuantileMethod::conformal) std::printf("  %s\n", d.text.c_str());
  std::printf("               bound      in-sample   held out%s\n",
              d.holdout_pairs ? (" (" + std::to_string(d.holdout_pairs) + " pairs, " +
                                 std::to_string(d.holdout_samples) + " samples)").c_str()
                              : " (none: --holdout)");
  std::printf("  current_u    %.4f m/s   %s     %s\n", d.u_mps, pct(d.coverage_u).c_str(),
              pct(d.holdout_coverage_u).c_str());
  std::printf("  current_v    %.4f m/s   %s     %s\n", d.v_mps, pct(d.coverage_v).c_str(),
              pct(d.holdout_coverage_v).c_str());
  std::printf("  both                     %s     %s\n", pct(d.coverage_both).c_str(),
              pct(d.holdout_coverage_both).c_str());
  std::printf("  mission      uncertainty: { current_mode: absolute, current_u: %.4f, current_v: %.4f }\n", d.u_mps,
              d.v_mps);
  return 0;
}

int ensemble(const std::string& forecast, const std::vector<std::string>& member_files, const std::string& statistic,
             double quantile, double scale, const std::vector<std::string>& truths, const ForecastReadOptions& o) {
  EnsembleConfig e;
  for (const auto& f : member_files) e.members.push_back({f});
  if (statistic == "quantile")
    e.statistic = EnsembleConfig::Statistic::quantile;
  else if (statistic != "envelope")
    throw ConfigError(kTool, "--statistic", "must be envelope or quantile (got '" + statistic + "')");
  if (!(quantile > 0.0 && quantile <= 1.0))
    throw ConfigError(kTool, "--quantile", "must lie in (0, 1]");
  e.quantile = quantile;
  if (!(scale > 0.0 && std::isfinite(scale)))
    throw ConfigError(kTool, "--scale", "must be a number > 0");
  if (e.members.empty()) throw ConfigError(kTool, "--members", "needs at least one member file");
  ForecastGrid g;
  try {
    g = read_forecast(forecast, o);
  } catch (const ForecastError& ex) {
    throw ConfigError(kTool, "--forecast", ex.what());
  }
  const BoundsDerivation d = apply_ensemble(e, o, forecast, kTool, g);
  std::printf("meander calibrate: %s\n", d.text.c_str());
  if (scale != 1.0) std::printf("  half-width x %g (uncertainty.current: %g)\n", scale, scale);
  for (std::size_t t = 0; t < truths.size(); ++t) {
    const std::string key = "--truths[" + std::to_string(t) + "]";
    ForecastGrid truth;
    try {
      truth = read_forecast(truths[t], o);
    } catch (const ForecastError& ex) {
      throw ConfigError(kTool, key, ex.what());
    }
    if (const std::string why = grid_difference(g, truth, true); !why.empty())
      throw ConfigError(kTool, key, truths[t] + " is not on the forecast's grid: " + why);
    std::size_t n = 0, in_u = 0, in_v = 0, in_both = 0;
    for (std::size_t i = 0; i < g.u_mps.size(); ++i) {
      if (!std::isfinite(g.u_err_mps[i]) || !std::isfinite(truth.u_mps[i]) || !std::isfinite(truth.v_mps[i])) continue;
      ++n;
      const bool u = std::abs(static_cast<double>(truth.u_mps[i]) - g.u_mps[i]) <= scale * g.u_err_mps[i];
      const bool v = std::abs(static_cast<double>(truth.v_mps[i]) - g.v_mps[i]) <= scale * g.v_err_mps[i];
      in_u += u;
      in_v += v;
      in_both += u && v;
    }
    const double nn = static_cast<double>(n);
    std::printf("  truth %s: %zu samples, coverage u %s, v %s, both %s\n", truths[t].c_str(), n,
                pct(static_cast<double>(in_u) / nn).c_str(), pct(static_cast<double>(in_v) / nn).c_str(),
                pct(static_cast<double>(in_both) / nn).c_str());
  }
  return 0;
}

}  // namespace

int run_calibrate(const CalibrateOptions& a) {
  try {
    ForecastReadOptions o;
    MissionConfig mission;
    if (!a.config.empty()) {
      mission = load_mission_config(a.config);
      if (a.pairs.empty() && a.forecast.empty()) {
        // The mission's own calibration, as `meander plan` derives it.
        if (mission.data_uncertainty.source != DataUncertaintyConfig::Source::calibrated)
          throw ConfigError(kTool, "--config",
                            a.config + " is not on current_mode calibrated: give --pairs or --forecast with --members");
        std::printf("meander calibrate: %s\n", mission.data_uncertainty.derived.text.c_str());
        std::printf("  mission      uncertainty: { current_mode: absolute, current_u: %.4f, current_v: %.4f }\n",
                    mission.data_uncertainty.derived.u_mps, mission.data_uncertainty.derived.v_mps);
        return kExitOk;
      }
      o = mission_box_options(mission);
    }
    if (!a.pairs.empty() == !a.forecast.empty())
      throw ConfigError(kTool, "", "give --pairs (calibration), --forecast with --members (ensemble), or --config "
                                   "with a mission on current_mode calibrated");
    if (!a.pairs.empty()) {
      CalibrationConfig c;
      c.pairs = parse_pairs(a.pairs, "--pairs");
      if (!a.holdout.empty()) c.holdout = parse_pairs(a.holdout, "--holdout");
      c.coverage = a.coverage;
      if (a.method == "conformal")
        c.method = QuantileMethod::conformal;
      else if (a.method != "linear")
        throw ConfigError(kTool, "--method", "must be linear or conformal (got '" + a.method + "')");
      if ((a.window_km > 0.0) != (a.window_h > 0.0) || !(a.window_km >= 0.0) || !(a.window_h >= 0.0))
        throw ConfigError(kTool, a.window_km > 0.0 ? "--window-h" : "--window-km",
                          "a window needs both --window-km and --window-h, each > 0");
      c.window.length_m = 1000.0 * a.window_km;
      c.window.time_s = 3600.0 * a.window_h;
      return calibrate(c, o);
    }
    return ensemble(a.forecast, split(a.members, ','), a.statistic, a.quantile, a.scale, split(a.truths, ','), o);
  } catch (const ConfigError& e) {  // names its file: the mission, or meander calibrate's option
    std::cerr << (e.file() == kTool ? "" : "meander calibrate: ") << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {  // ForecastError, invalid_argument: bad input too
    std::cerr << "meander calibrate: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace meander::app
