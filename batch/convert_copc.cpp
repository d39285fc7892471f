// convert's COPC output: the inputs loaded as for every command, then the
// octree built and written by writePointCloudCopc.
#include "convert_copc.h"

#include <pbpr/copc.h>
#include <pbpr/error.h>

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
  if (!memoryLimit.empty()) options.memoryLimit = parseByteSize(memoryLimit);
  // The folder is checked before the work: a bad -o fails at once.
  const std::filesystem::path out(output);
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(output + ": folder " + dir.string() + " does not exist");
  const auto t0 = app::Clock::now();
  InputArgs args = input;
  args.samplingInterval = false;  // a COPC file does not keep it
  const PointCloud cloud = loadFromArgs(args);
  const double loadMs = app::msSince(t0);
  const CopcWriteReport r = writePointCloudCopc(output, cloud, options);
  std::cerr << "pbpr-batch: wrote " << output << " (COPC, point format " << r.pointFormat << ", "
            << r.points << " points in " << r.nodes << " nodes, depth " << r.depth << ", "
            << r.fileBytes / 1000000 << " MB";
  if (r.bucketPasses > 0)
    std::cerr << "; " << r.bucketPasses << " passes through " << r.tempBytes / 1000000
              << " MB of temporary files";
  std::cerr << "; loading " << static_cast<long>(loadMs) << " ms, writing "
            << static_cast<long>(app::msSince(t0) - loadMs) << " ms)\n";
  return app::kExitOk;
}

}  // namespace pbpr::cli
