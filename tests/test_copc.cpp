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
#include <sstream>
#include <thread>
#include <tuple>

#include "io/formats/las/las_writer.h"
#include "io/formats/laz/copc_format.h"
#include "io/formats/laz/copc_octree.h"
#include "io/formats/laz/copc_source.h"
#include "io/formats/laz/laz_file.h"
#include "random.h"
#include "run_process.h"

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

TEST(CopcFormat, InfoEntriesAndLaszipVlrRoundTrip) {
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
  const io::laz::LaszipVlr parsed = io::laz::parseLaszipVlr("test", vlr.data(), vlr.size());
  EXPECT_EQ(parsed.compressor, io::laz::Compressor::LayeredChunked);
  EXPECT_TRUE(parsed.variableChunks());
  ASSERT_EQ(parsed.items.size(), 2u);
  EXPECT_EQ(parsed.items[1].type, io::laz::ItemType::Rgb14);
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

// ---- Files written by writePointCloudCopc, read back -----------------------

namespace {

PointCloud loadBuiltin(const std::string& name) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  return loadInputs({name}, options);
}

CopcWriteOptions smallNodes() {
  CopcWriteOptions o;
  o.nodePoints = 1000;
  o.leafPoints = 3000;
  return o;
}

// A point as the file keeps it: its record's integers (from the world
// position, the file's scale and offset), its colour and intensity.
using FilePoint = std::tuple<std::int64_t, std::int64_t, std::int64_t, int, int, int, int>;

FilePoint filePoint(const PointCloud& c, std::size_t i, const CopcHeader& h,
                    double intensityScale) {
  const glm::dvec3 q = glm::round((c.world(i) - h.offset) / h.scale);
  const glm::u8vec3 rgb = c.hasColor() ? c.colors[i] : glm::u8vec3(0);
  const int intensity =
      c.hasIntensity() ? int(std::lround(std::min(65535.0, c.intensities[i] * intensityScale))) : 0;
  return {std::int64_t(q.x), std::int64_t(q.y), std::int64_t(q.z), rgb.r, rgb.g, rgb.b, intensity};
}

std::vector<FilePoint> filePoints(const PointCloud& c, const CopcHeader& h, double intensityScale) {
  std::vector<FilePoint> points(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) points[i] = filePoint(c, i, h, intensityScale);
  std::sort(points.begin(), points.end());
  return points;
}

// Every node of `source` loaded (half of them on a second thread), each
// point checked against its node's box; the points as the file keeps them.
std::vector<FilePoint> readAllNodes(const CopcSource& source) {
  const auto& nodes = source.nodes();
  std::vector<PointCloud> loaded(nodes.size());
  std::thread other([&] {
    for (std::size_t i = 1; i < nodes.size(); i += 2) loaded[i] = source.load(i);
  });
  for (std::size_t i = 0; i < nodes.size(); i += 2) loaded[i] = source.load(i);
  other.join();
  std::vector<FilePoint> points;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const PointCloud& c = loaded[i];
    EXPECT_EQ(c.size(), nodes[i].points) << keyText(nodes[i].key);
    EXPECT_EQ(c.origin, source.origin());
    const glm::vec3 slack(1e-4f * (nodes[0].box.max.x - nodes[0].box.min.x));
    for (std::size_t k = 0; k < c.size(); ++k) {
      const glm::vec3 p = c.positions[k];
      const bool inside = glm::all(glm::greaterThanEqual(p, nodes[i].box.min - slack)) &&
                          glm::all(glm::lessThanEqual(p, nodes[i].box.max + slack));
      if (!inside) ADD_FAILURE() << "a point outside node " << keyText(nodes[i].key);
      points.push_back(filePoint(c, k, source.header(), 1.0));
    }
  }
  std::sort(points.begin(), points.end());
  return points;
}

void expectHierarchyConsistent(const CopcSource& source) {
  const auto& nodes = source.nodes();
  ASSERT_FALSE(nodes.empty());
  EXPECT_EQ(keyText(nodes[0].key), "0-0-0-0");
  EXPECT_EQ(nodes[0].parent, -1);
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    ASSERT_GE(nodes[i].parent, 0);
    ASSERT_LT(std::size_t(nodes[i].parent), i) << "parents come first";
    const stream::NodeKey& k = nodes[i].key;
    const stream::NodeKey& p = nodes[std::size_t(nodes[i].parent)].key;
    EXPECT_EQ(tupleOf(p), KeyTuple(k.depth - 1, k.x / 2, k.y / 2, k.z / 2));
  }
}

