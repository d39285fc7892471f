// pbpr-bench's scale rows (scale.h): the child's main, and the parent's
// side that spawns it and reads back what it measured.

#include "scale.h"

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/stream.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>

#include "common/main.h"
#include "common/options.h"
#include "common/timing.h"
#include "common/turntable_camera.h"
#include "measure.h"

extern char** environ;  // POSIX: the environment posix_spawn passes on

namespace pbpr::bench {

namespace {

using app::Clock;
using app::msSince;

// The child's own peak: VmHWM of /proc/self/status, the high-water mark
// of this address space. getrusage's ru_maxrss also counts the parent's
// before the exec (posix_spawn starts the child in the parent's memory),
// which a parent that just wrote a large file would dominate.
double peakRssMb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0.0;
      if (status >> kb) return kb * 1024.0 / 1e6;
      break;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0 / 1e6;  // Linux: ru_maxrss in KiB
}

nlohmann::json toJson(const ChildResult& r) {
  nlohmann::json passes = nlohmann::json::array();
  for (const auto& [name, ms] : r.passes) passes.push_back({name, ms});
  return {{"ok", r.ok},
          {"error", r.error},
          {"skipped", r.skipped},
          {"points", r.points},
          {"point_path", std::string(toString(r.firstFrame.pointPath))},
          {"first_frame_ms", r.firstFrameMs},
          {"start_ms", r.startMs},
          {"load_ms", r.loadMs},
          {"setup_ms", r.setupMs},
          {"first_render_ms", r.firstRenderMs},
          {"median_ms", r.medianMs},
          {"passes", passes},
          {"frames", r.frames},
          {"peak_rss_mb", r.peakRssMb},
          {"coverage", r.coverage},
          {"s", r.firstFrame.bufferRatio},
          {"buffer", {r.firstFrame.bufferWidth, r.firstFrame.bufferHeight}},
          {"gamma", r.firstFrame.gamma},
          {"point_draws", r.firstFrame.pointDraws},
          {"sampling_interval", r.samplingInterval}};
}

ChildResult fromJson(const nlohmann::json& j) {
  ChildResult r;
  r.ok = j.at("ok").get<bool>();
  r.error = j.at("error").get<std::string>();
  r.skipped = j.at("skipped").get<bool>();
  r.points = j.at("points").get<std::size_t>();
  r.firstFrame.pointPath = parsePointPath(j.at("point_path").get<std::string>());
  r.firstFrameMs = j.at("first_frame_ms").get<double>();
  r.startMs = j.at("start_ms").get<double>();
  r.loadMs = j.at("load_ms").get<double>();
  r.setupMs = j.at("setup_ms").get<double>();
  r.firstRenderMs = j.at("first_render_ms").get<double>();
  r.medianMs = j.at("median_ms").get<double>();
  for (const auto& p : j.at("passes")) r.passes.emplace_back(p.at(0), p.at(1).get<double>());
  r.frames = j.at("frames").get<int>();
  r.peakRssMb = j.at("peak_rss_mb").get<double>();
  r.coverage = j.at("coverage").get<double>();
  r.firstFrame.bufferRatio = j.at("s").get<float>();
  r.firstFrame.bufferWidth = j.at("buffer").at(0).get<int>();
  r.firstFrame.bufferHeight = j.at("buffer").at(1).get<int>();
  r.firstFrame.gamma = j.at("gamma").get<float>();
  r.firstFrame.pointDraws = j.at("point_draws").get<int>();
  r.samplingInterval = j.at("sampling_interval").get<double>();
  return r;
}

}  // namespace

EibprSettings benchEibprSettings() {
  EibprSettings e;
  e.bufferRatio = 2.72f;
  return e;
}

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

std::optional<double> availableMemoryMb() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0 / 1e6;
  }
  return std::nullopt;
}

