#pragma once
// Steps 1 and 2 of E-IBPR (visibility and moments): the selected points
// into the reduced buffer, behind one interface, in two implementations
// that the tests hold to the same results:
//   RasterPointAccumulation   OpenGL 3.3: GL_POINTS, depth test, additive
//                             blending, into the resources' textures
//   ComputePointAccumulation  OpenGL 4.3: compute shaders, atomicMin on depth
//                             and atomicAdd on 32-bit fixed-point moments,
//                             into the resources' storage buffers
// Both draw the ranges of a PointSelection (the LOD's choice for the frame).

#include <glm/glm.hpp>
#include <vector>

#include "gl/compute.h"
#include "gl/program.h"
#include "lod/point_lod.h"
#include "passes/cluster_buffer.h"
#include "passes/frame_setup.h"
#include "passes/gpu_point_cloud.h"

namespace pbpr {

/// What both steps read: the points, the frame's selection of them, the
/// camera and gamma.
struct PointInput {
  const GpuPointCloud& cloud;
  const PointSelection& selection;
  const AccumulationParams& params;
};

class PointAccumulation {
 public:
  virtual ~PointAccumulation() = default;
  /// Step 1: reads the points, writes `depth`.
  virtual void visibility(const PointInput& in, NearestDepth& depth) = 0;
  /// Step 2: reads the points and `depth`, writes `moments`.
  virtual void moments(const PointInput& in, const NearestDepth& depth, MomentSums& moments) = 0;
  /// How many times a frame submits the points: twice, once a step.
  int pointDraws() const { return 2; }
  /// Whether the last visibility step reached any buffer pixel (waits for
  /// the GPU): the guard against a pass that silently drew nothing.
  virtual bool coveredAny() const = 0;
  /// Dispatches or draws the last frame needed (more than 2 when a GL
  /// limit split the points).
  virtual int submissions() const { return 2; }
};

class RasterPointAccumulation final : public PointAccumulation {
 public:
  RasterPointAccumulation();
  void visibility(const PointInput& in, NearestDepth& depth) override;
  void moments(const PointInput& in, const NearestDepth& depth, MomentSums& moments) override;
  bool coveredAny() const override { return covered_.anyPassed(); }

 private:
  gl::Program visibility_;
  gl::ProgramVariants moments_;  // switch FILE_NORMALS (NormalMode::File)
  gl::AnySamplesQuery covered_;
};

class ComputePointAccumulation final : public PointAccumulation {
 public:
  /// Throws Error naming the limit when the context's limits leave no way
  /// to bind the points.
  ComputePointAccumulation();
  void visibility(const PointInput& in, NearestDepth& depth) override;
  void moments(const PointInput& in, const NearestDepth& depth, MomentSums& moments) override;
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
  void bindWindow(const GpuPointCloud& cloud, const Window& w, std::size_t index) const;
  /// The windows of the last visibility() (moments() follows it with the
  /// same selection) through `program`, set up and in use.
  void runOverWindows(const gl::Program& program, const GpuPointCloud& cloud);
  /// The moments' bytes for `pixels`; throws Error naming the limit.
  std::size_t momentBytes(int pixels) const;

  gl::Limits limits_;
  gl::Program visibility_;
  gl::ProgramVariants moments_;  // switch FILE_NORMALS (NormalMode::File)
  gl::Buffer covered_;
  std::vector<Window> windows_;
  std::vector<gl::Buffer> tables_;
  int submissions_ = 2;
};

/// Steps 1 and 2 into `graph`: visibility (points, selection -> nearest
/// depth) and moments (and the nearest depth -> moment sums), their
/// parameters from `setup`.
void declarePointPasses(FrameGraph& graph, PointAccumulation& accumulate, const FrameSetup& setup,
                        const FrameResources& res);

}  // namespace pbpr
