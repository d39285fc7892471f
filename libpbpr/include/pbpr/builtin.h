#pragma once
// Procedural point sets that need no data files, addressed as builtin:NAME.

#include <pbpr/point_cloud.h>

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace pbpr {

/// The names accepted after "builtin:"; the first is the default input.
std::vector<std::string> builtinNames();

/// Makes builtin:NAME (without the prefix); throws UsageError listing the
/// valid names when it is unknown. NAME may carry an argument:
/// "dense:N" is makeDenseSurface() of N points (see parsePointCount).
PointCloud makeBuiltin(std::string_view name);

/// A unit sphere sampled on a Fibonacci spiral, coloured by latitude and
/// longitude (so that orientation is visible in images).
PointCloud makeSphere(std::size_t pointCount = 40000, float radius = 1.0f);

/// Settings of the virtual range scanner behind builtin:scene. The defaults
/// give about 200,000 points, which is what builtin:scene returns.
struct ScannedSceneOptions {
  int views = 6;         ///< scans, each from its own viewpoint around the scene (1-64)
  int gridWidth = 352;   ///< range-image columns of each view (2-4096)
  int gridHeight = 352;  ///< range-image rows of each view (2-4096)
  /// Standard deviation of the range noise along each ray, as a fraction of
  /// the grid step (the spacing of neighbouring cells at the hit's distance).
  double noise = 0.2;
  /// Probability that a kept point is an outlier: a mixed pixel between the
  /// two depths at a depth edge, elsewhere a point pushed along its ray.
  double outlierFraction = 0.002;
  std::uint32_t seed = 1;  ///< drives noise and outliers; viewpoints do not depend on it
};

/// Scans a procedural still life (a fluted vase with a twisted ridge
/// pattern, a ring, a pumpkin, a pear and a small box on a round plinth of
/// radius 0.9; y up, about 1.8 units tall, the plinth's top at y = 0) from
/// `views` viewpoints into perspective range images, one scan per view
/// ("builtin:scene#k"), with colour, intensity (return strength, falling
/// with the incidence angle), grid cells, range noise and outliers; rays
/// that miss or graze leave holes. Same options, same output (bit for bit on
/// one machine). The origin is zero; samplingInterval is left 0.
/// Throws UsageError naming the option that is out of range.
PointCloud makeScannedScene(const ScannedSceneOptions& options = {});

/// The largest point count builtin:dense:N accepts.
inline constexpr std::size_t kMaxDensePoints = 2000000000;

/// Settings of builtin:dense:N, a large scanned surface for measuring scale.
struct DenseSurfaceOptions {
  std::size_t points = 1000000;  ///< 1 to kMaxDensePoints
  std::uint64_t seed = 1;        ///< drives the sample positions and the noise
  /// Worker threads (0: the hardware's, at most 16). The output does not
  /// depend on it: every point draws from its own random stream.
  int threads = 0;
};

/// "A scanned surface of N points": a wavy sphere of radius about 1 (six
/// bumps on the axes, four raised and four sunken octants), sampled
/// uniformly at random over its area, each point moved along the surface
/// normal by Gaussian noise of 0.2 x the mean spacing sqrt(area / N), with a
/// smooth colour that varies over the surface. One scan, no grid, no
/// intensity; samplingInterval (cloud and scan) is set from the known
/// sampling, so no nearest-neighbour pass over the points is needed. The
/// same options give the same bytes whatever the thread count.
/// Throws UsageError for a point count outside [1, kMaxDensePoints] and
/// pbpr::Error when the memory for the points cannot be had.
PointCloud makeDenseSurface(const DenseSurfaceOptions& options = {});

/// The true surface of builtin:dense: its area, and the signed distance
/// (first order, negative inside) from `p` to it, exact enough within a few
/// noise widths of the surface: the ground truth for tests.
double denseSurfaceArea();
float denseSurfaceDistance(const glm::vec3& p);

/// A point count as written on command lines: "20000000", "20M", "500k",
/// "1.5M" (k = 1,000, M = 1,000,000, G = 1,000,000,000; a fraction only
/// with a suffix, and the count must come out whole). Throws UsageError
/// naming `what` (e.g. "builtin:dense:0") unless the count is 1 to `max`.
std::size_t parsePointCount(std::string_view text, const std::string& what,
                            std::size_t max = kMaxDensePoints);

/// Signed distance (world units, negative inside) from `p` to the true
/// surface of builtin:scene: the ground truth to measure scans, denoising
/// and normals against. Exact at the surface, a close estimate near it.
float scannedSceneDistance(const glm::vec3& p);

}  // namespace pbpr
