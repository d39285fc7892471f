// The PCL side of measuring clouds, all kd-tree nearest neighbours: the
// sampling interval and the per-point frames (PCA of each point's
// neighbours). It needs only pcl_common and pcl_kdtree, cheap to load; the
// denoising filters and PCL's normals, which need PCL's filters, surface and
// features libraries, are in the PCL module (pcl_denoise.cpp,
// modules/pcl_module.h).
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/point_frames.h>
#include <pcl/console/print.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <thread>

#include "processing/pcl_points.h"

namespace pbpr {
namespace {

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// Nearest-neighbour distances of `queries` points of `pts` (indices into
// it), from a kd-tree over all of `pts`: the median's samples.
void nearestDistances(const pcl::PointCloud<pcl::PointXYZ>::Ptr& pts,
                      const std::vector<std::size_t>& queries, std::vector<double>& out) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(pts);
  pcl::Indices nn(2);
  std::vector<float> d2(2);
  for (std::size_t k : queries) {
    // k = 2: the point itself, then its nearest neighbour; skip exact
    // duplicates by asking for more only when needed.
    if (tree.nearestKSearch(pts->points[k], 2, nn, d2) != 2) continue;
    double dist = std::sqrt(static_cast<double>(d2[1]));
    if (dist == 0.0) {
      pcl::Indices nn8(8);
      std::vector<float> d8(8);
      const int found = tree.nearestKSearch(pts->points[k], 8, nn8, d8);
      for (int j = 1; j < found; ++j) {
        if (d8[static_cast<std::size_t>(j)] > 0.0f) {
          dist = std::sqrt(static_cast<double>(d8[static_cast<std::size_t>(j)]));
          break;
        }
      }
    }
    if (dist > 0.0) out.push_back(dist);
  }
}

// The sampled estimate for a large scan: a few windows (cubes around
// evenly spread seed points) gathered in one pass over the scan, a kd-tree
// per window, and queries from each window's inner half only (whose nearest
// neighbour is inside the window). The cost is one read of every point and
// a few small trees, instead of a tree over millions of points.
void windowedDistances(const PointCloud& cloud, const std::vector<std::uint32_t>& idx,
                       std::size_t maxQueries, std::vector<double>& out) {
  constexpr std::size_t kWindows = 16;
  constexpr double kPointsPerWindow = 20000.0;
  const std::size_t n = idx.size();
  Bounds b;
  for (std::uint32_t i : idx) b.extend(cloud.positions[i]);
  const glm::vec3 extent = b.max - b.min;
  const double longest = std::max({extent.x, extent.y, extent.z, 1e-30f});
  // A surface spread over the box meets about (L / c)^2 cubes of side c.
  double side = longest * std::sqrt(kPointsPerWindow / static_cast<double>(n));
  for (int attempt = 0; attempt < 6; ++attempt) {
    std::vector<glm::vec3> seeds;
    for (std::size_t q = 0; q < kWindows; ++q)
      seeds.push_back(cloud.positions[idx[(2 * q + 1) * n / (2 * kWindows)]]);
    const float half = static_cast<float>(side * 0.5);
    std::vector<std::vector<std::size_t>> members(kWindows);
    std::size_t gathered = 0;
    for (std::uint32_t i : idx) {
      const glm::vec3& p = cloud.positions[i];
      for (std::size_t w = 0; w < kWindows; ++w) {
        const glm::vec3 d = glm::abs(p - seeds[w]);
        if (d.x <= half && d.y <= half && d.z <= half) {  // windows may overlap: in each
          members[w].push_back(i);
          ++gathered;
        }
      }
    }
    // Too few points to measure (a sparse or thin scan): larger windows.
    if (gathered < kWindows * 200 && attempt + 1 < 6) {
      side *= 3.0;
      continue;
    }
    const std::size_t perWindow = std::max<std::size_t>(1, maxQueries / kWindows);
    for (std::size_t w = 0; w < kWindows; ++w) {
      if (members[w].size() < 2) continue;
      auto pts = toPcl(cloud, &members[w]);
      std::vector<std::size_t> inner;
      const float quarter = half * 0.5f;
      for (std::size_t k = 0; k < members[w].size(); ++k) {
        const glm::vec3 d = glm::abs(cloud.positions[members[w][k]] - seeds[w]);
        if (d.x <= quarter && d.y <= quarter && d.z <= quarter) inner.push_back(k);
      }
      std::vector<std::size_t> queries;
      const std::size_t m = std::min(perWindow, inner.size());
      for (std::size_t q = 0; q < m; ++q) queries.push_back(inner[q * inner.size() / m]);
      nearestDistances(pts, queries, out);
    }
    return;
  }
}

}  // namespace

