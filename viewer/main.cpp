// pbpr-viewer: live tuning of libpbpr's two passes, in a GLFW window with
// Dear ImGui panels. This file holds the command line and the main loop;
// the panels are in panels.cpp, the Path window and the path drawn over
// the view in path_panel.cpp (its edits in path_player.cpp), the views and
// the orbit camera in views.cpp, the state and the loads in app.h / app.cpp.
//
//   pbpr-viewer [INPUT...] [--width W] [--height H] [--camera-path P.json]
//               [--add-key YAW,PITCH,ZOOM ...] [--key-spacing S] [--path-time T]
//               [--save-path P.json]
//               [--frames N --screenshot FILE.png [--save-style FILE.json] [--save-render
//               FILE.png]]
//               [--no-motion] [--motion-scale F] [--motion-set KEY=VALUE ...]
//               [--benchmark-motion N]
//
// While the camera moves the view is drawn cheaply and scaled up; once it
// holds still the full frame follows (motion.h).
//
// Mouse: left drag orbits, right or middle drag pans, the wheel zooms.
// Keys: F frames the cloud, 1 / 3 / 7 front / side / top view, T turntable
// preview, K adds the view to the camera path, space plays or pauses it, P
// screenshot (pbpr-screenshot-N.png), Escape quits. Files can be dropped on
// the window. Loading and denoising run off the render thread.

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <pbpr/context.h>
#include <pbpr/display.h>
#include <pbpr/image_io.h>
#include <pbpr/palette.h>
#include <pbpr/platform/window.h>
#include <pbpr/renderer.h>
#include <pbpr/setting_names.h>
#include <pbpr/style.h>
#include <pbpr/version.h>

#include <pbpr/error.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app.h"
#include "common/main.h"
#include "common/options.h"
#include "panels.h"
#include "path_panel.h"
#include "views.h"

