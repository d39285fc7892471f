#include <pbpr/builtin.h>
#include <pbpr/error.h>

#include <cmath>
#include <glm/gtc/constants.hpp>

namespace pbpr {

std::vector<std::string> builtinNames() {
  // The scanned scene comes first: it is the default input, and it looks
  // like what the pipeline is for (several noisy range scans).
  // dense:N takes its point count after a second colon.
  return {"scene", "sphere", "dense:N"};
}

PointCloud makeSphere(std::size_t pointCount, float radius) {
  PointCloud cloud;
  cloud.name = "builtin:sphere";
  cloud.positions.reserve(pointCount);
  cloud.colors.reserve(pointCount);
  // Fibonacci spiral: near-uniform spacing with no poles clustering.
  const double golden = glm::pi<double>() * (3.0 - std::sqrt(5.0));
  const glm::vec3 warm(0.92f, 0.62f, 0.32f);
  for (std::size_t i = 0; i < pointCount; ++i) {
    const double y = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(pointCount);
    const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
    const double phi = golden * static_cast<double>(i);
    const glm::vec3 n(static_cast<float>(std::cos(phi) * r), static_cast<float>(y),
                      static_cast<float>(std::sin(phi) * r));
    cloud.positions.push_back(n * radius);
    // Colour follows the direction, so that any flip or rotation of an image
    // shows: +x red, +y green, +z blue, blended with a warm base.
    const glm::vec3 c = glm::mix(warm, 0.5f * (n + 1.0f), 0.65f);
    cloud.colors.emplace_back(static_cast<std::uint8_t>(std::lround(c.r * 255.0f)),
                              static_cast<std::uint8_t>(std::lround(c.g * 255.0f)),
                              static_cast<std::uint8_t>(std::lround(c.b * 255.0f)));
  }
  cloud.scans.push_back({cloud.name, pointCount, 0, 0, 0.0});
  return cloud;
}

PointCloud makeBuiltin(std::string_view name) {
  if (name == "scene") return makeScannedScene();
  if (name == "sphere") return makeSphere(100000);
  if (name == "dense" || name.rfind("dense:", 0) == 0) {
    const std::string input = "builtin:" + std::string(name);
    if (name.size() <= 6) {
      throw UsageError(input + ": give the number of points, e.g. builtin:dense:20M");
    }
    DenseSurfaceOptions options;
    options.points = parsePointCount(name.substr(6), input);
    return makeDenseSurface(options);
  }
  std::string valid;
  for (const std::string& n : builtinNames())
    valid += (valid.empty() ? "builtin:" : ", builtin:") + n;
  throw UsageError("unknown built-in point set 'builtin:" + std::string(name) + "': choose " +
                   valid);
}

}  // namespace pbpr