namespace {

/// The first frame's coverage, from pass one's depth (0 on the background:
/// the painted canvas has grain everywhere, so its pixels cannot say), and
/// its times on stderr.
void describeFirstFrame(const Renderer& renderer, const std::string& who, ChildResult& r) {
  const cv::Mat depth = renderer.readAov(Aov::Depth);
  r.coverage =
      static_cast<double>(cv::countNonZero(depth > 0.0f)) / static_cast<double>(depth.total());
  std::cerr << who << ": first frame " << fixed(r.firstFrameMs, 1) << " ms after the start (load "
            << fixed(r.loadMs, 1) << ", set-up " << fixed(r.setupMs, 1) << ", frame "
            << fixed(r.firstRenderMs, 1) << "), " << toString(r.firstFrame.pointPath)
            << " path, coverage " << fixed(100.0 * r.coverage, 1) << "%"
            << (r.coverage <= 0.0 ? ": BLANK (no surface drawn)" : "") << "\n";
}

/// The warm-up frames (frame 0 again; the first frame counts as one), then
/// the timed ones: their median and per-pass medians into `r`.
template <typename RenderFrame>
void timeFrames(const RenderFrame& renderFrame, const FrameSettings& fs, const std::string& who,
                ChildResult& r) {
  for (int i = 1; i < fs.warmup; ++i) renderFrame(0);
  PassTimes times;
  for (int i = 0; i < fs.frames; ++i) times.add(renderFrame(i));
  r.frames = fs.frames;
  r.medianMs = times.medianTotal();
  r.passes = times.medians();
  std::cerr << who << ": median " << fixed(r.medianMs, 1) << " ms over " << fs.frames
            << " frames\n";
}

}  // namespace

namespace {

// What a child draws: the cloud loaded whole, or a COPC file opened for
// streaming. It stays alive for the whole run, as in pbpr-batch render.
struct ChildInput {
  PointCloud cloud;
  std::shared_ptr<StreamedCloud> streamed;
};

// What a user's command does: loadInputs with its defaults (a file gets
// its sampling interval measured; builtin:dense carries its own), or a
// COPC file opened for streaming within the spec's memory limit.
ChildInput openChildInput(const ChildSpec& spec, const std::string& who, ChildResult& r) {
  ChildInput in;
  const auto t = Clock::now();
  if (streamsInputs({spec.input})) {
    StreamOptions stream;
    if (!spec.memoryLimit.empty())
      stream.memoryLimit = parseMemorySize(spec.memoryLimit, "--memory-limit");
    in.streamed = std::make_shared<StreamedCloud>(spec.input, stream);
    r.points = in.streamed->points();
  } else {
    in.cloud = loadInputs({spec.input});
    r.points = in.cloud.size();
    r.samplingInterval = in.cloud.samplingInterval;
  }
  std::cerr << who << ": " << r.points << (in.streamed ? " points opened" : " points loaded")
            << " in " << fixed(msSince(t), 1) << " ms\n";
  return in;
}

}  // namespace

int childMain(const ChildArgs& args, const FrameSettings& fs) {
  const std::int64_t t0 = args.spawnNs > 0 ? args.spawnNs : steadyNowNs();
  const auto msFromSpawn = [&] { return static_cast<double>(steadyNowNs() - t0) / 1e6; };
  const ChildSpec& spec = args.spec;
  const std::string who = std::string(kProgram) + " [" + spec.label + "]";
  ChildResult r;
  r.startMs = msFromSpawn();
  const PointPath path = parsePointPath(args.path);

  auto t = Clock::now();
  ChildInput input = openChildInput(spec, who, r);
  r.loadMs = msSince(t);

  t = Clock::now();
  ContextOptions options;
  options.backend = app::chosenBackend(fs.backend);
  auto context = createContext(options);
  Renderer renderer(*context);
  if (input.streamed)
    renderer.setStreamedCloud(input.streamed);
  else
    renderer.setPointCloud(input.cloud);
  r.setupMs = msSince(t);
  if (input.streamed) r.samplingInterval = renderer.samplingInterval();

  EibprSettings e = fs.eibpr;
  e.surface = SurfaceMode::Hybrid;
  e.pointPath = path;
  e.profile = true;  // per-pass times for the timed frames
  e.validate();
  const PainterlySettings painterly;
  const float aspect = static_cast<float>(e.width) / static_cast<float>(e.height);
  const WorldSphere sphere = renderer.framingSphere();

  const auto skip = [&](const std::string& why) {
    r.skipped = true;
    r.error = why;
    std::cerr << who << ": skipped: " << why << "\n";
    std::cout << toJson(r).dump() << "\n";
    return app::kExitOk;
  };
  t = Clock::now();
  Frame first;
  try {
    first = renderer.renderPainterly(turntableFrame(sphere, aspect, 0, fs.frames), e, painterly);
  } catch (const UsageError& error) {
    if (path != PointPath::Compute) throw;
    return skip(error.what());
  }
  r.firstRenderMs = msSince(t);
  r.firstFrameMs = msFromSpawn();
  if (path != PointPath::Auto && first.stats.pointPath != path) {
    return skip("the renderer ran the " + std::string(toString(first.stats.pointPath)) +
                " point path instead");
  }
  r.firstFrame = first.stats;
  describeFirstFrame(renderer, who, r);
  if (!spec.saveFrame.empty()) writeImage(spec.saveFrame, first.color);
  if (spec.timedFrames) {
    timeFrames(
        [&](int i) {
          return renderer
              .renderPainterly(turntableFrame(sphere, aspect, i, fs.frames), e, painterly)
              .stats;
        },
        fs, who, r);
  }
  r.ok = true;
  r.peakRssMb = peakRssMb();
  std::cout << toJson(r).dump() << "\n";
  return app::kExitOk;
}

