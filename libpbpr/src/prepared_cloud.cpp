// PreparedCloud: the CPU work of Renderer::setPointCloud, on any thread:
// validation, the sampling interval, the level of detail, the anchors and
// the bounding and framing spheres.

#include "prepared_cloud.h"

#include <pbpr/denoise.h>
#include <pbpr/splats.h>

#include "framing.h"
#include "processing/splat_points.h"

namespace pbpr {

PreparedCloud::PreparedCloud(PointCloud&& cloud)
    : PreparedCloud(std::move(cloud), kDefaultMinOpacity) {}

PreparedCloud::PreparedCloud(PointCloud&& cloud, float minOpacity)
    : impl_(std::make_unique<Impl>()) {
  cloud.validate();
  if (cloud.hasOpacity() || cloud.hasSplats()) {
    // The scene is kept whole, so that another threshold can choose again.
    impl_->splatScene = cloud;
    impl_->minOpacity = minOpacity;
    const SplatSelection painted = selectPaintedSplats(cloud, minOpacity);
    const bool dropped = painted.kept.size() < cloud.size();
    if (dropped) cloud.keep(painted.kept);
    impl_->up = detectUpAxis(cloud);
    // Measured again below on the points painted: the faint Gaussians,
    // near the surfaces, made the spacing look finer than it is, and the
    // large ones' points fill what their few centres would leave open.
    if (spreadLargeSplats(cloud) > 0 || dropped) {
      cloud.samplingInterval = 0.0;
      for (ScanInfo& scan : cloud.scans) scan.samplingInterval = 0.0;
    }
  }
  if (cloud.samplingInterval <= 0.0 && cloud.size() >= 2) computeSamplingInterval(cloud);
  // The anchors keep the input's order (a cloud's strokes do not depend on
  // how the level of detail binned its points) up to kAnchorPoolPoints.
  PointCloud pool;
  if (cloud.size() <= kAnchorPoolPoints) {
    pool.positions = cloud.positions;
    pool.colors = cloud.colors;
    // What colour by attribute reads (attribute_colors.h).
    pool.intensities = cloud.intensities;
    pool.classifications = cloud.classifications;
    pool.scanIds = cloud.scanIds;
  }
  impl_->cloud = std::move(cloud);
  impl_->lod = buildPointLod(impl_->cloud);
  if (impl_->cloud.size() > kAnchorPoolPoints)
    pool = StrokeAnchors::poolFromLod(impl_->cloud, impl_->lod);
  impl_->anchors = StrokeAnchors(std::move(pool));
  const PointCloud& c = impl_->cloud;
  impl_->bounds = c.bounds();
  impl_->sphere = c.empty() ? BoundingSphere{glm::vec3(0.0f), 1.0f} : c.boundingSphere();
  if (!c.empty()) {
    DensePart dense = densePart(c.positions, impl_->sphere);
    impl_->framing = dense.sphere;
    impl_->framingOutline = std::move(dense.outline);
  } else {
    impl_->framing = impl_->sphere;
  }
}
PreparedCloud::~PreparedCloud() = default;
PreparedCloud::PreparedCloud(PreparedCloud&&) noexcept = default;
PreparedCloud& PreparedCloud::operator=(PreparedCloud&&) noexcept = default;
std::size_t PreparedCloud::size() const {
  return impl_ ? impl_->cloud.size() : 0;
}
const PointCloud& PreparedCloud::cloud() const {
  return impl_->cloud;
}

}  // namespace pbpr
