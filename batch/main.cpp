// pbpr-batch: headless frames from the command line.
//
//   pbpr-batch gl-info [--backend auto|egl|osmesa] [--json]
//   pbpr-batch info INPUT... [--denoise ...] [--json]
//   pbpr-batch render INPUT... -o FILE.png [--width W] [--height H] [--eye x,y,z]
//                     [--target x,y,z] [--up x,y,z] [--fov DEG] [--backend ...]
//   pbpr-batch convert INPUT... -o FILE.ply [--denoise ...]
//
// Exit codes: 0 success, 1 runtime or input-data error, 2 usage error. Logs
// and errors go to stderr; stdout carries only requested output.

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>
#include <pbpr/version.h>

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "cli_util.h"
#include "compare.h"
#include "step_progress.h"
#include "turntable.h"

namespace {

using namespace pbpr;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct GlInfoArgs {
  std::string backend;
  bool json = false;
};

int runGlInfo(const GlInfoArgs& args) {
  ContextOptions options;
  options.backend = cli::chosenBackend(args.backend);
  auto context = createContext(options);
  const GlInfo info = context->info();
  if (args.json) {
    const nlohmann::json j = {{"backend", info.backend},
                              {"vendor", info.vendor},
                              {"renderer", info.renderer},
                              {"version", info.version},
                              {"glsl_version", info.glslVersion},
                              {"major", info.major},
                              {"minor", info.minor},
                              {"core_profile", info.coreProfile},
                              {"compute", info.hasCompute}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "backend: " << info.backend << "\n"
              << "GL_VENDOR: " << info.vendor << "\n"
              << "GL_RENDERER: " << info.renderer << "\n"
              << "GL_VERSION: " << info.version << "\n"
              << "GL_SHADING_LANGUAGE_VERSION: " << info.glslVersion << "\n"
              << "core profile: " << (info.coreProfile ? "yes" : "no") << "\n"
              << "compute shaders (4.3): " << (info.hasCompute ? "yes" : "no") << "\n";
  }
  return cli::kExitOk;
}

struct InfoArgs {
  cli::InputArgs input;
  bool json = false;
};

nlohmann::json vec3Json(const glm::dvec3& v) {
  return nlohmann::json::array({v.x, v.y, v.z});
}

int runInfo(const InfoArgs& args) {
  LoadReport report;
  // --json carries the warnings itself; progress still goes to stderr.
  const PointCloud cloud = cli::loadFromArgs(args.input, &report, args.json, true);
  const Bounds b = cloud.bounds();
  const glm::dvec3 lo = cloud.origin + glm::dvec3(b.min);
  const glm::dvec3 hi = cloud.origin + glm::dvec3(b.max);
  if (args.json) {
    nlohmann::json j;
    j["points"] = cloud.size();
    j["scans"] = cloud.scanCount();
    j["bounds"] = {{"min", vec3Json(lo)}, {"max", vec3Json(hi)}};
    j["sampling_interval"] = cloud.samplingInterval;
    j["has_color"] = cloud.hasColor();
    j["has_intensity"] = cloud.hasIntensity();
    j["has_grid"] = cloud.hasGrid();
    j["origin"] = vec3Json(cloud.origin);
    j["load_ms"] = report.totalMilliseconds;
    j["sampling_ms"] = report.samplingMilliseconds;
    j["inputs"] = nlohmann::json::array();
    for (const LoadReport::Input& in : report.inputs) {
      j["inputs"].push_back({{"input", in.input},
                             {"points", in.points},
                             {"scans", in.scans},
                             {"dropped_non_finite", in.droppedNonFinite},
                             {"reader", in.reader},
                             {"ms", in.milliseconds}});
    }
    j["scan_details"] = nlohmann::json::array();
    for (const ScanInfo& s : cloud.scans) {
      j["scan_details"].push_back({{"source", s.source},
                                   {"points", s.points},
                                   {"grid", {s.gridWidth, s.gridHeight}},
                                   {"sampling_interval", s.samplingInterval}});
    }
    j["denoise"] = nlohmann::json::array();
    for (const DenoiseStepReport& d : report.denoise) {
      j["denoise"].push_back({{"step", d.step},
                              {"parameters", d.parameters},
                              {"points_before", d.pointsBefore},
                              {"points_after", d.pointsAfter},
                              {"removed", d.pointsBefore - d.pointsAfter},
                              {"moved", d.moved},
                              {"mean_displacement", d.meanDisplacement},
                              {"ms", d.milliseconds}});
    }
    j["warnings"] = report.warnings;
    std::cout << j.dump(2) << "\n";
    return cli::kExitOk;
  }
  std::cout << std::setprecision(6);
  std::cout << "points: " << cloud.size() << "\n"
            << "scans: " << cloud.scanCount() << "\n"
            << "bounds: min " << lo.x << " " << lo.y << " " << lo.z << ", max " << hi.x << " "
            << hi.y << " " << hi.z << "\n"
            << "sampling interval: " << cloud.samplingInterval << "\n"
            << "colour: " << (cloud.hasColor() ? "yes" : "no")
            << ", intensity: " << (cloud.hasIntensity() ? "yes" : "no")
            << ", range grid: " << (cloud.hasGrid() ? "yes" : "no") << "\n"
            << "load time: " << std::fixed << std::setprecision(1) << report.totalMilliseconds
            << " ms (sampling interval " << report.samplingMilliseconds << " ms)\n";
  std::cout.unsetf(std::ios::fixed);
  std::cout << std::setprecision(6);
  if (cloud.scans.size() > 1) {
    for (const ScanInfo& s : cloud.scans) {
      std::cout << "  scan " << s.source << ": " << s.points << " points";
      if (s.gridWidth > 0) std::cout << ", grid " << s.gridWidth << " x " << s.gridHeight;
      std::cout << ", sampling interval " << s.samplingInterval << "\n";
    }
  }
  if (report.denoise.empty()) {
    std::cout << "denoise: none\n";
  }
  for (const DenoiseStepReport& d : report.denoise) {
    std::cout << "denoise " << d.step << " (" << d.parameters << "): removed "
              << (d.pointsBefore - d.pointsAfter) << " of " << d.pointsBefore << ", moved "
              << d.moved << "\n";
  }
  return cli::kExitOk;
}

struct ConvertArgs {
  cli::InputArgs input;
  std::string output;
};

// Loads (and, when asked, denoises) the inputs and writes them as one binary
// PLY: e.g. a large builtin:dense cloud as a file, to time reading it back.
int runConvert(ConvertArgs args) {
  std::string ext = std::filesystem::path(args.output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".ply") throw UsageError(args.output + ": convert writes binary PLY: use .ply");
  // The folder is checked before the work: a bad -o fails at once.
  const std::filesystem::path out(args.output);
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(args.output + ": folder " + dir.string() + " does not exist");
  const auto t0 = Clock::now();
  args.input.samplingInterval = false;  // a PLY file does not keep it
  const PointCloud cloud = cli::loadFromArgs(args.input);
  const double loadMs = msSince(t0);
  writePointCloudPly(args.output, cloud);
  std::error_code sizeError;
  const auto bytes = std::filesystem::file_size(args.output, sizeError);
  std::cerr << "pbpr-batch: wrote " << args.output << " (" << cloud.size() << " points"
            << (cloud.hasColor() ? ", colour" : "") << (cloud.hasIntensity() ? ", intensity" : "")
            << ", " << (sizeError ? 0 : bytes / 1000000) << " MB; loading "
            << static_cast<long>(loadMs) << " ms, writing "
            << static_cast<long>(msSince(t0) - loadMs) << " ms)\n";
  return cli::kExitOk;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

struct RenderArgs {
  cli::InputArgs input;
  std::string output;
  int width = 512;
  int height = 512;
  std::string eye, target, up;
  float fov = 40.0f;
  float pointSize = 5.0f;
  std::string backend;
  std::string effect = "painterly";
  std::string aov = "color";
  std::string style = "default";
  std::vector<std::string> sets;
  std::uint32_t seed = 1;
  const CLI::App* cmd = nullptr;  ///< to tell options given from defaults
  EibprSettings eibpr;
  std::string normals = "pca";
  std::string surface = "hybrid";
  std::string pointPath = "auto";
  bool stats = false;
};

// The AOV decides the file format: an -o extension that does not fit is a
// usage error, found before any work.
void checkAovExtension(Aov aov, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool tiff = ext == ".tif" || ext == ".tiff";
  if (aov == Aov::Depth && !tiff)
    throw UsageError(path + ": --aov depth writes a 32-bit float TIFF: use .tiff");
  if ((aov == Aov::Normal || aov == Aov::E1 || aov == Aov::Count) && ext != ".png") {
    throw UsageError(path + ": --aov " + std::string(toString(aov)) +
                     " writes a 16-bit PNG: use .png");
  }
}

// The settings of a render: the style first, then the options given on the
// command line, then --set overrides, then --seed.
Style resolveStyle(const RenderArgs& args) {
  Style style = loadStyle(args.style);
  EibprSettings& e = style.eibpr;
  auto given = [&](const char* option) {
    return args.cmd != nullptr && args.cmd->count(option) > 0;
  };
  if (given("--buffer-ratio")) e.bufferRatio = args.eibpr.bufferRatio;
  if (given("--gamma")) e.gamma = args.eibpr.gamma;
  if (given("--gamma-factor")) e.gammaFactor = args.eibpr.gammaFactor;
  if (given("--neighbourhood")) e.neighbourhood = args.eibpr.neighbourhood;
  if (given("--tau")) e.edgeTau = args.eibpr.edgeTau;
  if (given("--normals")) e.normals = parseNormalMode(args.normals);
  if (given("--surface")) e.surface = parseSurfaceMode(args.surface);
  if (given("--point-path")) e.pointPath = parsePointPath(args.pointPath);
  if (given("--point-budget")) e.pointBudget = args.eibpr.pointBudget;
  if (given("--width") || !style.hasSize) e.width = args.width;
  if (given("--height") || !style.hasSize) e.height = args.height;
  applyOverrides(style, args.sets);
  if (given("--seed")) style.painterly.seed = args.seed;
  e.validate();
  style.painterly.validate();
  return style;
}

int runRender(RenderArgs args) {
  const Aov aov = parseAov(args.aov);
  if (args.effect != "points" && args.effect != "normal" && args.effect != "painterly") {
    throw UsageError("unknown effect '" + args.effect + "': choose painterly, normal or points");
  }
  if (args.effect == "points" && aov != Aov::Color)
    throw UsageError("--aov needs --effect painterly or normal");
  const Style style = resolveStyle(args);
  args.eibpr = style.eibpr;
  args.width = style.eibpr.width;
  args.height = style.eibpr.height;
  checkAovExtension(aov, args.output);
  checkImageOutputPath(args.output);  // before any work: a bad -o fails at once
  const auto t0 = Clock::now();
  PointCloud cloud = cli::loadFromArgs(args.input);
  const std::size_t points = cloud.size();

  ContextOptions options;
  options.backend = cli::chosenBackend(args.backend);
  auto context = createContext(options);
  Renderer renderer(*context);
  {
    const cli::StepProgress step(
        "preparing " + std::to_string(points) + " points (level of detail, upload)", false);
    renderer.setPointCloud(std::move(cloud));  // the renderer keeps it: no copy
  }

  const float aspect = static_cast<float>(args.width) / static_cast<float>(args.height);
  const BoundingSphere& sphere = renderer.boundingSphere();
  Camera camera = Camera::framing(sphere.centre, sphere.radius, aspect, args.fov);
  if (!args.eye.empty() || !args.target.empty() || !args.up.empty()) {
    // Explicit placement overrides the framing; clip planes follow it.
    // The user speaks world coordinates; the renderer works relative to the
    // cloud's origin.
    const glm::vec3 origin(renderer.origin());
    if (!args.eye.empty()) camera.eye = cli::parseVec3(args.eye, "--eye") - origin;
    if (!args.target.empty()) camera.target = cli::parseVec3(args.target, "--target") - origin;
    if (!args.up.empty()) camera.up = cli::parseVec3(args.up, "--up");
    camera.nearPlane = camera.farPlane = 0.0f;
  } else if (style.camera) {
    camera = *style.camera;
    camera.eye -= glm::vec3(renderer.origin());
    camera.target -= glm::vec3(renderer.origin());
  }
  cv::Mat image;
  if (args.effect == "points") {
    PointsSettings settings;
    settings.width = args.width;
    settings.height = args.height;
    settings.pointSizePixels = args.pointSize;
    image = renderer.renderPoints(camera, settings);
  } else {
    const bool painterly = args.effect == "painterly";
    Frame frame;
    {
      const cli::StepProgress step(
          painterly ? "first frame (shaders, anchor frames)" : "first frame (shaders)", false);
      frame = painterly ? renderer.renderPainterly(camera, args.eibpr, style.painterly)
                        : renderer.render(camera, args.eibpr);
    }
    image = aov == Aov::Color ? frame.color : encodeAov(aov, renderer.readAov(aov));
    if (args.stats) {
      args.eibpr.profile = true;
      // A second, warm frame: shaders compiled, buffers sized.
      const Frame again = painterly ? renderer.renderPainterly(camera, args.eibpr, style.painterly)
                                    : renderer.render(camera, args.eibpr);
      const FrameStats& st = again.stats;
      for (const auto& [pass, ms] : st.passMs)
        std::cerr << "pbpr-batch:   " << pass << " " << ms << " ms\n";
      std::cerr << "pbpr-batch: s " << st.bufferRatio << " (buffer " << st.bufferWidth << " x "
                << st.bufferHeight << "), gamma " << st.gamma << ", point path "
                << toString(st.pointPath) << ", " << st.pointDraws << " point draws ("
                << st.pointSubmissions << " submissions), " << st.totalMs << " ms\n";
      std::cerr << "pbpr-batch: level of detail: " << st.pointsSelected << " of " << st.pointsInView
                << " points in " << st.chunksInView << " chunks in view, spacing "
                << st.samplingInterval << "; GPU memory " << (st.gpuBytes + (1u << 19)) / (1u << 20)
                << " MiB\n";
    }
  }
  writeImage(args.output, image);
  std::cerr << "pbpr-batch: wrote " << args.output << " (" << args.width << " x " << args.height
            << ", " << points << " points, " << context->info().backend << ", "
            << static_cast<long>(msSince(t0)) << " ms)\n";
  return cli::kExitOk;
}

struct TurntableArgs {
  std::string outputDir;
  int frames = 36;
  std::string axis = "y";
  float elevation = 15.0f;
  std::string distance = "auto";
  std::vector<std::string> aovs;
  std::string video;
  std::string contactSheet;
  std::string framesRange;
  std::string shard;
  bool resume = false;
  bool quiet = false;
  double fps = 12.0;
};

std::string frameName(const char* prefix, int frame, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%04d%s", prefix, frame, ext);
  return buf;
}

// A frame counts as complete when it is a PNG OpenCV reads at the right size.
bool frameComplete(const std::filesystem::path& path, int width, int height) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  return !img.empty() && img.cols == width && img.rows == height;
}

void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& j) {
  std::random_device entropy;  // unique among processes sharing the folder
  const std::filesystem::path tmp =
      path.parent_path() / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                            "-" + std::to_string(entropy()));
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw Error(path.string() + ": cannot write the manifest");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot move the manifest into place: " + ec.message());
}

