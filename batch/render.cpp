// pbpr-batch render: loads INPUT, renders one frame (painterly, normal or
// points; the colour or an AOV) and writes it; --stats times a warm frame,
// --explain prints the frame's graph as it ran.

#include "render.h"

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/palette.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "common/main.h"
#include "common/options.h"
#include "common/timing.h"
#include "step_progress.h"

namespace pbpr::cli {
namespace {

// The AOV decides the file format: an -o extension that does not fit is a
// usage error, found before any work.
void checkAovExtension(Aov aov, const std::string& path) {
  const std::string ext = lowerExtension(path);
  const bool tiff = ext == ".tif" || ext == ".tiff";
  if (aov == Aov::Depth && !tiff)
    throw UsageError(path + ": --aov depth writes a 32-bit float TIFF: use .tiff");
  if ((aov == Aov::Normal || aov == Aov::E1 || aov == Aov::Count) && ext != ".png") {
    throw UsageError(path + ": --aov " + std::string(toString(aov)) +
                     " writes a 16-bit PNG: use .png");
  }
}

// "A,B": two finite numbers, else a usage error naming the option.
glm::vec2 parsePair(const std::string& text, const char* option, const char* form) {
  const std::size_t comma = text.find(',');
  float v[2] = {0.0f, 0.0f};
  bool ok = comma != std::string::npos && text.find(',', comma + 1) == std::string::npos;
  for (int i = 0; ok && i < 2; ++i) {
    const std::string part = i == 0 ? text.substr(0, comma) : text.substr(comma + 1);
    char* end = nullptr;
    v[i] = std::strtof(part.c_str(), &end);
    ok = !part.empty() && end == part.c_str() + part.size() && std::isfinite(v[i]);
  }
  if (!ok) {
    throw UsageError(std::string(option) + " expects two numbers " + form + ", got '" + text + "'");
  }
  return {v[0], v[1]};
}

// The camera: the default camera fitting the cloud's dense part
// (Renderer::defaultCamera) with its up axis up (Renderer::upAxis), unless
// --eye/--target/--up or the style place it.
Camera placeCamera(const RenderArgs& args, const Style& style, const Renderer& renderer) {
  const float aspect = static_cast<float>(args.width) / static_cast<float>(args.height);
  const UpAxis up = renderer.upAxis();  // --up-axis, else the cloud's
  Camera camera = renderer.defaultCamera(aspect, up, args.fov);
  if (!args.eye.empty() || !args.target.empty() || !args.up.empty()) {
    // Explicit placement overrides the framing, from the camera on the
    // framing sphere (looking at its centre); clip planes follow it. World
    // coordinates, as the renderer takes them.
    const WorldSphere sphere = renderer.framingSphere();
    camera = Camera::framing(sphere.centre, sphere.radius, aspect, args.fov, viewDirection(up),
                             upVector(up));
    if (!args.eye.empty()) camera.eye = parseVec3(args.eye, "--eye");
    if (!args.target.empty()) camera.target = parseVec3(args.target, "--target");
    if (!args.up.empty()) camera.up = glm::vec3(parseVec3(args.up, "--up"));
    camera.nearPlane = camera.farPlane = 0.0f;
  } else if (style.camera) {
    camera = *style.camera;
  }
  return camera;
}

// --stats: the passes, pass one's parameters and the level of detail of a frame.
void printStats(const FrameStats& st) {
  for (const auto& [pass, ms] : st.passMs)
    std::cerr << "pbpr-batch:   " << pass << " " << ms << " ms\n";
  std::cerr << "pbpr-batch: s " << st.bufferRatio << " (buffer " << st.bufferWidth << " x "
            << st.bufferHeight << "), ssaa " << st.ssaa << ", gamma " << st.gamma << ", point path "
            << toString(st.pointPath) << ", " << st.pointDraws << " point draws ("
            << st.pointSubmissions << " submissions), " << st.totalMs << " ms\n";
  if (st.strokeSizePx > 0.0f)
    std::cerr << "pbpr-batch: strokes " << st.strokeSizePx << " pixels wide (coarse layer)\n";
  if (st.tiles > 1)
    std::cerr << "pbpr-batch: " << st.tiles << " tiles of " << st.tileSize << " pixels (margin "
              << st.tileMargin << ")\n";
  std::cerr << "pbpr-batch: level of detail: " << st.pointsSelected << " of " << st.pointsInView
            << " points in " << st.chunksInView << " chunks in view, spacing "
            << st.samplingInterval << "; GPU memory " << (st.gpuBytes + (1u << 19)) / (1u << 20)
            << " MiB\n";
}

// --explain: the frame's passes as its graph ran them, a line each.
void printFrameGraph(const FrameStats& st) {
  std::cerr << "pbpr-batch: the frame's graph" << (st.tiles > 1 ? " (its first tile)" : "")
            << ", the passes in order (reads -> writes, time):\n";
  std::size_t from = 0;
  while (from < st.frameGraph.size()) {
    const std::size_t end = st.frameGraph.find('\n', from);
    const std::size_t to = end == std::string::npos ? st.frameGraph.size() : end;
    std::cerr << "pbpr-batch:   " << st.frameGraph.substr(from, to - from) << "\n";
    from = to + 1;
  }
}

}  // namespace

void checkAlphaOutput(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".tif" && ext != ".tiff") {
    throw UsageError(path + ": --background transparent writes RGBA (straight alpha), which '" +
                     ext + "' files cannot hold: use .png or .tiff, or give --background a colour");
  }
}

