// pbpr-bench: the paper's timing table, measured on this machine.
//
//   pbpr-bench [INPUT...] [--data-dir DIR] [--no-data] [--width 512] [--height 512]
//              [--s 2.72] [--frames 20] [--warmup 3] [--backend auto|egl|osmesa] [--json]
//              [--scale LIST [--scale-raster]] [--scale-file] [--scale-only] [--plot FILE.png]
//              [--save-frames DIR] [--plot-from SAVED.json]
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
// Exit codes: 0 success, 1 runtime or input-data error (no GL context, an
// unreadable input), 2 usage error. Progress and notes go to stderr; stdout
// carries only the table (or, with --json, one JSON object).

#include <pbpr/builtin.h>
#include <pbpr/camera.h>
#include <pbpr/coherence.h>
#include <pbpr/context.h>
#include <pbpr/eibpr.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>
#include <pbpr/version.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common.h"
#include "plot.h"
#include "scale.h"

#ifndef PBPR_BENCH_DATA_DIR
#define PBPR_BENCH_DATA_DIR ""
#endif
#ifndef PBPR_BENCH_SCRATCH_DIR
#define PBPR_BENCH_SCRATCH_DIR "/tmp"
#endif

namespace {

using pbpr::bench::kExitOk;
using pbpr::bench::kExitRuntime;
using pbpr::bench::kExitUsage;
using pbpr::bench::kProgram;
using pbpr::bench::median;
using pbpr::bench::turntableCamera;

// The paper's timing table: 512 x 512, Pentium 4 3.2 GHz, software
// rendering. `match` holds lower-case substrings of a model name that mean
// "this model" (the bunny model is named "bunny"; an INPUT path such as
// .../happy_vrip.ply matches Buddha).
struct PaperFigure {
  const char* model;
  const char* match[3];
  float s;
  long points;
  double normalSeconds;
  double painterlySeconds;
};

constexpr PaperFigure kPaperTable[] = {
    {"Bunny", {"bunny", "bun.conf", "bun_zipper"}, 2.72f, 362272, 1.11, 2.31},
    {"Buddha", {"buddha", "happy", nullptr}, 1.67f, 1274573, 2.11, 4.59},
    {"Beetle", {"beetle", nullptr, nullptr}, 1.91f, 559327, 1.03, 2.03},
};
constexpr const char* kPaperMachine = "Pentium 4 3.2 GHz, 512x512";

const PaperFigure* paperFigureFor(const std::string& modelName) {
  std::string lower = modelName;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const PaperFigure& p : kPaperTable) {
    for (const char* m : p.match) {
      if (m != nullptr && lower.find(m) != std::string::npos) return &p;
    }
  }
  return nullptr;
}

struct Args {
  std::vector<std::string> inputs;
  std::string dataDir = PBPR_BENCH_DATA_DIR;
  bool noData = false;
  int width = 512;
  int height = 512;
  float s = 2.72f;
  int frames = 20;
  int warmup = 3;
  int coherenceFrames = 36;  ///< turntable frames of the coherence measurement; 0: skip it
  std::string backend;
  bool json = false;

  // Scale rows (scale.h), each in a child process.
  std::string scale;  ///< --scale LIST of point counts, e.g. 1M,5M,20M
  bool scaleRaster = false;
  bool scaleFile = false;
  std::string scaleFilePoints = "20M";
  std::string scratchDir = PBPR_BENCH_SCRATCH_DIR;  ///< where the --scale-file PLY is kept
  int scaleFrames = 0;                              ///< timed frames of a scale row; 0: --frames
  bool scaleOnly = false;
  bool scaleForce = false;
  std::string saveFrames;  ///< folder for the scale rows' first frames
  std::string plot;        ///< PNG of frame time against points
  std::string plotFrom;    ///< a saved --json document to plot instead of measuring
};

/// The scale work asked for, checked before anything is measured.
struct ScalePlan {
  std::vector<std::size_t> sizes;  ///< ascending, no repeats
  std::vector<pbpr::PointPath> paths;
  std::size_t filePoints = 0;  ///< 0: no --scale-file
  std::string saveDir;         ///< empty: frames not saved
};

ScalePlan planScale(const Args& args) {
  ScalePlan plan;
  std::string item;
  std::istringstream list(args.scale);
  while (std::getline(list, item, ',')) {
    if (item.empty()) continue;
    plan.sizes.push_back(pbpr::parsePointCount(item, "--scale " + item));
  }
  if (!args.scale.empty() && plan.sizes.empty())
    throw pbpr::UsageError("--scale '" + args.scale +
                           "': no point counts (e.g. --scale 1M,5M,20M)");
  std::sort(plan.sizes.begin(), plan.sizes.end());
  plan.sizes.erase(std::unique(plan.sizes.begin(), plan.sizes.end()), plan.sizes.end());
  plan.paths.push_back(pbpr::PointPath::Compute);
  if (args.scaleRaster) plan.paths.push_back(pbpr::PointPath::Raster);
  if (args.scaleRaster && plan.sizes.empty())
    throw pbpr::UsageError("--scale-raster adds raster rows to --scale: give --scale LIST too");
  if (args.scaleFile) {
    plan.filePoints =
        pbpr::parsePointCount(args.scaleFilePoints, "--scale-file-points " + args.scaleFilePoints);
  }
  if (args.scaleOnly && plan.sizes.empty() && !args.scaleFile)
    throw pbpr::UsageError("--scale-only needs --scale LIST or --scale-file");
  if (!args.plot.empty()) {
    if (plan.sizes.empty()) throw pbpr::UsageError("--plot draws the --scale rows: give --scale");
    pbpr::checkImageOutputPath(args.plot);
  }
  if (!args.saveFrames.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.saveFrames, ec);
    if (!std::filesystem::is_directory(args.saveFrames, ec))
      throw pbpr::Error(args.saveFrames + ": cannot make the folder for --save-frames");
    plan.saveDir = args.saveFrames;
  }
  return plan;
}

