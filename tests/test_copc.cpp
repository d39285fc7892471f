// COPC: the octree build (each point in exactly one node, inside its cell,
// parents first, nodes uniform subsamples of their cells; in memory and
// through temporary files under a small memory limit), the file written by
// writePointCloudCopc read back by CopcSource (hierarchy, points,
// attributes, threads) and damaged files that must fail naming the file
// and the node or page.
#include <gtest/gtest.h>
#include <pbpr/copc.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>
#include <tuple>

#include "io/formats/laz/copc_format.h"
#include "io/formats/laz/copc_octree.h"
#include "io/formats/laz/copc_source.h"
#include "random.h"

namespace fs = std::filesystem;
using namespace pbpr;
using namespace pbpr::io::copc;

namespace {

fs::path testDir(const std::string& name) {
  const fs::path dir = fs::path(PBPR_TEST_BINARY_DIR) / "copc" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using KeyTuple = std::tuple<int, int, int, int>;
KeyTuple tupleOf(const stream::NodeKey& k) {
  return {k.depth, k.x, k.y, k.z};
}

// Format 6 records (30 bytes) with a rank, made in memory: points in a
// cube of 1000 steps, half of them crowded into one corner so that the tree
// is uneven.
class TestItems : public ItemSource {
 public:
  explicit TestItems(std::size_t n) : items_(n * itemBytes(30), 0) {
    detail::SplitMix64 random(7);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t* r = items_.data() + i * itemBytes(30);
      const bool crowded = i % 2 == 0;
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::int32_t>(random.uniform() * (crowded ? 100.0f : 1000.0f));
        std::memcpy(r + 4 * k, &v, 4);
      }
      std::memcpy(r + 22, &i, sizeof i);  // GPS time's bytes hold the index: who is who
      const auto rank = static_cast<std::uint32_t>(random.next() >> 32);
      std::memcpy(r + 30, &rank, 4);
    }
  }
  std::uint64_t count() const override { return items_.size() / itemBytes(30); }
  void forEach(const std::function<void(const std::uint8_t*, std::size_t)>& batch) const override {
    // Uneven batches, as a file read in blocks gives them.
    for (std::size_t begin = 0; begin < count(); begin += 777)
      batch(items_.data() + begin * itemBytes(30), std::min<std::size_t>(777, count() - begin));
  }

 private:
  std::vector<std::uint8_t> items_;
};

OctreeFrame testFrame() {
  OctreeFrame f;
  f.cubeMin = glm::dvec3(-0.5);
  f.edge = 1001.0;
  return f;
}

struct BuiltTree {
  std::vector<stream::NodeKey> order;
  std::map<KeyTuple, std::vector<std::uint64_t>> points;  ///< indices per node
  OctreeBuildStats stats;
};

BuiltTree buildTestTree(const TestItems& items, std::uint64_t memoryLimit, const fs::path& temp) {
  OctreeBuildParams params;
  params.recordLength = 30;
  params.nodePoints = 500;
  params.leafPoints = 1000;
  params.memoryLimit = memoryLimit;
  params.tempDir = temp.string();
  params.outputName = "test.copc.laz";
  BuiltTree tree;
  const OctreeFrame frame = testFrame();
  buildOctree(
      items, frame, params,
      [&](const stream::NodeKey& key, const std::uint8_t* data, std::size_t n) {
        EXPECT_EQ(tree.points.count(tupleOf(key)), 0u) << keyText(key) << " came twice";
        tree.order.push_back(key);
        auto& list = tree.points[tupleOf(key)];
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint8_t* item = data + i * itemBytes(30);
          const stream::NodeKey cell = frame.cellOf(item, key.depth);
          EXPECT_EQ(tupleOf(cell), tupleOf(key)) << "a point outside its node's cell";
          std::uint64_t index;
          std::memcpy(&index, item + 22, 8);
          list.push_back(index);
        }
      },
      tree.stats);
  return tree;
}

void expectEveryPointOnce(const BuiltTree& tree, std::size_t n) {
  std::vector<int> seen(n, 0);
  for (const auto& [key, list] : tree.points)
    for (std::uint64_t i : list) ++seen[i];
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), std::ptrdiff_t(n));
}

