// Post-processing of the painted image: saturation, quantisation, edge
// darkening, canvas grain (design.md step 6), each only when it is on.
//
// Edge darkening and grain are both per-pixel gains on the colour, so they
// are applied together in one pass; the result is the same as applying them
// one after the other (edges only darken, so no intermediate clamps), up to
// one rounding.
//
// Settings are used as given but clamped to sane ranges (NaN counts as the
// step's neutral value): PostSettings::validate() is where bad values are
// reported, this code only has to never misbehave on them.
#include <pbpr/error.h>
#include <pbpr/post.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <mutex>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "image/parallel_rows.h"
#include "image/srgb.h"
#include "painterly/canvas_grain.h"
#include "painterly/noise.h"
#include "painterly/post_steps.h"
#include "random.h"

namespace pbpr {

namespace {

// The edge mask is made of the surface's structure at the scale of pass
// one's buffer, not of its samples: outliers (a pixel unlike its whole
// neighbourhood) are replaced by the neighbourhood's median first, the
// silhouette is the outline of the coverage smoothed at the buffer's scale,
// and depth and normal edges are taken between surface pixels only.
//
// Depth edges: the depth range over a pixel's 3 x 3 neighbourhood of
// surface pixels relative to its farthest depth. A plane seen at 85
// degrees from its normal spans up to about 5% over such a window at
// 512 x 512 and a 45 degree field of view; an occlusion jumps by more. 0 at
// 6%, full at 14%.
constexpr double kDepthEdgeStart = 0.06;
constexpr double kDepthEdgeFull = 0.14;
// A depth this far (relative) from its window's median is an outlier: the
// depth edges' start, so that what is left of an outlier draws no edge.
constexpr float kOutlierDepth = static_cast<float>(kDepthEdgeStart);
constexpr int kOutlierDepthWindow = 5;   // pixels a side (cv::medianBlur of floats: 3 or 5)
constexpr int kOutlierNormalWindow = 3;  // pixels a side
// Above this s (output pixels a buffer pixel: prints, close-ups) one buffer
// pixel's outlier covers more than twice the depth's window, which removes
// none of it; there the filter, the edge step's largest cost, is left out.
constexpr float kOutlierMaxScale = 8.0f;
// The coverage's blur (sigma half a buffer pixel) is left out below this
// sigma (pixels), where it would move the outline by less than a pixel; a
// Gaussian up to kCoverageBoxSigma, three box filters above (the same
// variance at a cost that does not grow with it). Both are the same at
// every pixel, so that tiles of an image (tiled_render.cpp) join without a
// seam.
constexpr double kCoverageMinSigma = 1.0;
constexpr double kCoverageBoxSigma = 4.0;
constexpr int kCoverageBoxes = 3;
// The smoothed coverage is cut at this level: 1.5 sigma (three quarters of
// a buffer pixel) inside the covered pixels' outline on a straight edge,
// where the strokes end (pass one's splats reach about that far beyond the
// outermost points; looked at on the bunny and builtin:scene at s = 47,
// where one sigma left the line on the canvas beside the strokes).
constexpr double kCoverageLevel = 0.9332;  // the normal distribution's at 1.5 sigma
// Above s = kSplatArcScale normal edges count only this far inside (3
// sigma, a buffer pixel and a half): nearer the outline the surface turns
// away and the splats of neighbouring buffer pixels, tens of pixels wide,
// meet at angles that draw their own arcs beside the silhouette's line. At
// smaller s those arcs lie within the line.
constexpr double kInteriorLevel = 0.99865;  // the normal distribution's at 3 sigma
constexpr float kSplatArcScale = 8.0f;
// Normal edges: the angle to a 4-neighbour's normal, 0 at 30 degrees, full
// at 60 (creases; the smooth curvature of a surface stays below). A normal
// next to background gives none (the silhouette is the coverage's).
constexpr float kNormalEdgeStartCos = 0.8660254f;  // cos 30
constexpr float kNormalEdgeFullCos = 0.5f;         // cos 60
// A normal is valid (not background) when its length is above 0.5.
constexpr float kMinNormalLength2 = 0.25f;
// The edge mask is blurred (sigma in pixels) to soften the line, then
// boosted so that the blurred two-pixel line's peak is dark again (to 0.7
// of it: a sigma of 1.5 rather than 1 keeps a line that moves by a pixel
// between frames from flickering).
constexpr double kEdgeBlurSigma = 1.5;
constexpr double kEdgeBoost = 1.4;
// Scratch images of frames up to this many pixels (about 70 bytes each) stay
// allocated per thread.
constexpr std::size_t kKeepWorkspacePixels = 2560u * 1440u;

float finiteOr(float v, float fallback) {
  return std::isfinite(v) ? v : fallback;
}

using detail::SplitMix64;

/// HSV saturation times k, clamped to 1, hue and value kept. In HSV every
/// channel is c = V - S V f(H), so scaling S by k moves each channel to
/// V - k (V - c); the clamp S' <= 1 caps k at V / (V - min), which is needed
/// only where the smallest channel would go below 0. One exact pass: an
/// 8-bit cvtColor round trip to HSV quantises the hue and shifts colours by a
/// few levels, the float one costs about eight passes.
void scaleSaturation(cv::Mat& bgr, float k) {
  const int step = bgr.channels();  // BGR, or BGRA (straight alpha: the colour alone)
  // k (V - c) for every difference V - c, in 1/16 levels.
  std::array<int, 256> scaled{};
  for (int d = 0; d < 256; ++d)
    scaled[static_cast<std::size_t>(d)] = static_cast<int>(std::lround(k * 16.0f * d));
  parallelFor(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
      for (int x = 0; x < bgr.cols; ++x, p += step) {
        const int hi = std::max({p[0], p[1], p[2]});
        const int lo = std::min({p[0], p[1], p[2]});
        if (16 * hi >= scaled[static_cast<std::size_t>(hi - lo)]) {
          for (int c = 0; c < 3; ++c) {
            p[c] = static_cast<std::uint8_t>(
                hi - ((scaled[static_cast<std::size_t>(hi - p[c])] + 8) >> 4));
          }
        } else {  // S' clamped to 1: the smallest channel goes to 0
          const int range = hi - lo;
          for (int c = 0; c < 3; ++c) {
            p[c] = static_cast<std::uint8_t>(hi - (hi * (hi - p[c]) + range / 2) / range);
          }
        }
      }
    }
  });
}

