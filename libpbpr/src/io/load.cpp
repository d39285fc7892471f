// INPUT strings to PointClouds: dispatch on builtin:NAME or the file type
// (the fast readers first, then PCL's or the text reader), Stanford .conf
// alignment, merging, then denoising and the sampling interval.
#include <pbpr/builtin.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/fast_readers.h"
#include "io/raw_scan.h"
#include "io/utf8_bom.h"

namespace pbpr {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kBuiltinPrefix = "builtin:";
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string lowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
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

bool isTextExtension(const std::string& ext) {
  return ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".csv";
}

// LoadOptions::fastReaders chooses between libpbpr's readers and PCL's for
// PLY and PCD; LAS and PTX have only libpbpr's.
bool useFastReaders(const std::string& path, const LoadOptions& options) {
  const std::string ext = lowerExtension(path);
  return options.fastReaders || (ext != ".ply" && ext != ".pcd");
}

// The readers that are not the fast ones: PCL's, and the text reader.
io::RawScan readFile(const std::string& path, io::ReadContext& context) {
  const std::string ext = lowerExtension(path);
  if (ext == ".ply") {
    context.reader = "PCL PLYReader";
    return io::readPly(path);
  }
  if (ext == ".pcd") {
    context.reader = "PCL PCDReader";
    return io::readPcd(path);
  }
  if (ext == ".obj") {
    context.reader = "OBJ";
    return io::readObj(path);
  }
  if (isTextExtension(ext)) {
    context.reader = "text";
    return io::readText(path);
  }
  throw Error(path + ": unknown point file type '" + ext +
              "' (known: .ply .pcd .las .ptx .obj .xyz .txt .pts .csv .conf)");
}

// What the reading of one file shares: progress, warnings, and the reader's
// name for the report (a .conf lists the readers of its scans).
io::ReadContext contextFor(const LoadOptions& options, std::vector<std::string>& warnings) {
  io::ReadContext context;
  context.progress = &options.progress;
  context.warnings = &warnings;
  return context;
}

void finishFile(const std::string& path, const io::ReadContext& context, LoadReport::Input& info) {
  const std::uint64_t total = context.bytesTotal;
  context.report(path, "done", total, total);
  if (context.las) info.las = context.las;
  // A .conf lists each reader of its scans once.
  if ((", " + info.reader + ", ").find(", " + context.reader + ", ") == std::string::npos)
    info.reader += (info.reader.empty() ? "" : ", ") + context.reader;
}

// One file as a RawScan in double (a .conf's scan, to be transformed).
io::RawScan readScan(const std::string& path, const LoadOptions& options, LoadReport::Input& info,
                     std::vector<std::string>& warnings) {
  checkReadableFile(path);
  io::ReadContext context = contextFor(options, warnings);
  io::RawScan scan;
  if (!useFastReaders(path, options) || !io::readFastIntoScan(path, context, scan)) {
    std::error_code ec;
    context.report(path, "reading", 0, fs::file_size(path, ec));
    scan = readFile(path, context);
  }
  finishFile(path, context, info);
  return scan;
}

// One file as a cloud of its own: the fast readers fill the cloud's arrays
// directly; the other readers go through a RawScan.
PointCloud readCloud(const std::string& path, const LoadOptions& options, LoadReport::Input& info,
                     std::vector<std::string>& warnings) {
  checkReadableFile(path);
  io::ReadContext context = contextFor(options, warnings);
  PointCloud cloud;
  std::size_t dropped = 0;
  if (!useFastReaders(path, options) || !io::readFastIntoCloud(path, context, cloud, dropped)) {
    std::error_code ec;
    context.report(path, "reading", 0, fs::file_size(path, ec));
    io::RawScan scan = readFile(path, context);
    dropped = scan.droppedNonFinite;
    if (!scan.xyz.empty()) cloud = io::toPointCloud(std::move(scan));
  }
  info.droppedNonFinite += dropped;
  if (cloud.empty()) {
    if (dropped > 0) {
      throw Error(path + ": none of its " + std::to_string(dropped) +
                  " points has finite coordinates (all NaN or Inf)");
    }
    throw Error(path + ": the file holds no points");
  }
  finishFile(path, context, info);
  return cloud;
}

// world = R(q)^T p + t, R(q) the rotation of the unit quaternion (x, y, z, w).
void applyConfTransform(io::RawScan& scan, const glm::dvec3& t, glm::dvec4 q) {
  const double len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  q /= len;
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  // Row-major R(q).
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  for (glm::dvec3& p : scan.xyz) {
    // R^T p: column i of R dotted with p.
    const glm::dvec3 rp(r[0][0] * p.x + r[1][0] * p.y + r[2][0] * p.z,
                        r[0][1] * p.x + r[1][1] * p.y + r[2][1] * p.z,
                        r[0][2] * p.x + r[1][2] * p.y + r[2][2] * p.z);
    p = rp + t;
  }
  // The file's normals turn with the scan (no translation).
  for (glm::vec3& n : scan.normals) {
    const glm::dvec3 m(n);
    n = glm::vec3(r[0][0] * m.x + r[1][0] * m.y + r[2][0] * m.z,
                  r[0][1] * m.x + r[1][1] * m.y + r[2][1] * m.z,
                  r[0][2] * m.x + r[1][2] * m.y + r[2][2] * m.z);
  }
}

// The words of a .conf line: split at blanks, except that a word in double
// quotes ("my scan.ply") is one word, quotes removed (no escapes: a name
// cannot hold a '"').
std::vector<std::string> confWords(const std::string& line, const std::string& where) {
  std::vector<std::string> words;
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  for (std::size_t i = 0; i < line.size();) {
    if (blank(line[i])) {
      ++i;
      continue;
    }
    if (line[i] != '"') {
      const std::size_t start = i;
      while (i < line.size() && !blank(line[i])) ++i;
      words.push_back(line.substr(start, i - start));
      continue;
    }
    const std::size_t close = line.find('"', i + 1);
    if (close == std::string::npos)
      throw Error(where + ": a quoted name without its closing '\"': " + line.substr(i));
    if (close + 1 < line.size() && !blank(line[close + 1]))
      throw Error(where + ": a blank must follow the closing '\"' of " +
                  line.substr(i, close + 1 - i));
    words.push_back(line.substr(i + 1, close - i - 1));
    i = close + 1;
  }
  return words;
}

PointCloud loadConf(const std::string& path, const LoadOptions& options, LoadReport::Input& info,
                    std::vector<std::string>& warnings) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open for reading");
  const fs::path dir = fs::path(path).parent_path();
  PointCloud merged;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineNo == 1) io::stripUtf8Bom(line);
    const std::string where = path + ":" + std::to_string(lineNo);
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> words = confWords(line, where);
    const std::string& key = words[0];
    if (key == "camera") continue;  // the scanner's viewpoint; not needed to place the points
    if (key == "mesh") {
      warnings.push_back(where + ": skipped 'mesh " + (words.size() > 1 ? words[1] : "") +
                         "' (a scan that was never distributed)");
      continue;
    }
    if (key != "bmesh")
      throw Error(where + ": unknown entry '" + key + "' (expected camera, bmesh or mesh)");
    if (words.size() < 2)
      throw Error(where + ": bmesh needs a file name and 7 numbers (tx ty tz qx qy qz qw)");
    const std::string& file = words[1];
    if (words.size() < 9)
      throw Error(where + ": bmesh " + file + " needs 7 numbers (tx ty tz qx qy qz qw)");
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const std::string& tok = words[static_cast<std::size_t>(k) + 2];
      char* end = nullptr;
      v[k] = std::strtod(tok.c_str(), &end);
      if (tok.empty() || end != tok.c_str() + tok.size() || !std::isfinite(v[k]))
        throw Error(
            where + ": '" + tok + "' is not a number" +
            (k == 0 ? " (a file name with spaces goes in double quotes: \"my scan.ply\")" : ""));
    }
    if (words.size() > 9)
      throw Error(where + ": unexpected '" + words[9] + "' after the 7 numbers");
    const glm::dvec4 q(v[3], v[4], v[5], v[6]);
    if (std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) < 1e-12)
      throw Error(where + ": the quaternion is zero");
    if (lowerExtension(file) == ".conf")
      throw Error(where + ": bmesh " + file +
                  " is a .conf: a .conf names point files (.ply, .pcd, ...), not another .conf");
    const fs::path scanPath = fs::path(file).is_absolute() ? fs::path(file) : dir / file;
    std::error_code ec;
    if (!fs::exists(scanPath, ec))
      throw Error(where + ": scan file " + scanPath.string() + " does not exist");
    io::RawScan scan;
    try {
      scan = readScan(scanPath.string(), options, info, warnings);
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    applyConfTransform(scan, glm::dvec3(v[0], v[1], v[2]), q);
    info.droppedNonFinite += scan.droppedNonFinite;
    merged.append(io::toPointCloud(std::move(scan)));
  }
  if (in.bad()) throw Error(path + ": read error");
  if (merged.scans.empty()) throw Error(path + ": no bmesh lines: the .conf names no scan");
  merged.name = path;
  return merged;
}