void expectParentsFirst(const BuiltTree& tree) {
  std::set<KeyTuple> done;
  ASSERT_FALSE(tree.order.empty());
  EXPECT_EQ(tupleOf(tree.order[0]), KeyTuple(0, 0, 0, 0));
  for (const stream::NodeKey& k : tree.order) {
    if (k.depth > 0) {
      EXPECT_TRUE(done.count({k.depth - 1, k.x / 2, k.y / 2, k.z / 2})) << keyText(k);
    }
    done.insert(tupleOf(k));
  }
}

}  // namespace

TEST(CopcFormat, InfoEntriesAndLaszipItemsRoundTrip) {
  CopcInfo info;
  info.centre = {1.5, -2.25, 1e6};
  info.halfSize = 12.5;
  info.spacing = 0.25;
  info.rootPageOffset = 123456789012ull;
  info.rootPageSize = 64;
  info.gpsTimeMin = -3.0;
  info.gpsTimeMax = 4.5;
  std::vector<std::uint8_t> bytes;
  appendInfo(info, bytes);
  ASSERT_EQ(bytes.size(), kInfoBytes);
  const CopcInfo back = parseInfo(bytes.data());
  EXPECT_EQ(back.centre, info.centre);
  EXPECT_EQ(back.halfSize, info.halfSize);
  EXPECT_EQ(back.rootPageOffset, info.rootPageOffset);
  EXPECT_EQ(back.gpsTimeMax, info.gpsTimeMax);

  std::vector<std::uint8_t> page;
  appendEntry({{3, 1, 7, 2}, 999, 1234, -1}, page);
  appendEntry({{0, 0, 0, 0}, 375, 10, 5}, page);
  ASSERT_EQ(page.size(), 2 * kEntryBytes);
  const auto entries = parsePage(page.data(), page.size());
  EXPECT_EQ(keyText(entries[0].key), "3-1-7-2");
  EXPECT_EQ(entries[0].pointCount, -1);
  EXPECT_EQ(entries[1].offset, 375u);
  EXPECT_EQ(entries[1].byteSize, 10);

  std::vector<std::uint8_t> vlr;
  appendLaszipVlr({{io::laz::ItemType::Point14, 30, 3}, {io::laz::ItemType::Rgb14, 6, 3}}, vlr);
  EXPECT_EQ(vlr.size(), 34u + 12u);
  const auto items = parseLaszipItems(vlr.data(), vlr.size());
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].type, io::laz::ItemType::Rgb14);
  EXPECT_THROW(parseLaszipItems(vlr.data(), 40), io::laz::CodecError);
}

TEST(CopcOctree, EveryPointInExactlyOneNodeInMemory) {
  const TestItems items(20000);
  const BuiltTree tree = buildTestTree(items, 1ull << 30, testDir("octree_memory"));
  EXPECT_EQ(tree.stats.passes, 0);
  expectEveryPointOnce(tree, 20000);
  expectParentsFirst(tree);
  EXPECT_GT(tree.order.size(), 9u);  // the crowded corner goes deeper than the rest
}

// A limit far below the points' bytes: the build goes through temporary
// files (more than one pass: the crowded corner is itself too big) and
// gives each point exactly once all the same; the files are gone after.
TEST(CopcOctree, BucketPassesUnderASmallMemoryLimit) {
  const TestItems items(20000);
  const fs::path temp = testDir("octree_buckets");
  const BuiltTree tree = buildTestTree(items, 200000, temp);
  EXPECT_GE(tree.stats.passes, 2);
  EXPECT_GT(tree.stats.tempBytes, 0u);
  expectEveryPointOnce(tree, 20000);
  expectParentsFirst(tree);
  EXPECT_TRUE(fs::is_empty(temp));
}

// The root keeps a uniform subsample: its share of the crowded corner's
// points is about the corner's share of all points (a half), and its size
// about nodePoints.
TEST(CopcOctree, NodesAreUniformSubsamplesOfTheirCells) {
  const TestItems items(20000);
  for (std::uint64_t limit : {std::uint64_t(1) << 30, std::uint64_t(200000)}) {
    const BuiltTree tree = buildTestTree(items, limit, testDir("octree_uniform"));
    const auto& root = tree.points.at({0, 0, 0, 0});
    EXPECT_NEAR(double(root.size()), 500.0, 100.0) << "limit " << limit;
    const auto crowded =
        std::count_if(root.begin(), root.end(), [](std::uint64_t i) { return i % 2 == 0; });
    EXPECT_NEAR(double(crowded) / double(root.size()), 0.5, 0.08) << "limit " << limit;
  }
}