namespace {

using namespace pbpr;
using namespace pbpr::viewer;

struct Options {
  std::vector<std::string> inputs;
  int frames = 0;  ///< scripted: frames to draw after loading; 0: interactive
  int width = 1024;
  int height = 768;
  std::string screenshot, saveStyle, saveRender, styleName = "default";
  std::string paletteFrom;           ///< --palette-from: painterly.palette.image
  std::string strokes;               ///< --strokes: the style's painterly.placement when given
  std::string cameraPath;            ///< --camera-path: a path to start with
  std::string savePath;              ///< --save-path: where the path is written at the end
  std::vector<std::string> addKeys;  ///< --add-key YAW,PITCH,ZOOM, in order
  std::string memoryLimit;           ///< --memory-limit of a streamed COPC file
  std::string upAxis = "auto";       ///< --up-axis: the orbit's axis
  double keySpacing = 1.0;
  double pathTime = 0.0;
  const CLI::Option* pathTimeOption = nullptr;  ///< given: the view at the path's time
  const CLI::Option* styleOption = nullptr;     ///< given: the path's style does not replace it
  int benchmarkMotion = 0;                      ///< --benchmark-motion N: orbit frames
  const CLI::Option* benchmarkOption = nullptr;
  bool noMotion = false;                       ///< --no-motion: every frame in full
  float motionScale = MotionSettings{}.scale;  ///< --motion-scale
  std::vector<std::string> motionSet;          ///< --motion-set KEY=VALUE: the moving frames' keys
};

// The moving frames and their measurement (docs/viewer.md, "While the
// camera moves").
void addMotionOptions(CLI::App& program, Options& o) {
  o.benchmarkOption = program.add_option(
      "--benchmark-motion", o.benchmarkMotion,
      "Scripted: after loading, N frames turning the orbit as a drag does, then still until the "
      "full frame; prints the moving frames' times, the time to the full frame and the frame's "
      "settings on stdout (3 lines), writes --screenshot/--save-render/--save-style of the "
      "full frame and exits");
  program.add_flag("--no-motion", o.noMotion,
                   "Draw every frame at full quality, also while the camera moves");
  app::addOption(program, "--motion-scale", o.motionScale,
                 "While the camera moves, render this fraction of the view's width and height and "
                 "scale it up")
      ->check(CLI::Range(0.05f, 1.0f));
  program
      .add_option(
          "--motion-set", o.motionSet,
          "A style key set in the frames drawn while the camera moves, KEY=VALUE as "
          "pbpr-batch --set (repeatable; given, it replaces the default list: " +
              [] {
                std::string all;
                for (const std::string& k : MotionSettings::defaultMotionOverrides())
                  all += (all.empty() ? "" : " ") + k;
                return all;
              }() +
              ")")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

// The camera path options (docs/viewer.md, "Camera paths").
void addPathOptions(CLI::App& program, Options& o) {
  program
      .add_option("--camera-path", o.cameraPath,
                  "A camera path (JSON, docs/camera-paths.md) to start with; its style "
                  "replaces the starting one unless --style is given")
      ->check(app::completions(app::Complete::Files));
  program
      .add_option("--save-path", o.savePath,
                  "Write the camera path (with the style in force) to this JSON file at the "
                  "end of the run")
      ->check(app::completions(app::Complete::Files));
  program
      .add_option("--add-key", o.addKeys,
                  "After loading: place the orbit at YAW,PITCH,ZOOM (degrees, degrees, "
                  "distance factor; the F view is 0,12,1) and add the view as a key, as K "
                  "does; repeat it for more keys")
      ->type_name("YAW,PITCH,ZOOM")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app::addOption(program, "--key-spacing", o.keySpacing,
                 "Seconds between a key that is added and the one before it")
      ->check(CLI::Range(0.01, 3600.0));
  o.pathTimeOption = program.add_option(
      "--path-time", o.pathTime,
      "The view follows the camera path at this time (seconds) once the keys are added: "
      "with --save-render it is the frame pbpr-batch path renders at that time");
}

void addOptions(CLI::App& program, Options& o) {
  program
      .add_option("INPUT", o.inputs,
                  "Point files, a .conf or builtin:NAME (default: builtin:scene)")
      ->check(app::completions(app::builtinInputs(), app::Complete::Files));
  app::addOption(program, "--frames", o.frames,
                 "Scripted: after loading, draw this many frames, then exit (0: interactive)")
      ->check(CLI::NonNegativeNumber);
  program.add_option("--screenshot", o.screenshot,
                     "Scripted: write the window's pixels (UI included) to this PNG");
  program.add_option("--save-style", o.saveStyle,
                     "Scripted: save the style (with camera and size) as JSON");
  program.add_option("--save-render", o.saveRender,
                     "Scripted: write the rendered view without the UI to this PNG");
  o.styleOption = app::addOption(program, "--style", o.styleName,
                                 "A built-in style or a JSON preset to start with")
                      ->check(app::completions(builtinStyleNames(), app::Complete::Files));
  program
      .add_option("--strokes", o.strokes,
                  "Stroke placement to start with (the style key painterly.placement): anchored "
                  "or pixels")
      ->check(CLI::IsMember(strokePlacementNames()))
      ->check(app::completions(strokePlacementNames()));
  program
      .add_option("--palette-from", o.paletteFrom,
                  "Pull the strokes' colours toward the main colours of this image (a painting, "
                  "or a built-in exemplar): the style key painterly.palette.image, with the "
                  "strength pbpr-batch gives it unless the style sets one")
      ->check(app::completions(builtinPaletteNames(), app::Complete::Files));
  program.add_option("--memory-limit", o.memoryLimit,
                     "A streamed COPC file's memory (one .copc.laz input: its nodes are read as "
                     "the view needs them): e.g. 2G or 512M (default: half the memory available)");
  app::addOption(program, "--up-axis", o.upAxis,
                 "The world axis up on screen, the orbit's axis: auto (the data's: a Gaussian "
                 "splat capture's is found from its surfaces, else +y), +x, -x, +y, -y, +z or -z")
      ->check(CLI::IsMember(upAxisNames()))
      ->check(app::completions(upAxisNames()));
  app::addOption(program, "--width", o.width, "Window width")->check(CLI::Range(64, 16384));
  app::addOption(program, "--height", o.height, "Window height")->check(CLI::Range(64, 16384));
  addPathOptions(program, o);
  addMotionOptions(program, o);
  program.footer(
      "Exit codes: 0 success, 1 runtime error (no display, a scripted load that failed), 2 usage "
      "error.");
}

// The man page's text beyond the option tables.
app::Manual viewerManual() {
  app::Manual m;
  m.description = {
      "pbpr-viewer shows a point cloud in a window (GLFW and Dear ImGui) as libpbpr renders it, "
      "pass one (E-IBPR) and the painterly strokes over it, with panels for every setting of "
      "both passes, the style presets and the views (colour, normals, depth, the G-buffer's "
      "AOVs). A style tuned here is saved as the JSON preset pbpr-batch --style reads.",
      "Mouse: left drag orbits, right or middle drag pans, the wheel zooms. Keys: F frames the "
      "cloud, 1, 3 and 7 the front, side and top views, T turns a turntable preview, P writes a "
      "screenshot (pbpr-screenshot-N.png), Escape quits. Files can be dropped on the window.",
      "The Path window records a camera path: K (or its button) adds the view as a key, the "
      "list selects a key and jumps to it, moves, deletes and re-times it; Play, the space bar "
      "and the time slider play and scrub the path in the window; the path is drawn over the "
      "view; Save path writes the JSON file pbpr-batch path renders (docs/camera-paths.md). "
      "--camera-path loads one at the start, --save-path writes it at the end.",
      "With --frames N it runs scripted: it loads, adds the --add-key keys, follows the path to "
      "--path-time, draws N frames, writes --screenshot, --save-render, --save-style and "
      "--save-path, and exits; under xvfb-run it needs no display.",
      "While the camera moves (a drag, the wheel, a path playing, the turntable) the view is "
      "rendered at --motion-scale of its size with the --motion-set keys and scaled up; 0.15 s "
      "after it stops the full frame follows, the frame pbpr-batch renders. --no-motion draws "
      "every frame in full. --benchmark-motion N orbits N frames as a drag does, waits for the "
      "full frame and prints three lines: the moving frames' mean and 95th percentile times and "
      "frames a second, the time from the last move to the full frame, and the sizes and "
      "settings.",
      "It needs a display (X11 or Wayland): without one it says so and exits 1."};
  m.environment = {{"DISPLAY", "The X display the window opens on (or WAYLAND_DISPLAY)."},
                   {app::kGlChecksVariable.first, app::kGlChecksVariable.second}};
  m.examples = {
      {"pbpr-viewer", "The built-in scene, in the default style."},
      {"pbpr-viewer scan.ply --style impasto", "A file, starting from the impasto style."},
      {"xvfb-run -a pbpr-viewer builtin:sphere --frames 2 --screenshot shot.png",
       "Two frames without a display, and a screenshot."},
      {"xvfb-run -a pbpr-viewer --add-key 0,12,1 --add-key 60,20,0.7 --add-key 120,30,0.5 "
       "--frames 1 --save-path path.json",
       "Records a path of three keys a second apart, without a display."}};
  m.seeAlso = {"pbpr-batch(1)", "xvfb-run(1)"};
  return m;
}

// Files dropped on the window, from GLFW's callback to the loop.
std::vector<std::string> gDropped;
std::mutex gDroppedMutex;

void onDrop(GLFWwindow*, int count, const char** paths) {
  std::lock_guard<std::mutex> lock(gDroppedMutex);
  gDropped.assign(paths, paths + count);
}

void loadDropped(App& app) {
  std::lock_guard<std::mutex> lock(gDroppedMutex);
  if (!gDropped.empty() && !app.loader.busy()) {
    startLoad(app, gDropped);
    app.pathField = gDropped.front();
    gDropped.clear();
  }
}

// Escape quits; F, 1, 3, 7 place the orbit (and leave the path's view); T
// turns the turntable preview; K adds the view as a key, space plays or
// pauses the path.
void handleKeys(App& app, const Renderer& renderer, GLFWwindow* window, float aspect) {
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
    glfwSetWindowShouldClose(window, GLFW_TRUE);
  static const std::pair<int, Orbit> places[] = {{'F', Orbit{}},
                                                 {'1', Orbit{0.0f, 0.0f, 1.0f, {}}},
                                                 {'3', Orbit{90.0f, 0.0f, 1.0f, {}}},
                                                 {'7', Orbit{0.0f, 89.0f, 1.0f, {}}}};
  bool placed = false;
  for (const auto& [key, orbit] : places) {
    if (!ImGui::IsKeyPressed(key)) continue;
    app.orbit = orbit;
    placed = true;
  }
  const bool turning = ImGui::IsKeyPressed('T');
  if (turning) app.turntable = !app.turntable;
  if (placed || (turning && app.turntable)) {
    app.path.view.reset();
    app.path.playing = false;
  }
  if (ImGui::IsKeyPressed('K') && app.hasCloud) addViewAsKey(app, renderer, aspect);
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space)) && !app.path.path.keys.empty()) {
    try {
      app.path.playing = !app.path.playing;
      showPathAt(app.path, app.path.playhead);
    } catch (const std::exception& e) {
      app.path.message = e.what();
      app.path.playing = false;
    }
  }
}