CLI::Validator backgroundValidator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s == "transparent") return {};
        try {
          const glm::dvec3 v = parseVec3(s, "--background");
          if (glm::all(glm::greaterThanEqual(v, glm::dvec3(0.0))) &&
              glm::all(glm::lessThanEqual(v, glm::dvec3(1.0))))
            return {};
        } catch (const CLI::ValidationError&) {
        }
        return "expects R,G,B (three numbers in 0..1) or transparent, got '" + s + "'";
      },
      "R,G,B|transparent");
}

Frame drawFrame(Renderer& renderer, const Camera& camera, const RenderArgs& args,
                const Style& style, const std::vector<Aov>& aovs) {
  const EibprSettings& e = args.eibpr;
  const PainterlySettings* painterly = args.effect == "painterly" ? &style.painterly : nullptr;
  if (args.tileSize > 0 || renderer.shouldTile(e))
    return renderer.renderTiled(camera, e, painterly, TileOptions{args.tileSize, aovs});
  Frame frame =
      painterly ? renderer.renderPainterly(camera, e, *painterly) : renderer.render(camera, e);
  for (Aov aov : aovs) frame.aovs.emplace_back(aov, renderer.readAov(aov));
  return frame;
}

void InputCloud::into(Renderer& renderer) {
  if (streamed)
    renderer.setStreamedCloud(streamed);
  else
    renderer.setPointCloud(std::move(whole));
}

InputCloud loadInputCloud(const RenderArgs& args, bool quiet, bool progress) {
  InputCloud cloud;
  StreamOptions options;
  if (!args.memoryLimit.empty())
    options.memoryLimit = parseMemorySize(args.memoryLimit, "--memory-limit");
  if (!streamsInputs(args.input.inputs)) {
    cloud.whole = loadFromArgs(args.input, nullptr, quiet, progress);
    return cloud;
  }
  if (DenoiseOptions::parse(args.input.denoise).any()) {
    throw UsageError("--denoise needs the cloud loaded whole; " + args.input.inputs.front() +
                     " is streamed (a COPC file): convert it to .laz or .las to denoise it");
  }
  cloud.streamed = std::make_shared<StreamedCloud>(args.input.inputs.front(), options);
  if (!quiet) {
    const StreamedCloud::Status s = cloud.streamed->status();
    std::cerr << "pbpr-batch: streaming " << cloud.streamed->name() << " ("
              << cloud.streamed->points() << " points in " << cloud.streamed->nodes()
              << " nodes) within " << (s.memoryLimit + (1u << 19)) / (1u << 20) << " MiB\n";
  }
  return cloud;
}

Style resolveStyle(const RenderArgs& args) {
  Style style = args.styleJson.empty() ? loadStyle(args.style)
                                       : styleFromJson(args.styleJson, args.styleSource);
  EibprSettings& e = style.eibpr;
  auto given = [&](const char* option) {
    return args.cmd != nullptr && args.cmd->count(option) > 0;
  };
  if (given("--buffer-ratio")) e.bufferRatio = args.eibpr.bufferRatio;
  if (given("--gamma")) e.gamma = args.eibpr.gamma;
  if (given("--gamma-factor")) e.gammaFactor = args.eibpr.gammaFactor;
  if (given("--neighbourhood")) e.neighbourhood = args.eibpr.neighbourhood;
  if (given("--tau")) e.edgeTau = args.eibpr.edgeTau;
  if (given("--ssaa")) e.ssaa = args.eibpr.ssaa;
  if (given("--normals")) e.normals = parseNormalMode(args.normals);
  if (given("--surface")) e.surface = parseSurfaceMode(args.surface);
  if (given("--point-path")) e.pointPath = parsePointPath(args.pointPath);
  if (given("--light")) e.light = parseLightMode(args.light);
  if (given("--color")) e.color.mode = parseColorMode(args.color);
  if (given("--colormap")) e.color.colormap = parseColormap(args.colormap);
  // Each range checked as it is read, so that its error names its flag.
  auto checkedColor = [&e](const char* flag) {
    try {
      e.color.validate();
    } catch (const UsageError& bad) {
      throw UsageError(std::string(flag) + ": " + bad.what());
    }
  };
  if (given("--color-range")) {
    e.color.percentiles = parsePair(args.colorRange, "--color-range", "LOW,HIGH (percent)");
    checkedColor("--color-range");
  }
  if (given("--color-values")) {
    e.color.values = parsePair(args.colorValues, "--color-values", "MIN,MAX");
    checkedColor("--color-values");
  }
  if (given("--elevation-axis")) e.color.elevationAxis = parseElevationAxis(args.elevationAxis);
  if (given("--point-budget")) e.pointBudget = args.eibpr.pointBudget;
  if (given("--strokes")) {
    try {
      style.painterly.placement = parseStrokePlacement(args.strokes);
    } catch (const UsageError& bad) {
      throw UsageError(std::string("--strokes: ") + bad.what());
    }
  }
  if (given("--palette-from")) {
    // The style's strength stays when it has one (a preset, a file); else
    // the flag's own, which --set may still change.
    style.painterly.palette.image = args.paletteFrom;
    if (!style.painterly.palette.active()) style.painterly.palette.strength = kPaletteFromStrength;
  }
  if (given("--background")) {
    // The colour behind the drawing: pass one's background and the
    // painting's canvas; or none.
    e.transparentBackground = args.background == "transparent";
    if (!e.transparentBackground) {
      e.background = glm::vec3(parseVec3(args.background, "--background"));
      style.painterly.canvas = e.background;
    }
  }
  if (given("--width") || !style.hasSize) e.width = args.width;
  if (given("--height") || !style.hasSize) e.height = args.height;
  // The flags' values checked before --set's, so that an error names what
  // the user typed (a bad -k is an error about -k, not about --set).
  e.validate();
  style.painterly.validate();
  applyOverrides(style, args.sets);
  if (given("--seed")) style.painterly.seed = args.seed;
  e.validate();
  style.painterly.validate();
  resolvePalette(style.painterly.palette);  // a missing or unreadable image fails before any work
  return style;
}