double intensityScaleOf(const PointCloud& cloud, const CopcHeader& h) {
  io::LasQuantization q;
  q.scale = h.scale;
  q.offset = h.offset;
  return io::planLasRecords(cloud, h.pointFormat, q).intensityScale;
}

}  // namespace

TEST(CopcWrite, DenseCloudEveryPointExactlyOnce) {
  const PointCloud cloud = loadBuiltin("builtin:dense:30000");
  const fs::path file = testDir("dense") / "dense.copc.laz";
  const CopcWriteReport report = writePointCloudCopc(file.string(), cloud, smallNodes());
  EXPECT_EQ(report.points, 30000u);
  EXPECT_EQ(report.pointFormat, 7);
  EXPECT_EQ(report.bucketPasses, 0);
  const CopcSource source(file.string());
  EXPECT_EQ(source.header().points, 30000u);
  EXPECT_TRUE(source.attributes().color);
  EXPECT_GT(source.nodes().size(), 9u);
  EXPECT_NEAR(double(source.nodes()[0].points), 1000.0, 200.0);
  expectHierarchyConsistent(source);
  EXPECT_EQ(readAllNodes(source), filePoints(cloud, source.header(), 1.0));
  // The shuffle is seeded: a node reads the same twice.
  EXPECT_EQ(source.load(1).positions, source.load(1).positions);
  for (const auto& entry : fs::directory_iterator(file.parent_path()))
    EXPECT_EQ(entry.path().filename(), "dense.copc.laz") << "left behind: " << entry.path();
}

// Under a memory limit far below the cloud's 40 bytes a point the build
// goes through temporary files (nodes small enough that the cells three
// levels down are not leaves yet), and the file holds the same points.
TEST(CopcWrite, MemoryLimitPassesKeepEveryPoint) {
  const PointCloud cloud = loadBuiltin("builtin:dense:30000");
  const fs::path dir = testDir("passes");
  CopcWriteOptions options;
  options.nodePoints = 100;
  options.leafPoints = 300;
  options.memoryLimit = 256 << 10;
  const CopcWriteReport report =
      writePointCloudCopc((dir / "passes.copc.laz").string(), cloud, options);
  EXPECT_GE(report.bucketPasses, 1);
  EXPECT_GT(report.tempBytes, 0u);
  const CopcSource source((dir / "passes.copc.laz").string());
  expectHierarchyConsistent(source);
  EXPECT_EQ(readAllNodes(source), filePoints(cloud, source.header(), 1.0));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
      << "the temporary folder is removed";
}

// The built-in scene: colour, intensity (0..1, spread over the uint16
// range as the LAS writer does), several scans merged.
TEST(CopcWrite, SceneKeepsColourAndIntensity) {
  const PointCloud cloud = loadBuiltin("builtin:scene");
  const fs::path file = testDir("scene") / "scene.copc.laz";
  writePointCloudCopc(file.string(), cloud, smallNodes());
  const CopcSource source(file.string());
  EXPECT_TRUE(source.attributes().intensity);
  EXPECT_EQ(readAllNodes(source),
            filePoints(cloud, source.header(), intensityScaleOf(cloud, source.header())));
}

TEST(CopcWrite, CloudWithoutColourIsFormat6) {
  PointCloud cloud = loadBuiltin("builtin:dense:5000");
  cloud.colors.clear();
  const fs::path file = testDir("format6") / "plain.copc.laz";
  EXPECT_EQ(writePointCloudCopc(file.string(), cloud, smallNodes()).pointFormat, 6);
  const CopcSource source(file.string());
  EXPECT_EQ(source.header().pointFormat, 6);
  EXPECT_FALSE(source.attributes().color);
  EXPECT_EQ(readAllNodes(source), filePoints(cloud, source.header(), 1.0));
}