// The window's framebuffer and the view in it, right of the panel.
struct Layout {
  int fbw = 0;
  int fbh = 0;
  int x0 = 0;  ///< the view's left edge
  float viewAspect() const { return float(std::max(fbw - x0, 1)) / float(std::max(fbh, 1)); }
  /// The view in ImGui's coordinates.
  ViewRect viewRect() const {
    const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    return ViewRect{float(x0) / scale.x, 0.0f, float(fbw) / scale.x, float(fbh) / scale.y};
  }
};

// What a render depends on besides the camera (MotionPolicy's scene key):
// the style with the view's size, the view, the cloud, whether the path is
// followed (its frames' post steps and first key), a streamed cloud's nodes.
std::string sceneKey(const App& app) {
  return toJson(app.style) + "|" + std::to_string(static_cast<int>(app.view)) + "|" +
         std::to_string(app.sceneRevision) + "|" + (app.path.view ? "path " : "orbit ") +
         std::to_string(app.path.revision) + "|" + streamingStatus(app);
}

double steadySeconds() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// Renders a moving or the full frame into the display texture (a moving
// one, smaller, scaled up to the view's size); keeps the full one in
// app.lastFull.
void renderFrame(App& app, Renderer& renderer, DisplayTexture& display, const Camera& camera) {
  const bool moving = app.lastKind == FrameKind::Moving;
  const auto t0 = Clock::now();
  cv::Mat shown;
  try {
    app.style.eibpr.validate();
    app.style.painterly.validate();
    const Style style = moving ? movingStyle(app.style, app.motion) : app.style;
    shown = renderView(app, renderer, camera, style, !moving);
    if (moving && !shown.empty())
      cv::resize(shown, shown, cv::Size(app.style.eibpr.width, app.style.eibpr.height), 0, 0,
                 cv::INTER_LINEAR);
    app.status.clear();
  } catch (const std::exception& e) {
    app.status = e.what();
  }
  app.frameMs = msSince(t0);
  app.displayValid = !shown.empty();
  app.lastFull = moving ? cv::Mat() : shown;
  app.shownKind = app.lastKind;
  if (!shown.empty()) display.upload(shown);
}