int runRender(RenderArgs args) {
  const Aov aov = parseAov(args.aov);
  if (args.effect != "points" && args.effect != "normal" && args.effect != "painterly") {
    throw UsageError("unknown effect '" + args.effect + "': choose painterly, normal or points");
  }
  if (args.effect == "points" && aov != Aov::Color)
    throw UsageError("--aov needs --effect painterly or normal");
  if (args.effect == "points" && args.explain)
    throw UsageError(
        "--explain needs --effect painterly or normal (the points preview has no frame graph)");
  const Style style = resolveStyle(args);
  args.eibpr = style.eibpr;
  args.width = style.eibpr.width;
  args.height = style.eibpr.height;
  checkAovExtension(aov, args.output);
  if (args.eibpr.transparentBackground && aov == Aov::Color) checkAlphaOutput(args.output);
  checkImageOutputPath(args.output);  // before any work: a bad -o fails at once
  const auto t0 = app::Clock::now();
  InputCloud cloud = loadInputCloud(args, false, true);
  const std::uint64_t points = cloud.points();

  ContextOptions options;
  options.backend = app::chosenBackend(args.backend);
  auto context = createContext(options);
  Renderer renderer(*context);
  {
    const StepProgress step(
        cloud.streamed
            ? std::string("preparing the streamed cloud (its root node, upload)")
            : "preparing " + std::to_string(points) + " points (level of detail, upload)",
        false);
    cloud.into(renderer);  // the renderer keeps it: no copy
  }
  renderer.setUpAxis(parseUpAxis(args.upAxis));

  const Camera camera = placeCamera(args, style, renderer);
  cv::Mat image;
  if (args.effect == "points") {
    PointsSettings settings;
    settings.width = args.width;
    settings.height = args.height;
    settings.pointSizePixels = args.pointSize;
    settings.color = args.eibpr.color;
    settings.background = args.eibpr.background;
    settings.transparentBackground = args.eibpr.transparentBackground;
    image = renderer.renderPoints(camera, settings);
  } else {
    const bool painterly = args.effect == "painterly";
    const std::vector<Aov> aovs = aov == Aov::Color ? std::vector<Aov>{} : std::vector<Aov>{aov};
    // Tiled (print sizes), --stats times the one frame, pass by pass.
    const bool tiled = args.tileSize > 0 || renderer.shouldTile(args.eibpr);
    if ((tiled && args.stats) || args.explain) args.eibpr.profile = true;
    Frame frame;
    {
      const std::string what = tiled ? "frame in tiles" : "first frame";
      const StepProgress step(what + (painterly ? " (shaders, anchor frames)" : " (shaders)"),
                              false);
      frame = drawFrame(renderer, camera, args, style, aovs);
    }
    image = aov == Aov::Color ? frame.color : encodeAov(aov, frame.aovs.front().second);
    if (args.explain) printFrameGraph(frame.stats);
    if (args.stats && tiled) {
      // Tiled: no second frame (at print sizes it costs as much again);
      // these figures include the shaders' compilation.
      printStats(frame.stats);
    } else if (args.stats) {
      args.eibpr.profile = true;
      // A second, warm frame: shaders compiled, buffers sized.
      printStats(drawFrame(renderer, camera, args, style, {}).stats);
    }
  }
  writeImage(args.output, image);
  std::cerr << "pbpr-batch: wrote " << args.output << " (" << args.width << " x " << args.height
            << ", " << points << " points, " << context->info().backend << ", "
            << static_cast<long>(app::msSince(t0)) << " ms)\n";
  return app::kExitOk;
}

}  // namespace pbpr::cli
