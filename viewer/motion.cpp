// pbpr-viewer's frames while the camera moves (motion.h).

#include "motion.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace pbpr::viewer {

const char* toString(FrameKind kind) {
  switch (kind) {
    case FrameKind::Moving: return "moving";
    case FrameKind::Full: return "full";
    default: return "kept";
  }
}

// Measured at 1024 x 768 on the bunny and a 1.1 M-point cloud
// (docs/viewer.md, "While the camera moves"): one stroke layer, a fixed
// 3 x 3 neighbourhood instead of the adaptive one, a coarser buffer (4
// sampling intervals a pixel) and 2 points a buffer pixel, no supersampling.
std::vector<std::string> MotionSettings::defaultMotionOverrides() {
  return {"painterly.layers=1", "eibpr.neighbourhood=3", "eibpr.auto_samples=4",
          "eibpr.lod_points_per_pixel=2", "eibpr.ssaa=1"};
}

void MotionSettings::validate() const {
  if (!(scale > 0.0f && scale <= 1.0f))
    throw UsageError("--motion-scale must be in (0, 1], got " + std::to_string(scale));
  if (!(settleSeconds >= 0.0)) throw UsageError("the full frame's delay must be 0 s or more");
  Style probe;
  try {
    applyOverrides(probe, overrides);
  } catch (const UsageError& e) {
    // Named as the viewer's option, not pbpr-batch's --set.
    std::string what = e.what();
    if (what.rfind("--set", 0) == 0) what = "--motion-set" + what.substr(5);
    throw UsageError(what);
  }
}

MotionPolicy::MotionPolicy(bool enabled, double settleSeconds)
    : enabled_(enabled), settle_(settleSeconds) {}

FrameKind MotionPolicy::next(double now, const std::string& cameraKey,
                             const std::string& sceneKey) {
  const bool first = !drawn_;
  const bool moved = !first && cameraKey != camera_;
  const bool changed = first || sceneKey != scene_;
  drawn_ = true;
  camera_ = cameraKey;
  scene_ = sceneKey;
  if (moved) lastMove_ = now;
  if (moved && enabled_) {
    refining_ = true;
    return FrameKind::Moving;
  }
  // A change of the scene while refining is drawn as a moving frame too:
  // the camera is still settling.
  if (changed && refining_ && now < fullDueAt()) return FrameKind::Moving;
  if (changed || moved || (refining_ && now >= fullDueAt())) {
    refining_ = false;
    return FrameKind::Full;
  }
  return FrameKind::Kept;
}

std::string cameraKey(const Camera& c) {
  char text[512];
  std::snprintf(text, sizeof text, "%a %a %a|%a %a %a|%a %a %a|%a|%a %a", c.eye.x, c.eye.y, c.eye.z,
                c.target.x, c.target.y, c.target.z, double(c.up.x), double(c.up.y), double(c.up.z),
                double(c.fovYDegrees), double(c.nearPlane), double(c.farPlane));
  return text;
}

Style movingStyle(const Style& full, const MotionSettings& motion) {
  Style s = full;
  applyOverrides(s, motion.overrides);
  const int w = full.eibpr.width, h = full.eibpr.height;
  const float scale =
      std::max({motion.scale, 16.0f / float(std::max(w, 1)), 16.0f / float(std::max(h, 1))});
  s.eibpr.width = std::max(1, std::min(w, static_cast<int>(std::lround(w * scale))));
  s.eibpr.height = std::max(1, std::min(h, static_cast<int>(std::lround(h * scale))));
  // Strokes sized in pixels keep their size on screen once scaled up.
  if (s.painterly.sizeUnit == SizeUnit::Pixels || s.painterly.sizeUnit == SizeUnit::FirstFrame)
    s.painterly.strokeSize *= scale;
  return s;
}

MotionBenchmark::MotionBenchmark(int movingFrames, float degreesPerFrame)
    : frames_(movingFrames), degrees_(degreesPerFrame) {}

float MotionBenchmark::step() {
  turning_ = started_ && turned_ < frames_;
  if (!turning_) return 0.0f;
  ++turned_;
  return degrees_;
}

bool MotionBenchmark::frameDone(FrameKind kind, double end, double lastMove, double renderMs) {
  if (!started_) {
    started_ = true;
    previousEnd_ = end;
    return false;
  }
  if (turning_) {
    movingMs_.push_back((end - previousEnd_) * 1e3);
    renderMs_.push_back(renderMs);
  }
  previousEnd_ = end;
  if (turned_ < frames_ || kind != FrameKind::Full) return false;
  fullAfter_ = end - lastMove;
  return true;
}

std::string MotionBenchmark::movingLine() const {
  std::vector<double> sorted = movingMs_;
  std::sort(sorted.begin(), sorted.end());
  double mean = 0.0;
  for (double ms : sorted) mean += ms;
  mean = sorted.empty() ? 0.0 : mean / double(sorted.size());
  const std::size_t rank =
      sorted.empty() ? 0 : static_cast<std::size_t>(std::ceil(0.95 * double(sorted.size()))) - 1;
  const double p95 = sorted.empty() ? 0.0 : sorted[rank];
  char text[160];
  std::snprintf(text, sizeof text, "moving: mean %.1f ms, p95 %.1f ms, fps %.1f (%zu frames)", mean,
                p95, mean > 0.0 ? 1000.0 / mean : 0.0, sorted.size());
  return text;
}

std::string MotionBenchmark::renderLine() const {
  double sum = 0.0;
  for (double ms : renderMs_) sum += ms;
  char text[96];
  std::snprintf(text, sizeof text, "render: mean %.1f ms of the moving frames",
                renderMs_.empty() ? 0.0 : sum / double(renderMs_.size()));
  return text;
}

std::string MotionBenchmark::fullFrameLine() const {
  char text[96];
  std::snprintf(text, sizeof text, "full frame: %.3f s after the input stopped", fullAfter_);
  return text;
}

}  // namespace pbpr::viewer
