#pragma once
// What pbpr-bench's table rows and its scale rows (measured in child
// processes) share: the turntable camera and the median.

#include <pbpr/camera.h>
#include <pbpr/point_cloud.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <vector>

namespace pbpr::bench {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;
inline constexpr const char* kProgram = "pbpr-bench";

// A turntable around +y through the bounding sphere's centre, at the default
// framing distance: frame i of n looks from 360 i / n degrees.
inline Camera turntableCamera(const BoundingSphere& sphere, float aspect, int i, int n) {
  const float angle = glm::radians(360.0f * static_cast<float>(i) / static_cast<float>(n));
  // The default framing looks along -z; rotate that direction about +y.
  const glm::vec3 direction(-std::sin(angle), 0.0f, -std::cos(angle));
  return Camera::framing(sphere.centre, sphere.radius, aspect, 40.0f, direction,
                         glm::vec3(0.0f, 1.0f, 0.0f));
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace pbpr::bench
