// The dense part of a cloud and the default camera that fits it
// (framing.h).

#include "framing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace pbpr {

namespace {

float medianOf(std::vector<float>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// A cell of the grid: three 21-bit coordinates, packed. Coordinates beyond
// 2^20 cells from the grid's centre are clamped onto its border (points that
// far out are strays, or a share large enough to be kept).
using CellKey = std::uint64_t;
constexpr std::int64_t kCellReach = (std::int64_t(1) << 20) - 1;

std::int64_t cellCoordinate(float v, float centre, double cell) {
  const double c = std::floor((double(v) - double(centre)) / cell);
  return static_cast<std::int64_t>(std::clamp(c, -double(kCellReach), double(kCellReach)));
}

CellKey packCell(std::int64_t x, std::int64_t y, std::int64_t z) {
  auto field = [](std::int64_t v) { return static_cast<CellKey>(v + kCellReach + 1); };
  return field(x) << 42 | field(y) << 21 | field(z);
}

struct CellGrid {
  glm::vec3 centre{0.0f};
  double cell = 0.0;
  std::vector<CellKey> keys;          // ascending, unique
  std::vector<std::uint32_t> counts;  // sample points in each
  std::vector<std::uint8_t> kept;     // 1 for the dense part's cells

  std::int64_t coordinates(const glm::vec3& p, int axis) const {
    return cellCoordinate(p[axis], centre[axis], cell);
  }
  CellKey keyOf(const glm::vec3& p) const {
    return packCell(coordinates(p, 0), coordinates(p, 1), coordinates(p, 2));
  }
  // The index of the cell (x, y, z), or keys.size() where no sample point
  // lies in it (or it is off the grid).
  std::size_t find(std::int64_t x, std::int64_t y, std::int64_t z) const {
    if (std::max({std::abs(x), std::abs(y), std::abs(z)}) > kCellReach) return keys.size();
    const CellKey key = packCell(x, y, z);
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    return it != keys.end() && *it == key ? std::size_t(it - keys.begin()) : keys.size();
  }
};

CellGrid gridOf(const std::vector<glm::vec3>& sample, const glm::vec3& centre, double cell) {
  CellGrid g;
  g.centre = centre;
  g.cell = cell;
  std::vector<CellKey> keys(sample.size());
  for (std::size_t i = 0; i < sample.size(); ++i) keys[i] = g.keyOf(sample[i]);
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    g.keys.push_back(keys[i]);
    g.counts.push_back(static_cast<std::uint32_t>(j - i));
    i = j;
  }
  return g;
}

// The count of the cell the median sample point lies in.
std::uint32_t typicalCount(const CellGrid& g, std::size_t samplePoints) {
  std::vector<std::uint32_t> counts = g.counts;
  std::sort(counts.begin(), counts.end());
  std::size_t seen = 0;
  for (const std::uint32_t c : counts) {
    seen += c;
    if (2 * seen >= samplePoints) return c;
  }
  return counts.empty() ? 0 : counts.back();
}

// The finest grid whose typical cell holds kFramingPointsPerCell sample
// points (the coarsest tried when none does). Cells from a quarter of the
// distance down to about 1/10^4 of it, each step 1/sqrt(2) of the last: a
// surface's typical count halves at each step, which places the first
// guess; the steps from there find the finest dense level.
CellGrid finestDenseGrid(const std::vector<glm::vec3>& sample, const glm::vec3& centre,
                         double quantileDistance) {
  constexpr int kLevels = 24;
  const auto dense = [&](const CellGrid& g) {
    return typicalCount(g, sample.size()) >= std::uint32_t(kFramingPointsPerCell);
  };
  const auto gridAt = [&](int level) {
    return gridOf(sample, centre, 0.25 * quantileDistance * std::pow(std::sqrt(0.5), level));
  };
  CellGrid coarsest = gridAt(0);
  if (!dense(coarsest)) return coarsest;
  const double ratio = double(typicalCount(coarsest, sample.size())) / kFramingPointsPerCell;
  int level = std::clamp(static_cast<int>(std::floor(std::log2(ratio))), 0, kLevels - 1);
  CellGrid g = level == 0 ? coarsest : gridAt(level);
  if (dense(g)) {
    for (; level + 1 < kLevels; ++level) {
      CellGrid finer = gridAt(level + 1);
      if (!dense(finer)) break;
      g = std::move(finer);
    }
    return g;
  }
  while (--level > 0) {
    g = gridAt(level);
    if (dense(g)) return g;
  }
  return coarsest;
}

std::size_t rootOf(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Marks grid.kept: the cells of every part but the smallest, which together
// hold at most kFramingStrayShare of the sample. Returns the sample points
// left out.
std::size_t keepDenseParts(CellGrid& g, std::size_t samplePoints) {
  const std::size_t n = g.keys.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  const CellKey field = (CellKey(1) << 21) - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t x = std::int64_t(g.keys[i] >> 42) - kCellReach - 1;
    const std::int64_t y = std::int64_t((g.keys[i] >> 21) & field) - kCellReach - 1;
    const std::int64_t z = std::int64_t(g.keys[i] & field) - kCellReach - 1;
    // The 13 neighbours after this cell in the keys' order: each pair once.
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = dx == 0 ? 0 : -1; dy <= 1; ++dy)
        for (int dz = (dx == 0 && dy == 0) ? 1 : -1; dz <= 1; ++dz) {
          const std::size_t j = g.find(x + dx, y + dy, z + dz);
          if (j < n) parent[rootOf(parent, i)] = rootOf(parent, j);
        }
  }
  std::vector<std::size_t> partPoints(n, 0);
  for (std::size_t i = 0; i < n; ++i) partPoints[rootOf(parent, i)] += g.counts[i];
  std::vector<std::size_t> parts;
  for (std::size_t i = 0; i < n; ++i)
    if (parent[i] == i) parts.push_back(i);
  std::sort(parts.begin(), parts.end(), [&](std::size_t a, std::size_t b) {
    return partPoints[a] != partPoints[b] ? partPoints[a] < partPoints[b] : a < b;
  });
  std::vector<std::uint8_t> partKept(n, 1);
  const auto allowed = static_cast<std::size_t>(kFramingStrayShare * double(samplePoints));
  std::size_t left = 0;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    if (left + partPoints[parts[k]] > allowed) break;
    left += partPoints[parts[k]];
    partKept[parts[k]] = 0;
  }
  g.kept.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) g.kept[i] = partKept[rootOf(parent, i)];
  return left;
}

