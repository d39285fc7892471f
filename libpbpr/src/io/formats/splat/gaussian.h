#pragma once
// One Gaussian of a 3D Gaussian splat capture as the cloud holds it: the
// conversions from what the files store (spherical-harmonic colour, logit
// opacity, log scales, an unnormalised quaternion in a 3DGS PLY; bytes and
// linear scales in a .splat) and the Gaussian's normal, its shortest axis.

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace pbpr::io {

/// The degree-0 spherical harmonic, 1 / (2 sqrt(pi)): a 3DGS colour channel
/// is 0.5 + kShC0 * f_dc.
constexpr double kShC0 = 0.28209479177387814;

/// A Gaussian whose two shortest scales are closer than this ratio (the
/// shortest over the middle one) is round across them: it has no shortest
/// axis, and no normal.
constexpr float kDistinctAxisRatio = 0.9f;

struct Gaussian {
  glm::u8vec3 color{0};
  float opacity = 0.0f;            ///< [0, 1]
  glm::vec3 scale{0.0f};           ///< standard deviations along the axes; (0, 0, 0): unknown
  glm::quat rotation{1, 0, 0, 0};  ///< unit
  glm::vec3 normal{0.0f};          ///< the shortest axis (unit), or (0, 0, 0) when it has none
};

/// A colour channel from its degree-0 coefficient: round(255 * clamp(0.5 +
/// kShC0 * dc, 0, 1)); NaN counts as 0 (grey).
std::uint8_t shChannel(double dc);

/// The unit quaternion (w, x, y, z) a file's four values stand for; one of
/// zero length or not finite is the identity, and `known` is set false.
glm::quat unitRotation(double w, double x, double y, double z, bool& known);

/// The unit axis of `rotation` (a column of its matrix) along which `scale`
/// is shortest; (0, 0, 0) when the scale is unknown or not distinct
/// (kDistinctAxisRatio).
glm::vec3 shortestAxis(const glm::vec3& scale, const glm::quat& rotation);

/// A 3DGS PLY vertex: f_dc_0..2, opacity (a logit), scale_0..2 (natural
/// logarithms) and rot_0..3 (w x y z, any length). Scales that overflow a
/// float or are not finite are unknown; a NaN opacity is 0.
Gaussian gaussianFrom3dgs(const glm::dvec3& dc, double opacityLogit, const glm::dvec3& logScale,
                          const glm::dvec4& wxyz);

/// A .splat record's values: colour and opacity as bytes (opacity / 255),
/// linear scales, the quaternion's bytes (w x y z). Writers store a
/// component q as q * 128 + 128 cut to a whole number, so byte b stands for
/// [b, b + 1): it is read as the middle, (b + 0.5 - 128) / 128, which halves
/// the axes' error against reading b itself (tests/test_splat_reader.cpp).
Gaussian gaussianFromSplat(const std::uint8_t rgba[4], const glm::vec3& scale,
                           const std::uint8_t wxyz[4]);

/// Adds the Gaussian to a sink (point_sink.h) after its position: colour,
/// normal and the splat arrays.
template <class Sink>
void addGaussian(Sink& sink, const Gaussian& g) {
  sink.addColor(g.color);
  sink.addNormal(glm::dvec3(g.normal));
  sink.addSplat(g.opacity, g.scale, g.rotation);
}

}  // namespace pbpr::io
