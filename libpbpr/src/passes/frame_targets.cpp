#include "passes/frame_targets.h"

#include <pbpr/error.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

#include "image/alpha.h"

namespace pbpr {

gl::Framebuffer& sizedTarget(gl::Framebuffer& fb, int width, int height, bool withDepth,
                             GLenum format) {
  if (!fb || fb.width() != width || fb.height() != height || fb.color(0).internalFormat() != format)
    fb = gl::Framebuffer(width, height, {format}, withDepth);
  return fb;
}

ScreenTargets& FrameTargets::screenFor(const EibprSettings& settings) {
  const int n = settings.ssaa;
  const int w = settings.width * n;
  const int h = settings.height * n;
  const gl::TargetLimits& l = limits_;
  const int maxSide =
      std::min({l.maxTextureSize, l.maxRenderbufferSize, l.maxViewportWidth, l.maxViewportHeight});
  if (w > maxSide || h > maxSide) {
    throw UsageError("ssaa " + std::to_string(n) + " draws " + std::to_string(settings.width) +
                     " x " + std::to_string(settings.height) + " at " + std::to_string(w) + " x " +
                     std::to_string(h) +
                     ", beyond this context's render targets (GL_MAX_TEXTURE_SIZE " +
                     std::to_string(l.maxTextureSize) + ", GL_MAX_RENDERBUFFER_SIZE " +
                     std::to_string(l.maxRenderbufferSize) + ", GL_MAX_VIEWPORT_DIMS " +
                     std::to_string(l.maxViewportWidth) + " x " +
                     std::to_string(l.maxViewportHeight) + "): use a smaller ssaa or image size");
  }
  if (n == 1) {
    outputAovs_.reset();
    outputColor_ = gl::Framebuffer(gl::NoCreate);
    outputCanvas_ = gl::Framebuffer(gl::NoCreate);
  } else if (!downsample_) {
    downsample_ = std::make_unique<DownsamplePass>();
  }
  factor_ = n;
  transparent_ = settings.transparentBackground;
  aovsPending_ = false;
  if (!screen_ || screen_->width() != w || screen_->height() != h)
    screen_ = std::make_unique<ScreenTargets>(w, h);
  return *screen_;
}

gl::Framebuffer& FrameTargets::canvas() {
  return sizedTarget(canvas_, screen_->width(), screen_->height(), false, GL_SRGB8_ALPHA8);
}

void FrameTargets::reduceScreenColor() {
  if (factor_ == 1) return;
  downsample_->color(
      screen_->surface, factor_,
      sizedTarget(outputColor_, outputWidth(), outputHeight(), false, GL_SRGB8_ALPHA8));
  aovsPending_ = true;
}

void FrameTargets::reduceCanvas() {
  if (factor_ == 1) return;
  downsample_->color(
      canvas_, factor_,
      sizedTarget(outputCanvas_, outputWidth(), outputHeight(), false, GL_SRGB8_ALPHA8));
}

const ScreenTargets& FrameTargets::aovTargets() const {
  if (factor_ == 1) return *screen_;
  if (aovsPending_) {
    if (!outputAovs_ || outputAovs_->width() != outputWidth() ||
        outputAovs_->height() != outputHeight())
      outputAovs_ = std::make_unique<ScreenTargets>(outputWidth(), outputHeight(), false);
    downsample_->screen(*screen_, factor_, *outputAovs_);
    aovsPending_ = false;
  }
  return *outputAovs_;
}

namespace {
// BGR8, or straight-alpha BGRA8 (the target holds premultiplied colour).
cv::Mat imageOf(const gl::Framebuffer& fb, std::size_t attachment, bool alpha) {
  cv::Mat bgra = fb.readColor8(attachment);
  if (alpha) {
    unpremultiplySrgb(bgra);
    return bgra;
  }
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}
}  // namespace

cv::Mat FrameTargets::readColor() const {
  if (factor_ > 1) return imageOf(outputColor_, 0, transparent_);  // reduced by the frame already
  return imageOf(screen_->surface, static_cast<std::size_t>(ScreenTarget::Color), transparent_);
}

cv::Mat FrameTargets::readPainted() const {
  return imageOf(factor_ > 1 ? outputCanvas_ : canvas_, 0, transparent_);
}

cv::Mat FrameTargets::readAov(Aov aov) const {
  if (aov == Aov::Color) return readColor();
  const gl::Framebuffer& fb = aovTargets().surface;
  auto index = [](ScreenTarget t) { return static_cast<std::size_t>(t); };
  switch (aov) {
    case Aov::Color: break;  // above
    case Aov::Normal:
    case Aov::E1: {
      const cv::Mat rgba =
          fb.readColor32F(index(aov == Aov::Normal ? ScreenTarget::Normal : ScreenTarget::E1));
      cv::Mat xyz;
      cv::cvtColor(rgba, xyz, cv::COLOR_RGBA2RGB);  // drops w; keeps x, y, z order
      return xyz;
    }
    case Aov::Depth:
    case Aov::Count: {
      const cv::Mat rgba =
          fb.readColor32F(index(aov == Aov::Depth ? ScreenTarget::Depth : ScreenTarget::Count));
      cv::Mat one;
      cv::extractChannel(rgba, one, 0);
      return one;
    }
  }
  throw Error("readAov: unknown AOV");
}

std::size_t FrameTargets::gpuBytes() const {
  const auto pixels = [](int w, int h) { return static_cast<std::size_t>(w) * h; };
  std::size_t b = 0;
  // Their formats' bytes a pixel: colour, normal, depth, e1, count (and the
  // screen's depth attachment).
  if (screen_) b += pixels(screen_->width(), screen_->height()) * (4 + 8 + 4 + 8 + 4 + 4);
  if (outputAovs_) b += pixels(outputAovs_->width(), outputAovs_->height()) * (4 + 8 + 4 + 8 + 4);
  for (const gl::Framebuffer* fb : {&canvas_, &outputColor_, &outputCanvas_})
    if (*fb) b += pixels(fb->width(), fb->height()) * 4;
  return b;
}

}  // namespace pbpr
