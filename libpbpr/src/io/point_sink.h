#pragma once
// Where the fast readers put points, one finite point at a time: straight
// into a PointCloud's float arrays (a file loaded on its own), or into a
// RawScan in double (a .conf's scan, transformed before its origin is
// chosen). Both take the same calls, so one decoding loop serves both.

#include <pbpr/point_cloud.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "io/float_positions.h"
#include "io/raw_scan.h"
#include "io/read_context.h"
#include "sys/block_file.h"

namespace pbpr::io {

template <typename T>
void reserve(std::vector<T>& v, std::uint64_t capacity) {
  v.reserve(static_cast<std::size_t>(capacity));
  sys::adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

struct SinkAttributes {
  bool color = false;
  bool intensity = false;
  bool normals = false;       ///< nx ny nz (PLY), normal_x ... (PCD)
  bool grid = false;          ///< rows and columns (organized PCD)
  bool lidar = false;         ///< classification and return number (LAS)
  bool returnNumber = false;  ///< a return number alone (E57's returnIndex)
  bool gpsTime = false;       ///< LAS
  bool splats = false;        ///< a Gaussian's opacity, scales and rotation (3DGS PLY, .splat)

  /// The bytes a point's LiDAR arrays, normals and Gaussian take
  /// (cloudBytes counts the rest).
  std::uint64_t extraBytes() const {
    return (lidar ? 2 : returnNumber ? 1 : 0) + (gpsTime ? 8 : 0) + (normals ? 12 : 0) +
           (splats ? sizeof(float) + sizeof(glm::vec3) + sizeof(glm::quat) : 0);
  }
};

/// Forgets the normals when every one is of zero length: a file that
/// writes zeros in its normal fields (3D Gaussian splat PLYs do) has none.
inline void dropZeroNormals(std::vector<glm::vec3>& normals) {
  const auto zero = [](const glm::vec3& n) { return glm::dot(n, n) == 0.0f; };
  if (std::all_of(normals.begin(), normals.end(), zero)) normals = {};
}

// The calls both sinks answer alike, on the arrays that PointCloud and
// RawScan name the same.
template <class Arrays>
class AttributeSink {
 public:
  explicit AttributeSink(Arrays& arrays) : arrays_(arrays) {}

  void addColor(const glm::u8vec3& c) { arrays_.colors.push_back(c); }
  void addIntensity(float v) { arrays_.intensities.push_back(v); }
  /// A file's normal; not finite: (0, 0, 0), which pass one's average skips.
  void addNormal(const glm::dvec3& n) {
    const bool finite = std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z);
    arrays_.normals.push_back(finite ? glm::vec3(n) : glm::vec3(0.0f));
  }
  void addLidar(std::uint8_t classification, std::uint8_t returnNumber) {
    arrays_.classifications.push_back(classification);
    arrays_.returnNumbers.push_back(returnNumber);
  }
  void addReturnNumber(std::uint8_t returnNumber) { arrays_.returnNumbers.push_back(returnNumber); }
  void addGpsTime(double t) { arrays_.gpsTimes.push_back(t); }
  /// A Gaussian: opacity in [0, 1], standard deviations along its axes,
  /// unit rotation (the readers convert the file's values).
  void addSplat(float opacity, const glm::vec3& scale, const glm::quat& rotation) {
    arrays_.opacities.push_back(opacity);
    arrays_.splatScales.push_back(scale);
    arrays_.splatRotations.push_back(rotation);
  }
  void dropZeroNormals() { io::dropZeroNormals(arrays_.normals); }
  /// Rewrites the colours added so far (LAS: 8-bit values turn out 16-bit).
  template <typename F>
  void mapColors(F f) {
    for (glm::u8vec3& c : arrays_.colors) c = f(c);
  }

 protected:
  // The positions, the grid cells (PointCloud and RawScan name them
  // differently) and the attributes `a` names.
  template <class Positions>
  void reserveArrays(std::uint64_t capacity, const SinkAttributes& a, Positions& positions,
                     std::vector<std::int32_t>& rows, std::vector<std::int32_t>& cols) {
    reserve(positions, capacity);
    if (a.grid) {
      reserve(rows, capacity);
      reserve(cols, capacity);
    }
    if (a.color) reserve(arrays_.colors, capacity);
    if (a.intensity) reserve(arrays_.intensities, capacity);
    if (a.normals) reserve(arrays_.normals, capacity);
    if (a.lidar) {
      reserve(arrays_.classifications, capacity);
      reserve(arrays_.returnNumbers, capacity);
    } else if (a.returnNumber) {
      reserve(arrays_.returnNumbers, capacity);
    }
    if (a.gpsTime) reserve(arrays_.gpsTimes, capacity);
    if (a.splats) {
      reserve(arrays_.opacities, capacity);
      reserve(arrays_.splatScales, capacity);
      reserve(arrays_.splatRotations, capacity);
    }
  }

  Arrays& arrays_;
};

class CloudSink : public AttributeSink<PointCloud> {
 public:
  explicit CloudSink(PointCloud& cloud) : AttributeSink(cloud), cloud_(cloud) {}