/// `levels` evenly spaced values per colour channel, 0 and 255 included
/// (a BGRA image's alpha kept).
void quantize(cv::Mat& bgr, int levels) {
  cv::Mat lut(1, 256, CV_8U);
  const double steps = levels - 1;
  for (int i = 0; i < 256; ++i) {
    lut.at<std::uint8_t>(i) =
        cv::saturate_cast<std::uint8_t>(std::round(std::round(i * steps / 255.0) * 255.0 / steps));
  }
  if (bgr.channels() == 4) {
    cv::Mat identity(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) identity.at<std::uint8_t>(i) = static_cast<std::uint8_t>(i);
    cv::merge(std::vector<cv::Mat>{lut, lut, lut, identity}, lut);
  }
  cv::LUT(bgr, lut, bgr);
}

/// Scratch images reused from call to call on one thread: a renderer
/// post-processes every frame at the same size, and fresh buffers of that
/// size cost more in page faults than the arithmetic on them.
struct Workspace {
  cv::Mat depth, median, normal, medianNormal;      // the outliers' filter
  cv::Mat covered, coverage, interior, silhouette;  // the silhouette
  cv::Mat holes;                                    // the coverage's holes, labelled one by one
  cv::Mat far, near, surfaceOnly;                   // depth edges
  cv::Mat right, below, pairs, normalEdges;         // normal edges
  cv::Mat edges;                                    // the edge mask (of the box)
  cv::Mat mask;                                     // the edge mask (whole image)
};

Workspace& workspace() {
  thread_local Workspace ws;
  return ws;
}

/// `in` (CV_32F, any channels) into `out` with NaN as 0 and, when
/// `clampNegative`, negative values as 0: cv::max(in, 0) then
/// cv::patchNaNs in one pass.
void copyFinite(const cv::Mat& in, cv::Mat& out, bool clampNegative) {
  out.create(in.size(), in.type());
  const int n = in.cols * in.channels();
  parallelFor(cv::Range(0, in.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* a = in.ptr<float>(y);
      float* b = out.ptr<float>(y);
      for (int x = 0; x < n; ++x) {
        const float v = clampNegative && a[x] < 0.0f ? 0.0f : a[x];
        b[x] = std::isnan(v) ? 0.0f : v;
      }
    }
  });
}

/// `depth` and `normal` with their outliers at the buffer's scale replaced
/// by the median of their neighbourhood, into ws.depth and ws.normal: a
/// pixel whose depth lies more than kOutlierDepth (relative) from the
/// median of its window, or whose normal turns more than the normal edges'
/// start from the window's median normal, is a sample (a point of the back
/// surface that won a buffer pixel, a fit of too few points), not a break in
/// the surface. A hole in the surface (background where the median is
/// surface) is filled the same way; a pixel of surface where most of the
/// window is background is kept (the outline is surfaceCoverage's). The
/// depth's window is 5 x 5 pixels: it removes blobs of up
/// to 12 pixels, a few neighbouring buffer pixels at s near 1 (where
/// back-surface points win several of them side by side) or one up to
/// s = 3.5. The normals' is 3 x 3 (a 5 x 5 median of three channels costs
/// six times as much; on builtin:dense:2M at 768 x 768 it takes the interior
/// darkened from 0.23% to 0.01%, without it 6.1%). With `filter` false
/// the inputs are only copied.
void filterOutliers(const cv::Mat& depthIn, const cv::Mat& normalIn, bool filter, Workspace& ws) {
  if (depthIn.type() == CV_32FC1) {
    copyFinite(depthIn, ws.depth, true);  // negative or NaN depth: background
  } else if (!depthIn.empty()) {
    cv::max(depthIn, 0.0, ws.depth);  // a copy; negative depth: background
    if (ws.depth.depth() != CV_32F) ws.depth.convertTo(ws.depth, CV_32F);
    cv::patchNaNs(ws.depth, 0.0);  // NaN depth: background
  }
  if (normalIn.depth() == CV_32F) {
    copyFinite(normalIn, ws.normal, false);
  } else if (!normalIn.empty()) {
    normalIn.convertTo(ws.normal, CV_32F);
    cv::patchNaNs(ws.normal, 0.0);
  }
  if (!filter) return;
  if (!depthIn.empty()) {
    cv::medianBlur(ws.depth, ws.median, kOutlierDepthWindow);
    parallelFor(cv::Range(0, ws.depth.rows), [&](const cv::Range& rows) {
      for (int y = rows.start; y < rows.end; ++y) {
        float* d = ws.depth.ptr<float>(y);
        const float* m = ws.median.ptr<float>(y);
        for (int x = 0; x < ws.depth.cols; ++x) {
          if (m[x] > 0.0f && std::abs(d[x] - m[x]) > kOutlierDepth * std::max(d[x], m[x]))
            d[x] = m[x];
        }
      }
    });
  }
  if (normalIn.empty()) return;
  cv::medianBlur(ws.normal, ws.medianNormal, kOutlierNormalWindow);
  parallelFor(cv::Range(0, ws.normal.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      cv::Vec3f* n = ws.normal.ptr<cv::Vec3f>(y);
      const cv::Vec3f* m = ws.medianNormal.ptr<cv::Vec3f>(y);
      for (int x = 0; x < ws.normal.cols; ++x) {
        const float ln = n[x].dot(n[x]), lm = m[x].dot(m[x]);
        const bool valid = ln > kMinNormalLength2, medianValid = lm > kMinNormalLength2;
        if (medianValid && (!valid || n[x].dot(m[x]) < kNormalEdgeStartCos * std::sqrt(ln * lm)))
          n[x] = m[x];
      }
    }
  });
}

