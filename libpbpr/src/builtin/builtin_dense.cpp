// builtin:dense:N: a scanned surface of N points, for measuring how the
// pipeline scales with the number of points.
//
// The surface is a wavy sphere, r(u) = 1 + A (x^4 + y^4 + z^4 - 0.6) + B x y z
// for a unit direction u = (x, y, z): six bumps on the axes, four raised and
// four sunken octants, so the normals turn everywhere. Points are spread
// uniformly over its AREA (a direction uniform on the unit sphere, kept with
// probability proportional to the area element dA/dOmega, which differs
// from place to place by about 2x), moved along the normal by Gaussian noise
// as a scanner's range noise would, and coloured by a smooth function of
// the direction and the height.
//
// Built for size: every point draws from its own random stream (seeded from
// its index), so blocks of points can be made by any thread in any order and
// the bytes stay the same; the points go straight into the cloud's arrays.

#include <pbpr/builtin.h>
#include <pbpr/error.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <glm/gtc/constants.hpp>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "random.h"
#include "sys/memory.h"

namespace pbpr {

namespace {

constexpr double kBumps = 0.3;    // A: the axis bumps (r = 1.12 on the axes)
constexpr double kOctants = 0.6;  // B: raised and sunken octants (r from 0.81 to 1.04 there)
// Range noise along the normal, as a fraction of the mean spacing sqrt(area / N).
constexpr double kNoise = 0.2;
// The median nearest-neighbour distance with that noise, in mean spacings
// (see makeDenseSurface).
constexpr double kMedianNearestNeighbour = 0.544;

/// The surface over one direction `u` (a unit vector): its radius and the
/// gradient g of r on the unit sphere (the gradient in space, projected on
/// the tangent plane). For the surface p = r(u) u the gradient of
/// F(p) = |p| - r(p / |p|) at the surface is u - g / r: hence the normal, and
/// dA / dOmega = r^2 / cos(angle between normal and u) = r sqrt(r^2 + |g|^2).
struct SurfaceSample {
  double radius;
  glm::dvec3 slope;  ///< g
  double slope2;     ///< |g|^2

