#pragma once
// A point cloud from world coordinates in double precision: the origin the
// readers choose for it and the float positions relative to that origin
// (PointCloud::positions). Every reader that holds a scan's coordinates as
// doubles, and the Python module's arrays, make their clouds here, so that
// the same points get the same origin, positions and overflow error from
// any of them.

#include <pbpr/error.h>
#include <pbpr/point_cloud.h>

#include <cstddef>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr {

/// The origin of a cloud whose world coordinates span [lo, hi]: its centre
/// when the coordinates are large next to the extent (geo-referenced scans,
/// or a cloud a thousandth of its distance from 0 across), else 0, so that
/// the float positions keep the detail of double input.
glm::dvec3 chooseOrigin(const glm::dvec3& lo, const glm::dvec3& hi);

/// A finite world point whose position relative to the cloud's origin is
/// beyond what a float holds. The message: "WHO: point I lies at (X, Y, Z)
/// from the cloud's origin, which overflows 32-bit positions (...)".
class PositionOverflowError : public Error {
 public:
  PositionOverflowError(const std::string& who, std::size_t index, const glm::dvec3& local);
  std::size_t index;  ///< the first such point
  glm::dvec3 local;   ///< where it lies from the origin
};

/// A cloud named `name` of the `world` points: origin = chooseOrigin() of
/// their bounds, positions the floats of each point less the origin; no
/// other attribute and no scan. A point that is not finite stays so (for
/// PointCloud::validate to name); one that is finite but overflows its
/// float throws PositionOverflowError naming `name`.
PointCloud cloudFromWorld(const std::vector<glm::dvec3>& world, const std::string& name);

}  // namespace pbpr
