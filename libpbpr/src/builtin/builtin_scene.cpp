// builtin:scene: a virtual range scanner over a procedural still life.
//
// The pipeline is built for range scans, so the default input is made the
// way scans are: several perspective range images from viewpoints around the
// subject, one ray per grid cell, noise along the ray, holes where rays miss
// or graze, mixed pixels at depth edges, overlapping views whose samples
// interleave. That exercises multi-scan input, the sampling interval, the
// depth threshold and denoising with no data files.
//
// This file is the scanner: the views, the range images, the noise and the
// outliers. The subject it scans, a still life, is in scene_model.h.

#include <pbpr/builtin.h>
#include <pbpr/error.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <glm/gtc/constants.hpp>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "builtin/scene_model.h"
#include "random.h"

namespace pbpr {

namespace {

using namespace scene;

// ---------------------------------------------------------------- random --

/// The library's SplitMix64 (random.h), so the scene is reproducible, plus
/// Box-Muller normals.
class Random {
 public:
  explicit Random(std::uint64_t seed) : bits_(seed) {}

  std::uint64_t next() { return bits_.next(); }
  /// Uniform in [0, 1).
  double uniform() { return bits_.uniform53(); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, both values of a pair used).
  double gaussian() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * glm::pi<double>() * u2;
    spare_ = r * std::sin(a);
    hasSpare_ = true;
    return r * std::cos(a);
  }

