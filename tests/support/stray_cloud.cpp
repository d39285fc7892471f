// The framing tests' cloud (stray_cloud.h).
#include "stray_cloud.h"

#include <pbpr/builtin.h>

#include <random>

namespace pbpr::test {

PointCloud sphereWithStrays(const StrayCloudOptions& o, bool strays) {
  PointCloud c = makeSphere(o.objectPoints, 1.0f);
  c.name = strays ? "sphere with strays" : "sphere";
  if (!strays) return c;
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  // Both to the object's -x side, one a little above, one below and nearer.
  const glm::vec3 centres[2] = {{-o.strayDistance, 0.4f, 0.0f},
                                {-0.8f * o.strayDistance, -0.5f, 0.3f}};
  const glm::u8vec3 colour = c.hasColor() ? c.colors.front() : glm::u8vec3(0);
  for (const glm::vec3& centre : centres) {
    for (int i = 0; i < o.strayPerCluster; ++i) {
      c.positions.push_back(centre + o.straySpread * glm::vec3(u(rng), u(rng), u(rng)));
      if (c.hasColor()) c.colors.push_back(colour);
    }
  }
  if (!c.scans.empty()) c.scans.front().points = c.size();
  return c;
}

}  // namespace pbpr::test
