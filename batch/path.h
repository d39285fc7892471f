#pragma once
// pbpr-batch path: a camera path file (docs/camera-paths.md) rendered by the
// sequence engine (sequence.h); pbpr-batch paths: a turntable, dolly, crane
// or fly-over of INPUT written as a path file to start from.

#include <string>

#include "cli_util.h"
#include "render.h"
#include "sequence.h"

namespace pbpr::cli {

struct PathArgs {
  SequenceArgs sequence;
  std::string cameraPath;  ///< --camera-path P.json
  int frames = 0;          ///< --frames N, when given
  double duration = 0.0;   ///< --duration S, when given (else the path's)
};

/// Runs `path` with the frame options of `args`; returns the exit code as
/// runSequence does. A path file that cannot be read or is not a valid path
/// throws pbpr::Error naming the file (exit 1).
int runPath(RenderArgs args, PathArgs p);

struct PathTemplateArgs {
  std::string kind;  ///< turntable, dolly, crane or flyover
  InputArgs input;
  std::string output;
  int keys = 0;           ///< 0: the kind's own count
  double duration = 4.0;  ///< seconds
  float fov = 40.0f;
  float aspect = 1.0f;          ///< width / height of the frames it will be rendered at
  std::string upAxis = "auto";  ///< --up-axis: the keys' up and where they look from
  /// The style the path names (a built-in name or a preset file); empty:
  /// "film" for the kinds that move into the scene, none for a turntable.
  std::string style;
};

/// Names of the kinds `paths` writes.
const std::vector<std::string>& pathTemplateKinds();

/// Runs `paths`: writes the path file; returns the exit code (usage errors
/// throw UsageError, a file that cannot be written pbpr::Error).
int runPathTemplate(const PathTemplateArgs& args);

}  // namespace pbpr::cli
