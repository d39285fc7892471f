// Per-point attributes without a GL context: the file's normals kept through
// keep(), append(), validate(), the level of detail's reordering, a .conf's
// rotation and the PLY writer; colour by attribute (pbpr/coloring.h): which
// mode auto picks, the missing-attribute errors, colour maps and robust
// ranges, the class and scan colours, the style keys and their errors, a
// large cloud coloured by its own percentiles through the subsample.
#include <gtest/gtest.h>
#include <pbpr/coloring.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "image_compare.h"

using namespace pbpr;

namespace {

// A small grid on z = 0 whose normal of point i encodes i: (1, i, 0) normalised.
PointCloud gridWithNormals(int n, const std::string& name) {
  PointCloud c;
  c.name = name;
  for (int i = 0; i < n; ++i) {
    c.positions.emplace_back(static_cast<float>(i % 50) * 0.01f, static_cast<float>(i / 50) * 0.01f,
                             0.0f);
    c.normals.push_back(glm::normalize(glm::vec3(1.0f, static_cast<float>(i), 0.0f)));
  }
  c.scans.push_back({name, c.size(), 0, 0, 0.0});
  return c;
}

}  // namespace

TEST(PointCloudNormals, KeptByKeepAppendAndValidate) {
  PointCloud a = gridWithNormals(10, "a");
  a.keep({1, 4, 9});
  ASSERT_EQ(a.normals.size(), 3u);
  EXPECT_EQ(a.normals[1], glm::normalize(glm::vec3(1.0f, 4.0f, 0.0f)));

  // Merged with a cloud without normals: (0, 0, 0) there, which adds
  // nothing to pass one's average.
  PointCloud plain;
  plain.name = "plain";
  plain.positions = {glm::vec3(1.0f), glm::vec3(2.0f)};
  PointCloud merged = plain;
  merged.append(a);
  ASSERT_EQ(merged.normals.size(), 5u);
  EXPECT_EQ(merged.normals[0], glm::vec3(0.0f));
  EXPECT_EQ(merged.normals[3], a.normals[1]);

  merged.normals.pop_back();
  EXPECT_THROW(merged.validate(), Error);
}

TEST(PointCloudNormals, StayWithTheirPointsThroughTheLevelOfDetail) {
  PointCloud c = gridWithNormals(5000, "grid");
  std::map<std::tuple<float, float>, glm::vec3> byPosition;
  for (std::size_t i = 0; i < c.size(); ++i)
    byPosition[{c.positions[i].x, c.positions[i].y}] = c.normals[i];
  const PreparedCloud prepared(std::move(c));
  const PointCloud& reordered = prepared.cloud();
  ASSERT_EQ(reordered.normals.size(), reordered.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < reordered.size(); ++i) {
    const glm::vec3& p = reordered.positions[i];
    ASSERT_EQ(reordered.normals[i], (byPosition[{p.x, p.y}])) << "point " << i;
    moved += glm::normalize(glm::vec3(1.0f, static_cast<float>(i), 0.0f)) != reordered.normals[i];
  }
  EXPECT_GT(moved, reordered.size() / 2) << "the level of detail reorders the points";
}

TEST(PointCloudNormals, WrittenToPlyReadBackAndTurnedByAConf) {
  const std::string dir = test::scratchDir("attribute_normals");
  PointCloud c = gridWithNormals(200, "grid");
  writePointCloudPly(dir + "/grid.ply", c);
  const PointCloud back = loadInput(dir + "/grid.ply");
  ASSERT_TRUE(back.hasNormals());
  EXPECT_EQ(back.normals, c.normals);

  // A .conf's rotation turns the normals with the points: 90 degrees about
  // z (q = (0, 0, sin 45, cos 45)), world = R^T p + t, so (1, 0, 0) -> (0, -1, 0).
  const std::string conf = test::writeScratchFile(
      "attribute_normals", "turned.conf", "bmesh grid.ply 5 0 0 0 0 0.70710678 0.70710678\n");
  const PointCloud turned = loadInput(conf);
  ASSERT_TRUE(turned.hasNormals());
  EXPECT_NEAR(turned.normals[0].x, 0.0f, 1e-6f);
  EXPECT_NEAR(turned.normals[0].y, -1.0f, 1e-6f);
  const glm::vec3 n1 = turned.normals[1], want = glm::normalize(glm::vec3(1.0f, -1.0f, 0.0f));
  EXPECT_NEAR(glm::length(n1 - want), 0.0f, 1e-6f) << n1.x << " " << n1.y;
}

