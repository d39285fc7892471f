#pragma once
// The one table of property and field names that every reader maps to the
// cloud's attributes (the PLY and PCD block readers and PCL's path), so
// that a file yields the same attributes whichever reader reads it. The
// first name (or family) a file has wins.

#include <array>
#include <optional>

namespace pbpr::io::names {

/// Colour as three channels: all three of one family, of one type.
inline constexpr std::array<std::array<const char*, 3>, 3> kColorChannels = {{
    {"red", "green", "blue"},
    {"r", "g", "b"},
    {"diffuse_red", "diffuse_green", "diffuse_blue"},
}};

/// Colour as one packed 32-bit word, 0x00RRGGBB (PCD; PCL's PLY reader packs
/// uchar red green blue into "rgb").
inline constexpr std::array<const char*, 2> kPackedColor = {"rgb", "rgba"};

inline constexpr std::array<const char*, 2> kIntensity = {"intensity", "scalar_intensity"};

/// Normals: all three of one family.
inline constexpr std::array<std::array<const char*, 3>, 2> kNormals = {{
    {"nx", "ny", "nz"},
    {"normal_x", "normal_y", "normal_z"},
}};

/// The first of `candidates` that `find` (a name to std::optional<Field>
/// or pointer) finds.
template <class Names, class Find>
auto firstOf(const Names& candidates, Find find) -> decltype(find(candidates[0])) {
  for (const char* name : candidates) {
    if (auto f = find(name)) return f;
  }
  return {};
}

/// The first family of which all three names are found: the three fields,
/// or nothing. `partial` is set when a family is found only in part.
template <class Families, class Find>
auto firstFamily(const Families& families, Find find, bool* partial = nullptr)
    -> std::optional<std::array<decltype(find("")), 3>> {
  for (const auto& family : families) {
    std::array<decltype(find("")), 3> fields{find(family[0]), find(family[1]), find(family[2])};
    const int present = bool(fields[0]) + bool(fields[1]) + bool(fields[2]);
    if (present == 3) return fields;
    if (present > 0 && partial != nullptr) *partial = true;
  }
  return std::nullopt;
}

}  // namespace pbpr::io::names
