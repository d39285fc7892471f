// The sequence engine of pbpr-batch turntable and path (sequence.h): the run
// (its options checked before any work, the manifest, the frame loop that
// stops cleanly between frames, the sheet and video of a whole sequence) and
// its helpers: shards and frame ranges, progress on stderr, stop signals,
// frame names. The files it writes besides the frames are made in
// turntable_files.cpp.

#include "sequence.h"

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/version.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <utility>

#include "common/gl_info_json.h"
#include "common/main.h"
#include "common/options.h"
#include "common/sequence_names.h"
#include "common/timing.h"
#include "step_progress.h"
#include "turntable_files.h"

namespace pbpr::cli {
namespace {

namespace fs = std::filesystem;

bool parseInt(const std::string& s, int& out) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = std::stoi(s);
  return true;
}

/// Shard I of N: renders the frames f with f mod N = I.
struct Shard {
  int index = 0;
  int count = 1;
};

// "I/N" or "auto/N" (I from SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX).
Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parseInt(text.substr(slash + 1), s.count) || s.count < 1) {
    throw UsageError("--shard expects I/N or auto/N with N >= 1, got '" + text + "'");
  }
  const std::string first = text.substr(0, slash);
  if (first == "auto") {
    const char* names[] = {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"};
    for (const char* name : names) {
      const char* v = std::getenv(name);
      if (v != nullptr && *v != '\0') {
        if (!parseInt(v, s.index))
          throw UsageError(std::string(name) + "='" + v + "' is not a shard index");
        if (s.index >= s.count) {
          throw UsageError(std::string(name) + "=" + v + " is not below the shard count " +
                           std::to_string(s.count));
        }
        return s;
      }
    }
    throw UsageError("--shard auto/N: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set");
  }
  if (!parseInt(first, s.index) || s.index >= s.count) {
    throw UsageError("--shard " + text + ": I must be 0 to N-1");
  }
  return s;
}

// "A:B", frames A (inclusive) to B (exclusive), clamped to [0, frames).
std::pair<int, int> parseFrameRange(const std::string& text, int frames) {
  const std::size_t colon = text.find(':');
  int a = 0;
  int b = frames;
  if (colon == std::string::npos || (colon > 0 && !parseInt(text.substr(0, colon), a)) ||
      (colon + 1 < text.size() && !parseInt(text.substr(colon + 1), b))) {
    throw UsageError("--frames-range expects A:B (frames A up to, not including, B), got '" + text +
                     "'");
  }
  if (a >= b || a >= frames) {
    throw UsageError("--frames-range " + text + " holds no frame of 0.." +
                     std::to_string(frames - 1));
  }
  return {a, std::min(b, frames)};
}

/// Progress on stderr: a live bar on a terminal, plain periodic lines
/// otherwise, nothing when quiet.
class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) == 1) {}

  void update(int done, int rendered, double seconds) {
    if (quiet_) return;
    const double fps = seconds > 0.0 ? rendered / seconds : 0.0;
    const double eta = fps > 0.0 ? (total_ - done) / fps : 0.0;
    if (tty_) {
      const int width = 30;
      const int filled = total_ > 0 ? width * done / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d frames, %.1f fps, ETA %.0f s   ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                   total_, fps, eta);
      std::fflush(stderr);
    } else if (lastPrint_ < 0.0 || seconds - lastPrint_ >= 2.0 || done == total_) {
      std::fprintf(stderr, "pbpr-batch: %d/%d frames, %.1f fps, ETA %.0f s\n", done, total_, fps,
                   eta);
      lastPrint_ = seconds;
    }
  }

  void finish(int done, int rendered, double seconds) {
    if (quiet_) return;
    if (tty_) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "pbpr-batch: %d/%d frames done (%d rendered) in %.1f s\n", done, total_,
                 rendered, seconds);
  }

 private:
  int total_;
  bool quiet_;
  bool tty_;
  double lastPrint_ = -1.0;
};

// SIGINT and SIGTERM set a flag instead of killing the process, so that a
// frame is never left half-written; the loop checks it between frames.
std::atomic<int> gStopSignal{0};

extern "C" void onStopSignal(int sig) {
  gStopSignal.store(sig);
}

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = &onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

fs::path colorPath(const fs::path& dir, int frame) {
  return dir / app::sequenceFrameName(frame);
}

// An AOV's frame: depth_0000.tiff, normal_0000.png, ...
fs::path aovPath(const fs::path& dir, Aov aov, int frame) {
  return dir / app::sequenceFileName(std::string(toString(aov)).c_str(), frame,
                                     aov == Aov::Depth ? ".tiff" : ".png");
}