// The camera of frame f: around `axis` through the bounding sphere's centre,
// `elevation` degrees above the plane normal to the axis.
Camera turntableCamera(const BoundingSphere& sphere, float aspect, float fov,
                       const std::string& axis, float elevation, float distance, int frame,
                       int frames) {
  glm::vec3 a(0.0f, 1.0f, 0.0f), u(0.0f, 0.0f, 1.0f), w(1.0f, 0.0f, 0.0f);
  if (axis == "x") {
    a = {1, 0, 0};
    u = {0, 1, 0};
    w = {0, 0, 1};
  } else if (axis == "z") {
    a = {0, 0, 1};
    u = {1, 0, 0};
    w = {0, 1, 0};
  }
  const float theta = glm::radians(360.0f * static_cast<float>(frame) / static_cast<float>(frames));
  const float e = glm::radians(elevation);
  const glm::vec3 fromCentre =
      std::cos(e) * (std::cos(theta) * u + std::sin(theta) * w) + std::sin(e) * a;
  Camera c = Camera::framing(sphere.centre, sphere.radius, aspect, fov, -fromCentre, a);
  if (distance > 0.0f) {
    c.eye = sphere.centre + fromCentre * distance;
    c.nearPlane = c.farPlane = 0.0f;
  }
  return c;
}

