// The LAS and LAZ writing tests' shared helpers (las_writing_common.h).
#include "las_writing_common.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "image_compare.h"

namespace pbpr::test::las_writing {

std::string realLas(const char* name) {
  const std::string dir = dataDir();
  if (dir.empty()) return {};
  const std::filesystem::path p = std::filesystem::path(dir) / "las" / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

PointCloud loadQuiet(const std::string& path) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  options.strict = true;
  return loadInputs({path}, options);
}

double floatResolution(const PointCloud& cloud) {
  const Bounds b = cloud.bounds();
  const glm::vec3 m = glm::max(glm::abs(b.min), glm::abs(b.max));
  const float largest = std::max({m.x, m.y, m.z});
  return std::nextafter(largest, std::numeric_limits<float>::infinity()) - largest;
}

namespace {

// The first index where two per-point arrays differ (the original's
// missing array read as `absent`), or -1.
template <typename T>
long firstDifference(const std::vector<T>& original, const std::vector<T>& back, T absent) {
  for (std::size_t i = 0; i < back.size(); ++i) {
    const T want = original.empty() ? absent : original[i];
    if (!(back[i] == want)) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace

void expectSameCloud(const PointCloud& original, const PointCloud& back, double tolerance,
                     bool colour) {
  ASSERT_EQ(back.size(), original.size());
  double worst = 0.0;
  std::size_t worstAt = 0;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const glm::dvec3 d = glm::abs(back.world(i) - original.world(i));
    const double m = std::max({d.x, d.y, d.z});
    if (m > worst) worst = m, worstAt = i;
  }
  EXPECT_LE(worst, tolerance) << "point " << worstAt;
  ASSERT_TRUE(back.hasIntensity() && back.hasClassification() && back.hasReturnNumber() &&
              back.hasGpsTime());
  EXPECT_EQ(firstDifference(original.intensities, back.intensities, 0.0f), -1);
  EXPECT_EQ(firstDifference(original.classifications, back.classifications, std::uint8_t{0}), -1);
  EXPECT_EQ(firstDifference(original.returnNumbers, back.returnNumbers, std::uint8_t{1}), -1);
  EXPECT_EQ(firstDifference(original.gpsTimes, back.gpsTimes, 0.0), -1);
  EXPECT_EQ(back.hasColor(), colour);
  if (colour) {
    EXPECT_EQ(firstDifference(original.colors, back.colors, glm::u8vec3(0)), -1);
  }
}

}  // namespace pbpr::test::las_writing