  double areaElement2() const { return radius * radius * (radius * radius + slope2); }
  double areaElement() const { return std::sqrt(areaElement2()); }
  glm::dvec3 normal(const glm::dvec3& u) const {
    return (u - slope / radius) / std::sqrt(1.0 + slope2 / (radius * radius));
  }
};

SurfaceSample sampleSurface(const glm::dvec3& u) {
  const double x = u.x, y = u.y, z = u.z;
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  const double r = 1.0 + kBumps * (x2 * x2 + y2 * y2 + z2 * z2 - 0.6) + kOctants * x * y * z;
  const glm::dvec3 grad(4.0 * kBumps * x2 * x + kOctants * y * z,
                        4.0 * kBumps * y2 * y + kOctants * x * z,
                        4.0 * kBumps * z2 * z + kOctants * x * y);
  const glm::dvec3 g = grad - glm::dot(grad, u) * u;
  return {r, g, glm::dot(g, g)};
}

/// The area and the largest area element, by the midpoint rule over
/// (z, longitude), in which the unit sphere's measure is uniform
/// (dOmega = dz dphi). The integrand is smooth, so 512 x 1024 cells give
/// the area to about 1e-6 and the maximum to far better than the 1% margin.
struct SurfaceConstants {
  double area;
  double maxAreaElement;
};

const SurfaceConstants& surfaceConstants() {
  static const SurfaceConstants constants = [] {
    constexpr int kZ = 512, kPhi = 1024;
    const double dz = 2.0 / kZ, dphi = 2.0 * glm::pi<double>() / kPhi;
    double sum = 0.0, maxJ = 0.0;
    for (int i = 0; i < kZ; ++i) {
      const double z = -1.0 + (i + 0.5) * dz;
      const double rho = std::sqrt(1.0 - z * z);
      double ring = 0.0;
      for (int j = 0; j < kPhi; ++j) {
        const double phi = (j + 0.5) * dphi;
        const double j0 =
            sampleSurface({rho * std::cos(phi), rho * std::sin(phi), z}).areaElement();
        ring += j0;
        maxJ = std::max(maxJ, j0);
      }
      sum += ring;
    }
    return SurfaceConstants{sum * dz * dphi, 1.01 * maxJ};
  }();
  return constants;
}

/// Uniform on (-1, 1) twice, inside the unit disc but not at its centre
/// (Marsaglia 1972; no trigonometry). Returns the squared radius.
double discPoint(detail::SplitMix64& random, double& a, double& b) {
  for (;;) {
    a = 2.0 * random.uniform53() - 1.0;
    b = 2.0 * random.uniform53() - 1.0;
    const double s = a * a + b * b;
    if (s < 1.0 && s > 0.0) return s;
  }
}

std::uint8_t unitToByte(double v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5);
}

/// Terracotta below, teal above, a tint around the vertical axis, darker in
/// the hollows: smooth everywhere, so colour paths see gradients, not noise.
glm::u8vec3 surfaceColour(const glm::dvec3& u, double radius) {
  const double t = 0.5 + 0.5 * u.y;
  const glm::dvec3 low(0.80, 0.42, 0.25), high(0.22, 0.55, 0.62);
  glm::dvec3 c = low + (high - low) * t + 0.16 * u.z * glm::dvec3(0.9, 0.7, -0.4);
  c *= 0.85 + 1.2 * (radius - 1.0);
  return {unitToByte(c.r), unitToByte(c.g), unitToByte(c.b)};
}

constexpr std::size_t kBlock = std::size_t{1} << 16;

/// Transparent huge pages under the vector's reserved storage, asked for
/// before anything touches it (sys::adviseHugePages).
template <typename T>
void adviseHugePages(std::vector<T>& v) {
  sys::adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace

double denseSurfaceArea() {
  return surfaceConstants().area;
}

float denseSurfaceDistance(const glm::vec3& p) {
  const glm::dvec3 q(p);
  const double len = glm::length(q);
  if (len < 1e-12) return -1.0f;
  const glm::dvec3 u = q / len;
  const SurfaceSample s = sampleSurface(u);
  // F / |grad F|: F(p) = |p| - r(u), |grad F| = sqrt(1 + |g|^2 / |p|^2).
  return static_cast<float>((len - s.radius) / std::sqrt(1.0 + s.slope2 / (len * len)));
}

std::size_t parsePointCount(std::string_view text, const std::string& what, std::size_t max) {
  const auto bad = [&](const std::string& why) -> UsageError {
    return UsageError(what + ": " + why + " (write a whole number of points from 1 to " +
                      std::to_string(max) + ", e.g. 500000, 500k, 20M or 1.5M)");
  };
  std::size_t i = 0;
  std::uint64_t mantissa = 0;
  int digits = 0, decimals = 0;
  bool point = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '.' && !point) {
      point = true;
      continue;
    }
    if (!std::isdigit(static_cast<unsigned char>(c))) break;
    if (mantissa > (std::numeric_limits<std::uint64_t>::max() - 9) / 10 || digits > 18)
      throw bad("'" + std::string(text) + "' is too large");
    mantissa = mantissa * 10 + static_cast<std::uint64_t>(c - '0');
    ++digits;
    if (point) ++decimals;
  }
  if (digits == 0) throw bad("'" + std::string(text) + "' is not a number of points");
  std::uint64_t scale = 1;
  if (i < text.size()) {
    const char suffix = text[i];
    if (suffix == 'k' || suffix == 'K')
      scale = 1000;
    else if (suffix == 'm' || suffix == 'M')
      scale = 1000000;
    else if (suffix == 'g' || suffix == 'G')
      scale = 1000000000;
    else
      throw bad("'" + std::string(text) + "' is not a number of points");
    if (++i != text.size()) throw bad("'" + std::string(text) + "' is not a number of points");
  }
  if (point && scale == 1) throw bad("'" + std::string(text) + "' is not a whole number");
  std::uint64_t divisor = 1;
  for (int d = 0; d < decimals; ++d) divisor *= 10;
  if (mantissa > std::numeric_limits<std::uint64_t>::max() / scale)
    throw bad("'" + std::string(text) + "' is too large");
  const std::uint64_t scaled = mantissa * scale;
  if (scaled % divisor != 0) throw bad("'" + std::string(text) + "' is not a whole number");
  const std::uint64_t count = scaled / divisor;
  if (count == 0) throw bad("the point count must be at least 1");
  if (count > max) throw bad("'" + std::string(text) + "' is more than " + std::to_string(max));
  return static_cast<std::size_t>(count);
}