double computeSamplingInterval(PointCloud& cloud, std::size_t maxQueries, std::size_t exactLimit) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (cloud.scans.empty() && !cloud.empty())
    cloud.scans.push_back({cloud.name, cloud.size(), 0, 0, 0.0});
  // The points of each scan, grouped by one counting sort (4 bytes a point).
  const std::size_t scans = cloud.scans.size();
  std::vector<std::size_t> start(scans + 1, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    ++start[(cloud.scanIds.empty() ? 0 : cloud.scanIds[i]) + 1];
  for (std::size_t s = 0; s < scans; ++s) start[s + 1] += start[s];
  std::vector<std::uint32_t> grouped(cloud.size());
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < cloud.size(); ++i)
      grouped[next[cloud.scanIds.empty() ? 0 : cloud.scanIds[i]]++] = static_cast<std::uint32_t>(i);
  }
  std::vector<double> pooled;
  for (std::size_t s = 0; s < scans; ++s) {
    std::vector<std::uint32_t> idx;
    if (scans == 1)
      idx.swap(grouped);  // one scan (the common large case): no copy
    else
      idx.assign(grouped.begin() + static_cast<std::ptrdiff_t>(start[s]),
                 grouped.begin() + static_cast<std::ptrdiff_t>(start[s + 1]));
    cloud.scans[s].samplingInterval = 0.0;
    if (idx.size() < 2) continue;
    std::vector<double> d;
    if (idx.size() > exactLimit) {
      windowedDistances(cloud, idx, maxQueries, d);
    } else {
      std::vector<std::size_t> all(idx.begin(), idx.end());
      auto pts = toPcl(cloud, &all);
      // A deterministic, evenly spread subsample of query points.
      const std::size_t queries = std::min(maxQueries, idx.size());
      std::vector<std::size_t> q(queries);
      for (std::size_t k = 0; k < queries; ++k) q[k] = k * idx.size() / queries;
      nearestDistances(pts, q, d);
    }
    pooled.insert(pooled.end(), d.begin(), d.end());
    cloud.scans[s].samplingInterval = median(d);
  }
  cloud.samplingInterval = median(pooled);
  return cloud.samplingInterval;
}

struct PointFrameEstimator::Impl {
  const PointCloud* cloud = nullptr;
  int k = 16;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;

  // Point i's frame from PCA of its k nearest neighbours.
  void frameOf(std::size_t i, pcl::Indices& nn, std::vector<float>& d2, PointFrames& out) const {
    const int found = tree.nearestKSearch((*pts)[i], k, nn, d2);
    if (found < 3) return;
    // Covariance about the neighbourhood's mean (relative coordinates).
    const glm::dvec3 origin(cloud->positions[i]);
    glm::dvec3 mean(0.0);
    for (int j = 0; j < found; ++j)
      mean += glm::dvec3(cloud->positions[static_cast<std::size_t>(nn[j])]) - origin;
    mean /= found;
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (int j = 0; j < found; ++j) {
      const glm::dvec3 q =
          glm::dvec3(cloud->positions[static_cast<std::size_t>(nn[j])]) - origin - mean;
      const Eigen::Vector3d v(q.x, q.y, q.z);
      c += v * v.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
    const Eigen::Matrix3d& vec = solver.eigenvectors();  // ascending eigenvalues
    out.normals[i] = glm::vec3(vec(0, 0), vec(1, 0), vec(2, 0));
    out.e1[i] = glm::vec3(vec(0, 2), vec(1, 2), vec(2, 2));
    const double r2 = std::max(static_cast<double>(d2[static_cast<std::size_t>(found - 1)]), 1e-30);
    out.density[i] = static_cast<float>(found / (3.14159265358979 * r2));
  }
};

PointFrameEstimator::PointFrameEstimator(const PointCloud& cloud, int k)
    : impl_(std::make_unique<Impl>()) {
  if (k < 3) throw UsageError("point frames need k >= 3");
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  impl_->cloud = &cloud;
  impl_->k = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(k), cloud.size()));
  impl_->pts = toPcl(cloud);
  if (cloud.size() >= 3) impl_->tree.setInputCloud(impl_->pts);
}

PointFrameEstimator::~PointFrameEstimator() = default;

void PointFrameEstimator::compute(const std::uint32_t* ids, std::size_t n, PointFrames& out) const {
  const std::size_t points = impl_->cloud->size();
  if (out.normals.size() != points) {
    out.normals.assign(points, glm::vec3(0.0f, 0.0f, 1.0f));
    out.e1.assign(points, glm::vec3(1.0f, 0.0f, 0.0f));
    out.density.assign(points, 0.0f);
  }
  if (points < 3 || n == 0) return;
  auto work = [&](std::size_t begin, std::size_t end) {
    pcl::Indices nn(static_cast<std::size_t>(impl_->k));
    std::vector<float> d2(static_cast<std::size_t>(impl_->k));
    for (std::size_t j = begin; j < end; ++j) impl_->frameOf(ids[j], nn, d2, out);
  };
  // Two threads: this machine's cores; each point's frame is its own, so
  // the split does not change the result.
  if (n < 2048) {
    work(0, n);
    return;
  }
  const std::size_t half = n / 2;
  std::thread other(work, half, n);
  work(0, half);
  other.join();
}

PointFrames computePointFrames(const PointCloud& cloud, int k) {
  if (k < 3) throw UsageError("point frames need k >= 3");
  PointFrames out;
  const std::size_t n = cloud.size();
  out.normals.assign(n, glm::vec3(0.0f, 0.0f, 1.0f));
  out.e1.assign(n, glm::vec3(1.0f, 0.0f, 0.0f));
  out.density.assign(n, 0.0f);
  if (n < 3) return out;
  const PointFrameEstimator estimator(cloud, k);
  std::vector<std::uint32_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<std::uint32_t>(i);
  estimator.compute(all.data(), n, out);
  return out;
}

}  // namespace pbpr
