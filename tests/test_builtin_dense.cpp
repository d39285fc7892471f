// Tests of builtin:dense:N, the large scanned surface for scale benchmarks:
// determinism whatever the thread count, the point count and attributes,
// the points against the true surface, uniform spacing over the area, the
// sampling interval it sets, and the point counts it accepts.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

using namespace pbpr;

namespace {

PointCloud dense(std::size_t points, int threads = 0, std::uint64_t seed = 1) {
  DenseSurfaceOptions o;
  o.points = points;
  o.threads = threads;
  o.seed = seed;
  return makeDenseSurface(o);
}

bool sameBytes(const PointCloud& a, const PointCloud& b) {
  return a.size() == b.size() &&
         std::memcmp(a.positions.data(), b.positions.data(), a.size() * sizeof(glm::vec3)) == 0 &&
         std::memcmp(a.colors.data(), b.colors.data(), a.size() * sizeof(glm::u8vec3)) == 0;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  std::size_t index = 0;
};

/// Each point's nearest neighbour, by a uniform grid of cells of edge
/// `cell`: exact for every distance up to `cell` (the 27 cells around a
/// point hold everything that near); farther ones come out as the nearest
/// found in those cells, or infinity. Medians, the use here, are unaffected
/// when `cell` is a few times the typical spacing.
std::vector<Nearest> nearestNeighbours(const std::vector<glm::vec3>& points, double cell) {
  const auto key = [&](int x, int y, int z) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x) & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(y) & 0x1FFFFF) << 21) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(z) & 0x1FFFFF));
  };
  const auto cellOf = [&](float v) { return static_cast<int>(std::floor(v / cell)); };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::vec3& p = points[i];
    grid[key(cellOf(p.x), cellOf(p.y), cellOf(p.z))].push_back(i);
  }
  std::vector<Nearest> nn(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::vec3& p = points[i];
    const int cx = cellOf(p.x), cy = cellOf(p.y), cz = cellOf(p.z);
    double best2 = std::numeric_limits<double>::infinity();
    std::size_t best = i;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (j == i) continue;
            const glm::dvec3 d = glm::dvec3(points[j]) - glm::dvec3(p);
            if (glm::dot(d, d) < best2) {
              best2 = glm::dot(d, d);
              best = j;
            }
          }
        }
      }
    }
    nn[i] = {std::sqrt(best2), best};
  }
  return nn;
}

std::vector<double> distances(const std::vector<Nearest>& nn) {
  std::vector<double> d;
  d.reserve(nn.size());
  for (const Nearest& n : nn) d.push_back(n.distance);
  return d;
}

/// A mid-sized cloud made once for the tests that only read it.
const PointCloud& cloud50k() {
  static const PointCloud c = dense(50000);
  return c;
}

}  // namespace

TEST(BuiltinDense, SamePointCountGivesTheSameBytesWhateverTheThreads) {
  // 200,000 points: four blocks of the generator's work, so threads share it.
  const PointCloud a = dense(200000, 1);
  const PointCloud b = dense(200000, 3);
  const PointCloud c = dense(200000, 0);
  EXPECT_TRUE(sameBytes(a, b)) << "1 thread against 3";
  EXPECT_TRUE(sameBytes(a, c)) << "1 thread against the hardware's";
  EXPECT_EQ(a.samplingInterval, b.samplingInterval);
  EXPECT_FALSE(sameBytes(a, dense(200000, 0, 2))) << "another seed, other points";
}