// A frame counts as complete when it is an image OpenCV reads at the right size.
bool frameComplete(const fs::path& path, int width, int height) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const cv::Mat img = tryReadImage(path.string(), cv::IMREAD_UNCHANGED);
  return !img.empty() && img.cols == width && img.rows == height;
}

// What a run does, from its options, all checked before any work.
struct Plan {
  int frames = 1;
  std::vector<Aov> aovs;  ///< besides the colour frames
  Shard shard;
  std::pair<int, int> range;
  std::vector<int> mine;  ///< this run's frames: the range, thinned to the shard
  Style style;
  int width = 0;
  int height = 0;
};

Plan planRun(RenderArgs& args, const SequenceArgs& t, const FrameSource& source,
             const std::string& command) {
  if (!(t.fps > 0.0 && t.fps <= kMaxFps))
    throw UsageError("--fps must be above 0 and at most 1000, got " + std::to_string(t.fps));
  Plan plan;
  plan.frames = source.frames;
  if (args.effect != "painterly" && args.effect != "normal") {
    throw UsageError(command + " --effect must be painterly or normal, got '" + args.effect + "'");
  }
  for (const std::string& name : t.aovs) {
    const Aov aov = parseAov(name);
    if (aov == Aov::Color) continue;  // the frames themselves
    plan.aovs.push_back(aov);
  }
  if (!t.shard.empty()) plan.shard = parseShard(t.shard);
  plan.range = t.framesRange.empty() ? std::pair<int, int>{0, plan.frames}
                                     : parseFrameRange(t.framesRange, plan.frames);
  plan.style = resolveStyle(args);
  // Every frame of a sequence, alone or in a shard, resolves the grain alike.
  plan.style.painterly.post = plan.style.painterly.post.resolvedForSequence();
  args.eibpr = plan.style.eibpr;
  if (args.eibpr.transparentBackground && !t.video.empty()) {
    throw UsageError(t.video +
                     ": a video holds no alpha, and --background transparent draws "
                     "none: drop --video (the frames are RGBA PNG), or give --background a colour");
  }
  plan.width = plan.style.eibpr.width;
  plan.height = plan.style.eibpr.height;
  for (int f = plan.range.first; f < plan.range.second; ++f) {
    if (f % plan.shard.count == plan.shard.index) plan.mine.push_back(f);
  }
  return plan;
}

// The output folder: created, and proven writable before any rendering;
// the video's and the contact sheet's paths checked too.
void checkOutputs(const SequenceArgs& t) {
  // The video's format first: a usage error makes no folder.
  if (!t.video.empty()) {
    const std::string ext = lowerExtension(t.video);
    if (ext != ".mp4" && ext != ".avi") throw UsageError(t.video + ": --video writes .mp4 or .avi");
  }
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
    checkImageOutputPath(
        (fs::path(t.video).parent_path() / "probe.png").string());  // its folder exists, writable
  }
  if (!t.contactSheet.empty()) checkImageOutputPath(t.contactSheet);
}

// run.json, or run-I-of-N.json for a shard, run-frames-A-B.json for a range.
std::string manifestName(const Plan& plan, const SequenceArgs& t) {
  if (plan.shard.count > 1) {
    return "run-" + std::to_string(plan.shard.index) + "-of-" + std::to_string(plan.shard.count) +
           ".json";
  }
  if (!t.framesRange.empty()) {
    return "run-frames-" + std::to_string(plan.range.first) + "-" +
           std::to_string(plan.range.second) + ".json";
  }
  return "run.json";
}

