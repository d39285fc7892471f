#pragma once
// A right-handed, OpenGL-style camera: eye, target, up and a vertical field
// of view. Eye space looks down -Z.

#include <glm/glm.hpp>

namespace pbpr {

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 3.0f};
  glm::vec3 target{0.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovYDegrees = 40.0f;
  /// Clip planes; <= 0 means "derive from the scene bounds" at render time.
  float nearPlane = 0.0f;
  float farPlane = 0.0f;

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;

  /// A copy with near/far set to enclose a sphere (centre, radius) seen from
  /// the eye, when they were not set explicitly.
  Camera withClipPlanesFor(const glm::vec3& centre, float radius) const;

  /// Throws UsageError when the camera cannot form a view (eye at target,
  /// up parallel to the view direction, fov outside (0, 180)).
  void validate() const;

  /// Frames a sphere: looks at its centre along `direction` (from the eye
  /// toward the target), far enough that the sphere fills the smaller of the
  /// two fields of view.
  static Camera framing(const glm::vec3& centre, float radius, float aspect,
                        float fovYDegrees = 40.0f, const glm::vec3& direction = {0.0f, 0.0f, -1.0f},
                        const glm::vec3& up = {0.0f, 1.0f, 0.0f});
};

}  // namespace pbpr
