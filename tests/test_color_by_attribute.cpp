// Colour by attribute through the renderer: a flat square facing the camera
// whose halves differ in one attribute, drawn with flat lighting (ambient
// 1, no diffuse or highlight: the image shows the albedo), so that known
// attributes give known colours at known pixels, in pass one and under pass
// two's strokes (anchored and pixel placement). Also auto's choice, scans,
// the normal, a change of mode on a live renderer, and a missing attribute.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/coloring.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "gl_fixture.h"

using namespace pbpr;

namespace {

constexpr int kSize = 160;

// n x n points at spacing 1/n on z = 0, the default camera's view plane;
// `fill(cloud, i, left)` adds point i's attributes (left: x < 0).
template <typename Fill>
PointCloud square(const std::string& name, Fill fill, int n = 120) {
  PointCloud c;
  c.name = name;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::vec3 p((static_cast<float>(i) + 0.5f) / static_cast<float>(n) - 0.5f,
                        (static_cast<float>(j) + 0.5f) / static_cast<float>(n) - 0.5f, 0.0f);
      c.positions.push_back(p);
      fill(c, c.positions.size() - 1, p.x < 0.0f);
    }
  }
  c.scans.push_back({name, c.size(), 0, 0, 0.0});
  return c;
}

EibprSettings flat(ColorMode mode) {
  EibprSettings e;
  e.width = e.height = kSize;
  e.ambient = 1.0f;  // shade 1: the colour is the albedo (surface.frag)
  e.diffuse = 0.0f;
  e.specular = 0.0f;
  e.color.mode = mode;
  return e;
}

// The mean colour (RGB, 0..255) of the box of half-size r around the
// projection of world point p.
glm::vec3 colourAt(const cv::Mat& bgr, const Camera& camera, const glm::vec3& p, int r = 4) {
  const Camera cam = camera.withClipPlanesFor(glm::dvec3(0.0), 1.0);
  const glm::vec4 clip = cam.projection(1.0f) * cam.view() * glm::vec4(p, 1.0f);
  const int x = static_cast<int>((clip.x / clip.w * 0.5f + 0.5f) * static_cast<float>(bgr.cols));
  const int y = static_cast<int>((0.5f - clip.y / clip.w * 0.5f) * static_cast<float>(bgr.rows));
  const cv::Scalar m = cv::mean(bgr(cv::Rect(x - r, y - r, 2 * r + 1, 2 * r + 1)));
  return {static_cast<float>(m[2]), static_cast<float>(m[1]), static_cast<float>(m[0])};
}

const glm::vec3 kLeft(-0.25f, 0.0f, 0.0f), kRight(0.25f, 0.0f, 0.0f);

// The largest channel difference between a measured and an expected colour.
float off(const glm::vec3& measured, const glm::u8vec3& expected) {
  const glm::vec3 d = glm::abs(measured - glm::vec3(expected));
  return std::max({d.x, d.y, d.z});
}

// Which of two colours `measured` is nearer.
bool nearerTo(const glm::vec3& measured, const glm::u8vec3& a, const glm::u8vec3& b) {
  return glm::length(measured - glm::vec3(a)) < glm::length(measured - glm::vec3(b));
}

}  // namespace

class ColorByAttributeRender : public ::testing::Test {
 protected:
  void SetUp() override { r = std::make_unique<Renderer>(test::glContext()); }
  Camera camera() const { return r->defaultCamera(1.0f); }
  std::unique_ptr<Renderer> r;
};

TEST_F(ColorByAttributeRender, KnownIntensitiesGiveKnownColoursInBothPasses) {
  r->setPointCloud(square("halves", [](PointCloud& c, std::size_t, bool left) {
    c.intensities.push_back(left ? 100.0f : 900.0f);
  }));
  EibprSettings e = flat(ColorMode::Intensity);  // turbo over the 2nd..98th percentiles
  ColorSettings map = e.color;
  map.percentiles = {0.0f, 100.0f};
  PointCloud ends = square("ends", [](PointCloud& c, std::size_t, bool left) {
    c.intensities.push_back(left ? 100.0f : 900.0f);
  });
  const std::vector<glm::u8vec3> want = attributeColors(ends, map);
  const glm::u8vec3 low = want.front(), high = want.back();  // turbo's two ends
  const cv::Mat one = r->render(camera(), e).color;
  EXPECT_LT(off(colourAt(one, camera(), kLeft), low), 3.0f);
  EXPECT_LT(off(colourAt(one, camera(), kRight), high), 3.0f);
  for (StrokePlacement placement : {StrokePlacement::Anchored, StrokePlacement::Pixels}) {
    SCOPED_TRACE(std::string(toString(placement)));
    PainterlySettings p;
    p.placement = placement;
    const cv::Mat two = r->renderPainterly(camera(), e, p).color;
    EXPECT_TRUE(nearerTo(colourAt(two, camera(), kLeft, 8), low, high));
    EXPECT_TRUE(nearerTo(colourAt(two, camera(), kRight, 8), high, low));
  }
}

