// pbpr-bench: the paper's timing table, measured on this machine. This file
// holds the command line; measuring is in measure.cpp (and, for the scale
// rows' child processes, scale.cpp), reporting in report.cpp and plot.cpp.
//
//   pbpr-bench [INPUT...] [--data-dir DIR] [--no-data] [--width 512] [--height 512]
//              [--s 2.72] [--ssaa 1] [--frames 20] [--warmup 3] [--backend auto|egl|osmesa]
//              [--json]
//              [--scale LIST [--scale-raster]] [--scale-file] [--scale-only] [--plot FILE.png]
//              [--save-frames DIR] [--plot-from SAVED.json]
//              [--popping-frames 4 [--popping-input M]...]
//   pbpr-bench --soak N [INPUT] [--soak-rss-growth MIB] [--width W] [--height H] [--json]
//
// For each model (builtin:scene, the Stanford bunny from DIR/bunny_scans/bun.conf
// when present, then every INPUT) it renders pass one of the paper (E-IBPR,
// the "normal" effect) on a turntable camera and reports the median frame
// time and the median of each pass, for: the hybrid surface on the raster
// point path and on the compute point path (when the context has GL 4.3),
// the mesh-only surface and the plain splat baseline on the best path.
//
// Scale rows (--scale 1M,5M,20M, --scale-file; scale.h): builtin:dense:N,
// painterly, each in a child process of its own: the median frame, the
// first frame from the child's start, the peak RSS.
//
// --popping-frames N (popping.h): the level of detail's popping share on a
// dolly into builtin:dense:1M and the bunny (or --popping-input models).
//
// --load-input INPUT (load.h): INPUT written once as LAS and as LAZ, each
// loaded (M points/s) and its first frame drawn in a child process.
//
// --soak N (soak.h): N painterly turntable frames of one model (builtin:scene
// or INPUT), RSS and live GL objects at the start, middle and end; exit 1
// when GL objects or (beyond the bound) RSS grow from the middle to the end.
//
// Exit codes: 0 success, 1 runtime or input-data error (no GL context, an
// unreadable input), 2 usage error. Progress and notes go to stderr; stdout
// carries only the table (or, with --json, one JSON object).

#include <pbpr/error.h>
#include <pbpr/setting_names.h>
#include <pbpr/style.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "common/main.h"
#include "common/options.h"
#include "load.h"
#include "measure.h"
#include "popping.h"
#include "report.h"
#include "scale.h"
#include "scale_copc.h"
#include "soak.h"

