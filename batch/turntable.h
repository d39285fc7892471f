#pragma once
// pbpr-batch turntable: a turn of INPUT rendered into a folder (frames, AOV
// sequences, a manifest, a contact sheet, a video), in shards and frame
// ranges that resume.

#include <string>
#include <vector>

#include "render.h"

namespace pbpr::cli {

struct TurntableArgs {
  std::string outputDir;
  int frames = 36;
  std::string axis = "y";
  float elevation = 15.0f;
  std::string distance = "auto";
  std::vector<std::string> aovs;
  std::string video;
  std::string contactSheet;
  std::string framesRange;
  std::string shard;
  bool resume = false;
  bool quiet = false;
  double fps = 12.0;
};

/// Runs `turntable` with the frame options of `args`; returns the exit code
/// (0, or 128 + the signal when SIGINT or SIGTERM stopped it between frames;
/// usage and runtime errors throw).
int runTurntable(RenderArgs args, const TurntableArgs& t);

}  // namespace pbpr::cli