// Draws the chosen view at the view's size behind the UI: a moving frame,
// the full one, or the one shown kept (MotionPolicy); returns the last full
// frame (empty without a cloud, while moving, or when the settings are
// refused: the status window says why).
cv::Mat drawView(App& app, Renderer& renderer, DisplayTexture& display, const Layout& l,
                 bool everyFrame) {
  app.style.eibpr.width = std::max(l.fbw - l.x0, 1);
  app.style.eibpr.height = std::max(l.fbh, 1);
  if (!app.hasCloud) return {};
  const Camera camera = viewCamera(app, renderer, l.viewAspect());
  app.lastKind = app.policy.next(steadySeconds(), cameraKey(camera), sceneKey(app));
  if (everyFrame && app.lastKind == FrameKind::Kept) app.lastKind = FrameKind::Full;
  if (app.lastKind != FrameKind::Kept) renderFrame(app, renderer, display, camera);
  if (app.displayValid) {
    const ViewRect r = l.viewRect();
    ImGui::GetBackgroundDrawList()->AddImage(
        reinterpret_cast<ImTextureID>(platform::textureName(display)), ImVec2(r.x0, r.y0),
        ImVec2(r.x1, r.y1));
  }
  return app.lastFull;
}

// The scripted run's outputs, after its last frame.
void writeScriptedOutputs(const Options& o, const App& app, const Renderer& renderer,
                          Context& context, const Layout& l, const cv::Mat& shown,
                          int drawnAfterLoad) {
  if (!o.screenshot.empty()) writeImage(o.screenshot, readWindowPixels(context, l.fbw, l.fbh));
  if (!o.saveRender.empty() && !shown.empty()) writeImage(o.saveRender, shown);
  if (!o.saveStyle.empty()) {
    Style s = app.style;
    s.camera = viewCamera(app, renderer, l.viewAspect());
    s.hasSize = true;
    std::ofstream(o.saveStyle) << toJson(s);
  }
  if (!o.savePath.empty()) {
    savePathFile(app, o.savePath);
    std::cerr << "pbpr-viewer: wrote " << o.savePath << " (" << app.path.path.keys.size()
              << " keys, " << app.path.path.duration() << " s)\n";
  }
  // What the status window says of the last frame (a refused setting or
  // cloud), so that a scripted run reports it too.
  if (!app.status.empty()) std::cerr << "pbpr-viewer: " << app.status << "\n";
  std::cerr << "pbpr-viewer: " << drawnAfterLoad << " frames, last " << app.frameMs << " ms ("
            << l.fbw << " x " << l.fbh << ", " << app.points << " points)\n";
  const std::string streaming = streamingStatus(app);
  if (!streaming.empty()) std::cerr << "pbpr-viewer: " << streaming << "\n";
}

