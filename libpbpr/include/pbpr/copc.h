#pragma once
// Writing a cloud as COPC 1.0 (copc.io): a LAZ 1.4 file whose chunks are
// the nodes of an octree, so that a renderer reads only the nodes a view
// needs (`pbpr-batch convert -o out.copc.laz`). Each node holds a uniform
// subsample of its cell (as the renderer's level-of-detail chunks do);
// the points its children refine it with lie in them. The build holds at
// most `memoryLimit` bytes of points: a larger cloud is sorted into the
// octree's cells through temporary files first, then each cell's subtree
// is built on its own.

#include <pbpr/io.h>
#include <pbpr/point_cloud.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr {

struct CopcWriteOptions {
  /// Bytes of points the build may hold at once; 0: defaultMemoryLimit()
  /// (pbpr/stream.h: half the memory available, at least 256 MiB).
  std::uint64_t memoryLimit = 0;
  /// Points a node above the leaves holds, on average.
  std::uint32_t nodePoints = 50000;
  /// A cell with at most this many points left is a leaf and holds them all.
  std::uint32_t leafPoints = 100000;
  /// Where the temporary files go: "" for a folder beside the output.
  std::string tempDir;
  /// A scale and offset to keep (a LAS or LAZ input's own), used when they
  /// hold the cloud's positions, as LasWriteOptions::keepQuantization.
  bool keepQuantization = false;
  glm::dvec3 scale{0.001};
  glm::dvec3 offset{0.0};
};

struct CopcWriteReport {
  std::uint64_t points = 0;
  std::uint64_t nodes = 0;      ///< nodes with points
  int depth = 0;                ///< of the deepest node
  int pointFormat = 6;          ///< 7 with colour
  int bucketPasses = 0;         ///< passes through temporary files (0: built in memory)
  std::uint64_t tempBytes = 0;  ///< written to temporary files, all passes
  std::uint64_t fileBytes = 0;
};

/// Writes `cloud` to `path` as COPC (point format 7 with colour, else 6;
/// intensity, class, return number and GPS time kept where the cloud has
/// them). Written to a temporary beside `path`, renamed when complete; the
/// temporary files are removed on success and on failure. Throws
/// pbpr::Error naming the file.
CopcWriteReport writePointCloudCopc(const std::string& path, const PointCloud& cloud,
                                    const CopcWriteOptions& options = {});

/// Writes the points of `inputs` as one COPC file without ever holding
/// them merged: each input is loaded on its own (as loadInputs({input},
/// load) loads it) once to learn the bounds, then again each time the
/// build reads its points (once when they fit the memory limit, twice
/// more a bucketing pass), so tiles that together exceed memory convert.
/// Colour where any input has it (black for those without), intensity as
/// writePointCloudCopc. The loads' reports go into `report`. Throws
/// UsageError when `load` asks for denoising (it needs the merged cloud),
/// pbpr::Error naming the file otherwise.
CopcWriteReport writeInputsCopc(const std::string& path, const std::vector<std::string>& inputs,
                                const LoadOptions& load, const CopcWriteOptions& options = {},
                                LoadReport* report = nullptr);

/// "2G", "512M", "64k", "1.5GiB" or a plain number of bytes (K, M, G, T:
/// powers of 1024, upper or lower case, an optional B or iB). Throws
/// pbpr::UsageError for anything else or for less than a byte.
std::uint64_t parseByteSize(const std::string& text);

}  // namespace pbpr
