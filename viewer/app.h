#pragma once
// pbpr-viewer's state (App): the style being tuned, the view and the orbit,
// the loaded cloud's figures, the loads running off the render thread, the
// camera path being recorded, and what the panels say. panels.cpp and
// path_panel.cpp edit it, views.cpp renders from it, main.cpp runs the loop
// around them.

#include <pbpr/renderer.h>
#include <pbpr/stream.h>
#include <pbpr/style.h>

#include <cstddef>
#include <future>
#include <glm/glm.hpp>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/timing.h"
#include "motion.h"
#include "path_player.h"

namespace pbpr::viewer {

using app::Clock;
using app::msSince;

enum class View { Painting, PassOne, Normals, Depth, E1Field, Counts, StrokesAlone, Buffer };
inline constexpr const char* kViewNames[] = {"painting",      "pass one (shaded)", "normals",
                                             "depth",         "e1 line field",     "cluster counts",
                                             "strokes alone", "buffer (normals)"};

struct Orbit {
  float yaw = 0.0f;     // degrees around +y
  float pitch = 12.0f;  // degrees above the horizon
  float zoom = 1.0f;    // distance factor on the framing distance
  glm::vec3 pan{0.0f};  // offset of the target, world units
};

// A loaded cloud as the loading thread hands it over: prepared (sampling
// interval, level of detail), with what the Scene panel shows.
struct Loaded {
  PreparedCloud cloud;
  std::size_t points = 0;  ///< of the whole cloud (a first level holds fewer)
  std::size_t scans = 0;
  /// A COPC file, streamed: its nodes come as frames need them (`cloud`
  /// is then empty).
  std::shared_ptr<StreamedCloud> streamed;
};

struct Loader {
  std::future<Loaded> job;
  /// A large cloud's first level (an even subsample), ready before the
  /// whole cloud is: shown at once, then refined when `job` is done.
  std::future<Loaded> firstLevel;
  bool showingFirstLevel = false;
  std::vector<std::string> inputs;
  Clock::time_point started;
  bool busy() const { return job.valid(); }
};

struct App {
  Style style;
  View view = View::Painting;
  bool turntable = false;
  Orbit orbit;
  UpAxis upAxis = UpAxis::Auto;  ///< --up-axis: the orbit's axis (Auto: the cloud's)
  Loader loader;
  std::string loadError;
  std::string styleError;
  std::string status;
  std::vector<std::string> inputs{"builtin:scene"};
  std::string pathField = "builtin:scene";
  std::string stylePath = "style.json";
  std::string denoise = "none";
  std::uint64_t memoryLimit = 0;            ///< --memory-limit of a streamed cloud (0: the default)
  std::shared_ptr<StreamedCloud> streamed;  ///< the cloud shown, when streamed
  bool hasCloud = false;
  std::size_t points = 0;
  std::size_t scans = 0;
  double samplingInterval = 0.0;
  FrameStats stats;
  double frameMs = 0.0;
  int screenshots = 0;
  PathEditor path;        ///< the camera path recorded and played (the Path panel)
  MotionSettings motion;  ///< the moving frames (--no-motion, --motion-scale, --motion-set)
  MotionPolicy policy;    ///< moving, full or kept, frame by frame
  FrameKind lastKind = FrameKind::Kept;   ///< the last frame's
  FrameKind shownKind = FrameKind::Full;  ///< the render on screen: moving or full
  int sceneRevision = 0;                  ///< counts the clouds handed to the renderer
  /// The last full frame at the view's size (what --save-render writes);
  /// empty when none is shown.
  cv::Mat lastFull;
  bool displayValid = false;  ///< the display texture holds the last render
  bool everyFrame = false;    ///< render every frame (scripted --frames), none kept
};

/// Starts loading `inputs` (with app.denoise) on a thread of its own, unless
/// a load is running; one COPC file is opened for streaming instead (its
/// hierarchy and root node; frames draw while its nodes arrive).
void startLoad(App& app, const std::vector<std::string>& inputs);

/// Hands a finished first level or load to the renderer: it replaces the
/// scene (a refinement keeps the view); a failed load keeps the scene and
/// sets app.loadError. Returns false when a load failed.
bool takeFinishedLoads(App& app, Renderer& renderer);

/// "streaming 12 of 40 nodes" while a streamed cloud's nodes arrive,
/// "40 of 40 nodes in memory" once they are in; empty for a cloud loaded
/// whole.
std::string streamingStatus(const App& app);

}  // namespace pbpr::viewer
