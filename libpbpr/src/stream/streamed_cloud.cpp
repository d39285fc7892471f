// StreamedCloud (pbpr/stream.h): a COPC file's hierarchy and the nodes in
// memory; what the renderer asks of it per frame (select, assemble).

#include "stream/streamed_cloud.h"

#include <pbpr/copc.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <utility>

#include "framing.h"
#include "painterly/anchors.h"
#include "sys/memory.h"

namespace pbpr {

namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

std::string megabytes(std::uint64_t bytes) {
  return std::to_string((bytes + kMiB / 2) / kMiB) + " MiB";
}

// The per-point arrays of `from` appended to `to` (the first `count` points).
void appendPoints(PointCloud& to, const PointCloud& from, std::size_t count) {
  const auto take = [count](auto& dst, const auto& src) {
    if (!src.empty())
      dst.insert(dst.end(), src.begin(), src.begin() + static_cast<std::ptrdiff_t>(count));
  };
  take(to.positions, from.positions);
  take(to.colors, from.colors);
  take(to.intensities, from.intensities);
  take(to.normals, from.normals);
  take(to.classifications, from.classifications);
  take(to.returnNumbers, from.returnNumbers);
  take(to.gpsTimes, from.gpsTimes);
  take(to.opacities, from.opacities);
  take(to.splatScales, from.splatScales);
  take(to.splatRotations, from.splatRotations);
}

// Throws naming the node when an attribute array disagrees with its points.
void checkNode(const stream::NodeSource& source, std::size_t index, const PointCloud& c) {
  const std::size_t n = c.size();
  const auto fits = [n](const auto& v) { return v.empty() || v.size() == n; };
  if (fits(c.colors) && fits(c.intensities) && fits(c.normals) && fits(c.classifications) &&
      fits(c.returnNumbers) && fits(c.gpsTimes) && fits(c.opacities) && fits(c.splatScales) &&
      fits(c.splatRotations))
    return;
  const stream::NodeKey k = source.nodes()[index].key;
  throw Error(source.name() + ": node " + std::to_string(k.depth) + "-" + std::to_string(k.x) +
              "-" + std::to_string(k.y) + "-" + std::to_string(k.z) +
              ": its attribute arrays disagree with its " + std::to_string(n) + " points");
}

}  // namespace

std::uint64_t defaultMemoryLimit() {
  const std::uint64_t available = sys::availableMemoryBytes();
  if (available == 0) return std::uint64_t{2} << 30;
  return std::max(available / 2, 256 * kMiB);
}

std::uint64_t parseMemorySize(const std::string& text, const std::string& option) {
  std::uint64_t bytes = 0;
  try {
    bytes = parseByteSize(text);
  } catch (const UsageError& e) {
    throw UsageError(option + ": " + e.what());
  }
  if (bytes < 64 * kMiB)
    throw UsageError(option + ": at least 64M (the coarse levels and a frame), got '" + text + "'");
  return bytes;
}

bool streamsInputs(const std::vector<std::string>& inputs) {
  if (inputs.size() != 1) return false;
  std::string name = inputs.front();
  for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const std::string ext = ".copc.laz";
  return name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0;
}

StreamedCloud::Impl::~Impl() = default;

namespace {

// The sphere around the bounds' centre through the farthest point of the
// coarse levels (all of the cloud when they hold it), never beyond the
// bounds' corners.
BoundingSphere sphereOf(const Bounds& bounds, const PointCloud& coarse) {
  if (bounds.empty) return {glm::vec3(0.0f), 1.0f};
  const glm::vec3 centre = bounds.centre();
  float r2 = 0.0f;
  for (const glm::vec3& p : coarse.positions) r2 = std::max(r2, glm::dot(p - centre, p - centre));
  return {centre, coarse.empty() ? bounds.radius() : std::min(bounds.radius(), std::sqrt(r2))};
}

}  // namespace