TEST(CopcWrite, ByteSizesParse) {
  EXPECT_EQ(parseByteSize("2G"), 2ull << 30);
  EXPECT_EQ(parseByteSize("512M"), 512ull << 20);
  EXPECT_EQ(parseByteSize("64kB"), 64ull << 10);
  EXPECT_EQ(parseByteSize("1.5G"), 3ull << 29);
  EXPECT_EQ(parseByteSize("2GiB"), 2ull << 30);
  EXPECT_EQ(parseByteSize("1000"), 1000u);
  for (const char* bad : {"", "G", "2X", "-1G", "0", "nan", "2 G", "2GG", "2MiBs"})
    EXPECT_THROW(parseByteSize(bad), UsageError) << bad;
}

// ---- Damaged files ----------------------------------------------------------

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

template <typename T>
void poke(std::string& bytes, std::size_t at, T v) {
  std::memcpy(&bytes[at], &v, sizeof v);
}

// A small COPC file, its bytes and where its root page is.
struct DamageFixture {
  fs::path dir = testDir("damaged");
  fs::path good = dir / "good.copc.laz";
  std::string bytes;
  std::uint64_t rootOffset = 0, rootSize = 0;

  DamageFixture() {
    CopcWriteOptions o;
    o.nodePoints = 500;
    o.leafPoints = 1500;
    writePointCloudCopc(good.string(), loadBuiltin("builtin:dense:8000"), o);
    bytes = readFile(good);
    const CopcHeader h = readCopcHeader(good.string());
    rootOffset = h.info.rootPageOffset;
    rootSize = h.info.rootPageSize;
  }
  static constexpr std::size_t kInfoAt = kLasHeaderBytes + kVlrHeaderBytes;
  std::size_t entryAt(std::size_t i) const { return std::size_t(rootOffset) + i * kEntryBytes; }
  std::size_t entries() const { return std::size_t(rootSize / kEntryBytes); }
  std::string damaged(const std::string& name, const std::string& b) const {
    writeFile(dir / name, b);
    return (dir / name).string();
  }
};

