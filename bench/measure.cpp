// pbpr-bench's measuring (measure.h): the models and their rows on one
// renderer, the coherence measurement, and the scale rows in child processes
// with the memory they are expected to need.

#include "measure.h"

#include <pbpr/builtin.h>
#include <pbpr/camera.h>
#include <pbpr/camera_path.h>
#include <pbpr/coherence.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/point_cloud.h>
#include <pbpr/style.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "common/options.h"
#include "common/timing.h"
#include "common/turntable_camera.h"

namespace pbpr::bench {
namespace {

struct Model {
  std::string name;
  std::string input;
};

// One row of the table: a surface mode on a point path, as requested.
struct RowSpec {
  SurfaceMode surface;
  PointPath path;          ///< Auto: the best path the renderer has
  bool painterly = false;  ///< pass two too (the default style)
};

// Renders warm-up frames (untimed) then `frames` timed frames of one row.
// Returns nothing, with a note on stderr, when the row's point path is not
// available (compute asked for, the renderer ran another path or refused).
std::optional<Row> measureRow(Renderer& renderer, const Model& model, std::size_t points,
                              const RowSpec& spec, const Args& args) {
  EibprSettings settings = args.frame.eibpr;
  settings.surface = spec.surface;
  settings.pointPath = spec.path;
  settings.profile = true;  // glFinish around each pass: per-pass times
  settings.validate();
  const int frames = args.frame.frames;
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const WorldSphere sphere = renderer.framingSphere();
  const std::string label = model.name + (spec.painterly ? " painterly " : " ") +
                            std::string(toString(spec.surface)) + " " +
                            std::string(toString(spec.path));

  auto renderOne = [&](int i) -> std::optional<Frame> {
    try {
      const Camera camera = turntableFrame(sphere, aspect, i, frames);
      Frame f = spec.painterly ? renderer.renderPainterly(camera, settings, PainterlySettings{})
                               : renderer.render(camera, settings);
      if (spec.path != PointPath::Auto && f.stats.pointPath != spec.path) {
        std::cerr << kProgram << ": skipping " << label << ": the renderer ran the "
                  << toString(f.stats.pointPath) << " point path instead\n";
        return std::nullopt;
      }
      return f;
    } catch (const UsageError& e) {
      if (spec.path != PointPath::Compute) throw;
      std::cerr << kProgram << ": skipping " << label << ": " << e.what() << "\n";
      return std::nullopt;
    }
  };

  std::cerr << kProgram << ": " << label << ": " << args.frame.warmup << " warm-up + " << frames
            << " frames\n";
  for (int i = 0; i < args.frame.warmup; ++i) {
    if (!renderOne(0)) return std::nullopt;
  }
  Row row;
  row.model = model.name;
  row.points = points;
  row.surface = spec.surface;
  row.effect = spec.painterly ? "painterly" : "normal";
  row.frames = frames;
  PassTimes times;
  for (int i = 0; i < frames; ++i) {
    const std::optional<Frame> f = renderOne(i);
    if (!f) return std::nullopt;
    times.add(f->stats);
    row.stats = f->stats;
  }
  row.path = row.stats.pointPath;
  row.medianMs = times.medianTotal();
  row.passes = times.medians();
  std::cerr << kProgram << ": " << label << ": median " << fixed(row.medianMs, 1) << " ms ("
            << toString(row.path) << " path)\n";
  return row;
}

// The painterly warping error of a turntable, anchored and pixel strokes.
Coherence measureCoherence(Renderer& renderer, const Model& model, const Args& args) {
  Coherence c;
  c.model = model.name;
  c.frames = args.coherenceFrames;
  const EibprSettings& e = args.frame.eibpr;
  const float aspect = static_cast<float>(e.width) / static_cast<float>(e.height);
  const WorldSphere sphere = renderer.framingSphere();
  std::cerr << kProgram << ": " << model.name << ": coherence over " << c.frames << " frames\n";
  for (StrokePlacement placement : {StrokePlacement::Anchored, StrokePlacement::Pixels}) {
    PainterlySettings p;
    p.placement = placement;
    p.post.canvasGrain = false;  // a screen-fixed grain would count against both
    cv::Mat prevColor, prevDepth;
    Camera prevCamera;
    double sum = 0.0;
    for (int i = 0; i < c.frames; ++i) {
      const Camera camera = turntableFrame(sphere, aspect, i, c.frames);
      const Frame f = renderer.renderPainterly(camera, e, p);
      const cv::Mat depth = renderer.readAov(Aov::Depth);
      if (i > 0) {
        sum += warpingError(prevColor, prevDepth, prevCamera, f.color, depth, camera,
                            3.0f * f.stats.gamma)
                   .meanAbsDiff;
      }
      prevColor = f.color;
      prevDepth = depth;
      prevCamera = camera;
    }
    (placement == StrokePlacement::Anchored ? c.anchored : c.pixels) = sum / (c.frames - 1);
  }
  return c;
}

// The cameras of the path measurement (PathCoherence), their clip planes
// left to the renderer (which sets them per frame, as pbpr-batch path does).
std::vector<Camera> pathCameras(const WorldSphere& sphere, float aspect, const Args& args) {
  std::vector<Camera> cameras;
  if (args.pathKind == "orbit") {
    for (int i = 0; i < args.pathFrames; ++i) {
      const float a = glm::radians(3.0f * static_cast<float>(i));
      cameras.push_back(Camera::framing(sphere.centre, sphere.radius, aspect, 40.0f,
                                        {-std::sin(a), -0.35f, -std::cos(a)}));
    }
  } else {
    // pbpr-batch paths dolly: its two keys, constant speed, easing in and out.
    const Camera start = Camera::framing(sphere.centre, sphere.radius, aspect, 40.0f,
                                         -glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)));
    CameraPath path;
    path.speed = PathSpeed::Constant;
    for (int k = 0; k < 2; ++k) {
      CameraKey key;
      key.time = k;
      key.eye = k == 0 ? start.eye : sphere.centre + 0.25 * (start.eye - sphere.centre);
      key.target = start.target;
      key.up = glm::dvec3(start.up);
      key.fovYDegrees = start.fovYDegrees;
      path.keys.push_back(key);
    }
    for (int i = 0; i < args.pathFrames; ++i)
      cameras.push_back(path.cameraAt(path.frameTime(i, args.pathFrames)));
  }
  return cameras;
}

