#include "painterly/anchors.h"

#include <algorithm>
#include <cmath>

namespace pbpr {

StrokeAnchors::StrokeAnchors() = default;
StrokeAnchors::~StrokeAnchors() = default;
StrokeAnchors::StrokeAnchors(StrokeAnchors&&) noexcept = default;
StrokeAnchors& StrokeAnchors::operator=(StrokeAnchors&&) noexcept = default;

PointCloud StrokeAnchors::poolFromLod(const PointCloud& cloud, const PointLod& lod) {
  PointCloud pool;
  const double f = static_cast<double>(kAnchorPoolPoints) / static_cast<double>(cloud.size());
  pool.positions.reserve(kAnchorPoolPoints + lod.chunks.size());
  if (cloud.hasColor()) pool.colors.reserve(pool.positions.capacity());
  for (const LodChunk& c : lod.chunks) {
    const auto take = static_cast<std::uint32_t>(std::ceil(c.count * f));
    for (std::uint32_t k = 0; k < std::min(take, c.count); ++k) {
      const std::size_t i = c.first + k;
      pool.positions.push_back(cloud.positions[i]);
      if (cloud.hasColor()) pool.colors.push_back(cloud.colors[i]);
      // What colour by attribute reads.
      if (cloud.hasIntensity()) pool.intensities.push_back(cloud.intensities[i]);
      if (cloud.hasClassification()) pool.classifications.push_back(cloud.classifications[i]);
      if (!cloud.scanIds.empty()) pool.scanIds.push_back(cloud.scanIds[i]);
    }
  }
  return pool;
}

StrokeAnchors::StrokeAnchors(PointCloud&& pool)
    : pool_(std::make_unique<PointCloud>(std::move(pool))) {
  if (pool_->empty()) return;
  estimator_ = std::make_unique<PointFrameEstimator>(*pool_, 16);
  hasFrame_.assign(pool_->size(), false);
  constexpr std::size_t kDensitySample = 20000;
  std::vector<std::uint32_t> sample;
  const std::size_t m = std::min(kDensitySample, pool_->size());
  for (std::size_t k = 0; k < m; ++k)
    sample.push_back(static_cast<std::uint32_t>(k * pool_->size() / m));
  estimator_->compute(sample.data(), sample.size(), frames_);
  std::vector<float> d;
  d.reserve(sample.size());
  for (std::uint32_t i : sample) {
    hasFrame_[i] = true;
    d.push_back(frames_.density[i]);
  }
  // A low quantile (2%): the stroke pass submits the prefix of the hash
  // order that a density this low asks for (with headroom), so the sparse
  // parts of a scan (grazing surfaces, the edges of scans) keep their
  // strokes; 10% lost about 4% of the painting's pixels to missing strokes.
  const std::size_t q = d.size() / 50;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(q), d.end());
  lowDensity_ = std::max(d[q], 1e-30f);
}

const GpuPointCloud& StrokeAnchors::gpu() {
  if (!gpu_) {
    if (!pool_) pool_ = std::make_unique<PointCloud>();
    gpu_.emplace(*pool_);
    gpu_->setFrames(frames_.normals, frames_.e1, frames_.density);
    if (shownColors_) gpu_->setColors(*shownColors_);
  }
  return *gpu_;
}

const PointCloud& StrokeAnchors::pool() const {
  static const PointCloud none;
  return pool_ ? *pool_ : none;
}

void StrokeAnchors::setColors(std::vector<glm::u8vec3> colors) {
  shownColors_ = std::move(colors);
  if (gpu_) gpu_->setColors(*shownColors_);
}

void StrokeAnchors::ensureFrames(const std::vector<std::uint32_t>& ids, std::size_t n) {
  std::vector<std::uint32_t> missing;
  for (std::size_t k = 0; k < std::min(n, ids.size()); ++k)
    if (!hasFrame_[ids[k]]) missing.push_back(ids[k]);
  if (missing.empty()) return;
  estimator_->compute(missing.data(), missing.size(), frames_);
  for (std::uint32_t i : missing) hasFrame_[i] = true;
  // A GPU copy made now takes every frame; one made before takes the new.
  const bool made = gpu_.has_value();
  gpu();
  if (made) gpu_->updateFrames(missing, frames_.normals, frames_.e1, frames_.density);
}

}  // namespace pbpr
