// Gaussian splat scenes (pbpr/splats.h): the Gaussians that are painted
// and the up axis found from their surfaces.

#include <pbpr/error.h>
#include <pbpr/splats.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <unordered_map>
#include <utility>

#include "choices.h"
#include "splat_points.h"

namespace pbpr {

namespace {

constexpr std::pair<const char*, UpAxis> kUpAxes[] = {
    {"auto", UpAxis::Auto}, {"+x", UpAxis::PosX}, {"-x", UpAxis::NegX}, {"+y", UpAxis::PosY},
    {"-y", UpAxis::NegY},   {"+z", UpAxis::PosZ}, {"-z", UpAxis::NegZ}};

float largest(const glm::vec3& s) {
  return std::max(s.x, std::max(s.y, s.z));
}

float medianOf(std::vector<float> v) {
  if (v.empty()) return 0.0f;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Cells of a uniform grid, packed 21 bits an axis.
std::uint64_t cellKey(const glm::ivec3& c) {
  const auto part = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffffu; };
  return part(c.x) | (part(c.y) << 21) | (part(c.z) << 42);
}

glm::ivec3 cellOf(const glm::vec3& p, float cell) {
  const glm::vec3 c = glm::floor(p / cell);
  return glm::ivec3(glm::clamp(c, glm::vec3(-(1 << 20) + 1), glm::vec3((1 << 20) - 2)));
}

// The ordinary Gaussians by cell of a uniform grid: their indices sorted by
// cell, and where each cell's run starts and ends.
struct CellIndex {
  float cell = 1.0f;
  std::vector<std::size_t> points;
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> runs;
};

CellIndex indexCells(const PointCloud& cloud, const std::vector<std::size_t>& ids, float cell) {
  CellIndex index;
  index.cell = cell;
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
  keyed.reserve(ids.size());
  for (std::size_t i : ids) keyed.emplace_back(cellKey(cellOf(cloud.positions[i], cell)), i);
  std::sort(keyed.begin(), keyed.end());
  index.points.reserve(keyed.size());
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) index.runs[keyed[k].first] = {k, k};
    index.runs[keyed[k].first].second = k + 1;
    index.points.push_back(keyed[k].second);
  }
  return index;
}

// Whether an indexed Gaussian lies within `reach` of `p` (the cells
// around p's, at most 16 rings of them: a reach beyond is as good as far).
bool anyWithin(const PointCloud& cloud, const CellIndex& index, const glm::vec3& p, float reach) {
  const int rings = static_cast<int>(std::min(16.0f, std::ceil(reach / index.cell)));
  const glm::ivec3 c = cellOf(p, index.cell);
  const float reach2 = reach * reach;
  for (int z = -rings; z <= rings; ++z)
    for (int y = -rings; y <= rings; ++y)
      for (int x = -rings; x <= rings; ++x) {
        const auto run = index.runs.find(cellKey(c + glm::ivec3(x, y, z)));
        if (run == index.runs.end()) continue;
        for (std::size_t k = run->second.first; k < run->second.second; ++k) {
          const glm::vec3 d = cloud.positions[index.points[k]] - p;
          if (glm::dot(d, d) <= reach2) return true;
        }
      }
  return false;
}

// Marks the floaters among the painted Gaussians (kept[i] true), by
// pbpr/splats.h's rule: large, with no painted ordinary Gaussian within
// kFloaterReach of their largest standard deviation. The ordinary ones
// are indexed in cells of the smallest reach a floater can have.
std::size_t dropFloaters(const PointCloud& cloud, std::vector<char>& kept) {
  std::vector<float> sizes;
  sizes.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (kept[i]) sizes.push_back(largest(cloud.splatScales[i]));
  const float big = kFloaterSize * medianOf(sizes);
  if (!(big > 0.0f) || !std::isfinite(big)) return 0;
  std::vector<std::size_t> ordinary, candidates;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!kept[i]) continue;
    (largest(cloud.splatScales[i]) >= big ? candidates : ordinary).push_back(i);
  }
  if (candidates.empty()) return 0;
  const CellIndex index = indexCells(cloud, ordinary, kFloaterReach * big);
  std::size_t dropped = 0;
  for (std::size_t i : candidates) {
    const float reach = kFloaterReach * largest(cloud.splatScales[i]);
    if (!anyWithin(cloud, index, cloud.positions[i], reach)) {
      kept[i] = 0;
      ++dropped;
    }
  }
  return dropped;
}