/// The coverage blur's box width (odd) for `sigma`: kCoverageBoxes boxes
/// of width w have the variance kCoverageBoxes (w^2 - 1) / 12.
int coverageBoxWidth(double sigma) {
  const double w = std::sqrt(12.0 * sigma * sigma / kCoverageBoxes + 1.0);
  return 2 * static_cast<int>(std::lround(0.5 * (w - 1.0))) + 1;
}

/// How far (pixels) the coverage's blur reads around a pixel.
int coverageReach(double sigma) {
  if (sigma < kCoverageMinSigma) return 0;
  // GaussianBlur's own kernel for CV_32F: 4 sigma each side.
  if (sigma < kCoverageBoxSigma) return static_cast<int>(std::ceil(4.0 * sigma));
  return kCoverageBoxes * (coverageBoxWidth(sigma) / 2);
}

/// Above kOutlierMaxScale, where the outliers' filter (whose medians fill a
/// one-pixel hole) is left out, the holes of ws.covered smaller than a
/// buffer pixel (both sides and the area under a buffer pixel's) filled
/// before its blur: they are the gaps the splats of a coarse buffer leave
/// between its points (a sparse wall seen close up), not structure pass one
/// could resolve, and blurred they would pull the cut inward into a ring
/// across the surface. A hole a tile cuts is smaller in the tile, and
/// filled there as in the whole image, where it is under a buffer pixel too.
void fillHolesBelowABufferPixel(float bufferPixel, Workspace& ws) {
  if (!(bufferPixel > kOutlierMaxScale)) return;
  // The holes labelled one by one with cv::floodFill (4-connected), not
  // cv::connectedComponentsWithStats: OpenCV's labelling runs in parallel
  // stripes whose buffers its workers allocate and the caller frees, edges
  // of TBB's own that ThreadSanitizer cannot see (make tsan reported them).
  // A component is filled with kVisiting, then, when it is small, its
  // bounding box is walked (under a buffer pixel a side) and its pixels
  // marked covered; a large one is filled once more as kVisited from the
  // same seed, so every pixel is visited a bounded number of times.
  constexpr std::uint8_t kHole = 255, kVisiting = 128, kVisited = 64;
  cv::compare(ws.covered, 0, ws.holes, cv::CMP_EQ);
  const double areaBelow = static_cast<double>(bufferPixel) * bufferPixel;
  for (int y = 0; y < ws.holes.rows; ++y) {
    for (int x = 0; x < ws.holes.cols; ++x) {
      if (ws.holes.at<std::uint8_t>(y, x) != kHole) continue;
      cv::Rect box;
      const int area = cv::floodFill(ws.holes, cv::Point(x, y), cv::Scalar(kVisiting), &box,
                                     cv::Scalar(), cv::Scalar(), 4);
      const bool small = area < areaBelow && box.width < bufferPixel && box.height < bufferPixel;
      if (!small) {
        cv::floodFill(ws.holes, cv::Point(x, y), cv::Scalar(kVisited), nullptr, cv::Scalar(),
                      cv::Scalar(), 4);
        continue;
      }
      for (int v = box.y; v < box.y + box.height; ++v) {
        std::uint8_t* h = ws.holes.ptr<std::uint8_t>(v);
        std::uint8_t* c = ws.covered.ptr<std::uint8_t>(v);
        for (int u = box.x; u < box.x + box.width; ++u) {
          if (h[u] != kVisiting) continue;
          h[u] = kVisited;
          c[u] = 255;
        }
      }
    }
  }
}