// The message of what opening (and loading every node of) `path` throws.
std::string failure(const std::string& path) {
  try {
    const CopcSource source(path);
    for (std::size_t i = 0; i < source.nodes().size(); ++i) source.load(i);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CopcDamaged, RootPagePastTheEnd) {
  const DamageFixture f;
  std::string b = f.bytes;
  poke<std::uint64_t>(b, f.kInfoAt + 40, b.size() + 100);
  const std::string path = f.damaged("past_end.copc.laz", b);
  const std::string message = failure(path);
  EXPECT_NE(message.find(path + ": hierarchy page at"), std::string::npos) << message;
  EXPECT_NE(message.find("bytes run past the end of the file"), std::string::npos) << message;
}

TEST(CopcDamaged, ChildPageThatLeadsBackIsACycle) {
  const DamageFixture f;
  std::string b = f.bytes;
  const std::size_t last = f.entryAt(f.entries() - 1);
  poke<std::uint64_t>(b, last + 16, f.rootOffset);
  poke<std::int32_t>(b, last + 24, std::int32_t(f.rootSize));
  poke<std::int32_t>(b, last + 28, -1);
  const std::string message = failure(f.damaged("cycle.copc.laz", b));
  EXPECT_NE(message.find("cycle"), std::string::npos) << message;
  EXPECT_NE(message.find("cycle.copc.laz"), std::string::npos) << message;
}

// A node whose entry gives fewer bytes than its chunk has: the codec runs
// out and the error names the node.
TEST(CopcDamaged, NodeSizeThatLiesNamesTheNode) {
  const DamageFixture f;
  std::string b = f.bytes;
  std::int32_t size;
  std::memcpy(&size, &b[f.entryAt(1) + 24], 4);
  poke<std::int32_t>(b, f.entryAt(1) + 24, size / 4);
  const std::string path = f.damaged("short_node.copc.laz", b);
  const CopcSource source(path);
  const std::string key = keyText(source.entries()[1].key);
  const std::string message = failure(path);
  EXPECT_NE(message.find(path + ": node " + key), std::string::npos) << message;
}

TEST(CopcDamaged, NodeChunkOutsideTheFile) {
  const DamageFixture f;
  std::string b = f.bytes;
  poke<std::int32_t>(b, f.entryAt(2) + 24, std::int32_t(b.size()));
  const std::string message = failure(f.damaged("big_node.copc.laz", b));
  EXPECT_NE(message.find(": node "), std::string::npos) << message;
  EXPECT_NE(message.find("lies outside the point data"), std::string::npos) << message;
}

TEST(CopcDamaged, KeysOutsideTheCubeOrWithoutAParent) {
  const DamageFixture f;
  std::string b = f.bytes;
  poke<std::int32_t>(b, f.entryAt(f.entries() - 1) + 4, 1 << 20);  // x beyond 2^depth
  std::string message = failure(f.damaged("outside.copc.laz", b));
  EXPECT_NE(message.find("lies outside the octree"), std::string::npos) << message;
  b = f.bytes;
  const std::size_t last = f.entryAt(f.entries() - 1);
  for (std::size_t k = 0; k < 4; ++k) poke<std::int32_t>(b, last + 4 * k, k == 0 ? 20 : 1);
  message = failure(f.damaged("orphan.copc.laz", b));
  EXPECT_NE(message.find("node 20-1-1-1 has no parent"), std::string::npos) << message;
}

TEST(CopcDamaged, CountsThatDisagreeWithTheHeader) {
  const DamageFixture f;
  std::string b = f.bytes;
  poke<std::uint64_t>(b, 247, 8001);
  const std::string message = failure(f.damaged("count.copc.laz", b));
  EXPECT_NE(message.find("hold 8000 points, the header says 8001"), std::string::npos) << message;
}

TEST(CopcDamaged, NotCopc) {
  const DamageFixture f;
  std::string b = f.bytes;
  b[kLasHeaderBytes + 2] = 'x';  // the info VLR's user id
  const std::string message = failure(f.damaged("no_info.copc.laz", b));
  EXPECT_NE(message.find("no copc info VLR"), std::string::npos) << message;
  EXPECT_FALSE(looksLikeCopc(b));
  EXPECT_TRUE(looksLikeCopc(f.bytes));
}

// ---- pbpr-batch convert -o OUT.copc.laz ----------------------------------

TEST(CopcCli, ConvertWritesCopcWithinAMemoryLimit) {
  const fs::path dir = testDir("cli");
  const std::string out = (dir / "cli.copc.laz").string();
  const auto ok = test::runProcess(
      {PBPR_BATCH_EXE, "convert", "builtin:dense:20000", "-o", out, "--memory-limit", "64M"});
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_NE(ok.err.find("COPC, point format 7, 20000 points"), std::string::npos) << ok.err;
  EXPECT_TRUE(ok.out.empty());
  EXPECT_EQ(CopcSource(out).header().points, 20000u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);

  const auto badSize = test::runProcess(
      {PBPR_BATCH_EXE, "convert", "builtin:dense:1000", "-o", out, "--memory-limit", "2X"});
  EXPECT_EQ(badSize.exitCode, 2) << badSize.err;
  EXPECT_NE(badSize.err.find("--memory-limit: '2X' is not a size"), std::string::npos)
      << badSize.err;
  const std::string noFolder = (dir / "missing" / "x.copc.laz").string();
  const auto badFolder =
      test::runProcess({PBPR_BATCH_EXE, "convert", "builtin:dense:1000", "-o", noFolder});
  EXPECT_EQ(badFolder.exitCode, 1) << badFolder.err;
  EXPECT_NE(badFolder.err.find(noFolder + ": folder"), std::string::npos) << badFolder.err;
}

// The LAZ reader loads a COPC file whole, as any LAZ file: the same points
// as the nodes give, with the same colour and intensity.
TEST(CopcRead, TheLazReaderGivesTheSamePoints) {
  const PointCloud cloud = loadBuiltin("builtin:dense:20000");
  const fs::path file = testDir("laz_reader") / "whole.copc.laz";
  writePointCloudCopc(file.string(), cloud, smallNodes());
  const CopcSource source(file.string());
  const PointCloud whole = loadBuiltin(file.string());
  EXPECT_EQ(whole.size(), 20000u);
  EXPECT_EQ(filePoints(whole, source.header(), 1.0), readAllNodes(source));
}

// A file whose nodes keep their points sorted along x (as a writer that
// sorts would): the node source's order makes every prefix a uniform
// subsample all the same. The first fifth of the root's points spreads
// over its x range as the whole root does (sorted, it would be the lowest
// fifth).
TEST(CopcRead, EveryPrefixOfANodeIsAUniformSubsample) {
  PointCloud cloud = loadBuiltin("builtin:dense:20000");
  std::vector<std::size_t> order(cloud.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cloud.positions[a].x < cloud.positions[b].x;
  });
  PointCloud sorted;
  sorted.origin = cloud.origin;
  for (std::size_t i : order) {
    sorted.positions.push_back(cloud.positions[i]);
    sorted.colors.push_back(cloud.colors[i]);
  }
  const fs::path file = testDir("prefix") / "sorted.copc.laz";
  writePointCloudCopc(file.string(), sorted, smallNodes());
  const CopcSource source(file.string());
  const PointCloud root = source.load(0);
  ASSERT_GT(root.size(), 500u);
  const auto meanX = [&](std::size_t n) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += root.positions[i].x;
    return sum / double(n);
  };
  const Bounds box = root.bounds();
  const double spread = double(box.max.x - box.min.x);
  // A uniform fifth's mean is within a few standard errors (spread / sqrt(12 n)) of the whole's.
  EXPECT_NEAR(meanX(root.size() / 5), meanX(root.size()), 0.1 * spread);
}

