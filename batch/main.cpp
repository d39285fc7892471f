// pbpr-batch: headless frames from the command line.
//
//   pbpr-batch gl-info [--backend auto|egl|osmesa] [--json]
//   pbpr-batch info INPUT... [--denoise ...] [--json]
//   pbpr-batch render INPUT... -o FILE.png [--width W] [--height H] [--eye x,y,z]
//                     [--target x,y,z] [--up x,y,z] [--fov DEG] [--backend ...]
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

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "compare.h"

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
  const PointCloud cloud = cli::loadFromArgs(args.input, &report, args.json);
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
  const PointCloud cloud = cli::loadFromArgs(args.input);

  ContextOptions options;
  options.backend = cli::chosenBackend(args.backend);
  auto context = createContext(options);
  Renderer renderer(*context);
  renderer.setPointCloud(cloud);

  const float aspect = static_cast<float>(args.width) / static_cast<float>(args.height);
  const BoundingSphere& sphere = renderer.boundingSphere();
  Camera camera = Camera::framing(sphere.centre, sphere.radius, aspect, args.fov);
  if (!args.eye.empty() || !args.target.empty() || !args.up.empty()) {
    // Explicit placement overrides the framing; clip planes follow it.
    // The user speaks world coordinates; the renderer works relative to the
    // cloud's origin.
    const glm::vec3 origin(cloud.origin);
    if (!args.eye.empty()) camera.eye = cli::parseVec3(args.eye, "--eye") - origin;
    if (!args.target.empty()) camera.target = cli::parseVec3(args.target, "--target") - origin;
    if (!args.up.empty()) camera.up = cli::parseVec3(args.up, "--up");
    camera.nearPlane = camera.farPlane = 0.0f;
  } else if (style.camera) {
    camera = *style.camera;
    camera.eye -= glm::vec3(cloud.origin);
    camera.target -= glm::vec3(cloud.origin);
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
    const Frame frame = painterly ? renderer.renderPainterly(camera, args.eibpr, style.painterly)
                                  : renderer.render(camera, args.eibpr);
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
                << toString(st.pointPath) << ", " << st.pointDraws << " point draws, " << st.totalMs
                << " ms\n";
    }
  }
  writeImage(args.output, image);
  std::cerr << "pbpr-batch: wrote " << args.output << " (" << args.width << " x " << args.height
            << ", " << cloud.size() << " points, " << context->info().backend << ", "
            << static_cast<long>(msSince(t0)) << " ms)\n";
  return cli::kExitOk;
}

}  // namespace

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
  renderCmd->add_option("--width", render.width, "Image width in pixels")
      ->check(CLI::Range(1, pbpr::kMaxImageSize))
      ->capture_default_str();
  renderCmd->add_option("--height", render.height, "Image height in pixels")
      ->check(CLI::Range(1, pbpr::kMaxImageSize))
      ->capture_default_str();
  renderCmd
      ->add_option("--eye", render.eye,
                   "Camera position x,y,z (default: frames the bounding sphere)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd
      ->add_option("--target", render.target, "Point looked at x,y,z (default: the bounds' centre)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd->add_option("--up", render.up, "Up vector x,y,z (default: 0,1,0)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd->add_option("--fov", render.fov, "Vertical field of view in degrees")
      ->check(CLI::Range(0.01f, 179.0f))
      ->capture_default_str();
  renderCmd->add_option("--point-size", render.pointSize, "Point size in pixels (--effect points)")
      ->check(CLI::Range(0.1f, 256.0f))
      ->capture_default_str();
  renderCmd
      ->add_option("--effect", render.effect, "normal (E-IBPR, shaded) or points (plain GL points)")
      ->capture_default_str();
  renderCmd
      ->add_option(
          "--aov", render.aov,
          "What -o receives: color, normal (16-bit PNG, RGB = (n+1)/2), depth (32-bit float TIFF), "
          "e1 (16-bit PNG), count (16-bit PNG)")
      ->capture_default_str();
  renderCmd
      ->add_option(
          "-s,--buffer-ratio", render.eibpr.bufferRatio,
          "Buffer ratio s = screen / buffer size (0: automatic, hole-free for the density)")
      ->capture_default_str();
  renderCmd
      ->add_option("--gamma", render.eibpr.gamma,
                   "Depth threshold, world units (0: gamma-factor x sampling interval)")
      ->capture_default_str();
  renderCmd
      ->add_option("--gamma-factor", render.eibpr.gammaFactor,
                   "Automatic gamma in sampling intervals")
      ->capture_default_str();
  renderCmd
      ->add_option("-k,--neighbourhood", render.eibpr.neighbourhood,
                   "PCA neighbourhood k x k (1, 3, 5, 7)")
      ->capture_default_str();
  renderCmd->add_option("--tau", render.eibpr.edgeTau, "Edges: |n.v| below tau get splats")
      ->capture_default_str();
  renderCmd->add_option("--normals", render.normals, "Normal estimate: pca or average")
      ->capture_default_str();
  renderCmd
      ->add_option("--surface", render.surface,
                   "hybrid (mesh + edge splats), mesh, or splats (every point)")
      ->capture_default_str();
  renderCmd
      ->add_option("--point-path", render.pointPath,
                   "Point passes: auto, raster (GL 3.3) or compute (GL 4.3)")
      ->capture_default_str();
  renderCmd
      ->add_option(
          "--style", render.style,
          "A built-in style (" + joinNames(builtinStyleNames()) + ") or a JSON preset file")
      ->capture_default_str();
  renderCmd->add_option("--set", render.sets,
                        "Override a style key: KEY=VALUE, e.g. painterly.layers=3 (repeatable)");
  renderCmd->add_option("--seed", render.seed, "Seed of the strokes' jitter and placement")
      ->capture_default_str();
  render.cmd = renderCmd;
  renderCmd->add_flag("--stats", render.stats,
                      "Print s, gamma, the point path and the frame time on stderr");
  cli::addBackendOption(*renderCmd, render.backend);

  pbpr::cli::CompareArgs compare;
  CLI::App* compareCmd =
      app.add_subcommand("compare", "Compare two images: PSNR, SSIM, max and mean absolute difference, a diff image");
  pbpr::cli::addCompareOptions(*compareCmd, compare);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "pbpr-batch: " << e.what() << "\nRun 'pbpr-batch --help' for usage.\n";
    return pbpr::cli::kExitUsage;
  }

  return pbpr::cli::runGuarded("pbpr-batch", [&] {
    if (*glInfoCmd) return runGlInfo(glInfo);
    if (*infoCmd) return runInfo(info);
    if (*compareCmd) return pbpr::cli::runCompare(compare);
    return runRender(render);
  });
}