std::unique_ptr<Context> openWindow(const Options& o, bool scripted) {
  ContextOptions options;
  options.backend = Backend::Glfw;
  options.windowWidth = o.width;
  options.windowHeight = o.height;
  options.windowTitle = std::string("pbpr-viewer ") + kVersionString;
  auto context = createContext(options);
  GLFWwindow* window = platform::window(*context);
  std::cerr << "pbpr-viewer: " << context->info().renderer << ", OpenGL " << context->info().version
            << "\n";
  glfwSwapInterval(scripted ? 0 : 1);
  glfwSetDropCallback(window, &onDrop);
  return context;
}

void startImGui(GLFWwindow* window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

void stopImGui() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

// One frame of the window: the view, the panels, the UI drawn over them, a
// screenshot on 'P'. Returns the view's image (what --save-render writes).
cv::Mat drawWindow(App& app, Renderer& renderer, DisplayTexture& display, Context& context,
                   const Layout& layout) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  orbitWithMouse(app, renderer, layout.viewAspect());
  handleKeys(app, renderer, platform::window(context), layout.viewAspect());
  if (app.turntable && !app.path.view) app.orbit.yaw += 2.0f;
  try {
    advancePlayhead(app.path, ImGui::GetIO().DeltaTime);
  } catch (const std::exception& e) {
    app.path.message = e.what();
    app.path.playing = false;
  }

  const cv::Mat shown = drawView(app, renderer, display, layout, app.everyFrame);
  drawPathOverlay(app, renderer, layout.viewRect());
  panels(app, renderer);
  pathPanel(app, renderer, layout.viewRect());
  if (!app.status.empty()) {
    ImGui::Begin("status");
    ImGui::TextWrapped("%s", app.status.c_str());
    ImGui::End();
  }
  ImGui::Render();
  platform::clearDefaultFramebuffer(context, 0.16f, 0.17f, 0.20f);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  if (!ImGui::GetIO().WantCaptureKeyboard && ImGui::IsKeyPressed('P')) {
    const std::string name = "pbpr-screenshot-" + std::to_string(app.screenshots++) + ".png";
    writeImage(name, readWindowPixels(context, layout.fbw, layout.fbh));
    std::cerr << "pbpr-viewer: wrote " << name << "\n";
  }
  return shown;
}

// --add-key YAW,PITCH,ZOOM as orbits; a malformed one is a usage error.
std::vector<Orbit> keyOrbits(const std::vector<std::string>& texts) {
  std::vector<Orbit> orbits;
  for (const std::string& text : texts) {
    std::istringstream in(text);
    Orbit orbit;
    char comma1 = 0, comma2 = 0;
    in >> orbit.yaw >> comma1 >> orbit.pitch >> comma2 >> orbit.zoom;
    const bool read = in && comma1 == ',' && comma2 == ',' && (in >> std::ws).eof();
    if (!read || !std::isfinite(orbit.yaw) || !(std::abs(orbit.pitch) <= 89.0f) ||
        !(orbit.zoom >= 0.05f && orbit.zoom <= 20.0f)) {
      throw UsageError(
          "--add-key expects YAW,PITCH,ZOOM (degrees, -89 to 89 degrees, 0.05 to 20), "
          "got '" +
          text + "'");
    }
    orbits.push_back(orbit);
  }
  return orbits;
}