/// The surface's coverage at the buffer's scale into ws.covered (CV_8UC1,
/// 255 where the surface is): the pixels with a depth (or, without depth, a
/// normal) blurred with a sigma of half a buffer pixel and cut at
/// kCoverageLevel, so that the silhouette is the outline of the surface,
/// not the chain of arcs that the splats of its edge pixels draw on a
/// screen much finer than the buffer.
void surfaceCoverage(float bufferPixel, Workspace& ws) {
  const cv::Mat& source = ws.depth.empty() ? ws.normal : ws.depth;
  if (source.channels() == 1) {
    cv::compare(source, 0.0, ws.covered, cv::CMP_GT);
  } else {
    cv::Mat length2;
    cv::transform(source.mul(source), length2, cv::Matx13f(1.0f, 1.0f, 1.0f));
    cv::compare(length2, kMinNormalLength2, ws.covered, cv::CMP_GT);
  }
  // Where the outliers' filter is left out, the holes it would fill (a few
  // pixels between splats at the outline, far below a buffer pixel) are
  // closed here, so that they do not pull the cut inward.
  if (bufferPixel > kOutlierMaxScale) {
    const cv::Mat window = cv::getStructuringElement(
        cv::MORPH_RECT, cv::Size(kOutlierDepthWindow, kOutlierDepthWindow));
    cv::morphologyEx(ws.covered, ws.covered, cv::MORPH_CLOSE, window, cv::Point(-1, -1), 1,
                     cv::BORDER_REPLICATE);
  }
  fillHolesBelowABufferPixel(bufferPixel, ws);
  const double sigma = 0.5 * bufferPixel;
  ws.interior.release();
  if (sigma < kCoverageMinSigma) return;
  ws.covered.convertTo(ws.coverage, CV_32F, 1.0 / 255.0);
  if (sigma < kCoverageBoxSigma) {
    cv::GaussianBlur(ws.coverage, ws.coverage, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  } else {
    const int w = coverageBoxWidth(sigma);
    for (int i = 0; i < kCoverageBoxes; ++i)
      cv::blur(ws.coverage, ws.coverage, cv::Size(w, w), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  }
  cv::compare(ws.coverage, kCoverageLevel, ws.covered, cv::CMP_GT);
  if (bufferPixel > kSplatArcScale)
    cv::compare(ws.coverage, kInteriorLevel, ws.interior, cv::CMP_GT);
}

/// The silhouette into ws.silhouette (CV_8UC1 0 or 255): the pixels whose
/// 3 x 3 window holds both covered and uncovered pixels, a line two pixels
/// wide on the coverage's outline.
void silhouetteEdges(Workspace& ws) {
  cv::dilate(ws.covered, ws.far, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::erode(ws.covered, ws.near, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::subtract(ws.far, ws.near, ws.silhouette);
}

/// Depth edges between surface pixels into ws.edges, CV_8UC1 0..255 (see
/// kDepthEdgeStart), from ws.depth: the background takes no part (the
/// silhouette is silhouetteEdges').
void depthEdges(Workspace& ws) {
  cv::dilate(ws.depth, ws.far, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  // The background as the farthest depth there is, so that erode skips it.
  ws.surfaceOnly.create(ws.depth.size(), CV_32F);
  parallelFor(cv::Range(0, ws.depth.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* d = ws.depth.ptr<float>(y);
      float* out = ws.surfaceOnly.ptr<float>(y);
      for (int x = 0; x < ws.depth.cols; ++x)
        out[x] = d[x] > 0.0f ? d[x] : std::numeric_limits<float>::max();
    }
  });
  cv::erode(ws.surfaceOnly, ws.near, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::Mat& range = ws.near;
  cv::min(ws.near, ws.far, ws.near);  // all-background windows: range 0
  cv::subtract(ws.far, ws.near, range);
  cv::max(ws.far, 1e-30, ws.far);
  cv::divide(range, ws.far, range);
  const double scale = 255.0 / (kDepthEdgeFull - kDepthEdgeStart);
  range.convertTo(ws.edges, CV_8U, scale, -kDepthEdgeStart * scale);  // saturates to 0..255
}

/// Normal edges 0..1 of `count` pairs a[i], b[i] into out[i] (see
/// kNormalEdgeStartCos): a pair with an invalid normal (background, NaN) is
/// no edge. Branch-free and
/// in OpenCV's universal intrinsics, four or more pairs at a time: several
/// times faster than per-pair branches, or than whole-image OpenCV
/// arithmetic (products, channel sums, validity masks).
void normalEdgeRow(const cv::Vec3f* a, const cv::Vec3f* b, float* out, int count) {
  constexpr float kScale = 1.0f / (kNormalEdgeStartCos - kNormalEdgeFullCos);
  int x = 0;
#if CV_SIMD
  const cv::v_float32 minLength2 = cv::vx_setall_f32(kMinNormalLength2);
  const cv::v_float32 startCos = cv::vx_setall_f32(kNormalEdgeStartCos);
  const cv::v_float32 scale = cv::vx_setall_f32(kScale);
  const cv::v_float32 tiny = cv::vx_setall_f32(1e-30f);
  const cv::v_float32 zero = cv::vx_setzero_f32(), one = cv::vx_setall_f32(1.0f);
  for (; x + cv::v_float32::nlanes <= count; x += cv::v_float32::nlanes) {
    cv::v_float32 ax, ay, az, bx, by, bz;
    cv::v_load_deinterleave(a[x].val, ax, ay, az);
    cv::v_load_deinterleave(b[x].val, bx, by, bz);
    const cv::v_float32 la = cv::v_fma(ax, ax, cv::v_fma(ay, ay, az * az));
    const cv::v_float32 lb = cv::v_fma(bx, bx, cv::v_fma(by, by, bz * bz));
    const cv::v_float32 d = cv::v_fma(ax, bx, cv::v_fma(ay, by, az * bz));
    const cv::v_float32 c = d / cv::v_sqrt(cv::v_max(la * lb, tiny));
    const cv::v_float32 e = cv::v_min(cv::v_max((startCos - c) * scale, zero), one);
    const cv::v_float32 va = la > minLength2, vb = lb > minLength2;
    cv::v_store(out + x, cv::v_select(va & vb, e, zero));
  }
  cv::vx_cleanup();
#endif
  for (; x < count; ++x) {
    const float la = a[x].dot(a[x]), lb = b[x].dot(b[x]);
    const bool va = la > kMinNormalLength2, vb = lb > kMinNormalLength2;
    if (va && vb) {
      const float c = a[x].dot(b[x]) / std::sqrt(std::max(la * lb, 1e-30f));
      out[x] = std::clamp((kNormalEdgeStartCos - c) * kScale, 0.0f, 1.0f);
    } else {
      out[x] = 0.0f;
    }
  }
}

/// Normal edges into ws.normalEdges, CV_8UC1 0..255, from ws.normal: per
/// pixel the strongest edge to one of its 4-neighbours, each neighbouring
/// pair computed once.
void normalEdges(Workspace& ws) {
  const cv::Mat& normal = ws.normal;
  const int w = normal.cols, h = normal.rows;
  // The edge between each pixel and its right / lower neighbour.
  ws.right.create(h, w, CV_32F);
  ws.below.create(h, w, CV_32F);
  parallelFor(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec3f* n = normal.ptr<cv::Vec3f>(y);
      float* r = ws.right.ptr<float>(y);
      normalEdgeRow(n, n + 1, r, w - 1);
      r[w - 1] = 0.0f;
      float* b = ws.below.ptr<float>(y);
      if (y + 1 < h) {
        normalEdgeRow(n, normal.ptr<cv::Vec3f>(y + 1), b, w);
      } else {
        std::fill(b, b + w, 0.0f);
      }
    }
  });
  // A pixel takes the strongest of its four pairs.
  cv::max(ws.right, ws.below, ws.pairs);
  if (w > 1) {
    cv::Mat toRight = ws.pairs(cv::Rect(1, 0, w - 1, h));
    cv::max(toRight, ws.right(cv::Rect(0, 0, w - 1, h)), toRight);
  }
  if (h > 1) {
    cv::Mat toBelow = ws.pairs(cv::Rect(0, 1, w, h - 1));
    cv::max(toBelow, ws.below(cv::Rect(0, 0, w, h - 1)), toBelow);
  }
  ws.pairs.convertTo(ws.normalEdges, CV_8U, 255.0);
}

/// The edge mask into ws.edges (CV_8UC1 0..255), from depth and normals
/// (either may be empty, not both) at a buffer pixel of `bufferPixel`
/// output pixels: the silhouette, depth and normal edges, softened and
/// boosted.
void edgeMaskOf(const cv::Mat& depth, const cv::Mat& normal, float bufferPixel, Workspace& ws) {
  ws.depth.release();
  ws.normal.release();
  filterOutliers(depth, normal, bufferPixel <= kOutlierMaxScale, ws);
  // On a large frame (a print's tiles) the filters' scratch goes as soon as
  // it is used, so that the mask's peak memory is its inputs' and a few
  // byte images more.
  const bool large = ws.depth.total() + ws.normal.total() > kKeepWorkspacePixels;
  if (large) {
    ws.median.release();
    ws.medianNormal.release();
  }
  surfaceCoverage(bufferPixel, ws);
  if (large) {
    ws.coverage.release();
    ws.holes.release();
  }
  silhouetteEdges(ws);
  if (!normal.empty()) {
    normalEdges(ws);
    if (!ws.interior.empty()) cv::bitwise_and(ws.normalEdges, ws.interior, ws.normalEdges);
  }
  if (depth.empty()) {
    ws.normalEdges.copyTo(ws.edges);
  } else {
    depthEdges(ws);
    if (!normal.empty()) cv::max(ws.edges, ws.normalEdges, ws.edges);
  }
  cv::max(ws.edges, ws.silhouette, ws.edges);
  cv::GaussianBlur(ws.edges, ws.edges, cv::Size(7, 7), kEdgeBlurSigma, kEdgeBlurSigma,
                   cv::BORDER_REPLICATE);
  ws.edges.convertTo(ws.edges, CV_8U, kEdgeBoost);  // saturates at 255
}

/// Whether pixel x of the rows `depth` and `normal` (either may be null)
/// may be surface: a value with any bit but the sign set. That holds every
/// pixel filterOutliers reads as surface (a positive depth, a normal with a
/// non-zero channel) and a few it does not (NaN, negative depth).
std::uint32_t maySurface(const std::uint32_t* depth, const std::uint32_t* normal, int x) {
  constexpr std::uint32_t kMagnitude = 0x7fffffffu;
  std::uint32_t bits = depth ? depth[x] : 0u;
  if (normal) bits |= normal[3 * x] | normal[3 * x + 1] | normal[3 * x + 2];
  return bits & kMagnitude;
}

/// The columns [first, last] of row y that may be surface (maySurface);
/// first > last when there are none. Whole blocks of background are
/// skipped a block at a time.
void surfaceColumns(const cv::Mat& depth, const cv::Mat& normal, int y, int& first, int& last) {
  const int w = depth.empty() ? normal.cols : depth.cols;
  const auto* d = depth.empty() ? nullptr : depth.ptr<std::uint32_t>(y);
  const auto* n = normal.empty() ? nullptr : normal.ptr<std::uint32_t>(y);
  constexpr int kBlock = 16;
  auto blockBits = [&](int x0) {
    std::uint32_t bits = 0;
    for (int x = x0; x < x0 + kBlock; ++x) bits |= maySurface(d, n, x);
    return bits;
  };
  int x = 0;
  while (x + kBlock <= w && blockBits(x) == 0) x += kBlock;
  while (x < w && maySurface(d, n, x) == 0) ++x;
  first = x;
  last = -1;
  if (first == w) return;
  x = w - 1;
  while (x - kBlock + 1 > first && blockBits(x - kBlock + 1) == 0) x -= kBlock;
  while (maySurface(d, n, x) == 0) --x;
  last = x;
}

/// The part of an image `size` large where the edge mask can be other than
/// 0: the box around the pixels that may be surface (maySurface), grown by
/// what the mask reads around a pixel and one pixel more, so that the
/// replicated border of every step in the box is background as in the
/// whole image; empty when there is no surface. The whole image when the
/// coverage is box-filtered (running sums, whose rounding depends on where
/// a row starts).
cv::Rect surfaceBox(const cv::Mat& depth, const cv::Mat& normal, cv::Size size, float bufferPixel) {
  const cv::Rect whole(cv::Point(0, 0), size);
  if (!(0.5 * bufferPixel < kCoverageBoxSigma)) return whole;
  if ((!depth.empty() && depth.type() != CV_32FC1) ||
      (!normal.empty() && normal.type() != CV_32FC3))
    return whole;
  std::vector<int> first(static_cast<std::size_t>(size.height)),
      last(static_cast<std::size_t>(size.height));
  parallelFor(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const auto k = static_cast<std::size_t>(y);
      surfaceColumns(depth, normal, y, first[k], last[k]);
    }
  });
  int x0 = size.width, x1 = -1, y0 = size.height, y1 = -1;
  for (int y = 0; y < size.height; ++y) {
    const auto k = static_cast<std::size_t>(y);
    if (first[k] > last[k]) continue;
    x0 = std::min(x0, first[k]);
    x1 = std::max(x1, last[k]);
    y0 = std::min(y0, y);
    y1 = y;
  }
  if (x1 < x0) return cv::Rect();
  const int grow = postEdgeReach(bufferPixel) + 1;
  return cv::Rect(cv::Point(x0 - grow, y0 - grow), cv::Point(x1 + 1 + grow, y1 + 1 + grow)) & whole;
}

/// The edge mask into ws.mask (CV_8UC1 0..255, `size`): edgeMaskOf on the
/// surface's box, 0 around it (where the whole image's steps give 0: no
/// coverage, no depth range, no normals).
void edgeMask(const cv::Mat& depth, const cv::Mat& normal, cv::Size size, float bufferPixel,
              Workspace& ws) {
  const cv::Rect box = surfaceBox(depth, normal, size, bufferPixel);
  if (box.size() == size) {
    edgeMaskOf(depth, normal, bufferPixel, ws);
    ws.mask = ws.edges;
    return;
  }
  if (!box.empty()) {
    edgeMaskOf(depth.empty() ? depth : depth(box), normal.empty() ? normal : normal(box),
               bufferPixel, ws);
  }
  ws.mask.create(size, CV_8UC1);  // the last whole-image frame's ws.edges: scratch as well
  ws.mask.setTo(0);
  if (!box.empty()) ws.edges.copyTo(ws.mask(box));
}

/// Box-filtered thread profile across a thread: 0.5 - 0.5 cos(2 pi t) (0 in
/// the gap between threads, 1 at the thread's middle) averaged over a pixel
/// that is `footprint` threads wide, so fine weaves do not alias.
float threadProfile(float t, float footprint) {
  constexpr float pi = 3.14159265358979f;
  const float a = pi * footprint;
  const float sinc = a > 1e-6f ? std::sin(a) / a : 1.0f;
  return 0.5f - 0.5f * std::cos(2.0f * pi * t) * sinc;
}

/// Smooth value noise about 0..1 with features about `feature` pixels wide.
cv::Mat smoothNoise(cv::Size size, float feature, SplitMix64& rng) {
  const int cols = std::max(2, static_cast<int>(std::ceil(size.width / feature)) + 1);
  const int rows = std::max(2, static_cast<int>(std::ceil(size.height / feature)) + 1);
  return detail::smoothNoise(size, cols, rows, rng);
}

/// The canvas pattern, CV_32FC1, mean 0, largest |value| 1: a plain weave
/// (warp threads along y and weft threads along x, over and under in a
/// checker; each thread light in its middle and dipping at the crossings)
/// with a repeat of 4 x `scale` pixels, its contrast modulated by noise a
/// few threads wide (uneven threads), plus blotchy low-frequency paper noise.
cv::Mat makeGrain(cv::Size size, std::uint32_t seed, float scale) {
  SplitMix64 rng(0x4772616E ^ (static_cast<std::uint64_t>(seed) << 32));  // "Gran"
  const float thread = 2.0f * scale;                                      // two threads per repeat
  const float footprint = 1.0f / thread;
  // Whole-pixel shifts move the weave per seed without changing how it
  // falls on the pixel grid.
  const float shiftX = std::floor(rng.uniform() * 4.0f * scale);
  const float shiftY = std::floor(rng.uniform() * 4.0f * scale);

  // The weave is separable: per column and per row, the thread (cell) index
  // and the profile, which serves across a thread (light in its middle, dark
  // in the gap) and along it (high mid-cell, low where it passes under).
  auto axis = [&](int n, float shift, std::vector<int>& cell, std::vector<float>& profile) {
    for (int i = 0; i < n; ++i) {
      const float t = (static_cast<float>(i) + shift) / thread;
      cell.push_back(static_cast<int>(std::floor(t)));
      profile.push_back(threadProfile(t, footprint));
    }
  };
  std::vector<int> cellX, cellY;
  std::vector<float> profX, profY;
  axis(size.width, shiftX, cellX, profX);
  axis(size.height, shiftY, cellY, profY);

  const cv::Mat uneven = smoothNoise(size, 3.0f * thread, rng);
  const cv::Mat paper = smoothNoise(size, 48.0f, rng);
  cv::Mat grain(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    float* out = grain.ptr<float>(y);
    const float* u = uneven.ptr<float>(y);
    const float* p = paper.ptr<float>(y);
    const auto ky = static_cast<std::size_t>(y);
    for (int x = 0; x < size.width; ++x) {
      const auto kx = static_cast<std::size_t>(x);
      const bool warpOnTop = ((cellX[kx] + cellY[ky]) & 1) == 0;
      const float weave =
          warpOnTop ? profX[kx] * (0.7f + 0.3f * profY[ky]) : profY[ky] * (0.7f + 0.3f * profX[kx]);
      const float fibre = rng.uniform() - 0.5f;
      out[x] = (weave - 0.5f) * (0.5f + 0.7f * u[x]) + 0.35f * (p[x] - 0.5f) + 0.12f * fibre;
    }
  }
  grain -= cv::mean(grain)[0];
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(grain, &lo, &hi);
  const double peak = std::max(-lo, hi);
  if (peak > 0.0) grain *= 1.0 / peak;
  return grain;
}

/// makeGrain, cached: a renderer asks for the same one every frame.
cv::Mat cachedGrain(cv::Size size, std::uint32_t seed, float scale) {
  struct Entry {
    cv::Size size;
    std::uint32_t seed;
    float scale;
    cv::Mat grain;  // never written after it is made: shared read-only
  };
  static std::mutex mutex;
  static std::deque<Entry> cache;
  constexpr std::size_t kCapacity = 4;

  std::lock_guard<std::mutex> lock(mutex);
  for (auto it = cache.begin(); it != cache.end(); ++it) {
    if (it->size == size && it->seed == seed && it->scale == scale) {
      Entry e = *it;
      cache.erase(it);
      cache.push_front(e);
      return e.grain;
    }
  }
  Entry e{size, seed, scale, makeGrain(size, seed, scale)};
  cache.push_front(e);
  if (cache.size() > kCapacity) cache.pop_back();
  return e.grain;
}

/// applyGains on straight-alpha BGRA, composited as the opaque image is:
/// over any background B the result looks like the opaque post of the
/// image over B. Edge darkening is a gain g on the composite, which in
/// linear light is about G = decode(g) times it, so G C + G (1 - a) B:
/// premultiplied colour G C and alpha 1 - G (1 - a); the darkening outside
/// a silhouette (a = 0) becomes black at alpha 1 - G. The grain is the
/// canvas's texture: a transparent image has no canvas, so it grains the
/// paint alone (its alpha kept). Opaque pixels get exactly the opaque gains.
void applyGainsWithAlpha(cv::Mat& bgra, const cv::Mat& edges, float edgeScale, const cv::Mat& grain,
                         float grainStrength) {
  std::array<float, 256> decoded{}, edgeLinear{};
  for (int i = 0; i < 256; ++i) {
    decoded[static_cast<std::size_t>(i)] = srgbToLinear(static_cast<float>(i) / 255.0f);
    edgeLinear[static_cast<std::size_t>(i)] =
        srgbToLinear(std::max(1.0f - edgeScale * static_cast<float>(i), 0.0f));
  }
  parallelFor(cv::Range(0, bgra.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      std::uint8_t* p = bgra.ptr<std::uint8_t>(y);
      const std::uint8_t* e = edges.empty() ? nullptr : edges.ptr<std::uint8_t>(y);
      const float* g = grain.empty() ? nullptr : grain.ptr<float>(y);
      for (int x = 0; x < bgra.cols; ++x, p += 4) {
        const float edgeGain = e ? 1.0f - edgeScale * static_cast<float>(e[x]) : 1.0f;
        const float gain = edgeGain * (g ? 1.0f + grainStrength * g[x] : 1.0f);
        if (p[3] == 255) {
          for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] * gain);
          continue;
        }
        const float a = static_cast<float>(p[3]) / 255.0f;
        const float linearGain = e ? edgeLinear[e[x]] : 1.0f;
        const float alpha = 1.0f - linearGain * (1.0f - a);
        if (alpha * 255.0f < 0.5f) {
          p[0] = p[1] = p[2] = p[3] = 0;
          continue;
        }
        // Straight colour: the premultiplied a x gained colour over the new alpha.
        for (int c = 0; c < 3; ++c) {
          const std::uint8_t gained = cv::saturate_cast<std::uint8_t>(p[c] * gain);
          const float straight = std::min(decoded[gained] * a / alpha, 1.0f);
          p[c] = static_cast<std::uint8_t>(std::lround(linearToSrgb(straight) * 255.0f));
        }
        p[3] = static_cast<std::uint8_t>(std::lround(alpha * 255.0f));
      }
    }
  });
}