TEST(BuiltinDense, HasThePointCountColourOneScanAndNoGrid) {
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{65537}}) {
    const PointCloud c = dense(n);
    EXPECT_NO_THROW(c.validate());
    EXPECT_EQ(c.size(), n);
    ASSERT_EQ(c.colors.size(), n);
    EXPECT_FALSE(c.hasIntensity());
    EXPECT_FALSE(c.hasGrid());
    EXPECT_TRUE(c.scanIds.empty());
    ASSERT_EQ(c.scans.size(), 1u);
    EXPECT_EQ(c.scans[0].points, n);
    EXPECT_EQ(c.scans[0].gridWidth, 0);
    EXPECT_GT(c.samplingInterval, 0.0);
    EXPECT_EQ(c.scans[0].samplingInterval, c.samplingInterval);
    EXPECT_EQ(c.name, "builtin:dense:" + std::to_string(n));
    EXPECT_EQ(c.origin, glm::dvec3(0.0));
  }
  const PointCloud fromInput = makeBuiltin("dense:20k");
  EXPECT_EQ(fromInput.size(), 20000u);
  EXPECT_EQ(fromInput.name, "builtin:dense:20000");
}

TEST(BuiltinDense, ColourVariesSmoothlyOverTheSurface) {
  const PointCloud& c = cloud50k();
  int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
  for (const glm::u8vec3& rgb : c.colors) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min<int>(lo[k], rgb[k]);
      hi[k] = std::max<int>(hi[k], rgb[k]);
    }
  }
  for (int k = 0; k < 3; ++k) EXPECT_GT(hi[k] - lo[k], 80) << "channel " << k << " spans a range";
  // Smooth: a point and its nearest neighbour have nearly the same colour.
  const double spacing = std::sqrt(denseSurfaceArea() / static_cast<double>(c.size()));
  const std::vector<Nearest> nn = nearestNeighbours(c.positions, 2.0 * spacing);
  int worst = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const glm::ivec3 d = glm::ivec3(c.colors[i]) - glm::ivec3(c.colors[nn[i].index]);
    worst = std::max({worst, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
  }
  EXPECT_LE(worst, 6) << "largest step between neighbours, in 8-bit levels";
}

TEST(BuiltinDense, PointsLieOnTheSurfaceWithinTheNoise) {
  const PointCloud& c = cloud50k();
  const double spacing = std::sqrt(denseSurfaceArea() / static_cast<double>(c.size()));
  const double sigma = 0.2 * spacing;  // the documented range noise
  double sum = 0.0, sum2 = 0.0, worst = 0.0;
  for (const glm::vec3& p : c.positions) {
    const double d = denseSurfaceDistance(p);
    sum += d;
    sum2 += d * d;
    worst = std::max(worst, std::abs(d));
  }
  const double n = static_cast<double>(c.size());
  const double mean = sum / n;
  const double rms = std::sqrt(sum2 / n);
  // 50,000 samples: the RMS of a Gaussian is known to well within 2%; the
  // mean to 0.5% of sigma. Both get room for the first-order distance.
  EXPECT_NEAR(rms / sigma, 1.0, 0.05) << "rms " << rms << ", sigma " << sigma;
  EXPECT_LT(std::abs(mean), 0.05 * sigma);
  // P(|z| > 5.5) is 4e-8 a point: none of 50,000 should be that far.
  EXPECT_LT(worst, 5.5 * sigma);
  // The surface: radius about 1, between the sunken octants and the bumps.
  float rMin = 10.0f, rMax = 0.0f;
  for (const glm::vec3& p : c.positions) {
    rMin = std::min(rMin, glm::length(p));
    rMax = std::max(rMax, glm::length(p));
  }
  EXPECT_GT(rMin, 0.78f);
  EXPECT_LT(rMax, 1.14f);
  EXPECT_GT(rMax - rMin, 0.25f) << "bumps, so that normals vary";
}

TEST(BuiltinDense, AreaIsTheWavySpheresAndTheDistanceKnowsTheSurface) {
  // Larger than the unit sphere's 4 pi (bumps and slopes), not by much.
  EXPECT_GT(denseSurfaceArea(), 4.0 * 3.14159265);
  EXPECT_LT(denseSurfaceArea(), 1.1 * 4.0 * 3.14159265);
  EXPECT_NEAR(denseSurfaceDistance({1.12f + 0.01f, 0.0f, 0.0f}), 0.01f, 1e-4f) << "on an axis bump";
  EXPECT_LT(denseSurfaceDistance({0.0f, 0.0f, 0.0f}), 0.0f) << "inside";
  EXPECT_GT(denseSurfaceDistance({2.0f, 2.0f, 2.0f}), 0.0f) << "outside";
}

