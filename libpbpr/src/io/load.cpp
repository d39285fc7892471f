// INPUT strings to PointClouds: builtin:NAME, or a file through the format
// table (io/format_table.h), then merging, denoising and the sampling interval.
#include <pbpr/builtin.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/world_points.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/format_table.h"
#include "io/raw_scan.h"
#include "io/read_context.h"

namespace pbpr {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kBuiltinPrefix = "builtin:";
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The checks every file gets before a reader opens it: exists, is a regular
// file (a FIFO would block a reader forever), is not empty, can be opened.
void checkReadableFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(path + ": no such file");
  if (fs::is_directory(st)) throw Error(path + ": is a folder, not a point file");
  if (!fs::is_regular_file(st)) throw Error(path + ": not a regular file");
  if (fs::file_size(path, ec) == 0) throw Error(path + ": the file is empty (0 bytes)");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw Error(path + ": cannot open for reading: " + std::strerror(errno));
  char c = 0;
  if (!probe.read(&c, 1)) throw Error(path + ": cannot read: " + std::strerror(errno));
}

void finishFile(const std::string& path, const io::ReadContext& context, LoadReport::Input& info) {
  const std::uint64_t total = context.bytesTotal;
  context.report(path, "done", total, total);
  for (const auto& [key, value] : context.metadata) info.metadata[key] = value;
  // A .conf lists each reader of its scans once.
  if ((", " + info.reader + ", ").find(", " + context.reader + ", ") == std::string::npos)
    info.reader += (info.reader.empty() ? "" : ", ") + context.reader;
}

// The reading of one file through its row of the format table: the
// readers LoadOptions::reader picks, in order, until one takes the file.
class FileLoad {
 public:
  FileLoad(const std::string& path, const LoadOptions& options, LoadReport::Input& info,
           std::vector<std::string>& warnings)
      : path_(path), options_(options), info_(info), warnings_(warnings) {
    checkReadableFile(path);
    const std::size_t before = warnings.size();
    format_ = &io::formatFor(path, &warnings);
    if (options.strict && warnings.size() > before) throw io::strictError(warnings.back());
    context_.progress = &options.progress;
    context_.warnings = &warnings;
    context_.strict = options.strict;
    // readMember captures this object: it is neither copied nor moved.
    context_.readMember = [this](const std::string& member) {
      return FileLoad(member, options_, info_, warnings_).scan();
    };
  }

  FileLoad(const FileLoad&) = delete;
  FileLoad& operator=(const FileLoad&) = delete;

  // One file as a RawScan in double (a .conf's scan, to be transformed).
  io::RawScan scan() {
    io::RawScan scan;
    for (const io::FormatReader* r : readers()) {
      if (r->intoScan(path_, context_, scan)) return finished(std::move(scan));
    }
    declined();
  }

  // One file as a cloud of its own: the block readers fill the cloud's
  // arrays directly, the others go through a RawScan.
  PointCloud cloud() {
    PointCloud cloud;
    std::size_t dropped = 0;
    bool taken = false;
    for (const io::FormatReader* r : readers()) {
      if ((taken = r->intoCloud(path_, context_, cloud, dropped))) break;
    }
    if (!taken) declined();
    info_.droppedNonFinite += dropped;
    if (format_->container) return cloud;  // its members report themselves
    if (cloud.empty()) {
      if (dropped > 0) {
        throw Error(path_ + ": none of its " + std::to_string(dropped) +
                    " points has finite coordinates (all NaN or Inf)");
      }
      throw Error(path_ + ": the file holds no points");
    }
    finishFile(path_, context_, info_);
    return cloud;
  }

 private:
  std::vector<const io::FormatReader*> readers() const {
    return io::readersFor(*format_, options_.reader, path_);
  }

  io::RawScan finished(io::RawScan&& scan) {
    finishFile(path_, context_, info_);
    return std::move(scan);
  }

  // No reader of the choice took the file: one that "auto" would pass on.
  [[noreturn]] void declined() const {
    std::string all;
    for (const io::FormatReader& r : format_->readers)
      all += (all.empty() ? "" : ", ") + std::string(r.name);
    throw Error(path_ + ": the " + format_->name + " reader \"" + options_.reader +
                "\" does not take this file; reader \"auto\" tries " + all + " in turn");
  }

  const std::string& path_;
  const LoadOptions& options_;
  LoadReport::Input& info_;
  std::vector<std::string>& warnings_;
  const io::Format* format_ = nullptr;
  io::ReadContext context_;
};

