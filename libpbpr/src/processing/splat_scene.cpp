// Gaussian splat scenes (pbpr/splats.h): the Gaussians that are painted
// and the up axis found from their surfaces.

#include <pbpr/error.h>
#include <pbpr/splats.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <unordered_set>

#include "choices.h"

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

// Whether a grid of occupied cells has one within `reach` cells of `c`.
bool anyNear(const std::unordered_set<std::uint64_t>& cells, const glm::ivec3& c, int reach) {
  for (int z = -reach; z <= reach; ++z)
    for (int y = -reach; y <= reach; ++y)
      for (int x = -reach; x <= reach; ++x)
        if (cells.count(cellKey(c + glm::ivec3(x, y, z))) != 0) return true;
  return false;
}

// Marks the floaters among `painted` (kept[i] true), pbpr/splats.h's rule:
// large, with no painted ordinary Gaussian within kFloaterReach of their
// size. The ordinary ones are hashed into cells of the smallest reach a
// floater can have, so a floater looks at a few cells around its own.
std::size_t dropFloaters(const PointCloud& cloud, std::vector<char>& kept) {
  std::vector<float> sizes;
  sizes.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (kept[i]) sizes.push_back(largest(cloud.splatScales[i]));
  const float big = kFloaterSize * medianOf(sizes);
  if (!(big > 0.0f) || !std::isfinite(big)) return 0;
  const float cell = kFloaterReach * big;
  std::unordered_set<std::uint64_t> ordinary;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!kept[i]) continue;
    if (largest(cloud.splatScales[i]) >= big)
      candidates.push_back(i);
    else
      ordinary.insert(cellKey(cellOf(cloud.positions[i], cell)));
  }
  std::size_t dropped = 0;
  for (std::size_t i : candidates) {
    // Cells within the floater's reach (a few: its size over the cell's),
    // capped so that a huge one costs no more than a 33^3 block.
    const float reach = kFloaterReach * largest(cloud.splatScales[i]);
    const int rings = static_cast<int>(std::min(16.0f, std::ceil(reach / cell)));
    if (!anyNear(ordinary, cellOf(cloud.positions[i], cell), rings)) {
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

}  // namespace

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
