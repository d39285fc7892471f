#include <pbpr/error.h>
#include <pbpr/point_cloud.h>
#include <pbpr/world_points.h>

#include "io/float_positions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace pbpr {

void Bounds::extend(const glm::vec3& p) {
  if (empty) {
    min = max = p;
    empty = false;
  } else {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
}

glm::dvec3 chooseOrigin(const glm::dvec3& lo, const glm::dvec3& hi) {
  // Keep the data's own frame unless its coordinates are large next to its
  // extent (geo-referenced scans): then floats relative to the centre.
  const glm::dvec3 centre = 0.5 * lo + 0.5 * hi;  // lo + hi may overflow near 1.8e308
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-30});
  const double magnitude = std::max({std::abs(centre.x), std::abs(centre.y), std::abs(centre.z)});
  // A cloud tiny next to its distance from 0 is centred too (at any
  // magnitude): float positions far from 0 would not tell its points apart.
  const bool far = magnitude > 10.0 * extent && magnitude > 1000.0;
  return far || magnitude > 1000.0 * extent ? centre : glm::dvec3(0.0);
}

PositionOverflowError::PositionOverflowError(const std::string& who, std::size_t index,
                                             const glm::dvec3& local)
    : Error(io::overflowMessage(who, index, local)), index(index), local(local) {}

PointCloud cloudFromWorld(const std::vector<glm::dvec3>& world, const std::string& name) {
  PointCloud cloud;
  cloud.name = name;
  glm::dvec3 lo(0.0), hi(0.0);
  for (std::size_t i = 0; i < world.size(); ++i) {
    lo = i == 0 ? world[i] : glm::min(lo, world[i]);
    hi = i == 0 ? world[i] : glm::max(hi, world[i]);
  }
  cloud.origin = chooseOrigin(lo, hi);
  cloud.positions.reserve(world.size());
  for (std::size_t i = 0; i < world.size(); ++i)
    cloud.positions.push_back(io::floatPosition(world[i] - cloud.origin, name, i));
  return cloud;
}

float Bounds::radius() const {
  return empty ? 0.0f : 0.5f * glm::length(max - min);
}

Bounds PointCloud::bounds() const {
  Bounds b;
  for (const glm::vec3& p : positions) b.extend(p);
  return b;
}

BoundingSphere PointCloud::boundingSphere() const {
  const Bounds b = bounds();
  BoundingSphere s;
  if (b.empty) return s;
  s.centre = b.centre();
  float r2 = 0.0f;
  for (const glm::vec3& p : positions) {
    const glm::vec3 d = p - s.centre;
    r2 = std::max(r2, glm::dot(d, d));
  }
  s.radius = std::sqrt(r2);
  return s;
}

namespace {
// Appends `b` (of n1 points) to `a` (of n0): defaults where one side has none.
template <typename T>
void appendIn(std::vector<T>& a, const std::vector<T>& b, std::size_t n0, std::size_t n1, T none) {
  if (a.empty() && b.empty()) return;
  a.resize(n0, none);
  if (b.empty()) {
    a.resize(n0 + n1, none);
  } else {
    a.insert(a.end(), b.begin(), b.end());
  }
}

template <typename T>
void keepIn(std::vector<T>& v, const std::vector<std::size_t>& indices) {
  if (v.empty()) return;
  std::vector<T> out;
  out.reserve(indices.size());
  for (std::size_t i : indices) out.push_back(v[i]);
  v.swap(out);
}
}  // namespace

void PointCloud::keep(const std::vector<std::size_t>& indices) {
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] >= positions.size() || (k > 0 && indices[k] <= indices[k - 1])) {
      throw Error((name.empty() ? std::string("point cloud") : name) +
                  ": keep() needs ascending indices of existing points");
    }
  }
  keepIn(positions, indices);
  keepIn(colors, indices);
  keepIn(intensities, indices);
  keepIn(normals, indices);
  keepIn(classifications, indices);
  keepIn(returnNumbers, indices);
  keepIn(gpsTimes, indices);
  keepIn(opacities, indices);
  keepIn(splatScales, indices);
  keepIn(splatRotations, indices);
  keepIn(scanIds, indices);
  keepIn(gridRows, indices);
  keepIn(gridCols, indices);
  for (ScanInfo& s : scans) s.points = 0;
  if (!scans.empty()) {
    if (scanIds.empty()) {
      scans[0].points = positions.size();
    } else {
      for (std::uint16_t id : scanIds) ++scans[id].points;
    }
  }
}