namespace {

// The coarse levels' points, root first, at most `most` (the root's
// whole): whole levels while they fit, then the same share of each node
// of the next (a prefix of each, a uniform subsample of it).
PointCloud anchorPoolOf(const std::vector<stream::NodeFacts>& facts, stream::NodeCache& cache,
                        std::uint64_t most) {
  std::vector<std::uint32_t> order(facts.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return stream::keyBefore(facts[a].key, facts[b].key);
  });
  std::vector<std::uint32_t> take;
  std::vector<double> share;
  std::uint64_t held = 0;
  for (std::size_t k = 0; k < order.size();) {
    std::size_t end = k;
    std::uint64_t level = 0;
    while (end < order.size() && facts[order[end]].key.depth == facts[order[k]].key.depth)
      level += facts[order[end++]].points;
    const double f = held + level <= most || held == 0
                         ? 1.0
                         : static_cast<double>(most - held) / static_cast<double>(level);
    for (std::size_t j = k; j < end; ++j) {
      take.push_back(order[j]);
      share.push_back(f);
    }
    held += level;
    if (f < 1.0) break;
    k = end;
  }
  cache.want(take);
  const auto nodes = cache.get(take, true);
  PointCloud pool;
  for (std::size_t j = 0; j < take.size(); ++j) {
    if (!nodes[j]) throw Error("the node loaders stopped");
    const PointCloud& c = nodes[j]->points;
    const auto n = static_cast<std::size_t>(std::ceil(static_cast<double>(c.size()) * share[j]));
    appendPoints(pool, c, std::min(n, c.size()));
  }
  pool.normals.clear();
  pool.returnNumbers.clear();
  pool.gpsTimes.clear();
  return pool;
}

// The whole cloud's sampling interval from a subsample of it (the anchors'
// pool, drawn from the coarse levels): the subsample's median neighbour
// distance, shrunk as the points of a surface are when their number grows
// from the subsample's to the whole's (spacing ~ 1 / sqrt(density)). 0 for
// an empty pool.
double sampledInterval(const PointCloud& pool, std::uint64_t totalPoints) {
  if (pool.size() < 2 || totalPoints == 0) return 0.0;
  PointCloud positions;
  positions.positions = pool.positions;
  const double interval = computeSamplingInterval(positions);
  const double share = static_cast<double>(pool.size()) / static_cast<double>(totalPoints);
  return interval * std::sqrt(std::min(share, 1.0));
}

}  // namespace

StreamedCloud::Impl::Impl(std::unique_ptr<stream::NodeSource> src, const StreamOptions& opts)
    : source(std::move(src)), options(opts) {
  if (!source) throw Error("StreamedCloud: no node source");
  const std::string& name = source->name();
  if (source->nodes().empty()) throw Error(name + ": the hierarchy has no node");
  memoryLimit = options.memoryLimit > 0 ? options.memoryLimit : defaultMemoryLimit();
  const stream::NodeAttributes a = source->attributes();
  // Positions, colours, intensities and classes: what the cache keeps.
  nodeBytesPerPoint = 12 + (a.color ? 3 : 0) + (a.intensity ? 4 : 0) + (a.lidar ? 1 : 0);
  gpuBytesPerPoint = 12 + (a.color ? 4 : 0);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int threads =
      options.loaderThreads > 0 ? options.loaderThreads : static_cast<int>(std::min(cores, 4u));
  cache = std::make_unique<stream::NodeCache>(*source, memoryLimit, threads);
  cache->want({0});
  const auto root = cache->get({0}, true).front();
  if (!root) throw Error(name + ": the node loaders stopped");
  checkNode(*source, 0, root->points);
  LodChunk all;
  all.count = static_cast<std::uint32_t>(std::min<std::size_t>(root->points.size(), 1u << 30));
  facts = stream::nodeFacts(source->nodes(), chunkDensity(root->points.positions, all));
  totalPoints = facts.front().subtree;
  bounds = source->bounds();
  if (bounds.empty) bounds = root->box;
  sphere = bounds.empty ? BoundingSphere{glm::vec3(0.0f), 1.0f}
                        : BoundingSphere{bounds.centre(), bounds.radius()};
  // kAnchorPoolPoints, as a cloud loaded whole has, within a sixteenth of
  // the limit (the pool, its kd-tree and its GPU copy take about three
  // times its points' bytes).
  anchorPool = anchorPoolOf(
      facts, *cache,
      std::min<std::uint64_t>(kAnchorPoolPoints, memoryLimit / (16 * nodeBytesPerPoint)));
  samplingInterval = sampledInterval(anchorPool, totalPoints);
  if (!(samplingInterval > 0.0)) samplingInterval = stream::estimatedSamplingInterval(facts);
  if (!(samplingInterval > 0.0))
    samplingInterval = sphere.radius > 0.0f ? sphere.radius * 1e-2 : 1e-2;
  // Framed as the coarse levels' points would be; the sphere 2% wider for
  // the points they leave out (the clip planes must hold every point).
  const BoundingSphere coarse = sphereOf(bounds, anchorPool);
  framing = coarse;
  if (!anchorPool.empty()) {
    DensePart dense = densePart(anchorPool.positions, coarse);
    framing = dense.sphere;
    framingOutline = std::move(dense.outline);
  }
  sphere = coarse;
  if (anchorPool.size() < totalPoints)
    sphere.radius = std::min(bounds.radius(), coarse.radius * 1.02f);
  // The anchors' pool, its kd-tree and GPU copy; the frame's targets and
  // the program: a quarter of the limit, at most 512 MiB.
  reservedBytes = std::min(memoryLimit / 4, 512 * kMiB) + 3 * stream::pointBytes(anchorPool);
  const std::uint64_t perPoint = 2 * nodeBytesPerPoint + gpuBytesPerPoint;
  const std::uint64_t least = reservedBytes + 2 * root->points.size() * perPoint;
  if (memoryLimit < least) {
    throw Error(name + ": a memory limit of " + megabytes(memoryLimit) +
                " is too small to stream it: its coarse levels and the frame need " +
                megabytes(least) + " (raise --memory-limit)");
  }
  maxWorkingPoints = (memoryLimit - reservedBytes) / perPoint;
  cache->setByteLimit(memoryLimit - reservedBytes);
}

