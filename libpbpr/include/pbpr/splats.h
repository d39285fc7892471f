#pragma once
// What the renderer makes of a cloud of Gaussian splats (PointCloud's
// opacities, splatScales, splatRotations; docs/input.md, "Using what the
// Gaussians know"): which Gaussians are painted (opaque enough, not a
// floater), and which way is up.

#include <pbpr/point_cloud.h>

#include <cstddef>
#include <glm/glm.hpp>
#include <string_view>
#include <vector>

namespace pbpr {

/// The opacity below which a Gaussian is not painted when a style does not
/// say (EibprSettings::minOpacity; docs/styles.md says how it was chosen).
inline constexpr float kDefaultMinOpacity = 0.25f;

/// Which Gaussians of a splat scene are painted: those whose opacity
/// (PointCloud::opacities) is at least `minOpacity`, less the floaters: a
/// Gaussian whose largest standard deviation is kFloaterSize times the
/// painted Gaussians' median or more and that has no painted Gaussian of
/// ordinary size within kFloaterReach times its own largest standard
/// deviation (a large flat splat in empty space, as optimisation leaves
/// them in front of the cameras). A cloud without opacities keeps every
/// point to the first test, one without splatScales to the second.
struct SplatSelection {
  std::vector<std::size_t> kept;  ///< ascending indices, for PointCloud::keep
  std::size_t faint = 0;          ///< below the opacity threshold
  std::size_t floaters = 0;       ///< dropped as floaters
};
inline constexpr float kFloaterSize = 8.0f;
inline constexpr float kFloaterReach = 2.0f;
SplatSelection selectPaintedSplats(const PointCloud& cloud, float minOpacity);

/// The world axis that is up on screen: Auto asks detectUpAxis.
enum class UpAxis { Auto, PosX, NegX, PosY, NegY, PosZ, NegZ };

std::string_view toString(UpAxis a);  ///< "auto", "+x", "-x", "+y", ...
/// Takes auto, +x, -x, +y, -y, +z, -z (and x, y, z for the + ones); throws
/// UsageError naming the choices.
UpAxis parseUpAxis(std::string_view s);
std::vector<std::string> upAxisNames();

/// The unit vector of `a` (Auto: +y).
glm::vec3 upVector(UpAxis a);
/// Where a default camera looks with `a` up (from the eye toward the
/// target): -z for +y (the programs' framing of every other cloud), +z for
/// -y (a capture's forward), -y for +x, +y for -x, -x for +z, +x for -z.
/// The turntable's first frame, the viewer's home view and
/// Renderer::defaultCamera look this way.
glm::vec3 viewDirection(UpAxis a);

/// A direction given in the default view's frame of +y up (x right, y up,
/// looking down -z) turned into the frame of `a` (right, upVector(a),
/// -viewDirection(a)): how the key light (EibprSettings::keyLight) follows
/// a cloud's up axis. The identity for +y and Auto.
glm::vec3 turnedToUpAxis(UpAxis a, const glm::vec3& v);

/// The up axis of a cloud, never Auto. A cloud that is not a splat scene
/// (no splatScales) is +y, as every default camera had it. A splat scene's
/// is found from its Gaussians: the axis that the most surface faces (the
/// Gaussians' shortest axes, weighted by their area and opacity: floors
/// and ceilings outweigh any one wall), the side the floor is on (more of
/// that surface in the lower quarter of the axis than in the upper). Where
/// the data does not decide (no axis or side clearly ahead), the capture
/// convention holds: y down (-y), z forward.
UpAxis detectUpAxis(const PointCloud& cloud);

}  // namespace pbpr
