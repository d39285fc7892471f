// The turntable camera (turntable_camera.h).

#include "common/turntable_camera.h"

#include <cmath>
#include <glm/glm.hpp>

namespace pbpr::app {

TurntableOrbit orbitAbout(UpAxis up) {
  TurntableOrbit orbit;
  const glm::vec3 v = upVector(up);
  const int k = v.x != 0.0f ? 0 : (v.y != 0.0f ? 1 : 2);
  orbit.axis = "xyz"[k];
  orbit.negative = v[k] < 0.0f;
  return orbit;
}

Camera turntableCamera(const WorldSphere& sphere, float aspect, const TurntableOrbit& orbit,
                       float angleDegrees) {
  // a: the axis; u, w: the plane of the turn, u where the angle is 0.
  glm::vec3 a(0.0f, 1.0f, 0.0f), u(0.0f, 0.0f, 1.0f), w(1.0f, 0.0f, 0.0f);
  if (orbit.axis == 'x') {
    a = {1, 0, 0};
    u = {0, 1, 0};
    w = {0, 0, 1};
  } else if (orbit.axis == 'z') {
    a = {0, 0, 1};
    u = {1, 0, 0};
    w = {0, 1, 0};
  }
  if (orbit.negative) {
    // a and u reversed, w kept: at 0 the camera looks along viewDirection.
    a = -a;
    u = -u;
  }
  const float theta = glm::radians(angleDegrees);
  const float e = glm::radians(orbit.elevationDegrees);
  const glm::vec3 fromCentre =
      std::cos(e) * (std::cos(theta) * u + std::sin(theta) * w) + std::sin(e) * a;
  Camera c =
      Camera::framing(sphere.centre, sphere.radius, aspect, orbit.fovDegrees, -fromCentre, a);
  if (orbit.distance > 0.0f) {
    c.eye = sphere.centre + glm::dvec3(fromCentre * orbit.distance);
    c.nearPlane = c.farPlane = 0.0f;
  }
  return c;
}

}  // namespace pbpr::app
