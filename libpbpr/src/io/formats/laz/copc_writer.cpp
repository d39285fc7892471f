// Writing COPC: the cloud quantised into LAS 1.4 records (format 7 with
// colour, else 6), each given a rank, the octree built (copc_octree.h) and
// each node encoded as one LAZ chunk as it comes; then the chunk table,
// the hierarchy (one page, an EVLR) and the header, patched with what the
// nodes held. The file is written under a temporary name and renamed.
#include <pbpr/copc.h>
#include <pbpr/error.h>
#include <pbpr/version.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "io/formats/laz/copc_format.h"
#include "io/formats/laz/copc_octree.h"
#include "random.h"
#include "sys/memory.h"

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

// What the file's records are and where its cube lies.
struct CopcLayout {
  int pointFormat = 6;
  std::size_t recordLength = 30;
  std::vector<io::laz::Item> items;
  glm::dvec3 scale{0.001};
  glm::dvec3 offset{0.0};
  CopcInfo info;
  OctreeFrame frame;
};

// A power of ten as fine as a millionth of the extent, no finer than a
// millimetre-like 0.001 needs for large extents, and coarse enough that
// the extent fits int32 steps.
double scaleFor(double extent) {
  if (!(extent > 0.0)) return 0.001;
  double s = std::min(0.001, std::pow(10.0, std::floor(std::log10(extent / 1e6))));
  return std::max(s, std::pow(10.0, std::ceil(std::log10(extent / 2e9))));
}

CopcLayout planLayout(const PointCloud& cloud) {
  CopcLayout L;
  const bool color = cloud.hasColor();
  L.pointFormat = color ? 7 : 6;
  L.recordLength = color ? 36 : 30;
  L.items.push_back({io::laz::ItemType::Point14, 30, 3});
  if (color) L.items.push_back({io::laz::ItemType::Rgb14, 6, 3});
  const Bounds b = cloud.bounds();
  const glm::dvec3 lo = cloud.origin + glm::dvec3(b.min), hi = cloud.origin + glm::dvec3(b.max);
  const glm::dvec3 extent = hi - lo;
  const double largest = std::max({extent.x, extent.y, extent.z});
  L.scale = glm::dvec3(scaleFor(largest));
  L.offset = 0.5 * (lo + hi);
  L.info.centre = L.offset;
  // Half a step of rounding and a margin keep every quantised point inside.
  L.info.halfSize = 0.5 * largest * (1.0 + 1e-9) + 2.0 * L.scale.x;
  L.frame.scale = L.scale;
  L.frame.offset = L.offset;
  L.frame.cubeMin = L.info.centre - glm::dvec3(L.info.halfSize);
  L.frame.edge = 2.0 * L.info.halfSize;
  return L;
}

// The cloud's points as build items, packed a block at a time: records of
// format 6 or 7 (positions quantised, intensity rounded into 0..65535, the
// return number as its count too, colour widened to 16 bits) and a rank
// from the point's index.
class CloudItems : public ItemSource {
 public:
  CloudItems(const PointCloud& cloud, const CopcLayout& layout) : c_(cloud), L_(layout) {}
  std::uint64_t count() const override { return c_.size(); }
  void forEach(const std::function<void(const std::uint8_t*, std::size_t)>& batch) const override {
    constexpr std::size_t kBlock = 1 << 16;
    const std::size_t S = itemBytes(L_.recordLength);
    std::vector<std::uint8_t> block(kBlock * S);
    for (std::size_t begin = 0; begin < c_.size(); begin += kBlock) {
      const std::size_t n = std::min(kBlock, c_.size() - begin);
      std::fill(block.begin(), block.begin() + std::ptrdiff_t(n * S), std::uint8_t(0));
      for (std::size_t i = 0; i < n; ++i) pack(begin + i, block.data() + i * S);
      batch(block.data(), n);
    }
  }

 private:
  void pack(std::size_t i, std::uint8_t* r) const {
    const glm::dvec3 q = glm::round((c_.world(i) - L_.offset) / L_.scale);
    for (int k = 0; k < 3; ++k) putAt(r + 4 * k, static_cast<std::int32_t>(q[k]));
    if (c_.hasIntensity()) {
      const float v = c_.intensities[i];
      putAt(r + 12, static_cast<std::uint16_t>(v > 0.0f ? std::min(std::lround(v), 65535l) : 0));
    }
    const std::uint8_t ret =
        c_.hasReturnNumber() ? std::min<std::uint8_t>(c_.returnNumbers[i], 15) : 1;
    r[14] = static_cast<std::uint8_t>(ret | (ret << 4));
    if (c_.hasClassification()) r[16] = c_.classifications[i];
    if (c_.hasGpsTime()) putAt(r + 22, c_.gpsTimes[i]);
    if (L_.pointFormat == 7) {
      for (int k = 0; k < 3; ++k) putAt(r + 30 + 2 * k, std::uint16_t(c_.colors[i][k] * 257u));
    }
    detail::SplitMix64 random(0x434f5043ull ^ std::uint64_t(i) * 0x9E3779B97F4A7C15ull);
    putAt(r + L_.recordLength, static_cast<std::uint32_t>(random.next() >> 32));
  }

