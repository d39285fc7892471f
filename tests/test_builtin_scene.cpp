// Tests of builtin:scene, the virtual range scanner: sizes, scans and grid
// cells, determinism, colour, bounds, and the points against the scene's
// true surface (scannedSceneDistance).
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

using namespace pbpr;

namespace {

/// The default scene, made once for the tests that only read it.
const PointCloud& defaultScene() {
  static const PointCloud cloud = makeBuiltin("scene");
  return cloud;
}

ScannedSceneOptions smallOptions() {
  ScannedSceneOptions o;
  o.views = 3;
  o.gridWidth = 96;
  o.gridHeight = 80;
  return o;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Distances between points of one scan that sit in horizontally
/// neighbouring grid cells: the scan's spacing on the surface. Only pairs
/// on one surface count (closer than `maxGap`, to skip depth edges).
std::vector<double> gridNeighbourSpacing(const PointCloud& c, std::uint16_t scan,
                                         double maxGap = 0.05) {
  const ScanInfo& info = c.scans[scan];
  std::vector<std::int64_t> cellToPoint(
      static_cast<std::size_t>(info.gridWidth) * static_cast<std::size_t>(info.gridHeight), -1);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.scanIds[i] != scan) continue;
    cellToPoint[static_cast<std::size_t>(c.gridRows[i]) * info.gridWidth + c.gridCols[i]] =
        static_cast<std::int64_t>(i);
  }
  std::vector<double> spacing;
  for (int row = 0; row < info.gridHeight; ++row) {
    for (int col = 0; col + 1 < info.gridWidth; ++col) {
      const std::int64_t a = cellToPoint[static_cast<std::size_t>(row) * info.gridWidth + col];
      const std::int64_t b = cellToPoint[static_cast<std::size_t>(row) * info.gridWidth + col + 1];
      if (a < 0 || b < 0) continue;
      const double d = glm::length(c.positions[static_cast<std::size_t>(a)] -
                                   c.positions[static_cast<std::size_t>(b)]);
      if (d < maxGap) spacing.push_back(d);
    }
  }
  return spacing;
}

double medianGridStep(const PointCloud& c) {
  return percentile(gridNeighbourSpacing(c, 0), 0.5);
}

std::vector<double> surfaceDistances(const PointCloud& c) {
  std::vector<double> d;
  d.reserve(c.size());
  for (const glm::vec3& p : c.positions) d.push_back(std::abs(scannedSceneDistance(p)));
  return d;
}

double rms(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

double fractionAbove(const std::vector<double>& v, double limit) {
  return static_cast<double>(
             std::count_if(v.begin(), v.end(), [&](double x) { return x > limit; })) /
         static_cast<double>(v.size());
}

bool bitIdentical(const PointCloud& a, const PointCloud& b) {
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return same(a.positions, b.positions) && same(a.colors, b.colors) &&
         same(a.intensities, b.intensities) && same(a.scanIds, b.scanIds) &&
         same(a.gridRows, b.gridRows) && same(a.gridCols, b.gridCols);
}

}  // namespace

TEST(BuiltinScene, IsTheDefaultBuiltinAndSphereStays) {
  const std::vector<std::string> names = builtinNames();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "scene");
  EXPECT_NE(std::find(names.begin(), names.end(), "sphere"), names.end());
  EXPECT_EQ(makeBuiltin("sphere").name, "builtin:sphere");
}

TEST(BuiltinScene, DefaultHasTheExpectedSizeAndScans) {
  const PointCloud& c = defaultScene();
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.name, "builtin:scene");
  EXPECT_GE(c.size(), 150000u);
  EXPECT_LE(c.size(), 300000u);
  const ScannedSceneOptions defaults;
  ASSERT_EQ(c.scans.size(), static_cast<std::size_t>(defaults.views));
  std::size_t total = 0;
  for (std::size_t k = 0; k < c.scans.size(); ++k) {
    const ScanInfo& s = c.scans[k];
    EXPECT_EQ(s.source, "builtin:scene#" + std::to_string(k));
    EXPECT_EQ(s.gridWidth, defaults.gridWidth);
    EXPECT_EQ(s.gridHeight, defaults.gridHeight);
    // A view sees a good part of its range image, never all of it (holes).
    EXPECT_GT(s.points, c.size() / (3 * c.scans.size())) << s.source;
    EXPECT_LT(s.points, static_cast<std::size_t>(s.gridWidth) * s.gridHeight) << s.source;
    total += s.points;
  }
  EXPECT_EQ(total, c.size());
  EXPECT_EQ(c.samplingInterval, 0.0);  // computed elsewhere
  EXPECT_EQ(c.origin, glm::dvec3(0.0));
}