// NaN intensities are no value: the point has none (attribute_colors.cpp
// draws it in the material colour). Said once per input, with the count.
void warnNanIntensities(const std::string& input, const PointCloud& cloud,
                        const LoadOptions& options, std::vector<std::string>& warnings) {
  const auto nan = static_cast<std::size_t>(std::count_if(
      cloud.intensities.begin(), cloud.intensities.end(), [](float v) { return std::isnan(v); }));
  if (nan == 0) return;
  const std::string warning =
      input + ": " + std::to_string(nan) + " of its " + std::to_string(cloud.size()) +
      " points have a NaN intensity, which counts as none: colour by intensity leaves them out "
      "of the range and draws them in the material colour";
  if (options.strict) throw io::strictError(warning);
  warnings.push_back(warning);
}

PointCloud loadOne(const std::string& input, const LoadOptions& options, LoadReport::Input& info,
                   std::vector<std::string>& warnings) {
  if (isBuiltinInput(input)) {
    info.reader = "builtin";
    return makeBuiltin(std::string_view(input).substr(kBuiltinPrefix.size()));
  }
  return FileLoad(input, options, info, warnings).cloud();
}

}  // namespace

namespace io {

PointCloud toPointCloud(RawScan&& scan) {
  PointCloud cloud = cloudFromWorld(scan.xyz, scan.source);
  cloud.colors = std::move(scan.colors);
  cloud.intensities = std::move(scan.intensities);
  cloud.normals = std::move(scan.normals);
  cloud.classifications = std::move(scan.classifications);
  cloud.returnNumbers = std::move(scan.returnNumbers);
  cloud.gpsTimes = std::move(scan.gpsTimes);
  cloud.opacities = std::move(scan.opacities);
  cloud.splatScales = std::move(scan.splatScales);
  cloud.splatRotations = std::move(scan.splatRotations);
  cloud.gridRows = std::move(scan.rows);
  cloud.gridCols = std::move(scan.cols);
  cloud.scans.push_back(
      {scan.source, cloud.positions.size(), scan.gridWidth, scan.gridHeight, 0.0});
  return cloud;
}

}  // namespace io

bool isBuiltinInput(const std::string& input) {
  return input.rfind(kBuiltinPrefix, 0) == 0;
}

PointCloud loadInputs(const std::vector<std::string>& inputs, const LoadOptions& options,
                      LoadReport* report) {
  if (inputs.empty()) throw UsageError("no input given");
  options.denoise.validate();
  io::validateReaderChoice(options.reader);
  const auto t0 = Clock::now();
  LoadReport local;
  LoadReport& r = report != nullptr ? *report : local;
  r = LoadReport{};
  PointCloud cloud;
  for (const std::string& input : inputs) {
    const auto t1 = Clock::now();
    LoadReport::Input info;
    info.input = input;
    PointCloud one = loadOne(input, options, info, r.warnings);
    one.validate();  // each input's problems named with its own file
    warnNanIntensities(input, one, options, r.warnings);
    info.points = one.size();
    info.scans = one.scanCount();
    info.milliseconds = msSince(t1);
    r.inputs.push_back(info);
    if (inputs.size() == 1) {
      cloud = std::move(one);
    } else {
      cloud.append(one);
    }
  }
  if (cloud.empty()) {
    throw Error((inputs.size() == 1 ? inputs[0] : std::string("the inputs")) +
                ": no finite points");
  }
  cloud.validate();
  if (cloud.size() >= 2) {
    const Bounds b = cloud.bounds();
    if (b.min == b.max) {
      throw Error(cloud.name + ": all " + std::to_string(cloud.size()) +
                  " points are at the same position: there is no surface to render");
    }
  }
  // A cloud that knows its sampling (builtin:dense) skips the k-NN pass.
  if ((options.computeSamplingInterval && cloud.samplingInterval <= 0.0) || options.denoise.any()) {
    const auto t2 = Clock::now();
    computeSamplingInterval(cloud);
    r.samplingMilliseconds = msSince(t2);
  }
  if (options.denoise.any()) {
    r.denoise = denoise(cloud, options.denoise);
    if (cloud.empty()) throw Error(cloud.name + ": denoising removed every point");
  }
  r.totalMilliseconds = msSince(t0);
  return cloud;
}

PointCloud loadInput(const std::string& input) {
  LoadOptions options;
  return loadInputs({input}, options);
}

}  // namespace pbpr