/// 20000000 -> "20M", 500000 -> "500k", 1234567 -> "1234567".
std::string shortCount(std::size_t n) {
  if (n >= 1000000000 && n % 1000000000 == 0) return std::to_string(n / 1000000000) + "G";
  if (n >= 1000000 && n % 1000000 == 0) return std::to_string(n / 1000000) + "M";
  if (n >= 1000 && n % 1000 == 0) return std::to_string(n / 1000) + "k";
  return std::to_string(n);
}

struct Model {
  std::string name;
  std::string input;
};

// One row of the table: a surface mode on a point path, as requested.
struct RowSpec {
  pbpr::SurfaceMode surface;
  pbpr::PointPath path;    ///< Auto: the best path the renderer has
  bool painterly = false;  ///< pass two too (the default style)
};

struct Row {
  std::string model;
  std::size_t points = 0;
  std::string effect = "normal";
  pbpr::SurfaceMode surface = pbpr::SurfaceMode::Hybrid;
  pbpr::PointPath path = pbpr::PointPath::Raster;  ///< the path that ran
  double medianMs = 0.0;
  std::vector<std::pair<std::string, double>> passes;  ///< name -> median ms, in pass order
  pbpr::FrameStats stats;                              ///< of the last timed frame
  int frames = 0;
  /// model: measured in this process; scale (builtin:dense:N), file (the
  /// --scale-file PLY) and end-to-end (the bunny's whole render): each in a
  /// child process, whose figures `child` holds.
  std::string kind = "model";
  bool timed = true;  ///< has timed frames; false: the first frame only
  std::optional<pbpr::bench::ChildResult> child;
};

Row rowFromChild(const std::string& model, const std::string& kind,
                 const pbpr::bench::ChildResult& c, bool timed) {
  Row row;
  row.model = model;
  row.kind = kind;
  row.points = c.points;
  row.effect = "painterly";
  row.surface = pbpr::SurfaceMode::Hybrid;
  row.path = c.pathRan;
  row.medianMs = c.medianMs;
  row.passes = c.passes;
  row.frames = c.frames;
  row.timed = timed;
  row.stats.pointPath = c.pathRan;
  row.stats.bufferRatio = c.bufferRatio;
  row.stats.bufferWidth = c.bufferWidth;
  row.stats.bufferHeight = c.bufferHeight;
  row.stats.gamma = c.gamma;
  row.stats.pointDraws = c.pointDraws;
  row.child = c;
  return row;
}

double rounded(double v, double step = 1e-3) {
  return std::round(v / step) * step;
}

std::string fixed(double v, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream out;
  out << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return out.str();
}