// The manifest this run starts from: what the frames depend on (not which of
// them this run renders) and its hash; with --resume, the frame times of
// earlier runs, which must have had the same settings.
nlohmann::json startManifest(const fs::path& path, const RenderArgs& args, const SequenceArgs& t,
                             const FrameSource& source, const Plan& plan) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const std::string& in : args.input.inputs) {
    inputs.push_back(
        {{"input", in},
         {"hash", isBuiltinInput(in) ? "fnv1a64:" + textHash(in) : "fnv1a64:" + fileHash(in)}});
  }
  nlohmann::json settings = source.settings;
  settings.update({{"inputs", inputs},
                   {"denoise", args.input.denoise},
                   {"width", plan.width},
                   {"height", plan.height},
                   {"effect", args.effect},
                   {"up_axis", args.upAxis},
                   {"aovs", t.aovs},
                   {"style", nlohmann::json::parse(toJson(plan.style))}});
  const std::string settingsHash = textHash(settings.dump());
  nlohmann::json manifest;
  if (fs::exists(path)) {
    try {
      std::ifstream in(path);
      manifest = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw Error(path.string() + ": not a readable manifest (" + e.what() + ")");
    }
    if (t.resume && manifest.value("settings_hash", std::string()) != settingsHash) {
      throw Error(t.outputDir + ": its frames were rendered with other settings (" + path.string() +
                  "): use another folder, or remove it to start again");
    }
  }
  if (!t.resume || !manifest.is_object()) manifest = nlohmann::json::object();
  manifest["program"] = std::string("pbpr-batch ") + kVersionString;
  manifest["settings"] = settings;
  manifest["settings_hash"] = settingsHash;
  manifest["seed"] = plan.style.painterly.seed;
  manifest["shard"] = {{"index", plan.shard.index}, {"count", plan.shard.count}};
  manifest["frames_range"] = {plan.range.first, plan.range.second};
  manifest["frames_of_this_run"] = plan.mine;
  if (!manifest.contains("frame_ms")) manifest["frame_ms"] = nlohmann::json::object();
  manifest["status"] = "running";
  manifest.erase("error");  // an earlier run's failure
  return manifest;
}

// The whole sequence's contact sheet and video, once every frame of it is
// there (made by the run that completes it, e.g. the last shard).
void writeSequence(const SequenceArgs& t, const Plan& plan) {
  std::vector<std::string> all;
  for (int f = 0; f < plan.frames; ++f) {
    const fs::path path = colorPath(t.outputDir, f);
    if (frameComplete(path, plan.width, plan.height)) all.push_back(path.string());
  }
  const bool whole = static_cast<int>(all.size()) == plan.frames;
  if (!t.contactSheet.empty()) {
    if (whole) {
      const int columns =
          std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(plan.frames)))));
      writeImage(t.contactSheet, contactSheet(all, columns, std::min(plan.width, 160)));
      if (!t.quiet) std::cerr << "pbpr-batch: contact sheet " << t.contactSheet << "\n";
    } else {
      std::cerr << "pbpr-batch: no contact sheet yet: " << all.size() << " of " << plan.frames
                << " frames are in " << t.outputDir
                << " (it is made by the run that completes the sequence)\n";
    }
  }
  if (!t.video.empty()) {
    if (whole) {
      writeVideo(all, t.video, t.fps);
      if (!t.quiet)
        std::cerr << "pbpr-batch: video " << t.video << " (OpenCV VideoWriter, " << t.fps
                  << " fps)\n";
    } else {
      std::cerr << "pbpr-batch: no video yet: " << all.size() << " of " << plan.frames
                << " frames are in " << t.outputDir << "\n";
    }
  }
}

