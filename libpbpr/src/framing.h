#pragma once
// The dense part of a cloud, what the default cameras frame, so that a
// handful of stray points (scanner outliers, a stray cluster), near the
// object or far from it, neither shifts nor shrinks the framing; and the
// default camera that fits the dense part's projected box to the image.
// The bounding sphere around every point stays what clip planes use.
//
// The dense part: the points of a hashed sample binned into cells of a
// grid fine enough to part the object from its strays (a typical sample
// point's cell holds kFramingPointsPerCell of them or more), the
// cells joined into parts where they touch (26 neighbours); the smallest
// parts, together at most kFramingStrayShare of the sample, are strays.
// A point of the cloud is in the dense part when its cell or one next to
// it holds a sample point of a part kept.

#include <pbpr/camera.h>
#include <pbpr/point_cloud.h>

#include <cstddef>
#include <vector>

namespace pbpr {

/// About this many points (chosen by a hash of their coordinates, so the
/// same points in any order of the cloud) decide the dense part's cells; its sphere is then a pass over every
/// point, as the bounding sphere is.
inline constexpr std::size_t kFramingSamplePoints = std::size_t(1) << 16;
/// The parts of the cloud that together hold at most this share of it are
/// left out of the framing.
inline constexpr double kFramingStrayShare = 0.001;
/// The grid's cells are the finest (from a quarter of the sample's
/// 99th-percentile distance to its per-axis median, in steps of 1/sqrt(2))
/// in which the median sample point's cell holds at least this many sample
/// points.
inline constexpr int kFramingPointsPerCell = 4;
/// About this many of the dense part's points the default camera fits (a
/// hashed share of the sample's dense points).
inline constexpr std::size_t kFramingOutlinePoints = std::size_t(1) << 16;
/// The default camera fits the dense part's projected box to this share
/// of the image along the axis the box fills first (a margin of 7.5% each
/// side: room for the strokes, which reach past pass one's surface, at
/// small sizes), centred on both axes.
inline constexpr double kFramingFill = 0.85;
/// ... but the eye no nearer than this many of the dense part's radii
/// behind its centre (a line seen end-on fits from any distance).
inline constexpr double kFramingNearestEye = 1.5;

struct DensePart {
  /// Around the dense part (around its bounds' centre, through its farthest
  /// point); the bounding sphere itself when no point is left out.
  BoundingSphere sphere;
  /// Up to kFramingOutlinePoints of the dense part's points (local frame).
  std::vector<glm::vec3> outline;
  /// The sample's points left out as strays.
  std::size_t straysInSample = 0;
};

/// The dense part of `positions` (local frame); `all` is their bounding
/// sphere.
DensePart densePart(const std::vector<glm::vec3>& positions, const BoundingSphere& all);

/// densePart(positions, all).sphere.
BoundingSphere framingSphere(const std::vector<glm::vec3>& positions, const BoundingSphere& all);

/// The default camera of a cloud whose frame's 0 is at `origin` (world):
/// looking along `direction` with `up` up, placed so the projected box of
/// `outline` (local) spans kFramingFill of the image along the axis it
/// fills first and is centred on both; clip planes around `sphere` (local).
/// Without two distinct outline points, Camera::framing of the sphere.
Camera fitDensePart(const std::vector<glm::vec3>& outline, const BoundingSphere& sphere,
                    const glm::dvec3& origin, float aspect, float fovYDegrees,
                    const glm::vec3& direction, const glm::vec3& up);

}  // namespace pbpr
