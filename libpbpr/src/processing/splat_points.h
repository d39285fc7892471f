#pragma once
// A splat scene's large Gaussians as several points (splat_scene.cpp): what
// PreparedCloud paints of a Gaussian splat scene.

#include <pbpr/point_cloud.h>

#include <cstddef>

namespace pbpr {

/// The most points a Gaussian is painted as.
inline constexpr std::size_t kMaxPointsPerSplat = 64;

/// Paints each Gaussian as about round(f / F) points, f its footprint (the
/// product of its two larger standard deviations) and F the scene's median
/// footprint, at most kMaxPointsPerSplat: the point at its centre, and the
/// others on a sunflower spiral over its one-standard-deviation ellipse
/// (along its two longer axes), each a copy of the Gaussian's attributes.
/// A capture's flat, textureless parts (a floor, a wall) are a few large
/// Gaussians where detail is many small ones; as points they would be a few
/// islands in a surface of holes, and the points' density follows the
/// Gaussians' cover instead. Returns the points added (0 for a cloud
/// without splatScales).
std::size_t spreadLargeSplats(PointCloud& cloud);

}  // namespace pbpr