// The path options checked before the window opens: the path file read
// (its style taken unless --style), and --path-time within the path that
// the keys will make.
void startPath(App& app, const Options& o, std::size_t addedKeys) {
  app.path.keySpacing = o.keySpacing;
  if (!o.cameraPath.empty()) loadPathFile(app, o.cameraPath, o.styleOption->count() > 0);
  if (o.pathTimeOption->count() == 0) return;
  const std::vector<CameraKey>& keys = app.path.path.keys;
  if (keys.empty() && addedKeys == 0)
    throw UsageError("--path-time needs a path: --camera-path or --add-key");
  const double first = keys.empty() ? 0.0 : keys.front().time;
  const double last = (keys.empty() ? -o.keySpacing : keys.back().time) +
                      o.keySpacing * static_cast<double>(addedKeys);
  if (!(o.pathTime >= first && o.pathTime <= last)) {
    std::ostringstream m;
    m << "--path-time " << o.pathTime << " is outside the path (" << first << " to " << last
      << " s)";
    throw UsageError(m.str());
  }
}

// Once the cloud is loaded: each --add-key's orbit added as a key, then the
// view at --path-time.
void runPathScript(App& app, const Renderer& renderer, const Options& o,
                   const std::vector<Orbit>& orbits, float aspect) {
  for (const Orbit& orbit : orbits) {
    app.orbit = orbit;
    app.path.view.reset();
    addViewAsKey(app, renderer, aspect);
  }
  if (o.pathTimeOption->count() > 0) showPathAt(app.path, o.pathTime);
}

// The starting state from the options (style, path, motion, inputs); a
// bad value is a usage error.
void configure(App& app, const Options& o, std::size_t addedKeys) {
  if (o.benchmarkOption->count() > 0 && o.benchmarkMotion < 1)
    throw UsageError("--benchmark-motion N needs N >= 1 frames of orbit, got " +
                     std::to_string(o.benchmarkMotion));
  app.style = loadStyle(o.styleName);
  startPath(app, o, addedKeys);
  if (!o.strokes.empty()) app.style.painterly.placement = parseStrokePlacement(o.strokes);
  if (!o.paletteFrom.empty()) {
    app.style.painterly.palette.image = o.paletteFrom;
    if (!app.style.painterly.palette.active())
      app.style.painterly.palette.strength = kPaletteFromStrength;
    resolvePalette(app.style.painterly.palette);  // a bad image fails here, naming it
  }
  if (!o.inputs.empty()) app.inputs = o.inputs;
  app.pathField = app.inputs.front();
  if (!o.memoryLimit.empty()) app.memoryLimit = parseMemorySize(o.memoryLimit, "--memory-limit");
  app.upAxis = parseUpAxis(o.upAxis);
  app.motion.enabled = !o.noMotion;
  app.motion.scale = o.motionScale;
  if (!o.motionSet.empty()) app.motion.overrides = o.motionSet;
  app.motion.validate();
  // --frames draws each frame in full: its frames are the ones asked for.
  app.everyFrame = o.frames > 0;
  app.policy = MotionPolicy(app.motion.enabled && !app.everyFrame, app.motion.settleSeconds);
}

// --benchmark-motion's third line: the sizes and the moving frames' settings.
std::string benchmarkSettingsLine(const App& app, const Layout& l) {
  std::ostringstream line;
  line << "frame: view " << app.style.eibpr.width << " x " << app.style.eibpr.height << " (window "
       << l.fbw << " x " << l.fbh << "), ";
  if (app.motion.enabled) {
    const Style moving = movingStyle(app.style, app.motion);
    line << "moving " << moving.eibpr.width << " x " << moving.eibpr.height << " (scale "
         << app.motion.scale;
    for (const std::string& key : app.motion.overrides) line << ", " << key;
    line << ")";
  } else {
    line << "moving frames in full (--no-motion)";
  }
  line << ", " << app.points << " points";
  return line.str();
}

// Where a scripted run stands after a frame (--frames, --benchmark-motion).
struct Script {
  int drawnAfterLoad = 0;
  bool failed = false;
  bool ran = false;  ///< the path script ran (once loaded)
  bool benchmarkDone = false;
  std::string failure;
  std::unique_ptr<MotionBenchmark> benchmark;
};

