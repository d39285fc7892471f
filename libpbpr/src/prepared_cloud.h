#pragma once
// What a PreparedCloud holds (renderer.h): the cloud, reordered by its level
// of detail, the level of detail, the strokes' anchors and
// the cloud's spheres. The renderer
// takes them over in setPointCloud.

#include <pbpr/renderer.h>
#include <pbpr/splats.h>

#include <optional>

#include "lod/point_lod.h"
#include "painterly/anchors.h"

namespace pbpr {

struct PreparedCloud::Impl {
  PointCloud cloud;  ///< a splat scene's painted Gaussians alone
  /// A splat scene whole (opacities or splatScales), for choosing again at
  /// another minimum opacity (Renderer::Impl::prepare); empty otherwise.
  std::optional<PointCloud> splatScene;
  float minOpacity = kDefaultMinOpacity;  ///< what `cloud` was chosen at
  UpAxis up = UpAxis::PosY;               ///< detectUpAxis of `cloud`
  PointLod lod;
  StrokeAnchors anchors;
  Bounds bounds;
  BoundingSphere sphere;   ///< around every point (clip planes, pass one's plan)
  BoundingSphere framing;  ///< around the dense part (framing.h: orbits, clip planes)
  std::vector<glm::vec3> framingOutline;  ///< the dense part's points the default camera fits
};

}  // namespace pbpr