PointCloud loadOne(const std::string& input, const LoadOptions& options, LoadReport::Input& info,
                   std::vector<std::string>& warnings) {
  if (isBuiltinInput(input)) {
    info.reader = "builtin";
    return makeBuiltin(std::string_view(input).substr(kBuiltinPrefix.size()));
  }
  if (lowerExtension(input) == ".conf") {
    checkReadableFile(input);
    return loadConf(input, options, info, warnings);
  }
  return readCloud(input, options, info, warnings);
}

}  // namespace

namespace io {

glm::dvec3 chooseOrigin(const glm::dvec3& lo, const glm::dvec3& hi) {
  // Keep the data's own frame unless its coordinates are large next to its
  // extent (geo-referenced scans): then floats relative to the centre.
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-30});
  const double magnitude = std::max({std::abs(centre.x), std::abs(centre.y), std::abs(centre.z)});
  return magnitude > 10.0 * extent && magnitude > 1000.0 ? centre : glm::dvec3(0.0);
}

PointCloud toPointCloud(RawScan&& scan) {
  PointCloud cloud;
  cloud.name = scan.source;
  glm::dvec3 lo(0.0), hi(0.0);
  for (std::size_t i = 0; i < scan.xyz.size(); ++i) {
    lo = i == 0 ? scan.xyz[i] : glm::min(lo, scan.xyz[i]);
    hi = i == 0 ? scan.xyz[i] : glm::max(hi, scan.xyz[i]);
  }
  cloud.origin = chooseOrigin(lo, hi);
  cloud.positions.reserve(scan.xyz.size());
  for (const glm::dvec3& p : scan.xyz) cloud.positions.push_back(glm::vec3(p - cloud.origin));
  cloud.colors = std::move(scan.colors);
  cloud.intensities = std::move(scan.intensities);
  cloud.normals = std::move(scan.normals);
  cloud.classifications = std::move(scan.classifications);
  cloud.returnNumbers = std::move(scan.returnNumbers);
  cloud.gpsTimes = std::move(scan.gpsTimes);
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
