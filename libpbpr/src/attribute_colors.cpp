// Colour by attribute (pbpr/coloring.h, attribute_colors.h): the modes'
// checks, the robust ranges, OpenCV's colour maps as 256-entry tables, the
// ASPRS class colours and the scans' hues.
#include "attribute_colors.h"

#include <pbpr/error.h>

#include "painterly/anchors.h"
#include "passes/gpu_point_cloud.h"
#include "sys/memory.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

namespace pbpr {
namespace {

const std::string& nameOf(const PointCloud& cloud) {
  static const std::string unnamed = "the point cloud";
  return cloud.name.empty() ? unnamed : cloud.name;
}

// The attributes a cloud can be coloured by beyond those any cloud has.
std::string attributesOf(const PointCloud& cloud) {
  std::string list;
  auto add = [&](bool present, const char* name) {
    if (present) list += (list.empty() ? "" : ", ") + std::string(name);
  };
  add(cloud.hasColor(), "rgb");
  add(cloud.hasIntensity(), "intensity");
  add(cloud.hasClassification(), "classification");
  add(true, "scan");
  return list;
}

// The 256 colours of a map (RGB), from cv::applyColorMap over a ramp.
std::vector<glm::u8vec3> colormapTable(Colormap map) {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  std::vector<glm::u8vec3> table(256);
  if (map == Colormap::Grey) {
    for (int i = 0; i < 256; ++i) table[static_cast<std::size_t>(i)] = glm::u8vec3(i);
    return table;
  }
  // Colormap's order is cv::ColormapTypes' from Turbo on; name them.
  static const int kCv[] = {
      cv::COLORMAP_TURBO,    cv::COLORMAP_VIRIDIS,  cv::COLORMAP_INFERNO,
      cv::COLORMAP_MAGMA,    cv::COLORMAP_PLASMA,   cv::COLORMAP_CIVIDIS,
      cv::COLORMAP_PARULA,   cv::COLORMAP_JET,      cv::COLORMAP_HOT,
      cv::COLORMAP_BONE,     cv::COLORMAP_AUTUMN,   cv::COLORMAP_WINTER,
      cv::COLORMAP_RAINBOW,  cv::COLORMAP_OCEAN,    cv::COLORMAP_SUMMER,
      cv::COLORMAP_SPRING,   cv::COLORMAP_COOL,     cv::COLORMAP_HSV,
      cv::COLORMAP_PINK,     cv::COLORMAP_TWILIGHT, cv::COLORMAP_TWILIGHT_SHIFTED,
      cv::COLORMAP_DEEPGREEN};
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr, kCv[static_cast<int>(map)]);
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, i);
    table[static_cast<std::size_t>(i)] = glm::u8vec3(c[2], c[1], c[0]);
  }
  return table;
}

int axisIndex(ElevationAxis a) {
  return a == ElevationAxis::X ? 0 : a == ElevationAxis::Y ? 1 : 2;
}

// The scalar of every `step`-th point: the file's intensity, or the local
// coordinate.
template <typename F>
void forEachScalar(const PointCloud& cloud, ColorMode mode, ElevationAxis axis, std::size_t step,
                   F f) {
  if (mode == ColorMode::Intensity) {
    for (std::size_t i = 0; i < cloud.size(); i += step) f(i, cloud.intensities[i]);
  } else {
    const int k = axisIndex(axis);
    for (std::size_t i = 0; i < cloud.size(); i += step) f(i, cloud.positions[i][k]);
  }
}

}  // namespace

namespace {

// "A,B" as the user would type it (5,5 rather than 5.000000,5.000000).
std::string pairText(float a, float b) {
  std::ostringstream s;
  s << a << "," << b;
  return s.str();
}

}  // namespace

void ColorSettings::validate() const {
  const float lo = percentiles.x, hi = percentiles.y;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo < 0.0f || hi > 100.0f || !(lo < hi)) {
    throw UsageError(
        "the colour range's percentiles must be LOW,HIGH with 0 <= LOW < HIGH <= 100, "
        "got " +
        pairText(lo, hi));
  }
  const bool percentilesMeant = values.x == 0.0f && values.y == 0.0f;
  if (!std::isfinite(values.x) || !std::isfinite(values.y) ||
      (!percentilesMeant && !(values.x < values.y))) {
    throw UsageError(
        "the colour values must be MIN,MAX with MIN < MAX (or 0,0: the percentiles), "
        "got " +
        pairText(values.x, values.y));
  }
}