namespace {

/// The child's command line: this program with the --child-* options of
/// `spec` and the frame settings.
std::vector<std::string> childArguments(const ChildSpec& spec, const FrameSettings& fs) {
  std::vector<std::string> args = {"/proc/self/exe",
                                   "--child-input",
                                   spec.input,
                                   "--child-label",
                                   spec.label,
                                   "--child-path",
                                   std::string(toString(spec.path)),
                                   "--width",
                                   std::to_string(fs.eibpr.width),
                                   "--height",
                                   std::to_string(fs.eibpr.height),
                                   "--s",
                                   std::to_string(fs.eibpr.bufferRatio),
                                   "--ssaa",
                                   std::to_string(fs.eibpr.ssaa),
                                   "--frames",
                                   std::to_string(fs.frames),
                                   "--warmup",
                                   std::to_string(fs.warmup)};
  if (spec.timedFrames) args.push_back("--child-timed");
  if (!spec.memoryLimit.empty()) {
    args.push_back("--child-memory-limit");
    args.push_back(spec.memoryLimit);
  }
  if (!spec.saveFrame.empty()) {
    args.push_back("--child-save");
    args.push_back(spec.saveFrame);
  }
  if (!fs.backend.empty()) {
    args.push_back("--backend");
    args.push_back(fs.backend);
  }
  return args;
}

/// Everything readable from `fd` until its end.
std::string readAll(int fd) {
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      out.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  return out;
}

}  // namespace

ChildResult runChild(const ChildSpec& spec, const FrameSettings& fs) {
  ChildResult failed;
  const auto fail = [&](const std::string& why) {
    failed.error = why;
    return failed;
  };
  std::vector<std::string> args = childArguments(spec, fs);
  int pipeFds[2];
  if (::pipe(pipeFds) != 0) return fail(std::string("cannot make a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, pipeFds[0]);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipeFds[1]);

  const std::int64_t spawnNs = steadyNowNs();
  args.push_back("--child-spawn-ns");
  args.push_back(std::to_string(spawnNs));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  // /proc/self/exe: this very program, even if its file was rebuilt meanwhile.
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipeFds[1]);
  if (spawned != 0) {
    ::close(pipeFds[0]);
    return fail(std::string("cannot start a child process: ") + std::strerror(spawned));
  }
  const std::string out = readAll(pipeFds[0]);
  ::close(pipeFds[0]);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  const double wallMs = static_cast<double>(steadyNowNs() - spawnNs) / 1e6;
  failed.wallMs = wallMs;
  failed.peakRssMb = static_cast<double>(usage.ru_maxrss) * 1024.0 / 1e6;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return fail("the child was killed by signal " + std::to_string(sig) +
                (sig == SIGKILL ? " (SIGKILL: out of memory?)" : "") + " after " +
                fixed(wallMs / 1000.0, 1) + " s, at a peak RSS of " + fixed(failed.peakRssMb, 1) +
                " MB");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return fail("the child exited with code " + std::to_string(WEXITSTATUS(status)) +
                " (its message is above)");
  }
  try {
    ChildResult r = fromJson(nlohmann::json::parse(out));
    r.wallMs = wallMs;
    return r;
  } catch (const std::exception& e) {
    return fail(std::string("the child's result could not be read (") + e.what() + ")");
  }
}

}  // namespace pbpr::bench