  /// Bytes this sink will hold for `points` (for the memory check).
  static std::uint64_t bytesFor(std::uint64_t points, const SinkAttributes& a) {
    return sys::cloudBytes(points, a.color, a.intensity, a.grid) + points * a.extraBytes();
  }

  /// `capacity` must be bounded by what the file can hold, never a bare
  /// header count.
  void begin(std::uint64_t capacity, const SinkAttributes& a) {
    cloud_ = PointCloud{};
    reserveArrays(capacity, a, cloud_.positions, cloud_.gridRows, cloud_.gridCols);
  }

  /// Where the first pass puts the origin (a LAS header's bounds say where
  /// the points are): when they turn out to be there, no second pass is
  /// needed even for coordinates computed in double. Default 0.
  void hintOrigin(const glm::dvec3& origin) { origin_ = origin; }

  void add(const glm::dvec3& p) {
    if (firstPass_) {
      lo_ = cloud_.positions.empty() ? p : glm::min(lo_, p);
      hi_ = cloud_.positions.empty() ? p : glm::max(hi_, p);
    }
    const glm::vec3 f(p - origin_);
    if (overflowed(f) && !overflow_) {
      overflow_ = true;
      overflowIndex_ = cloud_.positions.size();
      overflowAt_ = p - origin_;
    }
    cloud_.positions.push_back(f);
  }
  void addCell(std::int32_t row, std::int32_t col) {
    cloud_.gridRows.push_back(row);
    cloud_.gridCols.push_back(col);
  }
  void dropNonFinite() { ++dropped_; }

  /// Ends a pass. The first is read with origin 0; when the scan's bounds
  /// call for another origin, floats read from floats are re-expressed in
  /// place (exactly what PCL's path computes), while coordinates read from
  /// doubles need a second pass, as float(p) lost what float(p - origin)
  /// keeps. Returns true when that second pass must run.
  bool endPass(bool coordinatesAreFloats) {
    if (!firstPass_) return false;
    firstPass_ = false;
    if (cloud_.positions.empty()) return false;
    const glm::dvec3 origin = chooseOrigin(lo_, hi_);
    if (!worseOrigin(origin_, origin)) return false;
    const glm::dvec3 firstOrigin = origin_;
    origin_ = origin;
    if (!coordinatesAreFloats) {
      cloud_.positions.clear();  // keeps the capacity
      cloud_.colors.clear();
      cloud_.intensities.clear();
      cloud_.normals.clear();
      cloud_.gridRows.clear();
      cloud_.gridCols.clear();
      cloud_.classifications.clear();
      cloud_.returnNumbers.clear();
      cloud_.gpsTimes.clear();
      cloud_.opacities.clear();
      cloud_.splatScales.clear();
      cloud_.splatRotations.clear();
      dropped_ = 0;
      overflow_ = false;
      return true;
    }
    // Floats read from floats with origin 0 (no hint): exact in double.
    for (glm::vec3& p : cloud_.positions) p = glm::vec3(glm::dvec3(p) + firstOrigin - origin_);
    return false;
  }