// Renders warm-up frames (untimed) then `frames` timed frames of one row.
// Returns nothing, with a note on stderr, when the row's point path is not
// available (compute asked for, the renderer ran another path or refused).
std::optional<Row> measureRow(pbpr::Renderer& renderer, const Model& model, std::size_t points,
                              const RowSpec& spec, const Args& args) {
  pbpr::EibprSettings settings;
  settings.width = args.width;
  settings.height = args.height;
  settings.bufferRatio = args.s;
  settings.surface = spec.surface;
  settings.pointPath = spec.path;
  settings.profile = true;  // glFinish around each pass: per-pass times
  settings.validate();
  const float aspect = static_cast<float>(args.width) / static_cast<float>(args.height);
  const pbpr::BoundingSphere sphere = renderer.boundingSphere();
  const std::string label = model.name + (spec.painterly ? " painterly " : " ") +
                            std::string(pbpr::toString(spec.surface)) + " " +
                            std::string(pbpr::toString(spec.path));

  auto renderOne = [&](int i) -> std::optional<pbpr::Frame> {
    try {
      const pbpr::Camera camera = turntableCamera(sphere, aspect, i, args.frames);
      pbpr::Frame f = spec.painterly
                          ? renderer.renderPainterly(camera, settings, pbpr::PainterlySettings{})
                          : renderer.render(camera, settings);
      if (spec.path != pbpr::PointPath::Auto && f.stats.pointPath != spec.path) {
        std::cerr << kProgram << ": skipping " << label << ": the renderer ran the "
                  << pbpr::toString(f.stats.pointPath) << " point path instead\n";
        return std::nullopt;
      }
      return f;
    } catch (const pbpr::UsageError& e) {
      if (spec.path != pbpr::PointPath::Compute) throw;
      std::cerr << kProgram << ": skipping " << label << ": " << e.what() << "\n";
      return std::nullopt;
    }
  };

  std::cerr << kProgram << ": " << label << ": " << args.warmup << " warm-up + " << args.frames
            << " frames\n";
  for (int i = 0; i < args.warmup; ++i) {
    if (!renderOne(0)) return std::nullopt;
  }
  Row row;
  row.model = model.name;
  row.points = points;
  row.surface = spec.surface;
  row.effect = spec.painterly ? "painterly" : "normal";
  row.frames = args.frames;
  std::vector<double> totals;
  std::vector<std::string> passOrder;
  std::map<std::string, std::vector<double>> passTimes;
  for (int i = 0; i < args.frames; ++i) {
    const std::optional<pbpr::Frame> f = renderOne(i);
    if (!f) return std::nullopt;
    totals.push_back(f->stats.totalMs);
    for (const auto& [name, ms] : f->stats.passMs) {
      if (passTimes.find(name) == passTimes.end()) passOrder.push_back(name);
      passTimes[name].push_back(ms);
    }
    row.stats = f->stats;
  }
  row.path = row.stats.pointPath;
  row.medianMs = median(totals);
  for (const std::string& name : passOrder) row.passes.emplace_back(name, median(passTimes[name]));
  std::cerr << kProgram << ": " << label << ": median " << fixed(row.medianMs, 1) << " ms ("
            << pbpr::toString(row.path) << " path)\n";
  return row;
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

std::vector<Model> modelsFrom(const Args& args) {
  std::vector<Model> models{{"builtin:scene", "builtin:scene"}};
  if (const std::optional<std::string> conf = bunnyConf(args)) models.push_back({"bunny", *conf});
  for (const std::string& input : args.inputs) models.push_back({input, input});
  return models;
}

nlohmann::json rowJson(const Row& r, const Args& args) {
  nlohmann::json passes = nlohmann::json::object();
  for (const auto& [name, ms] : r.passes) passes[name] = rounded(ms);
  nlohmann::json j = {{"model", r.model},
                      {"points", r.points},
                      {"s", rounded(r.stats.bufferRatio, 1e-4)},
                      {"width", args.width},
                      {"height", args.height},
                      {"effect", r.effect},
                      {"surface", std::string(pbpr::toString(r.surface))},
                      {"point_path", std::string(pbpr::toString(r.path))},
                      {"median_ms", rounded(r.medianMs)},
                      {"fps", r.medianMs > 0.0 ? rounded(1000.0 / r.medianMs) : 0.0},
                      {"passes", passes},
                      {"point_draws", r.stats.pointDraws},
                      {"buffer", {r.stats.bufferWidth, r.stats.bufferHeight}},
                      {"gamma", r.stats.gamma},
                      {"frames", r.frames},
                      {"kind", r.kind}};
  if (!r.timed) {
    j["median_ms"] = nullptr;  // the first frame only
    j["fps"] = nullptr;
  }
  if (r.child) {
    const pbpr::bench::ChildResult& c = *r.child;
    j["first_frame_ms"] = rounded(c.firstFrameMs);
    j["peak_rss_mb"] = rounded(c.peakRssMb, 0.1);
    j["start_ms"] = rounded(c.startMs);
    j["load_ms"] = rounded(c.loadMs);
    j["setup_ms"] = rounded(c.setupMs);
    j["first_render_ms"] = rounded(c.firstRenderMs);
    j["wall_ms"] = rounded(c.wallMs);
    j["coverage"] = rounded(c.coverage, 1e-4);
    j["blank"] = c.blank();
    j["sampling_interval"] = c.samplingInterval;
  }
  if (const PaperFigure* p = paperFigureFor(r.model); p && r.medianMs > 0.0) {
    j["paper"] = {{"model", p->model},
                  {"normal_s", p->normalSeconds},
                  {"speedup", rounded(p->normalSeconds * 1000.0 / r.medianMs, 0.01)}};
  }
  return j;
}

// The ratio lines under the plain table: E-IBPR hybrid against the splat
// baseline on the same point path, and the paper's figure against ours.
// Temporal coherence of the painterly effect: the mean warping error
// between consecutive frames of a turntable (library: pbpr::warpingError),
// anchored strokes against the paper's pixel strokes. Untimed.
struct Coherence {
  std::string model;
  int frames = 0;
  double anchored = 0.0;
  double pixels = 0.0;
};

Coherence measureCoherence(pbpr::Renderer& renderer, const Model& model, const Args& args) {
  Coherence c;
  c.model = model.name;
  c.frames = args.coherenceFrames;
  pbpr::EibprSettings e;
  e.width = args.width;
  e.height = args.height;
  e.bufferRatio = args.s;
  const float aspect = static_cast<float>(args.width) / static_cast<float>(args.height);
  const pbpr::BoundingSphere sphere = renderer.boundingSphere();
  std::cerr << kProgram << ": " << model.name << ": coherence over " << c.frames << " frames\n";
  for (pbpr::StrokePlacement placement :
       {pbpr::StrokePlacement::Anchored, pbpr::StrokePlacement::Pixels}) {
    pbpr::PainterlySettings p;
    p.placement = placement;
    p.post.canvasGrain = false;  // a screen-fixed grain would count against both
    cv::Mat prevColor, prevDepth;
    pbpr::Camera prevCamera;
    double sum = 0.0;
    for (int i = 0; i < c.frames; ++i) {
      const pbpr::Camera camera = turntableCamera(sphere, aspect, i, c.frames);
      const pbpr::Frame f = renderer.renderPainterly(camera, e, p);
      const cv::Mat depth = renderer.readAov(pbpr::Aov::Depth);
      if (i > 0) {
        sum += pbpr::warpingError(prevColor, prevDepth, prevCamera, f.color, depth, camera,
                                  3.0f * f.stats.gamma)
                   .meanAbsDiff;
      }
      prevColor = f.color;
      prevDepth = depth;
      prevCamera = camera;
    }
    (placement == pbpr::StrokePlacement::Anchored ? c.anchored : c.pixels) = sum / (c.frames - 1);
  }
  return c;
}

std::vector<std::string> ratioLines(const std::vector<Row>& rows) {
  std::vector<std::string> lines;
  std::vector<std::string> modelOrder;
  for (const Row& r : rows) {
    if (std::find(modelOrder.begin(), modelOrder.end(), r.model) == modelOrder.end())
      modelOrder.push_back(r.model);
  }
  for (const std::string& model : modelOrder) {
    for (const Row& splats : rows) {
      if (splats.model != model || splats.surface != pbpr::SurfaceMode::Splats) continue;
      for (const Row& hybrid : rows) {
        if (hybrid.model != model || hybrid.surface != pbpr::SurfaceMode::Hybrid ||
            hybrid.effect != "normal" || hybrid.path != splats.path || splats.medianMs <= 0.0)
          continue;
        lines.push_back(model + ": hybrid / splats (" + std::string(pbpr::toString(splats.path)) +
                        ") = " + fixed(hybrid.medianMs, 1) + " ms / " + fixed(splats.medianMs, 1) +
                        " ms = " + fixed(hybrid.medianMs / splats.medianMs, 2) + "x");
      }
    }
    const PaperFigure* p = paperFigureFor(model);
    if (p == nullptr) continue;
    for (const Row& hybrid : rows) {
      if (hybrid.model != model || hybrid.surface != pbpr::SurfaceMode::Hybrid ||
          hybrid.medianMs <= 0.0)
        continue;
      const double ours = hybrid.medianMs / 1000.0;
      const bool painterly = hybrid.effect == "painterly";
      const double paper = painterly ? p->painterlySeconds : p->normalSeconds;
      lines.push_back(model + " " + hybrid.effect + " (" +
                      std::string(pbpr::toString(hybrid.path)) + "): paper " + fixed(paper, 2) +
                      " s / ours " + fixed(ours, 3) + " s = " + fixed(paper / ours, 1) +
                      "x  (paper: " + p->model + ", " + std::to_string(p->points) + " points, s " +
                      fixed(p->s, 2) + ", " + hybrid.effect + " effect, " + kPaperMachine +
                      "; ours: " + std::to_string(hybrid.points) + " points, s " +
                      fixed(hybrid.stats.bufferRatio, 2) + ")");
    }
  }
  return lines;
}

void printTable(const std::vector<Row>& rows, const Args& args, std::ostream& out) {
  std::vector<std::string> passNames;
  for (const Row& r : rows) {
    for (const auto& [name, ms] : r.passes) {
      (void)ms;
      if (std::find(passNames.begin(), passNames.end(), name) == passNames.end())
        passNames.push_back(name);
    }
  }
  std::vector<std::string> header = {"model",  "points",  "s",    "WxH",
                                     "effect", "surface", "path", "median ms"};
  for (const std::string& name : passNames) header.push_back(name);
  header.push_back("fps");
  // The child rows' own figures, when there are any.
  const bool children =
      std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.child.has_value(); });
  if (children) {
    for (const char* h : {"first ms", "peak MB", "note"}) header.push_back(h);
  }
  std::vector<std::vector<std::string>> cells{header};
  for (const Row& r : rows) {
    const std::string model = r.kind == "end-to-end" ? r.model + " (end to end)" : r.model;
    std::vector<std::string> c = {model,
                                  std::to_string(r.points),
                                  fixed(r.stats.bufferRatio, 2),
                                  std::to_string(args.width) + "x" + std::to_string(args.height),
                                  r.effect,
                                  std::string(pbpr::toString(r.surface)),
                                  std::string(pbpr::toString(r.path)),
                                  r.timed ? fixed(r.medianMs, 1) : "-"};
    for (const std::string& name : passNames) {
      auto it = std::find_if(r.passes.begin(), r.passes.end(),
                             [&](const auto& p) { return p.first == name; });
      c.push_back(it == r.passes.end() ? "-" : fixed(it->second, 1));
    }
    c.push_back(r.medianMs > 0.0 ? fixed(1000.0 / r.medianMs, 1) : "-");
    if (children) {
      c.push_back(r.child ? fixed(r.child->firstFrameMs, 0) : "-");
      c.push_back(r.child ? fixed(r.child->peakRssMb, 0) : "-");
      c.push_back(!r.child            ? ""
                  : r.child->blank()  ? "BLANK: nothing drawn"
                  : r.kind == "scale" ? ""
                                      : "first frame only");
    }
    cells.push_back(std::move(c));
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& c : cells) {
    for (std::size_t i = 0; i < c.size(); ++i) widths[i] = std::max(widths[i], c[i].size());
  }
  // Text columns (model .. path, note) left-aligned, numbers right-aligned.
  const std::size_t firstNumeric = 7;
  for (const auto& c : cells) {
    std::string line;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string pad(widths[i] - c[i].size(), ' ');
      const bool text = (i < firstNumeric && i != 1 && i != 2) || (children && i + 1 == c.size());
      line += text ? c[i] + pad : pad + c[i];
      if (i + 1 < c.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
  if (std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.kind == "model"; })) {
    out << "(times in ms: medians over " << args.frames << " turntable frames after " << args.warmup
        << " warm-up frame(s) per row; passes timed with glFinish)\n";
  }
  if (children) {
    const int scaleFrames = args.scaleFrames > 0 ? args.scaleFrames : args.frames;
    out << "(scale, file and end-to-end rows: each a child process; painterly, " << scaleFrames
        << " timed frames after " << std::max(args.warmup, 1)
        << " warm-up frame(s) for the scale rows; first ms = from the child's start to the first "
           "painterly frame: start-up, load or generation, GL context, upload, the frame; peak "
           "MB = the child's peak RSS)\n";
  }
}