/// The multiplicative steps in one pass: colour x (1 - edgeStrength x edge)
/// x (1 + grainStrength x grain), rounded and clamped; either map may be
/// empty. OpenCV would need the gain as a three-channel float image first
/// (three more passes and as many buffers), about three times slower here.
void applyGains(cv::Mat& bgr, const cv::Mat& edges, float edgeStrength, const cv::Mat& grain,
                float grainStrength) {
  const float edgeScale = edgeStrength / 255.0f;
  if (bgr.channels() == 4) {
    applyGainsWithAlpha(bgr, edges, edgeScale, grain, grainStrength);
    return;
  }
  parallelFor(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
      const std::uint8_t* e = edges.empty() ? nullptr : edges.ptr<std::uint8_t>(y);
      const float* g = grain.empty() ? nullptr : grain.ptr<float>(y);
      for (int x = 0; x < bgr.cols; ++x, p += 3) {
        float gain = 1.0f;
        if (e) gain -= edgeScale * static_cast<float>(e[x]);
        if (g) gain *= 1.0f + grainStrength * g[x];
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] * gain);
      }
    }
  });
}

void checkAov(const cv::Mat& aov, cv::Size color, int channels, const char* what) {
  if (aov.empty()) return;
  if (aov.size() != color) {
    throw UsageError(std::string("postProcess: the ") + what + " image is " +
                     std::to_string(aov.cols) + " x " + std::to_string(aov.rows) +
                     ", the colour image " + std::to_string(color.width) + " x " +
                     std::to_string(color.height));
  }
  if (aov.channels() != channels) {
    throw UsageError(std::string("postProcess: the ") + what + " image needs " +
                     std::to_string(channels) + " channel(s), it has " +
                     std::to_string(aov.channels()));
  }
}

}  // namespace

