// The octree build: thresholds on the points' ranks decide which node each
// point goes to (copc_octree.h); in memory for what fits the limit, through
// one temporary file per cell three levels down for what does not.
#include "io/formats/laz/copc_octree.h"

#include <pbpr/error.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "io/formats/laz/copc_format.h"

namespace pbpr::io::copc {
namespace {

// Levels a bucketing pass spans: 8^3 = 512 cells, a file each.
constexpr int kBucketLevels = 3;
constexpr int kFineCells = 1 << (3 * kBucketLevels);
constexpr double kRankUnit = 1.0 / 4294967296.0;
constexpr std::size_t kFileBufferBytes = 64 << 10;

std::int32_t childIndex(const stream::NodeKey& child) {
  return (child.x & 1) | ((child.y & 1) << 1) | ((child.z & 1) << 2);
}

stream::NodeKey childKey(const stream::NodeKey& k, int c) {
  return {k.depth + 1, 2 * k.x + (c & 1), 2 * k.y + ((c >> 1) & 1), 2 * k.z + ((c >> 2) & 1)};
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// A temporary file of items, read back in blocks.
class FileItems : public ItemSource {
 public:
  FileItems(std::string path, std::size_t itemSize, std::uint64_t count)
      : path_(std::move(path)), itemSize_(itemSize), count_(count) {}
  std::uint64_t count() const override { return count_; }
  void forEach(const std::function<void(const std::uint8_t*, std::size_t)>& batch) const override {
    if (count_ == 0) return;
    FilePtr f(std::fopen(path_.c_str(), "rb"));
    if (!f) throw Error(path_ + ": cannot reopen the temporary file: " + std::strerror(errno));
    const std::size_t perBlock = std::max<std::size_t>(1, (4u << 20) / itemSize_);
    std::vector<std::uint8_t> block(perBlock * itemSize_);
    for (std::uint64_t done = 0; done < count_;) {
      const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(perBlock, count_ - done));
      if (std::fread(block.data(), itemSize_, n, f.get()) != n)
        throw Error(path_ + ": the temporary file ends early");
      batch(block.data(), n);
      done += n;
    }
  }

 private:
  std::string path_;
  std::size_t itemSize_;
  std::uint64_t count_;
};

// Temporary files of items, one per index, opened when first written to;
// each read back as an ItemSource once closed.
class ItemFiles {
 public:
  ItemFiles(std::string prefix, std::size_t n, std::size_t itemSize, std::string outputName)
      : prefix_(std::move(prefix)),
        itemSize_(itemSize),
        outputName_(std::move(outputName)),
        files_(n),
        counts_(n, 0) {}

  void write(std::size_t i, const std::uint8_t* item) {
    if (!files_[i]) {
      files_[i].reset(std::fopen(path(i).c_str(), "wb"));
      if (!files_[i])
        throw Error(path(i) + ": cannot create a temporary file for " + outputName_ + ": " +
                    std::strerror(errno));
      std::setvbuf(files_[i].get(), nullptr, _IOFBF, kFileBufferBytes);
    }
    if (std::fwrite(item, itemSize_, 1, files_[i].get()) != 1) failed(i);
    ++counts_[i];
  }
  void close() {
    for (std::size_t i = 0; i < files_.size(); ++i) {
      if (files_[i] && std::fclose(files_[i].release()) != 0) failed(i);
    }
  }
  std::uint64_t count(std::size_t i) const { return counts_[i]; }
  std::uint64_t total() const {
    std::uint64_t n = 0;
    for (std::uint64_t c : counts_) n += c;
    return n;
  }
  FileItems source(std::size_t i) const { return FileItems(path(i), itemSize_, counts_[i]); }
  void remove(std::size_t i) const {
    std::error_code ec;
    if (counts_[i] > 0) std::filesystem::remove(path(i), ec);
  }