// What the scale part found besides its rows.
struct ScaleReport {
  std::vector<std::string> errors;   ///< children that failed: the run exits 1
  std::vector<std::string> skipped;  ///< rows not measured, with why (path missing, memory)
  std::string plyPath;               ///< the --scale-file PLY
  std::optional<pbpr::bench::ChildResult> file, bunny;  ///< the first-frame comparison
};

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
  const auto t0 = std::chrono::steady_clock::now();
  std::cerr << kProgram << ": writing builtin:dense:" << shortCount(points) << " to " << path
            << " (once; later runs reuse it)\n";
  pbpr::DenseSurfaceOptions o;
  o.points = points;
  pbpr::writePointCloudPly(path, pbpr::makeDenseSurface(o));
  std::cerr << kProgram << ": wrote " << path << " in "
            << fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                     1)
            << " s\n";
  return path;
}

// The scale rows, the --scale-file row and the bunny's end-to-end row, each
// measured in a child process.
ScaleReport measureScale(const Args& args, const ScalePlan& plan, std::vector<Row>& rows) {
  ScaleReport report;
  pbpr::bench::FrameSettings fs;
  fs.width = args.width;
  fs.height = args.height;
  fs.s = args.s;
  fs.frames = args.scaleFrames > 0 ? args.scaleFrames : args.frames;
  fs.warmup = args.warmup;
  fs.backend = args.backend;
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
    const std::optional<double> freeMb = pbpr::bench::availableMemoryMb();
    if (args.scaleForce || !freeMb || needMb < 0.9 * *freeMb) return true;
    const std::string why = label + ": needs about " + fixed(needMb / 1000.0, 1) + " GB, " +
                            fixed(*freeMb / 1000.0, 1) +
                            " GB is available: not started (--scale-force starts it anyway)";
    std::cerr << kProgram << ": " << why << "\n";
    report.skipped.push_back(why);
    return false;
  };
  const auto measure =
      [&](const pbpr::bench::ChildSpec& spec) -> std::optional<pbpr::bench::ChildResult> {
    std::cerr << kProgram << ": " << spec.label << ": child process\n";
    pbpr::bench::ChildResult c = pbpr::bench::runChild(spec, fs);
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
    for (const pbpr::PointPath path : plan.paths) {
      const std::string model = "builtin:dense:" + shortCount(n);
      const std::string pathName(pbpr::toString(path));
      if (!fits(n, model + " " + pathName)) continue;
      pbpr::bench::ChildSpec spec;
      spec.input = model;
      spec.label = model + " " + pathName;
      spec.path = path;
      spec.timedFrames = true;
      spec.saveFrame = framePath("scale-dense-" + shortCount(n) + "-" + pathName);
      if (auto c = measure(spec)) rows.push_back(rowFromChild(model, "scale", *c, true));
    }
  }

  if (plan.filePoints > 0) {
    // "The first frame of 20 M points from a binary PLY at most 5x the
    // bunny's whole render": both through the same child, on the path a
    // user's command gets (auto), one after the other.
    if (const std::optional<std::string> conf = bunnyConf(args)) {
      pbpr::bench::ChildSpec spec;
      spec.input = *conf;
      spec.label = "bunny end to end";
      spec.timedFrames = false;
      spec.saveFrame = framePath("bunny-first");
      if (auto c = measure(spec)) {
        rows.push_back(rowFromChild("bunny", "end-to-end", *c, false));
        report.bunny = c;
      }
    }
    report.plyPath = densePly(args, plan.filePoints);
    const std::string name = std::filesystem::path(report.plyPath).filename().string();
    if (fits(plan.filePoints, name)) {
      pbpr::bench::ChildSpec spec;
      spec.input = report.plyPath;
      spec.label = name;
      spec.timedFrames = false;
      spec.saveFrame = framePath("file-" + std::filesystem::path(name).stem().string());
      if (auto c = measure(spec)) {
        rows.push_back(rowFromChild(name, "file", *c, false));
        report.file = c;
      }
    }
  }
  return report;
}