void PointCloud::append(const PointCloud& other) {
  if (other.empty() && other.scans.empty()) return;
  if (empty() && scans.empty()) {
    const std::string keepName = name;
    *this = other;
    if (!keepName.empty()) name = keepName + " + " + other.name;
    if (scans.empty()) scans.push_back({other.name, other.size(), 0, 0, other.samplingInterval});
    return;
  }
  const std::size_t n0 = size();
  const std::size_t n1 = other.size();
  if (scans.empty()) scans.push_back({name, n0, 0, 0, samplingInterval});
  const std::size_t scanOffset = scans.size();
  if (scanOffset + std::max<std::size_t>(other.scanCount(), 1) > 65535) {
    throw Error("too many scans to merge (at most 65535)");
  }

  const glm::dvec3 shift = other.origin - origin;
  // Grown geometrically, as push_back would: an exact reserve per append
  // would make merging a .conf of many scans quadratic in their count.
  if (positions.capacity() < n0 + n1)
    positions.reserve(std::max(n0 + n1, 2 * positions.capacity()));
  for (std::size_t i = 0; i < n1; ++i) {
    const glm::dvec3 local = glm::dvec3(other.positions[i]) + shift;
    positions.push_back(
        io::floatPosition(local, (name.empty() ? "" : name + " + ") + other.name, n0 + i));
  }

  appendIn(colors, other.colors, n0, n1, glm::u8vec3(0));
  appendIn(intensities, other.intensities, n0, n1, 0.0f);
  appendIn(normals, other.normals, n0, n1, glm::vec3(0.0f));
  appendIn(classifications, other.classifications, n0, n1, std::uint8_t(0));
  appendIn(returnNumbers, other.returnNumbers, n0, n1, std::uint8_t(0));
  appendIn(gpsTimes, other.gpsTimes, n0, n1, 0.0);
  appendIn(opacities, other.opacities, n0, n1, 1.0f);
  appendIn(splatScales, other.splatScales, n0, n1, glm::vec3(0.0f));
  appendIn(splatRotations, other.splatRotations, n0, n1, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  appendIn(gridRows, other.gridRows, n0, n1, std::int32_t(-1));
  appendIn(gridCols, other.gridCols, n0, n1, std::int32_t(-1));
  scanIds.resize(n0, 0);
  for (std::size_t i = 0; i < n1; ++i) {
    const std::size_t id = other.scanIds.empty() ? 0 : other.scanIds[i];
    scanIds.push_back(static_cast<std::uint16_t>(scanOffset + id));
  }
  if (other.scans.empty()) {
    scans.push_back({other.name, n1, 0, 0, other.samplingInterval});
  } else {
    scans.insert(scans.end(), other.scans.begin(), other.scans.end());
  }
  name = name.empty() ? other.name : name + " + " + other.name;
  samplingInterval = 0.0;  // unknown for the merged set: recompute
}

namespace {

// Cameras are placed in double world coordinates: far from 0 those are too
// coarse for an eye near the cloud (a frame's eye sits a few radii from its
// target and would round onto it, or jitter by whole radii). Refused when the
// spacing of doubles at the origin exceeds a thousandth of the cloud's
// half-diagonal (a single point, or points at one place: a unit radius, as
// Camera::framing frames it); `bounds` are the positions' (checkPositions
// finds them in its pass).
void checkOriginResolution(const PointCloud& cloud, const Bounds& bounds, const std::string& who) {
  const double far =
      std::max({std::abs(cloud.origin.x), std::abs(cloud.origin.y), std::abs(cloud.origin.z)});
  if (far < 1e6 || bounds.empty) return;  // doubles resolve 1e-10 there
  const double half = 0.5 * glm::length(glm::dvec3(bounds.max) - glm::dvec3(bounds.min));
  const double radius = half > 0.0 ? half : 1.0;
  const double spacing = std::nextafter(far, std::numeric_limits<double>::infinity()) - far;
  if (spacing <= 1e-3 * radius) return;
  std::ostringstream m;
  m.precision(6);
  m << who << ": the cloud lies at (" << cloud.origin.x << ", " << cloud.origin.y << ", "
    << cloud.origin.z << "), where double-precision coordinates are " << spacing
    << " apart, too coarse for a camera near a cloud " << 2.0 * half
    << " across (move it nearer 0, e.g. subtract its centre)";
  throw Error(m.str());
}

}  // namespace

void PointCloud::validate() const {
  const std::string who = name.empty() ? std::string("point cloud") : name;
  auto sameLength = [&](std::size_t n, const char* what) {
    if (n != 0 && n != positions.size()) {
      throw Error(who + ": " + std::to_string(n) + " " + what + " for " +
                  std::to_string(positions.size()) + " points");
    }
  };
  sameLength(colors.size(), "colours");
  sameLength(intensities.size(), "intensities");
  sameLength(normals.size(), "normals");
  sameLength(classifications.size(), "classifications");
  sameLength(returnNumbers.size(), "return numbers");
  sameLength(gpsTimes.size(), "GPS times");
  sameLength(opacities.size(), "opacities");
  sameLength(splatScales.size(), "splat scales");
  sameLength(splatRotations.size(), "splat rotations");
  if (splatScales.size() != splatRotations.size())
    throw Error(who + ": splat scales and rotations disagree");
  sameLength(scanIds.size(), "scan ids");
  sameLength(gridRows.size(), "grid rows");
  sameLength(gridCols.size(), "grid columns");
  if (gridRows.size() != gridCols.size()) throw Error(who + ": grid rows and columns disagree");
  if (!scanIds.empty()) {
    for (std::uint16_t id : scanIds) {
      if (id >= std::max<std::size_t>(scans.size(), 1)) {
        throw Error(who + ": scan id " + std::to_string(id) + " has no scan");
      }
    }
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.z)) {
    throw Error(who + ": origin is not finite");
  }
  checkOriginResolution(*this, io::checkPositions(*this, 0, who), who);
}

}  // namespace pbpr
