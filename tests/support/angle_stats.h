#pragma once
// Angular error statistics shared by the suites that measure normals
// (test_eibpr.cpp, test_neighbourhood.cpp): median and 95th percentile in
// degrees over the measured pixels.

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

}  // namespace pbpr::test