// After a scripted frame: true when it was the last (its outputs written).
bool lastScriptedFrame(const Options& o, App& app, const Renderer& renderer, Context& context,
                       const Layout& l, const cv::Mat& shown, Script& script) {
  if (!app.hasCloud || app.loader.busy()) return false;
  ++script.drawnAfterLoad;
  if (script.benchmark ? !script.benchmarkDone : script.drawnAfterLoad < o.frames) return false;
  writeScriptedOutputs(o, app, renderer, context, l, shown, script.drawnAfterLoad);
  if (script.benchmark) {
    std::cerr << "pbpr-viewer: " << script.benchmark->renderLine() << "\n";
    std::cout << script.benchmark->movingLine() << "\n"
              << script.benchmark->fullFrameLine() << "\n"
              << benchmarkSettingsLine(app, l) << std::endl;
  }
  return true;
}

// One turn of the loop before the frame: dropped files, finished loads, the
// path script once loaded, the benchmark's orbit.
void beforeFrame(const Options& o, App& app, Renderer& renderer, const std::vector<Orbit>& orbits,
                 const Layout& layout, Script& script, bool scripted) {
  loadDropped(app);
  // A finished load replaces the scene; a failed one keeps it and says why.
  if (!takeFinishedLoads(app, renderer) && scripted) {
    script.failed = true;
    script.failure = "loading failed: " + app.loadError;
  }
  if (!script.ran && app.hasCloud && !app.loader.busy()) {
    script.ran = true;
    try {
      runPathScript(app, renderer, o, orbits, layout.viewAspect());
    } catch (const std::exception& e) {
      script.failed = true;
      script.failure = std::string("camera path: ") + e.what();
    }
  }
  if (script.benchmark && script.ran) app.orbit.yaw -= script.benchmark->step();
}

int run(const Options& o) {
  const bool scripted = o.frames > 0 || o.benchmarkOption->count() > 0;
  App app;
  const std::vector<Orbit> orbits = keyOrbits(o.addKeys);
  configure(app, o, orbits.size());
  auto context = openWindow(o, scripted);
  GLFWwindow* window = platform::window(*context);
  startImGui(window);
  Renderer renderer(*context);
  DisplayTexture display(*context);
  startLoad(app, app.inputs);
  Script script;
  if (o.benchmarkOption->count() > 0)
    script.benchmark = std::make_unique<MotionBenchmark>(o.benchmarkMotion);

  while (!glfwWindowShouldClose(window)) {
    // Waits for input while the shown frame is kept and nothing is pending.
    const bool idle = !scripted && app.lastKind == FrameKind::Kept && !app.policy.refining() &&
                      !app.loader.busy() && !app.streamed;
    idle ? glfwWaitEventsTimeout(0.05) : glfwPollEvents();
    Layout layout;
    glfwGetFramebufferSize(window, &layout.fbw, &layout.fbh);
    layout.x0 = std::min(390, layout.fbw / 2);
    beforeFrame(o, app, renderer, orbits, layout, script, scripted);
    if (script.failed) break;
    const cv::Mat shown = drawWindow(app, renderer, display, *context, layout);
    if (scripted && lastScriptedFrame(o, app, renderer, *context, layout, shown, script)) break;
    glfwSwapBuffers(window);
    if (script.benchmark && script.ran && app.hasCloud && !app.loader.busy())
      script.benchmarkDone = script.benchmark->frameDone(app.lastKind, steadySeconds(),
                                                         app.policy.lastMove(), app.frameMs);
  }
  stopImGui();
  if (script.failed) {
    std::cerr << "pbpr-viewer: " << script.failure << "\n";
    return app::kExitRuntime;
  }
  if (!scripted && !o.savePath.empty()) {
    savePathFile(app, o.savePath);
    std::cerr << "pbpr-viewer: wrote " << o.savePath << "\n";
  }
  return app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App program{"pbpr-viewer: interactive point-based painterly rendering (libpbpr)",
                   "pbpr-viewer"};
  pbpr::app::addVersionFlag(program);
  Options options;
  addOptions(program, options);
  return pbpr::app::runMain(
      program, argc, argv, [&] { return run(options); }, viewerManual());
}
