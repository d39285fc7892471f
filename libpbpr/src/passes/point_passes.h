#pragma once
// Steps 1 and 2 of E-IBPR (visibility and moments) behind one interface,
// in two implementations that the tests hold to the same results:
//   RasterPointPasses   OpenGL 3.3: GL_POINTS, depth test, additive blending
//   ComputePointPasses  OpenGL 4.3: compute shaders, atomicMin on depth and
//                       atomicAdd on 32-bit fixed-point moments
// The raster path leaves the cluster buffer's visibility and moments
// textures filled, the compute path its storage buffers (read in place).

#include <functional>
#include <glm/glm.hpp>

#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

using PassMark = std::function<void(const char*)>;

class PointPasses {
 public:
  virtual ~PointPasses() = default;
  /// Fills buffer.visibility and buffer.moments; `mark` is called after
  /// each of the two steps with its name (the profiler's hook).
  virtual void run(const GpuPointCloud& cloud, const PointPassParams& params, ClusterBuffer& buffer,
                   const PassMark& mark) = 0;
  /// How many times run() submits the points.
  virtual int pointDraws() const = 0;
  /// True when the moments stay in storage buffers bound at 2 (depths),
  /// 4 (max count) and 5 (fixed-point moments) for the resolve to read in
  /// place, instead of the cluster buffer's textures.
  virtual bool momentsInStorage() const { return false; }
};

class RasterPointPasses final : public PointPasses {
 public:
  RasterPointPasses();
  void run(const GpuPointCloud& cloud, const PointPassParams& params, ClusterBuffer& buffer,
           const PassMark& mark) override;
  int pointDraws() const override { return 2; }

 private:
  gl::Program visibility_;
  gl::Program moments_;
};

class ComputePointPasses final : public PointPasses {
 public:
  ComputePointPasses();
  void run(const GpuPointCloud& cloud, const PointPassParams& params, ClusterBuffer& buffer,
           const PassMark& mark) override;
  int pointDraws() const override { return 2; }
  bool momentsInStorage() const override { return true; }

 private:
  void resize(int pixels);
  gl::Program visibility_;
  gl::Program moments_;
  gl::Buffer depths_;
  gl::Buffer counts_;
  gl::Buffer maxCount_;
  gl::Buffer momentSums_;
  int pixels_ = 0;
};

}  // namespace pbpr
