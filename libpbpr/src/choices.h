#pragma once
// Enum <-> name tables for the settings' enums: one list gives the name, the
// parser and the "choose one of" message (settings_names.cpp).

#include <pbpr/error.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pbpr::detail {

template <typename E, std::size_t N>
E parseChoice(std::string_view s, const char* what, const std::pair<const char*, E> (&choices)[N]) {
  std::string list;
  for (const auto& [name, value] : choices) {
    if (s == name) return value;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  throw UsageError("unknown " + std::string(what) + " '" + std::string(s) + "': choose one of " +
                   list);
}

template <typename E, std::size_t N>
std::string_view nameOf(E v, const std::pair<const char*, E> (&choices)[N]) {
  for (const auto& [name, value] : choices)
    if (value == v) return name;
  return "unknown";
}

template <typename E, std::size_t N>
std::vector<std::string> namesOf(const std::pair<const char*, E> (&choices)[N]) {
  std::vector<std::string> names;
  for (const auto& choice : choices) names.emplace_back(choice.first);
  return names;
}

}  // namespace pbpr::detail