// --- colour by attribute ---------------------------------------------------------

namespace {

PointCloud line(std::size_t n, const std::string& name) {
  PointCloud c;
  c.name = name;
  for (std::size_t i = 0; i < n; ++i) c.positions.emplace_back(static_cast<float>(i), 0.0f, 0.0f);
  c.scans.push_back({name, n, 0, 0, 0.0});
  return c;
}

// OpenCV's own colour at level `level` of a map.
glm::u8vec3 cvColor(int map, int level) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(level)), bgr;
  cv::applyColorMap(one, bgr, map);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {c[2], c[1], c[0]};
}

ColorSettings mode(ColorMode m) {
  ColorSettings s;
  s.mode = m;
  return s;
}

std::string errorOf(const PointCloud& c, ColorMode m) {
  try {
    attributeColors(c, mode(m));
  } catch (const UsageError& e) {
    return std::string("usage error: ") + e.what();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ColorByAttribute, AutoPicksRgbThenIntensityThenTheMaterial) {
  PointCloud c = line(10, "c");
  EXPECT_EQ(resolveColorMode(c, ColorMode::Auto), ColorMode::Material);
  EXPECT_TRUE(attributeColors(c, ColorSettings{}).empty()) << "the material colour";
  c.intensities.assign(10, 1.0f);
  EXPECT_EQ(resolveColorMode(c, ColorMode::Auto), ColorMode::Intensity);
  c.colors.assign(10, glm::u8vec3(1, 2, 3));
  EXPECT_EQ(resolveColorMode(c, ColorMode::Auto), ColorMode::Rgb);
  EXPECT_EQ(attributeColors(c, ColorSettings{}), c.colors);
}

TEST(ColorByAttribute, AMissingAttributeIsADataErrorNamingTheCloudAndWhatItHas) {
  PointCloud c = line(10, "x.ply");
  c.colors.assign(10, glm::u8vec3(9));
  const std::string e = errorOf(c, ColorMode::Intensity);
  EXPECT_EQ(e.rfind("x.ply has no intensity (it has: rgb, scan", 0), 0u) << e;
  EXPECT_NE(errorOf(c, ColorMode::Classification).find("x.ply has no classification"),
            std::string::npos);
  c.colors.clear();
  EXPECT_NE(errorOf(c, ColorMode::Rgb).find("x.ply has no rgb"), std::string::npos);
  // Any cloud has these.
  for (ColorMode m :
       {ColorMode::Elevation, ColorMode::Scan, ColorMode::Normal, ColorMode::Material})
    EXPECT_EQ(errorOf(c, m), "(no error)") << toString(m);
}

TEST(ColorByAttribute, KnownIntensitiesGiveTheColourMapsKnownColours) {
  PointCloud c = line(256, "ramp");
  for (int i = 0; i < 256; ++i) c.intensities.push_back(static_cast<float>(i) * 10.0f);
  ColorSettings s = mode(ColorMode::Intensity);
  s.percentiles = {0.0f, 100.0f};
  for (auto [map, cvMap] : {std::pair{Colormap::Turbo, int(cv::COLORMAP_TURBO)},
                            std::pair{Colormap::Viridis, int(cv::COLORMAP_VIRIDIS)},
                            std::pair{Colormap::Inferno, int(cv::COLORMAP_INFERNO)}}) {
    s.colormap = map;
    const std::vector<glm::u8vec3> colors = attributeColors(c, s);
    ASSERT_EQ(colors.size(), 256u);
    for (int level : {0, 64, 128, 255})
      EXPECT_EQ(colors[static_cast<std::size_t>(level)], cvColor(cvMap, level))
          << toString(map) << " level " << level;
  }
  s.colormap = parseColormap("gray");
  EXPECT_EQ(attributeColors(c, s)[100], glm::u8vec3(100));
  // An absolute range: 0..1270 spans the map, 2550 is beyond it (clamped).
  s.values = {0.0f, 1270.0f};
  EXPECT_EQ(attributeColors(c, s)[127], glm::u8vec3(255));
  EXPECT_EQ(attributeColors(c, s)[64], glm::u8vec3(129));  // 640 / 1270 x 255 = 128.5
}

TEST(ColorByAttribute, PercentilesClipOutliers) {
  // 1000 intensities in 0..999 and one of 10^6 (a specular return).
  PointCloud c = line(1001, "scan");
  for (int i = 0; i < 1000; ++i) c.intensities.push_back(static_cast<float>(i));
  c.intensities.push_back(1e6f);
  ColorSettings s = mode(ColorMode::Intensity);
  s.colormap = Colormap::Grey;
  const std::vector<glm::u8vec3> robust = attributeColors(c, s);  // [2, 98]
  EXPECT_EQ(robust[0].r, 0);
  EXPECT_EQ(robust[999].r, 255);
  EXPECT_NEAR(robust[500].r, 128, 2) << "the middle value in the middle of the map";
  EXPECT_EQ(robust[1000].r, 255) << "the outlier clamped";
  s.percentiles = {0.0f, 100.0f};
  const std::vector<glm::u8vec3> washed = attributeColors(c, s);
  EXPECT_EQ(washed[999].r, 0) << "without the percentiles one outlier darkens the rest";
}

TEST(ColorByAttribute, ElevationFollowsTheWorldAxisOfAGeoReferencedCloud) {
  PointCloud c = line(3, "utm");
  c.origin = glm::dvec3(600000.0, 4800000.0, 400.0);
  c.positions = {{0, 0, -10}, {0, 5, 0}, {0, 10, 10}};  // world z 390, 400, 410
  ColorSettings s = mode(ColorMode::Elevation);
  s.colormap = Colormap::Grey;
  s.percentiles = {0.0f, 100.0f};
  EXPECT_EQ(attributeColors(c, s)[1], glm::u8vec3(128));
  s.values = {400.0f, 420.0f};  // world units
  EXPECT_EQ(attributeColors(c, s)[0], glm::u8vec3(0));
  EXPECT_EQ(attributeColors(c, s)[2], glm::u8vec3(128));
  s.values = {0.0f, 0.0f};
  s.elevationAxis = ElevationAxis::Y;
  EXPECT_EQ(attributeColors(c, s)[2], glm::u8vec3(255));
  EXPECT_EQ(attributeColors(c, s)[0], glm::u8vec3(0));
}

TEST(ColorByAttribute, AsprsClassesAndScansGetTheirColours) {
  PointCloud c = line(4, "las");
  c.classifications = {2, 6, 9, 200};
  const std::vector<glm::u8vec3> k = attributeColors(c, mode(ColorMode::Classification));
  EXPECT_EQ(k[0], classificationColor(2));
  EXPECT_GT(k[0].r, k[0].g);  // ground: brown
  EXPECT_GT(k[0].g, k[0].b);
  EXPECT_GT(k[1].r, 2 * k[1].g);  // building: red
  EXPECT_GT(k[2].b, 2 * k[2].r);  // water: blue
  EXPECT_EQ(k[3], glm::u8vec3(128)) << "an unknown class is grey";
  EXPECT_GT(classificationColor(5).g, classificationColor(5).r) << "high vegetation: green";

  // Scan ids: each its own colour, the first dozen far apart.
  for (std::size_t a = 0; a < 12; ++a) {
    for (std::size_t b = a + 1; b < 12; ++b) {
      const glm::ivec3 d = glm::ivec3(scanColor(a)) - glm::ivec3(scanColor(b));
      EXPECT_GT(std::abs(d.x) + std::abs(d.y) + std::abs(d.z), 24) << a << " " << b;
    }
  }
  PointCloud two = line(2, "a");
  two.append(line(2, "b"));
  const std::vector<glm::u8vec3> s = attributeColors(two, mode(ColorMode::Scan));
  EXPECT_EQ(s[0], scanColor(0));
  EXPECT_EQ(s[3], scanColor(1));
}

TEST(ColorByAttribute, StyleKeysRoundTripAndBadValuesAreErrors) {
  Style style;
  applyOverrides(style,
                 {"eibpr.color=intensity", "eibpr.colormap=viridis", "eibpr.color_range=5,95",
                  "eibpr.color_values=[10, 20]", "eibpr.elevation_axis=y"});
  const ColorSettings& c = style.eibpr.color;
  EXPECT_EQ(c.mode, ColorMode::Intensity);
  EXPECT_EQ(c.colormap, Colormap::Viridis);
  EXPECT_EQ(c.percentiles, glm::vec2(5.0f, 95.0f));
  EXPECT_EQ(c.values, glm::vec2(10.0f, 20.0f));
  EXPECT_EQ(c.elevationAxis, ElevationAxis::Y);
  const Style back = styleFromJson(toJson(style), "round trip");
  EXPECT_EQ(back.eibpr.color.mode, ColorMode::Intensity);
  EXPECT_EQ(back.eibpr.color.percentiles, c.percentiles);
  EXPECT_EQ(back.eibpr.color.values, c.values);
  EXPECT_EQ(toJson(back), toJson(style));

  for (const char* bad :
       {"eibpr.colormap=nope", "eibpr.color=height", "eibpr.color_range=50,10",
        "eibpr.color_range=0,101", "eibpr.color_values=5,1", "eibpr.color_range=[1]"}) {
    Style s;
    EXPECT_THROW(applyOverrides(s, {bad}), UsageError) << bad;
  }
  try {
    parseColormap("nope");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("turbo, viridis, inferno"), std::string::npos) << e.what();
  }
}

