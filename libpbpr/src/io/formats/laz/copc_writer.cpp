// Writing COPC: the cloud packed into LAS 1.4 records by the LAS writer
// (format 7 with colour, else 6), each given a rank, the octree built
// (copc_octree.h) and each node encoded as one LAZ chunk as it comes; then
// the chunk table, the hierarchy (one page, an EVLR) and the header and
// info VLR, patched with what the nodes held. The file is written under a
// temporary name and renamed into place.
#include <pbpr/copc.h>
#include <pbpr/error.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "io/formats/las/las_writer.h"
#include "io/formats/laz/copc_format.h"
#include "io/formats/laz/copc_octree.h"
#include "random.h"
#include "sys/memory.h"
#include "sys/temporary_file.h"

namespace pbpr {
namespace fs = std::filesystem;
using namespace io::copc;

namespace {

template <typename T>
void putAt(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

std::string uniqueSuffix() {
  std::random_device entropy;
  return std::to_string(::getpid()) + "-" + std::to_string(entropy());
}

// A folder for the build's temporary files, removed with what is in it
// however the build ends.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(fs::path path) : path_(std::move(path)) {
    std::error_code ec;
    fs::create_directories(path_, ec);
    if (ec)
      throw Error(path_.string() + ": cannot create a folder for temporary files: " + ec.message());
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  std::string string() const { return path_.string(); }

 private:
  fs::path path_;
};

// What the file's records are (the LAS writer's plan: format 7 with
// colour, else 6; its quantization and intensity rule) and where the cube
// lies.
struct CopcLayout {
  io::LasRecordPlan plan;
  std::vector<io::laz::Item> items;
  CopcInfo info;
  OctreeFrame frame;
};

CopcLayout planLayout(const PointCloud& cloud) {
  CopcLayout L;
  const int format = cloud.hasColor() ? 7 : 6;
  L.plan = io::planLasRecords(cloud, format, io::chooseLasQuantization(cloud));
  L.items.push_back({io::laz::ItemType::Point14, 30, 3});
  if (format == 7) L.items.push_back({io::laz::ItemType::Rgb14, 6, 3});
  const Bounds b = cloud.bounds();
  const glm::dvec3 lo = cloud.origin + glm::dvec3(b.min), hi = cloud.origin + glm::dvec3(b.max);
  const glm::dvec3 extent = hi - lo;
  const double largest = std::max({extent.x, extent.y, extent.z});
  const glm::dvec3 scale = L.plan.quantization.scale;
  L.info.centre = 0.5 * (lo + hi);
  // Half a step of rounding and a margin keep every quantised point inside.
  L.info.halfSize = 0.5 * largest * (1.0 + 1e-9) + 2.0 * std::max({scale.x, scale.y, scale.z});
  L.frame.scale = scale;
  L.frame.offset = L.plan.quantization.offset;
  L.frame.cubeMin = L.info.centre - glm::dvec3(L.info.halfSize);
  L.frame.edge = 2.0 * L.info.halfSize;
  return L;
}

// The cloud's points as build items, a block at a time: the LAS writer's
// records, each followed by a rank hashed from the point's index. The
// first pass also gathers the header's statistics.
class CloudItems : public ItemSource {
 public:
  CloudItems(const PointCloud& cloud, const CopcLayout& layout) : c_(cloud), L_(layout) {}
  std::uint64_t count() const override { return c_.size(); }
  void forEach(const std::function<void(const std::uint8_t*, std::size_t)>& batch) const override {
    constexpr std::size_t kBlock = 1 << 16;
    const std::size_t R = L_.plan.recordLength, S = itemBytes(R);
    std::vector<std::uint8_t> records(kBlock * R), items(kBlock * S);
    const bool first = !counted_;
    for (std::size_t begin = 0; begin < c_.size(); begin += kBlock) {
      const std::size_t n = std::min(kBlock, c_.size() - begin);
      const io::LasRecordStats s =
          io::packLasRecords(c_, L_.plan, begin, begin + n, records.data());
      if (first) stats_.merge(s);
      for (std::size_t i = 0; i < n; ++i) {
        std::memcpy(&items[i * S], &records[i * R], R);
        detail::SplitMix64 random(0x434f5043ull ^
                                  (std::uint64_t(begin + i) * 0x9E3779B97F4A7C15ull));
        putAt(&items[i * S + R], static_cast<std::uint32_t>(random.next() >> 32));
      }
      batch(items.data(), n);
    }
    counted_ = true;
  }
  const io::LasRecordStats& stats() const { return stats_; }

