#pragma once
// Positions become 32-bit floats relative to the cloud's origin
// (PointCloud::positions): a coordinate beyond a float's 3.4e38 from the
// origin turns into Inf there. The places that make floats from doubles
// (the sinks, cloudFromWorld, PointCloud::append) check each point and name
// the first that overflows with the value it had, rather than leaving an
// Inf for PointCloud::validate to call "not finite".

#include <pbpr/error.h>
#include <pbpr/point_cloud.h>
#include <pbpr/world_points.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/glm.hpp>
#include <limits>
#include <sstream>
#include <string>

namespace pbpr::io {

/// Whether `f`, a float position made from a finite double one, overflowed.
inline bool overflowed(const glm::vec3& f) {
  constexpr float kMax = std::numeric_limits<float>::max();
  return !(std::abs(f.x) <= kMax && std::abs(f.y) <= kMax && std::abs(f.z) <= kMax);
}

/// "WHO: point I lies at (X, Y, Z) from the cloud's origin, which overflows
/// 32-bit positions (...)": `local` is the point relative to the origin.
inline std::string overflowMessage(const std::string& who, std::size_t index,
                                   const glm::dvec3& local) {
  std::ostringstream m;
  m.precision(6);
  m << who << ": point " << index << " lies at (" << local.x << ", " << local.y << ", " << local.z
    << ") from the cloud's origin, which overflows 32-bit positions (a float holds at most "
    << std::numeric_limits<float>::max()
    << "; a corrupt file, a wrong scale, or binary data read with the wrong byte order?)";
  return m.str();
}

/// The float position of `local`; throws PositionOverflowError
/// (overflowMessage) when it overflows.
inline glm::vec3 floatPosition(const glm::dvec3& local, const std::string& who, std::size_t index) {
  const glm::vec3 f(local);
  if (overflowed(f) && std::isfinite(local.x) && std::isfinite(local.y) && std::isfinite(local.z))
    throw PositionOverflowError(who, index, local);
  return f;
}

/// Throws pbpr::Error naming `who` and the first of the cloud's positions
/// from index `first` on that is not finite or lies beyond kMaxCoordinate
/// from the origin (PointCloud::validate's check of the positions; a merge
/// checks the part it added). Returns the bounds of the positions checked,
/// in the same pass (empty when there are none).
inline Bounds checkPositions(const PointCloud& cloud, std::size_t first, const std::string& who) {
  Bounds bounds;
  if (first < cloud.positions.size()) {
    bounds.min = bounds.max = cloud.positions[first];
    bounds.empty = false;
  }
  for (std::size_t i = first; i < cloud.positions.size(); ++i) {
    const glm::vec3& p = cloud.positions[i];
    const bool nan = std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z);
    const float far = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    if (!nan && static_cast<double>(far) <= kMaxCoordinate) {
      bounds.min = glm::min(bounds.min, p);
      bounds.max = glm::max(bounds.max, p);
      continue;
    }
    std::ostringstream what;
    what << who << ": point " << i;
    if (nan) {
      what << " is not finite (NaN)";
    } else if (std::isinf(far)) {
      what << " is not finite: (" << p.x << ", " << p.y << ", " << p.z
           << ") from the cloud's origin (an Inf, or a coordinate that overflows 32-bit "
              "positions: beyond the "
           << std::numeric_limits<float>::max() << " a float holds)";
    } else {
      what << " lies at (" << p.x << ", " << p.y << ", " << p.z << ") from the cloud's origin, "
           << "beyond the " << kMaxCoordinate
           << " that 32-bit positions hold beside the rest (a corrupt file, or binary data "
              "read with the wrong byte order?)";
    }
    throw Error(what.str());
  }
  return bounds;
}

}  // namespace pbpr::io
