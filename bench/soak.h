#pragma once
// pbpr-bench --soak N: a leak check, not a timing. Renders N painterly
// turntable frames of one model on one renderer and samples the process's
// resident memory (VmRSS) and the library's live GL objects
// (pbpr/gl_objects.h) after the first frame, the middle one and the last.
// Between the middle and the end nothing should grow: no GL object count,
// and the RSS by no more than a stated bound.

#include <pbpr/context.h>
#include <pbpr/gl_objects.h>

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "measure.h"

namespace pbpr::bench {

/// Frames of one turn of the soak's turntable; longer runs repeat it.
inline constexpr int kSoakTurnFrames = 120;

struct SoakArgs {
  int frames = 0;                 ///< --soak N; 0: no soak
  double rssGrowthBoundMiB = 16;  ///< --soak-rss-growth: the most RSS may grow, middle to end
};

/// One sample: after frame `frame` (1-based) of the run.
struct SoakSample {
  std::string when;  ///< "start", "middle", "end"
  int frame = 0;
  double rssMiB = 0.0;
  GlObjectCounts gl;
  double msPerFrame = 0.0;  ///< mean over the frames since the previous sample (start: the first)
};

struct SoakResult {
  GlInfo info;
  std::string model;
  std::size_t points = 0;
  int width = 0;
  int height = 0;
  double rssGrowthBoundMiB = 0.0;
  std::vector<SoakSample> samples;    ///< start, middle, end
  std::vector<std::string> failures;  ///< what grew; the run exits 1 when any
};

/// The resident set size of this process (VmRSS of /proc/self/status), MiB;
/// 0 where it cannot be read.
double residentMiB();

/// Runs the soak on `model` (builtin:scene when empty) at the size of
/// `frame`; progress on stderr. Throws UsageError or Error.
SoakResult runSoak(const SoakArgs& soak, const FrameSettings& frame, const std::string& model);

/// The table: one line per sample, then the verdict.
void printSoak(const SoakResult& r, std::ostream& out);

/// {"soak": {...samples, failures, ok}, "machine": {...}}.
nlohmann::json soakJson(const SoakResult& r);

}  // namespace pbpr::bench
