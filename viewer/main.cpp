// pbpr-viewer: live tuning of libpbpr's two passes, in a GLFW window with
// Dear ImGui panels.
//
//   pbpr-viewer [INPUT...] [--width W] [--height H]
//               [--frames N --screenshot FILE.png [--save-style FILE.json] [--save-render
//               FILE.png]]
//
// Mouse: left drag orbits, right or middle drag pans, the wheel zooms.
// Keys: F frames the cloud, 1 / 3 / 7 front / side / top view, T turntable
// preview, P screenshot (pbpr-screenshot-N.png), Escape quits. Files can be
// dropped on the window. Loading and denoising run off the render thread.

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <pbpr/brush.h>
#include <pbpr/context.h>
#include <pbpr/display.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>
#include <pbpr/version.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <glm/gtc/constants.hpp>
#include <iostream>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

enum class View { Painting, PassOne, Normals, Depth, E1Field, Counts, StrokesAlone, Buffer };
const char* kViewNames[] = {"painting",      "pass one (shaded)", "normals",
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
  pbpr::PreparedCloud cloud;
  std::size_t points = 0;  ///< of the whole cloud (a first level holds fewer)
  std::size_t scans = 0;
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

// Clouds above this many points show a first level of about this size
// while the rest is prepared.
constexpr std::size_t kFirstLevelPoints = 1000000;

struct App {
  pbpr::Style style;
  View view = View::Painting;
  bool turntable = false;
  Orbit orbit;
  Loader loader;
  std::string loadError;
  std::string styleError;
  std::string status;
  std::vector<std::string> inputs{"builtin:scene"};
  std::string pathField = "builtin:scene";
  std::string stylePath = "style.json";
  std::string denoise = "none";
  bool hasCloud = false;
  std::size_t points = 0;
  std::size_t scans = 0;
  double samplingInterval = 0.0;
  pbpr::FrameStats stats;
  double frameMs = 0.0;
  int screenshots = 0;
};

void startLoad(App& app, const std::vector<std::string>& inputs) {
  if (app.loader.busy()) return;
  app.loader.inputs = inputs;
  app.loader.started = Clock::now();
  const std::string denoise = app.denoise;
  auto first = std::make_shared<std::promise<Loaded>>();
  app.loader.firstLevel = first->get_future();
  app.loader.showingFirstLevel = false;
  app.loader.job = std::async(std::launch::async, [inputs, denoise, first] {
    pbpr::LoadOptions options;
    options.denoise = pbpr::DenoiseOptions::parse(denoise);
    pbpr::PointCloud cloud = pbpr::loadInputs(inputs, options);
    const std::size_t points = cloud.size();
    const std::size_t scans = cloud.scanCount();
    if (points > 2 * kFirstLevelPoints) {
      // Every k-th point: an even subsample whose spacing is sqrt(k) times
      // the cloud's, on screen in a fraction of the time the whole takes.
      const std::size_t k = points / kFirstLevelPoints;
      pbpr::PointCloud coarse;
      coarse.name = cloud.name;
      coarse.origin = cloud.origin;
      coarse.samplingInterval = cloud.samplingInterval * std::sqrt(static_cast<double>(k));
      for (std::size_t i = 0; i < points; i += k) {
        coarse.positions.push_back(cloud.positions[i]);
        if (cloud.hasColor()) coarse.colors.push_back(cloud.colors[i]);
      }
      try {
        first->set_value(Loaded{pbpr::PreparedCloud(std::move(coarse)), points, scans});
      } catch (...) {
        first->set_exception(std::current_exception());
      }
    }
    return Loaded{pbpr::PreparedCloud(std::move(cloud)), points, scans};
  });
}

pbpr::Camera cameraFor(const App& app, const pbpr::Renderer& renderer, float aspect) {
  const pbpr::BoundingSphere& b = renderer.boundingSphere();
  const float yaw = glm::radians(app.orbit.yaw);
  const float pitch = glm::radians(app.orbit.pitch);
  const glm::vec3 fromCentre(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                             std::cos(yaw) * std::cos(pitch));
  pbpr::Camera c =
      pbpr::Camera::framing(b.centre + app.orbit.pan, b.radius, aspect, 40.0f, -fromCentre);
  c.eye = c.target + (c.eye - c.target) * app.orbit.zoom;
  c.nearPlane = c.farPlane = 0.0f;
  return c;
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

template <typename E, std::size_t N>
bool combo(const char* label, E& value, const E (&values)[N], const char* help) {
  int current = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (values[i] == value) current = static_cast<int>(i);
  std::string names;
  for (std::size_t i = 0; i < N; ++i) names += std::string(pbpr::toString(values[i])) + '\0';
  const bool changed = ImGui::Combo(label, &current, names.c_str());
  tooltip(help);
  if (changed) value = values[current];
  return changed;
}

void panels(App& app, pbpr::Renderer& renderer) {
  pbpr::EibprSettings& e = app.style.eibpr;
  pbpr::PainterlySettings& p = app.style.painterly;
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(370, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("libpbpr");
  if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("input", &app.pathField);
    tooltip(
        "A point file (.ply .pcd .obj .xyz), a Stanford .conf or builtin:scene / builtin:sphere; "
        "or drop files on the window");
    ImGui::SameLine();
    if (ImGui::Button("Load") && !app.loader.busy()) startLoad(app, {app.pathField});
    ImGui::InputText("denoise", &app.denoise);
    tooltip("none, light, strong or sor,ror,voxel,mls: applied on the next load");
    if (app.loader.busy()) {
      ImGui::Text(app.loader.showingFirstLevel ? "refining %s ... %.1f s (a first level shown)"
                                               : "loading %s ... %.1f s",
                  app.loader.inputs.front().c_str(), msSince(app.loader.started) / 1000.0);
    } else if (!app.loadError.empty()) {
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", app.loadError.c_str());
    }
    ImGui::Text("%zu points, %zu scans, sampling interval %.4g", app.points, app.scans,
                app.samplingInterval);
  }
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    int v = static_cast<int>(app.view);
    if (ImGui::Combo("show", &v, kViewNames, IM_ARRAYSIZE(kViewNames)))
      app.view = static_cast<View>(v);
    tooltip(
        "What the window shows: the painting, pass one, its AOVs, the strokes without pass one, "
        "the reduced buffer");
    ImGui::Checkbox("turntable preview (T)", &app.turntable);
    ImGui::Text("F frame all, 1/3/7 views, P screenshot");
  }
  if (ImGui::CollapsingHeader("Pass one (E-IBPR)", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SliderFloat("s (buffer ratio)", &e.bufferRatio, 0.0f, 8.0f, "%.2f");
    tooltip(
        "Screen / buffer size; 0: automatic (a buffer pixel spans auto-samples sampling "
        "intervals)");
    ImGui::SliderFloat("auto samples", &e.autoSamples, 0.5f, 8.0f, "%.2f");
    tooltip("Sampling intervals per buffer pixel when s is automatic");
    ImGui::SliderFloat("gamma factor", &e.gammaFactor, 0.5f, 12.0f, "%.2f");
    tooltip("Depth threshold gamma in sampling intervals (the paper: 1 to 3)");
    ImGui::SliderInt("k", &e.neighbourhood, 1, 7);
    if (e.neighbourhood % 2 == 0) e.neighbourhood += 1;
    tooltip("PCA neighbourhood k x k (odd); 1 is the paper's cluster");
    ImGui::SliderFloat("tau", &e.edgeTau, 0.0f, 1.0f, "%.2f");
    tooltip("Edges, where |n.v| < tau, get splats behind the mesh");
    ImGui::SliderFloat("splat scale", &e.splatScale, 0.25f, 3.0f, "%.2f");
    const pbpr::NormalMode normals[] = {pbpr::NormalMode::Pca, pbpr::NormalMode::Average};
    combo("normals", e.normals, normals, "pca (the paper) or average (older IBPR estimate)");
    const pbpr::SurfaceMode surfaces[] = {pbpr::SurfaceMode::Hybrid, pbpr::SurfaceMode::Mesh,
                                          pbpr::SurfaceMode::Splats};
    combo("surface", e.surface, surfaces,
          "hybrid (mesh + edge splats), mesh alone, splats of every point (baseline)");
    const pbpr::PointPath paths[] = {pbpr::PointPath::Auto, pbpr::PointPath::Raster,
                                     pbpr::PointPath::Compute};
    combo("point path", e.pointPath, paths, "raster (GL 3.3 points) or compute (GL 4.3 atomics)");
    ImGui::SliderFloat("LOD points/pixel", &e.lodPointsPerPixel, 0.0f, 64.0f, "%.1f");
    tooltip(
        "Level of detail: points a buffer pixel gets where the cloud is denser (0: every "
        "point of the chunks in view)");
    {
      int budget = static_cast<int>(std::clamp<std::int64_t>(e.pointBudget, -1, 1 << 30));
      if (ImGui::InputInt("point budget", &budget, 100000, 1000000))
        e.pointBudget = std::max(-1, budget);
      tooltip(
          "At most this many points a frame (-1: automatic, from the buffer size; 0: no "
          "limit)");
    }
    ImGui::SliderFloat("ambient", &e.ambient, 0.0f, 1.0f);
    ImGui::SliderFloat("diffuse", &e.diffuse, 0.0f, 1.5f);
    ImGui::SliderFloat("specular", &e.specular, 0.0f, 1.0f);
    ImGui::SliderFloat("shininess", &e.shininess, 1.0f, 128.0f);
    ImGui::ColorEdit3("background", &e.background.r);
    ImGui::ColorEdit3("material", &e.materialColor.r);
    tooltip("Colour of clouds without scan colour");
  }
  if (ImGui::CollapsingHeader("Strokes", ImGuiTreeNodeFlags_DefaultOpen)) {
    const pbpr::StrokePlacement placements[] = {pbpr::StrokePlacement::Anchored,
                                                pbpr::StrokePlacement::Pixels};
    combo("placement", p.placement, placements,
          "anchored to the points (hold still) or one per buffer cell (the paper; swims)");
    static std::vector<std::string> brushes = pbpr::builtinBrushNames();
    if (ImGui::BeginCombo("brush", p.brush.c_str())) {
      for (const std::string& b : brushes)
        if (ImGui::Selectable(b.c_str(), b == p.brush)) p.brush = b;
      ImGui::EndCombo();
    }
    tooltip("A built-in brush; a PNG brush can be set in a style file (painterly.brush)");
    ImGui::SliderInt("layers", &p.layers, 1, 3);
    tooltip("Coarse to fine; each finer layer halves the size and goes where detail is high");
    ImGui::SliderFloat("size", &p.strokeSize, 2.0f, 60.0f, "%.1f");
    const pbpr::SizeUnit units[] = {pbpr::SizeUnit::Pixels, pbpr::SizeUnit::Samples,
                                    pbpr::SizeUnit::World};
    combo("size unit", p.sizeUnit, units, "pixels, sampling intervals or world units");
    ImGui::SliderFloat("aspect", &p.aspect, 0.5f, 8.0f);
    tooltip("Length / width, along the principal direction e1");
    ImGui::Checkbox("anisotropic", &p.anisotropic);
    tooltip("Stretch strokes by the eigenvalue ratio (the paper's future work)");
    ImGui::SliderFloat("spacing", &p.spacing, 0.1f, 2.0f);
    tooltip("Stroke spacing on screen, as a fraction of the stroke width (density)");
    ImGui::SliderFloat("opacity", &p.opacity, 0.05f, 1.0f);
    ImGui::SliderFloat("size jitter", &p.sizeJitter, 0.0f, 1.0f);
    ImGui::SliderFloat("angle jitter", &p.angleJitter, 0.0f, 90.0f, "%.0f deg");
    ImGui::SliderFloat("hue jitter", &p.hueJitter, 0.0f, 0.2f);
    ImGui::SliderFloat("saturation jitter", &p.saturationJitter, 0.0f, 0.5f);
    ImGui::SliderFloat("value jitter", &p.valueJitter, 0.0f, 0.5f);
    ImGui::SliderFloat("detail threshold", &p.detailThreshold, 0.0f, 1.0f);
    tooltip("Finer layers go where pass one's detail is above this");
    ImGui::Checkbox("over pass one", &p.overPassOne);
    ImGui::ColorEdit3("canvas", &p.canvas.r);
    int seed = static_cast<int>(p.seed);
    if (ImGui::InputInt("seed", &seed)) p.seed = static_cast<std::uint32_t>(std::max(seed, 0));
  }
  if (ImGui::CollapsingHeader("Post")) {
    ImGui::Checkbox("canvas grain", &p.post.canvasGrain);
    ImGui::SliderFloat("grain strength", &p.post.grainStrength, 0.0f, 1.0f);
    ImGui::SliderFloat("grain scale", &p.post.grainScale, 0.25f, 8.0f);
    ImGui::Checkbox("edge darkening", &p.post.edgeDarkening);
    ImGui::SliderFloat("edge strength", &p.post.edgeStrength, 0.0f, 1.0f);
    ImGui::SliderInt("quantize levels", &p.post.quantizeLevels, 0, 32);
    if (p.post.quantizeLevels == 1) p.post.quantizeLevels = 2;
    ImGui::SliderFloat("saturation", &p.post.saturation, 0.0f, 2.5f);
  }
  if (ImGui::CollapsingHeader("Style file")) {
    static int builtin = 0;
    static std::vector<std::string> styles = pbpr::builtinStyleNames();
    std::string names;
    for (const std::string& s : styles) names += s + '\0';
    if (ImGui::Combo("built-in", &builtin, names.c_str())) {
      app.style = pbpr::loadStyle(styles[static_cast<std::size_t>(builtin)]);
    }
    ImGui::InputText("file", &app.stylePath);
    if (ImGui::Button("Save")) {
      try {
        pbpr::Style s = app.style;
        s.camera = cameraFor(app, renderer, float(e.width) / float(e.height));
        s.hasSize = true;
        std::ofstream(app.stylePath) << pbpr::toJson(s);
        app.styleError = "saved " + app.stylePath;
      } catch (const std::exception& ex) {
        app.styleError = ex.what();
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Load style")) {
      try {
        pbpr::Style s = pbpr::loadStyle(app.stylePath);
        s.eibpr.width = e.width;
        s.eibpr.height = e.height;
        app.style = s;
        app.styleError = "loaded " + app.stylePath;
      } catch (const std::exception& ex) {
        app.styleError = ex.what();
      }
    }
    if (!app.styleError.empty()) ImGui::TextWrapped("%s", app.styleError.c_str());
  }
  ImGui::End();

  // The timing overlay.
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 320, 10), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin(
      "timing", nullptr,
      ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  ImGui::Text("%.1f ms a frame (%.1f fps)", app.frameMs,
              app.frameMs > 0 ? 1000.0 / app.frameMs : 0.0);
  ImGui::Text("%s path, %d point draws, s %.2f",
              std::string(pbpr::toString(app.stats.pointPath)).c_str(), app.stats.pointDraws,
              app.stats.bufferRatio);
  ImGui::Text("buffer %d x %d, gamma %.3g", app.stats.bufferWidth, app.stats.bufferHeight,
              app.stats.gamma);
  ImGui::Text("LOD: %.2f M of %.2f M points in view", app.stats.pointsSelected / 1e6,
              app.stats.pointsInView / 1e6);
  ImGui::Text("GPU memory %.0f MiB", app.stats.gpuBytes / 1048576.0);
  for (const auto& [pass, ms] : app.stats.passMs) ImGui::Text("  %-13s %6.1f ms", pass.c_str(), ms);
  ImGui::End();
}

// What the window shows, as a BGR image of the frame's size.
cv::Mat renderView(App& app, pbpr::Renderer& renderer, const pbpr::Camera& camera) {
  pbpr::EibprSettings e = app.style.eibpr;
  e.profile = true;
  pbpr::PainterlySettings p = app.style.painterly;
  switch (app.view) {
    case View::Painting: {
      pbpr::Frame f = renderer.renderPainterly(camera, e, p);
      app.stats = f.stats;
      return f.color;
    }
    case View::StrokesAlone: {
      p.overPassOne = false;
      p.post = pbpr::PostSettings{};
      p.post.canvasGrain = false;
      p.post.edgeDarkening = false;
      p.post.saturation = 1.0f;
      pbpr::Frame f = renderer.renderPainterly(camera, e, p);
      app.stats = f.stats;
      return f.color;
    }
    default: break;
  }
  pbpr::Frame f = renderer.render(camera, e);
  app.stats = f.stats;
  if (app.view == View::PassOne) return f.color;
  cv::Mat out;
  if (app.view == View::Normals) {
    const cv::Mat n = renderer.readAov(pbpr::Aov::Normal);
    cv::Mat bgr;
    cv::cvtColor(n, bgr, cv::COLOR_RGB2BGR);
    bgr.convertTo(out, CV_8UC3, 127.5, 127.5);
    out.setTo(cv::Scalar::all(0), renderer.readAov(pbpr::Aov::Depth) <= 0.0f);
  } else if (app.view == View::Depth || app.view == View::Counts) {
    const cv::Mat v =
        renderer.readAov(app.view == View::Depth ? pbpr::Aov::Depth : pbpr::Aov::Count);
    double lo = 0, hi = 1;
    cv::minMaxLoc(v, &lo, &hi, nullptr, nullptr, v > 0.0f);
    cv::Mat g;
    v.convertTo(g, CV_8U, 255.0 / std::max(hi - lo, 1e-12), -lo * 255.0 / std::max(hi - lo, 1e-12));
    cv::applyColorMap(g, out, cv::COLORMAP_VIRIDIS);
    out.setTo(cv::Scalar::all(0), v <= 0.0f);
  } else if (app.view == View::E1Field) {
    out = f.color.clone();
    const cv::Mat e1 = renderer.readAov(pbpr::Aov::E1);
    const cv::Mat depth = renderer.readAov(pbpr::Aov::Depth);
    const int step = 12;
    for (int y = step / 2; y < e1.rows; y += step) {
      for (int x = step / 2; x < e1.cols; x += step) {
        if (depth.at<float>(y, x) <= 0.0f) continue;
        const cv::Vec3f d = e1.at<cv::Vec3f>(y, x);
        const cv::Point2f dir(d[0], -d[1]);  // eye x right, y up; image y down
        const float len = std::hypot(dir.x, dir.y);
        if (len < 1e-3f) continue;
        const cv::Point2f h = dir * (0.45f * step / len);
        cv::line(out, cv::Point2f(float(x), float(y)) - h, cv::Point2f(float(x), float(y)) + h,
                 cv::Scalar(40, 40, 200), 1, cv::LINE_AA);
      }
    }
  } else {  // the buffer, magnified with nearest sampling
    const std::vector<cv::Mat> buffer = renderer.readClusterBuffer();
    cv::Mat n3;
    cv::cvtColor(buffer[1], n3, cv::COLOR_RGBA2BGR);
    cv::Mat small;
    n3.convertTo(small, CV_8UC3, 127.5, 127.5);
    cv::Mat valid;
    cv::extractChannel(buffer[3], valid, 3);
    small.setTo(cv::Scalar::all(0), valid < 0.5f);
    cv::resize(small, out, f.color.size(), 0, 0, cv::INTER_NEAREST);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"pbpr-viewer: interactive point-based painterly rendering (libpbpr)", "pbpr-viewer"};
  cli.set_version_flag("--version", std::string("pbpr-viewer ") + pbpr::kVersionString +
                                        " (libpbpr " + pbpr::runtimeVersion() + ")");
  std::vector<std::string> inputs;
  int frames = 0;
  int width = 1024;
  int height = 768;
  std::string screenshot, saveStyle, saveRender, styleName = "default";
  cli.add_option("INPUT", inputs, "Point files, a .conf or builtin:NAME (default: builtin:scene)");
  cli.add_option("--frames", frames,
                 "Scripted: after loading, draw this many frames, then exit (0: interactive)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cli.add_option("--screenshot", screenshot,
                 "Scripted: write the window's pixels (UI included) to this PNG");
  cli.add_option("--save-style", saveStyle,
                 "Scripted: save the style (with camera and size) as JSON");
  cli.add_option("--save-render", saveRender,
                 "Scripted: write the rendered view without the UI to this PNG");
  cli.add_option("--style", styleName, "A built-in style or a JSON preset to start with")
      ->capture_default_str();
  cli.add_option("--width", width, "Window width")
      ->check(CLI::Range(64, 16384))
      ->capture_default_str();
  cli.add_option("--height", height, "Window height")
      ->check(CLI::Range(64, 16384))
      ->capture_default_str();
  cli.footer(
      "Exit codes: 0 success, 1 runtime error (no display, a scripted load that failed), 2 usage "
      "error.");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);
    std::cerr << "pbpr-viewer: " << e.what() << " (run 'pbpr-viewer --help' for usage)\n";
    return 2;
  }
  const bool scripted = frames > 0;

  try {
    App app;
    app.style = pbpr::loadStyle(styleName);
    if (!inputs.empty()) app.inputs = inputs;
    app.pathField = app.inputs.front();

    pbpr::ContextOptions options;
    options.backend = pbpr::Backend::Glfw;
    options.windowWidth = width;
    options.windowHeight = height;
    options.windowTitle = std::string("pbpr-viewer ") + pbpr::kVersionString;
    auto context = pbpr::createContext(options);
    GLFWwindow* window = context->window();
    std::cerr << "pbpr-viewer: " << context->info().renderer << ", OpenGL "
              << context->info().version << "\n";
    glfwSwapInterval(scripted ? 0 : 1);

    static std::vector<std::string> dropped;
    static std::mutex droppedMutex;
    glfwSetDropCallback(window, [](GLFWwindow*, int count, const char** paths) {
      std::lock_guard<std::mutex> lock(droppedMutex);
      dropped.assign(paths, paths + count);
    });

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    pbpr::Renderer renderer(*context);
    pbpr::DisplayTexture display(*context);
    startLoad(app, app.inputs);
    int drawnAfterLoad = 0;
    bool scriptedFailed = false;

    while (!glfwWindowShouldClose(window)) {
      glfwPollEvents();
      {
        std::lock_guard<std::mutex> lock(droppedMutex);
        if (!dropped.empty() && !app.loader.busy()) {
          startLoad(app, dropped);
          app.pathField = dropped.front();
          dropped.clear();
        }
      }
      // A finished load replaces the scene; a failed one keeps it and says why.
      auto ready = [](const std::future<Loaded>& f) {
        return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
      };
      auto show = [&](Loaded loaded, bool firstLevel) {
        renderer.setPointCloud(std::move(loaded.cloud));
        app.hasCloud = true;
        app.points = loaded.points;
        app.scans = loaded.scans;
        app.samplingInterval = renderer.samplingInterval();
        app.loadError.clear();
        if (!app.loader.showingFirstLevel) app.orbit = Orbit{};  // a refinement keeps the view
        app.loader.showingFirstLevel = firstLevel;
      };
      if (app.loader.busy() && ready(app.loader.firstLevel)) {
        try {
          Loaded first = app.loader.firstLevel.get();
          const std::size_t shown = first.cloud.size();
          show(std::move(first), true);
          std::cerr << "pbpr-viewer: showing a first level of " << shown << " of "
                    << app.points << " points while the rest is prepared\n";
        } catch (const std::exception&) {
          // The whole cloud's job reports the same failure.
        }
        app.loader.firstLevel = {};
      }
      if (app.loader.busy() && ready(app.loader.job)) {
        try {
          show(app.loader.job.get(), false);
        } catch (const std::exception& e) {
          app.loadError = e.what();
          app.loader.showingFirstLevel = false;
          if (scripted) scriptedFailed = true;
        }
        app.loader.job = {};
        app.loader.firstLevel = {};
      }

      int fbw = 0, fbh = 0;
      glfwGetFramebufferSize(window, &fbw, &fbh);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      ImGuiIO& io = ImGui::GetIO();
      if (!io.WantCaptureMouse) {
        if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
          app.orbit.yaw -= io.MouseDelta.x * 0.4f;
          app.orbit.pitch = std::clamp(app.orbit.pitch + io.MouseDelta.y * 0.4f, -89.0f, 89.0f);
        }
        if (app.hasCloud && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                             ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
          const pbpr::Camera c = cameraFor(app, renderer, float(fbw) / float(std::max(fbh, 1)));
          const glm::vec3 fwd = glm::normalize(c.target - c.eye);
          const glm::vec3 right = glm::normalize(glm::cross(fwd, c.up));
          const glm::vec3 up = glm::cross(right, fwd);
          const float scale = glm::length(c.target - c.eye) * 0.0015f;
          app.orbit.pan += (-right * io.MouseDelta.x + up * io.MouseDelta.y) * scale;
        }
        if (io.MouseWheel != 0.0f)
          app.orbit.zoom = std::clamp(app.orbit.zoom * std::pow(0.9f, io.MouseWheel), 0.05f, 20.0f);
      }
      if (!io.WantCaptureKeyboard) {
        if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
          glfwSetWindowShouldClose(window, GLFW_TRUE);
        if (ImGui::IsKeyPressed('F')) app.orbit = Orbit{};
        if (ImGui::IsKeyPressed('1')) app.orbit = Orbit{0.0f, 0.0f, 1.0f, {}};
        if (ImGui::IsKeyPressed('3')) app.orbit = Orbit{90.0f, 0.0f, 1.0f, {}};
        if (ImGui::IsKeyPressed('7')) app.orbit = Orbit{0.0f, 89.0f, 1.0f, {}};
        if (ImGui::IsKeyPressed('T')) app.turntable = !app.turntable;
      }
      if (app.turntable) app.orbit.yaw += 2.0f;

      // The view fills the window right of the panel.
      const int x0 = std::min(390, fbw / 2);
      const int viewWidth = std::max(fbw - x0, 1);
      app.style.eibpr.width = viewWidth;
      app.style.eibpr.height = std::max(fbh, 1);
      const float viewAspect = float(viewWidth) / float(std::max(fbh, 1));
      cv::Mat shown;
      if (app.hasCloud) {
        const auto t0 = Clock::now();
        try {
          app.style.eibpr.validate();
          app.style.painterly.validate();
          const pbpr::Camera camera = cameraFor(app, renderer, viewAspect);
          shown = renderView(app, renderer, camera);
          app.status.clear();
        } catch (const std::exception& e) {
          app.status = e.what();
        }
        app.frameMs = msSince(t0);
        if (!shown.empty()) {
          display.upload(shown);
          ImGui::GetBackgroundDrawList()->AddImage(
              reinterpret_cast<ImTextureID>(display.id()),
              ImVec2(float(x0) / io.DisplayFramebufferScale.x, 0),
              ImVec2(float(fbw) / io.DisplayFramebufferScale.x,
                     float(fbh) / io.DisplayFramebufferScale.y));
        }
      }
      panels(app, renderer);
      if (!app.status.empty()) {
        ImGui::Begin("status");
        ImGui::TextWrapped("%s", app.status.c_str());
        ImGui::End();
      }
      ImGui::Render();
      context->clearDefaultFramebuffer(0.16f, 0.17f, 0.20f);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      const bool screenshotKey = !io.WantCaptureKeyboard && ImGui::IsKeyPressed('P');
      if (screenshotKey) {
        const std::string name = "pbpr-screenshot-" + std::to_string(app.screenshots++) + ".png";
        pbpr::writeImage(name, pbpr::readWindowPixels(*context, fbw, fbh));
        std::cerr << "pbpr-viewer: wrote " << name << "\n";
      }
      if (scripted) {
        if (scriptedFailed) break;
        if (app.hasCloud && !app.loader.busy() && ++drawnAfterLoad >= frames) {
          if (!screenshot.empty())
            pbpr::writeImage(screenshot, pbpr::readWindowPixels(*context, fbw, fbh));
          if (!saveRender.empty() && !shown.empty()) pbpr::writeImage(saveRender, shown);
          if (!saveStyle.empty()) {
            pbpr::Style s = app.style;
            s.camera = cameraFor(app, renderer, viewAspect);
            s.hasSize = true;
            std::ofstream(saveStyle) << pbpr::toJson(s);
          }
          std::cerr << "pbpr-viewer: " << drawnAfterLoad << " frames, last " << app.frameMs
                    << " ms (" << fbw << " x " << fbh << ", " << app.points << " points)\n";
          break;
        }
      }
      glfwSwapBuffers(window);
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    if (scriptedFailed) {
      std::cerr << "pbpr-viewer: loading failed: " << app.loadError << "\n";
      return 1;
    }
    return 0;
  } catch (const pbpr::UsageError& e) {
    std::cerr << "pbpr-viewer: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pbpr-viewer: " << e.what() << "\n";
    return 1;
  }
}