ColorMode resolveColorMode(const PointCloud& cloud, ColorMode mode) {
  if (mode == ColorMode::Auto) {
    return cloud.hasColor()       ? ColorMode::Rgb
           : cloud.hasIntensity() ? ColorMode::Intensity
                                  : ColorMode::Material;
  }
  const bool missing = (mode == ColorMode::Rgb && !cloud.hasColor()) ||
                       (mode == ColorMode::Intensity && !cloud.hasIntensity()) ||
                       (mode == ColorMode::Classification && !cloud.hasClassification());
  if (missing) {
    throw Error(nameOf(cloud) + " has no " + std::string(toString(mode)) + " (it has: " +
                attributesOf(cloud) + "; elevation, normal and material work on any cloud)");
  }
  return mode;
}

ScalarRange scalarRange(const PointCloud& cloud, ColorMode mode, const ColorSettings& s) {
  ScalarRange r;
  if (!isScalarMode(mode) || cloud.empty()) return r;
  if (s.values.x < s.values.y) {
    const double shift =
        mode == ColorMode::Elevation ? cloud.origin[axisIndex(s.elevationAxis)] : 0.0;
    return {s.values.x - shift, s.values.y - shift};
  }
  // Percentiles of an even subsample: the same to a fraction of a level of
  // the 8-bit map, at a twentieth of the cost on 20 M points.
  constexpr std::size_t kSample = std::size_t(1) << 20;
  const std::size_t step = cloud.size() > 2 * kSample ? cloud.size() / kSample : 1;
  std::vector<float> v;
  v.reserve(cloud.size() / step + 1);
  forEachScalar(cloud, mode, s.elevationAxis, step, [&](std::size_t, float x) {
    if (std::isfinite(x)) v.push_back(x);
  });
  if (v.empty()) return r;
  const auto index = [&](float p) {
    return static_cast<std::ptrdiff_t>(std::llround(p / 100.0 * static_cast<double>(v.size() - 1)));
  };
  const std::ptrdiff_t lo = index(s.percentiles.x), hi = index(s.percentiles.y);
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  r.lo = v[static_cast<std::size_t>(lo)];
  // The elements past lo are the larger ones: the high percentile is among them.
  std::nth_element(v.begin() + lo, v.begin() + hi, v.end());
  r.hi = v[static_cast<std::size_t>(hi)];
  if (!(r.hi > r.lo)) r = {r.lo - 0.5, r.lo + 0.5};  // one value: the map's middle
  return r;
}

glm::u8vec3 rgb8(const glm::vec3& color) {
  const glm::vec3 c = glm::clamp(color, 0.0f, 1.0f) * 255.0f + 0.5f;
  return glm::u8vec3(static_cast<std::uint8_t>(c.r), static_cast<std::uint8_t>(c.g),
                     static_cast<std::uint8_t>(c.b));
}

std::vector<glm::u8vec3> attributeColors(const PointCloud& cloud, ColorMode mode,
                                         const ColorSettings& s, const ScalarRange& range,
                                         glm::u8vec3 missing) {
  if (mode == ColorMode::Rgb) return cloud.colors;
  if (mode == ColorMode::Material || mode == ColorMode::Normal) return {};
  // Fresh pages are most of the cost at 20 M points (60 MB): huge ones.
  std::vector<glm::u8vec3> out;
  out.reserve(cloud.size());
  sys::adviseHugePages(out.data(), out.capacity() * sizeof(glm::u8vec3));
  switch (mode) {
    case ColorMode::Classification: {
      glm::u8vec3 table[256];
      for (int c = 0; c < 256; ++c) table[c] = classificationColor(static_cast<std::uint8_t>(c));
      for (std::uint8_t c : cloud.classifications) out.push_back(table[c]);
      return out;
    }
    case ColorMode::Scan: {
      if (cloud.scanIds.empty()) out.assign(cloud.size(), scanColor(0));
      std::vector<glm::u8vec3> table;
      for (std::uint16_t id : cloud.scanIds) {
        while (table.size() <= id) table.push_back(scanColor(table.size()));
        out.push_back(table[id]);
      }
      return out;
    }
    case ColorMode::Intensity:
    case ColorMode::Elevation: {
      const std::vector<glm::u8vec3> table = colormapTable(s.colormap);
      const double scale = 255.0 / (range.hi - range.lo);
      out.resize(cloud.size());
      forEachScalar(cloud, mode, s.elevationAxis, 1, [&](std::size_t i, float x) {
        if (std::isnan(x)) {  // no value: as a cloud without the attribute is drawn
          out[i] = missing;
          return;
        }
        const double t = (static_cast<double>(x) - range.lo) * scale;
        const int level = t >= 255.0 ? 255 : t > 0.0 ? static_cast<int>(t + 0.5) : 0;
        out[i] = table[static_cast<std::size_t>(level)];
      });
      return out;
    }
    default: return out;  // Auto is resolved before
  }
}

std::vector<glm::u8vec3> attributeColors(const PointCloud& cloud, const ColorSettings& s) {
  s.validate();
  const ColorMode mode = resolveColorMode(cloud, s.mode);
  return attributeColors(cloud, mode, s, scalarRange(cloud, mode, s),
                         rgb8(EibprSettings{}.materialColor));
}

