#include "io/fast_readers.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "io/point_sink.h"

namespace pbpr::io {
namespace {

template <class Sink>
bool readFast(const std::string& path, ReadContext& context, Sink& sink) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return readPlyFast(path, context, sink);
  if (ext == ".pcd") return readPcdFast(path, context, sink);
  return false;
}

}  // namespace

bool readFastIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                       std::size_t& droppedNonFinite) {
  CloudSink sink(cloud);
  if (!readFast(path, context, sink)) return false;
  droppedNonFinite = sink.dropped();
  return true;
}

bool readFastIntoScan(const std::string& path, ReadContext& context, RawScan& scan) {
  ScanSink sink(scan);
  return readFast(path, context, sink);
}

}  // namespace pbpr::io
