#include "io/fast_readers.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "io/formats/las/las_header.h"
#include "io/point_sink.h"

namespace pbpr::io {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

template <class Sink>
bool readFast(const std::string& path, ReadContext& context, Sink& sink) {
  const std::string ext = lowerExtension(path);
  if (ext == ".ply") return readPlyFast(path, context, sink);
  if (ext == ".pcd") return readPcdFast(path, context, sink);
  if (ext == ".las") return readLasFast(path, context, sink);
  if (ext == ".laz") throw Error(lazRefusal(path));
  return false;
}

}  // namespace

bool readFastIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                       std::size_t& droppedNonFinite) {
  if (lowerExtension(path) == ".ptx") {
    // Scan by scan: each chooses its origin, the later ones join the first's.
    cloud = PointCloud{};
    droppedNonFinite = 0;
    const int scans = readPtx(path, context, [&](RawScan&& scan) {
      droppedNonFinite += scan.droppedNonFinite;
      PointCloud one = toPointCloud(std::move(scan));  // a scan of missing returns stays a scan
      if (cloud.scans.empty()) {
        cloud = std::move(one);  // append() would copy the first scan
      } else {
        cloud.append(one);
      }
    });
    cloud.name = path;
    if (scans == 1 && cloud.scans.size() == 1) cloud.scans[0].source = path;
    return true;
  }
  CloudSink sink(cloud);
  if (!readFast(path, context, sink)) return false;
  droppedNonFinite = sink.dropped();
  return true;
}

bool readFastIntoScan(const std::string& path, ReadContext& context, RawScan& scan) {
  if (lowerExtension(path) == ".ptx") {
    std::vector<RawScan> scans;
    readPtx(path, context, [&](RawScan&& s) { scans.push_back(std::move(s)); });
    if (scans.size() != 1) {
      throw Error(path + ": holds " + std::to_string(scans.size()) +
                  " scans, registered by the file itself; a .conf line places one scan: load "
                  "the .ptx on its own");
    }
    scan = std::move(scans.front());
    scan.source = path;
    return true;
  }
  ScanSink sink(scan);
  return readFast(path, context, sink);
}

}  // namespace pbpr::io