// The cells of the dense part and their neighbours, as bits over their
// bounds in cells (empty when those would take more than 16 MiB): a point of
// the dense part lies in one of them.
struct DenseCells {
  std::int64_t low[3] = {0, 0, 0};
  std::int64_t size[3] = {0, 0, 0};
  std::vector<bool> bits;

  explicit DenseCells(const CellGrid& g) {
    const CellKey field = (CellKey(1) << 21) - 1;
    std::int64_t high[3] = {-kCellReach, -kCellReach, -kCellReach};
    for (int a = 0; a < 3; ++a) low[a] = kCellReach;
    std::vector<std::array<std::int64_t, 3>> kept;
    for (std::size_t i = 0; i < g.keys.size(); ++i) {
      if (!g.kept[i]) continue;
      kept.push_back({std::int64_t(g.keys[i] >> 42) - kCellReach - 1,
                      std::int64_t((g.keys[i] >> 21) & field) - kCellReach - 1,
                      std::int64_t(g.keys[i] & field) - kCellReach - 1});
      for (int a = 0; a < 3; ++a) {
        low[a] = std::min(low[a], kept.back()[a] - 1);
        high[a] = std::max(high[a], kept.back()[a] + 1);
      }
    }
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= double(size[a] = high[a] - low[a] + 1);
    if (kept.empty() || cells > double(std::int64_t(1) << 27)) return;
    bits.assign(static_cast<std::size_t>(cells), false);
    for (const auto& c : kept)
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) bits[index(c[0] + dx, c[1] + dy, c[2] + dz)] = true;
  }
  std::size_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>(((x - low[0]) * size[1] + (y - low[1])) * size[2] +
                                    (z - low[2]));
  }
  bool holds(std::int64_t x, std::int64_t y, std::int64_t z) const {
    if (x < low[0] || y < low[1] || z < low[2] || x >= low[0] + size[0] || y >= low[1] + size[1] ||
        z >= low[2] + size[2])
      return false;
    return bits[index(x, y, z)];
  }
};

