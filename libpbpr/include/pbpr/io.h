#pragma once
// Reading point sets. An INPUT string is a file path or builtin:NAME.
//
// Files: PLY (ASCII or binary; Stanford range scans keep their grid rows and
// columns), PCD (ascii, binary, binary_compressed; packed rgb/rgba), plain
// text XYZ[RGB] (.xyz .txt .pts .csv), the vertices of OBJ files, and
// Stanford .conf alignment files (`bmesh FILE tx ty tz qx qy qz qw` lines,
// world = R(q)^T p + t, paths relative to the .conf). Several inputs are
// merged, each file a scan.

#include <pbpr/denoise.h>
#include <pbpr/point_cloud.h>

#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr {

/// True for "builtin:..." strings.
bool isBuiltinInput(const std::string& input);

struct LoadOptions {
  DenoiseOptions denoise;  ///< off unless asked for
  bool computeSamplingInterval = true;
};

struct LoadReport {
  struct Input {
    std::string input;
    std::size_t points = 0;  ///< finite points read
    std::size_t scans = 0;
    std::size_t droppedNonFinite = 0;
    double milliseconds = 0.0;
  };
  std::vector<Input> inputs;
  std::vector<std::string> warnings;  ///< e.g. skipped .conf lines
  std::vector<DenoiseStepReport> denoise;
  double samplingMilliseconds = 0.0;
  double totalMilliseconds = 0.0;
};

/// Loads and merges the inputs, then (optionally) denoises and measures the
/// sampling interval. Throws pbpr::Error naming the file (and the line, for a
/// .conf) and the problem; UsageError for an unknown builtin name.
PointCloud loadInputs(const std::vector<std::string>& inputs, const LoadOptions& options = {},
                      LoadReport* report = nullptr);

/// A triangle mesh (a reference surface such as Stanford's reconstruction).
struct TriangleMesh {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  std::string name;
};

/// Reads the triangles of a mesh file (PLY or OBJ) through PCL; throws
/// pbpr::Error naming the file when it has none or cannot be read.
TriangleMesh loadMesh(const std::string& path);

/// One input, no denoising.
PointCloud loadInput(const std::string& input);

/// Writes the cloud as a binary (little-endian) PLY file that loadInput()
/// reads back: per point x y z in world coordinates (origin + position;
/// float, or double when the origin is not zero, so geo-referenced clouds
/// keep their precision), then uchar red green blue when the cloud has
/// colour and float intensity when it has intensity. One element, so one
/// scan: scan ids, grid cells and the sampling interval are not written.
/// The bytes go to a temporary file in the same folder that is renamed into
/// place. Throws pbpr::Error naming the file when it cannot be written.
void writePointCloudPly(const std::string& path, const PointCloud& cloud);

}  // namespace pbpr