/// The plot of a run's JSON document (this run's, or a saved one with
/// --plot-from): per point path, the scale rows' median frame (solid) and
/// first frame from the start (dashed); the --scale-file and end-to-end
/// rows' first frames as single points.
void writePlot(const std::string& path, const nlohmann::json& doc) {
  using pbpr::bench::PlotPoint;
  using pbpr::bench::PlotSeries;
  std::vector<PlotSeries> series;
  const nlohmann::json& rows = doc.at("rows");
  const auto blank = [](const nlohmann::json& r) { return r.value("blank", false); };
  for (const char* name : {"compute", "raster"}) {
    const cv::Scalar colour =
        std::string(name) == "compute" ? cv::Scalar(180, 105, 30) : cv::Scalar(30, 130, 235);
    PlotSeries frame{std::string(name) + ": frame (median)", {}, colour, false, false};
    PlotSeries first{std::string(name) + ": first frame from start", {}, colour, true, false};
    for (const nlohmann::json& r : rows) {
      if (r.value("kind", "") != "scale" || r.value("point_path", "") != name) continue;
      const double points = r.at("points").get<double>();
      if (r.at("median_ms").is_number())
        frame.values.push_back({points, r.at("median_ms").get<double>(), blank(r)});
      first.values.push_back({points, r.at("first_frame_ms").get<double>(), blank(r)});
    }
    if (frame.values.empty() && first.values.empty()) continue;
    series.push_back(frame);
    series.push_back(first);
  }
  for (const nlohmann::json& r : rows) {
    const std::string kind = r.value("kind", "");
    if (kind != "file" && kind != "end-to-end") continue;
    const std::string label = kind == "file"
                                  ? "first frame from " + r.at("model").get<std::string>()
                                  : r.at("model").get<std::string>() + " end to end (first frame)";
    const cv::Scalar colour = kind == "file" ? cv::Scalar(60, 150, 40) : cv::Scalar(120, 120, 120);
    series.push_back(
        {label,
         {{r.at("points").get<double>(), r.at("first_frame_ms").get<double>(), blank(r)}},
         colour,
         false,
         true});
  }
  std::string size = "?", ratio = "?";
  for (const nlohmann::json& r : rows) {
    if (r.value("kind", "") == "model") continue;
    size = std::to_string(r.at("width").get<int>()) + " x " +
           std::to_string(r.at("height").get<int>());
    ratio = fixed(r.at("s").get<double>(), 2);
    break;
  }
  const nlohmann::json& machine = doc.at("machine");
  const int frames = doc.contains("scale") ? doc["scale"].value("frames", 0) : 0;
  const std::string title =
      "pbpr-bench --scale: builtin:dense:N, painterly, " + size + ", s " + ratio;
  const std::string note = machine.value("renderer", std::string("?")) + ", " +
                           std::to_string(machine.value("hardware_threads", 0)) + " threads, " +
                           machine.value("date", std::string("?")).substr(0, 10) +
                           "; frame: median of " + std::to_string(frames) + " turntable frames";
  // The scale issue's target for the file row: 5 x the bunny's whole render.
  pbpr::bench::PlotReference target;
  for (const nlohmann::json& r : rows) {
    if (r.value("kind", "") == "end-to-end") {
      target.ms = 5.0 * r.at("first_frame_ms").get<double>();
      target.label = "target for the file: 5 x " + r.at("model").get<std::string>();
      target.colour = cv::Scalar(60, 150, 40);
    }
  }
  pbpr::bench::writeScalePlot(path, series, title, note, target);
  std::cerr << kProgram << ": plot " << path << "\n";
}

