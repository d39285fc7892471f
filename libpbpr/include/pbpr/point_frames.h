#pragma once
// Per-point normals and local frames from the k nearest neighbours (PCL
// kd-trees; behind one translation unit, io/pcl_processing.cpp): the
// view-independent frames anchored strokes hold to, and the reference
// normals pass one is measured against.

#include <pbpr/point_cloud.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace pbpr {

/// Per-point normals by PCL's NormalEstimation over the k nearest
/// neighbours (unoriented; a reference to measure pass one against).
std::vector<glm::vec3> estimateNormalsPcl(const PointCloud& cloud, int k = 16);

/// A local frame per point, from PCA of its k nearest neighbours (PCL
/// kd-tree): unit normal (unoriented), principal direction e1, and the
/// local density in points per unit area (k / (pi r_k^2), r_k the distance
/// to the k-th neighbour). View-independent: what anchored strokes need to
/// hold still as the camera moves.
struct PointFrames {
  std::vector<glm::vec3> normals;
  std::vector<glm::vec3> e1;
  std::vector<float> density;
};
PointFrames computePointFrames(const PointCloud& cloud, int k = 16);

/// The same frames for chosen points only: the kd-tree is built once over
/// the whole cloud (which must outlive the estimator), and compute() fills
/// the frames of the listed points (on two threads), leaving the others as
/// they are. Anchored strokes need the frames of the points they may draw,
/// not of every point.
class PointFrameEstimator {
 public:
  explicit PointFrameEstimator(const PointCloud& cloud, int k = 16);
  ~PointFrameEstimator();
  PointFrameEstimator(const PointFrameEstimator&) = delete;
  PointFrameEstimator& operator=(const PointFrameEstimator&) = delete;
  /// `out` is sized to the cloud (defaults: normal +z, e1 +x, density 0)
  /// on first use.
  void compute(const std::uint32_t* ids, std::size_t n, PointFrames& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbpr
