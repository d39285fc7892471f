#pragma once
// What a PreparedCloud holds (renderer.h): the cloud, reordered by its level
// of detail, the level of detail and the strokes' anchors. The renderer
// takes them over in setPointCloud.

#include <pbpr/renderer.h>

#include "lod/point_lod.h"
#include "painterly/anchors.h"

namespace pbpr {

struct PreparedCloud::Impl {
  PointCloud cloud;
  PointLod lod;
  StrokeAnchors anchors;
};

}  // namespace pbpr
