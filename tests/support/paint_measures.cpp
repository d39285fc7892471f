// The painting's defects as CPU measures (paint_measures.h).

#include "paint_measures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace pbpr::test {

namespace {

void requireSameSize(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (a.size() != b.size())
    throw std::invalid_argument(std::string(what) + ": the images differ in size");
}

Share shareOf(const cv::Mat& hits, const cv::Mat& of) {
  Share s;
  s.pixels = static_cast<std::size_t>(cv::countNonZero(of));
  s.hits = static_cast<std::size_t>(cv::countNonZero(hits & of));
  s.share = s.pixels ? static_cast<double>(s.hits) / static_cast<double>(s.pixels) : 0.0;
  return s;
}

}  // namespace

double ObjectBox::offCentre() const {
  return std::max(std::abs(offsetX), std::abs(offsetY));
}

cv::Mat luminance(const cv::Mat& image) {
  if (image.depth() != CV_8U) throw std::invalid_argument("luminance: an 8-bit image is needed");
  cv::Mat out(image.size(), CV_32F);
  if (image.channels() == 1) {
    image.convertTo(out, CV_32F);
    return out;
  }
  const int c = image.channels();
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* p = image.ptr<std::uint8_t>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x, p += c)
      o[x] = 0.0722f * p[0] + 0.7152f * p[1] + 0.2126f * p[2];  // BGR
  }
  return out;
}

cv::Mat surfaceMask(const cv::Mat& depth) {
  if (depth.type() != CV_32F) throw std::invalid_argument("surfaceMask: a CV_32F depth is needed");
  cv::Mat mask(depth.size(), CV_8U);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x) m[x] = (std::isfinite(d[x]) && d[x] > 0.0f) ? 255 : 0;
  }
  return mask;
}

cv::Mat insetMask(const cv::Mat& mask, int inset) {
  if (inset <= 0) return mask.clone();
  // The border counts as outside: pad with one row and column of 0.
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat distance;
  cv::distanceTransform(padded != 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return distance(cv::Rect(1, 1, mask.cols, mask.rows)) > static_cast<float>(inset);
}

Share interiorDarkened(const cv::Mat& withEdges, const cv::Mat& withoutEdges,
                       const cv::Mat& surface, int inset, double levels) {
  requireSameSize(withEdges, withoutEdges, "interiorDarkened");
  requireSameSize(withEdges, surface, "interiorDarkened");
  const cv::Mat drop = luminance(withoutEdges) - luminance(withEdges);
  return shareOf(drop > levels, insetMask(surface, inset));
}

Share darkenedPixels(const cv::Mat& withEdges, const cv::Mat& withoutEdges, double levels) {
  requireSameSize(withEdges, withoutEdges, "darkenedPixels");
  const cv::Mat drop = luminance(withoutEdges) - luminance(withEdges);
  return shareOf(drop > levels, cv::Mat(withEdges.size(), CV_8U, cv::Scalar(255)));
}

Share edgePixels(const cv::Mat& withEdges, const cv::Mat& withoutEdges, const cv::Mat& of,
                 double minDrop) {
  requireSameSize(withEdges, withoutEdges, "edgePixels");
  const cv::Mat without = luminance(withoutEdges);
  const cv::Mat drop = without - luminance(withEdges);
  const cv::Mat all(withEdges.size(), CV_8U, cv::Scalar(255));
  return shareOf(drop > minDrop * without, of.empty() ? all : of);
}

Share speckle(const cv::Mat& image, const cv::Mat& surface, Speckle kind, double levels,
              int inset) {
  requireSameSize(image, surface, "speckle");
  const cv::Mat lum = luminance(image);
  cv::Mat lum8, median;
  lum.convertTo(lum8, CV_8U);  // rounds and saturates
  cv::medianBlur(lum8, median, 5);
  cv::Mat medianF;
  median.convertTo(medianF, CV_32F);
  const cv::Mat hits = kind == Speckle::Dark ? (medianF - lum > levels) : (lum - medianF > levels);
  return shareOf(hits, insetMask(surface, inset));
}

Share canvasShown(const cv::Mat& onCanvasA, const cv::Mat& onCanvasB, const cv::Mat& surface,
                  int inset, double minWeight) {
  requireSameSize(onCanvasA, onCanvasB, "canvasShown");
  requireSameSize(onCanvasA, surface, "canvasShown");
  if (onCanvasA.type() != CV_8UC3 || onCanvasB.type() != CV_8UC3)
    throw std::invalid_argument("canvasShown: two BGR 8-bit paintings are needed");
  float linear[256];
  for (int i = 0; i < 256; ++i) {
    const float c = static_cast<float>(i) / 255.0f;
    linear[i] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  }
  cv::Mat bare(surface.size(), CV_8U);
  for (int y = 0; y < surface.rows; ++y) {
    const cv::Vec3b* a = onCanvasA.ptr<cv::Vec3b>(y);
    const cv::Vec3b* b = onCanvasB.ptr<cv::Vec3b>(y);
    std::uint8_t* o = bare.ptr<std::uint8_t>(y);
    for (int x = 0; x < surface.cols; ++x) {
      float w = 0.0f;
      for (int c = 0; c < 3; ++c) w += std::abs(linear[a[x][c]] - linear[b[x][c]]);
      o[x] = w / 3.0f >= minWeight ? 255 : 0;
    }
  }
  return shareOf(bare, insetMask(surface, inset));
}

ObjectBox objectBox(const cv::Mat& surface, double minPartShare) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(surface != 0, labels, stats, centroids, 8);
  int largest = 0;
  for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  ObjectBox b;
  bool any = false;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < minPartShare * largest) continue;
    const cv::Rect r(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    b.box = any ? (b.box | r) : r;
    any = true;
  }
  if (!any) return b;
  const double w = surface.cols, h = surface.rows;
  b.offsetX = (b.box.x + 0.5 * b.box.width - 0.5 * w) / w;
  b.offsetY = (b.box.y + 0.5 * b.box.height - 0.5 * h) / h;
  b.sideX = b.box.width / w;
  b.sideY = b.box.height / h;
  return b;
}

}  // namespace pbpr::test
