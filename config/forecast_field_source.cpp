// The forecast field source: a geographic mission planned from netCDF forecast files
// (registered in field_sources.cpp; snapshots built by the forecast module,
// forecast_snapshot.cpp).
#include "config/number_text.hpp"
#include "config/field_sources.hpp"

#include <algorithm>
#include <sstream>

namespace meander {

namespace {

using config_text::format_number;
using config_text::got;

void read_forecast_field(const yaml::Reader& r, const yaml::Section& in, FieldConfig& f) {
  using yaml::describe;
  using yaml::index_key;
  ForecastFieldConfig& fc = f.forecast;
  const YAML::Node files = in.require("files", "list of netCDF forecast files");
  for (const auto& [item, item_key] : r.one_or_more(files, in.key("files"), "a file name", "file names"))
    fc.files.push_back(r.resolve_path(r.text(item, item_key)));
  auto opt_text = [&](const char* k) { return in.has(k) ? r.text(in.find(k), in.key(k)) : std::string(); };
  fc.u_var = opt_text("u_var");
  fc.v_var = opt_text("v_var");
  fc.u_err_var = opt_text("u_err_var");
  fc.v_err_var = opt_text("v_err_var");
  in.check(fc.u_err_var.empty() == fc.v_err_var.empty(), fc.u_err_var.empty() ? "v_err_var" : "u_err_var",
           "set both u_err_var and v_err_var, or neither");
  in.check(fc.u_var.empty() == fc.v_var.empty(), fc.u_var.empty() ? "v_var" : "u_var",
           "set both u_var and v_var, or neither");
  if (in.has("hold_last_slice"))
    fc.hold_last_slice = r.boolean(in.find("hold_last_slice"), in.key("hold_last_slice"));
  fc.hold_limit_h = in.number("hold_limit_h", fc.hold_limit_h);
  in.check(fc.hold_limit_h >= 0.0, "hold_limit_h", "must be >= 0 hours" + got(fc.hold_limit_h));
  in.check(!in.has("hold_limit_h") || fc.hold_last_slice, "hold_limit_h",
           "only means something with field.hold_last_slice: true");
  fc.surface_layer_m = in.number("surface_layer_m", fc.surface_layer_m);
  in.check(fc.surface_layer_m >= 0.0 && fc.surface_layer_m <= 50.0, "surface_layer_m",
           "must be between 0 and 50 m (the depth of the first level that still stands for the "
           "surface)" + got(fc.surface_layer_m));
  fc.table_spacing_m = in.number("table_spacing_m", fc.table_spacing_m);
  in.check(fc.table_spacing_m > 0.0, "table_spacing_m", "must be > 0" + got(fc.table_spacing_m));
  fc.altimeter_margin_m = in.number("altimeter_margin_m", fc.altimeter_margin_m);
  in.check(fc.altimeter_margin_m >= 0.0, "altimeter_margin_m", "must be >= 0" + got(fc.altimeter_margin_m));
  fc.min_water_m = in.number("min_water_m", fc.min_water_m);
  in.check(fc.min_water_m >= 0.0, "min_water_m", "must be >= 0" + got(fc.min_water_m));
  if (in.has("dive_profiles")) {
    const YAML::Node list = in.find("dive_profiles");
    const std::string key = in.key("dive_profiles");
    if (!list.IsSequence() || list.size() == 0)
      r.fail(key, "must be a non-empty list of depth bands [top_m, bottom_m] (got " + describe(list) + ")",
             &list);
    if (list.size() > 255) r.fail(key, "at most 255 dive profiles", &list);
    fc.dive_profiles.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item_key = index_key(key, i);
      const auto b = r.numbers(list[i], item_key, 2, "[top_m, bottom_m]");
      if (!(b[0] >= 0.0 && b[1] >= b[0])) {
        const YAML::Node item = list[i];
        // Depths written up (negative) or the wrong way round: say which way they go.
        std::string hint;
        if (b[0] <= 0.0 && b[1] <= 0.0 && (b[0] < 0.0 || b[1] < 0.0))
          hint = "; depths are metres positive down: [" + format_number(std::min(-b[0], -b[1]) + 0.0) +
                 ", " + format_number(std::max(-b[0], -b[1])) + "]?";
        else if (b[0] >= 0.0 && b[1] >= 0.0)
          hint = "; the top comes first: [" + format_number(b[1]) + ", " + format_number(b[0]) + "]?";
        r.fail(item_key, "must be [top_m, bottom_m] with 0 <= top_m <= bottom_m (got [" +
                             format_number(b[0]) + ", " + format_number(b[1]) + "])" + hint,
               &item);
      }
      fc.dive_profiles.push_back(DepthBand{b[0], b[1]});
    }
  }
}

}  // namespace

FieldSource forecast_field_source() {
  FieldSource s{FieldConfig::Kind::forecast, "forecast",
                {"kind", "files", "u_var", "v_var", "u_err_var", "v_err_var", "hold_last_slice",
                 "hold_limit_h", "dive_profiles", "surface_layer_m", "table_spacing_m",
                 "altimeter_margin_m", "min_water_m"}};
  s.geographic = true;
  s.read = read_forecast_field;
  s.file_snapshot = read_forecast_snapshot;
  s.mission_snapshot = [](const MissionConfig& m, const FieldConfig& f) {
    return read_forecast_snapshot(m, f.forecast.files, ForecastUse{});
  };
  s.describe = [](const FieldConfig&) { return std::string("forecast"); };
  return s;
}

}  // namespace meander
