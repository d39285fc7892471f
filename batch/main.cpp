// pbpr-batch: headless frames from the command line.
//
//   pbpr-batch gl-info [--backend auto|egl|osmesa] [--json]
//   pbpr-batch render INPUT -o FILE.png [--width W] [--height H] [--eye x,y,z]
//                     [--target x,y,z] [--up x,y,z] [--fov DEG] [--backend ...]
//
// Exit codes: 0 success, 1 runtime or input-data error, 2 usage error. Logs
// and errors go to stderr; stdout carries only requested output.

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/version.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <string>

#include "cli_util.h"

namespace {

using namespace pbpr;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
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
    std::cout << "{\"backend\": \"" << jsonEscape(info.backend) << "\", \"vendor\": \""
              << jsonEscape(info.vendor) << "\", \"renderer\": \"" << jsonEscape(info.renderer)
              << "\", \"version\": \"" << jsonEscape(info.version) << "\", \"glsl_version\": \""
              << jsonEscape(info.glslVersion) << "\", \"major\": " << info.major
              << ", \"minor\": " << info.minor
              << ", \"core_profile\": " << (info.coreProfile ? "true" : "false")
              << ", \"compute\": " << (info.hasCompute ? "true" : "false") << "}\n";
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

struct RenderArgs {
  std::string input;
  std::string output;
  int width = 512;
  int height = 512;
  std::string eye, target, up;
  float fov = 40.0f;
  float pointSize = 5.0f;
  std::string backend;
};

int runRender(const RenderArgs& args) {
  checkImageOutputPath(args.output);  // before any work: a bad -o fails at once
  const auto t0 = Clock::now();
  const PointCloud cloud = loadInput(args.input);
  if (cloud.empty()) throw Error(args.input + ": the point set is empty");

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
    if (!args.eye.empty()) camera.eye = cli::parseVec3(args.eye, "--eye");
    if (!args.target.empty()) camera.target = cli::parseVec3(args.target, "--target");
    if (!args.up.empty()) camera.up = cli::parseVec3(args.up, "--up");
    camera.nearPlane = camera.farPlane = 0.0f;
  }
  PointsSettings settings;
  settings.width = args.width;
  settings.height = args.height;
  settings.pointSizePixels = args.pointSize;
  const cv::Mat image = renderer.renderPoints(camera, settings);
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

  RenderArgs render;
  CLI::App* renderCmd = app.add_subcommand("render", "Render one frame of INPUT to an image file");
  renderCmd->add_option("INPUT", render.input, "A point file or builtin:NAME (builtin:sphere)")
      ->required();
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
  renderCmd->add_option("--point-size", render.pointSize, "Point size in pixels")
      ->check(CLI::Range(0.1f, 256.0f))
      ->capture_default_str();
  cli::addBackendOption(*renderCmd, render.backend);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "pbpr-batch: " << e.what() << "\nRun 'pbpr-batch --help' for usage.\n";
    return pbpr::cli::kExitUsage;
  }

  return pbpr::cli::runGuarded("pbpr-batch", [&] {
    if (*glInfoCmd) return runGlInfo(glInfo);
    return runRender(render);
  });
}