ColorKey colorKey(ColorMode mode, const ColorSettings& s, const glm::vec3& material) {
  ColorKey k;
  k.mode = mode;
  if (isScalarMode(mode)) {
    k.colormap = s.colormap;
    k.percentiles = s.percentiles;
    k.values = s.values;
    if (mode == ColorMode::Elevation) k.axis = s.elevationAxis;
    if (mode == ColorMode::Intensity) k.missing = rgb8(material);
  }
  return k;
}

void ShownAttributes::reset(const PointCloud& host) {
  key_ = colorKey(host.hasColor() ? ColorMode::Rgb : ColorMode::Material, ColorSettings{},
                  glm::vec3(0.0f));
}

void ShownAttributes::show(const EibprSettings& settings, const PointCloud& host,
                           GpuPointCloud& cloud, StrokeAnchors& anchors) {
  if (settings.normals == NormalMode::File && !cloud.hasNormals()) {
    if (!host.hasNormals()) {
      throw Error(nameOf(host) +
                  " has no normals: --normals file (eibpr.normals \"file\") needs nx ny nz in a "
                  "PLY file or normal_x normal_y normal_z in a PCD file; use pca or average");
    }
    cloud.setNormals(host.normals);
  }
  showColors(settings.color, settings.materialColor, host, cloud, anchors);
}

void ShownAttributes::showColors(const ColorSettings& settings, const glm::vec3& material,
                                 const PointCloud& host, GpuPointCloud& cloud,
                                 StrokeAnchors& anchors) {
  if (host.empty()) return;
  const ColorMode mode = resolveColorMode(host, settings.mode);
  const ColorKey key = colorKey(mode, settings, material);
  if (key == key_) return;
  // One range for both: the anchors are a subset of the cloud.
  const ScalarRange range = scalarRange(host, mode, settings);
  cloud.setColors(attributeColors(host, mode, settings, range, key.missing));
  anchors.setColors(attributeColors(anchors.pool(), mode, settings, range, key.missing));
  key_ = key;
}

glm::u8vec3 classificationColor(std::uint8_t c) {
  // sRGB; after the usual LiDAR viewers' choices (ground brown, vegetation
  // greens, buildings red, water blue, noise magenta).
  static const glm::u8vec3 kClasses[19] = {
      {170, 170, 170},  // 0 created, never classified
      {140, 140, 140},  // 1 unassigned
      {153, 102, 51},   // 2 ground
      {160, 215, 95},   // 3 low vegetation
      {70, 170, 60},    // 4 medium vegetation
      {25, 110, 40},    // 5 high vegetation
      {215, 75, 45},    // 6 building
      {255, 0, 255},    // 7 low point (noise)
      {250, 210, 50},   // 8 reserved (model key-point in LAS 1.0-1.3)
      {40, 100, 220},   // 9 water
      {125, 60, 145},   // 10 rail
      {85, 85, 85},     // 11 road surface
      {230, 230, 110},  // 12 reserved (overlap in LAS 1.0-1.3)
      {255, 200, 0},    // 13 wire, guard (shield)
      {255, 150, 0},    // 14 wire, conductor (phase)
      {150, 35, 35},    // 15 transmission tower
      {255, 120, 180},  // 16 wire-structure connector (insulator)
      {175, 125, 90},   // 17 bridge deck
      {255, 0, 120},    // 18 high noise
  };
  return c < 19 ? kClasses[c] : glm::u8vec3(128, 128, 128);
}

glm::u8vec3 scanColor(std::size_t scan) {
  // Hues a golden ratio of the circle apart never repeat and stay far from
  // the last few; saturation and value fixed, so scans differ by hue alone.
  const double h = std::fmod(0.08 + 0.6180339887498949 * static_cast<double>(scan), 1.0) * 6.0;
  const double s = 0.65, v = 0.92;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double rgb[3];
  switch (sector) {
    case 0: rgb[0] = v, rgb[1] = t, rgb[2] = p; break;
    case 1: rgb[0] = q, rgb[1] = v, rgb[2] = p; break;
    case 2: rgb[0] = p, rgb[1] = v, rgb[2] = t; break;
    case 3: rgb[0] = p, rgb[1] = q, rgb[2] = v; break;
    case 4: rgb[0] = t, rgb[1] = p, rgb[2] = v; break;
    default: rgb[0] = v, rgb[1] = p, rgb[2] = q; break;
  }
  return glm::u8vec3(static_cast<std::uint8_t>(std::lround(rgb[0] * 255.0)),
                     static_cast<std::uint8_t>(std::lround(rgb[1] * 255.0)),
                     static_cast<std::uint8_t>(std::lround(rgb[2] * 255.0)));
}

}  // namespace pbpr