/// "first frame of N points from a binary PLY / the bunny's whole render".
std::string comparisonLine(const ScaleReport& report) {
  const pbpr::bench::ChildResult& f = *report.file;
  const pbpr::bench::ChildResult& b = *report.bunny;
  const double ratio = f.firstFrameMs / b.firstFrameMs;
  return "first frame of " + std::to_string(f.points) + " points from a binary PLY / the bunny's " +
         "whole render (" + std::to_string(b.points) +
         " points from bun.conf) = " + fixed(f.firstFrameMs / 1000.0, 2) + " s / " +
         fixed(b.firstFrameMs / 1000.0, 2) + " s = " + fixed(ratio, 1) +
         "x (target: at most 5x: " + (ratio <= 5.0 ? "met" : "not met") + ")";
}

/// --plot-from: the plot of a saved --json document, nothing measured.
int replot(const Args& args) {
  if (args.plot.empty()) throw pbpr::UsageError("--plot-from needs --plot FILE.png");
  pbpr::checkImageOutputPath(args.plot);
  std::ifstream in(args.plotFrom);
  if (!in) throw pbpr::Error(args.plotFrom + ": cannot open for reading");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
    writePlot(args.plot, doc);
  } catch (const nlohmann::json::exception& e) {
    throw pbpr::Error(args.plotFrom + ": not a pbpr-bench --json document (" + e.what() + ")");
  }
  return kExitOk;
}

