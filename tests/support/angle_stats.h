#pragma once
// Angular error statistics shared by the suites that measure normals
// (test_eibpr.cpp, test_neighbourhood.cpp): median and 95th percentile in
// degrees over the measured pixels, and the eye-space point a pixel of the
// depth AOV shows.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/glm.hpp>
#include <vector>

namespace pbpr::test {

struct AngleStats {
  double median = 0.0;
  double p95 = 0.0;
  std::size_t pixels = 0;
};

inline AngleStats angleStats(std::vector<double> a) {
  AngleStats s;
  s.pixels = a.size();
  if (a.empty()) return s;
  std::sort(a.begin(), a.end());
  s.median = a[a.size() / 2];
  s.p95 = a[std::min(a.size() - 1, a.size() * 95 / 100)];
  return s;
}

/// The angle between two directions, degrees.
inline double angleDeg(const glm::vec3& a, const glm::vec3& b) {
  return glm::degrees(
      std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)));
}

/// The eye-space point that pixel (x, y) of a width x height depth AOV
/// shows, `depth` being the AOV's value there (the distance along -z) and
/// `proj` the frame's projection.
inline glm::vec3 eyePointOfPixel(const glm::mat4& proj, int x, int y, int width, int height,
                                 float depth) {
  const float ndcX = (static_cast<float>(x) + 0.5f) / static_cast<float>(width) * 2.0f - 1.0f;
  const float ndcY = 1.0f - (static_cast<float>(y) + 0.5f) / static_cast<float>(height) * 2.0f;
  return {ndcX * depth / proj[0][0], ndcY * depth / proj[1][1], -depth};
}

}  // namespace pbpr::test
