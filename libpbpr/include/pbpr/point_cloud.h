#pragma once
// The library's point set: float positions relative to a double-precision
// origin (so scans in large coordinates, such as UTM, keep their precision),
// optional per-point colour and intensity, what LiDAR files carry besides
// (classification, return number, GPS time), what a Gaussian splat capture
// knows of each Gaussian (opacity, size, rotation), a scan id per point, the
// range-grid cell a point came from, and the sampling interval.

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

namespace pbpr {

/// An axis-aligned box in the cloud's local (origin-relative) frame.
struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  bool empty = true;

  void extend(const glm::vec3& p);
  glm::vec3 centre() const { return 0.5f * (min + max); }
  /// Radius of the sphere through the box's corners (half the diagonal).
  float radius() const;
};

/// A sphere enclosing every point (centred on the bounds; not the minimal
/// one), in the cloud's local frame (relative to PointCloud::origin).
struct BoundingSphere {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

/// The same in world coordinates (double: a georeferenced scan sits far
/// from 0): what cameras are placed against (Renderer::boundingSphere).
struct WorldSphere {
  glm::dvec3 centre{0.0};
  double radius = 0.0;
};

/// One scan of a cloud (a file, or one view of a built-in scanner).
struct ScanInfo {
  std::string source;             ///< path or builtin:NAME, plus "#k" for views
  std::size_t points = 0;         ///< finite points kept from this scan
  int gridWidth = 0;              ///< range-grid columns, 0 when the scan has no grid
  int gridHeight = 0;             ///< range-grid rows
  double samplingInterval = 0.0;  ///< median nearest-neighbour distance, world units; 0: unknown
};

struct PointCloud {
  glm::dvec3 origin{0.0};            ///< world = origin + position
  std::vector<glm::vec3> positions;  ///< relative to origin
  std::vector<glm::u8vec3> colors;   ///< empty, or one RGB8 per point
  /// Empty, or one per point, as the file gives it: LAS's uint16 value
  /// (0..65535) as a float, PTX's and text files' value as written
  /// (typically 0..1), PLY's and PCD's field converted to float.
  std::vector<float> intensities;
  /// Empty, or one per point: the normal the file gives (PLY `nx ny nz`,
  /// PCD `normal_x normal_y normal_z`; a Gaussian splat's shortest axis),
  /// world axes, as written (normally unit length; not oriented by the
  /// library). (0, 0, 0) where a merged scan had none, the file's value was
  /// not finite or a Gaussian has no distinct shortest axis: such a point
  /// adds nothing to pass one's average (NormalMode::File). A file whose
  /// normals are all (0, 0, 0) has none.
  std::vector<glm::vec3> normals;
  /// Empty, or one per point: the LAS class (ASPRS codes: 2 ground, 6
  /// building...; 5 bits in point formats 0-5, 8 in 6-10). 0 where a
  /// merged scan had none.
  std::vector<std::uint8_t> classifications;
  /// Empty, or one per point: which return of its pulse the point is (1 the
  /// first; LAS). 0 where a merged scan had none.
  std::vector<std::uint8_t> returnNumbers;
  /// Empty, or one per point: the LAS GPS time (seconds, as the file's
  /// global encoding defines them). 0 where a merged scan had none.
  std::vector<double> gpsTimes;
  /// Empty, or one per point: a Gaussian splat's opacity in [0, 1] (3D
  /// Gaussian splat captures: sigmoid of the file's logit). 1 where a
  /// merged scan had none.
  std::vector<float> opacities;
  /// Empty, or one per point: a Gaussian splat's standard deviations along
  /// its own three axes (world units: exp of the file's log scales). (0, 0,
  /// 0) where a merged scan had none.
  std::vector<glm::vec3> splatScales;
  /// Empty, or one per point: a Gaussian splat's rotation (unit quaternion;
  /// its axes are the columns of the rotation matrix, splatScales[i][k]
  /// the extent along column k). Identity where a merged scan had none.
  std::vector<glm::quat> splatRotations;
  std::vector<std::uint16_t> scanIds;  ///< empty (all scan 0), or one per point: index into scans
  std::vector<std::int32_t> gridRows;  ///< empty, or one per point (-1: not from a grid)
  std::vector<std::int32_t> gridCols;  ///< empty, or one per point (-1: not from a grid)
  std::vector<ScanInfo> scans;         ///< one per scan id
  double samplingInterval = 0.0;       ///< median NN distance within scans; 0: not computed
  std::string name;                    ///< where it came from (paths or builtin:NAME)

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
  bool hasColor() const { return !colors.empty(); }
  bool hasIntensity() const { return !intensities.empty(); }
  bool hasNormals() const { return !normals.empty(); }
  bool hasGrid() const { return !gridRows.empty(); }
  bool hasClassification() const { return !classifications.empty(); }
  bool hasReturnNumber() const { return !returnNumbers.empty(); }
  bool hasGpsTime() const { return !gpsTimes.empty(); }
  bool hasOpacity() const { return !opacities.empty(); }
  bool hasSplats() const { return !splatScales.empty(); }
  std::size_t scanCount() const { return scans.empty() ? (empty() ? 0 : 1) : scans.size(); }

  /// Bounds of the positions (local frame).
  Bounds bounds() const;
  /// The sphere around bounds().centre() through the farthest point.
  BoundingSphere boundingSphere() const;
  /// The sphere around the dense part of the cloud, what orbits frame: a
  /// few stray points (parts of the cloud apart from the rest that hold
  /// together at most a thousandth of it), near the object or far, are left
  /// out. It is boundingSphere() itself when no point is left out.
  BoundingSphere framingSphere() const;
  /// World coordinates of point i (origin + position, in double).
  glm::dvec3 world(std::size_t i) const { return origin + glm::dvec3(positions[i]); }

  /// Keeps the points whose indices are listed (ascending), in every
  /// per-point array, and recounts ScanInfo::points.
  void keep(const std::vector<std::size_t>& indices);

  /// Appends `other` as further scans: positions re-expressed relative to
  /// this cloud's origin (in double), scan ids offset, attribute arrays
  /// filled with defaults where only one side has them.
  void append(const PointCloud& other);

  /// Throws pbpr::Error naming the cloud when the per-point arrays disagree
  /// in length, a scan id has no ScanInfo, or a position is not finite or
  /// lies farther than kMaxCoordinate from the origin.
  void validate() const;
};

/// The farthest a point may lie from its cloud's origin, in any axis
/// (world units): 32-bit positions beyond it cannot hold the detail of the
/// rest beside it, and such values are what a corrupt file or binary data
/// read with the wrong byte order gives (1e15 to 1e38). A billion metres is
/// 80 Earth diameters; a geo-referenced scan keeps its large coordinates in
/// the double-precision origin.
constexpr double kMaxCoordinate = 1e9;

}  // namespace pbpr