namespace {

using namespace pbpr;
using namespace pbpr::bench;

// The camera path measurement's options.
void addPathOptions(CLI::App& program, Args& args) {
  app::addOption(program, "--path-frames", args.pathFrames,
                 "Frames of the camera path measurement: the warping error of pass one, anchored "
                 "and pixel strokes along --path-kind (0: skip)")
      ->check(CLI::Range(0, 3600));
  app::addOption(program, "--path-kind", args.pathKind,
                 "The measured path: dolly (the framing distance to a quarter of it) or orbit (3 "
                 "degrees a frame)")
      ->check(CLI::IsMember(pathKinds()));
  std::vector<std::string> grains = grainSpaceNames();
  grains.push_back("none");
  app::addOption(program, "--path-grain", args.pathGrain,
                 "The canvas grain of the path measurement's paintings: a grain space (auto: "
                 "surface on a path, screen, dynamic, surface) or none")
      ->check(CLI::IsMember(grains));
  program.add_option("--path-set", args.pathSets,
                     "A style override of the path measurement's paintings, KEY=VALUE as "
                     "pbpr-batch --set takes it (repeatable; applied after --path-grain)");
  app::addOption(program, "--path-style", args.pathStyle,
                 "The style of the path measurement's paintings, a built-in style or a preset "
                 "file (default: the default style; --path-grain and --path-set apply on it)");
}

void addOptions(CLI::App& program, Args& args, SoakArgs& soak) {
  FrameSettings& frame = args.frame;
  program.add_option("INPUT", args.inputs, "Further models: a file path or builtin:NAME each");
  app::addOption(program, "--data-dir", args.dataDir, "Folder with bunny_scans/bun.conf");
  program.add_flag("--no-data", args.noData,
                   "Skip the bunny (measure builtin:scene and INPUTs only)");
  app::addImageSizeOptions(program, frame.eibpr.width, frame.eibpr.height);
  app::addOption(program, "--s", frame.eibpr.bufferRatio,
                 "Buffer ratio s = screen / buffer size, every row (0: automatic)")
      ->check(CLI::Range(0.0f, 1000.0f));
  app::addOption(program, "--ssaa", frame.eibpr.ssaa, "Supersampling 1, 2 or 4, every row")
      ->check(CLI::IsMember({1, 2, 4}));
  app::addOption(program, "--frames", frame.frames, "Timed frames per row (one turntable turn)")
      ->check(CLI::Range(1, 100000));
  app::addOption(program, "--coherence-frames", args.coherenceFrames,
                 "Turntable frames of the painterly warping-error measurement (0: skip)")
      ->check(CLI::Range(0, 3600));
  addPathOptions(program, args);
  app::addOption(program, "--warmup", frame.warmup, "Untimed frames per row before the timed ones")
      ->check(CLI::Range(0, 100000));
  app::addBackendOption(program, frame.backend);
  program.add_flag("--json", args.json,
                   "One JSON object on stdout: {\"rows\": [...], \"machine\": {...}}");
  program.add_option("--scale", args.scale,
                     "Scale rows: builtin:dense:N for each N of the list (e.g. 1M,5M,20M; 100M "
                     "when asked), painterly, compute path, each in a child process: median "
                     "frame, first frame from the start, peak RSS");
  program.add_flag("--scale-raster", args.scaleRaster,
                   "Scale rows on the raster point path as well");
  program.add_flag("--scale-file", args.scaleFile,
                   "Also: builtin:dense:20M written once to a binary PLY (reused), its first frame "
                   "from the file, against the bunny's whole render (load bun.conf, first frame)");
  app::addOption(program, "--scale-file-points", args.scaleFilePoints,
                 "Points of the --scale-file PLY");
  app::addOption(program, "--scratch-dir", args.scratchDir, "Where the --scale-file PLY is kept");
  program
      .add_option("--scale-frames", args.scaleFrames,
                  "Timed frames of each scale row (default: --frames)")
      ->check(CLI::Range(1, 100000));
  program.add_flag("--scale-only", args.scaleOnly,
                   "Only the scale rows: not builtin:scene, the bunny's table rows or INPUTs");
  program.add_flag("--scale-force", args.scaleForce,
                   "Start scale rows even when they look larger than the free memory");
  program.add_option(
      "--save-frames", args.saveFrames,
      "Write each scale row's first frame as a PNG into this folder (made if missing)");
  program.add_option("--plot", args.plot,
                     "Draw the scale rows' frame and first-frame times against points (log axes) "
                     "into this PNG");
  CLI::Option* plotFrom = program.add_option(
      "--plot-from", args.plotFrom, "Measure nothing: draw --plot from a saved --json document");
  CLI::Option* soakFrames =
      app::addOption(program, "--soak", soak.frames,
                     "Soak instead of the table: N painterly turntable frames of one model "
                     "(builtin:scene or INPUT); RSS and live GL objects at the start, middle and "
                     "end; exit 1 when they grow from the middle to the end")
          ->check(CLI::Range(3, 100000000));
  app::addOption(program, "--soak-rss-growth", soak.rssGrowthBoundMiB,
                 "With --soak: the most the RSS may grow from the middle to the end, MiB")
      ->check(CLI::Range(0.0, 1e6));
  for (const char* other : {"--scale", "--scale-file", "--scale-only", "--plot", "--save-frames"})
    soakFrames->excludes(program.get_option(other));
  soakFrames->excludes(plotFrom);
}

// --scale-copc: the COPC rows instead of the table (scale_copc.h).
void addScaleCopcOptions(CLI::App& program, CopcScaleArgs& copc) {
  program.add_option("--scale-copc", copc.sizes,
                     "COPC rows instead of the table: builtin:dense:N for each N of the list "
                     "(e.g. 20M,200M) written once as COPC into --scratch-dir, then streamed in a "
                     "child process within --memory-limit: first frame, median frame, peak RSS");
  app::addOption(program, "--memory-limit", copc.memoryLimit,
                 "With --scale-copc: the streamed render's memory limit (2G, 512M, ...)");
}

// A scale row's child process: pbpr-bench run again with these (hidden).
void addChildOptions(CLI::App& program, ChildArgs& child) {
  child.spec.timedFrames = false;  // --child-timed turns the timed frames on
  program.add_option("--child-input", child.spec.input)->group("");
  program.add_option("--child-label", child.spec.label)->group("");
  program.add_option("--child-path", child.path)->group("");
  program.add_flag("--child-timed", child.spec.timedFrames)->group("");
  program.add_option("--child-save", child.spec.saveFrame)->group("");
  program.add_option("--child-spawn-ns", child.spawnNs)->group("");
  program.add_option("--child-memory-limit", child.spec.memoryLimit)->group("");
}

int runScaleCopcOnly(const Args& args, CopcScaleArgs copc) {
  copc.scratchDir = args.scratchDir;
  const std::vector<CopcScaleRow> rows = measureScaleCopc(copc, args.frame);
  if (args.json) {
    std::cout << nlohmann::json{{"scale_copc", scaleCopcJson(rows)}}.dump(2) << "\n";
  } else {
    printScaleCopc(rows, std::cout);
  }
  for (const CopcScaleRow& r : rows)
    if (!r.child.ok) return app::kExitRuntime;
  return app::kExitOk;
}

int runSoakOnly(const Args& args, const SoakArgs& soak) {
  if (args.inputs.size() > 1) throw UsageError("--soak runs one model: give at most one INPUT");
  const SoakResult r =
      runSoak(soak, args.frame, args.inputs.empty() ? std::string() : args.inputs.front());
  if (args.json) {
    std::cout << soakJson(r).dump(2) << "\n";
  } else {
    printSoak(r, std::cout);
  }
  for (const std::string& f : r.failures) std::cerr << kProgram << ": soak: " << f << "\n";
  return r.failures.empty() ? app::kExitOk : app::kExitRuntime;
}

// --path-set's overrides checked on the default style, the error naming
// --path-set where the style's names --set.
void checkPathSets(const std::vector<std::string>& sets) {
  try {
    Style style;
    applyOverrides(style, sets);
    style.painterly.validate();
    style.eibpr.validate();
  } catch (const UsageError& e) {
    const std::string what = e.what();
    const std::string set = "--set";
    throw UsageError(what.rfind(set, 0) == 0 ? "--path-set" + what.substr(set.size())
                                             : "--path-set: " + what);
  }
}

int run(const Args& args, const SoakArgs& soak, const PoppingArgs& popping, const LoadArgs& load,
        const CopcScaleArgs& copc) {
  if (soak.frames > 0) return runSoakOnly(args, soak);
  if (!copc.sizes.empty()) return runScaleCopcOnly(args, copc);
  if (!args.plotFrom.empty()) {
    replot(args);
    return app::kExitOk;
  }
  // Every option is checked before anything is measured.
  checkPathSets(args.pathSets);
  try {
    loadStyle(args.pathStyle);
  } catch (const Error& e) {
    throw UsageError(std::string("--path-style: ") + e.what());
  }
  const ScalePlan plan = planScale(args, !load.input.empty());
  const Measurements m = measure(args, plan);
  const std::optional<LoadComparison> loads = measureLoad(load, args);
  const std::vector<Popping> pops = measurePopping(popping, args);
  nlohmann::json j = reportJson(m, args, plan);
  j["popping"] = poppingJson(pops);
  j["load"] = loadJson(loads);
  if (!args.plot.empty()) writePlot(args.plot, j);
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    printReport(m, args, std::cout);
    printPopping(pops, std::cout);
    printLoad(loads, std::cout);
  }
  const bool loadFailed = loads && !loads->errors.empty();
  return m.scale.errors.empty() && !loadFailed ? app::kExitOk : app::kExitRuntime;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App program{"pbpr-bench: the paper's timing table (E-IBPR pass one) on this machine",
                   kProgram};
  pbpr::app::addVersionFlag(program);
  program.footer(
      std::string("Models: builtin:scene, the bunny (DIR/bunny_scans/bun.conf) unless --no-data, "
                  "then each INPUT.\n") +
      pbpr::app::kExitCodesFooter + "\n" + pbpr::app::kBackendFooter);
  Args args;
  SoakArgs soak;
  addOptions(program, args, soak);
  PoppingArgs popping;
  addPoppingOptions(program, popping);
  LoadArgs load;
  addLoadOptions(program, load);
  ChildArgs child;
  addChildOptions(program, child);
  CopcScaleArgs copc;
  addScaleCopcOptions(program, copc);
  pbpr::app::Manual manual;
  manual.description = {
      "pbpr-bench measures the paper's timing table on this machine through the public API: "
      "pass one (E-IBPR) frame times of each model, with the time of each pass, and with "
      "--scale the rows of large clouds (builtin:dense:N), each measured in a child process. "
      "It prints a table, or JSON with --json, and plots with --plot.",
      "The frames it renders are timed, so it is best run on an idle machine."};
  manual.environment = {{pbpr::app::kBackendVariable.first, pbpr::app::kBackendVariable.second},
                        {pbpr::app::kGlChecksVariable.first, pbpr::app::kGlChecksVariable.second}};
  manual.seeAlso = {"pbpr-batch(1)"};
  const auto body = [&] {
    if (!child.spec.input.empty()) return childMain(child, args.frame);
    return run(args, soak, popping, load, copc);
  };
  return pbpr::app::runMain(program, argc, argv, body, manual);
}