  /// Throws pbpr::Error naming `source` when a point overflowed its float.
  void finish(const std::string& source, int gridWidth, int gridHeight) {
    if (overflow_) throw Error(overflowMessage(source, overflowIndex_, overflowAt_));
    cloud_.origin = origin_;
    cloud_.name = source;
    cloud_.scans.push_back({source, cloud_.positions.size(), gridWidth, gridHeight, 0.0});
  }

  std::size_t dropped() const { return dropped_; }

 private:
  // Whether positions relative to `used` are coarser than relative to
  // `chosen` (the origin the bounds call for): the farthest point more than
  // twice as far from it, so its floats lose more than a bit.
  bool worseOrigin(const glm::dvec3& used, const glm::dvec3& chosen) const {
    if (used == chosen) return false;
    const auto reach = [this](const glm::dvec3& o) {
      const glm::dvec3 d = glm::max(glm::abs(lo_ - o), glm::abs(hi_ - o));
      return std::max({d.x, d.y, d.z});
    };
    return reach(used) > 2.0 * reach(chosen);
  }

  PointCloud& cloud_;
  glm::dvec3 origin_{0.0};
  glm::dvec3 lo_{0.0}, hi_{0.0};
  bool firstPass_ = true;
  std::size_t dropped_ = 0;
  bool overflow_ = false;  ///< a point of this pass overflowed its float: the first is kept
  std::size_t overflowIndex_ = 0;
  glm::dvec3 overflowAt_{0.0};
};

class ScanSink : public AttributeSink<RawScan> {
 public:
  explicit ScanSink(RawScan& scan) : AttributeSink(scan), scan_(scan) {}

  /// The doubles, then the cloud they become.
  static std::uint64_t bytesFor(std::uint64_t points, const SinkAttributes& a) {
    return points * (24 + a.extraBytes()) + sys::cloudBytes(points, a.color, a.intensity, a.grid);
  }

  void begin(std::uint64_t capacity, const SinkAttributes& a) {
    scan_ = RawScan{};
    reserveArrays(capacity, a, scan_.xyz, scan_.rows, scan_.cols);
  }
  void hintOrigin(const glm::dvec3& /*origin*/) {}  // doubles need none
  void add(const glm::dvec3& p) { scan_.xyz.push_back(p); }
  void addCell(std::int32_t row, std::int32_t col) {
    scan_.rows.push_back(row);
    scan_.cols.push_back(col);
  }
  void dropNonFinite() { ++scan_.droppedNonFinite; }
  bool endPass(bool /*coordinatesAreFloats*/) { return false; }
  void finish(const std::string& source, int gridWidth, int gridHeight) {
    scan_.source = source;
    scan_.gridWidth = gridWidth;
    scan_.gridHeight = gridHeight;
  }

 private:
  RawScan& scan_;
};

/// The readers of fast_ply.cpp, fast_pcd.cpp, fast_las.cpp,
/// fast_laz.cpp and splat_reader.cpp, instantiated for both sinks: false
/// when the file is not one they take (nothing read). The LAS, LAZ and
/// .splat readers take every file of their format or throw.
template <class Sink>
bool readPlyFast(const std::string& path, ReadContext& context, Sink& sink);
template <class Sink>
bool readPcdFast(const std::string& path, ReadContext& context, Sink& sink);
template <class Sink>
bool readLasFast(const std::string& path, ReadContext& context, Sink& sink);
template <class Sink>
bool readLazFast(const std::string& path, ReadContext& context, Sink& sink);
template <class Sink>
bool readSplatFast(const std::string& path, ReadContext& context, Sink& sink);

}  // namespace pbpr::io
