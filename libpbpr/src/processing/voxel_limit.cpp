#include "processing/voxel_limit.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace pbpr::processing {

double voxelCells(const glm::vec3& extent, float leaf) {
  const float inverse = 1.0f / leaf;
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) cells *= std::floor(static_cast<double>(extent[k] * inverse)) + 1.0;
  return cells;
}

void refuseVoxelOverflow(const PointCloud& cloud, double voxelSize, float leaf) {
  const Bounds b = cloud.bounds();
  const glm::vec3 extent = b.max - b.min;
  if (leaf > 0.0f && voxelCells(extent, leaf) <= kMaxVoxelCells) return;
  // The smallest leaf that fits, by bisection (the cell count only falls as
  // the leaf grows); the largest extent always fits.
  double lo = std::max(static_cast<double>(leaf), 1e-30);
  double hi = std::max({static_cast<double>(extent.x), static_cast<double>(extent.y),
                        static_cast<double>(extent.z), 1e-30}) *
              2.0;
  for (int i = 0; i < 200 && hi > lo * (1.0 + 1e-6); ++i) {
    const double mid = std::sqrt(lo * hi);
    (voxelCells(extent, static_cast<float>(mid)) <= kMaxVoxelCells ? hi : lo) = mid;
  }
  const double h = cloud.samplingInterval > 0.0 ? cloud.samplingInterval : 1.0;
  // The suggestion rounded up to two digits, so that it fits as printed.
  const double scale = std::pow(10.0, std::floor(std::log10(hi / h)) - 1.0);
  const double suggestion = std::ceil(hi / h / scale) * scale;
  char text[320];
  std::snprintf(text, sizeof text,
                ": --voxel-size %g (sampling intervals of %g: a leaf of %g) cuts the cloud's "
                "extent %g x %g x %g into %.3g cells; PCL's voxel grid holds at most 2^31 - 1: "
                "use --voxel-size %g or more",
                voxelSize, h, static_cast<double>(leaf), static_cast<double>(extent.x),
                static_cast<double>(extent.y), static_cast<double>(extent.z),
                leaf > 0.0f ? voxelCells(extent, leaf) : HUGE_VAL, suggestion);
  throw Error(cloud.name + text);
}

}  // namespace pbpr::processing