cv::Mat postEdgeMask(const cv::Mat& depth, const cv::Mat& normal, const PostSettings& post,
                     cv::Size size, float bufferPixel) {
  const float edgeStrength = std::clamp(finiteOr(post.edgeStrength, 0.0f), 0.0f, 1.0f);
  if (!post.edgeDarkening || !(edgeStrength > 0.0f) || (depth.empty() && normal.empty()))
    return cv::Mat();
  checkAov(depth, size, 1, "depth");
  checkAov(normal, size, 3, "normal");
  Workspace& ws = workspace();
  const float scale = std::clamp(finiteOr(bufferPixel, 1.0f), 1.0f, 1024.0f);
  edgeMask(depth, normal, size, scale, ws);
  return ws.mask;
}

int postEdgeReach(float bufferPixel) {
  const float scale = std::clamp(finiteOr(bufferPixel, 1.0f), 1.0f, 1024.0f);
  // The depth's median or (above kOutlierMaxScale) the coverage's closing,
  // a 3 x 3 window, the line's 7 x 7 blur, the coverage's blur.
  const int filter =
      scale > kOutlierMaxScale ? 2 * (kOutlierDepthWindow / 2) : kOutlierDepthWindow / 2;
  return filter + 1 + 3 + coverageReach(0.5 * scale);
}

