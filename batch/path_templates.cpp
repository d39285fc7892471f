// pbpr-batch paths (path.h): a turntable, dolly, crane or fly-over of a
// cloud, placed against its framing sphere and written as a camera path.

#include <pbpr/camera_path.h>
#include <pbpr/error.h>
#include <pbpr/splats.h>
#include <pbpr/stream.h>
#include <pbpr/style.h>

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <iostream>

#include "common/main.h"
#include "common/turntable_camera.h"
#include "path.h"

namespace pbpr::cli {
namespace {

// `keys` keys about the up axis, a whole turn: the last key is the first's place.
std::vector<CameraKey> turntableKeys(const WorldSphere& s, UpAxis up, const PathTemplateArgs& a,
                                     int keys) {
  app::TurntableOrbit orbit = app::orbitAbout(up);
  orbit.elevationDegrees = 15.0f;
  orbit.fovDegrees = a.fov;
  std::vector<CameraKey> out;
  for (int i = 0; i < keys; ++i) {
    const float angle = 360.0f * static_cast<float>(i) / static_cast<float>(keys - 1);
    out.push_back(keyOf(app::turntableCamera(s, a.aspect, orbit, angle), 0.0));
  }
  return out;
}

// From the default framing, raised by 0.35 along the up axis (y up: on
// (0, 0.35, 1)), to a quarter of its distance.
std::vector<CameraKey> dollyKeys(const WorldSphere& s, UpAxis up, const PathTemplateArgs& a) {
  const glm::vec3 from = 0.35f * upVector(up) - viewDirection(up);
  const Camera start =
      Camera::framing(s.centre, s.radius, a.aspect, a.fov, -glm::normalize(from), upVector(up));
  Camera end = start;
  end.eye = s.centre + 0.25 * (start.eye - s.centre);
  return {keyOf(start, 0.0), keyOf(end, 0.0)};
}

// At the framing distance, from the side (elevation 0) up to 80 degrees.
std::vector<CameraKey> craneKeys(const WorldSphere& s, UpAxis up, const PathTemplateArgs& a,
                                 int keys) {
  std::vector<CameraKey> out;
  app::TurntableOrbit orbit = app::orbitAbout(up);
  orbit.fovDegrees = a.fov;
  for (int i = 0; i < keys; ++i) {
    orbit.elevationDegrees = 80.0f * static_cast<float>(i) / static_cast<float>(keys - 1);
    out.push_back(keyOf(app::turntableCamera(s, a.aspect, orbit, 0.0f), 0.0));
  }
  return out;
}

// Over the cloud along the default view's direction (-z with y up), 1.2
// radii above its centre, looking ahead and 45 degrees down: the view's
// ground sweeps from the near edge of the framing sphere to its far side.
std::vector<CameraKey> flyoverKeys(const WorldSphere& s, UpAxis upAxis, const PathTemplateArgs& a,
                                   int keys) {
  std::vector<CameraKey> out;
  const double r = s.radius > 0.0 ? s.radius : 1.0;
  const glm::dvec3 up(upVector(upAxis)), ahead(viewDirection(upAxis));
  for (int i = 0; i < keys; ++i) {
    const double along = 2.6 - 2.4 * static_cast<double>(i) / static_cast<double>(keys - 1);
    CameraKey k;
    k.eye = s.centre + 1.2 * r * up - along * r * ahead;
    k.target = k.eye - 1.2 * r * up + 1.2 * r * ahead;
    k.up = up;
    k.fovYDegrees = a.fov;
    out.push_back(k);
  }
  return out;
}

// The style the path file names: the one given, else "film" for a path
// that moves into the scene (its strokes keep their world size as the
// camera approaches, docs/styles.md); a turntable names none.
std::string templateStyle(const PathTemplateArgs& a) {
  if (!a.style.empty()) {
    loadStyle(a.style);  // an unknown name or a bad preset fails before the file is written
    return a.style;
  }
  return a.kind == "turntable" ? std::string() : std::string("film");
}

}  // namespace

const std::vector<std::string>& pathTemplateKinds() {
  static const std::vector<std::string> kinds = {"turntable", "dolly", "crane", "flyover"};
  return kinds;
}

namespace {

// What the frames of INPUT are framed by, and its up axis: a streamed COPC
// file's sphere from its coarse levels (as its renderer frames it), else
// the whole cloud's, of a splat scene's painted Gaussians (at the default
// minimum opacity, as a renderer chooses them first).
std::pair<WorldSphere, UpAxis> framingOf(InputArgs input) {
  if (streamsInputs(input.inputs))
    return {StreamedCloud(input.inputs.front()).framingSphere(), UpAxis::PosY};
  input.samplingInterval = false;  // only the framing sphere is needed
  PointCloud cloud = loadFromArgs(input, nullptr, false, true);
  if (cloud.hasOpacity() || cloud.hasSplats())
    cloud.keep(selectPaintedSplats(cloud, kDefaultMinOpacity).kept);
  const BoundingSphere framing = cloud.framingSphere();
  return {{cloud.origin + glm::dvec3(framing.centre), framing.radius}, detectUpAxis(cloud)};
}

}  // namespace

int runPathTemplate(const PathTemplateArgs& a) {
  if (a.keys != 0 && a.keys < 2)
    throw UsageError("--keys must be at least 2, got " + std::to_string(a.keys));
  if (!(a.duration > 0.0) || !std::isfinite(a.duration))
    throw UsageError("--duration must be above 0 seconds");
  if (!(a.aspect > 0.0f) || !std::isfinite(a.aspect))
    throw UsageError("--aspect must be above 0 (width / height)");
  const UpAxis given = parseUpAxis(a.upAxis);
  auto [sphere, up] = framingOf(a.input);
  if (given != UpAxis::Auto) up = given;
  CameraPath path;
  path.speed = PathSpeed::Constant;
  if (a.kind == "turntable") {
    path.keys = turntableKeys(sphere, up, a, a.keys != 0 ? a.keys : 9);
    path.easeIn = path.easeOut = 0.0;  // a turn that loops
  } else if (a.kind == "dolly") {
    if (a.keys != 0 && a.keys != 2) throw UsageError("paths dolly: a dolly has 2 keys");
    path.keys = dollyKeys(sphere, up, a);
  } else if (a.kind == "crane") {
    path.keys = craneKeys(sphere, up, a, a.keys != 0 ? a.keys : 5);
  } else if (a.kind == "flyover") {
    path.keys = flyoverKeys(sphere, up, a, a.keys != 0 ? a.keys : 3);
  } else {
    throw UsageError("paths: unknown kind '" + a.kind + "': turntable, dolly, crane or flyover");
  }
  path.styleName = templateStyle(a);
  for (std::size_t i = 0; i < path.keys.size(); ++i) {
    path.keys[i].time =
        a.duration * static_cast<double>(i) / static_cast<double>(path.keys.size() - 1);
  }
  path.validate();
  path.save(a.output);
  std::cerr << "pbpr-batch: wrote " << a.output << " (" << a.kind << ", " << path.keys.size()
            << " keys, " << a.duration << " s)\n";
  return app::kExitOk;
}

}  // namespace pbpr::cli