TEST_F(ColorByAttributeRender, ANanIntensityIsMissingAndDrawnInTheMaterialColour) {
  // The left half's intensities are NaN: no value, so the material colour,
  // as a cloud without intensity is drawn, not the map's minimum; the
  // right half spans the map alone (NaN is left out of the percentiles).
  const auto halves = [](PointCloud& c, std::size_t i, bool left) {
    c.intensities.push_back(left ? std::nanf("") : static_cast<float>(i % 7));
  };
  PointCloud cloud = square("nan halves", halves);
  ColorSettings byIntensity;
  byIntensity.mode = ColorMode::Intensity;
  const std::vector<glm::u8vec3> cpu = attributeColors(cloud, byIntensity);
  const glm::u8vec3 defaultMaterial(204, 158, 107);  // EibprSettings::materialColor, sRGB
  EXPECT_EQ(cpu.front(), defaultMaterial);
  const glm::u8vec3 mapLow = cpu[cloud.size() - 7], mapHigh = cpu[cloud.size() - 1];
  EXPECT_NE(mapLow, mapHigh);
  r->setPointCloud(std::move(cloud));
  EibprSettings e = flat(ColorMode::Intensity);
  e.materialColor = {0.2f, 0.6f, 0.4f};
  const glm::u8vec3 material(51, 153, 102);
  const cv::Mat one = r->render(camera(), e).color;
  EXPECT_LT(off(colourAt(one, camera(), kLeft), material), 3.0f);
  const cv::Mat two = r->renderPainterly(camera(), e, {}).color;
  const glm::u8vec3 mapMinimum = attributeColors(
      square(
          "ends", [](PointCloud& c, std::size_t i, bool) { c.intensities.push_back(i % 2); }, 2),
      byIntensity)[0];
  EXPECT_TRUE(nearerTo(colourAt(two, camera(), kLeft, 8), material, mapMinimum))
      << "under the strokes too";
  // A new material colour recolours the missing points.
  e.materialColor = {0.9f, 0.1f, 0.1f};
  const cv::Mat red = r->render(camera(), e).color;
  EXPECT_LT(off(colourAt(red, camera(), kLeft), glm::u8vec3(230, 26, 26)), 3.0f);
}

TEST_F(ColorByAttributeRender, ClassTwoIsTheGroundColourAndNineTheWaters) {
  r->setPointCloud(square("classes.las", [](PointCloud& c, std::size_t, bool left) {
    c.classifications.push_back(left ? 2 : 9);
  }));
  const cv::Mat one = r->render(camera(), flat(ColorMode::Classification)).color;
  EXPECT_LT(off(colourAt(one, camera(), kLeft), classificationColor(2)), 3.0f);
  EXPECT_LT(off(colourAt(one, camera(), kRight), classificationColor(9)), 3.0f);
  const cv::Mat two = r->renderPainterly(camera(), flat(ColorMode::Classification), {}).color;
  EXPECT_TRUE(
      nearerTo(colourAt(two, camera(), kLeft, 8), classificationColor(2), classificationColor(9)));
}

TEST_F(ColorByAttributeRender, TwoScansTwoColours) {
  PointCloud left = square("left", [](PointCloud&, std::size_t, bool) {});
  PointCloud right = left;
  left.keep([&] {
    std::vector<std::size_t> k;
    for (std::size_t i = 0; i < left.size(); ++i)
      if (left.positions[i].x < 0.0f) k.push_back(i);
    return k;
  }());
  right.name = "right";
  right.keep([&] {
    std::vector<std::size_t> k;
    for (std::size_t i = 0; i < right.size(); ++i)
      if (right.positions[i].x >= 0.0f) k.push_back(i);
    return k;
  }());
  left.append(right);
  r->setPointCloud(std::move(left));
  const cv::Mat one = r->render(camera(), flat(ColorMode::Scan)).color;
  EXPECT_LT(off(colourAt(one, camera(), kLeft), scanColor(0)), 3.0f);
  EXPECT_LT(off(colourAt(one, camera(), kRight), scanColor(1)), 3.0f);
}