// The mean warping error over consecutive frames of `cameras`: pass one
// alone without `painterly`, else the painting. The error needs clip
// planes; pass one's depth is linear, so any that hold the scene give the
// same figure.
double meanWarpingError(Renderer& renderer, const std::vector<Camera>& cameras,
                        const EibprSettings& e, const PainterlySettings* painterly) {
  const WorldSphere sphere = renderer.framingSphere();
  const auto planes = [&](std::size_t i) {
    return cameras[i].withClipPlanesFor(sphere.centre, sphere.radius);
  };
  cv::Mat prevColor, prevDepth;
  double sum = 0.0;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Frame f = painterly ? renderer.renderPainterly(cameras[i], e, *painterly)
                              : renderer.render(cameras[i], e);
    const cv::Mat depth = renderer.readAov(Aov::Depth).clone();
    if (i > 0) {
      sum += warpingError(prevColor, prevDepth, planes(i - 1), f.color, depth, planes(i),
                          3.0f * f.stats.gamma)
                 .meanAbsDiff;
    }
    prevColor = f.color.clone();
    prevDepth = depth;
  }
  return cameras.size() > 1 ? sum / static_cast<double>(cameras.size() - 1) : 0.0;
}

// The warping error along the path: pass one, anchored and pixel strokes.
PathCoherence measurePathCoherence(Renderer& renderer, const Model& model, const Args& args) {
  PathCoherence c;
  c.model = model.name;
  c.path = args.pathKind;
  c.grain = args.pathGrain;
  c.frames = args.pathFrames;
  // The automatic s, as pbpr-batch path takes it: a path that comes close
  // needs the buffer that keeps the surface closed there.
  EibprSettings e = args.frame.eibpr;
  e.bufferRatio = 0.0f;
  const float aspect = static_cast<float>(e.width) / static_cast<float>(e.height);
  const std::vector<Camera> cameras = pathCameras(renderer.framingSphere(), aspect, args);
  std::cerr << kProgram << ": " << model.name << ": warping error along a " << c.frames << "-frame "
            << c.path << "\n";
  PainterlySettings p = loadStyle(args.pathStyle).painterly;
  p.seed = 7;
  p.post.canvasGrain = c.grain != "none";
  if (p.post.canvasGrain) p.post.grainSpace = parseGrainSpace(c.grain);
  // --path-set overrides, on --path-style's style as --path-grain leaves it.
  c.sets = args.pathSets;
  c.style = args.pathStyle;
  Style style;
  style.eibpr = e;
  style.painterly = p;
  applyOverrides(style, c.sets);
  style.eibpr.validate();
  style.painterly.validate();
  e = style.eibpr;
  p = style.painterly;
  p.post = p.post.resolvedForSequence();  // a path's frames, as pbpr-batch path draws them
  p = p.resolvedForFirstFrame(cameras.front(), e.height);
  c.passOne = meanWarpingError(renderer, cameras, e, nullptr);
  c.anchored = meanWarpingError(renderer, cameras, e, &p);
  p.placement = StrokePlacement::Pixels;
  c.pixels = meanWarpingError(renderer, cameras, e, &p);
  return c;
}

