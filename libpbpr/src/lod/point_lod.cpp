#include "lod/point_lod.h"

#include <pbpr/error.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "random.h"

namespace pbpr {

namespace {

// A range of the (binned) points and the box it was binned in.
struct Cell {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
  glm::vec3 lo{0.0f};
  glm::vec3 hi{0.0f};
  int depth = 0;
};

// The per-point arrays of a cloud, moved together: binning and shuffling
// move the points themselves (sequential reads, a few thousand sequential
// write streams, shuffles inside a chunk that fits in cache) rather than
// building a permutation and gathering through it afterwards, which jumps
// about gigabytes of memory at 20 million points.
struct Attributes {
  PointCloud& c;
  template <typename F>
  void each(F&& f) {
    f(c.positions);
    f(c.colors);
    f(c.intensities);
    f(c.normals);
    f(c.classifications);
    f(c.returnNumbers);
    f(c.gpsTimes);
    f(c.opacities);
    f(c.splatScales);
    f(c.splatRotations);
    f(c.scanIds);
    f(c.gridRows);
    f(c.gridCols);
  }
  void swap(std::size_t a, std::size_t b) {
    each([&](auto& v) {
      if (!v.empty()) std::swap(v[a], v[b]);
    });
  }
};

// Counting sort of the points [begin, end) into `dims` cells of the box
// [lo, hi), in place (through `scratch`); appends the non-empty cells, in
// cell order, to `out`.
void binRange(Attributes attrs, std::vector<std::uint32_t>& cellIds, const Cell& cell,
              const glm::ivec3& dims, std::vector<Cell>& out) {
  const std::vector<glm::vec3>& positions = attrs.c.positions;
  const glm::vec3 extent = glm::max(cell.hi - cell.lo, glm::vec3(1e-30f));
  const glm::vec3 scale = glm::vec3(dims) / extent;
  const std::size_t cells = static_cast<std::size_t>(dims.x) * dims.y * dims.z;
  const std::uint32_t n = cell.end - cell.begin;
  if (cellIds.size() < n) cellIds.resize(n);
  std::vector<std::uint32_t> starts(cells + 1, 0);
  for (std::uint32_t k = 0; k < n; ++k) {
    const glm::ivec3 c =
        glm::clamp(glm::ivec3(glm::floor((positions[cell.begin + k] - cell.lo) * scale)),
                   glm::ivec3(0), dims - 1);
    const auto id = static_cast<std::uint32_t>((c.z * dims.y + c.y) * dims.x + c.x);
    cellIds[k] = id;
    ++starts[id + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) starts[c + 1] += starts[c];
  attrs.each([&](auto& v) {
    if (v.empty()) return;
    using T = typename std::decay_t<decltype(v)>::value_type;
    std::vector<T> moved(n);
    std::vector<std::uint32_t> next(starts.begin(), starts.end() - 1);
    for (std::uint32_t k = 0; k < n; ++k) moved[next[cellIds[k]]++] = v[cell.begin + k];
    std::copy(moved.begin(), moved.end(), v.begin() + cell.begin);
  });
  const glm::vec3 step = extent / glm::vec3(dims);
  for (int z = 0; z < dims.z; ++z) {
    for (int y = 0; y < dims.y; ++y) {
      for (int x = 0; x < dims.x; ++x) {
        const std::size_t c = static_cast<std::size_t>((z * dims.y + y) * dims.x + x);
        if (starts[c] == starts[c + 1]) continue;
        Cell child;
        child.begin = cell.begin + starts[c];
        child.end = cell.begin + starts[c + 1];
        child.lo = cell.lo + step * glm::vec3(x, y, z);
        child.hi = child.lo + step;
        child.depth = cell.depth + 1;
        out.push_back(child);
      }
    }
  }
}

// Cells per axis for about `cells` cells in all over a box, in proportion
// to its extents; an axis with next to no extent (a flat terrain, a wall)
// gets one layer, not a cube of empty cells.
glm::ivec3 gridFor(const glm::vec3& extent, double cells) {
  const float longest = std::max({extent.x, extent.y, extent.z, 1e-30f});
  double volume = 1.0;
  int dims = 0;
  for (int a = 0; a < 3; ++a) {
    if (extent[a] > 1e-3f * longest) {
      volume *= extent[a] / longest;
      ++dims;
    }
  }
  // n^dims * volume = cells, n the cells along the longest axis.
  const double n = std::pow(std::max(1.0, cells) / volume, 1.0 / std::max(1, dims));
  glm::ivec3 d;
  for (int a = 0; a < 3; ++a) {
    const double along = extent[a] > 1e-3f * longest ? n * extent[a] / longest : 1.0;
    d[a] = static_cast<int>(std::clamp(std::lround(along), 1l, 64l));
  }
  return d;
}

}  // namespace

// Points per unit area of a chunk: from the distance r to the 8th nearest
// neighbour of a few query points among a prefix of the chunk (a uniform
// subsample of it), k / (pi r^2), scaled by the chunk's size over the
// prefix's. The k-th neighbour rather than the nearest: a regular scan grid
// and a random sampling of the same density give nearly the same figure.
float chunkDensity(const std::vector<glm::vec3>& positions, const LodChunk& c) {
  constexpr std::uint32_t kPrefix = 1024;
  constexpr std::uint32_t kQueries = 24;
  constexpr int kNeighbour = 8;
  const std::uint32_t m = std::min(c.count, kPrefix);
  if (m <= static_cast<std::uint32_t>(kNeighbour) + 1) return 0.0f;
  const std::uint32_t queries = std::min(m, kQueries);
  std::vector<float> est;
  est.reserve(queries);
  std::vector<float> d2(m);
  for (std::uint32_t q = 0; q < queries; ++q) {
    const glm::vec3 p = positions[c.first + q];
    for (std::uint32_t j = 0; j < m; ++j) {
      const glm::vec3 d = positions[c.first + j] - p;
      d2[j] = glm::dot(d, d);
    }
    // Index 0 after the partition is the query itself (distance 0).
    std::nth_element(d2.begin(), d2.begin() + kNeighbour, d2.end());
    const float r2 = d2[kNeighbour];
    if (r2 > 0.0f) est.push_back(static_cast<float>(kNeighbour) / (3.14159265f * r2));
  }
  if (est.empty()) return 0.0f;  // all at one place: no area to speak of
  std::nth_element(est.begin(), est.begin() + static_cast<std::ptrdiff_t>(est.size() / 2),
                   est.end());
  return est[est.size() / 2] * static_cast<float>(c.count) / static_cast<float>(m);
}

namespace {

/// Runs `work(begin, end)` over [0, count): split in two halves on two
/// threads beyond 64 items (a deterministic split), else in one call.
template <typename Work>
void overTwoThreads(std::size_t count, const Work& work) {
  const std::size_t half = count / 2;
  if (count > 64) {
    std::thread other(work, half, count);
    work(0, half);
    other.join();
  } else {
    work(0, count);
  }
}

/// The chunks' ranges of the cloud, reordered into them: a first grid of
/// about n / target cells, then crowded cells split into octants until they
/// hold at most maxChunkPoints (or stop shrinking). A surface meets only
/// some of the first grid's cells, and those it meets are split where they
/// hold too many points. Depth-first, children in cell order: the chunks
/// come out in spatial order.
std::vector<Cell> binIntoChunks(Attributes& attrs, const Bounds& bounds, std::size_t n,
                                const LodBuildOptions& options) {
  std::vector<std::uint32_t> cellIds;
  Cell root;
  root.begin = 0;
  root.end = static_cast<std::uint32_t>(n);
  root.lo = bounds.min;
  root.hi = bounds.max;
  // At most 512 cells a pass: more write streams than that thrash the
  // caches; the octant splits refine where the points are.
  const double surfaceCells =
      std::min(512.0, static_cast<double>(n) / std::max(1u, options.targetChunkPoints));
  std::vector<Cell> pending;
  binRange(attrs, cellIds, root, gridFor(bounds.max - bounds.min, surfaceCells), pending);
  std::vector<Cell> leaves;
  std::reverse(pending.begin(), pending.end());
  while (!pending.empty()) {
    const Cell c = pending.back();
    pending.pop_back();
    const glm::vec3 extent = c.hi - c.lo;
    if (c.end - c.begin <= options.maxChunkPoints || c.depth >= 12 ||
        std::max({extent.x, extent.y, extent.z}) <= 0.0f) {
      leaves.push_back(c);
      continue;
    }
    std::vector<Cell> children;
    binRange(attrs, cellIds, c, glm::ivec3(2), children);
    for (auto it = children.rbegin(); it != children.rend(); ++it) pending.push_back(*it);
  }
  return leaves;
}

/// Each chunk's points in a seeded random order, so that its prefixes are
/// uniform subsamples (a chunk is small enough to shuffle in cache), and
/// its range in `chunks`.
void shuffleChunks(Attributes& attrs, const std::vector<Cell>& leaves, std::uint64_t seed,
                   std::vector<LodChunk>& chunks) {
  chunks.resize(leaves.size());
  overTwoThreads(leaves.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      detail::SplitMix64 rng(seed ^ (0x9E3779B97F4A7C15ull * (c + 1)));
      const std::uint32_t b = leaves[c].begin;
      const std::uint32_t count = leaves[c].end - leaves[c].begin;
      for (std::uint32_t k = count; k > 1; --k) {
        const auto j = static_cast<std::uint32_t>(rng.next() % k);
        attrs.swap(b + k - 1, b + j);
      }
      chunks[c].first = b;
      chunks[c].count = count;
    }
  });
}

}  // namespace

