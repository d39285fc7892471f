#pragma once
// The library's point set: float positions relative to a double-precision
// origin (so scans in large coordinates keep their precision), optional
// per-point colour and a scan id per point.

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr {

/// An axis-aligned box in the cloud's local (origin-relative) frame.
struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  bool empty = true;

  void extend(const glm::vec3& p);
  glm::vec3 centre() const { return 0.5f * (min + max); }
  /// Radius of the bounding sphere around centre() (half the diagonal).
  float radius() const;
};

/// A sphere enclosing every point (centred on the bounds; not the minimal one).
struct BoundingSphere {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

struct PointCloud {
  glm::dvec3 origin{0.0};              ///< world = origin + position
  std::vector<glm::vec3> positions;    ///< relative to origin
  std::vector<glm::u8vec3> colors;     ///< empty, or one RGB8 per point
  std::vector<std::uint16_t> scanIds;  ///< empty, or one per point
  std::string name;                    ///< where it came from (a path or builtin:NAME)

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
  bool hasColor() const { return !colors.empty(); }

  /// Bounds of the positions (local frame).
  Bounds bounds() const;
  /// The sphere around bounds().centre() through the farthest point.
  BoundingSphere boundingSphere() const;

  /// Throws pbpr::Error naming the cloud when the per-point arrays disagree
  /// in length or a position is not finite.
  void validate() const;
};

}  // namespace pbpr