/// DIR/bunny_scans/bun.conf, or nothing (with a note) when it is not there
/// or --no-data says not to use it.
std::optional<std::string> bunnyConf(const Args& args) {
  if (args.noData) {
    std::cerr << kProgram << ": --no-data: not measuring the bunny\n";
    return std::nullopt;
  }
  const std::filesystem::path conf =
      (std::filesystem::path(args.dataDir) / "bunny_scans" / "bun.conf").lexically_normal();
  std::error_code ec;
  if (!args.dataDir.empty() && std::filesystem::is_regular_file(conf, ec)) return conf.string();
  std::cerr << kProgram << ": no bunny at " << conf.string()
            << " (give --data-dir DIR with bunny_scans/bun.conf): skipped\n";
  return std::nullopt;
}

// builtin:scene, the bunny unless --no-data, then each INPUT.
std::vector<Model> modelsFrom(const Args& args) {
  std::vector<Model> models{{"builtin:scene", "builtin:scene"}};
  if (const std::optional<std::string> conf = bunnyConf(args)) models.push_back({"bunny", *conf});
  for (const std::string& input : args.inputs) models.push_back({input, input});
  return models;
}

/// True when `path` holds the binary PLY writePointCloudPly makes for
/// builtin:dense:N (checked by its header and size), so it can be reused.
bool plyIsDense(const std::string& path, std::size_t points) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  while (std::getline(in, line) && header.size() < 4096) {
    header += line + "\n";
    if (line == "end_header") break;
  }
  const bool ok =
      header.find("format binary_little_endian 1.0\n") != std::string::npos &&
      header.find("element vertex " + std::to_string(points) + "\n") != std::string::npos &&
      header.find("property float x\n") != std::string::npos &&
      header.find("property uchar red\n") != std::string::npos &&
      header.find("intensity") == std::string::npos && line == "end_header";
  return ok && std::filesystem::file_size(path, ec) == header.size() + points * 15;
}

/// The PLY of builtin:dense:N under the scratch folder, written once
/// (writePointCloudPly) and reused by later runs.
std::string densePly(const Args& args, std::size_t points) {
  std::error_code ec;
  std::filesystem::create_directories(args.scratchDir, ec);
  const std::string path =
      (std::filesystem::path(args.scratchDir) / ("dense-" + shortCount(points) + ".ply")).string();
  if (plyIsDense(path, points)) {
    std::cerr << kProgram << ": reusing " << path << "\n";
    return path;
  }
  const auto t0 = app::Clock::now();
  std::cerr << kProgram << ": writing builtin:dense:" << shortCount(points) << " to " << path
            << " (once; later runs reuse it)\n";
  DenseSurfaceOptions o;
  o.points = points;
  writePointCloudPly(path, makeDenseSurface(o));
  std::cerr << kProgram << ": wrote " << path << " in " << fixed(app::secondsSince(t0), 1)
            << " s\n";
  return path;
}

// A row of the table from what a child process measured (painterly, hybrid).
Row rowFromChild(const std::string& model, const std::string& kind, const ChildResult& c,
                 bool timed) {
  Row row;
  row.model = model;
  row.kind = kind;
  row.points = c.points;
  row.effect = "painterly";
  row.surface = SurfaceMode::Hybrid;
  row.path = c.firstFrame.pointPath;
  row.medianMs = c.medianMs;
  row.passes = c.passes;
  row.frames = c.frames;
  row.timed = timed;
  row.stats = c.firstFrame;
  row.child = c;
  return row;
}