TEST(BuiltinScene, EveryPointHasItsScanAndOneGridCell) {
  const ScannedSceneOptions o = smallOptions();
  const PointCloud c = makeScannedScene(o);
  ASSERT_NO_THROW(c.validate());
  ASSERT_EQ(c.scans.size(), 3u);
  ASSERT_EQ(c.scanIds.size(), c.size());
  ASSERT_TRUE(c.hasGrid());
  std::vector<std::size_t> perScan(c.scans.size(), 0);
  std::set<std::tuple<int, int, int>> cells;
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_LT(c.scanIds[i], c.scans.size());
    ASSERT_GE(c.gridRows[i], 0);
    ASSERT_LT(c.gridRows[i], o.gridHeight);
    ASSERT_GE(c.gridCols[i], 0);
    ASSERT_LT(c.gridCols[i], o.gridWidth);
    // One ray per cell: no cell gives two points.
    ASSERT_TRUE(cells.emplace(c.scanIds[i], c.gridRows[i], c.gridCols[i]).second) << i;
    ++perScan[c.scanIds[i]];
  }
  for (std::size_t k = 0; k < c.scans.size(); ++k) {
    EXPECT_EQ(perScan[k], c.scans[k].points);
    EXPECT_GT(c.scans[k].points, 0u);
  }
}

TEST(BuiltinScene, TinyGridsAndOneViewAreValid) {
  ScannedSceneOptions o;
  o.views = 1;
  o.gridWidth = 2;
  o.gridHeight = 3;
  const PointCloud c = makeScannedScene(o);
  EXPECT_NO_THROW(c.validate());
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_LE(c.size(), 6u);
  EXPECT_EQ(c.scans[0].gridWidth, 2);
  EXPECT_EQ(c.scans[0].gridHeight, 3);
}

TEST(BuiltinScene, SameOptionsGiveTheSameCloudAndTheSeedOnlyMovesNoise) {
  const ScannedSceneOptions o = smallOptions();
  const PointCloud a = makeScannedScene(o);
  const PointCloud b = makeScannedScene(o);
  EXPECT_TRUE(bitIdentical(a, b));

  ScannedSceneOptions other = o;
  other.seed = o.seed + 1;
  const PointCloud c = makeScannedScene(other);
  EXPECT_FALSE(bitIdentical(a, c));
  // The viewpoints do not depend on the seed: the same cells return...
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(a.gridRows, c.gridRows);
  EXPECT_EQ(a.gridCols, c.gridCols);
  // ...but nearly every point moves with its noise.
  std::size_t moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) moved += a.positions[i] != c.positions[i] ? 1 : 0;
  EXPECT_GT(moved, a.size() * 9 / 10);
}

TEST(BuiltinScene, HasColourWorthPaintingAndIntensity) {
  const PointCloud& c = defaultScene();
  ASSERT_TRUE(c.hasColor());
  ASSERT_TRUE(c.hasIntensity());
  for (float v : c.intensities) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << v;
  std::size_t warm = 0, blue = 0, high = 0, groundPoints = 0;
  glm::dvec3 groundSum(0.0);
  std::set<int> hues;  // 8-level RGB bins: a crude count of distinct colours
  for (std::size_t i = 0; i < c.size(); ++i) {
    const glm::ivec3 rgb(c.colors[i]);
    const glm::vec3& p = c.positions[i];
    hues.insert((rgb.r / 32) * 64 + (rgb.g / 32) * 8 + rgb.b / 32);
    if (p.y > 0.4f) {
      ++high;
      if (rgb.r > rgb.b + 40 && rgb.r >= rgb.g) ++warm;
    }
    if (rgb.b > rgb.r + 40) ++blue;
    if (std::abs(p.y) < 0.003f && glm::length(glm::vec2(p.x, p.z)) > 0.7f) {
      ++groundPoints;
      groundSum += glm::dvec3(rgb);
    }
  }
  // The vase (most of what stands high) is warm; ring and box are blue.
  EXPECT_GT(static_cast<double>(warm), 0.95 * static_cast<double>(high));
  EXPECT_GT(static_cast<double>(blue), 0.01 * static_cast<double>(c.size()));
  EXPECT_GE(hues.size(), 30u);
  // The ground is a muted green-grey.
  ASSERT_GT(groundPoints, 1000u);
  const glm::dvec3 ground = groundSum / static_cast<double>(groundPoints);
  EXPECT_GE(ground.g, ground.r);
  EXPECT_GT(ground.g, ground.b);
  EXPECT_LT(std::max({ground.r, ground.g, ground.b}) - std::min({ground.r, ground.g, ground.b}),
            50.0);
}

