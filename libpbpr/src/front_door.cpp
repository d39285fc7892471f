// The front door (pbpr/render.h): one context and one renderer for the
// process, made at the first call, reused by every later one.
#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/render.h>
#include <pbpr/renderer.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "front_door.h"

namespace pbpr {
namespace {

struct SharedRenderer {
  SharedRenderer() : context(createContext(options())), renderer(*context) {}
  static ContextOptions options() {
    ContextOptions o;
    o.backend = resolveBackend(std::nullopt);  // PBPR_BACKEND, else auto
    return o;
  }
  std::unique_ptr<Context> context;
  Renderer renderer;  // declared after the context: destroyed first, in it
};

struct FrontDoor {
  std::mutex mutex;
  std::unique_ptr<SharedRenderer> shared;  // under mutex
  int contextsMade = 0;                    // under mutex
  bool exitHandlerRegistered = false;      // under mutex
};

// Never destroyed: its contents are freed by freeAtExit, which has to run
// before the GL driver's own exit handlers, not in static destruction order.
FrontDoor& frontDoor() {
  static FrontDoor* const door = new FrontDoor;
  return *door;
}

// The renderer is destroyed with its context current (Renderer's
// destructor makes it so), then the context.
void freeShared(FrontDoor& door) {
  door.shared.reset();
}

// Registered after the first context is made, so that it runs before the
// exit handlers the GL driver registered while making it. A render() still
// running on another thread at exit keeps the lock: then nothing is freed
// (the process is ending; tearing the context down under that call would
// crash it).
void freeAtExit() {
  FrontDoor& door = frontDoor();
  std::unique_lock<std::mutex> lock(door.mutex, std::try_to_lock);
  if (lock.owns_lock()) freeShared(door);
}

SharedRenderer& sharedRenderer(FrontDoor& door) {
  if (!door.shared) {
    door.shared = std::make_unique<SharedRenderer>();
    ++door.contextsMade;
    if (!door.exitHandlerRegistered) {
      door.exitHandlerRegistered = std::atexit(&freeAtExit) == 0;
    }
  }
  return *door.shared;
}

// The style at the output size, checked before any work.
Style sized(Style style, int width, int height) {
  style.eibpr.width = width;
  style.eibpr.height = height;
  style.eibpr.validate();
  style.painterly.validate();
  return style;
}

// pbpr-batch render's frame: the style's camera or the default one, both
// passes, in tiles where one piece would not fit.
cv::Mat paint(PreparedCloud&& prepared, const Style& style) {
  FrontDoor& door = frontDoor();
  const std::lock_guard<std::mutex> lock(door.mutex);
  SharedRenderer& shared = sharedRenderer(door);
  // Released at the end: the next call may come from any thread.
  const CurrentContext current(*shared.context);
  Renderer& renderer = shared.renderer;
  renderer.setPointCloud(std::move(prepared));
  const EibprSettings& eibpr = style.eibpr;
  const float aspect = static_cast<float>(eibpr.width) / static_cast<float>(eibpr.height);
  const Camera camera = style.camera ? *style.camera : renderer.defaultCamera(aspect);
  Frame frame = renderer.shouldTile(eibpr)
                    ? renderer.renderTiled(camera, eibpr, &style.painterly)
                    : renderer.renderPainterly(camera, eibpr, style.painterly);
  return std::move(frame.color);
}

}  // namespace

cv::Mat render(const std::string& input, const std::string& style, int width, int height) {
  return render(input, loadStyle(style), width, height);
}

cv::Mat render(const std::string& input, const Style& style, int width, int height) {
  const Style s = sized(style, width, height);
  return paint(PreparedCloud(loadInput(input)), s);
}

cv::Mat render(PointCloud cloud, const std::string& style, int width, int height) {
  return render(std::move(cloud), loadStyle(style), width, height);
}

cv::Mat render(PointCloud cloud, const Style& style, int width, int height) {
  const Style s = sized(style, width, height);
  return paint(PreparedCloud(std::move(cloud)), s);
}

void releaseSharedRenderer() {
  FrontDoor& door = frontDoor();
  const std::lock_guard<std::mutex> lock(door.mutex);
  freeShared(door);
}

int detail::sharedContextsMade() {
  FrontDoor& door = frontDoor();
  const std::lock_guard<std::mutex> lock(door.mutex);
  return door.contextsMade;
}

}  // namespace pbpr
