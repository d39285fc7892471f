// The PCL side of denoising clouds (statistical and radius outliers, the
// voxel grid, moving least squares) and PCL's own normals. Part of the PCL
// module (libpbpr_pcl.so, modules/pcl_module.h): PCL's filters, surface and
// features libraries load only in a process that denoises.
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/point_frames.h>
#include <pcl/console/print.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "modules/pcl_module.h"
#include "processing/pcl_points.h"
#include "processing/voxel_limit.h"

namespace pbpr {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::vector<std::size_t> toKeep(const pcl::Indices& kept) {
  std::vector<std::size_t> out(kept.begin(), kept.end());
  std::sort(out.begin(), out.end());
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// After a filter that outputs new positions: keeps the input points that
// produced an output (`order`: input index, output index; sorted here, one
// output per input), moves each to its output and reports the moves.
void moveTo(PointCloud& cloud, std::vector<std::pair<std::size_t, std::size_t>> order,
            const pcl::PointCloud<pcl::PointXYZ>& outputs, DenoiseStepReport& r) {
  std::sort(order.begin(), order.end());
  order.erase(std::unique(order.begin(), order.end(),
                          [](const auto& a, const auto& b) { return a.first == b.first; }),
              order.end());
  std::vector<std::size_t> keep;
  keep.reserve(order.size());
  for (const auto& o : order) keep.push_back(o.first);
  cloud.keep(keep);
  double moved = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const pcl::PointXYZ& o = outputs[order[k].second];
    const glm::vec3 p(o.x, o.y, o.z);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double d = glm::length(glm::dvec3(p - cloud.positions[k]));
    if (d > 0.0) {
      ++r.moved;
      moved += d;
    }
    cloud.positions[k] = p;
  }
  r.meanDisplacement = r.moved > 0 ? moved / static_cast<double>(r.moved) : 0.0;
}

// Runs a PCL filter that keeps a subset of the points (by index) and keeps
// the same subset of every per-point array.
template <typename Filter>
DenoiseStepReport removeWith(PointCloud& cloud, Filter& filter, std::string step,
                             std::string parameters) {
  const auto t0 = Clock::now();
  DenoiseStepReport r{std::move(step), std::move(parameters), cloud.size()};
  filter.setInputCloud(toPcl(cloud));
  pcl::Indices kept;
  filter.filter(kept);
  cloud.keep(toKeep(kept));
  r.pointsAfter = cloud.size();
  r.milliseconds = msSince(t0);
  return r;
}

}  // namespace

std::vector<glm::vec3> estimateNormalsWithPcl(const PointCloud& cloud, int k) {
  if (k < 3) throw UsageError("normal estimation needs k >= 3");
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(toPcl(cloud));
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(k);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  std::vector<glm::vec3> out;
  out.reserve(normals.size());
  for (const pcl::Normal& n : normals) out.emplace_back(n.normal_x, n.normal_y, n.normal_z);
  return out;
}

