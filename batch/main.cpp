// pbpr-batch: headless frames from the command line. This file wires the
// subcommands and holds the small ones (gl-info, convert); info and formats
// are in info.cpp, render in render.cpp, turntable in turntable.cpp, path
// and paths in path.cpp and path_templates.cpp (both sequences rendered by
// sequence.cpp), compare in compare.cpp.
//
//   pbpr-batch gl-info [--backend auto|egl|osmesa] [--json]
//   pbpr-batch info INPUT... [--denoise ...] [--json]
//   pbpr-batch formats [--json]
//   pbpr-batch render INPUT... -o FILE.png [--width W] [--height H] [--eye x,y,z]
//                     [--target x,y,z] [--up x,y,z] [--fov DEG] [--backend ...]
//   pbpr-batch turntable INPUT... -o DIR --frames N [...]
//   pbpr-batch path INPUT... --camera-path P.json -o DIR [--fps F] [--frames N | --duration S]
//   pbpr-batch paths turntable|dolly|crane|flyover INPUT... -o P.json
//   pbpr-batch convert INPUT... -o FILE.ply|FILE.las|FILE.laz|FILE.copc.laz [--point-format N]
//                      [--memory-limit 2G] [--denoise ...]
//   pbpr-batch compare A.png B.png [...]
//
// Exit codes: 0 success, 1 runtime or input-data error, 2 usage error. Logs
// and errors go to stderr; stdout carries only requested output.

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/palette.h>
#include <pbpr/renderer.h>
#include <pbpr/setting_names.h>
#include <pbpr/style.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "cli_util.h"
#include "common/gl_info_json.h"
#include "common/main.h"
#include "common/options.h"
#include "common/timing.h"
#include "compare.h"
#include "convert_copc.h"
#include "info.h"
#include "manual.h"
#include "path.h"
#include "render.h"
#include "turntable.h"

namespace {

using namespace pbpr;
using app::Complete;
using app::completions;
using cli::RenderArgs;
using cli::TurntableArgs;

struct GlInfoArgs {
  std::string backend;
  bool json = false;
};

int runGlInfo(const GlInfoArgs& args) {
  ContextOptions options;
  options.backend = app::chosenBackend(args.backend);
  auto context = createContext(options);
  const GlInfo info = context->info();
  if (args.json) {
    std::cout << app::toJson(info).dump(2) << "\n";
    return app::kExitOk;
  }
  std::cout << "backend: " << info.backend << "\n"
            << "GL_VENDOR: " << info.vendor << "\n"
            << "GL_RENDERER: " << info.renderer << "\n"
            << "GL_VERSION: " << info.version << "\n"
            << "GL_SHADING_LANGUAGE_VERSION: " << info.glslVersion << "\n"
            << "core profile: " << (info.coreProfile ? "yes" : "no") << "\n"
            << "compute shaders (4.3): " << (info.hasCompute ? "yes" : "no") << "\n";
  return app::kExitOk;
}

struct ConvertArgs {
  cli::InputArgs input;
  std::string output;
  std::string pointFormat = "auto";  ///< LAS/LAZ: auto, 1, 3, 6 or 7
  std::string memoryLimit;           ///< COPC output: the octree build's limit (convert_copc.h)
};

bool endsWithLower(const std::string& path, const std::string& end) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name.size() >= end.size() && name.compare(name.size() - end.size(), end.size(), end) == 0;
}

// Writes the cloud as the output's extension asks: binary PLY, LAS or LAZ.
// Returns what the log line says of the format.
std::string writeConverted(const ConvertArgs& args, const PointCloud& cloud,
                           const LoadReport& report) {
  if (endsWithLower(args.output, ".ply")) {
    writePointCloudPly(args.output, cloud);
    return "binary PLY";
  }
  LasWriteOptions options;
  options.pointFormat = args.pointFormat == "auto" ? 0 : std::stoi(args.pointFormat);
  cli::keepLasQuantization(report, options);
  writePointCloudLas(args.output, cloud, options);
  return endsWithLower(args.output, ".laz") ? "LAZ" : "LAS";
}