// Above two million points the range comes from an even subsample of the
// values; every point's colour is still the map's level at the whole
// cloud's 2nd and 98th percentiles, but for a value on the edge of a level
// (the level beside it). Intensities 0 .. n-1, each once, in a scattered
// order (i x 7919 mod n). The cost is pbpr-microbench's BM_AttributeColors.
TEST(ColorByAttribute, ALargeCloudIsColouredByTheWholeCloudsPercentiles) {
  PointCloud c;
  c.name = "2.4M";
  const std::size_t n = 2400000;
  c.positions.assign(n, glm::vec3(0.0f));
  c.intensities.resize(n);
  for (std::size_t i = 0; i < n; ++i) c.intensities[i] = static_cast<float>(i * 7919 % n);
  const std::vector<glm::u8vec3> colors = attributeColors(c, mode(ColorMode::Intensity));
  ASSERT_EQ(colors.size(), n);
  std::vector<glm::u8vec3> turbo(256);
  for (int level = 0; level < 256; ++level)
    turbo[static_cast<std::size_t>(level)] = cvColor(cv::COLORMAP_TURBO, level);
  const double lo = 0.02 * double(n - 1), hi = 0.98 * double(n - 1);
  std::size_t exact = 0, beside = 0, clippedLow = 0, clippedHigh = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = (double(c.intensities[i]) - lo) * 255.0 / (hi - lo);
    const int level = t >= 255.0 ? 255 : t > 0.0 ? int(t + 0.5) : 0;
    clippedLow += colors[i] == turbo[0];
    clippedHigh += colors[i] == turbo[255];
    const std::size_t l = static_cast<std::size_t>(level);
    if (colors[i] == turbo[l]) {
      ++exact;
    } else if ((l > 0 && colors[i] == turbo[l - 1]) || (l < 255 && colors[i] == turbo[l + 1])) {
      ++beside;
    }
  }
  EXPECT_EQ(exact + beside, n) << "a point coloured off its level";
  EXPECT_GT(exact, n - n / 1000) << beside << " points a level off";
  // The end levels' colours: the 2 % each percentile clips, and the half
  // level (of 255 over the 96 % between them) that rounds to the end.
  const double endShare = 0.02 + 0.96 / 255.0 / 2.0;
  EXPECT_NEAR(double(clippedLow) / double(n), endShare, 0.0005);
  EXPECT_NEAR(double(clippedHigh) / double(n), endShare, 0.0005);
}
