#pragma once
// The sRGB transfer functions (IEC 61966-2-1) on the CPU, the same as
// shaders/color.glsl: colours given in the settings (material, background,
// canvas) are sRGB-encoded, as colour pickers and the points' RGB8 are, and
// are decoded to linear light where they enter shading and blending.

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace pbpr {

inline float srgbToLinear(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

inline float linearToSrgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

inline glm::vec3 srgbToLinear(const glm::vec3& c) {
  return {srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b)};
}

inline glm::vec3 linearToSrgb(const glm::vec3& c) {
  return {linearToSrgb(c.r), linearToSrgb(c.g), linearToSrgb(c.b)};
}

}  // namespace pbpr