// Loads (and, when asked, denoises) the inputs and writes them as one file:
// binary PLY (e.g. a large builtin:dense cloud as a file, to time reading
// it back), LAS, or LAZ (any input compressed).
int runConvert(ConvertArgs args) {
  const bool ply = endsWithLower(args.output, ".ply");
  if (cli::isCopcOutput(args.output))
    return cli::runConvertCopc(args.input, args.output, args.memoryLimit);
  if (!ply && !endsWithLower(args.output, ".las") && !endsWithLower(args.output, ".laz"))
    throw UsageError(args.output +
                     ": convert writes binary PLY, LAS or LAZ: use .ply, .las or .laz");
  if (ply && args.pointFormat != "auto")
    throw UsageError("--point-format " + args.pointFormat + ": PLY output has no point format " +
                     "(it is for .las and .laz)");
  // The folder is checked before the work: a bad -o fails at once.
  const std::filesystem::path out(args.output);
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(args.output + ": folder " + dir.string() + " does not exist");
  const auto t0 = app::Clock::now();
  args.input.samplingInterval = false;  // a point file does not keep it
  LoadReport report;
  const PointCloud cloud = cli::loadFromArgs(args.input, &report);
  const double loadMs = app::msSince(t0);
  const std::string format = writeConverted(args, cloud, report);
  std::error_code sizeError;
  const auto bytes = std::filesystem::file_size(args.output, sizeError);
  std::cerr << "pbpr-batch: wrote " << args.output << " (" << format << ", " << cloud.size()
            << " points" << (cloud.hasColor() ? ", colour" : "")
            << (cloud.hasIntensity() ? ", intensity" : "") << ", "
            << (sizeError ? 0 : bytes / 1000000) << " MB; loading " << static_cast<long>(loadMs)
            << " ms, writing " << static_cast<long>(app::msSince(t0) - loadMs) << " ms)\n";
  return app::kExitOk;
}

