#pragma once
// The frame's images on the CPU: the readback pass (pass one's image), and
// what a frame leaves for Renderer::readAov afterwards (FrameOutputs): the
// screen, or supersampled its colour's reduction and its AOVs' reduction,
// made the first time readAov asks for one (the frame graph's deferred
// "reduce-aovs"), so that a frame whose AOVs nobody reads does not pay for
// them.

#include <pbpr/eibpr.h>

#include <cstddef>
#include <functional>
#include <opencv2/core.hpp>

#include "gl/objects.h"
#include "passes/cluster_buffer.h"
#include "passes/frame_graph.h"
#include "passes/frame_setup.h"

namespace pbpr {

/// Colour attachment `attachment` of `fb` as BGR8, or as BGRA8 with
/// straight alpha when `transparent` (the targets hold premultiplied colour).
cv::Mat readImage(const gl::Framebuffer& fb, std::size_t attachment, bool transparent);
/// An AOV but the colour of `screen`, as Renderer::readAov gives it.
cv::Mat readScreenAov(const ScreenTargets& screen, Aov aov);

/// Pass one's image into `graph`: the screen's colour, or its reduction.
void declareReadback(FrameGraph& graph, const FrameResources& res, bool transparent);

class FrameOutputs {
 public:
  explicit FrameOutputs(const TargetPool& pool) : pool_(pool) {}
  /// After a frame drawn at `ssaa`: the AOVs' reduction if it was deferred.
  void keep(int ssaa, bool transparent, std::function<void()> reduceAovs);
  /// Before a frame: the last frame's deferred reduction must not run on
  /// targets the new frame may remake.
  void forget() { reduceAovs_ = nullptr; }
  bool empty() const { return screen() == nullptr; }
  /// An AOV of the last frame at the output size.
  cv::Mat readAov(Aov aov) const;
  /// The last frame's resolved buffer, or null.
  const ResolvedBuffer* resolved() const;

 private:
  const ScreenTargets* screen() const;
  const TargetPool& pool_;
  int factor_ = 1;
  bool transparent_ = false;
  mutable std::function<void()> reduceAovs_;
};

}  // namespace pbpr
