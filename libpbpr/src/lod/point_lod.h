#pragma once
// Level of detail for point clouds: what makes a frame's cost follow the
// image instead of the number of points.
//
// Built once per cloud: the points are binned into spatial chunks (a
// coarse grid whose crowded cells are split again, octree fashion) and the
// cloud's arrays are reordered so that each chunk is one contiguous range
// whose points come in a seeded random order. Any prefix of a chunk is then
// a uniform subsample of it (the idea behind Potree and Schuetz et al.'s
// progressive point clouds). Each chunk knows its box and its density in
// points per unit area.
//
// Per frame, selectPoints() skips chunks outside the view and takes of each
// the prefix that leaves `pointsPerPixel` points in a buffer pixel at the
// chunk's nearest distance, under a point budget. The point passes draw the
// chosen ranges.

#include <pbpr/point_cloud.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace pbpr {

struct LodChunk {
  Bounds box;               ///< local frame
  std::uint32_t first = 0;  ///< first point of the chunk in the reordered cloud
  std::uint32_t count = 0;
  float density = 0.0f;  ///< points per unit area; 0: unknown (the chunk is always whole)
  /// Points of the cloud in the chunk's region that the chunk stands for
  /// but does not hold (a streamed node's descendants not in memory): they
  /// count among the points in view, so that the frame is planned for the
  /// whole cloud (PointSelection::inView).
  std::uint64_t beyond = 0;
};

struct PointLod {
  std::vector<LodChunk> chunks;
  std::size_t points = 0;
  double buildMs = 0.0;
};

struct LodBuildOptions {
  std::uint32_t maxChunkPoints = 32768;    ///< crowded cells are split below this
  std::uint32_t targetChunkPoints = 2048;  ///< sets the first grid's resolution
  std::uint64_t seed = 0x5eed;
};

/// Reorders every per-point array of `cloud` chunk by chunk (each chunk in
/// a seeded random order; the same cloud gives the same order) and returns
/// the chunks. Throws Error for a cloud of 2^32 points or more.
PointLod buildPointLod(PointCloud& cloud, const LodBuildOptions& options = {});

/// What the selection needs to know of the frame.
struct LodView {
  glm::mat4 viewProjection{1.0f};  ///< local frame to clip space
  glm::vec3 eye{0.0f};             ///< local frame
  float nearPlane = 0.0f;
  /// World size of one buffer pixel per unit of distance from the eye
  /// (2 tan(fov/2) / buffer height).
  float footprintPerDistance = 0.0f;
  /// Points a buffer pixel should get; <= 0: every point of a visible chunk.
  float pointsPerPixel = 0.0f;
  /// At most this many points in all (0: no limit); prefixes shrink evenly.
  std::uint64_t budget = 0;
};

/// The ranges of the reordered cloud that a frame draws.
struct PointSelection {
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> count;
  std::uint64_t total = 0;       ///< points selected
  std::uint64_t inView = 0;      ///< points of the chunks in view (with those they stand for)
  std::size_t chunksInView = 0;  ///< chunks that intersect the view volume
  bool thinned = false;          ///< fewer points than the chunks in view hold
  double budgetScale = 1.0;      ///< < 1 when the budget shrank the prefixes (by this factor)
  /// Points the density rule asked for, before the budget (of the chunks'
  /// regions: with what they stand for beyond their points).
  double wanted = 0.0;
};

PointSelection selectPoints(const PointLod& lod, const LodView& view);

/// Points per unit area of a chunk of `positions` whose points come in a
/// random order: from the 8th nearest neighbours of a few of its points
/// among its first 1024, scaled by its count over theirs.
float chunkDensity(const std::vector<glm::vec3>& positions, const LodChunk& chunk);

/// True when `box` (local frame) lies wholly outside one of the clip
/// volume's planes under `viewProjection`.
bool boxOutsideView(const Bounds& box, const glm::mat4& viewProjection);

/// A few points of the selection, spread over its ranges (at most `max`):
/// enough to tell whether any selected point is in view.
std::vector<std::uint32_t> sampleSelection(const PointSelection& selection, std::size_t max);

}  // namespace pbpr
