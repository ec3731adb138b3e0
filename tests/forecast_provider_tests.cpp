// The forecast's provider (issue 11): config/forecast_provider.hpp's cleaning and composition,
// and the reader's provider, series warning and velocity storage on files written by
// python3-netcdf4 (tests/data/write_provider_forecasts.py, an independent writer; those tests
// warn and skip without it) and by the build's own synthetic writer.

#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "config/forecast_provider.hpp"
#include "config/netcdf_forecast.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using meander::clean_metadata_text;
using meander::describe_provider;
using meander::ForecastGrid;
using meander::ForecastReadOptions;
using meander::read_forecast;
using meander::read_forecast_series;
using meander::SyntheticForecastSpec;
using meander::write_synthetic_forecast;

/// True when `s` is valid UTF-8 without control characters: nlohmann's strict dump throws on
/// invalid UTF-8, and the JSON of a clean text holds no escapes but for quotes.
bool clean_json_text(const std::string& s) {
  std::string dumped;
  try {
    dumped = nlohmann::json(s).dump();  // error_handler_t::strict
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7f) return false;
  return nlohmann::json::parse(dumped).get<std::string>() == s && dumped.find("\\u") == std::string::npos;
}

fs::path scratch() {
  struct Dir {
    fs::path path = fs::temp_directory_path() / ("meander_provider_tests_" + std::to_string(::getpid()));
    Dir() { fs::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// The directory the python writer filled (once per run); empty without python3-netcdf4.
std::string python_files() {
  static const std::string dir = [] {
    const std::string python = MEANDER_TEST_PYTHON;
    if (python.empty()) return std::string();
    const fs::path d = scratch() / "python";
    fs::create_directories(d);
    const std::string cmd = python + " " + MEANDER_PROVIDER_WRITER + " " + d.string() + " > /dev/null";
    return std::system(cmd.c_str()) == 0 ? d.string() : std::string();
  }();
  return dir;
}

std::string attribute(const ForecastGrid& g, const std::string& name) {
  for (const auto& [n, v] : g.provider_attributes)
    if (n == name) return v;
  return "<absent>";
}

SyntheticForecastSpec small_spec(SyntheticForecastSpec::Layout layout) {
  SyntheticForecastSpec s;
  s.layout = layout;
  s.lon0_deg = -74.0;
  s.lon1_deg = -73.0;
  s.lat0_deg = 39.0;
  s.lat1_deg = 40.0;
  s.nlon = 5;
  s.nlat = 5;
  s.depths_m = {0.0, 10.0};
  s.ntimes = 3;
  s.run_time = "2024-06-01 00:00:00";
  s.velocity_mps = [](double, double, double, double) { return std::pair<double, double>{0.1, 0.0}; };
  return s;
}

}  // namespace

TEST_CASE("Metadata text is made valid UTF-8 without controls, on one line", "[provider]") {
  CHECK(clean_metadata_text("  Naval  Oceanographic\tOffice\r\n", 160) == "Naval Oceanographic Office");
  CHECK(clean_metadata_text("red\x1b[31m!\x07", 160) == "red [31m!");
  CHECK(clean_metadata_text(std::string("a\0b", 3), 160) == "a b");
  // Invalid UTF-8: a stray continuation byte, an overlong '/', a surrogate, a truncated tail.
  CHECK(clean_metadata_text("x\x80y", 160) == "x\xEF\xBF\xBDy");
  CHECK(clean_metadata_text("\xC0\xAF", 160) == "\xEF\xBF\xBD\xEF\xBF\xBD");
  CHECK(clean_metadata_text("\xED\xA0\x80", 160) == "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");
  CHECK(clean_metadata_text("ok\xE2\x82", 160) == "ok\xEF\xBF\xBD\xEF\xBF\xBD");
  // Bidirectional overrides, C1 controls and line separators become spaces; other text stays.
  CHECK(clean_metadata_text("a\xE2\x80\xAE" "b\xC2\x85" "c\xE2\x80\xA8" "d", 160) == "a b c d");
  CHECK(clean_metadata_text("M\xC3\xA9t\xC3\xA9o-France \xE2\x80\x94 \xE6\xB5\xB7", 160) ==
        "M\xC3\xA9t\xC3\xA9o-France \xE2\x80\x94 \xE6\xB5\xB7");
  CHECK(clean_metadata_text("", 160).empty());
  CHECK(clean_metadata_text("\n\t ", 160).empty());
}

TEST_CASE("Long metadata text is cut at a character boundary and ends in ...", "[provider]") {
  CHECK(clean_metadata_text(std::string(10, 'a'), 10) == std::string(10, 'a'));
  CHECK(clean_metadata_text(std::string(11, 'a'), 10) == "aaaaaaa...");
  // 3-byte characters: the cut never splits one.
  std::string wide;
  for (int i = 0; i < 20; ++i) wide += "\xE6\xB5\xB7";
  const std::string cut = clean_metadata_text(wide, 16);
  CHECK(cut.size() <= 16);
  CHECK(cut == "\xE6\xB5\xB7\xE6\xB5\xB7\xE6\xB5\xB7\xE6\xB5\xB7...");
  CHECK(clean_json_text(cut));
  // A 1 MB hostile text: bounded, clean.
  std::string hostile;
  for (int i = 0; i < 100000; ++i) hostile += "\x1b[2J\xff\n\xE2\x80\xAE";
  const std::string h = clean_metadata_text(hostile, meander::kProviderLineMaxBytes);
  CHECK(h.size() <= meander::kProviderLineMaxBytes);
  CHECK(clean_json_text(h));
}

TEST_CASE("The provider line follows HYCOM, Copernicus, CF/ACDD and ROMS conventions", "[provider]") {
  CHECK(describe_provider({{"institution", "Naval Oceanographic Office"},
                           {"source", "HYCOM archive file"},
                           {"title", "HYCOM GOFS 3.1"},
                           {"experiment", "93.0"},
                           {"history", "archv2ncdf3z"}})
            .line == "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)");
  CHECK(describe_provider({{"institution", "Fleet Numerical Meteorology and Oceanography Center"},
                           {"source", "HYCOM archive file"}})
            .line == "Fleet Numerical Meteorology and Oceanography Center, HYCOM archive file");
  CHECK(describe_provider({{"title", "Global Ocean Physics Analysis and Forecast"},
                           {"institution", "Mercator Ocean International"},
                           {"product_id", "GLOBAL_ANALYSISFORECAST_PHY_001_024"}})
            .line == "Mercator Ocean International, GLOBAL_ANALYSISFORECAST_PHY_001_024");
  CHECK(describe_provider({{"type", "ROMS/TOMS history file"}}).line == "ROMS/TOMS history file");
  CHECK(describe_provider({{"producer", "CMEMS"}, {"product", "NWSHELF"}}).line == "CMEMS, NWSHELF");
  // The organisation's name repeated in the product is said once; "expt_" is not doubled.
  CHECK(describe_provider({{"institution", "MERCATOR OCEAN"}, {"title", "Mercator Ocean"}}).line ==
        "MERCATOR OCEAN");
  CHECK(describe_provider({{"source", "HYCOM"}, {"experiment", "expt_93.0"}}).line == "HYCOM (expt_93.0)");
  CHECK(describe_provider({{"history", "ncks"}, {"Conventions", "CF-1.6"}}).line.empty());
  CHECK(describe_provider({}).attributes.empty());
  // Attributes kept in the documented order, cleaned, empty ones left out.
  const auto p = describe_provider({{"source", "S\n1"}, {"institution", "I"}, {"title", "  "}});
  REQUIRE(p.attributes.size() == 2);
  CHECK(p.attributes[0] == std::pair<std::string, std::string>{"institution", "I"});
  CHECK(p.attributes[1] == std::pair<std::string, std::string>{"source", "S 1"});
}

TEST_CASE("The provider is read from python-written HYCOM and Copernicus files", "[provider]") {
  const std::string dir = python_files();
  if (dir.empty()) {
    WARN("no /usr/bin/python3 with netCDF4 and numpy: python-written provider files skipped");
    return;
  }
  const ForecastGrid hycom = read_forecast_series({dir + "/hycom_navo.nc"});
  CHECK(hycom.provider == "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)");
  CHECK(attribute(hycom, "institution") == "Naval Oceanographic Office");
  CHECK(attribute(hycom, "source") == "HYCOM archive file");
  CHECK(attribute(hycom, "experiment") == "93.0");
  CHECK(attribute(hycom, "history") == "<absent>");  // not a provider attribute
  CHECK(hycom.run_time_s == 1717200000.0);
  CHECK(hycom.warnings.empty());
  // read_forecast (one file, no series) names the provider too.
  CHECK(read_forecast(dir + "/hycom_navo.nc").provider == hycom.provider);

  const ForecastGrid cop = read_forecast_series({dir + "/copernicus.nc"});
  CHECK(cop.provider == "Mercator Ocean International, GLOBAL_ANALYSISFORECAST_PHY_001_024");
  CHECK(attribute(cop, "title") == "Global Ocean Physics Analysis and Forecast");
  CHECK(attribute(cop, "source") == "MERCATOR GLO12");
}

TEST_CASE("Hostile provider attributes are capped and cleaned, never an error", "[provider][bad]") {
  const std::string dir = python_files();
  if (dir.empty()) {
    WARN("no /usr/bin/python3 with netCDF4 and numpy: python-written provider files skipped");
    return;
  }
  // A 10 kB institution with escapes, newlines, NUL, invalid UTF-8, a bidi override and a C1
  // control; an NC_STRING title with escapes; a numeric source (left out); a newline in the
  // experiment.
  const ForecastGrid g = read_forecast_series({dir + "/hostile.nc"});
  CHECK(g.provider.size() <= meander::kProviderLineMaxBytes);
  CHECK_THAT(g.provider, Contains("Evil") && Contains("Institute of Oceans"));
  CHECK(g.provider.substr(g.provider.size() - 3) == "...");
  CHECK(clean_json_text(g.provider));
  for (const auto& [name, value] : g.provider_attributes) {
    CAPTURE(name);
    CHECK(value.size() <= meander::kProviderAttributeMaxBytes);
    CHECK(clean_json_text(value));
  }
  CHECK(attribute(g, "title") == "[31mred [0m title second line");
  CHECK(attribute(g, "source") == "<absent>");
  CHECK(attribute(g, "experiment") == "93.0 ; rm -rf /");
  CHECK(g.nt() == 49);  // and the data read as usual
}

TEST_CASE("A series reports the newest run's provider and warns when its files disagree",
          "[provider][series]") {
  const std::string dir = python_files();
  if (dir.empty()) {
    WARN("no /usr/bin/python3 with netCDF4 and numpy: python-written provider files skipped");
    return;
  }
  const std::string navo = dir + "/hycom_navo.nc", fnmoc = dir + "/hycom_fnmoc.nc";
  // FNMOC's run (12Z) is the newer whatever the list order.
  for (const auto& files : {std::vector<std::string>{navo, fnmoc}, std::vector<std::string>{fnmoc, navo}}) {
    const ForecastGrid g = read_forecast_series(files);
    CHECK(g.provider == "Fleet Numerical Meteorology and Oceanography Center, HYCOM archive file");
    CHECK(attribute(g, "institution") == "Fleet Numerical Meteorology and Oceanography Center");
    CHECK(g.run_time_s == 1717200000.0 + 12 * 3600.0);
    REQUIRE(g.warnings.size() == 1);
    CHECK_THAT(g.warnings[0], Contains("2 different providers") && Contains("hycom_navo.nc 'Naval Oceanographic") &&
                                  Contains("hycom_fnmoc.nc 'Fleet Numerical") &&
                                  Contains("reporting the newest run's"));
    CHECK(clean_json_text(g.warnings[0]));
  }
  // One provider twice: no warning.
  CHECK(read_forecast_series({navo, navo}).warnings.empty());
}

TEST_CASE("The provider is read from HYCOM and Copernicus files of the synthetic writer", "[provider]") {
  const fs::path d = scratch() / "synthetic";
  fs::create_directories(d);
  SyntheticForecastSpec h = small_spec(SyntheticForecastSpec::Layout::hycom);
  h.global_attributes = {{"institution", "Naval Oceanographic Office"},
                         {"source", "HYCOM archive file"},
                         {"title", "HYCOM GOFS 3.1"},
                         {"experiment", "93.0"}};
  write_synthetic_forecast((d / "h.nc").string(), h);
  const ForecastGrid gh = read_forecast_series({(d / "h.nc").string()});
  CHECK(gh.provider == "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)");
  CHECK(gh.run_time_s == 1717200000.0);

  SyntheticForecastSpec c = small_spec(SyntheticForecastSpec::Layout::copernicus);
  c.global_attributes = {{"institution", "Mercator Ocean International"},
                         {"product_id", "GLOBAL_ANALYSISFORECAST_PHY_001_024"}};
  write_synthetic_forecast((d / "c.nc").string(), c);
  CHECK(read_forecast_series({(d / "c.nc").string()}).provider ==
        "Mercator Ocean International, GLOBAL_ANALYSISFORECAST_PHY_001_024");

  // Without extra attributes the writer's own title names it.
  write_synthetic_forecast((d / "plain.nc").string(), small_spec(SyntheticForecastSpec::Layout::hycom));
  const ForecastGrid gp = read_forecast((d / "plain.nc").string());
  CHECK(gp.provider == "meander synthetic forecast");
  REQUIRE(gp.provider_attributes.size() == 1);
  CHECK(gp.provider_attributes[0].first == "title");
}

TEST_CASE("The reader records how the velocity variables are stored and what it kept",
          "[provider][storage]") {
  const fs::path d = scratch() / "storage";
  fs::create_directories(d);
  write_synthetic_forecast((d / "h.nc").string(), small_spec(SyntheticForecastSpec::Layout::hycom));
  const ForecastGrid h = read_forecast((d / "h.nc").string());
  REQUIRE(h.velocity_storage.size() == 2);
  CHECK(h.velocity_storage[0].name == "water_u");
  CHECK(h.velocity_storage[1].name == "water_v");
  CHECK(h.velocity_storage[0].type == "short");
  CHECK_FALSE(h.velocity_storage[0].chunked);  // classic format
  CHECK(h.velocity_storage[0].deflate_level == 0);

  const std::string dir = python_files();
  if (dir.empty()) {
    WARN("no /usr/bin/python3 with netCDF4 and numpy: python-written storage file skipped");
    return;
  }
  ForecastReadOptions o;  // 73.8..73.6 W: 5 of 21 longitudes plus one each side
  o.lon_min_deg = -73.8;
  o.lon_max_deg = -73.6;
  o.lat_min_deg = 39.0;
  o.lat_max_deg = 40.0;
  o.depth_max_m = 10.0;
  const ForecastGrid c = read_forecast(dir + "/copernicus.nc", o);
  REQUIRE(c.velocity_storage.size() == 2);
  const auto& s = c.velocity_storage[0];
  CHECK(s.name == "uo");
  CHECK(s.type == "float");
  CHECK(s.chunked);
  CHECK(s.deflate_level == 1);
  CHECK(s.shuffle);
  REQUIRE(s.dims.size() == 4);
  const std::vector<std::string> axes{"time", "depth", "latitude", "longitude"};
  const std::vector<std::size_t> chunks{1, 4, 21, 21}, lengths{49, 4, 21, 21};
  for (std::size_t k = 0; k < 4; ++k) {
    CAPTURE(k);
    CHECK(s.dims[k].axis == axes[k]);
    CHECK(s.dims[k].chunk == chunks[k]);
    CHECK(s.dims[k].length == lengths[k]);
  }
  CHECK(s.dims[0].kept == c.nt());
  CHECK(s.dims[0].chunks_touched == c.nt());  // one time per chunk
  CHECK(s.dims[1].kept == c.nz());
  CHECK(s.dims[3].kept == c.nx());
  CHECK(s.dims[3].chunks_touched == 1);
}
