#include <pbpr/eibpr.h>
#include <pbpr/error.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "choices.h"

namespace pbpr {

using detail::nameOf;
using detail::parseChoice;

namespace {
constexpr std::pair<const char*, NormalMode> kNormals[] = {{"pca", NormalMode::Pca},
                                                           {"average", NormalMode::Average}};
constexpr std::pair<const char*, SurfaceMode> kSurfaces[] = {
    {"hybrid", SurfaceMode::Hybrid}, {"mesh", SurfaceMode::Mesh}, {"splats", SurfaceMode::Splats}};
constexpr std::pair<const char*, PointPath> kPaths[] = {
    {"auto", PointPath::Auto}, {"raster", PointPath::Raster}, {"compute", PointPath::Compute}};
constexpr std::pair<const char*, Aov> kAovs[] = {{"color", Aov::Color},
                                                 {"normal", Aov::Normal},
                                                 {"depth", Aov::Depth},
                                                 {"e1", Aov::E1},
                                                 {"count", Aov::Count}};
}  // namespace

std::string_view toString(NormalMode m) {
  return nameOf(m, kNormals);
}
std::string_view toString(SurfaceMode m) {
  return nameOf(m, kSurfaces);
}
std::string_view toString(PointPath m) {
  return nameOf(m, kPaths);
}
std::string_view toString(Aov a) {
  return nameOf(a, kAovs);
}
NormalMode parseNormalMode(std::string_view s) {
  return parseChoice(s, "normal mode", kNormals);
}
SurfaceMode parseSurfaceMode(std::string_view s) {
  return parseChoice(s, "surface mode", kSurfaces);
}
PointPath parsePointPath(std::string_view s) {
  return parseChoice(s, "point path", kPaths);
}
Aov parseAov(std::string_view s) {
  return parseChoice(s, "AOV", kAovs);
}

void EibprSettings::validate() const {
  auto finite = [](float v) { return std::isfinite(v); };
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw UsageError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is outside 1 .. 16384");
  }
  if (!finite(bufferRatio) || bufferRatio > 1024.0f) {
    throw UsageError("buffer ratio s must be at most 1024 (<= 0: automatic), got " +
                     std::to_string(bufferRatio));
  }
  if (!finite(autoSamples) || autoSamples <= 0.0f || autoSamples > 1000.0f) {
    throw UsageError("auto-s samples per buffer pixel must be in (0, 1000]");
  }
  if (!finite(gamma)) throw UsageError("gamma must be a finite number (<= 0: automatic)");
  if (!finite(gammaFactor) || gammaFactor <= 0.0f || gammaFactor > 1e4f) {
    throw UsageError("gamma factor must be in (0, 10000] sampling intervals, got " +
                     std::to_string(gammaFactor));
  }
  if (neighbourhood < 1 || neighbourhood > 7 || neighbourhood % 2 == 0) {
    throw UsageError("the PCA neighbourhood k must be 1, 3, 5 or 7, got " +
                     std::to_string(neighbourhood));
  }
  if (!finite(lodPointsPerPixel) || lodPointsPerPixel > 1e6f) {
    throw UsageError("LOD points per pixel must be at most 1000000 (<= 0: every point), got " +
                     std::to_string(lodPointsPerPixel));
  }
  if (pointBudget < -1) {
    throw UsageError("the point budget must be -1 (automatic), 0 (no limit) or a point count, got " +
                     std::to_string(pointBudget));
  }
  if (!finite(edgeTau) || edgeTau < 0.0f || edgeTau > 1.0f)
    throw UsageError("edge tau must be in [0, 1]");
  if (!finite(splatScale) || splatScale <= 0.0f || splatScale > 16.0f)
    throw UsageError("splat scale must be in (0, 16]");
  for (float v : {background.r, background.g, background.b, materialColor.r, materialColor.g,
                  materialColor.b}) {
    if (!finite(v) || v < 0.0f || v > 1.0f) throw UsageError("colours must be in [0, 1]");
  }
  for (float v : {ambient, diffuse, specular}) {
    if (!finite(v) || v < 0.0f || v > 4.0f) throw UsageError("lighting weights must be in [0, 4]");
  }
  if (!finite(shininess) || shininess < 1.0f || shininess > 1024.0f)
    throw UsageError("shininess must be in [1, 1024]");
}

cv::Mat encodeAov(Aov aov, const cv::Mat& raw) {
  switch (aov) {
    case Aov::Color: return raw;
    case Aov::Normal:
    case Aov::E1: {
      CV_Assert(raw.type() == CV_32FC3);
      cv::Mat out(raw.size(), CV_16UC3, cv::Scalar::all(0));
      for (int y = 0; y < raw.rows; ++y) {
        for (int x = 0; x < raw.cols; ++x) {
          const cv::Vec3f v = raw.at<cv::Vec3f>(y, x);
          if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) continue;  // background
          auto q = [](float c) {
            return static_cast<ushort>(
                std::lround(std::clamp((c + 1.0f) * 0.5f, 0.0f, 1.0f) * 65535.0f));
          };
          out.at<cv::Vec3w>(y, x) =
              cv::Vec3w(q(v[2]), q(v[1]), q(v[0]));  // BGR: file RGB = (x, y, z)
        }
      }
      return out;
    }
    case Aov::Depth: return raw;
    case Aov::Count: {
      cv::Mat out;
      raw.convertTo(out, CV_16UC1);  // saturates at 65535
      return out;
    }
  }
  return raw;
}

}  // namespace pbpr