 private:
  std::string path(std::size_t i) const { return prefix_ + std::to_string(i); }
  [[noreturn]] void failed(std::size_t i) const {
    throw Error(path(i) + ": cannot write the temporary file (disk full?) for " + outputName_ +
                ": " + std::strerror(errno != 0 ? errno : EIO));
  }

  std::string prefix_;
  std::size_t itemSize_;
  std::string outputName_;
  std::vector<FilePtr> files_;
  std::vector<std::uint64_t> counts_;
};

// The thresholds of one bucketing pass: per cell of each level above the
// buckets, what its node keeps and what its children inherit.
struct PassPlan {
  std::array<std::vector<std::uint64_t>, kBucketLevels + 1> counts;
  std::array<std::vector<double>, kBucketLevels + 1> inherited;  ///< a of each cell; 1: none left
  std::array<std::vector<double>, kBucketLevels> keep;           ///< b of each cell
};

std::size_t cellIndex(int level, std::int32_t rx, std::int32_t ry, std::int32_t rz) {
  const std::size_t side = std::size_t(1) << level;
  return std::size_t(rx) + side * (std::size_t(ry) + side * std::size_t(rz));
}

class Builder {
 public:
  Builder(const OctreeFrame& frame, const OctreeBuildParams& params, const NodeSink& sink,
          OctreeBuildStats& stats)
      : frame_(frame), p_(params), sink_(sink), stats_(stats), S_(itemBytes(params.recordLength)) {}

  void fromSource(const stream::NodeKey& key, const ItemSource& source, double a) {
    const std::uint64_t n = source.count();
    if (n == 0) return;
    if (n * S_ * 2 <= p_.memoryLimit || key.depth + kBucketLevels > kMaxDepth) {
      std::vector<std::uint8_t> items;
      items.reserve(static_cast<std::size_t>(n * S_));
      source.forEach(
          [&](const std::uint8_t* d, std::size_t k) { items.insert(items.end(), d, d + k * S_); });
      inMemory(key, std::move(items), a);
      return;
    }
    bucketPass(key, source, a);
  }

 private:
  std::uint32_t rank(const std::uint8_t* item) const {
    std::uint32_t r;
    std::memcpy(&r, item + p_.recordLength, 4);
    return r;
  }
  bool below(const std::uint8_t* item, double threshold) const {
    return double(rank(item)) * kRankUnit < threshold;
  }
  bool isLeaf(const stream::NodeKey& key, double remaining) const {
    return remaining <= double(p_.leafPoints) || key.depth >= kMaxDepth;
  }
  double keepThreshold(double a, double remaining) const {
    return a + (1.0 - a) * double(p_.nodePoints) / remaining;
  }

  void inMemory(const stream::NodeKey& key, std::vector<std::uint8_t> items, double a);
  void bucketPass(const stream::NodeKey& key, const ItemSource& source, double a);
  PassPlan planPass(const stream::NodeKey& key, const ItemSource& source, double a) const;
  std::size_t fineCell(const stream::NodeKey& key, const std::uint8_t* item) const;
  void emitTopNodes(const stream::NodeKey& key, const PassPlan& plan, ItemFiles& top);

