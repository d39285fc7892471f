// The framing sphere (framing.h): the dense part of a cloud, the points
// near the per-axis median of a strided sample (within a multiple of a
// quantile of the sample's distances to it).

#include "framing.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pbpr {

namespace {

float medianOf(std::vector<float>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

BoundingSphere framingSphere(const std::vector<glm::vec3>& positions, const BoundingSphere& all) {
  if (positions.size() < 2) return all;
  // A deterministic stride: every point of a small cloud, an even spread of
  // a large one (the level of detail's order mixes the chunks through it).
  const std::size_t stride = (positions.size() + kFramingSamplePoints - 1) / kFramingSamplePoints;
  std::vector<glm::vec3> sample;
  sample.reserve(positions.size() / stride + 1);
  for (std::size_t i = 0; i < positions.size(); i += stride) sample.push_back(positions[i]);

  // A centre that strays cannot drag: the per-axis median.
  glm::vec3 centre;
  std::vector<float> values(sample.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < sample.size(); ++i) values[i] = sample[i][axis];
    centre[axis] = medianOf(values);
  }
  std::vector<float> distances(sample.size());
  for (std::size_t i = 0; i < sample.size(); ++i) distances[i] = glm::length(sample[i] - centre);
  const auto q =
      distances.begin() +
      static_cast<std::ptrdiff_t>(std::floor(kFramingQuantile * double(distances.size() - 1)));
  std::nth_element(distances.begin(), q, distances.end());
  const float reach = kFramingReach * *q;
  const float reach2 = reach * reach;

  // The dense part's sphere from every point (the sample only decides the
  // reach, so the answer does not depend on the points' order), built as
  // the bounding sphere is.
  Bounds dense;
  for (const glm::vec3& p : positions) {
    const glm::vec3 d = p - centre;
    if (glm::dot(d, d) <= reach2) dense.extend(p);
  }
  if (dense.empty) return all;
  BoundingSphere s;
  s.centre = dense.centre();
  float r2 = 0.0f;
  for (const glm::vec3& p : positions) {
    const glm::vec3 d = p - centre;
    if (glm::dot(d, d) > reach2) continue;
    const glm::vec3 e = p - s.centre;
    r2 = std::max(r2, glm::dot(e, e));
  }
  s.radius = std::sqrt(r2);
  return all.radius > kFramingClearlyLarger * s.radius ? s : all;
}

BoundingSphere PointCloud::framingSphere() const {
  return pbpr::framingSphere(positions, boundingSphere());
}

}  // namespace pbpr
