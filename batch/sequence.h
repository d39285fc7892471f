#pragma once
// The sequence engine of pbpr-batch turntable and path: frames of INPUT
// rendered into a folder (frames, AOV sequences, a manifest, a contact
// sheet, a video), in shards and frame ranges that resume. The commands
// differ only in where each frame's camera comes from (a FrameSource).

#include <pbpr/camera.h>
#include <pbpr/point_cloud.h>
#include <pbpr/splats.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render.h"

namespace pbpr::cli {

/// The options of a sequence, shared by turntable and path.
struct SequenceArgs {
  std::string outputDir;
  std::vector<std::string> aovs;
  std::string video;
  std::string contactSheet;
  std::string framesRange;
  std::string shard;
  bool resume = false;
  bool quiet = false;
  double fps = 12.0;
};

/// Where a sequence's cameras come from: how many frames, what the cameras
/// depend on (merged into the manifest's settings, and so into its hash),
/// and the camera of each frame, placed against the cloud's framing sphere
/// at the image's aspect ratio.
struct FrameSource {
  int frames = 1;
  nlohmann::json settings = nlohmann::json::object();
  /// Frame `frame`'s camera, for a cloud of this framing sphere and up axis
  /// (Renderer::upAxis).
  std::function<Camera(const WorldSphere& framing, UpAxis up, float aspect, int frame)> camera;
};

/// Renders `source`'s frames with the frame options of `args`; `command`
/// ("turntable", "path") names the command in errors. Returns the exit code
/// (0, or 128 + the signal when SIGINT or SIGTERM stopped it between frames;
/// usage and runtime errors throw).
int runSequence(RenderArgs args, const SequenceArgs& sequence, const FrameSource& source,
                const std::string& command);

}  // namespace pbpr::cli