namespace {

// The cloud's positions and colours for `n` points, uninitialised; refused
// with the sizes before anything is allocated when the machine cannot hold
// it (with the renderer's copy), as the file readers do.
PointCloud allocateDense(const std::string& name, std::size_t n) {
  sys::checkMemory(name, n, sys::cloudBytes(n, true, false, false));
  PointCloud cloud;
  cloud.name = name;
  try {
    cloud.positions.reserve(n);
    cloud.colors.reserve(n);
    adviseHugePages(cloud.positions);
    adviseHugePages(cloud.colors);
    cloud.positions.resize(n);
    cloud.colors.resize(n);
  } catch (const std::bad_alloc&) {
    std::ostringstream need;
    need.precision(3);
    need << static_cast<double>(n) * (sizeof(glm::vec3) + sizeof(glm::u8vec3)) / 1e9;
    throw Error(name + ": not enough memory for the points (" + need.str() + " GB)");
  }
  return cloud;
}

// Calls makeRange(begin, end) over 0..n in blocks of kBlock, on `threads`
// threads (0: the hardware's, at most 16); fewer when no more can start.
template <class MakeRange>
void inBlocks(std::size_t n, int threads, const MakeRange& makeRange) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::atomic<std::size_t> nextBlock{0};
  const auto work = [&] {
    for (std::size_t b = nextBlock++; b < blocks; b = nextBlock++)
      makeRange(b * kBlock, std::min(n, (b + 1) * kBlock));
  };
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t wanted =
      threads > 0 ? static_cast<std::size_t>(threads) : std::min<std::size_t>(hardware, 16);
  const std::size_t threadCount = std::min(wanted, blocks);
  std::vector<std::thread> helpers;
  for (std::size_t t = 1; t < threadCount; ++t) {
    try {
      helpers.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // fewer threads, same points
    }
  }
  work();
  for (std::thread& t : helpers) t.join();
}

}  // namespace

PointCloud makeDenseSurface(const DenseSurfaceOptions& options) {
  const std::size_t n = options.points;
  const std::string name = "builtin:dense:" + std::to_string(n);
  if (n < 1 || n > kMaxDensePoints) {
    throw UsageError(name + ": the point count must be 1 to " + std::to_string(kMaxDensePoints));
  }
  const SurfaceConstants& constants = surfaceConstants();
  const double spacing = std::sqrt(constants.area / static_cast<double>(n));
  const double sigma = kNoise * spacing;

  PointCloud cloud = allocateDense(name, n);

  // One stream per point: its seed is the point's index hashed with the
  // user's seed (SplitMix64's output function is a bijection, so distinct
  // points get distinct, unrelated seeds).
  const std::uint64_t key = detail::SplitMix64(options.seed).next();
  const auto makeRange = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      detail::SplitMix64 random(detail::SplitMix64(key ^ static_cast<std::uint64_t>(i)).next());
      glm::dvec3 u;
      SurfaceSample s;
      for (;;) {
        double a, b;
        const double q = discPoint(random, a, b);
        const double f = 2.0 * std::sqrt(1.0 - q);
        u = glm::dvec3(a * f, b * f, 1.0 - 2.0 * q);  // uniform on the unit sphere
        s = sampleSurface(u);
        // Keep it with probability dA / dOmega over its maximum: uniform in
        // area. (About 84% are kept; compared squared, with no square root.)
        const double v = random.uniform53() * constants.maxAreaElement;
        if (v * v < s.areaElement2()) break;
      }
      double a, b;
      const double q = discPoint(random, a, b);
      const double gaussian = a * std::sqrt(-2.0 * std::log(q) / q);  // Marsaglia's polar method
      cloud.positions[i] = glm::vec3(s.radius * u + (sigma * gaussian) * s.normal(u));
      cloud.colors[i] = surfaceColour(u, s.radius);
    }
  };

  inBlocks(n, options.threads, makeRange);

  // The sampling interval, from the sampling instead of a nearest-neighbour
  // pass over every point (about 25 s at 20 M points here). The library's
  // interval is the median nearest-neighbour (NN) distance, what
  // computeSamplingInterval() measures. Points uniform in the plane at
  // density 1 / spacing^2 have P(NN > d) = exp(-pi d^2 / spacing^2): mean
  // 0.5 x spacing, median sqrt(ln 2 / pi) = 0.470 x spacing. The range noise
  // (0.2 x spacing along the normal per point) lengthens the 3D distances:
  // integrating P(NN > d) over the noise of both points gives a median of
  // 0.544 x spacing, and computeSamplingInterval() measures 0.542 on this
  // cloud at 2 M points. So the interval is set to 0.544 x sqrt(area / N):
  // the value a measurement would give, so that gamma and the stroke sizes
  // are the same whether the cloud is generated or read back from a file.
  cloud.samplingInterval = kMedianNearestNeighbour * spacing;
  cloud.scans.push_back({name, n, 0, 0, cloud.samplingInterval});
  return cloud;
}

}  // namespace pbpr
