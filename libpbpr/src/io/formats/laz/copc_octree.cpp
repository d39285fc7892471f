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
  void emitTopNodes(const stream::NodeKey& key, const PassPlan& plan,
                    std::array<std::vector<std::vector<std::uint8_t>>, kBucketLevels>& top);

  const OctreeFrame& frame_;
  const OctreeBuildParams& p_;
  const NodeSink& sink_;
  OctreeBuildStats& stats_;
  std::size_t S_;
  int files_ = 0;
};

void Builder::inMemory(const stream::NodeKey& key, std::vector<std::uint8_t> items, double a) {
  const std::size_t n = items.size() / S_;
  if (n == 0) return;
  if (isLeaf(key, double(n))) {
    sink_(key, items.data(), n);
    return;
  }
  const double b = keepThreshold(a, double(n));
  std::vector<std::uint8_t> mine;
  std::array<std::vector<std::uint8_t>, 8> children;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* item = items.data() + i * S_;
    std::vector<std::uint8_t>& to =
        below(item, b) ? mine : children[childIndex(frame_.cellOf(item, key.depth + 1))];
    to.insert(to.end(), item, item + S_);
  }
  std::vector<std::uint8_t>().swap(items);
  sink_(key, mine.data(), mine.size() / S_);
  std::vector<std::uint8_t>().swap(mine);
  for (int c = 0; c < 8; ++c) inMemory(childKey(key, c), std::move(children[c]), b);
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

void Builder::emitTopNodes(const stream::NodeKey& key, const PassPlan& plan,
                           std::array<std::vector<std::vector<std::uint8_t>>, kBucketLevels>& top) {
  for (int r = 0; r < kBucketLevels; ++r) {
    const std::int32_t side = 1 << r;
    for (std::int32_t z = 0; z < side; ++z)
      for (std::int32_t y = 0; y < side; ++y)
        for (std::int32_t x = 0; x < side; ++x) {
          const std::size_t i = cellIndex(r, x, y, z);
          if (plan.inherited[r][i] >= 1.0 || plan.counts[r][i] == 0) continue;
          std::vector<std::uint8_t>& items = top[r][i];
          sink_({key.depth + r, key.x * side + x, key.y * side + y, key.z * side + z}, items.data(),
                items.size() / S_);
          std::vector<std::uint8_t>().swap(items);
        }
  }
}

void Builder::bucketPass(const stream::NodeKey& key, const ItemSource& source, double a) {
  ++stats_.passes;
  const PassPlan plan = planPass(key, source, a);
  const int pass = files_++;
  std::vector<std::string> paths(kFineCells);
  std::vector<FilePtr> files(kFineCells);
  std::vector<std::uint64_t> written(kFineCells, 0);
  std::array<std::vector<std::vector<std::uint8_t>>, kBucketLevels> top;
  for (int r = 0; r < kBucketLevels; ++r) top[r].resize(std::size_t(1) << (3 * r));
  const auto bucketFile = [&](std::size_t cell) -> std::FILE* {
    if (!files[cell]) {
      paths[cell] = p_.tempDir + "/pass" + std::to_string(pass) + "-cell" + std::to_string(cell);
      files[cell].reset(std::fopen(paths[cell].c_str(), "wb"));
      if (!files[cell])
        throw Error(paths[cell] + ": cannot create a temporary file for " + p_.outputName + ": " +
                    std::strerror(errno));
      std::setvbuf(files[cell].get(), nullptr, _IOFBF, kFileBufferBytes);
    }
    return files[cell].get();
  };
  source.forEach([&](const std::uint8_t* d, std::size_t k) {
    for (std::size_t i = 0; i < k; ++i) {
      const std::uint8_t* item = d + i * S_;
      const std::size_t fine = fineCell(key, item);
      const std::int32_t side = 1 << kBucketLevels;
      const std::int32_t fx = std::int32_t(fine % side), fy = std::int32_t((fine / side) % side),
                         fz = std::int32_t(fine / (side * side));
      bool kept = false;
      for (int r = 0; r < kBucketLevels && !kept; ++r) {
        const int up = kBucketLevels - r;
        const std::size_t c = cellIndex(r, fx >> up, fy >> up, fz >> up);
        if (below(item, plan.keep[r][c])) {
          top[r][c].insert(top[r][c].end(), item, item + S_);
          kept = true;
        }
      }
      if (kept) continue;
      if (std::fwrite(item, S_, 1, bucketFile(fine)) != 1)
        throw Error(paths[fine] + ": cannot write the temporary file (disk full?) for " +
                    p_.outputName);
      ++written[fine];
    }
  });
  for (std::size_t c = 0; c < files.size(); ++c) {
    if (files[c] && std::fclose(files[c].release()) != 0)
      throw Error(paths[c] + ": cannot write the temporary file (disk full?) for " + p_.outputName);
    stats_.tempBytes += written[c] * S_;
  }
  emitTopNodes(key, plan, top);
  const std::int32_t side = 1 << kBucketLevels;
  for (std::int32_t z = 0; z < side; ++z)
    for (std::int32_t y = 0; y < side; ++y)
      for (std::int32_t x = 0; x < side; ++x) {
        const std::size_t c = cellIndex(kBucketLevels, x, y, z);
        if (written[c] == 0) continue;
        const stream::NodeKey cell{key.depth + kBucketLevels, key.x * side + x, key.y * side + y,
                                   key.z * side + z};
        fromSource(cell, FileItems(paths[c], S_, written[c]), plan.inherited[kBucketLevels][c]);
        std::error_code ec;
        std::filesystem::remove(paths[c], ec);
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