  const OctreeFrame& frame_;
  const OctreeBuildParams& p_;
  const NodeSink& sink_;
  OctreeBuildStats& stats_;
  std::size_t S_;
  int passFiles_ = 0;  ///< bucketing passes begun (their files' prefix)
};

void Builder::inMemory(const stream::NodeKey& key, std::vector<std::uint8_t> items, double a) {
  const std::size_t n = items.size() / S_;
  if (n == 0) return;
  if (isLeaf(key, double(n))) {
    sink_(key, items.data(), n);
    return;
  }
  // Where each item goes (8: this node, else the child), counted first so
  // that every list is allocated once.
  const double b = keepThreshold(a, double(n));
  std::vector<std::uint8_t> to(n);
  std::array<std::size_t, 9> sizes{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* item = items.data() + i * S_;
    to[i] = below(item, b) ? 8 : std::uint8_t(childIndex(frame_.cellOf(item, key.depth + 1)));
    ++sizes[to[i]];
  }
  std::array<std::vector<std::uint8_t>, 9> lists;
  for (int c = 0; c < 9; ++c) lists[c].resize(sizes[c] * S_);
  std::array<std::size_t, 9> filled{};
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(&lists[to[i]][filled[to[i]]++ * S_], items.data() + i * S_, S_);
  }
  std::vector<std::uint8_t>().swap(items);
  sink_(key, lists[8].data(), sizes[8]);
  std::vector<std::uint8_t>().swap(lists[8]);
  for (int c = 0; c < 8; ++c) inMemory(childKey(key, c), std::move(lists[c]), b);
}

std::size_t Builder::fineCell(const stream::NodeKey& key, const std::uint8_t* item) const {
  const stream::NodeKey c = frame_.cellOf(item, key.depth + kBucketLevels);
  const std::int32_t side = 1 << kBucketLevels;
  return cellIndex(kBucketLevels, c.x - key.x * side, c.y - key.y * side, c.z - key.z * side);
}

// Counts the source's points in the cells kBucketLevels down, sums them up
// the levels and sets each cell's thresholds from the points it is expected
// to have left (its count times the share of ranks its ancestors left).
PassPlan Builder::planPass(const stream::NodeKey& key, const ItemSource& source, double a) const {
  PassPlan plan;
  for (int r = 0; r <= kBucketLevels; ++r) {
    plan.counts[r].assign(std::size_t(1) << (3 * r), 0);
    plan.inherited[r].assign(std::size_t(1) << (3 * r), 1.0);
    if (r < kBucketLevels) plan.keep[r].assign(std::size_t(1) << (3 * r), 1.0);
  }
  source.forEach([&](const std::uint8_t* d, std::size_t k) {
    for (std::size_t i = 0; i < k; ++i) ++plan.counts[kBucketLevels][fineCell(key, d + i * S_)];
  });
  for (int r = kBucketLevels; r > 0; --r) {
    const std::int32_t side = 1 << r;
    for (std::int32_t z = 0; z < side; ++z)
      for (std::int32_t y = 0; y < side; ++y)
        for (std::int32_t x = 0; x < side; ++x)
          plan.counts[r - 1][cellIndex(r - 1, x / 2, y / 2, z / 2)] +=
              plan.counts[r][cellIndex(r, x, y, z)];
  }
  plan.inherited[0][0] = a;
  for (int r = 0; r < kBucketLevels; ++r) {
    const std::int32_t side = 1 << r;
    for (std::int32_t z = 0; z < side; ++z)
      for (std::int32_t y = 0; y < side; ++y)
        for (std::int32_t x = 0; x < side; ++x) {
          const std::size_t i = cellIndex(r, x, y, z);
          const double in = plan.inherited[r][i];
          const double remaining = double(plan.counts[r][i]) * (1.0 - in) / (1.0 - a);
          const stream::NodeKey cell{key.depth + r, key.x * side + x, key.y * side + y,
                                     key.z * side + z};
          if (in >= 1.0 || remaining <= 0.0) continue;
          const double b = isLeaf(cell, remaining) ? 1.0 : keepThreshold(in, remaining);
          plan.keep[r][i] = b;
          for (int c = 0; c < 8; ++c) {
            plan.inherited[r + 1][cellIndex(r + 1, 2 * x + (c & 1), 2 * y + ((c >> 1) & 1),
                                            2 * z + ((c >> 2) & 1))] = b;
          }
        }
  }
  return plan;
}

// The cells above the buckets, all levels in one index: level r's cells
// follow the 8^0 + ... + 8^(r-1) of the levels above.
std::size_t topIndex(int level, std::size_t cell) {
  std::size_t first = 0;
  for (int r = 0; r < level; ++r) first += std::size_t(1) << (3 * r);
  return first + cell;
}

void Builder::emitTopNodes(const stream::NodeKey& key, const PassPlan& plan, ItemFiles& top) {
  for (int r = 0; r < kBucketLevels; ++r) {
    const std::int32_t side = 1 << r;
    for (std::int32_t z = 0; z < side; ++z)
      for (std::int32_t y = 0; y < side; ++y)
        for (std::int32_t x = 0; x < side; ++x) {
          const std::size_t i = cellIndex(r, x, y, z);
          if (plan.inherited[r][i] >= 1.0 || plan.counts[r][i] == 0) continue;
          std::vector<std::uint8_t> items;
          top.source(topIndex(r, i)).forEach([&](const std::uint8_t* d, std::size_t k) {
            items.insert(items.end(), d, d + k * S_);
          });
          sink_({key.depth + r, key.x * side + x, key.y * side + y, key.z * side + z}, items.data(),
                items.size() / S_);
          top.remove(topIndex(r, i));
        }
  }
}

void Builder::bucketPass(const stream::NodeKey& key, const ItemSource& source, double a) {
  ++stats_.passes;
  const PassPlan plan = planPass(key, source, a);
  const std::string prefix = p_.tempDir + "/pass" + std::to_string(passFiles_++);
  ItemFiles buckets(prefix + "-cell", kFineCells, S_, p_.outputName);
  ItemFiles top(prefix + "-node", topIndex(kBucketLevels, 0), S_, p_.outputName);
  constexpr std::int32_t side = 1 << kBucketLevels;
  source.forEach([&](const std::uint8_t* d, std::size_t k) {
    for (std::size_t i = 0; i < k; ++i) {
      const std::uint8_t* item = d + i * S_;
      const std::size_t fine = fineCell(key, item);
      const std::int32_t fx = std::int32_t(fine % side), fy = std::int32_t((fine / side) % side),
                         fz = std::int32_t(fine / (side * side));
      bool kept = false;
      for (int r = 0; r < kBucketLevels && !kept; ++r) {
        const int up = kBucketLevels - r;
        const std::size_t c = cellIndex(r, fx >> up, fy >> up, fz >> up);
        if (below(item, plan.keep[r][c])) {
          top.write(topIndex(r, c), item);
          kept = true;
        }
      }
      if (!kept) buckets.write(fine, item);
    }
  });
  buckets.close();
  top.close();
  stats_.tempBytes += (buckets.total() + top.total()) * S_;
  emitTopNodes(key, plan, top);
  for (std::int32_t z = 0; z < side; ++z)
    for (std::int32_t y = 0; y < side; ++y)
      for (std::int32_t x = 0; x < side; ++x) {
        const std::size_t c = cellIndex(kBucketLevels, x, y, z);
        if (buckets.count(c) == 0) continue;
        const stream::NodeKey cell{key.depth + kBucketLevels, key.x * side + x, key.y * side + y,
                                   key.z * side + z};
        fromSource(cell, buckets.source(c), plan.inherited[kBucketLevels][c]);
        buckets.remove(c);
      }
}

}  // namespace

stream::NodeKey OctreeFrame::cellOf(const std::uint8_t* record, std::int32_t depth) const {
  std::int32_t xyz[3];
  std::memcpy(xyz, record, sizeof xyz);
  const double cells = double(std::int64_t(1) << depth);
  std::int32_t c[3];
  for (int k = 0; k < 3; ++k) {
    const double f = (double(xyz[k]) * scale[k] + offset[k] - cubeMin[k]) / edge;
    c[k] = static_cast<std::int32_t>(std::clamp(std::floor(f * cells), 0.0, cells - 1.0));
  }
  return {depth, c[0], c[1], c[2]};
}

void buildOctree(const ItemSource& input, const OctreeFrame& frame, const OctreeBuildParams& params,
                 const NodeSink& sink, OctreeBuildStats& stats) {
  Builder(frame, params, sink, stats).fromSource({0, 0, 0, 0}, input, 0.0);
}

}  // namespace pbpr::io::copc
