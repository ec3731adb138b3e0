// A forecast's provider from its global attributes (see forecast_provider.hpp).
#include "config/forecast_provider.hpp"

#include <algorithm>
#include <cctype>

namespace meander {

namespace {

/// Code points shown as a space: controls, line/paragraph separators, bidirectional marks,
/// embeddings, overrides and isolates (they reorder a terminal's or a log viewer's line), BOM.
bool shown_as_space(char32_t c) {
  return c < 0x20 || (c >= 0x7f && c <= 0x9f) || c == 0x061c || c == 0x200e || c == 0x200f ||
         (c >= 0x2028 && c <= 0x202e) || (c >= 0x2066 && c <= 0x2069) || c == 0xfeff;
}

/// Decodes one UTF-8 character at s[i]; returns its length, or 0 for an invalid sequence
/// (overlong, surrogate, above U+10FFFF, truncated).
std::size_t decode(std::string_view s, std::size_t i, char32_t& c) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char b0 = b(0);
  std::size_t n = 0;
  if (b0 < 0x80) {
    c = b0;
    return 1;
  }
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
    c = b0 & 0x1f;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    c = b0 & 0x0f;
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    c = b0 & 0x07;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xc0) != 0x80) return 0;
    c = (c << 6) | (b(k) & 0x3f);
  }
  if ((n == 3 && c < 0x800) || (n == 4 && (c < 0x10000 || c > 0x10ffff)) || (c >= 0xd800 && c <= 0xdfff))
    return 0;
  return n;
}

std::string lower_ascii(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

}  // namespace

std::string clean_metadata_text(std::string_view raw, std::size_t max_bytes) {
  max_bytes = std::max<std::size_t>(max_bytes, 4);
  std::string out;
  out.reserve(std::min(raw.size(), max_bytes + 8));
  bool space = false;  // a space is due before the next character
  for (std::size_t i = 0; i < raw.size() && out.size() <= max_bytes + 4;) {
    char32_t c = 0;
    const std::size_t n = decode(raw, i, c);
    if (n == 0) {  // one invalid byte: U+FFFD
      if (space && !out.empty()) out += ' ';
      space = false;
      out += "\xEF\xBF\xBD";
      ++i;
      continue;
    }
    if (c == ' ' || shown_as_space(c)) {
      space = true;
    } else {
      if (space && !out.empty()) out += ' ';
      space = false;
      out.append(raw.substr(i, n));
    }
    i += n;
  }
  if (out.size() > max_bytes) {
    std::size_t cut = max_bytes - 3;
    while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xc0) == 0x80) --cut;
    out.resize(cut);
    while (!out.empty() && out.back() == ' ') out.pop_back();
    out += "...";
  }
  return out;
}

const std::vector<const char*>& provider_attribute_names() {
  static const std::vector<const char*> names{"institution", "producer", "creator_institution",
                                              "product_id",  "product",  "title",
                                              "source",      "type",     "experiment"};
  return names;
}

ForecastProvider describe_provider(const std::vector<std::pair<std::string, std::string>>& raw) {
  ForecastProvider p;
  auto value = [&](const char* name) -> std::string {
    for (const auto& [n, v] : p.attributes)
      if (n == name) return v;
    return {};
  };
  for (const char* name : provider_attribute_names()) {
    const auto it = std::find_if(raw.begin(), raw.end(), [&](const auto& a) { return a.first == name; });
    if (it == raw.end()) continue;
    std::string v = clean_metadata_text(it->second, kProviderAttributeMaxBytes);
    if (!v.empty()) p.attributes.emplace_back(name, std::move(v));
  }
  std::string org;
  for (const char* name : {"institution", "producer", "creator_institution"})
    if (org.empty()) org = value(name);
  std::string product;
  for (const char* name : {"product_id", "product", "title", "source", "type"})
    if (product.empty()) product = value(name);
  const std::string lo = lower_ascii(org), lp = lower_ascii(product);
  if (!lo.empty() && !lp.empty() && (lo.find(lp) != std::string::npos || lp.find(lo) != std::string::npos)) {
    if (product.size() > org.size()) org = product;  // keep the longer of the two
    product.clear();
  }
  std::string line = org;
  if (!product.empty()) line += (line.empty() ? "" : ", ") + product;
  if (std::string e = value("experiment"); !e.empty()) {
    if (lower_ascii(e).rfind("expt", 0) != 0) e = "expt_" + e;
    if (lower_ascii(line).find(lower_ascii(e)) == std::string::npos) line += (line.empty() ? "" : " ") + ("(" + e + ")");
  }
  p.line = clean_metadata_text(line, kProviderLineMaxBytes);
  return p;
}

}  // namespace meander
