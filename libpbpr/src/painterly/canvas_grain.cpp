// The canvas grain that moves with the camera (canvas_grain.h).
//
// Dynamic space (after Cunzi, Thollot, Paris, Debunne, Gascuel and Durand,
// "Dynamic canvas for non-photorealistic walkthroughs", 2003): the canvas
// lies on a sphere around the eye, pinned to the direction of the scene's
// anchor (the centre of its bounding sphere): turning the camera shifts it
// by the angle turned (f x angle pixels), moving sideways shifts it as the
// anchor moves on screen, and orbiting the anchor leaves it in place.
// Coming nearer the anchor (or zooming in) scales it up; its octaves, each
// twice the last, are blended by where the scale falls between two of them
// (a triangle on log2 of the scale), so the weave's apparent size stays
// between 1 and 2 times the nominal under any zoom, with no jump.
//
// Surface space (the fractal blend of Benard, Bousseau and Thollot's
// "Dynamic solid textures", 2009, on a 2D weave): where pass one sees a
// surface, the same weave is projected on it from the three world axes
// (weighted by the normal), so it stays on the surface as the camera
// moves; its octaves are chosen per pixel by the pixel's depth, so that
// its texels keep between 4 and 8 pixels at any distance (coarser than
// the screen canvas's: kSurfaceOctaveShift). The background takes the
// dynamic space.
#include "painterly/canvas_grain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <glm/glm.hpp>
#include <mutex>

#include "image/parallel_rows.h"

namespace pbpr::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The nominal scale holds at the anchor's framing distance in a 40 degree
// field of view (Camera::framing): a still framed by default has the
// weave's nominal size.
constexpr double kReferenceHalfFov = 20.0 * kPi / 180.0;
// The octaves drawn span 2^shift to 2^(shift + 1) pixels a texel. The
// dynamic canvas keeps the screen canvas's size (1 to 2 pixels a texel,
// threads of 2 to 4). On the surface the texels span 4 to 8 pixels: a
// weave held to a moving surface is drawn at new sub-pixel positions every
// frame, and at the screen canvas's size the pixel grid changes its
// sampled contrast from frame to frame (the bunny's orbit: the surface
// grain adds 0.74 to the warping error at 1 to 2 pixels a texel, 0.21 at 4
// to 8).
constexpr double kDynamicOctaveShift = 0.0;
constexpr double kSurfaceOctaveShift = 2.0;

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A lattice value in [0, 1) of (i, j) for a noise layer `key`.
double lattice(std::int64_t i, std::int64_t j, std::uint64_t key) {
  const std::uint64_t h = mix(key ^ mix(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                                        static_cast<std::uint64_t>(j)));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

/// Smooth value noise about 0..1 at (x, y) in lattice cells.
double valueNoise(double x, double y, std::uint64_t key) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0 - 2.0 * tx);
  ty = ty * ty * (3.0 - 2.0 * ty);
  const double a = lattice(i, j, key), b = lattice(i + 1, j, key);
  const double c = lattice(i, j + 1, key), d = lattice(i + 1, j + 1, key);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// Box-filtered thread profile (post.cpp's threadProfile), in double.
double threadProfile(double t, double footprint) {
  const double a = kPi * footprint;
  const double sinc = a > 1e-6 ? std::sin(a) / a : 1.0;
  return 0.5 - 0.5 * std::cos(2.0 * kPi * t) * sinc;
}

/// The weave, its unevenness and the paper at canvas point (x, y) (texels:
/// screen pixels at the nominal scale), seen at `sigma` pixels a texel.
struct CanvasPattern {
  std::uint64_t key;
  double thread;  ///< texels a thread: 2 x the grain scale
  double mean = 0.0, peak = 1.0;

  double raw(double x, double y, double sigma) const {
    const double footprint = 1.0 / (thread * std::max(sigma, 1e-3));
    const double tx = x / thread, ty = y / thread;
    const double px = threadProfile(tx, footprint), py = threadProfile(ty, footprint);
    const bool warpOnTop =
        ((static_cast<std::int64_t>(std::floor(tx)) + static_cast<std::int64_t>(std::floor(ty))) &
         1) == 0;
    const double weave = warpOnTop ? px * (0.7 + 0.3 * py) : py * (0.7 + 0.3 * px);
    const double uneven = valueNoise(x / (3.0 * thread), y / (3.0 * thread), key ^ 1);
    const double paper = valueNoise(x / 48.0, y / 48.0, key ^ 2);
    const double fibre = valueNoise(x, y, key ^ 3);
    return (weave - 0.5) * (0.5 + 0.7 * uneven) + 0.35 * (paper - 0.5) + 0.12 * (fibre - 0.5);
  }
  double at(double x, double y, double sigma) const { return (raw(x, y, sigma) - mean) / peak; }
};