cv::Mat postGrain(const PostSettings& post, std::uint32_t seed, const cv::Rect& window,
                  cv::Size whole, const CanvasView* view, const cv::Mat& depth,
                  const cv::Mat& normal) {
  const float grainStrength = std::clamp(finiteOr(post.grainStrength, 0.0f), 0.0f, 1.0f);
  if (!post.canvasGrain || !(grainStrength > 0.0f)) return cv::Mat();
  const float scale = std::clamp(finiteOr(post.grainScale, 1.0f), 0.25f, 64.0f);
  const GrainSpace space = post.resolvedForStill().grainSpace;  // Auto unresolved: a still's
  if (space == GrainSpace::Screen) return cachedGrain(whole, seed, scale);
  if (!view) {
    throw UsageError(std::string("postProcess: painterly.post.grain_space ") +
                     std::string(toString(space)) + " needs the frame's camera (a CanvasView)");
  }
  if (!(view->referenceDistance > 0.0) || !std::isfinite(view->referenceDistance))
    throw UsageError("postProcess: the CanvasView's reference distance must be above 0");
  view->camera.validate();
  if (space == GrainSpace::Surface) {
    checkAov(depth, window.size(), 1, "depth");
    checkAov(normal, window.size(), 3, "normal");
  }
  return detail::movingGrain(window.size(), window, whole, seed, scale, space, *view, depth,
                             normal);
}