 private:
  detail::SplitMix64 bits_;
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

/// A seed per view from the user's seed, so views can run in any order or
/// thread and still draw the same numbers.
std::uint64_t viewSeed(std::uint32_t seed, int view) {
  Random mix((static_cast<std::uint64_t>(seed) << 32) ^ static_cast<std::uint64_t>(view + 1));
  mix.next();
  return mix.next();
}

// --------------------------------------------------------------- scanner --

struct ScanView {
  glm::vec3 eye{0.0f}, forward{0.0f}, right{0.0f}, up{0.0f};
  float halfExtentX = 0.0f, halfExtentY = 0.0f;  ///< tangent of the half fields of view
  float cellAngle = 0.0f;                        ///< radians between neighbouring cells
};

/// Viewpoints spread around the scene: azimuths evenly spaced (starting off
/// the default camera's axis), elevations 15-45 degrees and distances
/// 3.4-3.8 units on golden-ratio sequences, so any number of views differs.
/// The first and last views, either side of +z where the default camera
/// looks from, are the lowest, so the vase's belly is covered from there.
ScanView viewFor(int k, int views, int width, int height) {
  const float golden = 0.6180340f;
  const auto frac = [](float x) { return x - std::floor(x); };
  const float azimuth =
      glm::radians(25.0f + 360.0f * static_cast<float>(k) / static_cast<float>(views));
  const float elevation = glm::radians(15.0f + 30.0f * frac(golden * static_cast<float>(k)));
  const float distance = 3.4f + 0.4f * frac(0.25f + (1.0f - golden) * static_cast<float>(k));
  ScanView v;
  v.eye = kSceneCentre + distance * glm::vec3(std::cos(elevation) * std::sin(azimuth),
                                              std::sin(elevation),
                                              std::cos(elevation) * std::cos(azimuth));
  v.forward = glm::normalize(kSceneCentre - v.eye);
  v.right = glm::normalize(glm::cross(v.forward, glm::vec3(0.0f, 1.0f, 0.0f)));
  v.up = glm::cross(v.right, v.forward);
  // The scene's sphere fills the smaller side of the range image, as an
  // operator frames a scan; cells are square.
  const float halfSmall = std::tan(std::asin(kSceneRadius / distance) * 1.02f);
  const float smaller = static_cast<float>(std::min(width, height));
  v.halfExtentX = halfSmall * static_cast<float>(width) / smaller;
  v.halfExtentY = halfSmall * static_cast<float>(height) / smaller;
  v.cellAngle = 2.0f * halfSmall / smaller;
  return v;
}

/// The ray's parameter range inside the scene's bounding cylinder, which
/// keeps outliers within the scene (and its bounding sphere as it is).
void sceneSpan(const glm::vec3& o, const glm::vec3& d, float& tNear, float& tFar) {
  tNear = 0.0f;
  tFar = kInfinity;
  if (d.y != 0.0f) {
    float t0 = (kSceneBottom - o.y) / d.y, t1 = (kSceneTop - o.y) / d.y;
    if (t0 > t1) std::swap(t0, t1);
    tNear = std::max(tNear, t0);
    tFar = std::min(tFar, t1);
  }
  const float a = d.x * d.x + d.z * d.z;
  if (a > 0.0f) {
    const float b = o.x * d.x + o.z * d.z;
    const float c = o.x * o.x + o.z * o.z - kGroundRadius * kGroundRadius;
    const float root = std::sqrt(std::max(b * b - a * c, 0.0f));
    tNear = std::max(tNear, (-b - root) / a);
    tFar = std::min(tFar, (-b + root) / a);
  }
}

struct ViewPoints {
  std::vector<glm::vec3> positions;
  std::vector<glm::u8vec3> colors;
  std::vector<float> intensities;
  std::vector<std::int32_t> rows, cols;
};

std::uint8_t toByte(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
}

// A grid cell of a view and the view's grid.
struct GridCell {
  int row, col, width, height;
};

// The range an outlier return reports instead of `t`: a mixed pixel at a
// depth edge (between the two depths, as a beam that straddles the edge
// returns), else a stray return on the ray; kept inside the scene.
double outlierRange(Random& random, const std::vector<float>& range, const GridCell& cell, float t,
                    float step, const glm::vec3& eye, const glm::vec3& d) {
  // A neighbour this many grid steps farther marks a depth edge.
  constexpr float kEdgeSteps = 6.0f;
  double tOut = t;
  float background = -1.0f;
  const int neighbours[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (const auto& o : neighbours) {
    const int r = cell.row + o[0], c = cell.col + o[1];
    if (r < 0 || r >= cell.height || c < 0 || c >= cell.width) continue;
    const float tn = range[static_cast<std::size_t>(r) * cell.width + c];
    const float farther = tn == kInfinity ? t + static_cast<float>(random.uniform(0.05, 0.3)) : tn;
    if (farther - t > kEdgeSteps * step) background = std::max(background, farther);
  }
  if (background > 0.0f) {
    tOut = t + (background - t) * random.uniform(0.15, 0.85);
  } else {
    const double sign = random.uniform() < 0.5 ? -1.0 : 1.0;
    tOut = t + sign * random.uniform(4.0, 30.0) * step;
  }
  float tNear, tFar;
  sceneSpan(eye, d, tNear, tFar);
  tOut = std::clamp(tOut, static_cast<double>(tNear), static_cast<double>(std::max(tNear, tFar)));
  return tOut;
}

ViewPoints scanView(const ScannedSceneOptions& options, int k) {
  const int width = options.gridWidth, height = options.gridHeight;
  const ScanView view = viewFor(k, options.views, width, height);
  const auto rayDirection = [&](int row, int col) {
    const float sx = ((static_cast<float>(col) + 0.5f) / static_cast<float>(width) * 2.0f - 1.0f);
    const float sy = (1.0f - (static_cast<float>(row) + 0.5f) / static_cast<float>(height) * 2.0f);
    return glm::normalize(view.forward + view.right * (sx * view.halfExtentX) +
                          view.up * (sy * view.halfExtentY));
  };

  // Pass 1: the range image (ray parameter of the first hit, or infinity).
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<float> range(cells, kInfinity);
  std::vector<Surface> surface(cells, Surface::kNone);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const Hit hit = traceScene(view.eye, rayDirection(row, col));
      const std::size_t i = static_cast<std::size_t>(row) * width + col;
      range[i] = hit.t;
      surface[i] = hit.surface;
    }
  }

  // Pass 2: returns, in grid order, with noise and outliers.
  ViewPoints out;
  Random random(viewSeed(options.seed, k));
  // Real scanners return nothing when the beam grazes the surface.
  constexpr float kMinReturnCosine = 0.06f;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * width + col;
      const float t = range[i];
      if (t == kInfinity) continue;
      const glm::vec3 d = rayDirection(row, col);
      const glm::vec3 p = view.eye + d * t;
      const glm::vec3 n = surfaceNormal(surface[i], p);
      const float cosine = std::abs(glm::dot(n, d));
      if (cosine < kMinReturnCosine) continue;
      const float step = t * view.cellAngle;  // grid spacing across the ray at the hit

      double tOut = t + options.noise * step * random.gaussian();
      float strength = cosine;
      if (random.uniform() < options.outlierFraction) {
        tOut = outlierRange(random, range, {row, col, width, height}, t, step, view.eye, d);
        strength *= static_cast<float>(random.uniform(0.1, 0.5));
      }

