// pbpr-bench: the paper's timing table, measured on this machine.
//
//   pbpr-bench [INPUT...] [--data-dir DIR] [--no-data] [--width 512] [--height 512]
//              [--s 2.72] [--frames 20] [--warmup 3] [--backend auto|egl|osmesa] [--json]
//
// For each model (builtin:scene, the Stanford bunny from DIR/bunny_scans/bun.conf
// when present, then every INPUT) it renders pass one of the paper (E-IBPR,
// the "normal" effect) on a turntable camera and reports the median frame
// time and the median of each pass, for: the hybrid surface on the raster
// point path and on the compute point path (when the context has GL 4.3),
// the mesh-only surface and the plain splat baseline on the best path.
//
// Exit codes: 0 success, 1 runtime or input-data error (no GL context, an
// unreadable input), 2 usage error. Progress and notes go to stderr; stdout
// carries only the table (or, with --json, one JSON object).

#include <pbpr/camera.h>
#include <pbpr/coherence.h>
#include <pbpr/context.h>
#include <pbpr/eibpr.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>
#include <pbpr/version.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef PBPR_BENCH_DATA_DIR
#define PBPR_BENCH_DATA_DIR ""
#endif

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;
constexpr const char* kProgram = "pbpr-bench";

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
};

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
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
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

// A turntable around +y through the bounding sphere's centre, at the default
// framing distance: frame i of n looks from 360 i / n degrees.
pbpr::Camera turntableCamera(const pbpr::BoundingSphere& sphere, float aspect, int i, int n) {
  const float angle = glm::radians(360.0f * static_cast<float>(i) / static_cast<float>(n));
  // The default framing looks along -z; rotate that direction about +y.
  const glm::vec3 direction(-std::sin(angle), 0.0f, -std::cos(angle));
  return pbpr::Camera::framing(sphere.centre, sphere.radius, aspect, 40.0f, direction,
                               glm::vec3(0.0f, 1.0f, 0.0f));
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

std::vector<Model> modelsFrom(const Args& args) {
  std::vector<Model> models{{"builtin:scene", "builtin:scene"}};
  if (args.noData) {
    std::cerr << kProgram << ": --no-data: not measuring the bunny\n";
  } else {
    const std::filesystem::path conf =
        (std::filesystem::path(args.dataDir) / "bunny_scans" / "bun.conf").lexically_normal();
    std::error_code ec;
    if (!args.dataDir.empty() && std::filesystem::is_regular_file(conf, ec)) {
      models.push_back({"bunny", conf.string()});
    } else {
      std::cerr << kProgram << ": no bunny at " << conf.string()
                << " (give --data-dir DIR with bunny_scans/bun.conf): skipped\n";
    }
  }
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
                      {"frames", r.frames}};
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
  std::vector<std::vector<std::string>> cells{header};
  for (const Row& r : rows) {
    std::vector<std::string> c = {r.model,
                                  std::to_string(r.points),
                                  fixed(r.stats.bufferRatio, 2),
                                  std::to_string(args.width) + "x" + std::to_string(args.height),
                                  r.effect,
                                  std::string(pbpr::toString(r.surface)),
                                  std::string(pbpr::toString(r.path)),
                                  fixed(r.medianMs, 1)};
    for (const std::string& name : passNames) {
      auto it = std::find_if(r.passes.begin(), r.passes.end(),
                             [&](const auto& p) { return p.first == name; });
      c.push_back(it == r.passes.end() ? "-" : fixed(it->second, 1));
    }
    c.push_back(r.medianMs > 0.0 ? fixed(1000.0 / r.medianMs, 1) : "-");
    cells.push_back(std::move(c));
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& c : cells) {
    for (std::size_t i = 0; i < c.size(); ++i) widths[i] = std::max(widths[i], c[i].size());
  }
  // Text columns (model .. path) left-aligned, numbers right-aligned.
  const std::size_t firstNumeric = 7;
  for (const auto& c : cells) {
    std::string line;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string pad(widths[i] - c[i].size(), ' ');
      const bool text = i < firstNumeric && i != 1 && i != 2;
      line += text ? c[i] + pad : pad + c[i];
      if (i + 1 < c.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
  out << "(times in ms: medians over " << args.frames << " turntable frames after " << args.warmup
      << " warm-up frame(s) per row; passes timed with glFinish)\n";
}

int run(const Args& args) {
  const std::vector<Model> models = modelsFrom(args);

  pbpr::ContextOptions options;
  std::optional<pbpr::Backend> requested;
  if (!args.backend.empty()) requested = pbpr::parseBackend(args.backend);
  options.backend = pbpr::resolveBackend(requested);
  auto context = pbpr::createContext(options);
  const pbpr::GlInfo info = context->info();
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

  std::vector<Row> rows;
  std::vector<Coherence> coherence;
  for (std::size_t m = 0; m < models.size(); ++m) {
    const Model& model = models[m];
    const pbpr::PointCloud& cloud = clouds[m];
    renderer.setPointCloud(cloud);
    std::vector<RowSpec> specs = {{pbpr::SurfaceMode::Hybrid, pbpr::PointPath::Raster}};
    if (renderer.computeAvailable()) {
      specs.push_back({pbpr::SurfaceMode::Hybrid, pbpr::PointPath::Compute});
    } else {
      std::cerr << kProgram << ": no compute row for " << model.name << ": the context has OpenGL "
                << info.version << ", the compute path needs 4.3\n";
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

  if (args.json) {
    nlohmann::json j;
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
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "GL: " << info.renderer << ", OpenGL " << info.version << " (" << info.backend
            << "), " << utcNow() << "\n";
  printTable(rows, args, std::cout);
  const std::vector<std::string> ratios = ratioLines(rows);
  if (!ratios.empty()) std::cout << "\n";
  for (const std::string& line : ratios) std::cout << line << "\n";
  for (const Coherence& c : coherence) {
    std::cout << c.model << ": warping error over a " << c.frames
              << "-frame turntable (painterly, grain off): anchored " << fixed(c.anchored, 2)
              << ", pixels " << fixed(c.pixels, 2) << ", ratio "
              << fixed(c.pixels > 0.0 ? c.anchored / c.pixels : 0.0, 2) << "\n";
  }
  return kExitOk;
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << kProgram << ": " << e.what() << " (run 'pbpr-bench --help' for usage)\n";
    return kExitUsage;
  }

  try {
    return run(args);
  } catch (const pbpr::UsageError& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitRuntime;
  }
}
