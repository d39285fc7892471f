// Writing COPC: the cloud packed into LAS 1.4 records by the LAS writer
// (format 7 with colour, else 6), each given a rank, the octree built
// (copc_octree.h) and each node encoded as one LAZ chunk as it comes; then
// the chunk table, the hierarchy (one page, an EVLR) and the header and
// info VLR, patched with what the nodes held. The file is written under a
// temporary name and renamed into place.
#include <pbpr/copc.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/stream.h>
#include <pbpr/world_points.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

#include "io/formats/las/las_writer.h"
#include "io/formats/laz/copc_format.h"
#include "io/formats/laz/copc_octree.h"
#include "random.h"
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

CopcLayout planLayout(const PointCloud& cloud, const CopcWriteOptions& options) {
  CopcLayout L;
  const int format = cloud.hasColor() ? 7 : 6;
  const io::LasQuantization kept{options.scale, options.offset};
  const bool keep = options.keepQuantization && io::lasQuantizationFits(kept, cloud);
  L.plan = io::planLasRecords(cloud, format, keep ? kept : io::chooseLasQuantization(cloud));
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

// Build items from clouds, a block at a time: the LAS writer's records,
// each followed by a rank hashed from the point's index among all the
// points. The first pass also gathers the header's statistics.
class PackedItems : public ItemSource {
 public:
  explicit PackedItems(const CopcLayout& layout) : L_(layout) {}
  const io::LasRecordStats& stats() const { return stats_; }

 protected:
  // Points [0, size) of `cloud`, the first of them point `first` of all.
  void pack(const PointCloud& cloud, std::uint64_t first,
            const std::function<void(const std::uint8_t*, std::size_t)>& batch) const {
    constexpr std::size_t kBlock = 1 << 16;
    const std::size_t R = L_.plan.recordLength, S = itemBytes(R);
    std::vector<std::uint8_t> records(kBlock * R), items(kBlock * S);
    for (std::size_t begin = 0; begin < cloud.size(); begin += kBlock) {
      const std::size_t n = std::min(kBlock, cloud.size() - begin);
      const io::LasRecordStats s =
          io::packLasRecords(cloud, L_.plan, begin, begin + n, records.data());
      if (!counted_) stats_.merge(s);
      for (std::size_t i = 0; i < n; ++i) {
        std::memcpy(&items[i * S], &records[i * R], R);
        const std::uint64_t index = first + begin + i;
        detail::SplitMix64 random(0x434f5043ull ^ (index * 0x9E3779B97F4A7C15ull));
        putAt(&items[i * S + R], static_cast<std::uint32_t>(random.next() >> 32));
      }
      batch(items.data(), n);
    }
  }
  void passDone() const { counted_ = true; }

  const CopcLayout& L_;

 private:
  mutable io::LasRecordStats stats_;
  mutable bool counted_ = false;
};

// A cloud in memory.
class CloudItems : public PackedItems {
 public:
  CloudItems(const PointCloud& cloud, const CopcLayout& layout) : PackedItems(layout), c_(cloud) {}
  std::uint64_t count() const override { return c_.size(); }
  void forEach(const std::function<void(const std::uint8_t*, std::size_t)>& batch) const override {
    pack(c_, 0, batch);
    passDone();
  }

 private:
  const PointCloud& c_;
};

// Input files loaded one at a time, each time the build reads its points:
// the merged cloud is never held.
class InputItems : public PackedItems {
 public:
  InputItems(const std::vector<std::string>& inputs, const LoadOptions& load,
             const CopcLayout& layout, std::vector<std::uint64_t> counts)
      : PackedItems(layout), inputs_(inputs), load_(load), counts_(std::move(counts)) {}
  std::uint64_t count() const override {
    std::uint64_t n = 0;
    for (std::uint64_t c : counts_) n += c;
    return n;
  }
  void forEach(const std::function<void(const std::uint8_t*, std::size_t)>& batch) const override {
    std::uint64_t first = 0;
    for (std::size_t k = 0; k < inputs_.size(); ++k) {
      PointCloud cloud = loadInputs({inputs_[k]}, load_);
      if (cloud.size() != counts_[k])
        throw Error(inputs_[k] + ": gave " + std::to_string(cloud.size()) + " points, " +
                    std::to_string(counts_[k]) + " before: it changed while being converted");
      if (L_.plan.pointFormat == 7 && !cloud.hasColor())
        cloud.colors.assign(cloud.size(), glm::u8vec3(0));  // as merging fills them
      pack(cloud, first, batch);
      first += cloud.size();
    }
    passDone();
  }

 private:
  const std::vector<std::string>& inputs_;
  LoadOptions load_;
  std::vector<std::uint64_t> counts_;
};

// What the layout needs of the inputs, from each loaded in turn: a cloud
// of their bounds' two corners, with colour when any has it and two
// intensities that give the merged cloud's intensity rule.
PointCloud summarizeInputs(const std::vector<std::string>& inputs, const LoadOptions& load,
                           std::vector<std::uint64_t>& counts, LoadReport& report) {
  glm::dvec3 lo(0.0), hi(0.0);
  bool any = false, color = false, intensity = false, whole = true;
  float largest = 0.0f;
  for (const std::string& input : inputs) {
    LoadReport one;
    const PointCloud cloud = loadInputs({input}, load, &one);
    report.inputs.insert(report.inputs.end(), one.inputs.begin(), one.inputs.end());
    report.warnings.insert(report.warnings.end(), one.warnings.begin(), one.warnings.end());
    counts.push_back(cloud.size());
    if (cloud.empty()) continue;
    const Bounds b = cloud.bounds();
    const glm::dvec3 cl = cloud.origin + glm::dvec3(b.min), ch = cloud.origin + glm::dvec3(b.max);
    lo = any ? glm::min(lo, cl) : cl;
    hi = any ? glm::max(hi, ch) : ch;
    any = true;
    color = color || cloud.hasColor();
    intensity = intensity || cloud.hasIntensity();
    for (float v : cloud.intensities) {
      largest = std::max(largest, v);
      whole = whole && v >= 0.0f && v <= 65535.0f && v == std::floor(v);
    }
  }
  PointCloud standIn = cloudFromWorld({lo, hi}, "the inputs");
  if (color) standIn.colors.assign(2, glm::u8vec3(0));
  if (intensity) standIn.intensities = {whole ? 0.0f : 0.5f, largest};
  return standIn;
}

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

  /// Takes a node's records; nodes are encoded a batch at a time on every
  /// core and written in the order they came, so the file's bytes do not
  /// depend on the threads.
  void addNode(const stream::NodeKey& key, const std::uint8_t* items, std::size_t n) {
    stats_.depth = std::max(stats_.depth, key.depth);
    Pending node;
    node.entry.key = key;
    node.entry.pointCount = static_cast<std::int32_t>(n);
    const std::size_t R = L_.plan.recordLength, S = itemBytes(R);
    node.records.resize(n * R);
    for (std::size_t i = 0; i < n; ++i) {
      std::memcpy(&node.records[i * R], items + i * S, R);
      double gps;
      std::memcpy(&gps, items + i * S + 22, 8);
      stats_.gpsMin = std::min(stats_.gpsMin, gps);
      stats_.gpsMax = std::max(stats_.gpsMax, gps);
    }
    stats_.points += n;
    pendingPoints_ += n;
    pending_.push_back(std::move(node));
    if (pending_.size() >= 4 * threads_ || pendingPoints_ >= kBatchPoints) flush();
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
  void flush();

  struct Pending {
    HierarchyEntry entry;
    std::vector<std::uint8_t> records, chunk;
  };
  /// Points held for encoding at most (about 40 MB of records).
  static constexpr std::size_t kBatchPoints = 1 << 20;

  std::string target_;
  const CopcLayout& L_;
  sys::TemporaryFile tmp_;
  std::FILE* file_ = nullptr;
  std::uint64_t position_ = 0;
  std::uint64_t pointDataOffset_ = 0;
  std::size_t threads_ = std::max(1u, std::thread::hardware_concurrency());
  std::vector<Pending> pending_;
  std::size_t pendingPoints_ = 0;
  std::vector<io::laz::ChunkEntry> chunks_;
  std::vector<HierarchyEntry> entries_;
  NodeStats stats_;
};

void CopcFileWriter::flush() {
  std::atomic<std::size_t> next{0};
  const auto encode = [&] {
    for (std::size_t i; (i = next++) < pending_.size();) {
      Pending& p = pending_[i];
      if (p.entry.pointCount > 0)
        io::laz::encodeChunk(L_.items, p.records.data(), std::uint32_t(p.entry.pointCount),
                             p.chunk);
    }
  };
  std::vector<std::thread> helpers;
  std::exception_ptr failure;
  std::mutex failureMutex;
  const auto fail = [&] {
    const std::lock_guard<std::mutex> lock(failureMutex);
    if (!failure) failure = std::current_exception();
    next = pending_.size();
  };
  for (std::size_t t = 1; t < std::min(threads_, pending_.size()); ++t)
    helpers.emplace_back([&] {
      try {
        encode();
      } catch (...) {
        fail();
      }
    });
  try {
    encode();
  } catch (...) {
    fail();
  }
  for (std::thread& t : helpers) t.join();
  if (failure) std::rethrow_exception(failure);
  for (Pending& p : pending_) {
    if (p.entry.pointCount > 0) {
      p.entry.offset = position_;
      p.entry.byteSize = static_cast<std::int32_t>(p.chunk.size());
      chunks_.push_back({std::uint64_t(p.entry.pointCount), p.chunk.size()});
      write(p.chunk);
    }
    entries_.push_back(p.entry);
  }
  pending_.clear();
  pendingPoints_ = 0;
}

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
  flush();
  if (entries_.empty()) entries_.push_back({});  // an empty cloud: the root alone, of no points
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

// The octree of `items` written to `path` in `layout`.
CopcWriteReport writeCopc(const std::string& path, const CopcLayout& layout,
                          const PackedItems& items, const CopcWriteOptions& options) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const TemporaryFolder temp((options.tempDir.empty() ? dir : fs::path(options.tempDir)) /
                             ("." + target.filename().string() + ".build-" + uniqueSuffix()));
  OctreeBuildParams params;
  params.recordLength = layout.plan.recordLength;
  params.nodePoints = options.nodePoints;
  params.leafPoints = options.leafPoints;
  params.memoryLimit = options.memoryLimit ? options.memoryLimit : pbpr::defaultMemoryLimit();
  params.tempDir = temp.string();
  params.outputName = path;
  CopcFileWriter writer(path, layout);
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

void checkOutput(const std::string& path, const CopcWriteOptions& options) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a folder");
  if (options.nodePoints == 0 || options.leafPoints < options.nodePoints)
    throw UsageError(path + ": COPC nodes need nodePoints > 0 and leafPoints >= nodePoints");
}

}  // namespace

CopcWriteReport writePointCloudCopc(const std::string& path, const PointCloud& cloud,
                                    const CopcWriteOptions& options) {
  cloud.validate();
  checkOutput(path, options);
  const CopcLayout layout = planLayout(cloud, options);
  return writeCopc(path, layout, CloudItems(cloud, layout), options);
}

CopcWriteReport writeInputsCopc(const std::string& path, const std::vector<std::string>& inputs,
                                const LoadOptions& load, const CopcWriteOptions& options,
                                LoadReport* report) {
  checkOutput(path, options);
  if (load.denoise.any())
    throw UsageError(path + ": denoising needs the inputs merged: use writePointCloudCopc");
  LoadReport local;
  std::vector<std::uint64_t> counts;
  const PointCloud standIn = summarizeInputs(inputs, load, counts, report ? *report : local);
  const CopcLayout layout = planLayout(standIn, options);
  LoadOptions quiet = load;
  quiet.progress = nullptr;
  return writeCopc(path, layout, InputItems(inputs, quiet, layout, std::move(counts)), options);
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
  if (unit.size() == 3 && (unit.substr(1) == "iB" || unit.substr(1) == "ib")) unit.resize(1);
  if (unit.size() == 2 && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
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
