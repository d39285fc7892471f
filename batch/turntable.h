#pragma once
// pbpr-batch turntable: a turn of INPUT about an axis, rendered by the
// sequence engine (sequence.h).

#include <string>

#include "render.h"
#include "sequence.h"

namespace pbpr::cli {

struct TurntableArgs {
  SequenceArgs sequence;
  int frames = 36;
  std::string axis;  ///< --axis; empty: the up axis's (--up-axis, else the cloud's)
  float elevation = 15.0f;
  std::string distance = "auto";
};

/// Runs `turntable` with the frame options of `args`; returns the exit code
/// as runSequence does.
int runTurntable(RenderArgs args, const TurntableArgs& t);

}  // namespace pbpr::cli