TEST_F(ColorByAttributeRender, AutoPicksRgbThenIntensityThenTheMaterial) {
  const auto withBoth = [](PointCloud& c, std::size_t, bool left) {
    c.colors.push_back(left ? glm::u8vec3(200, 40, 40) : glm::u8vec3(40, 40, 200));
    c.intensities.push_back(left ? 0.0f : 1.0f);
  };
  r->setPointCloud(square("both", withBoth));
  const cv::Mat rgb = r->render(camera(), flat(ColorMode::Auto)).color;
  EXPECT_LT(off(colourAt(rgb, camera(), kLeft), glm::u8vec3(200, 40, 40)), 3.0f);

  PointCloud intensity = square("intensity", withBoth);
  intensity.colors.clear();
  const std::vector<glm::u8vec3> want = attributeColors(intensity, ColorSettings{});
  r->setPointCloud(std::move(intensity));
  const cv::Mat byIntensity = r->render(camera(), flat(ColorMode::Auto)).color;
  EXPECT_LT(off(colourAt(byIntensity, camera(), kRight), want.back()), 3.0f);

  r->setPointCloud(square("plain", [](PointCloud&, std::size_t, bool) {}));
  EibprSettings e = flat(ColorMode::Auto);
  e.materialColor = {0.2f, 0.6f, 0.4f};
  const cv::Mat material = r->render(camera(), e).color;
  EXPECT_LT(off(colourAt(material, camera(), kLeft), glm::u8vec3(51, 153, 102)), 3.0f);
}

TEST_F(ColorByAttributeRender, ChangingTheModeOnALiveRendererRecolours) {
  r->setPointCloud(square("live", [](PointCloud& c, std::size_t, bool left) {
    c.colors.push_back(glm::u8vec3(30, 160, 30));
    c.classifications.push_back(left ? 6 : 2);
  }));
  const glm::u8vec3 green(30, 160, 30);
  for (int round = 0; round < 2; ++round) {
    EXPECT_LT(
        off(colourAt(r->render(camera(), flat(ColorMode::Rgb)).color, camera(), kLeft), green),
        3.0f);
    const cv::Mat k = r->render(camera(), flat(ColorMode::Classification)).color;
    EXPECT_LT(off(colourAt(k, camera(), kLeft), classificationColor(6)), 3.0f);
    EXPECT_LT(off(colourAt(k, camera(), kRight), classificationColor(2)), 3.0f);
  }
}

TEST_F(ColorByAttributeRender, TheNormalIsTheColourInBothPasses) {
  r->setPointCloud(square("flat", [](PointCloud&, std::size_t, bool) {}));
  // The square faces +z: 0.5 + 0.5 n = (0.5, 0.5, 1).
  const cv::Mat one = r->render(camera(), flat(ColorMode::Normal)).color;
  EXPECT_LT(off(colourAt(one, camera(), kLeft), glm::u8vec3(128, 128, 255)), 4.0f);
  const cv::Mat two = r->renderPainterly(camera(), flat(ColorMode::Normal), {}).color;
  const glm::vec3 painted = colourAt(two, camera(), kLeft, 8);
  EXPECT_GT(painted.b, painted.r + 60.0f) << "blue: the normal (0, 0, 1)";
  EXPECT_NEAR(painted.r, painted.g, 12.0f);

  // A sphere's top (seen from the front) is green: n near +y.
  r->setPointCloud(makeSphere(40000, 0.5f));
  const cv::Mat sphere = r->render(camera(), flat(ColorMode::Normal)).color;
  const glm::vec3 top = colourAt(sphere, camera(), glm::vec3(0.0f, 0.42f, 0.27f), 2);
  EXPECT_GT(top.g, top.r + 40.0f);
  EXPECT_GT(top.g, top.b);
}

TEST_F(ColorByAttributeRender, AMissingAttributeIsADataErrorNamingTheCloud) {
  r->setPointCloud(square(
      "x.ply", [](PointCloud& c, std::size_t, bool) { c.colors.push_back(glm::u8vec3(1)); }));
  try {
    r->render(camera(), flat(ColorMode::Intensity));
    FAIL() << "no error";
  } catch (const UsageError& e) {
    FAIL() << "a data error (exit 1), not a usage error: " << e.what();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x.ply has no intensity (it has: rgb, scan", 0), 0u)
        << e.what();
  }
}