TEST(BuiltinDense, SpacingMatchesTheSamplingIntervalItSets) {
  const PointCloud& c = cloud50k();
  const double spacing = std::sqrt(denseSurfaceArea() / static_cast<double>(c.size()));
  const double measured = median(distances(nearestNeighbours(c.positions, 2.0 * spacing)));
  // The median of 50,000 NN distances is known to about 0.5%; the set value
  // comes from an integral of the sampling (0.544 x spacing). 3% is room for
  // both, and far below the 16% between the noisy and noise-free medians.
  EXPECT_NEAR(measured / c.samplingInterval, 1.0, 0.03)
      << "measured median NN " << measured << ", set " << c.samplingInterval;
}

TEST(BuiltinDense, PointsAreUniformOverTheAreaNotOverDirections) {
  // On the axis bumps (r > 1.08) the area per solid angle is about 1.9x
  // that of the sunken octants (r < 0.9): sampling uniform over directions
  // would make the bumps' NN distances about 1.38x longer. Uniform over the
  // area, they match.
  const PointCloud& c = cloud50k();
  const double spacing = std::sqrt(denseSurfaceArea() / static_cast<double>(c.size()));
  const std::vector<Nearest> nn = nearestNeighbours(c.positions, 2.0 * spacing);
  std::vector<double> bumps, hollows;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const float r = glm::length(c.positions[i]);
    if (r > 1.08f) bumps.push_back(nn[i].distance);
    if (r < 0.90f) hollows.push_back(nn[i].distance);
  }
  ASSERT_GT(bumps.size(), 1000u);
  ASSERT_GT(hollows.size(), 1000u);
  EXPECT_NEAR(median(bumps) / median(hollows), 1.0, 0.06)
      << bumps.size() << " points on the bumps, " << hollows.size() << " in the hollows";
}

TEST(BuiltinDense, LoadingItKeepsTheSetSamplingInterval) {
  LoadReport report;
  const PointCloud c = loadInputs({"builtin:dense:5000"}, {}, &report);
  EXPECT_EQ(c.size(), 5000u);
  EXPECT_EQ(c.samplingInterval, dense(5000).samplingInterval) << "no nearest-neighbour pass";
  EXPECT_EQ(report.samplingMilliseconds, 0.0);
}

TEST(BuiltinDense, PointCountsAcceptTheSuffixes) {
  EXPECT_EQ(parsePointCount("20000000", "x"), 20000000u);
  EXPECT_EQ(parsePointCount("20M", "x"), 20000000u);
  EXPECT_EQ(parsePointCount("20m", "x"), 20000000u);
  EXPECT_EQ(parsePointCount("500k", "x"), 500000u);
  EXPECT_EQ(parsePointCount("500K", "x"), 500000u);
  EXPECT_EQ(parsePointCount("1.5M", "x"), 1500000u);
  EXPECT_EQ(parsePointCount("2G", "x"), 2000000000u);
  EXPECT_EQ(parsePointCount("1", "x"), 1u);
}

TEST(BuiltinDense, BadPointCountsAreUsageErrorsNamingTheInput) {
  for (const char* bad : {"dense:0", "dense:-5", "dense:abc", "dense:", "dense", "dense:2000000001",
                          "dense:3G", "dense:1.5", "dense:1.0000005M", "dense:20MB", "dense:2 0",
                          "dense:99999999999999999999999", "dense:0.0k", "dense:M"}) {
    const std::string input = std::string("builtin:") + bad;
    try {
      makeBuiltin(bad);
      ADD_FAILURE() << input << " was accepted";
    } catch (const UsageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(input), std::string::npos) << what;
    }
  }
  EXPECT_THROW(loadInput("builtin:dense:0"), UsageError);
  DenseSurfaceOptions none;
  none.points = 0;
  EXPECT_THROW(makeDenseSurface(none), UsageError);
}
