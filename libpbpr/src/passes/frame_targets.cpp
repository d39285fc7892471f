#include "passes/frame_targets.h"

#include <pbpr/error.h>

#include <opencv2/imgproc.hpp>
#include <utility>

#include "image/alpha.h"

namespace pbpr {

cv::Mat readImage(const gl::Framebuffer& fb, std::size_t attachment, bool transparent) {
  cv::Mat bgra = fb.readColor8(attachment);
  if (transparent) {
    unpremultiplySrgb(bgra);
    return bgra;
  }
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}

cv::Mat readScreenAov(const ScreenTargets& screen, Aov aov) {
  const gl::Framebuffer& fb = screen.surface;
  auto index = [](ScreenTarget t) { return static_cast<std::size_t>(t); };
  switch (aov) {
    case Aov::Color: break;  // readImage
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

void declareReadback(FrameGraph& graph, const FrameResources& res, bool transparent) {
  graph.pass(
      "readback",
      [&](Builder& b) {
        if (res.outputColor.valid())
          b.read(res.outputColor);
        else
          b.read(res.screen);
        b.write(res.image);
      },
      [res, transparent](const Resources& r) {
        const auto color = static_cast<std::size_t>(ScreenTarget::Color);
        r.get(res.image) = res.outputColor.valid()
                               ? readImage(r.get(res.outputColor), 0, transparent)
                               : readImage(r.get(res.screen).surface, color, transparent);
      });
}

void FrameOutputs::keep(int ssaa, bool transparent, std::function<void()> reduceAovs) {
  factor_ = ssaa;
  transparent_ = transparent;
  reduceAovs_ = std::move(reduceAovs);
}

const ScreenTargets* FrameOutputs::screen() const {
  return pool_.find<ScreenTargets>("screen");
}

const ResolvedBuffer* FrameOutputs::resolved() const {
  return pool_.find<ResolvedBuffer>("resolved");
}

cv::Mat FrameOutputs::readAov(Aov aov) const {
  const ScreenTargets* drawn = screen();
  if (!drawn) throw Error("readAov: nothing rendered yet");
  if (factor_ == 1) {
    const auto color = static_cast<std::size_t>(ScreenTarget::Color);
    return aov == Aov::Color ? readImage(drawn->surface, color, transparent_)
                             : readScreenAov(*drawn, aov);
  }
  if (aov == Aov::Color) {
    const gl::Framebuffer* reduced = pool_.find<gl::Framebuffer>("output-screen");
    if (!reduced) throw Error("readAov: the last frame's image was not reduced");
    return readImage(*reduced, 0, transparent_);
  }
  if (reduceAovs_) std::exchange(reduceAovs_, nullptr)();
  const ScreenTargets* reduced = pool_.find<ScreenTargets>("output-aovs");
  if (!reduced) throw Error("readAov: the last frame's AOVs were not reduced");
  return readScreenAov(*reduced, aov);
}

}  // namespace pbpr
