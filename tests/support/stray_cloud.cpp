// The framing tests' cloud (stray_cloud.h).
#include "stray_cloud.h"

#include <pbpr/builtin.h>

#include <cmath>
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

namespace pbpr::test {

const char* toString(FramingShape shape) {
  switch (shape) {
    case FramingShape::Sphere: return "sphere";
    case FramingShape::Rod: return "rod";
    case FramingShape::Slab: return "slab";
  }
  return "?";
}

const char* toString(StrayLayout layout) {
  switch (layout) {
    case StrayLayout::None: return "none";
    case StrayLayout::Cluster: return "cluster";
    case StrayLayout::Spread: return "spread";
  }
  return "?";
}

namespace {

// A point uniform over the surface of the closed cylinder along x of
// half-length h and radius r (the side, else a cap, by their areas).
glm::vec3 onRod(std::mt19937& rng, float h, float r) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float side = 2.0f * h * 2.0f * r, caps = r * r;  // areas over pi
  const float angle = 6.2831853f * u(rng);
  if (u(rng) * (side + caps) < side)
    return {h * (2.0f * u(rng) - 1.0f), r * std::cos(angle), r * std::sin(angle)};
  const float rho = r * std::sqrt(u(rng));
  return {u(rng) < 0.5f ? -h : h, rho * std::cos(angle), rho * std::sin(angle)};
}

// A point uniform over the surface of the box of half-sides `half`.
glm::vec3 onBox(std::mt19937& rng, const glm::vec3& half) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float faces[3] = {half.y * half.z, half.x * half.z, half.x * half.y};
  float pick = u(rng) * (faces[0] + faces[1] + faces[2]);
  int axis = 0;
  while (axis < 2 && pick >= faces[axis]) pick -= faces[axis++];
  glm::vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = half[a] * (2.0f * u(rng) - 1.0f);
  p[axis] = u(rng) < 0.5f ? -half[axis] : half[axis];
  return p;
}

PointCloud objectOf(FramingShape shape, std::size_t points) {
  if (shape == FramingShape::Sphere) return makeSphere(points, 1.0f);
  PointCloud c;
  c.name = toString(shape);
  std::mt19937 rng(7);
  c.positions.reserve(points);
  c.colors.reserve(points);
  for (std::size_t i = 0; i < points; ++i) {
    const glm::vec3 p =
        shape == FramingShape::Rod ? onRod(rng, 1.2f, 0.2f) : onBox(rng, {0.35f, 1.0f, 0.15f});
    c.positions.push_back(p);
    // Colour by position, so the orientation shows in images.
    c.colors.emplace_back(static_cast<std::uint8_t>(128 + 100 * p.x / 1.2f),
                          static_cast<std::uint8_t>(128 + 100 * p.y), 160);
  }
  return c;
}

}  // namespace

PointCloud shapeWithStrays(FramingShape shape, const FramingCloudOptions& o) {
  PointCloud c = objectOf(shape, o.objectPoints);
  if (o.layout == StrayLayout::None) return c;
  const BoundingSphere object = c.boundingSphere();
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const glm::vec3 side = glm::normalize(glm::vec3(-1.0f, 0.3f, -0.5f));
  const glm::u8vec3 colour = c.colors.front();
  for (int i = 0; i < o.strays; ++i) {
    glm::vec3 p;
    if (o.layout == StrayLayout::Cluster) {
      p = object.centre +
          object.radius * (o.strayRadii * side + 0.03f * glm::vec3(u(rng), u(rng), u(rng)));
    } else {
      glm::vec3 d;
      do d = {u(rng), u(rng), u(rng)};
      while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f);
      const float reach = o.strayRadii * (1.0f + 0.025f * (u(rng) + 1.0f));
      p = object.centre + object.radius * reach * glm::normalize(d);
    }
    c.positions.push_back(p);
    c.colors.push_back(colour);
  }
  if (!c.scans.empty()) c.scans.front().points = c.size();
  return c;
}

}  // namespace pbpr::test
