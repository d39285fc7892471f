#pragma once
// What the file readers produce: one scan in double-precision world
// coordinates, before a transform (from a .conf) and before the choice of
// the cloud's origin. Only finite points are kept; a scan read from a range
// grid keeps each point's row and column.

#include <pbpr/point_cloud.h>

#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr::io {

struct RawScan {
  std::string source;
  std::vector<glm::dvec3> xyz;
  std::vector<glm::u8vec3> colors;            ///< empty or one per point
  std::vector<float> intensities;             ///< empty or one per point
  std::vector<glm::vec3> normals;             ///< empty or one per point (the file's)
  std::vector<std::uint8_t> classifications;  ///< empty or one per point (LAS)
  std::vector<std::uint8_t> returnNumbers;    ///< empty or one per point (LAS)
  std::vector<double> gpsTimes;               ///< empty or one per point (LAS)
  std::vector<float> opacities;               ///< empty or one per point (Gaussian splats)
  std::vector<glm::vec3> splatScales;         ///< empty or one per point (Gaussian splats)
  std::vector<glm::quat> splatRotations;      ///< empty or one per point (Gaussian splats)
  std::vector<std::int32_t> rows;             ///< empty or one per point
  std::vector<std::int32_t> cols;
  int gridWidth = 0;
  int gridHeight = 0;
  /// NaN/Inf points dropped (empty range-grid cells are not counted).
  std::size_t droppedNonFinite = 0;
};

/// PLY (ASCII or binary; Stanford range grids become rows/cols) and PCD
/// (after our own header checks: PCL 1.13 crashes on some malformed files),
/// through PCL, in its module (modules/pcl_module.h, loaded at the first
/// call). Throws pbpr::Error naming the file.
RawScan readPly(const std::string& path);
RawScan readPcd(const std::string& path);

/// The vertices and `vn` normals of an OBJ file, by a parser of our own
/// (obj_reader.cpp); throws pbpr::Error naming the file and the line.
RawScan readObj(const std::string& path);

/// Plain text: one point a line, "x y z" or "x y z r g b" (spaces, tabs or
/// commas; '#' comments; r g b as 0-255 integers or 0-1 floats).
RawScan readText(const std::string& path);

/// The cloud for one scan: origin chosen so that float positions keep their
/// precision (the bounds' centre when the coordinates are large compared
/// with the extent, else 0).
PointCloud toPointCloud(RawScan&& scan);

}  // namespace pbpr::io