// A point of the dense part: its cell, or one next to it, is kept.
bool inDensePart(const CellGrid& g, const DenseCells& cells, const glm::vec3& p) {
  const std::int64_t x = g.coordinates(p, 0), y = g.coordinates(p, 1), z = g.coordinates(p, 2);
  if (!cells.bits.empty()) return cells.holds(x, y, z);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const std::size_t j = g.find(x + dx, y + dy, z + dz);
        if (j < g.keys.size() && g.kept[j]) return true;
      }
  return false;
}

// About `most` of the points, chosen by a hash of their coordinates' bits:
// the same set of points in whatever order a cloud holds them, so that a
// cloud as loaded and the level of detail's reordered copy of it (the
// renderer's) are framed alike. Every point when there are no more.
std::vector<glm::vec3> hashSampled(const std::vector<glm::vec3>& points, std::size_t most) {
  if (points.size() <= most) return points;
  const double share = double(most) / double(points.size());
  const auto threshold = static_cast<std::uint64_t>(share * 0x1p64);
  std::vector<glm::vec3> out;
  out.reserve(most + most / 8);
  for (const glm::vec3& p : points) {
    std::array<std::uint32_t, 3> bits;
    std::memcpy(bits.data(), &p, sizeof(bits));
    std::uint64_t h = (std::uint64_t(bits[0]) << 32 | bits[1]) ^ (std::uint64_t(bits[2]) << 16);
    // splitmix64's finaliser: every input bit reaches every output bit.
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    h ^= h >> 31;
    if (h < threshold) out.push_back(p);
  }
  return out;
}

// The sphere around the bounds' centre of the points `dense` accepts,
// through the farthest of them (as the bounding sphere is built).
template <typename Dense>
BoundingSphere sphereOf(const std::vector<glm::vec3>& positions, const Dense& dense) {
  Bounds b;
  std::vector<std::uint8_t> in(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    in[i] = dense(positions[i]) ? 1 : 0;
    if (in[i]) b.extend(positions[i]);
  }
  BoundingSphere s;
  if (b.empty) return s;
  s.centre = b.centre();
  float r2 = 0.0f;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!in[i]) continue;
    const glm::vec3 e = positions[i] - s.centre;
    r2 = std::max(r2, glm::dot(e, e));
  }
  s.radius = std::sqrt(r2);
  return s;
}

}  // namespace

DensePart densePart(const std::vector<glm::vec3>& positions, const BoundingSphere& all) {
  DensePart part{all, hashSampled(positions, kFramingOutlinePoints), 0};
  // Fewer points than a share of kFramingStrayShare can leave out.
  if (double(positions.size()) * kFramingStrayShare < 1.0) return part;
  // Every point of a small cloud, a hashed share of a large one: the same
  // points in any order of the cloud.
  const std::vector<glm::vec3> sample = hashSampled(positions, kFramingSamplePoints);
  // A cloud of a few positions, each repeated (a hash keeps a position with
  // all its copies or none), can leave no sample: framed by its sphere.
  if (sample.empty()) return part;
  // A centre and a size that strays cannot drag: the per-axis median, and
  // the 99th percentile of the distances to it.
  glm::vec3 centre;
  std::vector<float> values(sample.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < sample.size(); ++i) values[i] = sample[i][axis];
    centre[axis] = medianOf(values);
  }
  for (std::size_t i = 0; i < sample.size(); ++i) values[i] = glm::length(sample[i] - centre);
  const auto q = values.begin() + static_cast<std::ptrdiff_t>(0.99 * double(values.size() - 1));
  std::nth_element(values.begin(), q, values.end());
  if (!(*q > 0.0f)) return part;

  CellGrid grid = finestDenseGrid(sample, centre, *q);
  part.straysInSample = keepDenseParts(grid, sample.size());
  if (part.straysInSample == 0) return part;
  std::vector<glm::vec3> kept;
  for (const glm::vec3& p : sample) {
    const std::size_t cell =
        grid.find(grid.coordinates(p, 0), grid.coordinates(p, 1), grid.coordinates(p, 2));
    if (grid.kept[cell]) kept.push_back(p);
  }
  part.outline = hashSampled(kept, kFramingOutlinePoints);
  // The sphere from every point (the sample decides the cells), so points
  // the sample passed over, next to the kept cells, count.
  const DenseCells cells(grid);
  part.sphere =
      sphereOf(positions, [&](const glm::vec3& p) { return inDensePart(grid, cells, p); });
  return part;
}

