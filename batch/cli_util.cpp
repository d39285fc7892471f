// pbpr-batch's shared helpers (cli_util.h).

#include "cli_util.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/help_export.h"
#include "common/options.h"

namespace pbpr::cli {

glm::dvec3 parseVec3(const std::string& text, const std::string& option) {
  glm::dvec3 v(0.0);
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    const bool last = i == 2;
    if (last != (comma == std::string::npos)) {
      throw CLI::ValidationError(option, "expects three numbers x,y,z, got '" + text + "'");
    }
    const std::string part = text.substr(start, last ? std::string::npos : comma - start);
    char* end = nullptr;
    const double f = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(f)) {
      throw CLI::ValidationError(option, "'" + part + "' in '" + text + "' is not a finite number");
    }
    v[i] = f;
    start = comma + 1;
  }
  return v;
}

CLI::Validator vec3Validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          parseVec3(s, "");
        } catch (const CLI::ValidationError&) {
          return "expects three finite numbers x,y,z, got '" + s + "'";
        }
        return {};
      },
      "X,Y,Z");
}

CLI::Validator fpsValidator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !(v > 0.0 && v <= kMaxFps)) {
          char top[16];
          std::snprintf(top, sizeof top, "%g", kMaxFps);
          return "frames per second must be above 0 and at most " + std::string(top) + ", got '" +
                 s + "'";
        }
        return {};
      },
      "FPS");
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void addInputOptions(CLI::App& cmd, InputArgs& args) {
  cmd.add_option(
         "INPUT", args.inputs,
         "Point files (.ply .pcd .las .ptx .e57 .obj .xyz .txt .pts .csv .splat), Stanford .conf "
         "alignments or builtin:NAME (builtin:scene, builtin:sphere, builtin:dense:N); "
         "several are merged, each file a scan")
      ->required()
      ->check(app::completions(app::builtinInputs(), app::Complete::Files));
  app::addOption(cmd, "--denoise", args.denoise,
                 "Denoising: none, light (sor), strong (sor,ror,mls) or a comma list of sor, ror, "
                 "voxel, mls")
      ->check(app::completions({"none", "light", "strong", "sor", "ror", "voxel", "mls"}));
  DenoiseOptions& t = args.tuning;
  app::addOption(cmd, "--sor-k", t.sorNeighbors, "Statistical outlier removal: neighbours k");
  app::addOption(cmd, "--sor-std", t.sorStddevs,
                 "Statistical outlier removal: remove beyond mean + this x stddev");
  app::addOption(cmd, "--ror-radius", t.rorRadius,
                 "Radius outlier removal: radius in sampling intervals");
  app::addOption(cmd, "--ror-min", t.rorMinNeighbors,
                 "Radius outlier removal: minimum neighbours within the radius");
  app::addOption(cmd, "--voxel-size", t.voxelSize, "Voxel grid: cell edge in sampling intervals");
  app::addOption(cmd, "--mls-radius", t.mlsRadius,
                 "Moving least squares: radius in sampling intervals");
  app::addOption(cmd, "--mls-order", t.mlsOrder, "Moving least squares: polynomial order");
  cmd.add_flag("--strict", args.strict,
               "Make the load's warnings errors (exit 1): a LAS header that its records "
               "contradict, an extension that lies, NaN intensities, ...");
}

std::function<void(const LoadProgress&)> loadProgressPrinter() {
  // A load of a few seconds says nothing: lines start once a file has taken
  // kQuiet seconds, then come at most every kQuiet seconds, and a last one
  // gives the rate. Whole lines, not a redrawn bar: they read the same in a
  // log as on a terminal.
  constexpr double kQuiet = 2.0;
  auto lastLine = std::make_shared<double>(-1.0);
  return [lastLine](const LoadProgress& p) {
    const double mb = 1e-6;
    if (p.stage == "done") {
      if (p.elapsedSeconds > kQuiet) {
        std::fprintf(stderr, "loaded %s: %.0f MB in %.1f s (%.0f MB/s)\n", p.input.c_str(),
                     static_cast<double>(p.bytesTotal) * mb, p.elapsedSeconds,
                     static_cast<double>(p.bytesTotal) * mb / p.elapsedSeconds);
      }
      *lastLine = -1.0;
      return;
    }
    if (p.elapsedSeconds <= kQuiet) return;
    if (*lastLine >= 0.0 && p.elapsedSeconds - *lastLine < kQuiet) return;
    *lastLine = p.elapsedSeconds;
    const std::string stage = p.stage == "reading" ? std::string() : " (" + p.stage + ")";
    std::fprintf(stderr, "loading %s%s: %.0f%% (%.0f of %.0f MB, %.1f s)\n", p.input.c_str(),
                 stage.c_str(), 100.0 * p.fraction, static_cast<double>(p.bytesDone) * mb,
                 static_cast<double>(p.bytesTotal) * mb, p.elapsedSeconds);
  };
}

PointCloud loadFromArgs(const InputArgs& args, LoadReport* reportOut, bool quiet, bool progress) {
  LoadOptions options;
  options.computeSamplingInterval = args.samplingInterval;
  options.strict = args.strict;
  if (progress) options.progress = loadProgressPrinter();
  const DenoiseOptions steps = DenoiseOptions::parse(args.denoise);
  options.denoise = args.tuning;
  options.denoise.statisticalOutliers = steps.statisticalOutliers;
  options.denoise.radiusOutliers = steps.radiusOutliers;
  options.denoise.voxelGrid = steps.voxelGrid;
  options.denoise.movingLeastSquares = steps.movingLeastSquares;
  LoadReport local;
  LoadReport& report = reportOut != nullptr ? *reportOut : local;
  PointCloud cloud = loadInputs(args.inputs, options, &report);
  if (!quiet) {
    for (const std::string& w : report.warnings) std::cerr << "warning: " << w << "\n";
    for (const LoadReport::Input& in : report.inputs) {
      if (in.droppedNonFinite > 0) {
        std::cerr << "note: " << in.input << ": dropped " << in.droppedNonFinite
                  << " non-finite entries (NaN/Inf: range-grid holes or bad points)\n";
      }
    }
    for (const DenoiseStepReport& d : report.denoise) {
      std::cerr << "denoise " << d.step << " (" << d.parameters << "): " << d.pointsBefore << " -> "
                << d.pointsAfter << " points (" << (d.pointsBefore - d.pointsAfter) << " removed";
      if (d.moved > 0)
        std::cerr << ", " << d.moved << " moved by " << d.meanDisplacement << " on average";
      std::cerr << ", " << static_cast<long>(d.milliseconds) << " ms)\n";
    }
  }
  return cloud;
}

bool lasQuantizationOf(const LoadReport& report, glm::dvec3& scale, glm::dvec3& offset) {
  if (report.inputs.size() != 1) return false;
  const auto& meta = report.inputs.front().metadata;
  const auto s = meta.find("las.scale"), o = meta.find("las.offset");
  if (s == meta.end() || o == meta.end()) return false;
  std::istringstream ss(s->second), os(o->second);
  return static_cast<bool>(ss >> scale.x >> scale.y >> scale.z) &&
         static_cast<bool>(os >> offset.x >> offset.y >> offset.z);
}

}  // namespace pbpr::cli
