#pragma once
/// Who made a forecast: the provider line and the attributes it comes from, read from a file's
/// global attributes (CF and ACDD `institution`, `source`, `title`, `product_id`; Copernicus
/// Marine `institution`, `product_id`, `title`; HYCOM `institution`, `source`, `experiment`;
/// ROMS `title`, `type`). Pure: the netCDF reader (netcdf_forecast.cpp) collects the raw text
/// and calls describe_provider. docs/forecasts.md, "Series and forecast runs".
///
/// Attribute text comes from files downloaded over the air and ends up in JSON, logs and the
/// pilot's terminal, so it is made safe first (clean_metadata_text): valid UTF-8, no control or
/// bidirectional-override characters, bounded length.

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meander {

/// Longest provider line, bytes (clean_metadata_text's cap).
inline constexpr std::size_t kProviderLineMaxBytes = 160;
/// Longest kept attribute value, bytes.
inline constexpr std::size_t kProviderAttributeMaxBytes = 256;
/// Attributes longer than this (bytes) are not read at all; their value reads
/// "(not read: N bytes)".
inline constexpr std::size_t kProviderAttributeReadLimit = 1u << 20;

/// `raw` made safe to print and to write into JSON: invalid UTF-8 sequences become U+FFFD,
/// control characters (C0, DEL, C1), line and paragraph separators and the bidirectional
/// embedding, override and isolate characters become spaces, runs of white space collapse to
/// one space and the ends are trimmed; then, when longer than `max_bytes` (>= 4), the text is
/// cut at a character boundary so that it ends in "..." within `max_bytes`.
std::string clean_metadata_text(std::string_view raw, std::size_t max_bytes);

/// The global attributes describe_provider looks at, in the order they are kept:
/// institution, producer, creator_institution, product_id, product, title, source, type,
/// experiment.
const std::vector<const char*>& provider_attribute_names();

/// A forecast file's provider.
struct ForecastProvider {
  /// One short human line, "<organisation>, <product> (expt_<experiment>)", e.g.
  /// "Naval Oceanographic Office, HYCOM archive file (expt_93.0)"; empty when the file names
  /// neither. At most kProviderLineMaxBytes.
  std::string line;
  /// The attributes found (name, cleaned value of at most kProviderAttributeMaxBytes), in
  /// provider_attribute_names() order; empty ones left out.
  std::vector<std::pair<std::string, std::string>> attributes;
};

/// The provider from raw global attribute text (name, value; names outside
/// provider_attribute_names() are ignored, as are repeated names after the first).
/// Organisation: institution, else producer, else creator_institution. Product: product_id,
/// else product, else title, else source, else type; left out when it repeats the
/// organisation. Experiment: HYCOM's `experiment` ("93.0" is shown as "expt_93.0").
ForecastProvider describe_provider(const std::vector<std::pair<std::string, std::string>>& raw);

}  // namespace meander
