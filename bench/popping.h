#pragma once
// pbpr-bench's popping measure: how much of a dolly's frame-to-frame change
// the level of detail adds. Along a dolly toward a cloud (from the default
// distance to a quarter of it), pass one is drawn twice a frame: at the
// default level of detail and with every point (no LOD, no budget). The
// warping error's jumpFraction (coherence.h) between consecutive frames
// counts the pixels whose colour changed by more than kWarpingJump levels
// beyond what the known camera motion explains; the popping share of a pair
// of frames is the LOD's jumpFraction less the every-point one, clamped at
// 0: the jumps that only the level of detail's selection makes.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "measure.h"

namespace CLI {
class App;
}

namespace pbpr::bench {

struct PoppingArgs {
  int frames = 4;  ///< dolly frames a model; 0: skip the measure
  /// Models of the measure; empty: builtin:dense:1M and the bunny's scans.
  std::vector<std::string> inputs;
};

struct Popping {
  std::string model;
  int frames = 0;
  double jumpLod = 0.0;   ///< mean jumpFraction between frames, default level of detail
  double jumpAll = 0.0;   ///< the same with every point
  double errorLod = 0.0;  ///< mean warping error (meanAbsDiff), default level of detail
  double errorAll = 0.0;  ///< the same with every point
  double share = 0.0;     ///< mean popping share: max(0, LOD - every point) a pair
  double maxShare = 0.0;  ///< the largest popping share of a pair
  /// The largest |log| of the ratio of consecutive frames' s (a step of
  /// the buffer is a step of the whole image).
  double largestStepOfS = 0.0;
};

/// --popping-frames and --popping-input.
void addPoppingOptions(CLI::App& program, PoppingArgs& popping);

/// The dolly of each model at the frame size of `args`; none when
/// popping.frames is below 2 (the option refuses 1). The bunny is left out with
/// --no-data or where args.dataDir holds no bunny_scans/bun.conf.
std::vector<Popping> measurePopping(const PoppingArgs& popping, const Args& args);

nlohmann::json poppingJson(const std::vector<Popping>& rows);
void printPopping(const std::vector<Popping>& rows, std::ostream& out);

}  // namespace pbpr::bench