// ---- Several inputs, never merged -----------------------------------------

namespace {

// builtin:dense:N cut into three PLY tiles by x; the last without colour.
std::vector<std::string> writeTiles(const fs::path& dir, std::size_t n) {
  const PointCloud cloud = loadBuiltin("builtin:dense:" + std::to_string(n));
  std::vector<std::string> paths;
  for (int t = 0; t < 3; ++t) {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const float x = cloud.positions[i].x;
      if ((t == 0 && x < -0.3f) || (t == 1 && x >= -0.3f && x < 0.3f) || (t == 2 && x >= 0.3f))
        keep.push_back(i);
    }
    PointCloud tile = cloud;
    tile.keep(keep);
    if (t == 2) tile.colors.clear();
    paths.push_back((dir / ("tile" + std::to_string(t) + ".ply")).string());
    writePointCloudPly(paths.back(), tile);
  }
  return paths;
}

}  // namespace

// Three tiles written without ever being merged, under a memory limit
// that sends the build through temporary files: the file holds the
// points the merged tiles have (black where a tile had no colour).
TEST(CopcInputs, TilesConvertOneAtATime) {
  const fs::path dir = testDir("tiles");
  const std::vector<std::string> tiles = writeTiles(dir, 30000);
  LoadOptions load;
  load.computeSamplingInterval = false;
  CopcWriteOptions options = smallNodes();
  options.nodePoints = 100;
  options.leafPoints = 300;
  options.memoryLimit = 256 << 10;
  const fs::path out = dir / "tiles.copc.laz";
  LoadReport report;
  const CopcWriteReport r = writeInputsCopc(out.string(), tiles, load, options, &report);
  EXPECT_EQ(r.points, 30000u);
  EXPECT_EQ(r.pointFormat, 7);
  EXPECT_GE(r.bucketPasses, 1);
  EXPECT_EQ(report.inputs.size(), 3u);
  const CopcSource source(out.string());
  expectHierarchyConsistent(source);
  const PointCloud merged = loadInputs(tiles, load);
  EXPECT_EQ(readAllNodes(source), filePoints(merged, source.header(), 1.0));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4)
      << "the tiles and the output, no temporary left";

  load.denoise = DenoiseOptions::parse("sor");
  EXPECT_THROW(writeInputsCopc(out.string(), tiles, load, options), UsageError);
}

TEST(CopcCli, ConvertTilesReadsThemOneAtATime) {
  const fs::path dir = testDir("cli_tiles");
  const std::vector<std::string> tiles = writeTiles(dir, 20000);
  const std::string out = (dir / "tiles.copc.laz").string();
  const auto r =
      test::runProcess({PBPR_BATCH_EXE, "convert", tiles[0], tiles[1], tiles[2], "-o", out});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("20000 points"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("inputs read one at a time"), std::string::npos) << r.err;
  EXPECT_EQ(CopcSource(out).header().points, 20000u);
}