std::string shortNumber(float v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", static_cast<double>(v));
  return text;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// --memory-limit: a streamed input's (pbpr/stream.h).
void addMemoryLimitOption(CLI::App& cmd, RenderArgs& render) {
  cmd.add_option("--memory-limit", render.memoryLimit,
                 "A streamed input's memory (one .copc.laz: its nodes are read as frames need "
                 "them): what the nodes in memory and the frame's copies may take, e.g. 2G or "
                 "512M (default: half the memory available)")
      ->check(completions(Complete::Nothing));
}

// --up-axis: which world axis is up on screen (render, turntable and path:
// the default camera, the turn, the key light; paths: the keys).
void addUpAxisOption(CLI::App& cmd, std::string& upAxis) {
  app::addOption(cmd, "--up-axis", upAxis,
                 "The world axis up on screen (the default camera's, the turn's, the key "
                 "light's): auto (the data's: a Gaussian splat capture's is found from its "
                 "surfaces, else +y), +x, -x, +y, -y, +z or -z")
      ->check(CLI::IsMember(upAxisNames()))
      ->check(completions(upAxisNames()));
}

// The style and what changes it: --style, --palette-from, --set.
void addStyleOptions(CLI::App& cmd, RenderArgs& render) {
  const auto option = [&cmd](const std::string& name, auto& value, const std::string& help) {
    return app::addOption(cmd, name, value, help);
  };
  option("--style", render.style,
         "A built-in style (" + joinNames(builtinStyleNames()) + ") or a JSON preset file")
      ->check(completions(builtinStyleNames(), Complete::Files));
  option("--palette-from", render.paletteFrom,
         "Pull the strokes' colours toward the main colours of this image (a painting; or a "
         "built-in exemplar: " +
             joinNames(builtinPaletteNames()) +
             "): the style key painterly.palette.image, with strength " +
             shortNumber(kPaletteFromStrength) +
             " unless the style sets one (painterly.palette.strength, .colors, .keep_value)")
      ->check(completions(builtinPaletteNames(), Complete::Files));
  cmd.add_option("--set", render.sets,
                 "Override a style key: KEY=VALUE, e.g. painterly.layers=3 (repeatable)")
      ->check(completions(Complete::Nothing));
}

// Options that mean the same in render and turntable.
void addFrameOptions(CLI::App& cmd, RenderArgs& render) {
  const auto option = [&cmd](const std::string& name, auto& value, const std::string& help) {
    return app::addOption(cmd, name, value, help);
  };
  EibprSettings& e = render.eibpr;
  app::addImageSizeOptions(cmd, render.width, render.height);
  option("--fov", render.fov, "Vertical field of view in degrees")
      ->check(CLI::Range(0.01f, 179.0f));
  option("--effect", render.effect,
         "painterly (strokes over pass one), normal (E-IBPR, shaded) or points (plain GL points)")
      ->check(completions({"painterly", "normal", "points"}));
  option("-s,--buffer-ratio", e.bufferRatio,
         "Buffer ratio s = screen / buffer size (0: automatic, hole-free for the density)");
  option("--gamma", e.gamma, "Depth threshold, world units (0: gamma-factor x sampling interval)");
  option("--gamma-factor", e.gammaFactor, "Automatic gamma in sampling intervals");
  option(
      "-k,--neighbourhood", e.neighbourhood,
      "PCA neighbourhood k x k: 0 chooses it per pixel from the data (default), 1, 3, 5, 7 fix it")
      ->check(completions({"0", "1", "3", "5", "7"}));
  option("--tau", e.edgeTau, "Edges: |n.v| below tau get splats");
  option("--ssaa", e.ssaa,
         "Supersampling 1 (off), 2 or 4: drawn N x N larger, reduced in linear light")
      ->check(completions({"1", "2", "4"}));
  option("--normals", render.normals,
         "Normal estimate: pca, average, or file (the cloud's own: PLY nx ny nz, PCD normal_x ...)")
      ->check(completions(normalModeNames()));
  option("--surface", render.surface, "hybrid (mesh + edge splats), mesh, or splats (every point)")
      ->check(completions(surfaceModeNames()));
  option("--light", render.light,
         "key (a light fixed in the world: shading holds still as the camera moves) or headlight")
      ->check(completions(lightModeNames()));
  option("--color", render.color,
         "What colours the points: auto (rgb, else intensity, else the material), rgb, "
         "intensity, elevation, classification (ASPRS), scan, normal or material")
      ->check(completions(colorModeNames()));
  option("--colormap", render.colormap,
         "Colour map of intensity and elevation: turbo, viridis, inferno, magma, plasma, "
         "cividis, grey... (OpenCV's)")
      ->check(completions(colormapNames()));
  option("--color-range", render.colorRange,
         "The map's range as percentiles LOW,HIGH of the cloud's values (robust to outliers)")
      ->check(completions(Complete::Nothing));
  option("--color-values", render.colorValues,
         "The map's range as absolute values MIN,MAX instead (0,0: the percentiles)")
      ->check(completions(Complete::Nothing));
  option("--elevation-axis", render.elevationAxis, "The up axis of --color elevation: x, y or z")
      ->check(completions(elevationAxisNames()));
  option("--point-path", render.pointPath,
         "Point passes: auto, raster (GL 3.3) or compute (GL 4.3)")
      ->check(completions(pointPathNames()));
  option("--point-budget", e.pointBudget,
         "At most this many points a frame (-1: automatic, from the buffer size; 0: every point)");
  option("--strokes", render.strokes,
         "Stroke placement (the style key painterly.placement): anchored (to the points: "
         "strokes hold still as the camera moves) or pixels (the paper's, one per buffer cell)")
      ->check(completions(strokePlacementNames()));
  cmd.add_option("--background", render.background,
                 "The colour behind the drawing, R,G,B in 0..1 (pass one's background and the "
                 "painting's canvas), or transparent: RGBA PNG or TIFF, alpha 0 where nothing is "
                 "drawn (style key eibpr.transparent_background)")
      ->check(pbpr::cli::backgroundValidator())
      ->check(completions({"transparent"}));
  option("--tile-size", render.tileSize,
         "Draw in tiles of N pixels a side (and a margin), stitched; at least 16, at most the "
         "image's larger side (a larger N is one tile of the image); 0: only images beyond the "
         "GL context's render targets, or whose targets in one piece would take over 1 GiB, "
         "in tiles as large as those allow")
      ->check(CLI::Range(0, pbpr::kMaxImageSize))
      ->check(completions(Complete::Nothing));
  addStyleOptions(cmd, render);
  option("--seed", render.seed, "Seed of the strokes' jitter and placement");
  addMemoryLimitOption(cmd, render);
  addUpAxisOption(cmd, render.upAxis);
  render.cmd = &cmd;
}

/// `pbpr-batch render`: its options, into `render`.
CLI::App* addRenderCommand(CLI::App& program, RenderArgs& render) {
  CLI::App* renderCmd =
      program.add_subcommand("render", "Render one frame of INPUT to an image file");
  pbpr::cli::addInputOptions(*renderCmd, render.input);
  renderCmd->add_option("-o,--output", render.output, "Output image (.png)")->required();
  renderCmd
      ->add_option("--eye", render.eye,
                   "Camera position x,y,z (default: the cloud's dense part fitted to the image)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd
      ->add_option("--target", render.target,
                   "Point looked at x,y,z (default: the framing sphere's centre)")
      ->check(pbpr::cli::vec3Validator());
  renderCmd->add_option("--up", render.up, "Up vector x,y,z (default: 0,1,0)")
      ->check(pbpr::cli::vec3Validator());
  pbpr::app::addOption(*renderCmd, "--point-size", render.pointSize,
                       "Point size in pixels (--effect points)")
      ->check(CLI::Range(0.1f, 256.0f));
  pbpr::app::addOption(
      *renderCmd, "--aov", render.aov,
      "What -o receives: color, normal (16-bit PNG, RGB = (n+1)/2), depth (32-bit float TIFF), "
      "e1 (16-bit PNG), count (16-bit PNG)")
      ->check(pbpr::app::completions(pbpr::aovNames()));
  addFrameOptions(*renderCmd, render);
  renderCmd->add_flag("--stats", render.stats,
                      "Print s, gamma, the point path and the frame time on stderr");
  renderCmd->add_flag("--explain", render.explain,
                      "Print the frame as its graph ran it on stderr: the passes in order, what "
                      "each read and wrote, its time, what was dropped");
  pbpr::app::addBackendOption(*renderCmd, render.backend);

  return renderCmd;
}

/// The options of a sequence (turntable and path), into `sequence`.
void addSequenceOptions(CLI::App& cmd, pbpr::cli::SequenceArgs& sequence,
                        const std::string& fpsHelp) {
  cmd.add_option("--aov", sequence.aovs,
                 "Also write AOV sequences: normal, depth, e1, count (repeatable; e.g. "
                 "depth_0000.tiff)")
      ->check(pbpr::app::completions({"normal", "depth", "e1", "count"}));
  cmd.add_option("--video", sequence.video,
                 "Also encode the frames as a video (.mp4 or .avi, OpenCV VideoWriter)");
  pbpr::app::addOption(cmd, "--fps", sequence.fps, fpsHelp)->check(pbpr::cli::fpsValidator());
  cmd.add_option("--contact-sheet", sequence.contactSheet,
                 "Also write the frames as a grid in one PNG");
  cmd.add_option("--frames-range", sequence.framesRange,
                 "Only frames A up to (not including) B: A:B")
      ->check(pbpr::app::completions(pbpr::app::Complete::Nothing));
  cmd.add_option(
         "--shard", sequence.shard,
         "Shard I/N renders frames f with f mod N = I; auto/N reads I from SLURM_ARRAY_TASK_ID or "
         "JOB_COMPLETION_INDEX")
      ->check(pbpr::app::completions(pbpr::app::Complete::Nothing));
  cmd.add_flag("--resume", sequence.resume,
               "Skip frames already complete (same settings), render the rest");
  cmd.add_flag("-q,--quiet", sequence.quiet, "No progress on stderr");
}

/// `pbpr-batch turntable`: its options, into `turn` (a frame's) and
/// `turntable` (the sequence's).
CLI::App* addTurntableCommand(CLI::App& program, RenderArgs& turn, TurntableArgs& turntable) {
  CLI::App* turntableCmd = program.add_subcommand(
      "turntable",
      "Render a turntable sequence of INPUT into a folder: frames, manifest, sheet, video");
  pbpr::cli::addInputOptions(*turntableCmd, turn.input);
  turntableCmd
      ->add_option("-o,--output", turntable.sequence.outputDir,
                   "Output folder (created): frame_0000.png, ..., run.json")
      ->required()
      ->check(pbpr::app::completions(pbpr::app::Complete::Folders));
  pbpr::app::addOption(*turntableCmd, "--frames", turntable.frames, "Frames in one turn");
  pbpr::app::addOption(*turntableCmd, "--axis", turntable.axis,
                       "Axis of the turn: x, y or z (up on screen; default: the up axis)")
      ->check(pbpr::app::completions({"x", "y", "z"}));
  pbpr::app::addOption(*turntableCmd, "--elevation", turntable.elevation,
                       "Camera elevation above the turn's plane, degrees");
  pbpr::app::addOption(*turntableCmd, "--distance", turntable.distance,
                       "Camera distance from the centre: auto (frames the cloud) or D")
      ->check(pbpr::app::completions({"auto"}));
  addSequenceOptions(*turntableCmd, turntable.sequence,
                     "Frames per second of the video (above 0, at most 1000)");
  addFrameOptions(*turntableCmd, turn);
  pbpr::app::addBackendOption(*turntableCmd, turn.backend);

  return turntableCmd;
}

/// `pbpr-batch path`: its options, into `frame` (a frame's) and `path`
/// (the sequence's and the path's).
CLI::App* addPathCommand(CLI::App& program, RenderArgs& frame, pbpr::cli::PathArgs& path) {
  CLI::App* pathCmd = program.add_subcommand(
      "path",
      "Render INPUT along a camera path (a JSON file of keyframes, docs/camera-paths.md) into a "
      "folder: frames, manifest, sheet, video");
  pbpr::cli::addInputOptions(*pathCmd, frame.input);
  pathCmd->add_option("--camera-path", path.cameraPath, "The camera path file (.json)")
      ->required()
      ->check(pbpr::app::completions(pbpr::app::Complete::Files));
  pathCmd
      ->add_option("-o,--output", path.sequence.outputDir,
                   "Output folder (created): frame_0000.png, ..., run.json")
      ->required()
      ->check(pbpr::app::completions(pbpr::app::Complete::Folders));
  path.sequence.fps = 24.0;
  CLI::Option* frames = pathCmd->add_option(
      "--frames", path.frames,
      "Frames along the whole path (default: round(duration x fps)); the first is the first "
      "key, the last the last key");
  frames->check(pbpr::app::completions(pbpr::app::Complete::Nothing));
  pathCmd
      ->add_option("--duration", path.duration,
                   "Seconds of the sequence at --fps (default: the path's own duration)")
      ->excludes(frames)
      ->check(pbpr::app::completions(pbpr::app::Complete::Nothing));
  addSequenceOptions(*pathCmd, path.sequence,
                     "Frames per second of the video and of the path: round(duration x fps) "
                     "frames (above 0, at most 1000)");
  addFrameOptions(*pathCmd, frame);
  pbpr::app::addBackendOption(*pathCmd, frame.backend);
  return pathCmd;
}

/// `pbpr-batch paths`: its options, into `templ`.
CLI::App* addPathsCommand(CLI::App& program, pbpr::cli::PathTemplateArgs& templ) {
  CLI::App* pathsCmd = program.add_subcommand(
      "paths",
      "Write a camera path of INPUT to start from: turntable, dolly, crane or flyover "
      "(docs/camera-paths.md)");
  pathsCmd->add_option("kind", templ.kind, "turntable, dolly, crane or flyover")
      ->required()
      ->check(CLI::IsMember(pbpr::cli::pathTemplateKinds()));
  pbpr::cli::addInputOptions(*pathsCmd, templ.input);
  pathsCmd->add_option("-o,--output", templ.output, "The camera path file to write (.json)")
      ->required();
  pbpr::app::addOption(*pathsCmd, "--keys", templ.keys,
                       "Keys of the path (0: the kind's own: 9, 2, 5 and 3)");
  pbpr::app::addOption(*pathsCmd, "--duration", templ.duration,
                       "Seconds from the first key to "
                       "the last");
  pbpr::app::addOption(*pathsCmd, "--fov", templ.fov, "Vertical field of view of the keys, degrees")
      ->check(CLI::Range(0.01f, 179.0f));
  pbpr::app::addOption(*pathsCmd, "--aspect", templ.aspect,
                       "Width / height of the frames the path is for (framing distance)");
  addUpAxisOption(*pathsCmd, templ.upAxis);
  pathsCmd
      ->add_option("--style", templ.style,
                   "The style the path file names: a built-in style (" +
                       joinNames(builtinStyleNames()) +
                       ") or a JSON preset file (default: film for dolly, crane and flyover, "
                       "none for a turntable)")
      ->check(pbpr::app::completions(builtinStyleNames(), pbpr::app::Complete::Files));
  return pathsCmd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App program{"pbpr-batch: headless point-based painterly rendering (libpbpr)", "pbpr-batch"};
  pbpr::app::addVersionFlag(program);
  program.require_subcommand(1);
  program.footer(std::string(pbpr::app::kExitCodesFooter) + "\n" + pbpr::app::kBackendFooter);

  GlInfoArgs glInfo;
  CLI::App* glInfoCmd =
      program.add_subcommand("gl-info", "Print the GL backend, vendor, renderer and versions");
  pbpr::app::addBackendOption(*glInfoCmd, glInfo.backend);
  glInfoCmd->add_flag("--json", glInfo.json, "One JSON object on stdout");

  cli::InfoArgs info;
  CLI::App* infoCmd = program.add_subcommand(
      "info", "Load INPUT... and describe it: points, scans, bounds, sampling interval");
  pbpr::cli::addInputOptions(*infoCmd, info.input);
  infoCmd->add_flag("--json", info.json, "One JSON object on stdout");

  cli::FormatsArgs formatsArgs;
  CLI::App* formatsCmd = program.add_subcommand(
      "formats",
      "Print the file formats libpbpr knows: extensions, probe, readers, what they hold");
  formatsCmd->add_flag("--json", formatsArgs.json, "One JSON array on stdout");

  RenderArgs render;
  addRenderCommand(program, render);  // the default command: runRender below

  RenderArgs turn;
  TurntableArgs turntable;
  CLI::App* turntableCmd = addTurntableCommand(program, turn, turntable);

  RenderArgs pathFrame;
  cli::PathArgs path;
  CLI::App* pathCmd = addPathCommand(program, pathFrame, path);
  cli::PathTemplateArgs pathTemplate;
  CLI::App* pathsCmd = addPathsCommand(program, pathTemplate);

  ConvertArgs convert;
  CLI::App* convertCmd = program.add_subcommand("convert",
                                                "Load INPUT... (merged, optionally denoised) and "
                                                "write one binary PLY, LAS, LAZ or COPC file");
  pbpr::cli::addInputOptions(*convertCmd, convert.input);
  convertCmd
      ->add_option("-o,--output", convert.output,
                   "Output file: .ply (binary little-endian, x y z float, or double for "
                   "geo-referenced clouds, red green blue, intensity and normals when present, "
                   "a splat capture's Gaussians as 3DGS properties), .las or "
                   ".laz (LASzip-compressed), .copc.laz (COPC 1.0: an octree of LAZ chunks, "
                   "docs/input.md)")
      ->required();
  convertCmd
      ->add_option("--point-format", convert.pointFormat,
                   "LAS/LAZ point format: auto (3 with colour, 1 without; 7 or 6 for classes "
                   "above 31), 1, 3 (LAS 1.2), 6 or 7 (LAS 1.4)")
      ->check(CLI::IsMember({"auto", "1", "3", "6", "7"}))
      ->check(completions({"auto", "1", "3", "6", "7"}));
  convertCmd->add_option("--memory-limit", convert.memoryLimit,
                         "COPC output (.copc.laz): memory the octree build may hold (2G, 512M; "
                         "default half the memory available); beyond it, it sorts the points "
                         "through temporary files beside the output");

  pbpr::cli::CompareArgs compare;
  CLI::App* compareCmd = program.add_subcommand(
      "compare", "Compare two images: PSNR, SSIM, max and mean absolute difference, a diff image");
  pbpr::cli::addCompareOptions(*compareCmd, compare);

  const auto body = [&] {
    if (*glInfoCmd) return runGlInfo(glInfo);
    if (*infoCmd) return cli::runInfo(info);
    if (*formatsCmd) return cli::runFormats(formatsArgs);
    if (*compareCmd) return pbpr::cli::runCompare(compare);
    if (*convertCmd) return runConvert(convert);
    if (*turntableCmd) return pbpr::cli::runTurntable(turn, turntable);
    if (*pathCmd) return pbpr::cli::runPath(pathFrame, path);
    if (*pathsCmd) return pbpr::cli::runPathTemplate(pathTemplate);
    return pbpr::cli::runRender(render);
  };
  return pbpr::app::runMain(program, argc, argv, body, pbpr::cli::batchManual());
}