 private:
  const PointCloud& c_;
  const CopcLayout& L_;
  mutable io::LasRecordStats stats_;
  mutable bool counted_ = false;
};

// What the info VLR and the report need beyond the LAS statistics.
struct NodeStats {
  double gpsMin = std::numeric_limits<double>::infinity();
  double gpsMax = -std::numeric_limits<double>::infinity();
  std::uint64_t points = 0;
  int depth = 0;
};

// The COPC file under construction: the header's room and the VLRs first,
// the chunks as the nodes come, the rest at finish().
class CopcFileWriter {
 public:
  CopcFileWriter(const std::string& target, const CopcLayout& layout)
      : target_(target), L_(layout), tmp_(fs::path(target)) {
    file_ = tmp_.open();
    if (!file_) throw Error(target + ": cannot write: " + std::strerror(errno));
    std::vector<std::uint8_t> start(io::lasHeaderSize(4), 0);
    std::vector<std::uint8_t> info, laszip;
    appendInfo(L_.info, info);
    appendLaszipVlr(L_.items, laszip);
    for (const auto& vlr :
         {io::lasVlrBytes("copc", kInfoRecordId, "COPC info", info),
          io::lasVlrBytes("laszip encoded", kLaszipRecordId, "LASzip by libpbpr", laszip)})
      start.insert(start.end(), vlr.begin(), vlr.end());
    pointDataOffset_ = start.size();
    start.resize(start.size() + 8, 0);  // the chunk table's offset, set at finish()
    write(start);
  }

  void addNode(const stream::NodeKey& key, const std::uint8_t* items, std::size_t n) {
    HierarchyEntry e;
    e.key = key;
    stats_.depth = std::max(stats_.depth, key.depth);
    if (n > 0) {
      const std::size_t R = L_.plan.recordLength, S = itemBytes(R);
      records_.resize(n * R);
      for (std::size_t i = 0; i < n; ++i) {
        std::memcpy(&records_[i * R], items + i * S, R);
        double gps;
        std::memcpy(&gps, items + i * S + 22, 8);
        stats_.gpsMin = std::min(stats_.gpsMin, gps);
        stats_.gpsMax = std::max(stats_.gpsMax, gps);
      }
      stats_.points += n;
      chunk_.clear();
      io::laz::encodeChunk(L_.items, records_.data(), static_cast<std::uint32_t>(n), chunk_);
      e.offset = position_;
      e.byteSize = static_cast<std::int32_t>(chunk_.size());
      e.pointCount = static_cast<std::int32_t>(n);
      chunks_.push_back({n, chunk_.size()});
      write(chunk_);
    }
    entries_.push_back(e);
  }

  CopcWriteReport finish(const io::LasRecordStats& records);

