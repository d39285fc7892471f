// pbpr-bench's reporting (report.h): the paper's table and our figures
// beside it, the plain table with its ratio lines, the JSON document, the
// scale plot.

#include "report.h"

#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/version.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include "common/gl_info_json.h"
#include "plot.h"

namespace pbpr::bench {
namespace {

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

double rounded(double v, double step = 1e-3) {
  return std::round(v / step) * step;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream out;
  out << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return out.str();
}

nlohmann::json rowJson(const Row& r, const Args& args) {
  nlohmann::json passes = nlohmann::json::object();
  for (const auto& [name, ms] : r.passes) passes[name] = rounded(ms);
  nlohmann::json j = {{"model", r.model},
                      {"points", r.points},
                      {"s", rounded(r.stats.bufferRatio, 1e-4)},
                      {"width", args.frame.eibpr.width},
                      {"height", args.frame.eibpr.height},
                      {"effect", r.effect},
                      {"surface", std::string(toString(r.surface))},
                      {"point_path", std::string(toString(r.path))},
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
    const ChildResult& c = *r.child;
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
std::vector<std::string> ratioLines(const std::vector<Row>& rows) {
  std::vector<std::string> lines;
  std::vector<std::string> modelOrder;
  for (const Row& r : rows) {
    if (std::find(modelOrder.begin(), modelOrder.end(), r.model) == modelOrder.end())
      modelOrder.push_back(r.model);
  }
  for (const std::string& model : modelOrder) {
    for (const Row& splats : rows) {
      if (splats.model != model || splats.surface != SurfaceMode::Splats) continue;
      for (const Row& hybrid : rows) {
        if (hybrid.model != model || hybrid.surface != SurfaceMode::Hybrid ||
            hybrid.effect != "normal" || hybrid.path != splats.path || splats.medianMs <= 0.0)
          continue;
        lines.push_back(model + ": hybrid / splats (" + std::string(toString(splats.path)) +
                        ") = " + fixed(hybrid.medianMs, 1) + " ms / " + fixed(splats.medianMs, 1) +
                        " ms = " + fixed(hybrid.medianMs / splats.medianMs, 2) + "x");
      }
    }
    const PaperFigure* p = paperFigureFor(model);
    if (p == nullptr) continue;
    for (const Row& hybrid : rows) {
      if (hybrid.model != model || hybrid.surface != SurfaceMode::Hybrid || hybrid.medianMs <= 0.0)
        continue;
      const double ours = hybrid.medianMs / 1000.0;
      const bool painterly = hybrid.effect == "painterly";
      const double paper = painterly ? p->painterlySeconds : p->normalSeconds;
      lines.push_back(model + " " + hybrid.effect + " (" + std::string(toString(hybrid.path)) +
                      "): paper " + fixed(paper, 2) + " s / ours " + fixed(ours, 3) +
                      " s = " + fixed(paper / ours, 1) + "x  (paper: " + p->model + ", " +
                      std::to_string(p->points) + " points, s " + fixed(p->s, 2) + ", " +
                      hybrid.effect + " effect, " + kPaperMachine +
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
    std::vector<std::string> c = {
        model,
        std::to_string(r.points),
        fixed(r.stats.bufferRatio, 2),
        std::to_string(args.frame.eibpr.width) + "x" + std::to_string(args.frame.eibpr.height),
        r.effect,
        std::string(toString(r.surface)),
        std::string(toString(r.path)),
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
    out << "(times in ms: medians over " << args.frame.frames << " turntable frames after "
        << args.frame.warmup << " warm-up frame(s) per row; passes timed with glFinish)\n";
  }
  if (children) {
    const int scaleFrames = args.scaleFrameCount();
    out << "(scale, file and end-to-end rows: each a child process; painterly, " << scaleFrames
        << " timed frames after " << std::max(args.frame.warmup, 1)
        << " warm-up frame(s) for the scale rows; first ms = from the child's start to the first "
           "painterly frame: start-up, load or generation, GL context, upload, the frame; peak "
           "MB = the child's peak RSS)\n";
  }
}

/// "first frame of N points from a binary PLY / the bunny's whole render".
std::string comparisonLine(const ScaleReport& report) {
  const ChildResult& f = *report.file;
  const ChildResult& b = *report.bunny;
  const double ratio = f.firstFrameMs / b.firstFrameMs;
  return "first frame of " + std::to_string(f.points) + " points from a binary PLY / the bunny's " +
         "whole render (" + std::to_string(b.points) +
         " points from bun.conf) = " + fixed(f.firstFrameMs / 1000.0, 2) + " s / " +
         fixed(b.firstFrameMs / 1000.0, 2) + " s = " + fixed(ratio, 1) +
         "x (target: at most 5x: " + (ratio <= 5.0 ? "met" : "not met") + ")";
}

// ", with K=V, K2=V2" for a path row's --path-set overrides; empty without.
std::string setsText(const std::vector<std::string>& sets) {
  std::string text;
  for (const std::string& set : sets) text += (text.empty() ? ", with " : ", ") + set;
  return text;
}

}  // namespace

nlohmann::json reportJson(const Measurements& m, const Args& args, const ScalePlan& plan) {
  nlohmann::json j;
  j["rows"] = nlohmann::json::array();
  for (const Row& r : m.rows) j["rows"].push_back(rowJson(r, args));
  nlohmann::json machine = app::toJson(m.info);
  machine["hardware_threads"] = std::thread::hardware_concurrency();
  machine["date"] = utcNow();
  machine["libpbpr"] = runtimeVersion();
  j["machine"] = machine;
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
  for (const Coherence& c : m.coherence) {
    j["coherence"].push_back({{"model", c.model},
                              {"frames", c.frames},
                              {"warping_error_anchored", c.anchored},
                              {"warping_error_pixels", c.pixels},
                              {"ratio", c.ratio()}});
  }
  j["paths"] = nlohmann::json::array();
  for (const PathCoherence& c : m.paths) {
    j["paths"].push_back({{"model", c.model},
                          {"path", c.path},
                          {"grain", c.grain},
                          {"frames", c.frames},
                          {"warping_error_pass_one", c.passOne},
                          {"warping_error_anchored", c.anchored},
                          {"warping_error_pixels", c.pixels},
                          {"anchored_over_pass_one", c.anchoredOverPassOne()},
                          {"anchored_over_pixels", c.anchoredOverPixels()}});
    if (c.style != "default") j["paths"].back()["style"] = c.style;
    if (!c.sets.empty()) j["paths"].back()["sets"] = c.sets;
  }
  if (plan.any()) {
    nlohmann::json sj = {{"sizes", plan.sizes},
                         {"errors", m.scale.errors},
                         {"skipped", m.scale.skipped},
                         {"frames", args.scaleFrameCount()}};
    if (!m.scale.plyPath.empty()) sj["ply"] = m.scale.plyPath;
    if (!args.plot.empty()) sj["plot"] = args.plot;
    if (m.scale.file && m.scale.bunny) {
      sj["file_vs_bunny"] = {
          {"file_points", m.scale.file->points},
          {"file_first_frame_ms", rounded(m.scale.file->firstFrameMs)},
          {"bunny_points", m.scale.bunny->points},
          {"bunny_first_frame_ms", rounded(m.scale.bunny->firstFrameMs)},
          {"ratio", rounded(m.scale.file->firstFrameMs / m.scale.bunny->firstFrameMs, 0.01)},
          {"target_ratio", 5.0}};
    }
    j["scale"] = sj;
  }
  return j;
}

void printReport(const Measurements& m, const Args& args, std::ostream& out) {
  out << "GL: " << m.info.renderer << ", OpenGL " << m.info.version << " (" << m.info.backend
      << "), " << utcNow() << "\n";
  printTable(m.rows, args, out);
  std::vector<std::string> ratios = ratioLines(m.rows);
  if (m.scale.file && m.scale.bunny) ratios.push_back(comparisonLine(m.scale));
  if (!ratios.empty()) out << "\n";
  for (const std::string& line : ratios) out << line << "\n";
  for (const Coherence& c : m.coherence) {
    out << c.model << ": warping error over a " << c.frames
        << "-frame turntable (painterly, grain off): anchored " << fixed(c.anchored, 2)
        << ", pixels " << fixed(c.pixels, 2) << ", ratio " << fixed(c.ratio(), 2) << "\n";
  }
  for (const PathCoherence& c : m.paths) {
    out << c.model << ": warping error along a " << c.frames << "-frame " << c.path
        << " (painterly, " << c.style << " style" << setsText(c.sets) << ", grain " << c.grain
        << "): pass one " << fixed(c.passOne, 2) << ", anchored " << fixed(c.anchored, 2) << " ("
        << fixed(c.anchoredOverPassOne(), 2) << "x pass one), pixels " << fixed(c.pixels, 2)
        << " (anchored / pixels " << fixed(c.anchoredOverPixels(), 2) << ")\n";
  }
  for (const std::string& e : m.scale.errors) out << "not measured: " << e << "\n";
  for (const std::string& e : m.scale.skipped) out << "skipped: " << e << "\n";
}

/// The plot of a run's JSON document (this run's, or a saved one with
/// --plot-from): per point path, the scale rows' median frame (solid) and
/// first frame from the start (dashed); the --scale-file and end-to-end
/// rows' first frames as single points.
void writePlot(const std::string& path, const nlohmann::json& doc) {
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
  // The target for the file row (docs/benchmarks.md): 5 x the bunny's whole render.
  PlotReference target;
  for (const nlohmann::json& r : rows) {
    if (r.value("kind", "") == "end-to-end") {
      target.ms = 5.0 * r.at("first_frame_ms").get<double>();
      target.label = "target for the file: 5 x " + r.at("model").get<std::string>();
      target.colour = cv::Scalar(60, 150, 40);
    }
  }
  writeScalePlot(path, series, title, note, target);
  std::cerr << kProgram << ": plot " << path << "\n";
}

/// --plot-from: the plot of a saved --json document, nothing measured.
void replot(const Args& args) {
  if (args.plot.empty()) throw UsageError("--plot-from needs --plot FILE.png");
  checkImageOutputPath(args.plot);
  std::ifstream in(args.plotFrom);
  if (!in) throw Error(args.plotFrom + ": cannot open for reading");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
    writePlot(args.plot, doc);
  } catch (const nlohmann::json::exception& e) {
    throw Error(args.plotFrom + ": not a pbpr-bench --json document (" + e.what() + ")");
  }
}

}  // namespace pbpr::bench