cv::Mat postProcessWithEdges(const cv::Mat& color, const cv::Mat& edges, const cv::Mat& grain,
                             const PostSettings& post) {
  if (color.empty() || (color.type() != CV_8UC3 && color.type() != CV_8UC4)) {
    throw UsageError(
        "postProcess: the colour image must be a non-empty CV_8UC3 (BGR) or CV_8UC4 (BGRA) image");
  }
  if (!edges.empty() && (edges.size() != color.size() || edges.type() != CV_8UC1))
    throw UsageError("postProcess: the edge mask must be CV_8UC1 of the colour image's size");
  if (!grain.empty() && (grain.size() != color.size() || grain.type() != CV_32FC1))
    throw UsageError("postProcess: the grain must be CV_32FC1 of the colour image's size");
  cv::Mat out = color.clone();  // a new buffer even when every step is off

  const float saturation = std::clamp(finiteOr(post.saturation, 1.0f), 0.0f, 16.0f);
  if (std::abs(saturation - 1.0f) > 1e-4f) scaleSaturation(out, saturation);

  if (post.quantizeLevels >= 2 && post.quantizeLevels < 256) quantize(out, post.quantizeLevels);

  const float edgeStrength = std::clamp(finiteOr(post.edgeStrength, 0.0f), 0.0f, 1.0f);
  const float grainStrength = std::clamp(finiteOr(post.grainStrength, 0.0f), 0.0f, 1.0f);
  if (!edges.empty() || !grain.empty()) applyGains(out, edges, edgeStrength, grain, grainStrength);
  // Keep the scratch images for the next frame, unless they are big.
  if (out.total() > kKeepWorkspacePixels) workspace() = Workspace{};
  return out;
}

cv::Mat postProcess(const cv::Mat& color, const cv::Mat& depth, const cv::Mat& normal,
                    const PostSettings& post, std::uint32_t seed, const CanvasView* view,
                    float bufferPixel) {
  if (color.empty() || (color.type() != CV_8UC3 && color.type() != CV_8UC4)) {
    throw UsageError(
        "postProcess: the colour image must be a non-empty CV_8UC3 (BGR) or CV_8UC4 (BGRA) image");
  }
  const cv::Size size = color.size();
  // The grain first: the edge mask may share the per-thread workspace.
  const cv::Mat grain =
      postGrain(post, seed, cv::Rect(cv::Point(0, 0), size), size, view, depth, normal);
  return postProcessWithEdges(color, postEdgeMask(depth, normal, post, size, bufferPixel), grain,
                              post);
}

}  // namespace pbpr
