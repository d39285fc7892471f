#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "gl/check.h"
#include "gl/objects.h"
#include "passes/gpu_point_cloud.h"
#include "passes/points_pass.h"

namespace pbpr {

void PointsSettings::validate() const {
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
    throw UsageError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is outside 1 .. " + std::to_string(kMaxImageSize));
  }
  if (!(pointSizePixels > 0.0f && pointSizePixels <= 256.0f)) {
    throw UsageError("point size must be in (0, 256] pixels, got " +
                     std::to_string(pointSizePixels));
  }
}

struct Renderer::Impl {
  explicit Impl(Context& c) : context(c) {}
  Context& context;
  PointsPass pointsPass;
  std::optional<GpuPointCloud> cloud;
  Bounds bounds;
  BoundingSphere sphere{glm::vec3(0.0f), 1.0f};  // for an empty renderer: the unit sphere
  gl::Framebuffer target{gl::NoCreate};
};

Renderer::Renderer(Context& context) {
  context.makeCurrent();
  impl_ = std::make_unique<Impl>(context);
}

Renderer::~Renderer() {
  if (impl_) impl_->context.makeCurrent();  // GL objects die with their context current
}

void Renderer::setPointCloud(const PointCloud& cloud) {
  cloud.validate();
  impl_->context.makeCurrent();
  impl_->cloud.reset();
  impl_->cloud.emplace(cloud);
  impl_->bounds = cloud.bounds();
  impl_->sphere = cloud.empty() ? BoundingSphere{glm::vec3(0.0f), 1.0f} : cloud.boundingSphere();
}

const Bounds& Renderer::bounds() const {
  return impl_->bounds;
}
const BoundingSphere& Renderer::boundingSphere() const {
  return impl_->sphere;
}

Camera Renderer::defaultCamera(float aspect) const {
  return Camera::framing(impl_->sphere.centre, impl_->sphere.radius, aspect);
}

cv::Mat Renderer::renderPoints(const Camera& cameraIn, const PointsSettings& settings) {
  settings.validate();
  cameraIn.validate();
  Impl& s = *impl_;
  s.context.makeCurrent();
  if (!s.target || s.target.width() != settings.width || s.target.height() != settings.height) {
    s.target = gl::Framebuffer(settings.width, settings.height, {GL_RGBA8});
  }
  const glm::vec3 centre = s.sphere.centre;
  const float radius = s.sphere.radius;
  const Camera camera = cameraIn.withClipPlanesFor(centre, radius);
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);

  s.target.bind();
  glClearColor(settings.background.r, settings.background.g, settings.background.b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (s.cloud && s.cloud->count() > 0) {
    PointsPassParams params;
    params.view = camera.view();
    params.projection = camera.projection(aspect);
    params.pointSizePixels = settings.pointSizePixels;
    params.materialColor = settings.materialColor;
    const float dist = glm::length(camera.eye - centre);
    params.depthRange = {std::max(dist - radius, 0.0f), dist + radius};
    s.pointsPass.execute(*s.cloud, params);
  }
  cv::Mat bgr;
  cv::cvtColor(s.target.readColor8(0), bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}

}  // namespace pbpr
