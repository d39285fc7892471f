#pragma once
// The points anchored strokes stand on, with their frames. Prepared with
// the cloud (PreparedCloud, on any thread): the pool (the cloud itself up
// to kAnchorPoolPoints, in input order, else the same share of every LOD
// chunk's shuffled prefix: a uniform subsample), a kd-tree over it, the
// frames of an evenly spread sample and, from them, the low density
// quantile that sizes each layer's candidate prefix. The GPU copy is made
// on the first painterly frame; the other anchors get their frames when a
// frame first submits them (ensureFrames).

#include <pbpr/point_frames.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "lod/point_lod.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

/// A million points hold strokes for images far beyond 1024 x 1024 at
/// every layer; their kd-tree takes about a second.
inline constexpr std::size_t kAnchorPoolPoints = 1000000;

class StrokeAnchors {
 public:
  StrokeAnchors();
  ~StrokeAnchors();
  StrokeAnchors(StrokeAnchors&&) noexcept;
  StrokeAnchors& operator=(StrokeAnchors&&) noexcept;

  /// The CPU part. `pool` is the anchors' points: the cloud in input order
  /// when it has at most kAnchorPoolPoints, else poolFromLod()'s.
  explicit StrokeAnchors(PointCloud&& pool);
  /// kAnchorPoolPoints of `cloud` (binned by `lod`): the same share of
  /// every chunk's prefix.
  static PointCloud poolFromLod(const PointCloud& cloud, const PointLod& lod);

  bool empty() const { return count() == 0; }
  std::size_t count() const { return pool_ ? pool_->size() : 0; }
  float lowDensity() const { return lowDensity_; }
  /// The GPU copy with the frames computed so far; uploaded on first use
  /// (a GL context must be current).
  const GpuPointCloud& gpu();
  /// Frames for the first `n` of `ids` that lack one, uploaded.
  void ensureFrames(const std::vector<std::uint32_t>& ids, std::size_t n);
  /// Points per unit area around each anchor, by id; valid where a frame
  /// was computed (ensureFrames).
  const std::vector<float>& densities() const { return frames_.density; }
  std::size_t gpuBytes() const { return gpu_ ? gpu_->gpuBytes() : 0; }
  /// The GPU copy's objects, once made (the frame graph's check).
  void listGlNames(std::vector<gl::ObjectName>& out) const {
    if (gpu_) gpu_->listGlNames(out);
  }
  /// The anchors' points: positions, colours and what colour by attribute
  /// reads (intensities, classes, scan ids).
  const PointCloud& pool() const;
  /// The colours the strokes show (colour by attribute; empty: the
  /// material colour), uploaded now or with the GPU copy.
  void setColors(std::vector<glm::u8vec3> colors);

 private:
  // Behind a pointer: the estimator holds the pool's address, which a move
  // of the anchors must not change.
  std::unique_ptr<PointCloud> pool_;
  std::unique_ptr<PointFrameEstimator> estimator_;  // kd-tree over *pool_
  PointFrames frames_;                              // where hasFrame_ is set
  std::vector<bool> hasFrame_;
  float lowDensity_ = 1.0f;
  std::optional<GpuPointCloud> gpu_;
  std::optional<std::vector<glm::u8vec3>> shownColors_;  // when set: instead of the pool's
};

inline void listGlNames(const StrokeAnchors& anchors, std::vector<gl::ObjectName>& out) {
  anchors.listGlNames(out);
}

}  // namespace pbpr