// The scale rows, the --scale-file row and the bunny's end-to-end row, each
// measured in a child process.
ScaleReport measureScale(const Args& args, const ScalePlan& plan, std::vector<Row>& rows) {
  ScaleReport report;
  FrameSettings fs = args.frame;
  fs.frames = args.scaleFrameCount();
  const auto framePath = [&](const std::string& name) {
    return plan.saveDir.empty() ? std::string()
                                : (std::filesystem::path(plan.saveDir) / (name + ".png")).string();
  };
  // Memory a child will need: a fixed part plus a cost per point, learnt
  // from the largest row so far (about 150 B a point today, design.md). A
  // row that would not fit in what the machine has free is not started
  // (unless --scale-force): the machine is shared.
  double fixedMb = 300.0, perPointBytes = 160.0;
  const auto fits = [&](std::size_t points, const std::string& label) {
    const double needMb = fixedMb + perPointBytes * static_cast<double>(points) / 1e6;
    const std::optional<double> freeMb = availableMemoryMb();
    if (args.scaleForce || !freeMb || needMb < 0.9 * *freeMb) return true;
    const std::string why = label + ": needs about " + fixed(needMb / 1000.0, 1) + " GB, " +
                            fixed(*freeMb / 1000.0, 1) +
                            " GB is available: not started (--scale-force starts it anyway)";
    std::cerr << kProgram << ": " << why << "\n";
    report.skipped.push_back(why);
    return false;
  };
  const auto measureChild = [&](const ChildSpec& spec) -> std::optional<ChildResult> {
    std::cerr << kProgram << ": " << spec.label << ": child process\n";
    ChildResult c = runChild(spec, fs);
    if (c.ok) {
      if (c.points > 1000000 && c.peakRssMb > fixedMb)
        perPointBytes = (c.peakRssMb - fixedMb) * 1e6 / static_cast<double>(c.points);
      if (c.blank()) {
        std::cerr << kProgram << ": warning: " << spec.label
                  << ": the first frame is blank (pass one drew no surface)\n";
      }
      return c;
    }
    const std::string why = spec.label + ": " + c.error;
    std::cerr << kProgram << ": " << (c.skipped ? "skipped " : "failed: ") << why << "\n";
    (c.skipped ? report.skipped : report.errors).push_back(why);
    return std::nullopt;
  };

  for (const std::size_t n : plan.sizes) {
    for (const PointPath path : plan.paths) {
      const std::string model = "builtin:dense:" + shortCount(n);
      const std::string pathName(toString(path));
      if (!fits(n, model + " " + pathName)) continue;
      const ChildSpec spec{model, model + " " + pathName, path, true,
                           framePath("scale-dense-" + shortCount(n) + "-" + pathName)};
      if (auto c = measureChild(spec)) rows.push_back(rowFromChild(model, "scale", *c, true));
    }
  }

  if (plan.filePoints > 0) {
    // "The first frame of 20 M points from a binary PLY at most 5x the
    // bunny's whole render": both through the same child, on the path a
    // user's command gets (auto), one after the other.
    if (const std::optional<std::string> conf = bunnyConf(args)) {
      const ChildSpec spec{*conf, "bunny end to end", PointPath::Auto, false,
                           framePath("bunny-first")};
      if (auto c = measureChild(spec)) {
        rows.push_back(rowFromChild("bunny", "end-to-end", *c, false));
        report.bunny = c;
      }
    }
    report.plyPath = densePly(args, plan.filePoints);
    const std::string name = std::filesystem::path(report.plyPath).filename().string();
    if (fits(plan.filePoints, name)) {
      const ChildSpec spec{report.plyPath, name, PointPath::Auto, false,
                           framePath("file-" + std::filesystem::path(name).stem().string())};
      if (auto c = measureChild(spec)) {
        rows.push_back(rowFromChild(name, "file", *c, false));
        report.file = c;
      }
    }
  }
  return report;
}

// The rows of one model: hybrid on the raster and (with GL 4.3) the compute
// path, mesh and splats on the best path, then the paper's painterly rows.
std::vector<RowSpec> rowSpecs(const Renderer& renderer, const Model& model, const GlInfo& info) {
  std::vector<RowSpec> specs = {{SurfaceMode::Hybrid, PointPath::Raster}};
  if (renderer.computeAvailable()) {
    specs.push_back({SurfaceMode::Hybrid, PointPath::Compute});
  } else {
    std::cerr << kProgram << ": no compute row for " << model.name << ": the context has OpenGL "
              << info.version << ", the compute path needs 4.3\n";
  }
  specs.push_back({SurfaceMode::Mesh, PointPath::Auto});
  specs.push_back({SurfaceMode::Splats, PointPath::Auto});
  // The paper's painterly rows: pass one (hybrid) then the strokes.
  specs.push_back({SurfaceMode::Hybrid, PointPath::Raster, true});
  if (renderer.computeAvailable()) specs.push_back({SurfaceMode::Hybrid, PointPath::Compute, true});
  return specs;
}

}  // namespace

