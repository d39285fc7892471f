// convert's COPC output: one input (or several to denoise) loaded as for
// every command and written by writePointCloudCopc; several files written
// by writeInputsCopc, which loads them one at a time.
#include "convert_copc.h"

#include <pbpr/copc.h>
#include <pbpr/error.h>
#include <pbpr/stream.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>

#include "common/main.h"
#include "common/timing.h"

namespace pbpr::cli {

bool isCopcOutput(const std::string& path) {
  const std::string suffix = ".copc.laz";
  if (path.size() < suffix.size()) return false;
  std::string tail = path.substr(path.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return tail == suffix;
}

int runConvertCopc(const InputArgs& input, const std::string& output,
                   const std::string& memoryLimit) {
  CopcWriteOptions options;
  if (!memoryLimit.empty()) options.memoryLimit = parseMemorySize(memoryLimit, "--memory-limit");
  // The folder is checked before the work: a bad -o fails at once.
  const std::filesystem::path out(output);
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(output + ": folder " + dir.string() + " does not exist");
  const auto t0 = app::Clock::now();
  CopcWriteReport r;
  std::string how;
  if (input.inputs.size() > 1 && !DenoiseOptions::parse(input.denoise).any()) {
    // Several files (tiles): each loaded on its own while the octree is
    // built, never all at once.
    LoadOptions load;
    load.computeSamplingInterval = false;
    load.strict = input.strict;
    load.progress = loadProgressPrinter();
    LoadReport report;
    r = writeInputsCopc(output, input.inputs, load, options, &report);
    for (const std::string& w : report.warnings) std::cerr << "warning: " << w << "\n";
    how =
        "inputs read one at a time, " + std::to_string(static_cast<long>(app::msSince(t0))) + " ms";
  } else {
    InputArgs args = input;
    args.samplingInterval = false;  // a COPC file does not keep it
    LoadReport report;
    const PointCloud cloud = loadFromArgs(args, &report);
    cli::keepLasQuantization(report, options);
    const double loadMs = app::msSince(t0);
    r = writePointCloudCopc(output, cloud, options);
    how = "loading " + std::to_string(static_cast<long>(loadMs)) + " ms, writing " +
          std::to_string(static_cast<long>(app::msSince(t0) - loadMs)) + " ms";
  }
  std::cerr << "pbpr-batch: wrote " << output << " (COPC, point format " << r.pointFormat << ", "
            << r.points << " points in " << r.nodes << (r.nodes == 1 ? " node" : " nodes")
            << ", depth " << r.depth << ", " << r.fileBytes / 1000000 << " MB";
  if (r.bucketPasses > 0)
    std::cerr << "; " << r.bucketPasses << (r.bucketPasses == 1 ? " pass" : " passes")
              << " through " << r.tempBytes / 1000000 << " MB of temporary files";
  std::cerr << "; " << how << ")\n";
  return app::kExitOk;
}

}  // namespace pbpr::cli
