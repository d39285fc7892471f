#pragma once
// postProcess (pbpr/post.h) in its two parts, for a frame drawn in tiles
// (tiled_render.cpp): the edge mask needs pass one's AOVs, which a tile
// has with a margin, so each tile makes its part of the mask; the rest
// (saturation, quantisation, the edge and grain gains) runs once on the
// stitched image, so that the grain is the whole image's.

#include <pbpr/painterly.h>
#include <pbpr/post.h>

#include <cstdint>
#include <opencv2/core.hpp>

namespace pbpr {

/// The edge-darkening mask (CV_8UC1, 0..255) of images `size` large from
/// pass one's depth and normal (as postProcess takes them, with its
/// `bufferPixel`); empty when edge darkening is off or both are empty. The result may share a
/// per-thread buffer that the next call overwrites: copy what is kept.
cv::Mat postEdgeMask(const cv::Mat& depth, const cv::Mat& normal, const PostSettings& post,
                     cv::Size size, float bufferPixel = 1.0f);

/// How far (output pixels) postEdgeMask reads the AOVs around a pixel at a
/// buffer pixel of `bufferPixel` output pixels: a tile's margin must hold
/// it for the tiles' masks to join.
int postEdgeReach(float bufferPixel);

/// The canvas grain (CV_32FC1, mean about 0, largest |value| about 1) of
/// the part `window` of an image `whole` large, in post.grainSpace (`view`
/// required by the dynamic and surface spaces; the surface space reads
/// `depth` and `normal`, pass one's AOVs of the window, `normal` may be
/// empty); empty when the grain is off. The screen space's grain is of the
/// whole image only (window = whole). Throws UsageError when `view` is
/// missing.
cv::Mat postGrain(const PostSettings& post, std::uint32_t seed, const cv::Rect& window,
                  cv::Size whole, const CanvasView* view, const cv::Mat& depth,
                  const cv::Mat& normal);

/// postProcess with the edge mask and the grain made (empty: none; the
/// grain of the colour image's size). `color` is CV_8UC3 (BGR) or CV_8UC4
/// (BGRA, straight alpha).
cv::Mat postProcessWithEdges(const cv::Mat& color, const cv::Mat& edges, const cv::Mat& grain,
                             const PostSettings& post);

}  // namespace pbpr
