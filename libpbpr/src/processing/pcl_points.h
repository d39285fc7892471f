#pragma once
// A cloud's positions (or some of them) as PCL points, for the kd-trees and
// filters of pcl_neighbours.cpp and pcl_denoise.cpp.
#include <pbpr/point_cloud.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace pbpr {

/// The positions of `cloud`, or those of `subset` (indices) in its order.
inline pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const PointCloud& cloud,
                                                 const std::vector<std::size_t>* subset = nullptr) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const std::size_t n = subset != nullptr ? subset->size() : cloud.size();
  out->points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const glm::vec3& p = cloud.positions[subset != nullptr ? (*subset)[k] : k];
    out->points.emplace_back(p.x, p.y, p.z);
  }
  out->width = static_cast<std::uint32_t>(n);
  out->height = 1;
  out->is_dense = true;
  return out;
}

}  // namespace pbpr