PointLod buildPointLod(PointCloud& cloud, const LodBuildOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PointLod lod;
  const std::size_t n = cloud.size();
  lod.points = n;
  if (n == 0) return lod;
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error((cloud.name.empty() ? std::string("point cloud") : cloud.name) + ": " +
                std::to_string(n) + " points; the renderer takes fewer than 2^32");
  }
  Attributes attrs{cloud};
  const std::vector<Cell> leaves = binIntoChunks(attrs, cloud.bounds(), n, options);
  shuffleChunks(attrs, leaves, options.seed, lod.chunks);
  // Boxes and densities.
  overTwoThreads(lod.chunks.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      LodChunk& chunk = lod.chunks[c];
      for (std::uint32_t k = 0; k < chunk.count; ++k)
        chunk.box.extend(cloud.positions[chunk.first + k]);
      chunk.density = chunkDensity(cloud.positions, chunk);
    }
  });
  lod.buildMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return lod;
}

bool boxOutsideView(const Bounds& box, const glm::mat4& vp) {
  std::array<glm::vec4, 8> c;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 p((k & 1) ? box.max.x : box.min.x, (k & 2) ? box.max.y : box.min.y,
                      (k & 4) ? box.max.z : box.min.z);
    c[static_cast<std::size_t>(k)] = vp * glm::vec4(p, 1.0f);
  }
  for (int axis = 0; axis < 3; ++axis) {
    bool allBelow = true;
    bool allAbove = true;
    for (const glm::vec4& v : c) {
      allBelow = allBelow && v[axis] < -v.w;
      allAbove = allAbove && v[axis] > v.w;
    }
    if (allBelow || allAbove) return true;
  }
  return false;
}