// The frames, the manifest after each, the sheet and video: the run once its
// options and folder are checked.
int renderSequence(const RenderArgs& args, const SequenceArgs& t, const FrameSource& source,
                   const Plan& plan, const fs::path& manifestPath, nlohmann::json& manifest) {
  const fs::path dir(t.outputDir);
  InputCloud cloud = loadInputCloud(args, t.quiet, !t.quiet);
  ContextOptions options;
  options.backend = app::chosenBackend(args.backend);
  auto context = createContext(options);
  manifest["renderer"] = app::toJson(context->info());
  // From the manifest's first "running" on, a stop signal ends the run
  // with the manifest "interrupted", during the preparation too.
  installStopHandlers();
  writeJsonAtomically(manifestPath, manifest);
  Renderer renderer(*context);
  {
    const StepProgress step(
        cloud.streamed
            ? std::string("preparing the streamed cloud (its root node, upload)")
            : "preparing " + std::to_string(cloud.points()) + " points (level of detail, upload)",
        t.quiet);
    cloud.into(renderer);
  }
  renderer.setUpAxis(parseUpAxis(args.upAxis));
  const float aspect = static_cast<float>(plan.width) / static_cast<float>(plan.height);
  // Every camera of this run first: a source that refuses one (a path whose
  // eye meets its target between keys) fails before any frame is drawn.
  for (int f : plan.mine) source.camera(renderer.framingSphere(), renderer.upAxis(), aspect, f);
  // Sizes in first_frame units from frame 0 of the whole run, not of this
  // shard or range: every shard draws its frames as a whole run does.
  Style style = plan.style;
  style.painterly = style.painterly.resolvedForFirstFrame(
      source.camera(renderer.framingSphere(), renderer.upAxis(), aspect, 0), plan.height);

  Progress progress(static_cast<int>(plan.mine.size()), t.quiet);
  const auto t0 = app::Clock::now();
  int done = 0;
  int rendered = 0;
  // A stop signal ends the run between frames (or before the first): the
  // manifest says "interrupted", every written frame is whole.
  const auto stopped = [&]() -> int {
    const int stopSignal = gStopSignal.load();
    if (stopSignal == 0) return 0;
    manifest["status"] = "interrupted";
    writeJsonAtomically(manifestPath, manifest);
    progress.finish(done, rendered, app::msSince(t0) / 1000.0);
    std::cerr << "pbpr-batch: stopped by " << (stopSignal == SIGTERM ? "SIGTERM" : "SIGINT")
              << " after " << done << " of " << plan.mine.size()
              << " frames (every written frame is complete); run the same command with --resume "
                 "to render the rest\n";
    return 128 + stopSignal;
  };
  if (const int code = stopped(); code != 0) return code;
  for (int f : plan.mine) {
    bool complete = t.resume && frameComplete(colorPath(dir, f), plan.width, plan.height);
    for (Aov aov : plan.aovs) {
      if (!complete) break;
      complete = frameComplete(aovPath(dir, aov, f), plan.width, plan.height);
    }
    if (!complete) {
      const auto f0 = app::Clock::now();
      const Camera camera = source.camera(renderer.framingSphere(), renderer.upAxis(), aspect, f);
      const Frame frame = drawFrame(renderer, camera, args, style, plan.aovs);
      writeImage(colorPath(dir, f).string(), frame.color);  // a temporary file, renamed into place
      for (const auto& [aov, image] : frame.aovs)
        writeImage(aovPath(dir, aov, f).string(), encodeAov(aov, image));
      manifest["frame_ms"][std::to_string(f)] = app::msSince(f0);
      ++rendered;
    }
    ++done;
    manifest["complete"] = done;
    writeJsonAtomically(manifestPath, manifest);
    progress.update(done, rendered, app::msSince(t0) / 1000.0);
    if (const int code = stopped(); code != 0) return code;
  }
  manifest["status"] = "complete";
  writeJsonAtomically(manifestPath, manifest);
  progress.finish(done, rendered, app::msSince(t0) / 1000.0);
  writeSequence(t, plan);
  return app::kExitOk;
}

// What a failed run leaves in its manifest, once there is one: status
// "failed" and the error; when even that cannot be written (a full disk),
// stderr says so.
void recordFailure(const fs::path& manifestPath, nlohmann::json& manifest,
                   const std::string& error) {
  std::error_code ec;
  if (!fs::exists(manifestPath, ec)) return;
  manifest["status"] = "failed";
  manifest["error"] = error;
  try {
    writeJsonAtomically(manifestPath, manifest);
  } catch (const std::exception& e) {
    std::cerr << "pbpr-batch: " << manifestPath.string()
              << ": could not record that the run failed, the manifest may still say "
                 "\"running\" ("
              << e.what() << ")\n";
  }
}

// This run's own temporary files left by an earlier run that died or hit a
// full disk (its manifest's and its frames'; other shards' stay).
void removeStaleTemporaries(const fs::path& dir, const Plan& plan, const SequenceArgs& t) {
  std::vector<std::string> targets = {manifestName(plan, t)};
  for (int f : plan.mine) {
    targets.push_back(colorPath(dir, f).filename().string());
    for (Aov aov : plan.aovs) targets.push_back(aovPath(dir, aov, f).filename().string());
  }
  const std::vector<fs::path> removed = removeTemporaryFiles(dir, targets);
  if (!removed.empty() && !t.quiet) {
    std::cerr << "pbpr-batch: removed " << removed.size() << " stale temporary file"
              << (removed.size() == 1 ? "" : "s") << " (" << removed.front().filename().string()
              << (removed.size() > 1 ? ", ..." : "") << ")\n";
  }
}

}  // namespace

int runSequence(RenderArgs args, const SequenceArgs& t, const FrameSource& source,
                const std::string& command) {
  const Plan plan = planRun(args, t, source, command);
  checkOutputs(t);
  const fs::path dir(t.outputDir);
  removeStaleTemporaries(dir, plan, t);
  const fs::path manifestPath = dir / manifestName(plan, t);
  nlohmann::json manifest = startManifest(manifestPath, args, t, source, plan);
  try {
    return renderSequence(args, t, source, plan, manifestPath, manifest);
  } catch (const std::exception& e) {
    recordFailure(manifestPath, manifest, e.what());
    throw;
  }
}

}  // namespace pbpr::cli