namespace {

// Each occupied voxel of options.voxelSize x h becomes one point at the
// centroid of its points, with its first point's attributes.
DenoiseStepReport voxelStep(PointCloud& cloud, const DenoiseOptions& options, double h) {
  const auto t0 = Clock::now();
  const float leaf = static_cast<float>(options.voxelSize * h);
  DenoiseStepReport r{"voxel", "leaf=" + fmt(leaf), cloud.size()};
  processing::refuseVoxelOverflow(cloud, options.voxelSize, leaf);
  auto input = toPcl(cloud);
  pcl::VoxelGrid<pcl::PointXYZ> f;
  f.setInputCloud(input);
  f.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> centroids;
  f.filter(centroids);
  // Each point's cell numbered as PCL numbers it; the centroids come in
  // ascending cell order, so a point's centroid is its cell's rank. (PCL's
  // leaf layout gives the same at 4 bytes for every cell of the grid: 8 GB
  // near its 2^31 cells.)
  const Eigen::Vector3i minB = f.getMinBoxCoordinates();
  const Eigen::Vector3i mul = f.getDivisionMultiplier();
  const float inverse = 1.0f / leaf;  // PCL's inverse_leaf_size_
  std::vector<std::uint32_t> cellOf(input->size());
  for (std::size_t i = 0; i < input->size(); ++i) {
    const pcl::PointXYZ& p = (*input)[i];
    const auto index = [&](float v, int k) {
      return static_cast<std::int64_t>(
          static_cast<int>(std::floor(v * inverse) - static_cast<float>(minB[k])));
    };
    cellOf[i] = static_cast<std::uint32_t>(index(p.x, 0) * mul[0] + index(p.y, 1) * mul[1] +
                                           index(p.z, 2) * mul[2]);
  }
  std::vector<std::uint32_t> cells = cellOf;
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  if (centroids.empty() || cells.size() != centroids.size())
    throw Error(cloud.name + ": the voxel grid of " + fmt(leaf) + " gave " +
                std::to_string(centroids.size()) + " cells for " + std::to_string(cells.size()) +
                " occupied ones");
  // Each cell keeps its first point's attributes (colour, scan, grid cell)
  // at the cell's centroid.
  std::vector<std::size_t> representative(centroids.size(), SIZE_MAX);
  for (std::size_t i = 0; i < input->size(); ++i) {
    const auto cell = static_cast<std::size_t>(
        std::lower_bound(cells.begin(), cells.end(), cellOf[i]) - cells.begin());
    if (representative[cell] == SIZE_MAX) representative[cell] = i;
  }
  std::vector<std::pair<std::size_t, std::size_t>> order;  // (input index, cell)
  for (std::size_t c = 0; c < representative.size(); ++c) {
    if (representative[c] != SIZE_MAX) order.emplace_back(representative[c], c);
  }
  moveTo(cloud, order, centroids, r);
  r.pointsAfter = cloud.size();
  r.milliseconds = msSince(t0);
  return r;
}

// Moving least squares of radius options.mlsRadius x h: each point moved
// onto the fitted surface; points it cannot fit are dropped.
DenoiseStepReport mlsStep(PointCloud& cloud, const DenoiseOptions& options, double h) {
  const auto t0 = Clock::now();
  const double radius = options.mlsRadius * h;
  DenoiseStepReport r{"mls", "radius=" + fmt(radius) + " order=" + std::to_string(options.mlsOrder),
                      cloud.size()};
  auto input = toPcl(cloud);
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ> f;
  f.setInputCloud(input);
  f.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  f.setSearchRadius(radius);
  f.setPolynomialOrder(options.mlsOrder);
  f.setComputeNormals(false);
  pcl::PointCloud<pcl::PointXYZ> smoothed;
  f.process(smoothed);
  // Output point k came from input point corresponding[k]; points MLS
  // could not fit (too few neighbours) are dropped.
  const pcl::PointIndicesPtr corresponding = f.getCorrespondingIndices();
  std::vector<std::pair<std::size_t, std::size_t>> order;  // (input index, output index)
  for (std::size_t k = 0; k < smoothed.size() && corresponding && k < corresponding->indices.size();
       ++k) {
    order.emplace_back(static_cast<std::size_t>(corresponding->indices[k]), k);
  }
  moveTo(cloud, order, smoothed, r);
  r.pointsAfter = cloud.size();
  r.milliseconds = msSince(t0);
  return r;
}

}  // namespace

std::vector<DenoiseStepReport> denoiseWithPcl(PointCloud& cloud, const DenoiseOptions& options) {
  options.validate();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::vector<DenoiseStepReport> reports;
  if (!options.any() || cloud.empty()) return reports;
  if (cloud.samplingInterval <= 0.0) computeSamplingInterval(cloud);
  const double h = cloud.samplingInterval > 0.0 ? cloud.samplingInterval : 1.0;

  if (options.statisticalOutliers) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> f;
    f.setMeanK(options.sorNeighbors);
    f.setStddevMulThresh(options.sorStddevs);
    reports.push_back(removeWith(
        cloud, f, "sor",
        "k=" + std::to_string(options.sorNeighbors) + " stddev=" + fmt(options.sorStddevs)));
  }
  if (options.radiusOutliers && !cloud.empty()) {
    const double radius = options.rorRadius * h;
    pcl::RadiusOutlierRemoval<pcl::PointXYZ> f;
    f.setRadiusSearch(radius);
    f.setMinNeighborsInRadius(options.rorMinNeighbors);
    reports.push_back(
        removeWith(cloud, f, "ror",
                   "radius=" + fmt(radius) + " min=" + std::to_string(options.rorMinNeighbors)));
  }
  if (options.voxelGrid && !cloud.empty()) reports.push_back(voxelStep(cloud, options, h));
  if (options.movingLeastSquares && !cloud.empty()) reports.push_back(mlsStep(cloud, options, h));
  computeSamplingInterval(cloud);
  return reports;
}
}  // namespace pbpr
