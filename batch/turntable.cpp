// pbpr-batch turntable: its options checked and made into a FrameSource
// whose cameras circle the cloud's framing sphere (common/turntable_camera.h).

#include "turntable.h"

#include <pbpr/error.h>
#include <pbpr/splats.h>

#include <cmath>
#include <cstdlib>

#include "common/turntable_camera.h"

namespace pbpr::cli {

int runTurntable(RenderArgs args, const TurntableArgs& t) {
  if (t.frames < 1) throw UsageError("--frames must be at least 1");
  if (!t.axis.empty() && t.axis != "x" && t.axis != "y" && t.axis != "z")
    throw UsageError("--axis must be x, y or z, got '" + t.axis + "'");
  if (!(t.elevation > -90.0f && t.elevation < 90.0f))
    throw UsageError("--elevation must be in (-90, 90) degrees");
  app::TurntableOrbit orbit;
  if (!t.axis.empty()) orbit.axis = t.axis.front();
  orbit.elevationDegrees = t.elevation;
  orbit.fovDegrees = args.fov;
  if (t.distance != "auto") {
    char* end = nullptr;
    const float distance = std::strtof(t.distance.c_str(), &end);
    if (end != t.distance.c_str() + t.distance.size() || !(distance > 0.0f) ||
        !std::isfinite(distance)) {
      throw UsageError("--distance must be auto or a positive number, got '" + t.distance + "'");
    }
    orbit.distance = distance;
  }
  FrameSource source;
  source.frames = t.frames;
  source.settings = {{"frames", t.frames},
                     {"axis", t.axis.empty() ? args.upAxis : t.axis},
                     {"elevation", t.elevation},
                     {"distance", t.distance},
                     {"fov", args.fov}};
  const int frames = t.frames;
  // Without --axis the turn is about the up axis (Renderer::upAxis:
  // --up-axis, else the cloud's).
  const bool aboutUp = t.axis.empty();
  source.camera = [orbit, frames, aboutUp](const WorldSphere& framing, UpAxis up, float aspect,
                                           int frame) {
    app::TurntableOrbit turn = orbit;
    if (aboutUp) {
      const app::TurntableOrbit about = app::orbitAbout(up);
      turn.axis = about.axis;
      turn.negative = about.negative;
    }
    return app::turntableCamera(framing, aspect, turn, app::turntableAngle(frame, frames));
  };
  return runSequence(std::move(args), t.sequence, source, "turntable");
}

}  // namespace pbpr::cli
