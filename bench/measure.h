#pragma once
// pbpr-bench's measuring: the run's options, the models, one row of the
// table (warm-up then timed turntable frames of a surface mode on a point
// path), the painterly coherence measurement, and the scale rows, each in a
// child process (scale.h). Reporting them is report.h's.

#include <pbpr/camera.h>
#include <pbpr/context.h>
#include <pbpr/eibpr.h>
#include <pbpr/painterly.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scale.h"

#ifndef PBPR_BENCH_DATA_DIR
#define PBPR_BENCH_DATA_DIR ""
#endif
#ifndef PBPR_BENCH_SCRATCH_DIR
#define PBPR_BENCH_SCRATCH_DIR "/tmp"
#endif

namespace pbpr::bench {

inline constexpr const char* kProgram = "pbpr-bench";

/// The median (of an even count: the mean of the middle two); 0 when empty.
double median(std::vector<double> v);

/// `v` with `digits` decimals.
std::string fixed(double v, int digits);

/// Frame i of an n-frame turn about +y at the framing distance, no
/// elevation (common/turntable_camera.h): the bench's turntable.
Camera turntableFrame(const WorldSphere& sphere, float aspect, int i, int n);

/// The median frame and the median of each pass over frames, the passes in
/// the order they first ran.
class PassTimes {
 public:
  void add(const FrameStats& stats);
  double medianTotal() const { return median(totals_); }
  std::vector<std::pair<std::string, double>> medians() const;

 private:
  std::vector<double> totals_;
  std::vector<std::string> order_;
  std::map<std::string, std::vector<double>> times_;
};

/// 20000000 -> "20M", 500000 -> "500k", 1234567 -> "1234567".
std::string shortCount(std::size_t n);

/// The command line's options.
struct Args {
  std::vector<std::string> inputs;
  std::string dataDir = PBPR_BENCH_DATA_DIR;
  bool noData = false;
  FrameSettings frame;                ///< size, s, frames, warm-up, backend: every row's
  int coherenceFrames = 36;           ///< turntable frames of the coherence measurement; 0: skip it
  int pathFrames = 24;                ///< frames of the camera path measurement; 0: skip it
  std::string pathKind = "dolly";     ///< its path: dolly or orbit (PathCoherence)
  std::string pathGrain = "surface";  ///< the paintings' grain along it: a GrainSpace, or none
  std::vector<std::string> pathSets;  ///< style overrides of its paintings (KEY=VALUE, as --set)
  std::string pathStyle = "default";  ///< the style of its paintings, before the overrides
  bool json = false;

  // Scale rows (scale.h), each in a child process.
  std::string scale;  ///< --scale LIST of point counts, e.g. 1M,5M,20M
  bool scaleRaster = false;
  bool scaleFile = false;
  std::string scaleFilePoints = "20M";
  std::string scratchDir = PBPR_BENCH_SCRATCH_DIR;  ///< where the --scale-file PLY is kept
  int scaleFrames = 0;                              ///< timed frames of a scale row; 0: --frames
  bool scaleOnly = false;
  bool scaleForce = false;
  std::string saveFrames;  ///< folder for the scale rows' first frames
  std::string plot;        ///< PNG of frame time against points
  std::string plotFrom;    ///< a saved --json document to plot instead of measuring

  /// Timed frames of a scale row.
  int scaleFrameCount() const { return scaleFrames > 0 ? scaleFrames : frame.frames; }
};

/// The scale work asked for, checked before anything is measured.
struct ScalePlan {
  std::vector<std::size_t> sizes;  ///< ascending, no repeats
  std::vector<PointPath> paths;
  std::size_t filePoints = 0;  ///< 0: no --scale-file
  std::string saveDir;         ///< empty: frames not saved

  bool any() const { return !sizes.empty() || filePoints > 0; }
};

/// Checks the scale options (and --plot, --save-frames); throws UsageError.
/// `loadRows`: --load-input is given (--scale-only may then stand alone).
ScalePlan planScale(const Args& args, bool loadRows = false);

struct Row {
  std::string model;
  std::size_t points = 0;
  std::string effect = "normal";
  SurfaceMode surface = SurfaceMode::Hybrid;
  PointPath path = PointPath::Raster;  ///< the path that ran
  double medianMs = 0.0;
  std::vector<std::pair<std::string, double>> passes;  ///< name -> median ms, in pass order
  FrameStats stats;                                    ///< of the last timed frame
  int frames = 0;
  /// model: measured in this process; scale (builtin:dense:N), file (the
  /// --scale-file PLY) and end-to-end (the bunny's whole render): each in a
  /// child process, whose figures `child` holds.
  std::string kind = "model";
  bool timed = true;  ///< has timed frames; false: the first frame only
  std::optional<ChildResult> child;
};

/// Temporal coherence of the painterly effect: the mean warping error
/// between consecutive frames of a turntable (library: pbpr::warpingError),
/// anchored strokes against the paper's pixel strokes. Untimed.
struct Coherence {
  std::string model;
  int frames = 0;
  double anchored = 0.0;
  double pixels = 0.0;

  /// anchored / pixels (0 without pixel figures): below 1, anchored strokes hold stiller.
  double ratio() const { return pixels > 0.0 ? anchored / pixels : 0.0; }
};

/// Temporal coherence along a camera path, default style (canvas grain
/// on), seed 7 (the painterly tests'): the mean warping error between
/// consecutive frames of pass one alone, of anchored and of pixel strokes.
/// The path is a dolly (the framing distance on the direction (0, 0.35, 1)
/// to a quarter of it, constant speed easing in and out: `pbpr-batch paths
/// dolly`) or an orbit (3 degrees a frame about y, 0.35 above the plane,
/// at the framing distance). Untimed.
struct PathCoherence {
  std::string model;
  std::string path;   ///< dolly or orbit
  std::string grain;  ///< the grain space (painterly.post.grain_space), or none: grain off
  std::string style = "default";  ///< the style of its paintings (--path-style)
  std::vector<std::string> sets;  ///< style overrides (KEY=VALUE) on that style
  int frames = 0;
  double passOne = 0.0;
  double anchored = 0.0;
  double pixels = 0.0;

  /// anchored / pass one: 1 would be strokes and canvas adding nothing.
  double anchoredOverPassOne() const { return passOne > 0.0 ? anchored / passOne : 0.0; }
  /// anchored / pixels: below 1, anchored strokes hold stiller.
  double anchoredOverPixels() const { return pixels > 0.0 ? anchored / pixels : 0.0; }
};

/// The paths PathCoherence measures.
const std::vector<std::string>& pathKinds();

/// What the scale part found besides its rows.
struct ScaleReport {
  std::vector<std::string> errors;         ///< children that failed: the run exits 1
  std::vector<std::string> skipped;        ///< rows not measured, with why (path missing, memory)
  std::string plyPath;                     ///< the --scale-file PLY
  std::optional<ChildResult> file, bunny;  ///< the first-frame comparison
};

/// Everything a run measured.
struct Measurements {
  GlInfo info;
  std::vector<Row> rows;
  std::vector<Coherence> coherence;
  std::vector<PathCoherence> paths;
  ScaleReport scale;
};

/// Measures the models' rows and coherence in this process (all inputs read
/// first, so that a bad one fails at once), then the scale rows in child
/// processes; progress and notes on stderr.
Measurements measure(const Args& args, const ScalePlan& plan);

}  // namespace pbpr::bench
