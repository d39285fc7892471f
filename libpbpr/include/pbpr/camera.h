#pragma once
// A right-handed, OpenGL-style camera: eye, target, up and a vertical field
// of view. Eye space looks down -Z. Eye and target are world coordinates in
// double precision (a georeferenced scan sits millions of units from 0);
// the renderer moves them into its cloud's frame, so callers never subtract
// the cloud's origin.

#include <glm/glm.hpp>

namespace pbpr {

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 3.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovYDegrees = 40.0f;
  /// Clip planes; <= 0 means "derive from the scene bounds" at render time.
  float nearPlane = 0.0f;
  float farPlane = 0.0f;

  /// The view matrix; with `origin`, of the frame whose 0 is at `origin`
  /// (eye and target minus origin, in double, then to float).
  glm::mat4 view(const glm::dvec3& origin = glm::dvec3(0.0)) const;
  glm::mat4 projection(float aspect) const;

  /// A copy with near/far set to enclose a sphere (centre, radius) seen from
  /// the eye, when they were not set explicitly.
  Camera withClipPlanesFor(const glm::dvec3& centre, double radius) const;

  /// The same camera in a frame whose 0 is at `origin` (eye and target
  /// minus origin).
  Camera relativeTo(const glm::dvec3& origin) const;

  /// Throws UsageError when the camera cannot form a view (eye at target,
  /// up parallel to the view direction, fov outside (0, 180)) or its eye is
  /// farther from the target than maxEyeDistance(sceneRadius): the radius
  /// of the scene's bounding sphere, or 0 for a camera checked without one.
  void validate(double sceneRadius = 0.0) const;

  /// How far the eye may be from the target for a scene of this bounding
  /// radius: 1e9 (kMaxCoordinate) or a million radii, the larger; without
  /// a scene (0), what the largest cloud that loads may need.
  static double maxEyeDistance(double sceneRadius);

  /// Frames a sphere: looks at its centre along `direction` (from the eye
  /// toward the target), far enough that the sphere fills the smaller of the
  /// two fields of view. A sphere of radius 0 (one point) is framed as one
  /// of radius 1.
  static Camera framing(const glm::dvec3& centre, double radius, float aspect,
                        float fovYDegrees = 40.0f, const glm::vec3& direction = {0.0f, 0.0f, -1.0f},
                        const glm::vec3& up = {0.0f, 1.0f, 0.0f});
};

}  // namespace pbpr
