/**
# Methods chosen by name

Every variant of the suite (projection, Laplacian, source, free-surface
criterion, preconditioner) is chosen by a name in a scene, never by a
number. Each enum carries one table of (name, value) pairs; these two
helpers turn a name into its value, refusing an unknown one with a message
that lists the known names, and a value back into its name.
*/
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace isph {

template <class E, std::size_t N>
using NameTable = std::array<std::pair<std::string_view, E>, N>;

/// The value named `name` in `table`; std::invalid_argument naming `what`
/// and the known names otherwise.
template <class E, std::size_t N>
[[nodiscard]] E choose_by_name(std::string_view what, std::string_view name, const NameTable<E, N>& table) {
  for (const auto& [n, v] : table) {
    if (n == name) return v;
  }
  std::string known;
  for (const auto& entry : table) known += (known.empty() ? "" : ", ") + std::string(entry.first);
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (known: " +
                              known + ")");
}

/// The name of `value` in `table` ("unknown" if absent).
template <class E, std::size_t N>
[[nodiscard]] const char* name_of(E value, const NameTable<E, N>& table) {
  for (const auto& [n, v] : table) {
    if (v == value) return n.data();
  }
  return "unknown";
}

}  // namespace isph