BoundingSphere framingSphere(const std::vector<glm::vec3>& positions, const BoundingSphere& all) {
  return densePart(positions, all).sphere;
}

BoundingSphere PointCloud::framingSphere() const {
  return pbpr::densePart(positions, boundingSphere()).sphere;
}

namespace {

// The eye's offset along one image axis (`lateral`: the points' coordinates
// on it) that centres the points' projection at eye depth `depth[i] + back`:
// the furthest projection either side equal (bisection; the difference
// falls as the offset grows).
double centringOffset(const std::vector<double>& lateral, const std::vector<double>& depth,
                      double back) {
  double lo = *std::min_element(lateral.begin(), lateral.end());
  double hi = *std::max_element(lateral.begin(), lateral.end());
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    double above = -1e300, below = -1e300;
    for (std::size_t i = 0; i < lateral.size(); ++i) {
      const double w = std::max(depth[i] + back, 1e-300);
      above = std::max(above, (lateral[i] - mid) / w);
      below = std::max(below, (mid - lateral[i]) / w);
    }
    (above > below ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

Camera fitDensePart(const std::vector<glm::vec3>& outline, const BoundingSphere& sphere,
                    const glm::dvec3& origin, float aspect, float fovYDegrees,
                    const glm::vec3& direction, const glm::vec3& up) {
  const glm::dvec3 centre = origin + glm::dvec3(sphere.centre);
  const Camera bySphere =
      Camera::framing(centre, sphere.radius, aspect, fovYDegrees, direction, up);
  if (outline.size() < 2) return bySphere;
  // The image's axes (right, up) and the view axis, as Camera::view has them.
  const glm::dvec3 f = glm::normalize(glm::dvec3(direction));
  const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(up)));
  const glm::dvec3 u = glm::cross(r, f);
  const double tanY = std::tan(glm::radians(double(fovYDegrees)) * 0.5);
  const double k[2] = {kFramingFill * tanY * double(aspect), kFramingFill * tanY};
  // The points relative to the sphere's centre: lateral (x, y) and depth.
  std::vector<double> lateral[2], depth(outline.size());
  // The eye at (a, b) laterally and `back` behind the centre keeps point i
  // inside the frustum narrowed to kFramingFill on axis j when
  // |lateral - a| <= k_j (depth + back): linear in the eye, so the nearest
  // eye that holds every point on axis j is back_j = (P - Q) / 2 k_j,
  // a_j = (P + Q) / 2, with P = max(lateral - k depth), Q = min(lateral + k depth).
  double back[2], offset[2];
  for (int j = 0; j < 2; ++j) {
    const glm::dvec3 axis = j == 0 ? r : u;
    lateral[j].resize(outline.size());
    double p = -1e300, q = 1e300;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const glm::dvec3 d = glm::dvec3(outline[i]) - glm::dvec3(sphere.centre);
      lateral[j][i] = glm::dot(d, axis);
      depth[i] = glm::dot(d, f);
      p = std::max(p, lateral[j][i] - k[j] * depth[i]);
      q = std::min(q, lateral[j][i] + k[j] * depth[i]);
    }
    back[j] = (p - q) / (2.0 * k[j]);
    offset[j] = 0.5 * (p + q);
  }
  // The axis that needs the farther eye fills kFramingFill; the other is
  // centred at that distance.
  const int fills = back[0] >= back[1] ? 0 : 1;
  double distance = back[fills];
  if (!(distance > 1e-6 * std::max(double(sphere.radius), 1e-30))) return bySphere;
  // A line or a plane seen edge-on projects to almost nothing from any
  // distance: the eye stays kFramingNearestEye radii behind the centre.
  if (distance < kFramingNearestEye * double(sphere.radius)) {
    distance = kFramingNearestEye * double(sphere.radius);
    offset[fills] = centringOffset(lateral[fills], depth, distance);
  }
  offset[1 - fills] = centringOffset(lateral[1 - fills], depth, distance);
  Camera c = bySphere;
  c.target = centre + offset[0] * r + offset[1] * u;
  c.eye = c.target - distance * f;
  c.nearPlane = c.farPlane = 0.0f;
  return c.withClipPlanesFor(centre, sphere.radius);
}

}  // namespace pbpr
