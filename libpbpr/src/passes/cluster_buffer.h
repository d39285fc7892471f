#pragma once
// The resources pass one's steps hand each other, each a named type: what a
// pass reads it takes as `const`, what it writes as non-const (the frame's
// pass list in renderer.cpp reads them off the signatures).
//
//   NearestDepth   step 1: linear eye depth of the nearest point per buffer
//                  pixel (0 / ~0u: empty)
//   MomentSums     step 2: sum q, sum q q^T, sum colour, count per pixel
//                  (and the sum of the file's normals, NormalMode::File)
//   ResolvedBuffer step 3: the PCA per cluster (ResolvedTarget)
//   LinkTarget     the topology: which neighbours join, which need splats
//   ScreenTargets  step 4: the shaded surface and its AOVs (ScreenTarget)
//
// The frame graph makes each from a TargetDesc (the buffer's or the
// screen's size) and keeps it across frames (passes/frame_graph.h).
//
// The raster path keeps steps 1 and 2 in textures, the compute path in
// storage buffers; each resource holds both forms and says which is filled.

#include <glm/glm.hpp>

#include "gl/objects.h"
#include "passes/frame_graph.h"
#include "passes/resources.h"

namespace pbpr {
/// The coefficients of `projection` that eyeOnPixelRay (shaders/common.glsl)
/// takes: P[0][0], P[1][1] and the off-centre terms P[2][0], P[2][1].
inline glm::vec4 pixelRay(const glm::mat4& projection) {
  return {projection[0][0], projection[1][1], projection[2][0], projection[2][1]};
}
}  // namespace pbpr

namespace pbpr {

struct NearestDepth {
  NearestDepth(int w, int h);
  gl::Framebuffer target;  ///< raster: R32F and a depth attachment for the depth test
  /// Compute: float bits per pixel (~0u empty), points per pixel and their
  /// maximum (what sizes the moments' fixed point).
  gl::Buffer words{gl::NoCreate};
  gl::Buffer counts{gl::NoCreate};
  gl::Buffer maxCount{gl::NoCreate};
  bool inStorage = false;  ///< the last accumulation filled the storage form
};

struct MomentSums {
  MomentSums(int w, int h);
  /// Raster: kMomentTargets RGBA32F targets (PBPR_MOMENTS_*).
  gl::Framebuffer targets;
  /// Compute: PBPR_MOMENTS_PER_PIXEL (16) fixed-point sums a pixel.
  gl::Buffer sums{gl::NoCreate};
  bool inStorage = false;  ///< the last accumulation filled the storage form
};

struct ResolvedBuffer {
  ResolvedBuffer(int w, int h);
  const gl::Texture2D& operator[](ResolvedTarget t) const {
    return targets.color(static_cast<std::size_t>(t));
  }
  gl::Framebuffer targets;  ///< kResolvedTargets RGBA32F
};

struct LinkTarget {
  LinkTarget(int w, int h);
  gl::Framebuffer target;  ///< R32F topology bits (topology.frag)
};

/// The screen-resolution targets of the surface pass (ScreenTarget):
/// colour SRGB8_ALPHA8 (linear light stored sRGB-encoded), normal RGBA16F,
/// depth R32F, e1 RGBA16F, count R32F, and a depth attachment (unless
/// `withDepth` is false: the supersampled screen's reduction).
struct ScreenTargets {
  ScreenTargets(int w, int h, bool withDepth = true);
  /// Binds the targets and clears them for a surface: colour to the
  /// background (linear, premultiplied: alpha 0 for a transparent one),
  /// the AOVs to 0, depth to far; depth test on, no blending, sRGB writes on.
  void beginSurface(const glm::vec4& background);
  const gl::Texture2D& operator[](ScreenTarget t) const {
    return surface.color(static_cast<std::size_t>(t));
  }
  int width() const { return surface.width(); }
  int height() const { return surface.height(); }
  gl::Framebuffer surface;
};

// The graph's side: made from a description (its size; the screen's
// depth attachment), and the GL objects a pass binds of each.
template <>
std::unique_ptr<ScreenTargets> makeTarget(const TargetDesc& desc);
void listGlNames(const NearestDepth& r, std::vector<gl::ObjectName>& out);
void listGlNames(const MomentSums& r, std::vector<gl::ObjectName>& out);
void listGlNames(const ResolvedBuffer& r, std::vector<gl::ObjectName>& out);
void listGlNames(const LinkTarget& r, std::vector<gl::ObjectName>& out);
void listGlNames(const ScreenTargets& r, std::vector<gl::ObjectName>& out);

/// What the point passes need about the frame.
struct AccumulationParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};  ///< the buffer's (a tile's: its part of the whole frustum)
  /// The whole image's buffer, pixels (a tile's buffer is part of it; the
  /// compute path's fixed point is bounded by the whole frame's rays); 0:
  /// the buffer's own size.
  glm::vec2 frameBufferSize{0.0f};
  float gamma = 0.0f;
  glm::vec3 materialColor{0.8f};
  bool fileNormals = false;  ///< sum the cloud's own normals too (NormalMode::File)
};

}  // namespace pbpr
