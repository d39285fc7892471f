#pragma once
// Supersampling's last step (EibprSettings::ssaa): a target drawn `factor`
// times the output size in each direction, reduced to the output size
// (shaders/downsample.frag). Colour: a box filter in linear light, encoded
// to sRGB. The screen's AOVs: depth and count from one sample per output
// pixel (the nearest), normal and e1 averaged and renormalised.

#include <memory>

#include "gl/objects.h"
#include "gl/program.h"
#include "passes/cluster_buffer.h"
#include "passes/frame_setup.h"

namespace pbpr {

class DownsamplePass {
 public:
  DownsamplePass();
  /// Reads `from` (factor 2 or 4 x the size of `to`), writes every target of `to`.
  void screen(const ScreenTargets& from, int factor, ScreenTargets& to) const;
  /// Reads colour attachment 0 of `from`, writes colour attachment 0 of `to`.
  void color(const gl::Framebuffer& from, int factor, gl::Framebuffer& to) const;

 private:
  /// The program for a factor (2 or 4), the screen's or the colour's, made
  /// on first use.
  const gl::Program& program(int factor, bool colorOnly) const;
  mutable std::unique_ptr<gl::Program> programs_[2][2];
  gl::VertexArray empty_;
};

/// Supersampled (`factor` > 1), the screen's reductions into `graph`: its
/// colour ("downsample", for the image) and, on demand, its AOVs
/// ("reduce-aovs": run in the frame when a later pass reads them, else when
/// Renderer::readAov first asks).
void declareScreenReductions(FrameGraph& graph, const DownsamplePass& downsample, int factor,
                             const FrameResources& res);

}  // namespace pbpr