Camera turntableFrame(const WorldSphere& sphere, float aspect, int i, int n) {
  return app::turntableCamera(sphere, aspect, app::TurntableOrbit{}, app::turntableAngle(i, n));
}

void PassTimes::add(const FrameStats& stats) {
  totals_.push_back(stats.totalMs);
  for (const auto& [name, ms] : stats.passMs) {
    if (times_.find(name) == times_.end()) order_.push_back(name);
    times_[name].push_back(ms);
  }
}

std::vector<std::pair<std::string, double>> PassTimes::medians() const {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& name : order_) out.emplace_back(name, median(times_.at(name)));
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

std::string fixed(double v, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

std::string shortCount(std::size_t n) {
  if (n >= 1000000000 && n % 1000000000 == 0) return std::to_string(n / 1000000000) + "G";
  if (n >= 1000000 && n % 1000000 == 0) return std::to_string(n / 1000000) + "M";
  if (n >= 1000 && n % 1000 == 0) return std::to_string(n / 1000) + "k";
  return std::to_string(n);
}

ScalePlan planScale(const Args& args, bool loadRows) {
  ScalePlan plan;
  std::string item;
  std::istringstream list(args.scale);
  while (std::getline(list, item, ',')) {
    if (item.empty()) continue;
    plan.sizes.push_back(parsePointCount(item, "--scale " + item));
  }
  if (!args.scale.empty() && plan.sizes.empty())
    throw UsageError("--scale '" + args.scale + "': no point counts (e.g. --scale 1M,5M,20M)");
  std::sort(plan.sizes.begin(), plan.sizes.end());
  plan.sizes.erase(std::unique(plan.sizes.begin(), plan.sizes.end()), plan.sizes.end());
  plan.paths.push_back(PointPath::Compute);
  if (args.scaleRaster) plan.paths.push_back(PointPath::Raster);
  if (args.scaleRaster && plan.sizes.empty())
    throw UsageError("--scale-raster adds raster rows to --scale: give --scale LIST too");
  if (args.scaleFile) {
    plan.filePoints =
        parsePointCount(args.scaleFilePoints, "--scale-file-points " + args.scaleFilePoints);
  }
  if (args.scaleOnly && plan.sizes.empty() && !args.scaleFile && !loadRows)
    throw UsageError("--scale-only needs --scale LIST, --scale-file or --load-input");
  if (!args.plot.empty()) {
    if (plan.sizes.empty()) throw UsageError("--plot draws the --scale rows: give --scale");
    checkImageOutputPath(args.plot);
  }
  if (!args.saveFrames.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.saveFrames, ec);
    if (!std::filesystem::is_directory(args.saveFrames, ec))
      throw Error(args.saveFrames + ": cannot make the folder for --save-frames");
    plan.saveDir = args.saveFrames;
  }
  return plan;
}

const std::vector<std::string>& pathKinds() {
  static const std::vector<std::string> kinds = {"dolly", "orbit"};
  return kinds;
}

Measurements measure(const Args& args, const ScalePlan& plan) {
  ContextOptions options;
  options.backend = app::chosenBackend(args.frame.backend);
  Measurements m;
  {
    const std::vector<Model> models = args.scaleOnly ? std::vector<Model>{} : modelsFrom(args);
    auto context = createContext(options);
    m.info = context->info();
    std::cerr << kProgram << ": " << m.info.backend << ", " << m.info.renderer << ", OpenGL "
              << m.info.version << "\n";
    Renderer renderer(*context);

    // Every input is read before any timing, so that a bad one fails at once.
    std::vector<PointCloud> clouds;
    for (const Model& model : models) {
      std::cerr << kProgram << ": loading " << model.name
                << (model.input != model.name ? " (" + model.input + ")" : std::string()) << "\n";
      clouds.push_back(loadInputs({model.input}));
    }

    for (std::size_t i = 0; i < models.size(); ++i) {
      const Model& model = models[i];
      const PointCloud& cloud = clouds[i];
      renderer.setPointCloud(cloud);
      for (const RowSpec& spec : rowSpecs(renderer, model, m.info)) {
        if (std::optional<Row> row = measureRow(renderer, model, cloud.size(), spec, args))
          m.rows.push_back(std::move(*row));
      }
      if (args.coherenceFrames > 1) m.coherence.push_back(measureCoherence(renderer, model, args));
      if (args.pathFrames > 1) m.paths.push_back(measurePathCoherence(renderer, model, args));
    }
  }  // the models' clouds and GL objects are gone before the children start

  if (plan.any()) m.scale = measureScale(args, plan, m.rows);
  return m;
}

}  // namespace pbpr::bench
