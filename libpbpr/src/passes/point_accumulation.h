#pragma once
// Steps 1 and 2 of E-IBPR (visibility and moments) behind one interface,
// in two implementations that the tests hold to the same results:
//   RasterPointAccumulation   OpenGL 3.3: GL_POINTS, depth test, additive blending
//   ComputePointAccumulation  OpenGL 4.3: compute shaders, atomicMin on depth and
//                       atomicAdd on 32-bit fixed-point moments
// Both draw the ranges of a PointSelection (the LOD's choice for the frame).
// The raster path leaves the cluster buffer's visibility and moments
// textures filled, the compute path its storage buffers (read in place).

#include <functional>
#include <glm/glm.hpp>
#include <vector>

#include "gl/compute.h"
#include "gl/program.h"
#include "lod/point_lod.h"
#include "passes/cluster_buffer.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

using PassMark = std::function<void(const char*)>;

class PointAccumulation {
 public:
  virtual ~PointAccumulation() = default;
  /// Fills buffer.visibility and buffer.moments from the selected points;
  /// `mark` is called after each of the two steps with its name (the
  /// profiler's hook).
  virtual void run(const GpuPointCloud& cloud, const PointSelection& selection,
                   const AccumulationParams& params, ClusterBuffer& buffer, const PassMark& mark) = 0;
  /// How many times run() submits the points.
  virtual int pointDraws() const = 0;
  /// True when the moments stay in storage buffers bound at 2 (depths),
  /// 4 (max count) and 5 (fixed-point moments) for the resolve to read in
  /// place, instead of the cluster buffer's textures.
  virtual bool momentsInStorage() const { return false; }
  /// Whether the last run's visibility step reached any buffer pixel (waits
  /// for the GPU): the guard against a pass that silently drew nothing.
  virtual bool coveredAny() const = 0;
  /// Dispatches or draws the last run needed (more than 2 when a GL limit
  /// split the points).
  virtual int submissions() const { return 2; }
};

class RasterPointAccumulation final : public PointAccumulation {
 public:
  RasterPointAccumulation();
  void run(const GpuPointCloud& cloud, const PointSelection& selection,
           const AccumulationParams& params, ClusterBuffer& buffer, const PassMark& mark) override;
  int pointDraws() const override { return 2; }
  bool coveredAny() const override { return covered_.anyPassed(); }

 private:
  gl::Program visibility_;
  gl::Program moments_;
  gl::AnySamplesQuery covered_;
};

class ComputePointAccumulation final : public PointAccumulation {
 public:
  /// Throws Error naming the limit when the context's limits leave no way
  /// to bind the points.
  ComputePointAccumulation();
  void run(const GpuPointCloud& cloud, const PointSelection& selection,
           const AccumulationParams& params, ClusterBuffer& buffer, const PassMark& mark) override;
  int pointDraws() const override { return 2; }
  bool momentsInStorage() const override { return true; }
  bool coveredAny() const override;
  int submissions() const override { return submissions_; }
  const gl::Limits& limits() const { return limits_; }

 private:
  // A span of the cloud bound as one storage range, and the selected
  // ranges inside it (start relative to the span, running total).
  struct Window {
    std::size_t base = 0;   ///< first point of the span
    std::size_t count = 0;  ///< points in the span
    std::uint64_t threads = 0;
    std::vector<std::uint32_t> table;  ///< (start, prefix) pairs, then each group's first range
    std::uint32_t ranges = 0;
  };
  std::vector<Window> windowsFor(const GpuPointCloud& cloud, const PointSelection& selection) const;
  void bindWindow(const GpuPointCloud& cloud, const Window& w, std::size_t index);
  void resize(int pixels);

  gl::Limits limits_;
  gl::Program visibility_;
  gl::Program moments_;
  gl::Buffer depths_;
  gl::Buffer counts_;
  gl::Buffer maxCount_;
  gl::Buffer momentSums_;
  gl::Buffer covered_;
  std::vector<gl::Buffer> tables_;
  int pixels_ = 0;
  int submissions_ = 2;
};

}  // namespace pbpr