// The Gaussian's shortest axis: the rotation's column of its least scale.
glm::vec3 shortestAxis(const glm::quat& q, const glm::vec3& s) {
  const glm::mat3 r = glm::mat3_cast(q);
  const int k = s.x <= s.y && s.x <= s.z ? 0 : (s.y <= s.z ? 1 : 2);
  return r[k];
}

// The sign a splat scene's up axis `axis` takes from its floor: +1 when
// more of the surface that faces along the axis lies in its lower quarter
// (from the 2nd to the 98th percentile of the axis) than in its upper, -1
// the other way, 0 when neither is clearly ahead.
int floorSide(const PointCloud& cloud, int axis, const std::vector<float>& facing) {
  std::vector<float> along;
  along.reserve(cloud.size() / 7 + 1);
  for (std::size_t i = 0; i < cloud.size(); i += 7) along.push_back(cloud.positions[i][axis]);
  std::sort(along.begin(), along.end());
  const float lo = along[along.size() * 2 / 100], hi = along[along.size() * 98 / 100];
  const float quarter = 0.25f * (hi - lo);
  double lower = 0.0, upper = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float t = cloud.positions[i][axis];
    if (t >= lo && t <= lo + quarter) lower += facing[i];
    if (t <= hi && t >= hi - quarter) upper += facing[i];
  }
  constexpr double kClearly = 1.5;
  if (lower > kClearly * upper) return 1;
  if (upper > kClearly * lower) return -1;
  return 0;
}

// Appends to `v` (when it holds one value a point) a copy of v[i] for each i
// of `from`.
template <typename T>
void appendCopies(std::vector<T>& v, const std::vector<std::size_t>& from, std::size_t n) {
  if (v.size() != n) return;
  v.reserve(n + from.size());
  for (std::size_t i : from) v.push_back(v[i]);
}

// The two longer axes of a Gaussian, each times its standard deviation.
void longerAxes(const glm::quat& q, const glm::vec3& s, glm::vec3& a, glm::vec3& b) {
  const glm::mat3 r = glm::mat3_cast(q);
  const int k = s.x <= s.y && s.x <= s.z ? 0 : (s.y <= s.z ? 1 : 2);
  a = r[(k + 1) % 3] * s[(k + 1) % 3];
  b = r[(k + 2) % 3] * s[(k + 2) % 3];
}

float footprint(const glm::vec3& s) {
  return s.x * s.y * s.z / std::max(std::min(s.x, std::min(s.y, s.z)), 1e-30f);
}

}  // namespace

std::size_t spreadLargeSplats(PointCloud& cloud) {
  const std::size_t n = cloud.size();
  if (!cloud.hasSplats() || n == 0) return 0;
  std::vector<float> footprints(n);
  for (std::size_t i = 0; i < n; ++i) footprints[i] = footprint(cloud.splatScales[i]);
  const float typical = medianOf(footprints);
  if (!(typical > 0.0f) || !std::isfinite(typical)) return 0;
  // The added points, each a copy of its Gaussian, on a sunflower spiral
  // (Vogel's: even over the disc, no two alike) over the 1-sigma ellipse.
  constexpr float kGoldenAngle = 2.39996323f;
  std::vector<std::size_t> from;
  std::vector<glm::vec3> added;
  for (std::size_t i = 0; i < n; ++i) {
    const float ratio = std::min(footprints[i] / typical, float(kMaxPointsPerSplat));
    const std::size_t m = static_cast<std::size_t>(std::lround(ratio));
    if (m < 2) continue;
    glm::vec3 a, b;
    longerAxes(cloud.splatRotations[i], cloud.splatScales[i], a, b);
    for (std::size_t j = 1; j < m; ++j) {
      const float r = std::sqrt((static_cast<float>(j) + 0.5f) / static_cast<float>(m));
      const float t = kGoldenAngle * static_cast<float>(j);
      added.push_back(cloud.positions[i] + r * (std::cos(t) * a + std::sin(t) * b));
      from.push_back(i);
    }
  }
  if (from.empty()) return 0;
  cloud.positions.insert(cloud.positions.end(), added.begin(), added.end());
  appendCopies(cloud.colors, from, n);
  appendCopies(cloud.intensities, from, n);
  appendCopies(cloud.normals, from, n);
  appendCopies(cloud.classifications, from, n);
  appendCopies(cloud.returnNumbers, from, n);
  appendCopies(cloud.gpsTimes, from, n);
  appendCopies(cloud.opacities, from, n);
  appendCopies(cloud.splatScales, from, n);
  appendCopies(cloud.splatRotations, from, n);
  appendCopies(cloud.scanIds, from, n);
  appendCopies(cloud.gridRows, from, n);
  appendCopies(cloud.gridCols, from, n);
  if (!cloud.scans.empty()) {
    if (cloud.scanIds.empty())
      cloud.scans[0].points = cloud.size();
    else
      for (std::size_t i : from) ++cloud.scans[cloud.scanIds[i]].points;
  }
  return from.size();
}

