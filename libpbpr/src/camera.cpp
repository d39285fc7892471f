#include <pbpr/camera.h>
#include <pbpr/error.h>
#include <pbpr/point_cloud.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <string>

namespace pbpr {

namespace {

// The smallest sphere framed as it is: its squares (the moments of the
// points in eye space) stay well within float's normal range.
constexpr float kSmallestRadius = 1e-15f;

}  // namespace

glm::mat4 Camera::view(const glm::dvec3& origin) const {
  return glm::lookAt(glm::vec3(eye - origin), glm::vec3(target - origin), up);
}

Camera Camera::relativeTo(const glm::dvec3& origin) const {
  Camera c = *this;
  c.eye -= origin;
  c.target -= origin;
  return c;
}

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fovYDegrees), aspect, nearPlane, farPlane);
}

Camera Camera::withClipPlanesFor(const glm::dvec3& centre, double radius) const {
  Camera c = *this;
  if (c.nearPlane > 0.0f && c.farPlane > c.nearPlane) return c;
  const auto dist = static_cast<float>(glm::length(eye - centre));
  // A sphere of no size (one point) still needs planes around it: a
  // millionth of the distance, which scales with the scene as the rest.
  const float r = std::max(static_cast<float>(radius), 1e-6f * dist) * 1.05f;
  c.farPlane = dist + r;
  // The near plane cuts at an eye depth, along the view axis: the sphere's
  // nearest depth is the centre's depth on that axis less r, which is the
  // distance less r only when the camera looks at the centre (a camera
  // looking past it would clip the near side). A view within 1e-4 r of the
  // centre keeps the distance (the margin in r covers it).
  const glm::dvec3 toCentre = centre - eye;
  const glm::dvec3 forward = glm::normalize(target - eye);
  const auto axisDepth = static_cast<float>(glm::dot(toCentre, forward));
  const float centreDepth = dist - axisDepth > 1e-4f * r ? axisDepth : dist;
  // Inside (or nearly inside) the sphere the near plane cannot hug it; keep
  // a 1:10^4 near/far ratio so 24-bit depth keeps its precision.
  c.nearPlane = std::max(centreDepth - r, c.farPlane * 1e-4f);
  return c;
}

double Camera::maxEyeDistance(double sceneRadius) {
  // Beyond a million radii the clip planes around the scene, in float, can
  // not tell its near side from its far side.
  constexpr double kEyeReachInRadii = 1e6;
  // The largest sphere a loaded cloud can have (every coordinate within
  // kMaxCoordinate of its origin): what a camera checked without its scene
  // may need.
  const double radius = sceneRadius > 0.0 ? sceneRadius : std::sqrt(3.0) * kMaxCoordinate;
  return std::max(kMaxCoordinate, kEyeReachInRadii * radius);
}

void Camera::validate(double sceneRadius) const {
  auto finite = [](const auto& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  if (!finite(eye) || !finite(target) || !finite(up)) {
    throw UsageError("camera: eye, target and up must be finite numbers");
  }
  if (!(fovYDegrees > 0.0f && fovYDegrees < 180.0f)) {
    throw UsageError("camera: vertical field of view must be in (0, 180) degrees, got " +
                     std::to_string(fovYDegrees));
  }
  // In double: in float, a far eye (1e30) overflows the lengths and would
  // read as "up parallel".
  const glm::dvec3 forward = target - eye;
  const double distance = glm::length(forward);
  if (distance <= 1e-12) throw UsageError("camera: eye and target are the same point");
  const double reach = maxEyeDistance(sceneRadius);
  if (!(distance <= reach)) {
    char shown[64];
    std::snprintf(shown, sizeof shown, "%g from the target; at most %g", distance, reach);
    throw UsageError(std::string("camera: the eye is ") + shown +
                     " (the renderer's 32-bit positions hold no more)");
  }
  const glm::dvec3 upD(up);
  if (glm::length(upD) <= 1e-12 ||
      glm::length(glm::cross(forward / distance, glm::normalize(upD))) < 1e-6) {
    throw UsageError("camera: up must not be zero or parallel to the view direction");
  }
}

Camera Camera::framing(const glm::dvec3& centre, double radiusIn, float aspect, float fovY,
                       const glm::vec3& direction, const glm::vec3& upVector) {
  Camera c;
  c.fovYDegrees = fovY;
  c.up = upVector;
  // One point (radius 0) is framed as a unit sphere around it; any other
  // radius as it is, however small, so that a cloud fills the view at
  // every scale.
  const float radius =
      radiusIn > 0.0 ? std::max(static_cast<float>(radiusIn), kSmallestRadius) : 1.0f;
  const float halfY = glm::radians(fovY) * 0.5f;
  const float halfX = std::atan(std::tan(halfY) * std::max(aspect, 1e-6f));
  const float half = std::min(halfX, halfY);
  const float distance = radius / std::sin(half) * 1.08f;  // a small margin
  c.target = centre;
  c.eye = centre - glm::dvec3(glm::normalize(direction) * distance);
  return c.withClipPlanesFor(centre, radius);
}

}  // namespace pbpr