// A LAS input's own scale and offset are kept when the cloud's positions
// hold them: the records' integers come back unchanged (laspy's
// simple.las, format 3, colour).
TEST(CopcWrite, KeepsALasInputsQuantization) {
  const fs::path las = fs::path(PBPR_TEST_DATA_DIR) / "las" / "simple.las";
  if (!fs::exists(las))
    GTEST_SKIP() << "real LAS data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  LoadOptions load;
  load.computeSamplingInterval = false;
  LoadReport report;
  const PointCloud cloud = loadInputs({las.string()}, load, &report);
  CopcWriteOptions options = smallNodes();
  options.keepQuantization = true;
  std::istringstream(report.inputs[0].metadata.at("las.scale")) >> options.scale.x >>
      options.scale.y >> options.scale.z;
  std::istringstream(report.inputs[0].metadata.at("las.offset")) >> options.offset.x >>
      options.offset.y >> options.offset.z;
  const fs::path file = testDir("keep") / "simple.copc.laz";
  writePointCloudCopc(file.string(), cloud, options);
  const CopcSource source(file.string());
  EXPECT_EQ(source.header().scale, options.scale);
  EXPECT_EQ(source.header().offset, options.offset);
  EXPECT_EQ(readAllNodes(source), filePoints(cloud, source.header(), 1.0));
}

// The root page's last entry made a child page holding that node (as
// writers of large files split the hierarchy): the same nodes and points.
TEST(CopcRead, ChildPagesAreFollowed) {
  const DamageFixture f;
  std::string b = f.bytes;
  const std::size_t last = f.entryAt(f.entries() - 1);
  const std::string entry = b.substr(last, kEntryBytes);
  poke<std::uint64_t>(b, last + 16, b.size());
  poke<std::int32_t>(b, last + 24, std::int32_t(kEntryBytes));
  poke<std::int32_t>(b, last + 28, -1);
  const std::string path = f.damaged("child_page.copc.laz", b + entry);
  const CopcSource split(path), whole(f.good.string());
  ASSERT_EQ(split.nodes().size(), whole.nodes().size());
  EXPECT_EQ(readAllNodes(split), readAllNodes(whole));
}

// A chain of 100,000 child pages, each of one entry pointing to the next:
// walked without recursion, the last page's entry then a node outside the
// file (the chain is read to its end, no stack runs out).
TEST(CopcDamaged, ALongChainOfPagesDoesNotExhaustTheStack) {
  const DamageFixture f;
  std::string b = f.bytes;
  const std::size_t first = b.size(), pages = 100000;
  poke<std::uint64_t>(b, f.entryAt(0) + 16, first);
  poke<std::int32_t>(b, f.entryAt(0) + 24, std::int32_t(kEntryBytes));
  poke<std::int32_t>(b, f.entryAt(0) + 28, -1);
  std::string chain;
  for (std::size_t i = 0; i < pages; ++i) {
    HierarchyEntry e;
    e.key = {1, 0, 0, 0};
    e.offset = first + (i + 1) * kEntryBytes;
    e.byteSize = std::int32_t(kEntryBytes);
    e.pointCount = i + 1 < pages ? -1 : 5;
    if (i + 1 == pages) e.offset = 1ull << 40;
    std::vector<std::uint8_t> entry;
    appendEntry(e, entry);
    chain.append(entry.begin(), entry.end());
  }
  const std::string message = failure(f.damaged("chain.copc.laz", b + chain));
  EXPECT_NE(message.find("lies outside the point data"), std::string::npos) << message;
}

// An empty cloud makes a valid file: the root alone, of no points.
TEST(CopcWrite, EmptyCloud) {
  PointCloud empty;
  const fs::path file = testDir("empty") / "empty.copc.laz";
  EXPECT_EQ(writePointCloudCopc(file.string(), empty).points, 0u);
  const CopcSource source(file.string());
  ASSERT_EQ(source.nodes().size(), 1u);
  EXPECT_EQ(source.nodes()[0].points, 0u);
  EXPECT_TRUE(source.load(0).empty());
}