TEST(BuiltinScene, BoundsHaveTheGroundBelowTheObjectWithYUp) {
  const PointCloud& c = defaultScene();
  const Bounds b = c.bounds();
  // The plinth's underside is the lowest thing; the vase's lip the highest.
  EXPECT_NEAR(b.min.y, -0.06f, 0.01f);
  EXPECT_GT(b.max.y, 1.5f);
  EXPECT_LT(b.max.y, 1.9f);
  for (float v : {b.min.x, b.min.z}) EXPECT_NEAR(v, -0.9f, 0.02f);
  for (float v : {b.max.x, b.max.z}) EXPECT_NEAR(v, 0.9f, 0.02f);
  // Outliers stay inside the scene, so the framing does not change.
  const BoundingSphere s = c.boundingSphere();
  EXPECT_GT(s.radius, 1.1f);
  EXPECT_LT(s.radius, 1.4f);

  std::size_t onGround = 0, tall = 0, tallNearAxis = 0;
  for (const glm::vec3& p : c.positions) {
    if (std::abs(p.y) < 0.01f) ++onGround;
    if (p.y > 1.2f) {
      ++tall;
      if (glm::length(glm::vec2(p.x, p.z)) < 0.6f) ++tallNearAxis;
    }
  }
  EXPECT_GT(onGround, c.size() / 6);  // a flat ground at y = 0
  EXPECT_GT(tall, c.size() / 40);     // an object stands up from it...
  EXPECT_GT(static_cast<double>(tallNearAxis),
            0.99 * static_cast<double>(tall));  // ...in the middle
}

TEST(BuiltinScene, GridStepIsEvenAndViewsOverlap) {
  const PointCloud& c = defaultScene();
  const std::vector<double> spacing = gridNeighbourSpacing(c, 0);
  const double median = percentile(spacing, 0.5);
  EXPECT_GT(median, 0.004);
  EXPECT_LT(median, 0.02);
  // Neighbouring cells are about one step apart across the scan (the ground
  // seen at a slant and the noise widen the spread a little).
  EXPECT_LT(percentile(spacing, 0.9) / percentile(spacing, 0.1), 2.5);

  // Every point of scan 0 whose voxel (one step wide) or a neighbour holds a
  // point of another scan counts as overlapped.
  const double cell = median;
  const auto key = [&](const glm::ivec3& v) {
    return (static_cast<std::int64_t>(v.x) * 73856093) ^
           (static_cast<std::int64_t>(v.y) * 19349663) ^
           (static_cast<std::int64_t>(v.z) * 83492791);
  };
  const auto voxel = [&](const glm::vec3& p) {
    return glm::ivec3(glm::floor(glm::dvec3(p) / cell));
  };
  std::unordered_map<std::int64_t, bool> others;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.scanIds[i] != 0) others[key(voxel(c.positions[i]))] = true;
  std::size_t first = 0, overlapped = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.scanIds[i] != 0) continue;
    ++first;
    const glm::ivec3 v = voxel(c.positions[i]);
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz)
          found = others.count(key(v + glm::ivec3(dx, dy, dz))) > 0;
    overlapped += found ? 1 : 0;
  }
  EXPECT_GT(static_cast<double>(overlapped), 0.5 * static_cast<double>(first));
}

TEST(BuiltinScene, NearlyAllPointsLieOnTheTrueSurface) {
  const PointCloud& c = defaultScene();
  const ScannedSceneOptions defaults;
  const double step = medianGridStep(c);
  const std::vector<double> d = surfaceDistances(c);
  // Noise is 0.2 steps along the ray: 5 sigma is one step. Beyond that lie
  // only the outliers, and most outliers lie well beyond it.
  EXPECT_LT(fractionAbove(d, step), 1.5 * defaults.outlierFraction);
  EXPECT_GT(fractionAbove(d, 3.0 * step), 0.4 * defaults.outlierFraction);
}

