#pragma once
// pbpr-bench's scale rows: each measured in a child process (pbpr-bench run
// again with hidden --child-* options), so that every row starts from a
// fresh process, as a user's command does, and has its own peak RSS.
//
// The child loads (or generates) its input, creates the GL context and the
// renderer, renders the first painterly frame of the turntable, and, for a
// timed row, warm-up and timed frames after it. It prints one JSON object
// on stdout (ChildResult's fields); its logs go to the shared stderr.

#include <pbpr/eibpr.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pbpr::bench {

/// Pass one's settings of the bench's rows: s = 2.72 (the paper's for the
/// bunny), the library's defaults (512 x 512) otherwise.
EibprSettings benchEibprSettings();

/// The frame settings every row shares (the bench's options).
struct FrameSettings {
  /// --width, --height, --s (bufferRatio) and --ssaa; every row starts from these.
  EibprSettings eibpr = benchEibprSettings();
  int frames = 20;      ///< timed turntable frames
  int warmup = 3;       ///< untimed frames before them; the first frame counts as one
  std::string backend;  ///< --backend; empty: PBPR_BACKEND, else auto
};

/// What one child measures.
struct ChildSpec {
  std::string input;  ///< builtin:dense:N, a point file, a .conf
  std::string label;  ///< in logs
  PointPath path = PointPath::Auto;
  bool timedFrames = true;  ///< false: the first frame only
  std::string saveFrame;    ///< a PNG for the first frame; empty: none
  /// A COPC input is streamed (pbpr/stream.h) within this size (empty:
  /// the default limit); loadMs is then the open (hierarchy, root node,
  /// anchors' levels).
  std::string memoryLimit{};
};

struct ChildResult {
  bool ok = false;
  std::string error;     ///< why not, when !ok
  bool skipped = false;  ///< the point path is not available (ok is false too)
  std::size_t points = 0;
  /// The first frame's figures: the point path that ran, s, the buffer
  /// size, gamma, the point draws (what crosses the process boundary; the
  /// rest keeps its defaults in the parent).
  FrameStats firstFrame;
  /// From the parent's spawn to the first painterly frame's pixels in the
  /// child's memory: process start, load (or generation) with its sampling
  /// interval, GL context, renderer and upload, the frame.
  double firstFrameMs = 0.0;
  double startMs = 0.0;                                ///< spawn to the child's main()
  double loadMs = 0.0;                                 ///< loadInputs
  double setupMs = 0.0;                                ///< context, renderer, setPointCloud
  double firstRenderMs = 0.0;                          ///< the first renderPainterly call
  double medianMs = 0.0;                               ///< timed frames' median (0 without them)
  std::vector<std::pair<std::string, double>> passes;  ///< medians, in pass order
  int frames = 0;
  double peakRssMb = 0.0;  ///< getrusage ru_maxrss at the child's end, MB (10^6 bytes)
  /// Pass one's coverage of the first frame: the fraction of pixels with a
  /// surface depth. 0 is a blank frame (nothing drawn).
  double coverage = 0.0;
  double samplingInterval = 0.0;
  double wallMs = 0.0;  ///< the child's whole run, seen by the parent

  bool blank() const { return ok && coverage <= 0.0; }
};

/// Runs one child (the executable of this process) and collects what it
/// measured; never throws for the child's failures (they come back in
/// ChildResult::error).
ChildResult runChild(const ChildSpec& spec, const FrameSettings& settings);

/// The hidden options a child is started with, and its main: measures `spec`
/// and prints the JSON object. `spawnNs` is the parent's steady-clock time
/// at the spawn (0: the child's own start).
struct ChildArgs {
  ChildSpec spec;
  std::string path = "auto";
  std::int64_t spawnNs = 0;
};
int childMain(const ChildArgs& args, const FrameSettings& settings);

/// steady_clock now, in ns since its epoch (CLOCK_MONOTONIC on Linux: the
/// same clock in every process, so a child can time from its parent's spawn).
std::int64_t steadyNowNs();

/// MemAvailable from /proc/meminfo in MB; nullopt where there is none.
std::optional<double> availableMemoryMb();

}  // namespace pbpr::bench
