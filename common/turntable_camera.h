#pragma once
// The turntable camera: a camera circling a cloud's framing sphere
// (Renderer::framingSphere) about an axis through its centre. pbpr-batch turntable renders its
// frames, the bench times them, the viewer's orbit is one with the mouse for the angle.

#include <pbpr/camera.h>
#include <pbpr/point_cloud.h>
#include <pbpr/splats.h>

namespace pbpr::app {

/// The circle the camera runs on.
struct TurntableOrbit {
  char axis = 'y';                ///< the axis of the turn: 'x', 'y' or 'z' (up on screen)
  bool negative = false;          ///< -axis is up on screen (a capture's -y)
  float elevationDegrees = 0.0f;  ///< above the plane normal to the axis
  float distance = 0.0f;          ///< from the centre; <= 0: the framing distance
  float fovDegrees = 40.0f;
};

/// An orbit about `up` (resolved: not Auto), up on screen.
TurntableOrbit orbitAbout(UpAxis up);

/// The camera at `angleDegrees` round the orbit: at 0 it looks along -z for
/// the y axis (the default framing), along -y for x and along -x for z, the
/// other way for a negative axis (viewDirection, pbpr/splats.h).
/// With the framing distance the clip planes enclose the sphere; with an
/// explicit one they are left to the renderer (0).
Camera turntableCamera(const WorldSphere& sphere, float aspect, const TurntableOrbit& orbit,
                       float angleDegrees);

/// Frame `frame` of a turn of `frames` frames, in degrees: 360 frame / frames.
inline float turntableAngle(int frame, int frames) {
  return 360.0f * static_cast<float>(frame) / static_cast<float>(frames);
}

}  // namespace pbpr::app