TEST(BuiltinScene, NoiseFreeScanIsOnTheSurfaceAndNoiseScalesWithTheOption) {
  ScannedSceneOptions o = smallOptions();
  o.outlierFraction = 0.0;
  o.noise = 0.0;
  const PointCloud exact = makeScannedScene(o);
  const double step = medianGridStep(exact);
  ASSERT_GT(step, 0.0);
  const std::vector<double> exactDistances = surfaceDistances(exact);
  EXPECT_LT(*std::max_element(exactDistances.begin(), exactDistances.end()), 0.01 * step);

  o.noise = 0.2;
  const double rms02 = rms(surfaceDistances(makeScannedScene(o)));
  o.noise = 0.4;
  const double rms04 = rms(surfaceDistances(makeScannedScene(o)));
  // The noise runs along the ray, so its distance from the surface is
  // smaller by the cosine of the incidence angle.
  EXPECT_GT(rms02, 0.05 * step);
  EXPECT_LT(rms02, 0.2 * step);
  EXPECT_NEAR(rms04 / rms02, 2.0, 0.3);
}

TEST(BuiltinScene, OutliersFollowTheOption) {
  ScannedSceneOptions o = smallOptions();
  o.outlierFraction = 0.0;
  const PointCloud clean = makeScannedScene(o);
  const double step = medianGridStep(clean);
  EXPECT_EQ(fractionAbove(surfaceDistances(clean), step), 0.0);
  o.outlierFraction = 0.05;
  const double off = fractionAbove(surfaceDistances(makeScannedScene(o)), step);
  EXPECT_GT(off, 0.02);
  EXPECT_LT(off, 0.06);
}

TEST(BuiltinScene, DistanceFunctionKnowsTheGeometry) {
  // Inside the plinth, and on its top far from any object.
  EXPECT_LT(scannedSceneDistance({0.0f, -0.03f, 0.8f}), 0.0f);
  EXPECT_NEAR(scannedSceneDistance({0.0f, 0.05f, -0.85f}), 0.05f, 1e-4f);
  // Beside the plinth's rim: straight to its edge.
  EXPECT_NEAR(scannedSceneDistance({2.0f, -0.03f, 0.0f}), 1.1f, 1e-4f);
  // High above the vase, whose lip is at y of about 1.78.
  EXPECT_NEAR(scannedSceneDistance({-0.05f, 3.0f, -0.15f}), 3.0f - 1.78f, 0.02f);
  // The vase is hollow: its axis, half-way up, is outside the surface.
  EXPECT_GT(scannedSceneDistance({-0.05f, 0.8f, -0.15f}), 0.2f);
}

TEST(BuiltinScene, BadOptionsAreUsageErrorsNamingTheOption) {
  struct Case {
    ScannedSceneOptions options;
    const char* name;
  };
  std::vector<Case> cases;
  const auto add = [&](const char* name, auto change) {
    ScannedSceneOptions o;
    change(o);
    cases.push_back({o, name});
  };
  add("views", [](ScannedSceneOptions& o) { o.views = 0; });
  add("views", [](ScannedSceneOptions& o) { o.views = -3; });
  add("views", [](ScannedSceneOptions& o) { o.views = 65; });
  add("gridWidth", [](ScannedSceneOptions& o) { o.gridWidth = 1; });
  add("gridWidth", [](ScannedSceneOptions& o) { o.gridWidth = 5000; });
  add("gridHeight", [](ScannedSceneOptions& o) { o.gridHeight = 0; });
  add("gridHeight", [](ScannedSceneOptions& o) { o.gridHeight = 4097; });
  add("noise", [](ScannedSceneOptions& o) { o.noise = -0.1; });
  add("noise", [](ScannedSceneOptions& o) { o.noise = std::nan(""); });
  add("outlierFraction", [](ScannedSceneOptions& o) { o.outlierFraction = -0.01; });
  add("outlierFraction", [](ScannedSceneOptions& o) { o.outlierFraction = 0.6; });
  add("views x gridWidth x gridHeight", [](ScannedSceneOptions& o) {
    o.views = 64;
    o.gridWidth = o.gridHeight = 4096;
  });
  for (const Case& c : cases) {
    try {
      makeScannedScene(c.options);
      ADD_FAILURE() << "no exception for a bad " << c.name;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
}