/// The pattern of (seed, scale), its mean and peak measured once over a
/// patch at the nominal scale, so that every frame is normalised alike.
CanvasPattern patternFor(std::uint32_t seed, float scale) {
  struct Entry {
    std::uint32_t seed;
    float scale;
    CanvasPattern pattern;
  };
  static std::mutex mutex;
  static std::deque<Entry> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const Entry& e : cache) {
    if (e.seed == seed && e.scale == scale) return e.pattern;
  }
  CanvasPattern p{mix(0x43616E76ull ^ (static_cast<std::uint64_t>(seed) << 32)),  // "Canv"
                  2.0 * static_cast<double>(scale)};
  double sum = 0.0, lo = 0.0, hi = 0.0;
  constexpr int kPatch = 256;
  for (int y = 0; y < kPatch; ++y) {
    for (int x = 0; x < kPatch; ++x) {
      // Off the lattice's half texels, where the weave's profile is flat.
      const double v = p.raw(1.37 * x + 0.21, 1.29 * y + 0.13, 1.0);
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  p.mean = sum / (kPatch * kPatch);
  p.peak = std::max(std::max(p.mean - lo, hi - p.mean), 1e-6);
  cache.push_front({seed, scale, p});
  if (cache.size() > 4) cache.pop_back();
  return p;
}

/// A per-octave (and per-plane) offset, so that the octaves' weaves and
/// noises do not line up.
glm::dvec2 octaveOffset(std::int64_t octave, int plane, std::uint64_t key) {
  const std::uint64_t h = mix(key ^ mix(static_cast<std::uint64_t>(octave) * 31u + plane));
  return {static_cast<double>(h & 0xFFFF) * 0.0625,
          static_cast<double>((h >> 16) & 0xFFFF) * 0.0625};
}

/// The camera's frame in double: right, up, forward (unit).
struct CameraFrame {
  glm::dvec3 eye, right, up, forward;
  double focal;  ///< pixels a radian at the centre: height / (2 tan(fov / 2))
  double tanHalf;
  double reference;  ///< the focal and distance where the scale is nominal, as a log2 offset
};

CameraFrame frameOf(const CanvasView& view, cv::Size whole) {
  CameraFrame f;
  const Camera& c = view.camera;
  f.eye = c.eye;
  f.forward = glm::normalize(c.target - c.eye);
  f.right = glm::normalize(glm::cross(f.forward, glm::dvec3(c.up)));
  f.up = glm::cross(f.right, f.forward);
  f.tanHalf = std::tan(static_cast<double>(c.fovYDegrees) * kPi / 360.0);
  f.focal = whole.height / (2.0 * f.tanHalf);
  const double referenceFocal = whole.height / (2.0 * std::tan(kReferenceHalfFov));
  f.reference = std::log2(std::max(view.referenceDistance, 1e-12) * f.focal / referenceFocal);
  return f;
}

/// The blend of the two octaves about log2 scale `level` (pixels a texel
/// of octave 0, log2) at canvas point `c` (texels of octave 0), plane
/// `plane`, drawn at 2^shift to 2^(shift + 1) pixels a texel.
double octaveBlend(const CanvasPattern& p, glm::dvec2 c, double level, double shift, int plane) {
  // The two octaves whose texels span 2^shift to 2^(shift + 1) pixels.
  const double o0 = std::floor(level - shift);
  const double t = level - shift - o0;
  const std::array<double, 2> weight{1.0 - t, t};
  double sum = 0.0, norm = 0.0;
  for (int k = 0; k < 2; ++k) {
    if (weight[k] <= 0.0) continue;
    const double octave = o0 + k;
    const double sigma = std::exp2(level - octave);  // pixels a texel of this octave
    const double texel = std::exp2(-octave);         // octave-0 texels a texel of this one
    const glm::dvec2 q = c / texel + octaveOffset(static_cast<std::int64_t>(octave), plane, p.key);
    sum += weight[k] * p.at(q.x, q.y, sigma);
    norm += weight[k] * weight[k];
  }
  return sum / std::sqrt(norm);
}

/// The dynamic space's grain at pixel centre `pixel` (whole image).
struct DynamicPlacement {
  glm::dvec2 anchor;  ///< where the canvas's 0 is, whole-image pixels
  double level;       ///< log2 of its scale, pixels a texel at octave 0
};

DynamicPlacement dynamicPlacement(const CameraFrame& f, const CanvasView& view, cv::Size whole) {
  const glm::dvec3 a = view.anchor - f.eye;
  const double x = glm::dot(a, f.right), y = glm::dot(a, f.up), z = glm::dot(a, f.forward);
  const double yaw = std::atan2(x, z), pitch = std::atan2(y, std::hypot(x, z));
  const double distance = std::max(glm::length(a), 1e-12);
  return {{0.5 * whole.width + f.focal * yaw, 0.5 * whole.height - f.focal * pitch},
          f.reference - std::log2(distance)};
}

/// The surface space's grain of the world point seen at depth `d` through
/// eye-space direction (ex, ey, -1), with eye-space normal `n` (0: none).
double surfaceGrain(const CanvasPattern& p, const CameraFrame& f, double ex, double ey, double d,
                    const glm::dvec3& n) {
  const glm::dvec3 world = f.eye + d * (ex * f.right + ey * f.up + f.forward);
  glm::dvec3 normal = n.x * f.right + n.y * f.up - n.z * f.forward;
  if (!(glm::dot(normal, normal) > 0.25)) normal = -(ex * f.right + ey * f.up + f.forward);
  glm::dvec3 w = glm::abs(glm::normalize(normal));
  w = w * w * w * w;
  w /= (w.x + w.y + w.z);
  const double level = f.reference - std::log2(d);
  // Octave-0 texels are world units over the reference pixel size.
  const double texelWorld = std::exp2(f.reference) / f.focal;
  const std::array<glm::dvec2, 3> planes{glm::dvec2(world.z, world.y), glm::dvec2(world.x, world.z),
                                         glm::dvec2(world.x, world.y)};
  double sum = 0.0, norm = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (w[i] < 0.02) continue;
    sum += w[i] * octaveBlend(p, planes[static_cast<std::size_t>(i)] / texelWorld, level,
                              kSurfaceOctaveShift, i);
    norm += w[i] * w[i];
  }
  return sum / std::sqrt(norm);
}

}  // namespace