stream::NodeSelection StreamedCloud::Impl::select(const LodView& view) {
  last = stream::selectNodes(facts, view, maxWorkingPoints);
  cache->want(last.nodes);  // key order: coarse nodes first
  return last;
}

void StreamedCloud::Impl::reserveFrameCopies(std::uint64_t points) {
  const std::uint64_t room = memoryLimit - reservedBytes;
  frameBytes = points * (nodeBytesPerPoint + gpuBytesPerPoint);
  cache->setByteLimit(room > frameBytes ? room - frameBytes : 0);
}

void StreamedCloud::Impl::assemble(const stream::NodeSelection& selection, bool wait,
                                   PointCloud& host, PointLod& lod,
                                   std::vector<std::uint32_t>& shown) {
  const auto nodes = cache->get(selection.nodes, wait);
  shown.clear();
  std::vector<char> in(facts.size(), 0);
  std::size_t points = 0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!nodes[k]) {
      if (wait) throw Error(source->name() + ": the node loaders stopped");
      continue;
    }
    checkNode(*source, selection.nodes[k], nodes[k]->points);
    shown.push_back(selection.nodes[k]);
    in[selection.nodes[k]] = 1;
    points += nodes[k]->points.size();
  }
  if (points >= (std::size_t{1} << 32) - 1)
    throw Error(source->name() + ": a frame of " + std::to_string(points) +
                " points; the renderer takes fewer than 2^32");
  host = PointCloud{};
  host.origin = source->origin();
  host.name = source->name();
  host.samplingInterval = samplingInterval;
  host.positions.reserve(points);
  lod = PointLod{};
  lod.chunks.reserve(shown.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!nodes[k]) continue;
    const std::uint32_t n = selection.nodes[k];
    LodChunk chunk;
    chunk.box = nodes[k]->box;
    chunk.first = static_cast<std::uint32_t>(host.size());
    chunk.count = static_cast<std::uint32_t>(nodes[k]->points.size());
    chunk.density = facts[n].density;
    for (std::uint32_t c : facts[n].children)
      if (!in[c]) chunk.beyond += facts[c].subtree;
    appendPoints(host, nodes[k]->points, nodes[k]->points.size());
    lod.chunks.push_back(chunk);
  }
  lod.points = host.size();
}

StreamedCloud::StreamedCloud(const std::string& path, const StreamOptions& options)
    : StreamedCloud(stream::openCopc(path), options) {}

StreamedCloud::StreamedCloud(std::unique_ptr<stream::NodeSource> source,
                             const StreamOptions& options)
    : impl_(std::make_shared<Impl>(std::move(source), options)) {}

StreamedCloud::~StreamedCloud() = default;

const std::string& StreamedCloud::name() const {
  return impl_->source->name();
}
std::uint64_t StreamedCloud::points() const {
  return impl_->totalPoints;
}
std::size_t StreamedCloud::nodes() const {
  return impl_->facts.size();
}

WorldSphere StreamedCloud::framingSphere() const {
  return {impl_->source->origin() + glm::dvec3(impl_->framing.centre), impl_->framing.radius};
}

StreamedCloud::Status StreamedCloud::status() const {
  const stream::NodeCache::Counts c = impl_->cache->counts();
  Status s;
  s.wanted = c.wanted;
  s.resident = c.wantedResident;
  s.held = c.resident;
  s.bytes = c.bytes;
  s.peakBytes = c.peakBytes;
  s.memoryLimit = impl_->memoryLimit;
  s.frameBytes = impl_->frameBytes;
  s.reservedBytes = impl_->reservedBytes;
  s.loads = c.loads;
  s.evictions = c.evictions;
  s.capped = impl_->last.capped;
  return s;
}

}  // namespace pbpr
