#pragma once
// The framing sphere: the sphere around the dense part of a cloud, which
// the default cameras frame, so that a handful of stray points far from the
// object (scanner outliers, a stray cluster) neither shifts nor shrinks it.
// The bounding sphere around every point stays what clip planes use.

#include <pbpr/point_cloud.h>

#include <cstddef>

namespace pbpr {

/// At most this many points (a deterministic stride through the cloud)
/// decide the dense part's centre and reach; its sphere is then two passes
/// over every point, as the bounding sphere is.
inline constexpr std::size_t kFramingSamplePoints = std::size_t(1) << 18;
/// The dense part: the points within kFramingReach times the kFramingQuantile
/// distance from the per-axis median.
inline constexpr double kFramingQuantile = 0.99;
inline constexpr float kFramingReach = 2.0f;
/// The framing sphere is the bounding sphere unless that is more than this
/// many times the dense part's radius: a clean cloud keeps its bounding
/// sphere exactly (and the images framed by it).
inline constexpr float kFramingClearlyLarger = 1.15f;

/// The sphere to frame `positions` by (local frame): the dense part's
/// sphere (around its bounds' centre through its farthest point)
/// when `all`, the sphere around every point, is clearly larger, else `all`.
BoundingSphere framingSphere(const std::vector<glm::vec3>& positions, const BoundingSphere& all);

}  // namespace pbpr
