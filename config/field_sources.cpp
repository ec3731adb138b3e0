// The registry of field sources (see field_sources.hpp).
#include "config/field_sources.hpp"

namespace meander {

const std::vector<FieldSource>& field_sources() {
  static const std::vector<FieldSource> all{meandering_jet_field_source(), uniform_field_source(),
                                            linear_field_source(), forecast_field_source()};
  return all;
}

const FieldSource* find_field_source(FieldConfig::Kind kind) noexcept {
  for (const auto& s : field_sources())
    if (s.kind == kind) return &s;
  return nullptr;
}

const FieldSource* find_field_source(std::string_view name) noexcept {
  for (const auto& s : field_sources())
    if (name == s.name) return &s;
  return nullptr;
}

std::string field_source_names(const char* last, bool include_geographic) {
  std::vector<std::string> names;
  for (const auto& s : field_sources())
    if (include_geographic || !s.geographic) names.emplace_back(s.name);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
  return out;
}

const FieldSource& read_field_map(const yaml::Reader& r, const YAML::Node& n, FieldConfig& f) {
  const yaml::Section s(r, n, "field");
  const std::string names = field_source_names();
  const YAML::Node kind_node = s.require("kind", "one of " + names);
  const std::string kind = r.text(kind_node, "field.kind");
  const FieldSource* source = find_field_source(kind);
  if (source == nullptr)
    r.fail("field.kind", "unknown field kind '" + kind + "' (valid kinds: " + names + ")", &kind_node);
  r.check_keys(n, "field", source->keys, std::string("not a key of field kind ") + source->name);
  f.kind = source->kind;
  source->read(r, s, f);
  return *source;
}

// FieldConfig::Kind's spelling is the registry's (declared in mission_config.hpp).

const char* to_string(FieldConfig::Kind k) noexcept {
  const FieldSource* s = find_field_source(k);
  return s != nullptr ? s->name : "field";
}

std::optional<FieldConfig::Kind> field_kind_from_string(std::string_view text) noexcept {
  const FieldSource* s = find_field_source(text);
  if (s == nullptr) return std::nullopt;
  return s->kind;
}

}  // namespace meander
