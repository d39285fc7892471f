// Streamed clouds (pbpr/stream.h) over an octree in memory: a built-in
// cloud split into nodes as a COPC writer splits it (each node a seeded
// random subsample of its cell, the rest passed to its children). A
// waiting frame depends on its camera and the file only; the memory limit
// holds, with eviction; a failed node load is an error naming the node;
// the loader threads stop cleanly.

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>
#include <pbpr/stream.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

#include "gl_fixture.h"
#include "random.h"
#include "stream/node_selection.h"
#include "stream/node_source.h"

namespace pbpr {
namespace {

std::string keyName(const stream::NodeKey& k) {
  return std::to_string(k.depth) + "-" + std::to_string(k.x) + "-" + std::to_string(k.y) + "-" +
         std::to_string(k.z);
}

// An octree over a cloud: a node keeps up to `capacity` of its cell's
// points (a seeded shuffle's first) and hands the rest to its octants.
class OctreeSource : public stream::NodeSource {
 public:
  struct Faults {
    int failFromDepth = -1;  ///< loads of nodes this deep or deeper throw
    int delayMs = 0;         ///< each load sleeps this long
  };
  OctreeSource(const PointCloud& cloud, std::uint32_t capacity)
      : OctreeSource(cloud, capacity, {-1, 0}) {}
  OctreeSource(const PointCloud& cloud, std::uint32_t capacity, Faults faults)
      : cloud_(cloud), faults_(faults) {
    name_ = "octree.copc.laz";
    for (const glm::vec3& p : cloud.positions) bounds_.extend(p);
    const glm::vec3 c = bounds_.centre();
    const float half =
        0.5f *
        glm::max(glm::max(bounds_.max.x - bounds_.min.x, bounds_.max.y - bounds_.min.y),
                 bounds_.max.z - bounds_.min.z) *
        1.001f;
    std::vector<std::uint32_t> all(cloud.size());
    for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    build(c - glm::vec3(half), c + glm::vec3(half), std::move(all), capacity);
  }
  const std::string& name() const override { return name_; }
  glm::dvec3 origin() const override { return cloud_.origin; }
  Bounds bounds() const override { return bounds_; }
  const std::vector<stream::NodeInfo>& nodes() const override { return nodes_; }
  stream::NodeAttributes attributes() const override {
    stream::NodeAttributes a;
    a.color = cloud_.hasColor();
    return a;
  }
  PointCloud load(std::size_t index) const override {
    ++loads;
    if (faults_.delayMs > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(faults_.delayMs));
    const stream::NodeInfo& n = nodes_.at(index);
    if (faults_.failFromDepth >= 0 && n.key.depth >= faults_.failFromDepth)
      throw Error(name_ + ": node " + keyName(n.key) + ": a damaged chunk");
    PointCloud out;
    for (std::uint32_t i : points_[index]) {
      out.positions.push_back(cloud_.positions[i]);
      if (cloud_.hasColor()) out.colors.push_back(cloud_.colors[i]);
    }
    return out;
  }
  mutable std::atomic<int> loads{0};

