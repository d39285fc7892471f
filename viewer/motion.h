#pragma once
// pbpr-viewer's frames while the camera moves. While the camera moves (a
// drag, the wheel, a path playing, the turntable) each frame is a moving
// frame: a cheaper render (a smaller target scaled up to the view, fewer
// layers and points; MotionSettings) that keeps the window fluid. Once the
// camera has held still for MotionSettings::settleSeconds the full frame is
// drawn with the style as it is, the frame pbpr-batch renders for that
// camera, and it stays on screen without being drawn again until something
// changes. MotionPolicy is the decision alone (no GL, no ImGui), so that it
// is tested on its own; views.cpp and main.cpp draw what it says.

#include <pbpr/camera.h>
#include <pbpr/style.h>

#include <string>
#include <vector>

namespace pbpr::viewer {

/// What the frame about to be drawn is.
enum class FrameKind {
  Moving,  ///< the camera moved: the cheap render
  Full,    ///< the style as it is, at the view's size
  Kept,    ///< nothing changed since the last render: it stays on screen
};

const char* toString(FrameKind kind);

/// The moving frames' settings (--no-motion, --motion-scale, --motion-set).
struct MotionSettings {
  bool enabled = true;  ///< false: every render is a full frame
  float scale = 0.2f;   ///< the moving frame's target, a fraction of the view's width and height
  double settleSeconds = 0.15;  ///< the full frame comes this long after the camera last moved
  /// Style keys set in moving frames ("key=value", as pbpr-batch --set).
  std::vector<std::string> overrides = defaultMotionOverrides();

  static std::vector<std::string> defaultMotionOverrides();
  /// Throws UsageError for a scale outside (0, 1], a negative settle time
  /// or an override that is not a style key.
  void validate() const;
};

/// Says, frame by frame, whether to draw a moving frame, the full frame,
/// or to keep what is shown. It is given the time and two keys a frame: the
/// camera's (a change is motion) and the rest of what the render depends
/// on (the style, the view, the size, the cloud: a change is drawn in full
/// at once, as a click in a panel should be).
class MotionPolicy {
 public:
  explicit MotionPolicy(bool enabled = true, double settleSeconds = 0.15);

  /// The frame about to be drawn at `now` (seconds on a steady clock).
  FrameKind next(double now, const std::string& cameraKey, const std::string& sceneKey);

  /// A moving frame is on screen and its full frame is still to come.
  bool refining() const { return refining_; }
  /// When the camera last moved (seconds; -1 before it ever has).
  double lastMove() const { return lastMove_; }
  /// When the full frame is due, while refining.
  double fullDueAt() const { return lastMove_ + settle_; }

 private:
  bool enabled_;
  double settle_;
  bool drawn_ = false;
  bool refining_ = false;
  double lastMove_ = -1.0;
  std::string camera_;
  std::string scene_;
};

/// A camera as a key for MotionPolicy: equal keys, equal cameras.
std::string cameraKey(const Camera& camera);

/// The moving frame's style: `full` with the overrides, its size the view's
/// times the scale (at least 16 pixels a side, the aspect kept).
Style movingStyle(const Style& full, const MotionSettings& motion);

/// --benchmark-motion N: after a first, still frame, N frames each turning
/// the orbit as a drag does, then still frames until the full frame is
/// shown. It times each moving frame from the end of the frame before it
/// (the whole loop: input, render, UI, swap) and the full frame from the
/// camera's last move to the end of the frame that showed it.
class MotionBenchmark {
 public:
  explicit MotionBenchmark(int movingFrames, float degreesPerFrame = 1.5f);

  /// The yaw to add before the next frame: degreesPerFrame while the orbit
  /// lasts, then 0.
  float step();
  /// After each frame: its kind, when it ended and when the camera last
  /// moved (seconds on one steady clock). True once the full frame after
  /// the orbit has been shown.
  bool frameDone(FrameKind kind, double end, double lastMove, double renderMs);

  /// "moving: mean X ms, p95 Y ms, fps Z (N frames)"
  std::string movingLine() const;
  /// "full frame: T s after the input stopped"
  std::string fullFrameLine() const;

  /// The moving frames' renders alone (the rest of the frame time is the
  /// UI, the upload and the swap), for the log: "render: mean X ms".
  std::string renderLine() const;

  const std::vector<double>& movingMs() const { return movingMs_; }

 private:
  int frames_;
  float degrees_;
  int turned_ = 0;
  bool started_ = false;
  bool turning_ = false;
  double previousEnd_ = 0.0;
  double fullAfter_ = -1.0;
  std::vector<double> movingMs_;
  std::vector<double> renderMs_;
};

}  // namespace pbpr::viewer
