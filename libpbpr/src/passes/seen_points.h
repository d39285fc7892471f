#pragma once
// What a camera inside the cloud sees, measured from the points in front
// of it: the depths they are seen at and how densely they cover the
// screen, and clip planes around the chunks in view. A camera outside the
// bounding sphere is planned from the sphere (pass_one_params.h); inside
// it, the sphere's centre may sit at the eye or behind it (a room scanned
// from its middle, a stray point far behind), so its distance says nothing
// of what is drawn.
// Pure CPU code: tested without a context.

#include <pbpr/camera.h>
#include <pbpr/point_cloud.h>

#include <vector>

#include "lod/point_lod.h"

namespace pbpr {

/// The points in front of the eye as the frame sees them.
struct SeenPoints {
  bool measured = false;  ///< false: no sampled point lies in the view
  /// The median eye depth of the points in view (weighted by the points
  /// their chunk's sample stands for).
  float depth = 1.0f;
  /// The spacing of the points in view at `depth`, in world units: the
  /// screen's points per pixel where there are points (a low percentile of
  /// the covered screen cells' densities, so that the sparse parts get no
  /// holes), taken back to world units at `depth`.
  double spacing = 0.0;
  /// Of the points of the chunks in view, the share inside the view volume
  /// (an inside view's chunks reach around the eye): the automatic budget,
  /// 8 points a buffer pixel, counts these.
  double shareInView = 1.0;
};

/// True when the eye is inside the bounding sphere (or within a hundredth
/// of its radius of it): the clip planes fit the chunks in view.
bool eyeInsideSphere(const Camera& camera, const BoundingSphere& sphere);

/// Samples the chunks in view (about kSeenSamples points in all, shared by
/// their points, at least kSeenSamplesPerChunk of each: a chunk's first
/// points, a uniform subsample, as the LOD shuffled each chunk) and
/// measures what the camera, its clip planes set, sees of them in a
/// width x height image. `positions`: the cloud in the LOD's order.
SeenPoints measureSeenPoints(const Camera& camera, int width, int height, const PointLod& lod,
                             const std::vector<glm::vec3>& positions);

/// What a frame is planned from: for an eye inside the sphere, the points
/// it sees (measureSeenPoints); for one outside, nothing (not measured: the
/// sphere). Between 0.9 of the radius and the sphere's surface, a mix of
/// the two (geometric: depth, spacing and share), from all seen to all
/// sphere, so that a camera flying into the cloud sees no step in s.
SeenPoints planningView(const Camera& camera, int width, int height, const BoundingSphere& sphere,
                        double samplingInterval, const PointLod& lod,
                        const std::vector<glm::vec3>& positions);

inline constexpr double kSeenSamples = 65536.0;
inline constexpr std::uint32_t kSeenSamplesPerChunk = 64;

/// A camera inside the sphere with its clip planes around the chunks in
/// the view, not the sphere: the far plane at the farthest of them, the
/// near plane at half the depth of the nearest point in view (the nearest
/// chunk's box where it lies wholly in front; never nearer than 1e-4 of
/// the far plane), so that depth keeps its precision far away. `camera` has
/// the sphere's clip planes (Camera::withClipPlanesFor), which choose the
/// chunks; outside the sphere, or with no chunk in view, it is returned as
/// it is. `positions`: the cloud in the LOD's order.
Camera clipPlanesForChunksInView(const Camera& camera, const BoundingSphere& sphere,
                                 const PointLod& lod, const std::vector<glm::vec3>& positions,
                                 float aspect);

}  // namespace pbpr
