#include "io/formats/splat/gaussian.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pbpr::io {

std::uint8_t shChannel(double dc) {
  if (std::isnan(dc)) dc = 0.0;
  const double v = std::clamp(0.5 + kShC0 * dc, 0.0, 1.0);
  return static_cast<std::uint8_t>(std::lround(255.0 * v));
}

glm::quat unitRotation(double w, double x, double y, double z, bool& known) {
  const double length = std::sqrt(w * w + x * x + y * y + z * z);
  known = std::isfinite(length) && length > 0.0;
  if (!known) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return glm::quat(static_cast<float>(w / length), static_cast<float>(x / length),
                   static_cast<float>(y / length), static_cast<float>(z / length));
}

glm::vec3 shortestAxis(const glm::vec3& scale, const glm::quat& rotation) {
  if (!(scale.x > 0.0f && scale.y > 0.0f && scale.z > 0.0f)) return glm::vec3(0.0f);
  int shortest = 0;
  for (int k = 1; k < 3; ++k) {
    if (scale[k] < scale[shortest]) shortest = k;
  }
  const float middle = std::min(scale[(shortest + 1) % 3], scale[(shortest + 2) % 3]);
  if (scale[shortest] > kDistinctAxisRatio * middle) return glm::vec3(0.0f);
  const glm::mat3 axes = glm::mat3_cast(rotation);
  return glm::normalize(axes[shortest]);
}

namespace {

// Standard deviations from a file's values; unknown (0, 0, 0) unless all
// three are finite, positive floats.
glm::vec3 knownScale(const glm::dvec3& s) {
  const double top = std::numeric_limits<float>::max();
  for (int k = 0; k < 3; ++k) {
    if (!(s[k] > 0.0 && s[k] <= top)) return glm::vec3(0.0f);
  }
  return glm::vec3(s);
}

}  // namespace

Gaussian gaussianFrom3dgs(const glm::dvec3& dc, double opacityLogit, const glm::dvec3& logScale,
                          const glm::dvec4& wxyz) {
  Gaussian g;
  g.color = glm::u8vec3(shChannel(dc.x), shChannel(dc.y), shChannel(dc.z));
  g.opacity =
      std::isnan(opacityLogit) ? 0.0f : static_cast<float>(1.0 / (1.0 + std::exp(-opacityLogit)));
  g.scale =
      knownScale(glm::dvec3(std::exp(logScale.x), std::exp(logScale.y), std::exp(logScale.z)));
  bool known = false;
  g.rotation = unitRotation(wxyz.x, wxyz.y, wxyz.z, wxyz.w, known);
  if (known) g.normal = shortestAxis(g.scale, g.rotation);
  return g;
}

Gaussian gaussianFromSplat(const std::uint8_t rgba[4], const glm::vec3& scale,
                           const std::uint8_t wxyz[4]) {
  Gaussian g;
  g.color = glm::u8vec3(rgba[0], rgba[1], rgba[2]);
  g.opacity = static_cast<float>(rgba[3]) / 255.0f;
  g.scale = knownScale(glm::dvec3(scale));
  const auto unit = [](std::uint8_t b) { return (static_cast<double>(b) - 127.5) / 128.0; };
  bool known = false;
  g.rotation = unitRotation(unit(wxyz[0]), unit(wxyz[1]), unit(wxyz[2]), unit(wxyz[3]), known);
  if (known) g.normal = shortestAxis(g.scale, g.rotation);
  return g;
}

}  // namespace pbpr::io
