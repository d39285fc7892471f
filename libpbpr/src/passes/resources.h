#pragma once
// C++ names for the numbers of the binding table (shaders/bindings.h) that
// the shaders use: vertex attributes, storage bindings, and which colour
// attachment of a target holds what. Passes say `ResolvedTarget::E1`, never
// `color(2)`; the table is the one place the two languages agree.

#include <cstddef>

#include "gl/gl.h"
#include "shaders/bindings.h"

namespace pbpr {

enum class PointAttribute : GLuint {
  Position = PBPR_ATTRIBUTE_POSITION,
  Color = PBPR_ATTRIBUTE_COLOR,
  Normal = PBPR_ATTRIBUTE_NORMAL,
  E1 = PBPR_ATTRIBUTE_E1,
  Density = PBPR_ATTRIBUTE_DENSITY,
};

enum class StorageSlot : GLuint {
  Positions = PBPR_STORAGE_POSITIONS,
  Colors = PBPR_STORAGE_COLORS,
  Depths = PBPR_STORAGE_DEPTHS,
  Counts = PBPR_STORAGE_COUNTS,
  MaxCount = PBPR_STORAGE_MAX_COUNT,
  Moments = PBPR_STORAGE_MOMENTS,
  Ranges = PBPR_STORAGE_RANGES,
  Covered = PBPR_STORAGE_COVERED,
  Normals = PBPR_STORAGE_NORMALS,
};

enum class ResolvedTarget : std::size_t {
  Position = PBPR_RESOLVED_POSITION,
  Normal = PBPR_RESOLVED_NORMAL,
  E1 = PBPR_RESOLVED_E1,
  Color = PBPR_RESOLVED_COLOR,
  Eigen = PBPR_RESOLVED_EIGEN,
};
inline constexpr std::size_t kResolvedTargets = 5;

enum class ScreenTarget : std::size_t {
  Color = PBPR_SCREEN_COLOR,
  Normal = PBPR_SCREEN_NORMAL,
  Depth = PBPR_SCREEN_DEPTH,
  E1 = PBPR_SCREEN_E1,
  Count = PBPR_SCREEN_COUNT,
};
inline constexpr std::size_t kScreenTargets = 5;

inline constexpr std::size_t kMomentTargets = 4;  ///< PBPR_MOMENTS_0 .. 3

constexpr GLuint slot(StorageSlot s) {
  return static_cast<GLuint>(s);
}
constexpr GLuint location(PointAttribute a) {
  return static_cast<GLuint>(a);
}

}  // namespace pbpr