      const glm::vec3 a = albedo(surface[i], p);
      const float luminance = 0.3f * a.r + 0.59f * a.g + 0.11f * a.b;
      out.positions.push_back(view.eye + d * static_cast<float>(tOut));
      out.colors.emplace_back(toByte(a.r * 255.0 + 1.5 * random.gaussian()),
                              toByte(a.g * 255.0 + 1.5 * random.gaussian()),
                              toByte(a.b * 255.0 + 1.5 * random.gaussian()));
      out.intensities.push_back(std::clamp(strength * (0.5f + 0.5f * luminance), 0.0f, 1.0f));
      out.rows.push_back(row);
      out.cols.push_back(col);
    }
  }
  return out;
}

constexpr int kMaxViews = 64;
constexpr int kMaxGrid = 4096;
constexpr std::uint64_t kMaxCells = std::uint64_t{1} << 27;

[[noreturn]] void badOption(const std::string& what, double value) {
  std::ostringstream s;
  s << "builtin:scene: " << what << ", got " << value;
  throw UsageError(s.str());
}

void checkOptions(const ScannedSceneOptions& o) {
  if (o.views < 1 || o.views > kMaxViews) badOption("views must be 1 to 64", o.views);
  if (o.gridWidth < 2 || o.gridWidth > kMaxGrid)
    badOption("gridWidth must be 2 to 4096", o.gridWidth);
  if (o.gridHeight < 2 || o.gridHeight > kMaxGrid)
    badOption("gridHeight must be 2 to 4096", o.gridHeight);
  if (!(o.noise >= 0.0 && o.noise <= 10.0))
    badOption("noise must be 0 to 10 (grid steps)", o.noise);
  if (!(o.outlierFraction >= 0.0 && o.outlierFraction <= 0.5))
    badOption("outlierFraction must be 0 to 0.5", o.outlierFraction);
  const std::uint64_t cells = static_cast<std::uint64_t>(o.views) *
                              static_cast<std::uint64_t>(o.gridWidth) *
                              static_cast<std::uint64_t>(o.gridHeight);
  if (cells > kMaxCells)
    badOption("views x gridWidth x gridHeight must be at most 134217728 range cells",
              static_cast<double>(cells));
}

}  // namespace

PointCloud makeScannedScene(const ScannedSceneOptions& options) {
  checkOptions(options);
  const int views = options.views;

  // Views are independent (own range image, own random stream), so threads
  // take them in any order and the result is still the same.
  std::vector<ViewPoints> scanned(static_cast<std::size_t>(views));
  std::atomic<int> nextView{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  const auto work = [&] {
    for (int k = nextView++; k < views; k = nextView++) {
      try {
        scanned[static_cast<std::size_t>(k)] = scanView(options, k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const unsigned threadCount =
      std::min(static_cast<unsigned>(views), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> helpers;
  for (unsigned i = 1; i < threadCount; ++i) {
    try {
      helpers.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // fewer threads, same result
    }
  }
  work();
  for (std::thread& t : helpers) t.join();
  if (failure) std::rethrow_exception(failure);

  PointCloud cloud;
  cloud.name = "builtin:scene";
  std::size_t total = 0;
  for (const ViewPoints& v : scanned) total += v.positions.size();
  cloud.positions.reserve(total);
  cloud.colors.reserve(total);
  cloud.intensities.reserve(total);
  cloud.scanIds.reserve(total);
  cloud.gridRows.reserve(total);
  cloud.gridCols.reserve(total);
  for (int k = 0; k < views; ++k) {
    const ViewPoints& v = scanned[static_cast<std::size_t>(k)];
    cloud.positions.insert(cloud.positions.end(), v.positions.begin(), v.positions.end());
    cloud.colors.insert(cloud.colors.end(), v.colors.begin(), v.colors.end());
    cloud.intensities.insert(cloud.intensities.end(), v.intensities.begin(), v.intensities.end());
    cloud.gridRows.insert(cloud.gridRows.end(), v.rows.begin(), v.rows.end());
    cloud.gridCols.insert(cloud.gridCols.end(), v.cols.begin(), v.cols.end());
    cloud.scanIds.insert(cloud.scanIds.end(), v.positions.size(), static_cast<std::uint16_t>(k));
    ScanInfo info;
    info.source = cloud.name + "#" + std::to_string(k);
    info.points = v.positions.size();
    info.gridWidth = options.gridWidth;
    info.gridHeight = options.gridHeight;
    cloud.scans.push_back(std::move(info));
  }
  return cloud;
}

}  // namespace pbpr
