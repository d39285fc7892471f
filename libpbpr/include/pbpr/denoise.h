#pragma once
// Optional denoising of scans (all through PCL), each step off unless asked
// for, each reporting what it did. Distances are multiples of the cloud's
// sampling interval, so one setting fits scans of any scale.

#include <pbpr/point_cloud.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pbpr {

struct DenoiseOptions {
  bool statisticalOutliers = false;  ///< "sor": pcl::StatisticalOutlierRemoval
  int sorNeighbors = 16;             ///< k of the mean-distance statistic
  double sorStddevs = 3.0;           ///< remove beyond mean + this x stddev

  bool radiusOutliers = false;  ///< "ror": pcl::RadiusOutlierRemoval
  double rorRadius = 4.0;       ///< x sampling interval
  int rorMinNeighbors = 4;      ///< fewer neighbours within the radius: removed

  bool voxelGrid = false;  ///< "voxel": pcl::VoxelGrid (centroid per cell)
  double voxelSize = 1.0;  ///< cell edge, x sampling interval

  bool movingLeastSquares = false;  ///< "mls": pcl::MovingLeastSquares projection
  double mlsRadius = 4.0;           ///< x sampling interval
  int mlsOrder = 2;                 ///< polynomial order

  bool any() const {
    return statisticalOutliers || radiusOutliers || voxelGrid || movingLeastSquares;
  }

  /// Parses "none", a preset ("light" = sor, "strong" = sor,ror,mls) or a
  /// comma list of steps (sor, ror, voxel, mls); throws UsageError.
  static DenoiseOptions parse(std::string_view spec);
  /// Throws UsageError for values outside their ranges.
  void validate() const;
  /// "sor,ror" style summary; "none" when nothing is on.
  std::string describe() const;
};

struct DenoiseStepReport {
  std::string step;        ///< sor, ror, voxel, mls
  std::string parameters;  ///< e.g. "k=16 stddev=2"
  std::size_t pointsBefore = 0;
  std::size_t pointsAfter = 0;
  std::size_t moved = 0;          ///< points whose position changed (mls, voxel)
  double meanDisplacement = 0.0;  ///< world units, over moved points
  double milliseconds = 0.0;
};

/// Runs the steps that are on, in the order sor, ror, voxel, mls, and
/// recomputes the sampling interval afterwards. Needs cloud.samplingInterval
/// (computeSamplingInterval) when a distance-based step is on.
std::vector<DenoiseStepReport> denoise(PointCloud& cloud, const DenoiseOptions& options);

/// Median nearest-neighbour distance within each scan (a PCL kd-tree per
/// scan, queried on a deterministic subsample of at most `maxQueries` points
/// per scan), stored in each ScanInfo and, pooled over scans, in
/// cloud.samplingInterval. Returns the latter; 0 for fewer than 2 points.
/// A scan of more than `exactLimit` points is measured from a sample: 16
/// windows around evenly spread points, gathered in one pass, a kd-tree
/// each (seconds instead of minutes at 20 million points; the tests hold
/// it within a few percent of the exact figure).
double computeSamplingInterval(PointCloud& cloud, std::size_t maxQueries = 20000,
                               std::size_t exactLimit = 1000000);

}  // namespace pbpr
