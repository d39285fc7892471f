#pragma once
// The screen-sized targets of a frame (pass one's screen, pass two's
// canvas) and, supersampled (EibprSettings::ssaa), their reduction to the
// output size. The screen and the canvas are drawn at ssaa x the output
// size; with ssaa > 1 a frame reduces the screen's colour and the canvas
// (reduceScreenColor, reduceCanvas), while the screen's AOVs are reduced
// the first time readAov asks for one after the frame: a cache, so that a
// frame whose AOVs nobody reads (pass one's image alone) does not pay for
// them.

#include <pbpr/eibpr.h>

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>

#include "gl/objects.h"
#include "passes/cluster_buffer.h"
#include "passes/downsample_pass.h"

namespace pbpr {

/// `fb`, (re)made when its size or format differs: one colour attachment
/// of `format`, a depth attachment when `withDepth`.
gl::Framebuffer& sizedTarget(gl::Framebuffer& fb, int width, int height, bool withDepth,
                             GLenum format = GL_RGBA8);

class FrameTargets {
 public:
  /// The limits of the context the targets are made in.
  explicit FrameTargets(const gl::TargetLimits& limits) : limits_(limits) {}

  /// The screen for a frame of `settings`, ssaa x its size, cleared of the
  /// last frame's pending reduction; throws UsageError when that size is
  /// beyond the context's render targets. Without supersampling the output
  /// targets are freed.
  ScreenTargets& screenFor(const EibprSettings& settings);
  /// Pass two's canvas (sRGB), the screen's size.
  gl::Framebuffer& canvas();
  /// Supersampled: the screen's colour reduced; its AOVs left for readAov.
  void reduceScreenColor();
  /// Supersampled: the canvas reduced.
  void reduceCanvas();

  bool empty() const { return screen_ == nullptr; }
  const gl::TargetLimits& limits() const { return limits_; }
  /// The last frame's image: the screen's colour, or its reduction; BGR8,
  /// or BGRA8 with straight alpha when the frame's background was
  /// transparent (the targets hold premultiplied colour).
  cv::Mat readColor() const;
  /// The painting: the canvas, or its reduction; BGR8 or BGRA8 as readColor.
  cv::Mat readPainted() const;
  /// An AOV of the last frame at the output size (Renderer::readAov).
  cv::Mat readAov(Aov aov) const;
  /// Bytes of the targets held.
  std::size_t gpuBytes() const;

 private:
  /// The AOVs' targets: the screen itself, or its reduction, made here when
  /// this frame's is still pending.
  const ScreenTargets& aovTargets() const;
  int outputWidth() const { return screen_->width() / factor_; }
  int outputHeight() const { return screen_->height() / factor_; }

  gl::TargetLimits limits_;
  int factor_ = 1;            ///< the ssaa the screen was last drawn with
  bool transparent_ = false;  ///< the last frame's background was transparent
  std::unique_ptr<ScreenTargets> screen_;
  gl::Framebuffer canvas_{gl::NoCreate};
  // Supersampled only: the reductions and the pass that makes them.
  std::unique_ptr<DownsamplePass> downsample_;
  gl::Framebuffer outputColor_{gl::NoCreate};
  gl::Framebuffer outputCanvas_{gl::NoCreate};
  mutable std::unique_ptr<ScreenTargets> outputAovs_;
  mutable bool aovsPending_ = false;  ///< outputAovs_ not yet reduced from this frame's screen
};

}  // namespace pbpr
