#pragma once
// The painting's defects measured as CPU functions over rendered images
// (docs/painterly.md, "Defects, measured"): edge lines drawn by
// sampling noise, dark and light speckle, canvas between strokes, and the
// framing of the object's box. Every figure is a share of a mask of pass
// one's surface (its depth AOV > 0), luminance in sRGB levels 0..255
// (Rec. 709 weights on the encoded bytes).
//
// pbpr_paint_measures (tests/tools/paint_measures.cpp) prints them for
// images on disk, for the docs and for looking by hand.

#include <cstddef>
#include <opencv2/core.hpp>

namespace pbpr::test {

/// A share of some pixels: hits of pixels, share = hits / pixels (0 when
/// there are no pixels).
struct Share {
  double share = 0.0;
  std::size_t hits = 0;
  std::size_t pixels = 0;
};

/// Luminance, CV_32F 0..255, of an 8-bit grey, BGR or BGRA image (alpha
/// ignored).
cv::Mat luminance(const cv::Mat& image);

/// Pass one's surface, CV_8U 255/0, from its depth AOV (CV_32F, > 0 and
/// finite on the surface).
cv::Mat surfaceMask(const cv::Mat& depth);

/// The pixels of `mask` more than `inset` pixels inside its outline (the
/// Euclidean distance to the nearest pixel outside, or beyond the image's
/// border, > inset: the outline's own pixel is 1 away), CV_8U 255/0.
/// inset 0: the mask itself.
cv::Mat insetMask(const cv::Mat& mask, int inset);

/// Defect 1, edge lines drawn by noise: of the pixels at least `inset`
/// pixels inside the surface, the share that `withEdges` shows darker than
/// `withoutEdges` (the same frame with painterly.post.edge_darkening off)
/// by more than `levels`.
Share interiorDarkened(const cv::Mat& withEdges, const cv::Mat& withoutEdges,
                       const cv::Mat& surface, int inset = 7, double levels = 20.0);

/// The pixels the edge step darkens by more than `levels` anywhere on the
/// image (the edge pixels the bunny must keep), as a count in Share::hits of
/// all the image's pixels.
Share darkenedPixels(const cv::Mat& withEdges, const cv::Mat& withoutEdges, double levels = 20.0);

/// The edge step's line wherever it lies, on paint or on canvas: of the
/// pixels of `of` (every pixel when empty), the share `withEdges` shows at
/// least `minDrop` darker than `withoutEdges` in relative luminance (a
/// line's gain is a ratio: over dark paint it takes fewer levels than over
/// the canvas, so a count in levels follows the canvas under it).
Share edgePixels(const cv::Mat& withEdges, const cv::Mat& withoutEdges, const cv::Mat& of = {},
                 double minDrop = 0.15);

enum class Speckle { Dark, Light };

/// Defects 2 and 3: of the surface's pixels at least `inset` pixels inside
/// its outline (the silhouette excluded), the share whose luminance is more
/// than `levels` below (Dark) or above (Light) the median of their 5 x 5
/// neighbourhood: isolated dots.
Share speckle(const cv::Mat& image, const cv::Mat& surface, Speckle kind, double levels = 20.0,
              int inset = 3);

/// Defect 3, canvas between strokes: of the surface's pixels at least
/// `inset` inside its outline, the share where the canvas shows through the
/// strokes by at least `minWeight` (0..1). The same painting is rendered
/// twice, on two canvases (kMeasureCanvasA, kMeasureCanvasB: magenta and
/// green, every channel 0 on one and 1 on the other) without grain, edges
/// or saturation: strokes are the same bytes on both, so a pixel's canvas
/// weight is its mean per-channel difference in linear light.
Share canvasShown(const cv::Mat& onCanvasA, const cv::Mat& onCanvasB, const cv::Mat& surface,
                  int inset = 3, double minWeight = 0.25);

/// The canvases of canvasShown, sRGB 0..1 as painterly.canvas takes them.
inline constexpr float kMeasureCanvasA[3] = {1.0f, 0.0f, 1.0f};  // magenta
inline constexpr float kMeasureCanvasB[3] = {0.0f, 1.0f, 0.0f};  // green

/// Defect 4, framing: the box of the object's pixels in `surface`, its
/// connected parts (8-connected) smaller than `minPartShare` of the largest
/// left out (the strays' own dots), as fractions of the image.
struct ObjectBox {
  cv::Rect box;          ///< pixels
  double offsetX = 0.0;  ///< box centre minus image centre, fraction of the width
  double offsetY = 0.0;  ///< ... of the height
  double sideX = 0.0;    ///< box width / image width
  double sideY = 0.0;    ///< box height / image height
  /// The larger of sideX and sideY (the side that decides the framing).
  double largerSide() const { return sideX > sideY ? sideX : sideY; }
  /// max(|offsetX|, |offsetY|).
  double offCentre() const;
};
ObjectBox objectBox(const cv::Mat& surface, double minPartShare = 0.01);

}  // namespace pbpr::test