int runTurntable(RenderArgs args, const TurntableArgs& t) {
  if (t.frames < 1) throw UsageError("--frames must be at least 1");
  if (t.axis != "x" && t.axis != "y" && t.axis != "z")
    throw UsageError("--axis must be x, y or z, got '" + t.axis + "'");
  if (!(t.elevation > -90.0f && t.elevation < 90.0f))
    throw UsageError("--elevation must be in (-90, 90) degrees");
  float distance = 0.0f;
  if (t.distance != "auto") {
    char* end = nullptr;
    distance = std::strtof(t.distance.c_str(), &end);
    if (end != t.distance.c_str() + t.distance.size() || !(distance > 0.0f) ||
        !std::isfinite(distance)) {
      throw UsageError("--distance must be auto or a positive number, got '" + t.distance + "'");
    }
  }
  if (args.effect != "painterly" && args.effect != "normal") {
    throw UsageError("turntable --effect must be painterly or normal, got '" + args.effect + "'");
  }
  std::vector<Aov> aovs;
  for (const std::string& name : t.aovs) {
    const Aov aov = parseAov(name);
    if (aov == Aov::Color) continue;  // the frames themselves
    aovs.push_back(aov);
  }
  const cli::Shard shard = t.shard.empty() ? cli::Shard{} : cli::parseShard(t.shard);
  const auto range = t.framesRange.empty() ? std::pair<int, int>{0, t.frames}
                                           : cli::parseFrameRange(t.framesRange, t.frames);
  const Style style = resolveStyle(args);
  args.eibpr = style.eibpr;
  const int width = style.eibpr.width;
  const int height = style.eibpr.height;

  // The output folder: created, and proven writable before any rendering.
  namespace fs = std::filesystem;
  const fs::path dir(t.outputDir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(t.outputDir + ": cannot create the output folder: " + ec.message());
  {
    const fs::path probe = dir / (".pbpr-write-test-" + std::to_string(::getpid()));
    std::ofstream out(probe);
    out << "probe";
    out.flush();
    const bool ok = static_cast<bool>(out);
    out.close();
    fs::remove(probe, ec);
    if (!ok) throw Error(t.outputDir + ": the output folder is not writable (or the disk is full)");
  }
  if (!t.video.empty()) {
    std::string ext = fs::path(t.video).extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".mp4" && ext != ".avi") throw UsageError(t.video + ": --video writes .mp4 or .avi");
    checkImageOutputPath(
        (fs::path(t.video).parent_path() / "probe.png").string());  // its folder exists, writable
  }
  if (!t.contactSheet.empty()) checkImageOutputPath(t.contactSheet);

  // This run's frames: the range, thinned to the shard.
  std::vector<int> mine;
  for (int f = range.first; f < range.second; ++f) {
    if (f % shard.count == shard.index) mine.push_back(f);
  }
  const std::string manifestName =
      shard.count > 1
          ? "run-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json"
      : !t.framesRange.empty() ? "run-frames-" + std::to_string(range.first) + "-" +
                                     std::to_string(range.second) + ".json"
                               : std::string("run.json");
  const fs::path manifestPath = dir / manifestName;

  // What the frames depend on (not which of them this run renders).
  nlohmann::json inputs = nlohmann::json::array();
  for (const std::string& in : args.input.inputs) {
    inputs.push_back({{"input", in},
                      {"hash", isBuiltinInput(in) ? "fnv1a64:" + cli::textHash(in)
                                                  : "fnv1a64:" + cli::fileHash(in)}});
  }
  nlohmann::json settings = {
      {"inputs", inputs},         {"denoise", args.input.denoise},
      {"frames", t.frames},       {"axis", t.axis},
      {"elevation", t.elevation}, {"distance", t.distance},
      {"fov", args.fov},          {"width", width},
      {"height", height},         {"effect", args.effect},
      {"aovs", t.aovs},           {"style", nlohmann::json::parse(toJson(style))}};
  const std::string settingsHash = cli::textHash(settings.dump());
  nlohmann::json manifest;
  if (fs::exists(manifestPath)) {
    try {
      std::ifstream in(manifestPath);
      manifest = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw Error(manifestPath.string() + ": not a readable manifest (" + e.what() + ")");
    }
    if (t.resume && manifest.value("settings_hash", std::string()) != settingsHash) {
      throw Error(t.outputDir + ": its frames were rendered with other settings (" +
                  manifestPath.string() + "): use another folder, or remove it to start again");
    }
  }
  if (!t.resume || !manifest.is_object()) manifest = nlohmann::json::object();
  manifest["program"] = std::string("pbpr-batch ") + kVersionString;
  manifest["settings"] = settings;
  manifest["settings_hash"] = settingsHash;
  manifest["seed"] = style.painterly.seed;
  manifest["shard"] = {{"index", shard.index}, {"count", shard.count}};
  manifest["frames_range"] = {range.first, range.second};
  manifest["frames_of_this_run"] = mine;
  if (!manifest.contains("frame_ms")) manifest["frame_ms"] = nlohmann::json::object();
  manifest["status"] = "running";

  PointCloud cloud = cli::loadFromArgs(args.input, nullptr, t.quiet, !t.quiet);
  ContextOptions options;
  options.backend = cli::chosenBackend(args.backend);
  auto context = createContext(options);
  const GlInfo info = context->info();
  manifest["renderer"] = {{"backend", info.backend},
                          {"vendor", info.vendor},
                          {"renderer", info.renderer},
                          {"version", info.version}};
  writeJsonAtomically(manifestPath, manifest);
  Renderer renderer(*context);
  {
    const cli::StepProgress step(
        "preparing " + std::to_string(cloud.size()) + " points (level of detail, upload)", t.quiet);
    renderer.setPointCloud(std::move(cloud));
  }
  const float aspect = static_cast<float>(width) / static_cast<float>(height);

  cli::installStopHandlers();
  cli::Progress progress(static_cast<int>(mine.size()), t.quiet);
  const auto t0 = Clock::now();
  int done = 0;
  int rendered = 0;
  for (int f : mine) {
    const fs::path colorPath = dir / frameName("frame", f, ".png");
    bool complete = t.resume && frameComplete(colorPath, width, height);
    for (Aov aov : aovs) {
      if (!complete) break;
      const std::string ext = aov == Aov::Depth ? ".tiff" : ".png";
      complete = frameComplete(dir / frameName(std::string(toString(aov)).c_str(), f, ext.c_str()),
                               width, height);
    }
    if (!complete) {
      const auto f0 = Clock::now();
      const Camera camera = turntableCamera(renderer.boundingSphere(), aspect, args.fov, t.axis,
                                            t.elevation, distance, f, t.frames);
      const Frame frame = args.effect == "painterly"
                              ? renderer.renderPainterly(camera, args.eibpr, style.painterly)
                              : renderer.render(camera, args.eibpr);
      writeImage(colorPath.string(), frame.color);  // a temporary file, renamed into place
      for (Aov aov : aovs) {
        const std::string ext = aov == Aov::Depth ? ".tiff" : ".png";
        writeImage((dir / frameName(std::string(toString(aov)).c_str(), f, ext.c_str())).string(),
                   encodeAov(aov, renderer.readAov(aov)));
      }
      manifest["frame_ms"][std::to_string(f)] = msSince(f0);
      ++rendered;
    }
    ++done;
    manifest["complete"] = done;
    writeJsonAtomically(manifestPath, manifest);
    progress.update(done, rendered, msSince(t0) / 1000.0);
    if (cli::stopRequested()) {
      manifest["status"] = "interrupted";
      writeJsonAtomically(manifestPath, manifest);
      progress.finish(done, rendered, msSince(t0) / 1000.0);
      std::cerr << "pbpr-batch: stopped by "
                << (cli::stopSignal() == SIGTERM ? "SIGTERM" : "SIGINT") << " after " << done
                << " of " << mine.size()
                << " frames (every written frame is complete); run the same command with --resume "
                   "to render the rest\n";
      return 128 + cli::stopSignal();
    }
  }
  manifest["status"] = "complete";
  writeJsonAtomically(manifestPath, manifest);
  progress.finish(done, rendered, msSince(t0) / 1000.0);

  // The whole sequence, once every frame of it is there (after the last shard).
  std::vector<std::string> all;
  for (int f = 0; f < t.frames; ++f) {
    const fs::path pth = dir / frameName("frame", f, ".png");
    if (frameComplete(pth, width, height)) all.push_back(pth.string());
  }
  const bool whole = static_cast<int>(all.size()) == t.frames;
  if (!t.contactSheet.empty()) {
    if (whole) {
      const int columns =
          std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(t.frames)))));
      writeImage(t.contactSheet, cli::contactSheet(all, columns, std::min(width, 160)));
      if (!t.quiet) std::cerr << "pbpr-batch: contact sheet " << t.contactSheet << "\n";
    } else {
      std::cerr << "pbpr-batch: no contact sheet yet: " << all.size() << " of " << t.frames
                << " frames are in " << t.outputDir
                << " (it is made by the run that completes the sequence)\n";
    }
  }
  if (!t.video.empty()) {
    if (whole) {
      cli::writeVideo(all, t.video, t.fps);
      if (!t.quiet)
        std::cerr << "pbpr-batch: video " << t.video << " (OpenCV VideoWriter, " << t.fps
                  << " fps)\n";
    } else {
      std::cerr << "pbpr-batch: no video yet: " << all.size() << " of " << t.frames
                << " frames are in " << t.outputDir << "\n";
    }
  }
  return cli::kExitOk;
}

}  // namespace