namespace {
float distanceToBox(const Bounds& box, const glm::vec3& p) {
  const glm::vec3 d = glm::max(glm::max(box.min - p, p - box.max), glm::vec3(0.0f));
  return glm::length(d);
}

// What the density rule asks of a chunk over its points, unclamped: above
// 1 where it asks for more than the chunk holds.
double wantedShare(const LodChunk& chunk, const LodView& view) {
  if (!(view.pointsPerPixel > 0.0f) || !(chunk.density > 0.0f))
    return std::numeric_limits<double>::infinity();
  const double d = std::max(distanceToBox(chunk.box, view.eye), view.nearPlane);
  const double fp = d * view.footprintPerDistance;
  const double perPixel = static_cast<double>(chunk.density) * fp * fp;
  return perPixel > 0.0 ? view.pointsPerPixel / perPixel : std::numeric_limits<double>::infinity();
}
}  // namespace

PointSelection selectPoints(const PointLod& lod, const LodView& view) {
  PointSelection s;
  std::vector<std::pair<std::size_t, double>> kept;  // chunk, points wanted
  kept.reserve(lod.chunks.size());
  double wanted = 0.0;
  double asked = 0.0;  // with what the chunks stand for beyond their points
  for (std::size_t c = 0; c < lod.chunks.size(); ++c) {
    const LodChunk& chunk = lod.chunks[c];
    if (chunk.count == 0 || boxOutsideView(chunk.box, view.viewProjection)) continue;
    ++s.chunksInView;
    s.inView += chunk.count + chunk.beyond;
    double keep = chunk.count;
    if (view.pointsPerPixel > 0.0f && chunk.density > 0.0f) {
      // Footprint of a buffer pixel at the chunk's nearest point: the near
      // side asks for the most points.
      const double d = std::max(distanceToBox(chunk.box, view.eye), view.nearPlane);
      const double fp = d * view.footprintPerDistance;
      const double perPixel = static_cast<double>(chunk.density) * fp * fp;
      if (perPixel > view.pointsPerPixel) keep = chunk.count * (view.pointsPerPixel / perPixel);
    }
    kept.emplace_back(c, keep);
    wanted += keep;
    // The rule over the region the chunk stands for: count + beyond points
    // at its density times (count + beyond) / count.
    asked += chunk.beyond == 0
                 ? keep
                 : std::min(static_cast<double>(chunk.count) + static_cast<double>(chunk.beyond),
                            chunk.count * wantedShare(chunk, view));
  }
  const double scale =
      view.budget > 0 && wanted > static_cast<double>(view.budget) ? view.budget / wanted : 1.0;
  s.budgetScale = scale;
  s.wanted = asked;
  bool previousWhole = false;
  for (const auto& [c, keep] : kept) {
    const LodChunk& chunk = lod.chunks[c];
    const auto n = static_cast<std::uint32_t>(
        std::clamp(std::ceil(keep * scale), 1.0, static_cast<double>(chunk.count)));
    // A chunk that follows a whole chunk continues its range: a cloud drawn
    // whole is one range however many chunks it has.
    if (previousWhole && s.first.back() + s.count.back() == chunk.first &&
        static_cast<std::uint64_t>(s.count.back()) + n < (1ull << 31)) {
      s.count.back() += n;
    } else {
      s.first.push_back(chunk.first);
      s.count.push_back(n);
    }
    previousWhole = n == chunk.count;
    s.total += n;
  }
  s.thinned = s.total < s.inView;
  return s;
}

std::vector<std::uint32_t> sampleSelection(const PointSelection& selection, std::size_t max) {
  std::vector<std::uint32_t> out;
  if (selection.total == 0 || max == 0) return out;
  const std::uint64_t n = std::min<std::uint64_t>(max, selection.total);
  out.reserve(n);
  std::size_t range = 0;
  std::uint64_t before = 0;  // points in the ranges before `range`
  for (std::uint64_t j = 0; j < n; ++j) {
    const std::uint64_t t = j * selection.total / n;
    while (t >= before + selection.count[range]) before += selection.count[range++];
    out.push_back(selection.first[range] + static_cast<std::uint32_t>(t - before));
  }
  return out;
}

}  // namespace pbpr
