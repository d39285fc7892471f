#pragma once
// Pass two as passes of the frame graph: the strokes over a canvas from
// pass one's buffers, the canvas's reduction (supersampled), and the
// post-processing, which writes the frame's image.

#include <pbpr/painterly.h>
#include <pbpr/post.h>

#include "painterly/anchors.h"
#include "painterly/strokes.h"
#include "passes/downsample_pass.h"
#include "passes/frame_graph.h"
#include "passes/frame_setup.h"

namespace pbpr {

struct PassTwo {
  StrokePass& strokes;
  const DownsamplePass& downsample;
  StrokeAnchors& anchors;
  const PainterlySettings& settings;
  CanvasView canvas;  ///< the frame's camera and the scene's anchor, for a grain that moves
};

/// The strokes' parameters for a frame.
StrokeFrame strokeFrame(const FrameSetup& setup, float lowDensity);

void declarePassTwo(FrameGraph& graph, const PassTwo& two, const FrameSetup& setup,
                    const FrameResources& res);

}  // namespace pbpr
