#pragma once
/// Text names of the domain's enums that reach an output (route.json, logs, status files).
///
/// Each such enum `E` has, next to its definition, `const char* to_string(E) noexcept` and a
/// specialisation of `from_string<E>`, with `from_string<E>(to_string(e)) == e` for every value
/// (tests/domain_enum_tests.cpp checks). Names are snake_case except the paper's algorithm
/// names ("RZA*TVE"). to_string of a value outside the enum returns a placeholder that
/// from_string does not accept.

#include <cstddef>
#include <optional>
#include <string_view>

namespace meander {

/// The value named `text` (exact, case-sensitive unless the enum's header says otherwise);
/// nullopt when none is. Declared here, specialised next to each enum.
template <class E>
std::optional<E> from_string(std::string_view text) noexcept;

/// The value of `values` (every value of an enum) whose to_string is `text`: the body of most
/// from_string specialisations.
template <class E, std::size_t N>
std::optional<E> find_by_name(const E (&values)[N], std::string_view text) noexcept {
  for (E v : values)
    if (text == to_string(v)) return v;
  return std::nullopt;
}

}  // namespace meander