  const PointCloud& c_;
  const CopcLayout& L_;
};

// What the header reports, gathered from the records as the nodes pass.
struct RecordStats {
  std::uint64_t points = 0;
  std::uint64_t byReturn[15] = {};
  glm::ivec3 lo{std::numeric_limits<int>::max()}, hi{std::numeric_limits<int>::min()};
  double gpsMin = std::numeric_limits<double>::infinity();
  double gpsMax = -std::numeric_limits<double>::infinity();
  int depth = 0;

  void add(const std::uint8_t* r) {
    glm::ivec3 q;
    std::memcpy(&q, r, 12);
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
    const int ret = r[14] & 0x0f;
    if (ret >= 1) ++byReturn[ret - 1];
    double gps;
    std::memcpy(&gps, r + 22, 8);
    gpsMin = std::min(gpsMin, gps);
    gpsMax = std::max(gpsMax, gps);
    ++points;
  }
};

// The COPC file under construction: the header's room and the VLRs first,
// the chunks as the nodes come, the rest at finish().
class CopcFileWriter {
 public:
  CopcFileWriter(const std::string& target, const CopcLayout& layout)
      : target_(target), L_(layout) {
    const fs::path t(target);
    tmp_ = (t.has_parent_path() ? t.parent_path() : fs::path(".")) /
           ("." + t.filename().string() + ".tmp-" + uniqueSuffix());
    file_ = std::fopen(tmp_.c_str(), "wb");
    if (!file_) throw Error(target + ": cannot write: " + std::strerror(errno));
    std::vector<std::uint8_t> start;
    start.reserve(1024);
    start.resize(kLasHeaderBytes, 0);
    appendVlrHeader(start, "copc", kInfoRecordId, kInfoBytes, "COPC info");
    appendInfo(L_.info, start);
    std::vector<std::uint8_t> laszip;
    appendLaszipVlr(L_.items, laszip);
    appendVlrHeader(start, "laszip encoded", kLaszipRecordId, laszip.size(), "LASzip by libpbpr");
    start.insert(start.end(), laszip.begin(), laszip.end());
    pointDataOffset_ = start.size();
    start.resize(start.size() + 8, 0);  // the chunk table's offset, set at finish()
    write(start);
  }
  ~CopcFileWriter() {
    if (file_) std::fclose(file_);
    if (!renamed_) {
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  CopcFileWriter(const CopcFileWriter&) = delete;
  CopcFileWriter& operator=(const CopcFileWriter&) = delete;

  void addNode(const stream::NodeKey& key, const std::uint8_t* items, std::size_t n) {
    HierarchyEntry e;
    e.key = key;
    stats_.depth = std::max(stats_.depth, key.depth);
    if (n > 0) {
      const std::size_t S = itemBytes(L_.recordLength);
      records_.resize(n * L_.recordLength);
      for (std::size_t i = 0; i < n; ++i) {
        std::memcpy(&records_[i * L_.recordLength], items + i * S, L_.recordLength);
        stats_.add(items + i * S);
      }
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

  CopcWriteReport finish();

 private:
  static void appendVlrHeader(std::vector<std::uint8_t>& out, const char* user,
                              std::uint16_t record, std::uint64_t length, const char* what) {
    std::uint8_t h[kVlrHeaderBytes] = {};
    std::strncpy(reinterpret_cast<char*>(h + 2), user, 16);
    putAt(h + 18, record);
    putAt(h + 20, static_cast<std::uint16_t>(length));
    std::strncpy(reinterpret_cast<char*>(h + 22), what, 32);
    out.insert(out.end(), h, h + kVlrHeaderBytes);
  }
  void write(const std::vector<std::uint8_t>& bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
      throw Error(target_ + ": writing failed: " + std::strerror(errno != 0 ? errno : EIO));
    position_ += bytes.size();
  }
  void patch(std::uint64_t at, const std::vector<std::uint8_t>& bytes) {
    if (std::fseek(file_, long(at), SEEK_SET) != 0 ||
        std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
      throw Error(target_ + ": writing failed: " + std::strerror(errno != 0 ? errno : EIO));
  }
  std::vector<std::uint8_t> headerBytes(std::uint64_t evlrStart) const;

  std::string target_;
  const CopcLayout& L_;
  fs::path tmp_;
  std::FILE* file_ = nullptr;
  bool renamed_ = false;
  std::uint64_t position_ = 0;
  std::uint64_t pointDataOffset_ = 0;
  std::vector<std::uint8_t> records_, chunk_;
  std::vector<io::laz::ChunkEntry> chunks_;
  std::vector<HierarchyEntry> entries_;
  RecordStats stats_;
  CopcInfo info_;
};

std::vector<std::uint8_t> CopcFileWriter::headerBytes(std::uint64_t evlrStart) const {
  std::vector<std::uint8_t> h(kLasHeaderBytes, 0);
  std::memcpy(h.data(), "LASF", 4);
  putAt(h.data() + 6, std::uint16_t(0x10));  // global encoding: WKT (LAS 1.4 formats 6-10)
  h[24] = 1;
  h[25] = 4;
  std::strncpy(reinterpret_cast<char*>(h.data() + 26), "libpbpr", 32);
  std::strncpy(reinterpret_cast<char*>(h.data() + 58),
               (std::string("libpbpr ") + kVersionString).c_str(), 31);
  putAt(h.data() + 94, std::uint16_t(kLasHeaderBytes));
  putAt(h.data() + 96, static_cast<std::uint32_t>(pointDataOffset_));
  putAt(h.data() + 100, std::uint32_t(2));
  h[104] = static_cast<std::uint8_t>(L_.pointFormat | 0x80);
  putAt(h.data() + 105, static_cast<std::uint16_t>(L_.recordLength));
  const bool any = stats_.points > 0;
  for (int k = 0; k < 3; ++k) {
    putAt(h.data() + 131 + 8 * k, L_.scale[k]);
    putAt(h.data() + 155 + 8 * k, L_.offset[k]);
    putAt(h.data() + 179 + 16 * k, any ? stats_.hi[k] * L_.scale[k] + L_.offset[k] : 0.0);
    putAt(h.data() + 187 + 16 * k, any ? stats_.lo[k] * L_.scale[k] + L_.offset[k] : 0.0);
  }
  putAt(h.data() + 235, evlrStart);
  putAt(h.data() + 243, std::uint32_t(1));
  putAt(h.data() + 247, stats_.points);
  for (int r = 0; r < 15; ++r) putAt(h.data() + 255 + 8 * r, stats_.byReturn[r]);
  return h;
}

CopcWriteReport CopcFileWriter::finish() {
  const std::uint64_t tableOffset = position_;
  std::vector<std::uint8_t> table(8, 0);
  putAt(table.data() + 4, static_cast<std::uint32_t>(chunks_.size()));
  io::laz::encodeChunkTable(chunks_, true, table);
  write(table);
  const std::uint64_t evlrStart = position_;
  std::vector<std::uint8_t> evlr(kEvlrHeaderBytes, 0);
  std::strncpy(reinterpret_cast<char*>(evlr.data() + 2), "copc", 16);
  putAt(evlr.data() + 18, kHierarchyRecordId);
  putAt(evlr.data() + 20, std::uint64_t(entries_.size() * kEntryBytes));
  std::strncpy(reinterpret_cast<char*>(evlr.data() + 28), "EPT hierarchy", 32);
  for (const HierarchyEntry& e : entries_) appendEntry(e, evlr);
  write(evlr);
  CopcInfo info = L_.info;
  info.rootPageOffset = evlrStart + kEvlrHeaderBytes;
  info.rootPageSize = entries_.size() * kEntryBytes;
  const bool any = stats_.points > 0;
  info.gpsTimeMin = any ? stats_.gpsMin : 0.0;
  info.gpsTimeMax = any ? stats_.gpsMax : 0.0;
  const auto rootPoints = entries_.empty() ? 0 : std::max(entries_.front().pointCount, 1);
  info.spacing = 2.0 * info.halfSize / std::sqrt(double(rootPoints));
  patch(0, headerBytes(evlrStart));
  std::vector<std::uint8_t> infoBytes;
  appendInfo(info, infoBytes);
  patch(kLasHeaderBytes + kVlrHeaderBytes, infoBytes);
  std::vector<std::uint8_t> offset(8);
  putAt(offset.data(), tableOffset);
  patch(pointDataOffset_, offset);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw Error(target_ + ": writing failed: " + std::strerror(errno));
  std::error_code ec;
  fs::rename(tmp_, target_, ec);
  if (ec) throw Error(target_ + ": cannot move the finished file into place: " + ec.message());
  renamed_ = true;
  CopcWriteReport report;
  report.points = stats_.points;
  report.nodes = chunks_.size();
  report.depth = stats_.depth;
  report.pointFormat = L_.pointFormat;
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
  params.recordLength = layout.recordLength;
  params.nodePoints = options.nodePoints;
  params.leafPoints = options.leafPoints;
  params.memoryLimit = options.memoryLimit ? options.memoryLimit : defaultMemoryLimit();
  params.tempDir = temp.string();
  params.outputName = path;
  CopcFileWriter writer(path, layout);
  OctreeBuildStats stats;
  buildOctree(
      CloudItems(cloud, layout), layout.frame, params,
      [&](const stream::NodeKey& key, const std::uint8_t* items, std::size_t n) {
        writer.addNode(key, items, n);
      },
      stats);
  CopcWriteReport report = writer.finish();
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
