#pragma once
// The largest voxel grid the `voxel` denoising step can make: PCL's
// VoxelGrid numbers its cells with int, and beyond 2^31 - 1 cells it warns,
// passes the input through and leaves nothing to look cells up in (a
// "vector::_M_range_check" exception): such a grid is refused first.

#include <pbpr/point_cloud.h>

#include <glm/glm.hpp>

namespace pbpr::processing {

/// PCL's limit on a voxel grid's cells.
inline constexpr double kMaxVoxelCells = 2147483647.0;

/// Cells of a grid of `leaf` over `extent`, counted as PCL's VoxelGrid
/// counts them (float products), in double so that no count overflows.
double voxelCells(const glm::vec3& extent, float leaf);

/// Throws pbpr::Error naming the cloud, `--voxel-size` (`voxelSize`, in
/// sampling intervals), the leaf, the cloud's extent and the smallest
/// --voxel-size that fits, when a grid of `leaf` over the cloud's bounds
/// has more than kMaxVoxelCells cells (or the leaf is 0 in float).
void refuseVoxelOverflow(const PointCloud& cloud, double voxelSize, float leaf);

}  // namespace pbpr::processing