SplatSelection selectPaintedSplats(const PointCloud& cloud, float minOpacity) {
  SplatSelection s;
  std::vector<char> kept(cloud.size(), 1);
  if (cloud.hasOpacity()) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!(cloud.opacities[i] >= minOpacity)) {
        kept[i] = 0;
        ++s.faint;
      }
    }
  }
  if (cloud.hasSplats()) s.floaters = dropFloaters(cloud, kept);
  s.kept.reserve(cloud.size() - s.faint - s.floaters);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (kept[i]) s.kept.push_back(i);
  return s;
}

std::string_view toString(UpAxis a) {
  return detail::nameOf(a, kUpAxes);
}

UpAxis parseUpAxis(std::string_view s) {
  if (s == "x") return UpAxis::PosX;
  if (s == "y") return UpAxis::PosY;
  if (s == "z") return UpAxis::PosZ;
  return detail::parseChoice(s, "up axis", kUpAxes);
}

std::vector<std::string> upAxisNames() {
  return detail::namesOf(kUpAxes);
}

glm::vec3 upVector(UpAxis a) {
  switch (a) {
    case UpAxis::PosX: return {1.0f, 0.0f, 0.0f};
    case UpAxis::NegX: return {-1.0f, 0.0f, 0.0f};
    case UpAxis::NegY: return {0.0f, -1.0f, 0.0f};
    case UpAxis::PosZ: return {0.0f, 0.0f, 1.0f};
    case UpAxis::NegZ: return {0.0f, 0.0f, -1.0f};
    default: return {0.0f, 1.0f, 0.0f};
  }
}

glm::vec3 viewDirection(UpAxis a) {
  switch (a) {
    case UpAxis::PosX: return {0.0f, -1.0f, 0.0f};
    case UpAxis::NegX: return {0.0f, 1.0f, 0.0f};
    case UpAxis::NegY: return {0.0f, 0.0f, 1.0f};
    case UpAxis::PosZ: return {-1.0f, 0.0f, 0.0f};
    case UpAxis::NegZ: return {1.0f, 0.0f, 0.0f};
    default: return {0.0f, 0.0f, -1.0f};
  }
}

glm::vec3 turnedToUpAxis(UpAxis a, const glm::vec3& v) {
  if (a == UpAxis::Auto || a == UpAxis::PosY) return v;
  const glm::vec3 up = upVector(a), view = viewDirection(a);
  return v.x * glm::cross(view, up) + v.y * up - v.z * view;
}

UpAxis detectUpAxis(const PointCloud& cloud) {
  if (!cloud.hasSplats() || cloud.size() < 16) return UpAxis::PosY;
  // Surface area facing along each axis: the Gaussians whose shortest axis
  // is within 25 degrees of it, weighted by their two larger scales'
  // product and their opacity.
  constexpr float kFacing = 0.9f;
  std::vector<float> facing[3];
  double area[3] = {0.0, 0.0, 0.0};
  for (auto& f : facing) f.assign(cloud.size(), 0.0f);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const glm::vec3 s = cloud.splatScales[i];
    const glm::vec3 n = shortestAxis(cloud.splatRotations[i], s);
    const float w = (s.x * s.y * s.z / std::max(std::min(s.x, std::min(s.y, s.z)), 1e-30f)) *
                    (cloud.hasOpacity() ? cloud.opacities[i] : 1.0f);
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(n[k]) >= kFacing) || !std::isfinite(w)) continue;
      facing[k][i] = w;
      area[k] += w;
    }
  }
  const int axis = static_cast<int>(std::max_element(area, area + 3) - area);
  const double second = std::max(area[(axis + 1) % 3], area[(axis + 2) % 3]);
  constexpr double kClearlyAhead = 1.5;
  if (!(area[axis] > kClearlyAhead * second)) return UpAxis::NegY;
  const int side = floorSide(cloud, axis, facing[axis]);
  // Undecided sides: the conventions, captures' y down, z up where a
  // writer turned the scene (nerfstudio's exports), x as it is.
  static constexpr UpAxis kPositive[] = {UpAxis::PosX, UpAxis::PosY, UpAxis::PosZ};
  static constexpr UpAxis kNegative[] = {UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ};
  if (side > 0) return kPositive[axis];
  if (side < 0) return kNegative[axis];
  return axis == 1 ? UpAxis::NegY : kPositive[axis];
}

}  // namespace pbpr