 private:
  [[noreturn]] void failed() const {
    throw Error(target_ + ": writing failed: " + std::strerror(errno != 0 ? errno : EIO));
  }
  void write(const std::vector<std::uint8_t>& bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) failed();
    position_ += bytes.size();
  }
  void patch(std::uint64_t at, const std::vector<std::uint8_t>& bytes) {
    if (std::fseek(file_, long(at), SEEK_SET) != 0 ||
        std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
      failed();
  }
  std::vector<std::uint8_t> hierarchyEvlr() const;
  CopcInfo finalInfo(std::uint64_t evlrStart) const;

  std::string target_;
  const CopcLayout& L_;
  sys::TemporaryFile tmp_;
  std::FILE* file_ = nullptr;
  std::uint64_t position_ = 0;
  std::uint64_t pointDataOffset_ = 0;
  std::vector<std::uint8_t> records_, chunk_;
  std::vector<io::laz::ChunkEntry> chunks_;
  std::vector<HierarchyEntry> entries_;
  NodeStats stats_;
};

std::vector<std::uint8_t> CopcFileWriter::hierarchyEvlr() const {
  std::vector<std::uint8_t> evlr(kEvlrHeaderBytes, 0);
  std::strncpy(reinterpret_cast<char*>(evlr.data() + 2), "copc", 16);
  putAt(evlr.data() + 18, kHierarchyRecordId);
  putAt(evlr.data() + 20, std::uint64_t(entries_.size() * kEntryBytes));
  std::strncpy(reinterpret_cast<char*>(evlr.data() + 28), "EPT hierarchy", 32);
  for (const HierarchyEntry& e : entries_) appendEntry(e, evlr);
  return evlr;
}

CopcInfo CopcFileWriter::finalInfo(std::uint64_t evlrStart) const {
  CopcInfo info = L_.info;
  info.rootPageOffset = evlrStart + kEvlrHeaderBytes;
  info.rootPageSize = entries_.size() * kEntryBytes;
  const bool any = stats_.points > 0;
  info.gpsTimeMin = any ? stats_.gpsMin : 0.0;
  info.gpsTimeMax = any ? stats_.gpsMax : 0.0;
  // The root's spacing: its points over the cube's face, as on a surface.
  const double rootPoints = entries_.empty() ? 1.0 : std::max(entries_.front().pointCount, 1);
  info.spacing = 2.0 * info.halfSize / std::sqrt(rootPoints);
  return info;
}

CopcWriteReport CopcFileWriter::finish(const io::LasRecordStats& records) {
  const std::uint64_t tableOffset = position_;
  std::vector<std::uint8_t> table(8, 0);  // version 0, then the chunk count
  putAt(table.data() + 4, static_cast<std::uint32_t>(chunks_.size()));
  io::laz::encodeChunkTable(chunks_, true, table);
  write(table);
  const std::uint64_t evlrStart = position_;
  write(hierarchyEvlr());
  io::LasHeaderFields fields;
  fields.versionMinor = 4;
  fields.pointFormat = L_.plan.pointFormat;
  fields.recordLength = L_.plan.recordLength;
  fields.compressed = true;
  fields.quantization = L_.plan.quantization;
  fields.stats = records;
  fields.vlrCount = 2;
  fields.pointDataOffset = static_cast<std::uint32_t>(pointDataOffset_);
  fields.evlrOffset = evlrStart;
  fields.evlrCount = 1;
  patch(0, io::lasHeaderBytes(target_, fields));
  std::vector<std::uint8_t> info, offset(8);
  appendInfo(finalInfo(evlrStart), info);
  patch(kLasHeaderBytes + kVlrHeaderBytes, info);
  putAt(offset.data(), tableOffset);
  patch(pointDataOffset_, offset);
  file_ = nullptr;
  if (!tmp_.close()) failed();
  std::error_code ec;
  tmp_.renameTo(fs::path(target_), ec);
  if (ec) throw Error(target_ + ": cannot move the finished file into place: " + ec.message());
  CopcWriteReport report;
  report.points = stats_.points;
  report.nodes = chunks_.size();
  report.depth = stats_.depth;
  report.pointFormat = L_.plan.pointFormat;
  report.fileBytes = position_;
  return report;
}

std::uint64_t defaultMemoryLimit() {
  const std::uint64_t available = sys::availableMemoryBytes();
  if (available == 0) return 1ull << 30;
  return std::max<std::uint64_t>(available / 2, 64ull << 20);
}

}  // namespace

CopcWriteReport writePointCloudCopc(const std::string& path, const PointCloud& cloud,
                                    const CopcWriteOptions& options) {
  cloud.validate();
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a folder");
  if (options.nodePoints == 0 || options.leafPoints < options.nodePoints)
    throw UsageError(path + ": COPC nodes need nodePoints > 0 and leafPoints >= nodePoints");
  const CopcLayout layout = planLayout(cloud);
  const TemporaryFolder temp((options.tempDir.empty() ? dir : fs::path(options.tempDir)) /
                             ("." + target.filename().string() + ".build-" + uniqueSuffix()));
  OctreeBuildParams params;
  params.recordLength = layout.plan.recordLength;
  params.nodePoints = options.nodePoints;
  params.leafPoints = options.leafPoints;
  params.memoryLimit = options.memoryLimit ? options.memoryLimit : defaultMemoryLimit();
  params.tempDir = temp.string();
  params.outputName = path;
  CopcFileWriter writer(path, layout);
  const CloudItems items(cloud, layout);
  OctreeBuildStats stats;
  buildOctree(
      items, layout.frame, params,
      [&](const stream::NodeKey& key, const std::uint8_t* data, std::size_t n) {
        writer.addNode(key, data, n);
      },
      stats);
  CopcWriteReport report = writer.finish(items.stats());
  report.bucketPasses = stats.passes;
  report.tempBytes = stats.tempBytes;
  return report;
}

std::uint64_t parseByteSize(const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b') && unit.size() > 1)
    unit.pop_back();
  double factor = 1.0;
  if (unit == "k" || unit == "K")
    factor = 1024.0;
  else if (unit == "m" || unit == "M")
    factor = 1024.0 * 1024.0;
  else if (unit == "g" || unit == "G")
    factor = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "t" || unit == "T")
    factor = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else if (!unit.empty() && unit != "B" && unit != "b")
    used = 0;
  const double bytes = value * factor;
  if (used == 0 || !(bytes >= 1.0) || bytes > 1.8e19)
    throw UsageError("'" + text +
                     "' is not a size: use bytes or a number with K, M, G or T (2G, 512M)");
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace pbpr