 private:
  struct Cell {
    stream::NodeKey key;
    glm::vec3 lo, hi;
    std::vector<std::uint32_t> points;
    std::int64_t parent;
  };
  void build(glm::vec3 lo, glm::vec3 hi, std::vector<std::uint32_t> all, std::uint32_t capacity) {
    std::deque<Cell> pending;
    pending.push_back({{}, lo, hi, std::move(all), -1});
    detail::SplitMix64 rng(0x0c7ee);
    while (!pending.empty()) {
      Cell cell = std::move(pending.front());
      pending.pop_front();
      std::vector<std::uint32_t>& p = cell.points;
      for (std::size_t k = p.size(); k > 1; --k) std::swap(p[k - 1], p[rng.next() % k]);
      const std::size_t own = std::min<std::size_t>(p.size(), capacity);
      stream::NodeInfo info;
      info.key = cell.key;
      info.box.extend(cell.lo);
      info.box.extend(cell.hi);
      info.points = own;
      info.parent = cell.parent;
      const auto index = static_cast<std::int64_t>(nodes_.size());
      nodes_.push_back(info);
      points_.emplace_back(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(own));
      if (p.size() == own) continue;
      const glm::vec3 mid = 0.5f * (cell.lo + cell.hi);
      std::vector<std::uint32_t> octants[8];
      for (std::size_t k = own; k < p.size(); ++k) {
        const glm::vec3& q = cloud_.positions[p[k]];
        octants[(q.x >= mid.x ? 1 : 0) | (q.y >= mid.y ? 2 : 0) | (q.z >= mid.z ? 4 : 0)].push_back(
            p[k]);
      }
      for (int o = 0; o < 8; ++o) {
        if (octants[o].empty()) continue;
        Cell child;
        child.key = {cell.key.depth + 1, 2 * cell.key.x + (o & 1), 2 * cell.key.y + ((o >> 1) & 1),
                     2 * cell.key.z + ((o >> 2) & 1)};
        child.lo = glm::vec3((o & 1) ? mid.x : cell.lo.x, (o & 2) ? mid.y : cell.lo.y,
                             (o & 4) ? mid.z : cell.lo.z);
        child.hi = glm::vec3((o & 1) ? cell.hi.x : mid.x, (o & 2) ? cell.hi.y : mid.y,
                             (o & 4) ? cell.hi.z : mid.z);
        child.points = std::move(octants[o]);
        child.parent = index;
        pending.push_back(std::move(child));
      }
    }
  }
  const PointCloud& cloud_;
  Faults faults_;
  std::string name_;
  Bounds bounds_;
  std::vector<stream::NodeInfo> nodes_;
  std::vector<std::vector<std::uint32_t>> points_;
};

// Nodes of at most 1024 points: five levels over the 300000 points.
constexpr std::uint32_t kNodeCapacity = 1024;
// A limit below the cloud's decoded points with their frame copies, so
// that frames evict; the strokes' anchors then come from the first levels.
constexpr std::uint64_t kSmallLimit = std::uint64_t{8} << 20;

const PointCloud& testCloud() {
  static const PointCloud cloud = makeBuiltin("dense:300000");
  return cloud;
}

std::shared_ptr<StreamedCloud> open(StreamOptions options, OctreeSource::Faults faults = {-1, 0},
                                    OctreeSource** sourceOut = nullptr) {
  auto source = std::make_unique<OctreeSource>(testCloud(), kNodeCapacity, faults);
  if (sourceOut) *sourceOut = source.get();
  return std::make_shared<StreamedCloud>(std::move(source), options);
}

EibprSettings settings() {
  EibprSettings e;
  e.width = 160;
  e.height = 120;
  return e;
}

// Frame k of an orbit (45 degrees a frame about the up axis) at
// `distance` framing distances, its clip planes left to the renderer.
Camera orbitCamera(const Renderer& renderer, int k, float distance) {
  const WorldSphere s = renderer.framingSphere();
  Camera c = Camera::framing(s.centre, s.radius, 160.0f / 120.0f);
  const glm::dvec3 offset = (c.eye - c.target) * static_cast<double>(distance);
  const glm::dvec3 axis = glm::normalize(glm::dvec3(c.up));
  const double a = glm::radians(45.0 * k);
  // Rodrigues' rotation of the offset about the axis.
  const glm::dvec3 turned = offset * std::cos(a) + glm::cross(axis, offset) * std::sin(a) +
                            axis * glm::dot(axis, offset) * (1.0 - std::cos(a));
  c.eye = c.target + turned;
  c.nearPlane = c.farPlane = 0.0f;
  return c;
}

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

std::vector<cv::Mat> orbitFrames(const std::vector<int>& frames, float distance,
                                 StreamOptions options = {}) {
  Renderer renderer(test::glContext());
  renderer.setStreamedCloud(open(options));
  std::vector<cv::Mat> out;
  for (int k : frames)
    out.push_back(renderer.render(orbitCamera(renderer, k, distance), settings()).color);
  return out;
}

}  // namespace

TEST(StreamSelection, ClosedUnderAncestorsInKeyOrderAndRepeatable) {
  const OctreeSource source(testCloud(), kNodeCapacity);
  const auto facts = stream::nodeFacts(source.nodes(), 0.0f);
  LodView view;
  view.viewProjection = glm::mat4(1.0f);  // everything with |xyz| <= w is in view
  const glm::vec3 centre = source.bounds().centre();
  view.viewProjection =
      glm::scale(glm::mat4(1.0f), glm::vec3(1e-3f)) * glm::translate(glm::mat4(1.0f), -centre);
  view.eye = centre + glm::vec3(0.0f, 0.0f, 10.0f);
  view.footprintPerDistance = 0.002f;
  view.pointsPerPixel = 8.0f;
  const stream::NodeSelection a = stream::selectNodes(facts, view, 0);
  const stream::NodeSelection b = stream::selectNodes(facts, view, 0);
  EXPECT_EQ(a.nodes, b.nodes);
  ASSERT_FALSE(a.nodes.empty());
  EXPECT_EQ(a.nodes.front(), 0u);
  std::vector<char> in(facts.size(), 0);
  for (std::uint32_t n : a.nodes) in[n] = 1;
  for (std::size_t k = 0; k < a.nodes.size(); ++k) {
    const std::int64_t parent = facts[a.nodes[k]].parent;
    if (parent >= 0) {
      EXPECT_TRUE(in[static_cast<std::size_t>(parent)]) << "node " << a.nodes[k];
    }
    if (k > 0) {
      EXPECT_TRUE(stream::keyBefore(facts[a.nodes[k - 1]].key, facts[a.nodes[k]].key));
    }
  }
  EXPECT_GT(a.nodes.size(), 9u) << "the view should want more than the root and its children";
  // A cap on the points held keeps fewer, coarser nodes.
  const stream::NodeSelection capped = stream::selectNodes(facts, view, a.points / 3);
  EXPECT_TRUE(capped.capped);
  EXPECT_LE(capped.points, a.points / 3);
  EXPECT_LT(capped.nodes.size(), a.nodes.size());
  // A budget below what the rule wants keeps fewer nodes too.
  view.budget = 20000;
  EXPECT_LT(stream::selectNodes(facts, view, 0).nodes.size(), a.nodes.size());
}

TEST(Streamed, AFrameDependsOnItsCameraAloneAcrossRunsAndOrders) {
  // Frame 3 alone, frame 3 after frames 0-2 (a turntable, or a shard that
  // starts at 0), and frame 3 again in another run.
  StreamOptions options;
  options.memoryLimit = kSmallLimit;
  const std::vector<cv::Mat> alone = orbitFrames({3}, 0.6f, options);
  const std::vector<cv::Mat> sequence = orbitFrames({0, 1, 2, 3}, 0.6f, options);
  const std::vector<cv::Mat> again = orbitFrames({3}, 0.6f, options);
  ASSERT_EQ(alone.front().type(), CV_8UC3);
  EXPECT_GT(cv::countNonZero(cv::Mat(alone.front().reshape(1) < 200)), 1000)
      << "the frame should show the surface";
  EXPECT_TRUE(sameImage(alone.front(), sequence.back()));
  EXPECT_TRUE(sameImage(alone.front(), again.front()));
}

TEST(Streamed, LooksLikeTheCloudLoadedWhole) {
  Renderer whole(test::glContext());
  whole.setPointCloud(testCloud());
  Renderer streamed(test::glContext());
  streamed.setStreamedCloud(open({}));
  const Camera camera = whole.defaultCamera(160.0f / 120.0f);
  const cv::Mat a = whole.render(camera, settings()).color;
  const cv::Mat b = streamed.render(camera, settings()).color;
  // Different points of one surface (the octree's subsamples, not the
  // chunks' prefixes): the shading agrees on average, not pixel by pixel
  // (2.4 of 255 here; a level of detail that drew too few points or the
  // wrong nodes opens holes onto the white background, tens of levels).
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  EXPECT_LT(cv::mean(diff)[0], 6.0);
}

TEST(Streamed, SamplingIntervalMatchesTheCloudLoadedWhole) {
  Renderer whole(test::glContext());
  whole.setPointCloud(testCloud());
  Renderer streamed(test::glContext());
  streamed.setStreamedCloud(open({}));
  // From the coarse levels' points, scaled to the whole cloud's count: the
  // splats' and the buffer's size follow it.
  EXPECT_NEAR(streamed.samplingInterval() / whole.samplingInterval(), 1.0, 0.1)
      << "streamed " << streamed.samplingInterval() << ", whole " << whole.samplingInterval();
}

TEST(Streamed, StaysWithinTheMemoryLimitAndEvicts) {
  StreamOptions options;
  options.memoryLimit = kSmallLimit;
  options.loaderThreads = 1;
  Renderer renderer(test::glContext());
  auto cloud = open(options);
  renderer.setStreamedCloud(cloud);
  for (int k = 0; k < 8; ++k) {
    renderer.render(orbitCamera(renderer, k, 0.25f), settings());
    const StreamedCloud::Status s = cloud->status();
    EXPECT_EQ(s.resident, s.wanted) << "frame " << k << " waited for its nodes";
    EXPECT_LE(s.bytes + s.frameBytes + s.reservedBytes, s.memoryLimit) << "frame " << k;
    EXPECT_LE(s.peakBytes + s.reservedBytes, s.memoryLimit);
  }
  const StreamedCloud::Status s = cloud->status();
  EXPECT_GT(s.evictions, 0u);
  EXPECT_GT(s.loads, s.held);
}

TEST(Streamed, AFailedNodeLoadNamesTheFileAndTheNode) {
  Renderer renderer(test::glContext());
  StreamOptions options;
  options.memoryLimit = kSmallLimit;  // nodes of depth 3 are read for frames, not at the open
  renderer.setStreamedCloud(open(options, OctreeSource::Faults{3, 0}));
  try {
    renderer.render(orbitCamera(renderer, 0, 0.3f), settings());
    FAIL() << "a frame that needs a node of depth 3 should fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("octree.copc.laz: node 3-"), std::string::npos)
        << e.what();
  }
}

TEST(Streamed, AFailedRootNamesTheFileAtOpen) {
  EXPECT_THROW(open({}, OctreeSource::Faults{0, 0}), Error);
}

TEST(Streamed, TheLoadersStopWhileNodesAreQueued) {
  StreamOptions options;
  options.waitForNodes = false;
  options.loaderThreads = 2;
  options.memoryLimit = kSmallLimit;
  OctreeSource* source = nullptr;
  {
    Renderer renderer(test::glContext());
    auto cloud = open(options, OctreeSource::Faults{-1, 5}, &source);
    renderer.setStreamedCloud(cloud);
    // Not waiting: a frame draws what is in and leaves the rest queued
    // (each frame planned on the last one's nodes wants finer ones).
    StreamedCloud::Status s = cloud->status();
    for (int k = 0; k < 6 && s.resident == s.wanted; ++k) {
      renderer.render(orbitCamera(renderer, 0, 0.25f), settings());
      s = cloud->status();
    }
    EXPECT_LT(s.resident, s.wanted);
    // Leaving the scope destroys the cloud with nodes still queued (each
    // load 5 ms): its loaders must stop and be joined, or the test never
    // ends (ctest's timeout catches that, no clock here).
  }
}

TEST(Streamed, AFrameThatDoesNotWaitDrawsMoreAsNodesArrive) {
  StreamOptions options;
  options.waitForNodes = false;
  options.memoryLimit = kSmallLimit;
  Renderer renderer(test::glContext());
  auto cloud = open(options);
  renderer.setStreamedCloud(cloud);
  const Camera camera = orbitCamera(renderer, 1, 0.4f);
  const std::uint64_t first = renderer.render(camera, settings()).stats.pointsSelected;
  StreamedCloud::Status s = cloud->status();
  for (int tries = 0; tries < 200 && s.resident < s.wanted; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    renderer.render(camera, settings());
    s = cloud->status();
  }
  EXPECT_EQ(s.resident, s.wanted);
  EXPECT_GE(renderer.render(camera, settings()).stats.pointsSelected, first);
}

TEST(StreamOptionsParse, MemorySizes) {
  EXPECT_EQ(parseMemorySize("2G", "--memory-limit"), std::uint64_t{2} << 30);
  EXPECT_EQ(parseMemorySize("512M", "--memory-limit"), std::uint64_t{512} << 20);
  EXPECT_EQ(parseMemorySize("1.5G", "--memory-limit"), std::uint64_t{3} << 29);
  EXPECT_EQ(parseMemorySize("100000000", "--memory-limit"), 100000000u);
  for (const char* bad : {"", "G", "2X", "-1G", "1M", "nan"})
    EXPECT_THROW(parseMemorySize(bad, "--memory-limit"), UsageError) << bad;
  EXPECT_TRUE(streamsInputs({"a/B.COPC.LAZ"}));
  EXPECT_FALSE(streamsInputs({"a.laz"}));
  EXPECT_FALSE(streamsInputs({"a.copc.laz", "b.copc.laz"}));
}

}  // namespace pbpr