// Options that mean the same in render and turntable.
void addFrameOptions(CLI::App& cmd, RenderArgs& render) {
  cmd.add_option("--width", render.width, "Image width in pixels")
      ->check(CLI::Range(1, pbpr::kMaxImageSize))
      ->capture_default_str();
  cmd.add_option("--height", render.height, "Image height in pixels")
      ->check(CLI::Range(1, pbpr::kMaxImageSize))
      ->capture_default_str();
  cmd.add_option("--fov", render.fov, "Vertical field of view in degrees")
      ->check(CLI::Range(0.01f, 179.0f))
      ->capture_default_str();
  cmd.add_option(
         "--effect", render.effect,
         "painterly (strokes over pass one), normal (E-IBPR, shaded) or points (plain GL points)")
      ->capture_default_str();
  cmd.add_option("-s,--buffer-ratio", render.eibpr.bufferRatio,
                 "Buffer ratio s = screen / buffer size (0: automatic, hole-free for the density)")
      ->capture_default_str();
  cmd.add_option("--gamma", render.eibpr.gamma,
                 "Depth threshold, world units (0: gamma-factor x sampling interval)")
      ->capture_default_str();
  cmd.add_option("--gamma-factor", render.eibpr.gammaFactor,
                 "Automatic gamma in sampling intervals")
      ->capture_default_str();
  cmd.add_option("-k,--neighbourhood", render.eibpr.neighbourhood,
                 "PCA neighbourhood k x k (1, 3, 5, 7)")
      ->capture_default_str();
  cmd.add_option("--tau", render.eibpr.edgeTau, "Edges: |n.v| below tau get splats")
      ->capture_default_str();
  cmd.add_option("--normals", render.normals, "Normal estimate: pca or average")
      ->capture_default_str();
  cmd.add_option("--surface", render.surface,
                 "hybrid (mesh + edge splats), mesh, or splats (every point)")
      ->capture_default_str();
  cmd.add_option("--point-path", render.pointPath,
                 "Point passes: auto, raster (GL 3.3) or compute (GL 4.3)")
      ->capture_default_str();
  cmd.add_option("--point-budget", render.eibpr.pointBudget,
                 "At most this many points a frame (-1: automatic, from the buffer size; 0: "
                 "every point)")
      ->capture_default_str();
  cmd.add_option("--style", render.style,
                 "A built-in style (" + joinNames(builtinStyleNames()) + ") or a JSON preset file")
      ->capture_default_str();
  cmd.add_option("--set", render.sets,
                 "Override a style key: KEY=VALUE, e.g. painterly.layers=3 (repeatable)");
  cmd.add_option("--seed", render.seed, "Seed of the strokes' jitter and placement")
      ->capture_default_str();
  render.cmd = &cmd;
}

