// pbpr-batch path and paths (path.h): a camera path file made into a
// FrameSource for the sequence engine, and the paths a cloud starts from.

#include "path.h"

#include <pbpr/camera_path.h>
#include <pbpr/error.h>
#include <pbpr/style.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/main.h"
#include "common/turntable_camera.h"
#include "turntable_files.h"

namespace pbpr::cli {
namespace {

namespace fs = std::filesystem;

// How many frames the run renders: --frames, else --duration (or the
// path's) at --fps; the library's rule, its errors named by their options.
int frameCount(const CameraPath& path, const PathArgs& p, const CLI::App* cmd) {
  const auto given = [cmd](const char* option) { return cmd != nullptr && cmd->count(option) > 0; };
  const std::optional<int> frames = given("--frames") ? std::optional<int>(p.frames) : std::nullopt;
  const std::optional<double> seconds =
      given("--duration") ? std::optional<double>(p.duration) : std::nullopt;
  try {
    return path.frameCount(p.sequence.fps, frames, seconds);
  } catch (const UsageError& bad) {
    throw UsageError(std::string("--") + bad.what());
  }
}

// The path's style stands for --style when --style is not given: a name,
// a preset file (relative to the path file when it is there), or an object.
void applyPathStyle(RenderArgs& args, const CameraPath& path, const std::string& file) {
  if (args.cmd != nullptr && args.cmd->count("--style") > 0) return;
  if (!path.styleJson.empty()) {
    args.styleJson = path.styleJson;
    args.styleSource = file + ": style";
  } else if (!path.styleName.empty()) {
    const fs::path beside = fs::path(file).parent_path() / path.styleName;
    std::error_code ec;
    args.style = fs::path(path.styleName).is_relative() && fs::is_regular_file(beside, ec)
                     ? beside.string()
                     : path.styleName;
    try {
      loadStyle(args.style);  // an unknown name is the file's error (exit 1), not a usage one
    } catch (const Error& bad) {
      throw Error(file + ": style: " + bad.what());
    }
  }
}

}  // namespace

int runPath(RenderArgs args, PathArgs p) {
  if (args.cmd != nullptr && args.cmd->count("--fov") > 0) {
    throw UsageError("path: --fov: the path's keys give the field of view (their \"fov\")");
  }
  if (!(p.sequence.fps > 0.0 && p.sequence.fps <= kMaxFps))
    throw UsageError("--fps must be above 0 and at most 1000, got " +
                     std::to_string(p.sequence.fps));
  const CameraPath path = CameraPath::load(p.cameraPath);
  applyPathStyle(args, path, p.cameraPath);
  FrameSource source;
  source.frames = frameCount(path, p, args.cmd);
  const std::string hash = "fnv1a64:" + textHash(path.toJson());
  source.settings = {{"frames", source.frames}, {"camera_path", {{"hash", hash}}}};
  const int frames = source.frames;
  const std::string file = p.cameraPath;
  source.camera = [path, frames, file](const WorldSphere& framing, UpAxis, float, int frame) {
    const double t = path.frameTime(frame, frames);
    const Camera camera = path.cameraAt(t);
    try {
      camera.validate(framing.radius);
    } catch (const UsageError& bad) {
      throw Error(file + ": frame " + std::to_string(frame) + " (" + std::to_string(t) +
                  " s): " + bad.what());
    }
    return camera;
  };
  if (!p.sequence.quiet) {
    std::cerr << "pbpr-batch: " << p.cameraPath << ": " << path.keys.size() << " key"
              << (path.keys.size() == 1 ? "" : "s") << ", " << path.duration() << " s, " << frames
              << " frame" << (frames == 1 ? "" : "s") << "\n";
  }
  return runSequence(std::move(args), p.sequence, source, "path");
}

}  // namespace pbpr::cli