cv::Mat movingGrain(cv::Size size, const cv::Rect& window, cv::Size whole, std::uint32_t seed,
                    float scale, GrainSpace space, const CanvasView& view, const cv::Mat& depth,
                    const cv::Mat& normal) {
  const CanvasPattern pattern = patternFor(seed, scale);
  const CameraFrame f = frameOf(view, whole);
  const DynamicPlacement placement = dynamicPlacement(f, view, whole);
  const bool surface = space == GrainSpace::Surface && !depth.empty();
  const double aspect = static_cast<double>(whole.width) / whole.height;
  cv::Mat grain(size, CV_32F);
  parallelFor(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* out = grain.ptr<float>(y);
      const float* dRow = surface ? depth.ptr<float>(y) : nullptr;
      const cv::Vec3f* nRow = surface && !normal.empty() ? normal.ptr<cv::Vec3f>(y) : nullptr;
      const double py = window.y + y + 0.5;
      for (int x = 0; x < size.width; ++x) {
        const double px = window.x + x + 0.5;
        const double d = dRow ? static_cast<double>(dRow[x]) : 0.0;
        if (d > 0.0 && std::isfinite(d)) {
          const double ex = (px / whole.width * 2.0 - 1.0) * f.tanHalf * aspect;
          const double ey = (1.0 - py / whole.height * 2.0) * f.tanHalf;
          const glm::dvec3 n =
              nRow ? glm::dvec3(nRow[x][0], nRow[x][1], nRow[x][2]) : glm::dvec3(0.0);
          out[x] = static_cast<float>(surfaceGrain(pattern, f, ex, ey, d, n));
          continue;
        }
        const glm::dvec2 c = (glm::dvec2(px, py) - placement.anchor);
        out[x] = static_cast<float>(octaveBlend(pattern, c / std::exp2(placement.level),
                                                placement.level, kDynamicOctaveShift, 3));
      }
    }
  });
  return grain;
}

}  // namespace pbpr::detail