int run(const Args& args) {
  if (!args.plotFrom.empty()) return replot(args);
  // Every option is checked before anything is measured.
  const ScalePlan plan = planScale(args);
  const bool scaleRows = !plan.sizes.empty() || plan.filePoints > 0;

  pbpr::ContextOptions options;
  std::optional<pbpr::Backend> requested;
  if (!args.backend.empty()) requested = pbpr::parseBackend(args.backend);
  options.backend = pbpr::resolveBackend(requested);
  std::vector<Row> rows;
  std::vector<Coherence> coherence;
  pbpr::GlInfo info;
  {
    const std::vector<Model> models = args.scaleOnly ? std::vector<Model>{} : modelsFrom(args);
    auto context = pbpr::createContext(options);
    info = context->info();
    std::cerr << kProgram << ": " << info.backend << ", " << info.renderer << ", OpenGL "
              << info.version << "\n";
    pbpr::Renderer renderer(*context);

    // Every input is read before any timing, so that a bad one fails at once.
    std::vector<pbpr::PointCloud> clouds;
    for (const Model& model : models) {
      std::cerr << kProgram << ": loading " << model.name
                << (model.input != model.name ? " (" + model.input + ")" : std::string()) << "\n";
      clouds.push_back(pbpr::loadInputs({model.input}));
    }

    for (std::size_t m = 0; m < models.size(); ++m) {
      const Model& model = models[m];
      const pbpr::PointCloud& cloud = clouds[m];
      renderer.setPointCloud(cloud);
      std::vector<RowSpec> specs = {{pbpr::SurfaceMode::Hybrid, pbpr::PointPath::Raster}};
      if (renderer.computeAvailable()) {
        specs.push_back({pbpr::SurfaceMode::Hybrid, pbpr::PointPath::Compute});
      } else {
        std::cerr << kProgram << ": no compute row for " << model.name
                  << ": the context has OpenGL " << info.version
                  << ", the compute path needs 4.3\n";
      }
      specs.push_back({pbpr::SurfaceMode::Mesh, pbpr::PointPath::Auto});
      specs.push_back({pbpr::SurfaceMode::Splats, pbpr::PointPath::Auto});
      // The paper's painterly rows: pass one (hybrid) then the strokes.
      specs.push_back({pbpr::SurfaceMode::Hybrid, pbpr::PointPath::Raster, true});
      if (renderer.computeAvailable())
        specs.push_back({pbpr::SurfaceMode::Hybrid, pbpr::PointPath::Compute, true});
      for (const RowSpec& spec : specs) {
        if (std::optional<Row> row = measureRow(renderer, model, cloud.size(), spec, args))
          rows.push_back(std::move(*row));
      }
      if (args.coherenceFrames > 1) coherence.push_back(measureCoherence(renderer, model, args));
    }
  }  // the models' clouds and GL objects are gone before the children start

  ScaleReport scale;
  if (scaleRows) scale = measureScale(args, plan, rows);
  const bool comparison = scale.file && scale.bunny;

  // The JSON document: printed with --json, drawn with --plot.
  nlohmann::json j;
  {
    j["rows"] = nlohmann::json::array();
    for (const Row& r : rows) j["rows"].push_back(rowJson(r, args));
    j["machine"] = {{"backend", info.backend},
                    {"vendor", info.vendor},
                    {"renderer", info.renderer},
                    {"version", info.version},
                    {"glsl_version", info.glslVersion},
                    {"compute", info.hasCompute},
                    {"hardware_threads", std::thread::hardware_concurrency()},
                    {"date", utcNow()},
                    {"libpbpr", pbpr::runtimeVersion()}};
    nlohmann::json paper = nlohmann::json::array();
    for (const PaperFigure& p : kPaperTable) {
      paper.push_back({{"model", p.model},
                       {"s", rounded(p.s, 0.01)},
                       {"points", p.points},
                       {"normal_s", p.normalSeconds},
                       {"painterly_s", p.painterlySeconds}});
    }
    j["paper"] = {{"machine", kPaperMachine}, {"rows", paper}};
    j["coherence"] = nlohmann::json::array();
    for (const Coherence& c : coherence) {
      j["coherence"].push_back({{"model", c.model},
                                {"frames", c.frames},
                                {"warping_error_anchored", c.anchored},
                                {"warping_error_pixels", c.pixels},
                                {"ratio", c.pixels > 0.0 ? c.anchored / c.pixels : 0.0}});
    }
    if (scaleRows) {
      nlohmann::json sj = {{"sizes", plan.sizes},
                           {"errors", scale.errors},
                           {"skipped", scale.skipped},
                           {"frames", args.scaleFrames > 0 ? args.scaleFrames : args.frames}};
      if (!scale.plyPath.empty()) sj["ply"] = scale.plyPath;
      if (!args.plot.empty()) sj["plot"] = args.plot;
      if (comparison) {
        sj["file_vs_bunny"] = {
            {"file_points", scale.file->points},
            {"file_first_frame_ms", rounded(scale.file->firstFrameMs)},
            {"bunny_points", scale.bunny->points},
            {"bunny_first_frame_ms", rounded(scale.bunny->firstFrameMs)},
            {"ratio", rounded(scale.file->firstFrameMs / scale.bunny->firstFrameMs, 0.01)},
            {"target_ratio", 5.0}};
      }
      j["scale"] = sj;
    }
  }
  if (!args.plot.empty()) writePlot(args.plot, j);
  if (args.json) {
    std::cout << j.dump(2) << "\n";
    return scale.errors.empty() ? kExitOk : kExitRuntime;
  }
  std::cout << "GL: " << info.renderer << ", OpenGL " << info.version << " (" << info.backend
            << "), " << utcNow() << "\n";
  printTable(rows, args, std::cout);
  std::vector<std::string> ratios = ratioLines(rows);
  if (comparison) ratios.push_back(comparisonLine(scale));
  if (!ratios.empty()) std::cout << "\n";
  for (const std::string& line : ratios) std::cout << line << "\n";
  for (const Coherence& c : coherence) {
    std::cout << c.model << ": warping error over a " << c.frames
              << "-frame turntable (painterly, grain off): anchored " << fixed(c.anchored, 2)
              << ", pixels " << fixed(c.pixels, 2) << ", ratio "
              << fixed(c.pixels > 0.0 ? c.anchored / c.pixels : 0.0, 2) << "\n";
  }
  for (const std::string& e : scale.errors) std::cout << "not measured: " << e << "\n";
  for (const std::string& e : scale.skipped) std::cout << "skipped: " << e << "\n";
  return scale.errors.empty() ? kExitOk : kExitRuntime;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pbpr-bench: the paper's timing table (E-IBPR pass one) on this machine", kProgram};
  app.set_version_flag("--version", std::string("pbpr-bench ") + pbpr::kVersionString +
                                        " (libpbpr " + pbpr::runtimeVersion() + ")");
  app.footer(
      "Models: builtin:scene, the bunny (DIR/bunny_scans/bun.conf) unless --no-data, then each "
      "INPUT.\n"
      "Exit codes: 0 success, 1 runtime or input-data error, 2 usage error.\n"
      "Environment: PBPR_BACKEND=auto|egl|osmesa picks the GL context when --backend is not "
      "given.");
  Args args;
  app.add_option("INPUT", args.inputs, "Further models: a file path or builtin:NAME each");
  app.add_option("--data-dir", args.dataDir, "Folder with bunny_scans/bun.conf")
      ->capture_default_str();
  app.add_flag("--no-data", args.noData, "Skip the bunny (measure builtin:scene and INPUTs only)");
  app.add_option("--width", args.width, "Image width in pixels")
      ->check(CLI::Range(1, pbpr::kMaxImageSize))
      ->capture_default_str();
  app.add_option("--height", args.height, "Image height in pixels")
      ->check(CLI::Range(1, pbpr::kMaxImageSize))
      ->capture_default_str();
  app.add_option("--s", args.s, "Buffer ratio s = screen / buffer size, every row (0: automatic)")
      ->check(CLI::Range(0.0f, 1000.0f))
      ->capture_default_str();
  app.add_option("--frames", args.frames, "Timed frames per row (one turntable turn)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--coherence-frames", args.coherenceFrames,
                 "Turntable frames of the painterly warping-error measurement (0: skip)")
      ->check(CLI::Range(0, 3600))
      ->capture_default_str();
  app.add_option("--warmup", args.warmup, "Untimed frames per row before the timed ones")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--backend", args.backend,
                 "GL context: auto, egl or osmesa (default: PBPR_BACKEND, else auto)")
      ->check(CLI::IsMember({"auto", "egl", "osmesa"}, CLI::ignore_case));
  app.add_flag("--json", args.json,
               "One JSON object on stdout: {\"rows\": [...], \"machine\": {...}}");
  app.add_option("--scale", args.scale,
                 "Scale rows: builtin:dense:N for each N of the list (e.g. 1M,5M,20M; 100M when "
                 "asked), painterly, compute path, each in a child process: median frame, first "
                 "frame from the start, peak RSS");
  app.add_flag("--scale-raster", args.scaleRaster, "Scale rows on the raster point path as well");
  app.add_flag("--scale-file", args.scaleFile,
               "Also: builtin:dense:20M written once to a binary PLY (reused), its first frame "
               "from the file, against the bunny's whole render (load bun.conf, first frame)");
  app.add_option("--scale-file-points", args.scaleFilePoints, "Points of the --scale-file PLY")
      ->capture_default_str();
  app.add_option("--scratch-dir", args.scratchDir, "Where the --scale-file PLY is kept")
      ->capture_default_str();
  app.add_option("--scale-frames", args.scaleFrames,
                 "Timed frames of each scale row (default: --frames)")
      ->check(CLI::Range(1, 100000));
  app.add_flag("--scale-only", args.scaleOnly,
               "Only the scale rows: not builtin:scene, the bunny's table rows or INPUTs");
  app.add_flag("--scale-force", args.scaleForce,
               "Start scale rows even when they look larger than the free memory");
  app.add_option("--save-frames", args.saveFrames,
                 "Write each scale row's first frame as a PNG into this folder (made if missing)");
  app.add_option("--plot", args.plot,
                 "Draw the scale rows' frame and first-frame times against points (log axes) "
                 "into this PNG");
  app.add_option("--plot-from", args.plotFrom,
                 "Measure nothing: draw --plot from a saved --json document");

  // A scale row's child process: pbpr-bench run again with these (hidden).
  pbpr::bench::ChildArgs child;
  child.spec.timedFrames = false;  // --child-timed turns the timed frames on
  app.add_option("--child-input", child.spec.input)->group("");
  app.add_option("--child-label", child.spec.label)->group("");
  app.add_option("--child-path", child.path)->group("");
  app.add_flag("--child-timed", child.spec.timedFrames)->group("");
  app.add_option("--child-save", child.spec.saveFrame)->group("");
  app.add_option("--child-spawn-ns", child.spawnNs)->group("");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << kProgram << ": " << e.what() << " (run 'pbpr-bench --help' for usage)\n";
    return kExitUsage;
  }

  try {
    if (!child.spec.input.empty()) {
      pbpr::bench::FrameSettings settings;
      settings.width = args.width;
      settings.height = args.height;
      settings.s = args.s;
      settings.frames = args.frames;
      settings.warmup = args.warmup;
      settings.backend = args.backend;
      return pbpr::bench::childMain(child, settings);
    }
    return run(args);
  } catch (const pbpr::UsageError& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitRuntime;
  }
}
