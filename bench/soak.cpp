// pbpr-bench --soak (soak.h): many painterly turntable frames on one
// renderer, with the memory and the GL objects sampled on the way.

#include "soak.h"

#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#include "common/gl_info_json.h"
#include "common/options.h"
#include "common/timing.h"

namespace pbpr::bench {
namespace {

// The kinds of GL object in table order, with their names.
const std::vector<std::pair<const char*, long GlObjectCounts::*>>& kinds() {
  static const std::vector<std::pair<const char*, long GlObjectCounts::*>> k = {
      {"textures", &GlObjectCounts::textures},
      {"buffers", &GlObjectCounts::buffers},
      {"framebuffers", &GlObjectCounts::framebuffers},
      {"renderbuffers", &GlObjectCounts::renderbuffers},
      {"programs", &GlObjectCounts::programs},
      {"vertex_arrays", &GlObjectCounts::vertexArrays},
      {"queries", &GlObjectCounts::queries}};
  return k;
}

// What grew from the middle to the end: each GL kind, and RSS beyond the bound.
std::vector<std::string> growth(const SoakSample& middle, const SoakSample& end, double bound) {
  std::vector<std::string> out;
  for (const auto& [name, member] : kinds()) {
    if (end.gl.*member > middle.gl.*member) {
      out.push_back(std::string("live GL ") + name + " grew from " +
                    std::to_string(middle.gl.*member) + " at frame " +
                    std::to_string(middle.frame) + " to " + std::to_string(end.gl.*member) +
                    " at frame " + std::to_string(end.frame) + " (a leak)");
    }
  }
  const double rss = end.rssMiB - middle.rssMiB;
  if (rss > bound) {
    out.push_back("RSS grew by " + fixed(rss, 1) + " MiB from frame " +
                  std::to_string(middle.frame) + " to frame " + std::to_string(end.frame) +
                  ", more than the bound of " + fixed(bound, 1) + " MiB (--soak-rss-growth)");
  }
  return out;
}

}  // namespace

double residentMiB() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      double kib = 0.0;
      fields >> kib;
      return kib / 1024.0;
    }
  }
  return 0.0;
}

SoakResult runSoak(const SoakArgs& soak, const FrameSettings& frame, const std::string& model) {
  if (soak.frames < 3) throw UsageError("--soak needs at least 3 frames (start, middle, end)");
  if (!(soak.rssGrowthBoundMiB >= 0.0))
    throw UsageError("--soak-rss-growth must be a number of MiB, 0 or more");
  EibprSettings settings = frame.eibpr;
  settings.validate();
  const PainterlySettings painterly;
  painterly.validate();

  SoakResult r;
  r.model = model.empty() ? "builtin:scene" : model;
  r.width = settings.width;
  r.height = settings.height;
  r.rssGrowthBoundMiB = soak.rssGrowthBoundMiB;
  const PointCloud cloud = loadInputs({r.model});
  r.points = cloud.size();

  ContextOptions options;
  options.backend = app::chosenBackend(frame.backend);
  auto context = createContext(options);
  r.info = context->info();
  std::cerr << kProgram << ": soak: " << r.info.backend << ", " << r.info.renderer << ", OpenGL "
            << r.info.version << "\n";
  std::cerr << kProgram << ": soak: " << soak.frames << " painterly frames of " << r.model << " ("
            << r.points << " points) at " << r.width << " x " << r.height << "\n";
  Renderer renderer(*context);
  renderer.setPointCloud(cloud);

  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const WorldSphere sphere = renderer.framingSphere();
  const int middle = std::max(2, (soak.frames + 1) / 2);
  auto since = app::Clock::now();
  auto lastLog = since;
  int sinceFrame = 0;
  for (int i = 1; i <= soak.frames; ++i) {
    const Camera camera =
        turntableFrame(sphere, aspect, (i - 1) % kSoakTurnFrames, kSoakTurnFrames);
    const Frame f = renderer.renderPainterly(camera, settings, painterly);
    if (f.color.empty()) throw Error("soak: frame " + std::to_string(i) + " came back empty");
    if (i == 1 || i == middle || i == soak.frames) {
      SoakSample s;
      s.when = i == 1 ? "start" : i == middle ? "middle" : "end";
      s.frame = i;
      s.rssMiB = residentMiB();
      s.gl = liveGlObjects();
      s.msPerFrame = app::msSince(since) / (i - sinceFrame);
      r.samples.push_back(s);
      since = app::Clock::now();
      sinceFrame = i;
    }
    if (app::secondsSince(lastLog) >= 30.0) {
      std::cerr << kProgram << ": soak: frame " << i << " of " << soak.frames << ", RSS "
                << fixed(residentMiB(), 1) << " MiB, " << liveGlObjects().total()
                << " GL objects\n";
      lastLog = app::Clock::now();
    }
  }
  r.failures = growth(r.samples.at(1), r.samples.back(), soak.rssGrowthBoundMiB);
  return r;
}

void printSoak(const SoakResult& r, std::ostream& out) {
  out << "soak: " << r.samples.back().frame << " painterly turntable frames of " << r.model << " ("
      << r.points << " points), " << r.width << " x " << r.height << ", " << r.info.backend << " ("
      << r.info.renderer << ")\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-7s %7s %9s %6s %6s %6s %6s %6s %6s %6s %9s\n", "when",
                "frame", "RSS MiB", "tex", "buf", "fbo", "rbo", "prog", "vao", "query", "ms/frame");
  out << line;
  for (const SoakSample& s : r.samples) {
    std::snprintf(line, sizeof line, "%-7s %7d %9.1f %6ld %6ld %6ld %6ld %6ld %6ld %6ld %9.1f\n",
                  s.when.c_str(), s.frame, s.rssMiB, s.gl.textures, s.gl.buffers, s.gl.framebuffers,
                  s.gl.renderbuffers, s.gl.programs, s.gl.vertexArrays, s.gl.queries, s.msPerFrame);
    out << line;
  }
  if (r.failures.empty()) {
    out << "no growth from the middle to the end: GL objects flat, RSS "
        << (r.samples.back().rssMiB >= r.samples.at(1).rssMiB ? "+" : "")
        << fixed(r.samples.back().rssMiB - r.samples.at(1).rssMiB, 1) << " MiB (bound "
        << fixed(r.rssGrowthBoundMiB, 1) << " MiB)\n";
  }
  for (const std::string& f : r.failures) out << "FAILED: " << f << "\n";
}

nlohmann::json soakJson(const SoakResult& r) {
  nlohmann::json samples = nlohmann::json::array();
  for (const SoakSample& s : r.samples) {
    nlohmann::json gl = nlohmann::json::object();
    for (const auto& [name, member] : kinds()) gl[name] = s.gl.*member;
    samples.push_back({{"when", s.when},
                       {"frame", s.frame},
                       {"rss_mib", s.rssMiB},
                       {"gl_objects", gl},
                       {"ms_per_frame", s.msPerFrame}});
  }
  return {{"soak",
           {{"model", r.model},
            {"points", r.points},
            {"frames", r.samples.back().frame},
            {"width", r.width},
            {"height", r.height},
            {"effect", "painterly"},
            {"turn_frames", kSoakTurnFrames},
            {"rss_growth_bound_mib", r.rssGrowthBoundMiB},
            {"samples", samples},
            {"failures", r.failures},
            {"ok", r.failures.empty()}}},
          {"machine", app::toJson(r.info)}};
}

}  // namespace pbpr::bench