int main(int argc, char** argv) {
  CLI::App app{"pbpr-batch: headless point-based painterly rendering (libpbpr)", "pbpr-batch"};
  app.set_version_flag("--version", std::string("pbpr-batch ") + pbpr::kVersionString +
                                        " (libpbpr " + pbpr::runtimeVersion() + ")");
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 runtime or input-data error, 2 usage error.\n"
      "Environment: PBPR_BACKEND=auto|egl|osmesa picks the GL context when --backend is not "
      "given.");

  GlInfoArgs glInfo;
  CLI::App* glInfoCmd =
      app.add_subcommand("gl-info", "Print the GL backend, vendor, renderer and versions");
  cli::addBackendOption(*glInfoCmd, glInfo.backend);
  glInfoCmd->add_flag("--json", glInfo.json, "One JSON object on stdout");

  InfoArgs info;
  CLI::App* infoCmd = app.add_subcommand(
      "info", "Load INPUT... and describe it: points, scans, bounds, sampling interval");
  cli::addInputOptions(*infoCmd, info.input);
  infoCmd->add_flag("--json", info.json, "One JSON object on stdout");

  RenderArgs render;
  CLI::App* renderCmd = app.add_subcommand("render", "Render one frame of INPUT to an image file");
  cli::addInputOptions(*renderCmd, render.input);
  renderCmd->add_option("-o,--output", render.output, "Output image (.png)")->required();
  renderCmd
      ->add_option("--eye", render.eye,
                   "Camera position x,y,z (default: frames the bounding sphere)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd
      ->add_option("--target", render.target, "Point looked at x,y,z (default: the bounds' centre)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd->add_option("--up", render.up, "Up vector x,y,z (default: 0,1,0)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd->add_option("--point-size", render.pointSize, "Point size in pixels (--effect points)")
      ->check(CLI::Range(0.1f, 256.0f))
      ->capture_default_str();
  renderCmd
      ->add_option(
          "--aov", render.aov,
          "What -o receives: color, normal (16-bit PNG, RGB = (n+1)/2), depth (32-bit float TIFF), "
          "e1 (16-bit PNG), count (16-bit PNG)")
      ->capture_default_str();
  addFrameOptions(*renderCmd, render);
  renderCmd->add_flag("--stats", render.stats,
                      "Print s, gamma, the point path and the frame time on stderr");
  cli::addBackendOption(*renderCmd, render.backend);

  RenderArgs turn;
  TurntableArgs turntable;
  CLI::App* turntableCmd = app.add_subcommand(
      "turntable",
      "Render a turntable sequence of INPUT into a folder: frames, manifest, sheet, video");
  cli::addInputOptions(*turntableCmd, turn.input);
  turntableCmd
      ->add_option("-o,--output", turntable.outputDir,
                   "Output folder (created): frame_0000.png, ..., run.json")
      ->required();
  turntableCmd->add_option("--frames", turntable.frames, "Frames in one turn")
      ->capture_default_str();
  turntableCmd->add_option("--axis", turntable.axis, "Axis of the turn: x, y or z")
      ->capture_default_str();
  turntableCmd
      ->add_option("--elevation", turntable.elevation,
                   "Camera elevation above the turn's plane, degrees")
      ->capture_default_str();
  turntableCmd
      ->add_option("--distance", turntable.distance,
                   "Camera distance from the centre: auto (frames the cloud) or D")
      ->capture_default_str();
  turntableCmd->add_option(
      "--aov", turntable.aovs,
      "Also write AOV sequences: normal, depth, e1, count (repeatable; e.g. depth_0000.tiff)");
  turntableCmd->add_option("--video", turntable.video,
                           "Also encode the frames as a video (.mp4 or .avi, OpenCV VideoWriter)");
  turntableCmd->add_option("--fps", turntable.fps, "Frames per second of the video")
      ->capture_default_str();
  turntableCmd->add_option("--contact-sheet", turntable.contactSheet,
                           "Also write the frames as a grid in one PNG");
  turntableCmd->add_option("--frames-range", turntable.framesRange,
                           "Only frames A up to (not including) B: A:B");
  turntableCmd->add_option(
      "--shard", turntable.shard,
      "Shard I/N renders frames f with f mod N = I; auto/N reads I from SLURM_ARRAY_TASK_ID or "
      "JOB_COMPLETION_INDEX");
  turntableCmd->add_flag("--resume", turntable.resume,
                         "Skip frames already complete (same settings), render the rest");
  turntableCmd->add_flag("-q,--quiet", turntable.quiet, "No progress on stderr");
  addFrameOptions(*turntableCmd, turn);
  cli::addBackendOption(*turntableCmd, turn.backend);

  ConvertArgs convert;
  CLI::App* convertCmd = app.add_subcommand(
      "convert", "Load INPUT... (merged, optionally denoised) and write one binary PLY file");
  cli::addInputOptions(*convertCmd, convert.input);
  convertCmd
      ->add_option("-o,--output", convert.output,
                   "Output file (.ply): binary little-endian, x y z (float, or double for "
                   "geo-referenced clouds), red green blue and intensity when present")
      ->required();

  pbpr::cli::CompareArgs compare;
  CLI::App* compareCmd = app.add_subcommand(
      "compare", "Compare two images: PSNR, SSIM, max and mean absolute difference, a diff image");
  pbpr::cli::addCompareOptions(*compareCmd, compare);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "pbpr-batch: " << e.what() << " (run 'pbpr-batch --help' for usage)\n";
    return pbpr::cli::kExitUsage;
  }

  return pbpr::cli::runGuarded("pbpr-batch", [&] {
    if (*glInfoCmd) return runGlInfo(glInfo);
    if (*infoCmd) return runInfo(info);
    if (*compareCmd) return pbpr::cli::runCompare(compare);
    if (*convertCmd) return runConvert(convert);
    if (*turntableCmd) return runTurntable(turn, turntable);
    return runRender(render);
  });
}
