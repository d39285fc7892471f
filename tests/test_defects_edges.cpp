// The edge step finds the surface's structure, not its sampling
// (docs/painterly.md, "Edges from structure"): on a smooth random cloud at
// s near 1 it leaves the interior alone, on the bunny and the built-in
// scene it keeps their real edges, and at a print's s the silhouette line
// follows the strokes instead of pass one's scalloped splat outline. Each
// figure is measured on rendered frames (tests/support/paint_measures.h)
// and printed.
#include <gtest/gtest.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/glm.hpp>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "gl_fixture.h"
#include "image_compare.h"
#include "paint_measures.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

std::string bunnyConf() {
  const std::string dir = PBPR_TEST_DATA_DIR;
  const std::string conf = dir + "/bunny_scans/bun.conf";
  return !dir.empty() && fs::exists(conf) ? conf : std::string();
}

/// One frame of the default style painted with and without edge
/// darkening, and pass one's surface.
struct EdgeFrames {
  cv::Mat withEdges, withoutEdges, surface;
};

EdgeFrames paint(Renderer& renderer, const Camera& camera, Style style, const std::string& name) {
  EdgeFrames f;
  f.withEdges = renderer.renderPainterly(camera, style.eibpr, style.painterly).color;
  f.surface = test::surfaceMask(renderer.readAov(Aov::Depth));
  style.painterly.post.edgeDarkening = false;
  f.withoutEdges = renderer.renderPainterly(camera, style.eibpr, style.painterly).color;
  cv::imwrite(test::outputDir() + "/defects_edges_" + name + ".png", f.withEdges);
  return f;
}

/// The camera the figures before the edge step found structure were
/// measured at: the bounding sphere framed along the default view (the
/// default camera of that code), so that they stay comparable whatever
/// the default framing does.
Camera sphereCamera(const Renderer& renderer, float aspect) {
  const WorldSphere s = renderer.boundingSphere();
  const UpAxis up = renderer.upAxis();
  return Camera::framing(s.centre, s.radius, aspect, 40.0f, viewDirection(up), upVector(up));
}

Style defaultStyle(int side) {
  Style style = loadStyle("default");
  style.eibpr.width = style.eibpr.height = side;
  return style;
}

void printShare(const char* what, const test::Share& s) {
  std::printf("[ edges    ] %s: %.4f%% (%zu of %zu pixels)\n", what, 100.0 * s.share, s.hits,
              s.pixels);
}

class DefectsEdges : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer = std::make_unique<Renderer>(test::glContext()); }
  static void TearDownTestSuite() { renderer.reset(); }
  static std::unique_ptr<Renderer> renderer;
};
std::unique_ptr<Renderer> DefectsEdges::renderer;

TEST_F(DefectsEdges, ASmoothRandomCloudDrawsNoEdgesInside) {
  // At s = 1.04 the nearest points' depths of a random sampling differ from
  // pixel to pixel, and points of the back surface win pixels here and
  // there: 15.3% of the interior darkened before the edge step worked at
  // the buffer's scale.
  renderer->setPointCloud(loadInput("builtin:dense:2M"));
  const Style style = defaultStyle(768);
  const EdgeFrames f = paint(*renderer, renderer->defaultCamera(1.0f), style, "dense");
  const test::Share inside = test::interiorDarkened(f.withEdges, f.withoutEdges, f.surface);
  printShare("builtin:dense:2M at 768, interior darkened", inside);
  printShare("builtin:dense:2M at 768, darkened pixels",
             test::darkenedPixels(f.withEdges, f.withoutEdges));
  EXPECT_LE(inside.share, 0.015);
  // The silhouette is still drawn: its line is about 2 x the outline's
  // length (2,400 pixels at least around a shape 690 pixels across).
  EXPECT_GT(test::darkenedPixels(f.withEdges, f.withoutEdges).hits, 4000u);
}

TEST_F(DefectsEdges, TheBunnyAndTheSceneKeepTheirEdges) {
  // The figures before the edge step found structure (the same measures,
  // the same camera, the code without it): the bunny's 8,526 edge pixels
  // at 768 (15% darker than without edges, anywhere), the scene's 6,350
  // inside its objects (its folds, the vase over the plate). At most 20%
  // fewer of each. The count is relative, not in levels: before, the
  // canvas showed between strokes, and a line over the bright canvas took
  // more levels than over paint (in levels the bunny counted 8,788 and
  // the scene's interior 4,445, which the canvas's flecks decided).
  const std::string conf = bunnyConf();
  if (!conf.empty()) {
    renderer->setPointCloud(loadInputs({conf}));
    const EdgeFrames f =
        paint(*renderer, sphereCamera(*renderer, 1.0f), defaultStyle(768), "bunny");
    const test::Share edges = test::edgePixels(f.withEdges, f.withoutEdges);
    printShare("bunny at 768, edge pixels (15% darker)", edges);
    printShare("bunny at 768, darkened pixels (20 levels)",
               test::darkenedPixels(f.withEdges, f.withoutEdges));
    printShare("bunny at 768, interior darkened",
               test::interiorDarkened(f.withEdges, f.withoutEdges, f.surface));
    EXPECT_GE(edges.hits, static_cast<std::size_t>(0.8 * 8526));
  } else {
    std::printf("[ edges    ] the bunny scans are absent (PBPR_DATA_DIR): bunny skipped\n");
  }
  renderer->setPointCloud(loadInput("builtin:scene"));
  const EdgeFrames f = paint(*renderer, sphereCamera(*renderer, 1.0f), defaultStyle(768), "scene");
  const test::Share inside =
      test::edgePixels(f.withEdges, f.withoutEdges, test::insetMask(f.surface, 7));
  printShare("builtin:scene at 768, interior edge pixels (15% darker)", inside);
  printShare("builtin:scene at 768, interior darkened (20 levels)",
             test::interiorDarkened(f.withEdges, f.withoutEdges, f.surface));
  printShare("builtin:scene at 768, darkened pixels",
             test::darkenedPixels(f.withEdges, f.withoutEdges));
  EXPECT_GE(inside.hits, static_cast<std::size_t>(0.8 * 6350));
}

/// A 1024 x 1024 crop of an A1 print (7016 x 9933, the default camera at
/// that aspect) around image pixel `pixel`: the same eye, a field of view
/// narrowed to the crop's, turned toward it.
Camera printCrop(const Renderer& renderer, glm::dvec2 pixel, int cropSide) {
  const glm::dvec2 print(7016.0, 9933.0);
  const Camera whole = sphereCamera(renderer, static_cast<float>(print.x / print.y));
  const double halfTan = std::tan(glm::radians(0.5 * whole.fovYDegrees));
  const glm::dvec3 forward = glm::normalize(whole.target - whole.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(whole.up)));
  const glm::dvec3 up = glm::cross(right, forward);
  const glm::dvec2 at = (pixel - 0.5 * print) / (0.5 * print.y) * halfTan;
  Camera crop = whole;
  crop.target = whole.eye + forward + at.x * right - at.y * up;
  crop.fovYDegrees = static_cast<float>(
      2.0 * glm::degrees(std::atan(halfTan * static_cast<double>(cropSide) / print.y)));
  const WorldSphere sphere = renderer.boundingSphere();
  return crop.withClipPlanesFor(sphere.centre, sphere.radius);
}

/// Of the pixels the edge step darkens by more than 20 levels, the share
/// more than `distance` pixels from any paint (the frame without edges
/// differs there from its canvas colour, grain off).
test::Share linePixelsAwayFromPaint(const EdgeFrames& f, float distance) {
  const cv::Vec3b canvas = f.withoutEdges.at<cv::Vec3b>(0, 0);
  cv::Mat diff, onCanvas;
  cv::absdiff(f.withoutEdges, cv::Scalar(canvas[0], canvas[1], canvas[2]), diff);
  cv::inRange(diff, cv::Scalar::all(0), cv::Scalar::all(3), onCanvas);
  cv::Mat toPaint;
  cv::distanceTransform(onCanvas, toPaint, cv::DIST_L2, 3);
  const cv::Mat darkened = test::luminance(f.withoutEdges) - test::luminance(f.withEdges) > 20.0;
  test::Share s;
  s.pixels = static_cast<std::size_t>(cv::countNonZero(darkened));
  s.hits = static_cast<std::size_t>(cv::countNonZero(darkened & (toPaint > distance)));
  s.share = s.pixels ? static_cast<double>(s.hits) / static_cast<double>(s.pixels) : 0.0;
  return s;
}

TEST_F(DefectsEdges, AtAPrintsScaleTheOutlineFollowsTheStrokes) {
  // s = 47, an A1 print's: pass one's silhouette is a chain of splat arcs a
  // buffer pixel (47 pixels) wide that reach past the strokes. Before the
  // mask was built at the buffer's scale, 92% of the line lay more than 8
  // pixels from any paint on this crop of the bunny's back.
  const std::string conf = bunnyConf();
  if (conf.empty()) GTEST_SKIP() << "the bunny scans are absent (PBPR_DATA_DIR)";
  renderer->setPointCloud(loadInputs({conf}));
  Style style = defaultStyle(1024);
  style.eibpr.bufferRatio = 47.0f;
  style.painterly.post.canvasGrain = false;  // a plain canvas: paint is what differs from it
  const Camera crop = printCrop(*renderer, {4970.0, 4700.0}, 1024);
  const EdgeFrames f = paint(*renderer, crop, style, "print_crop");
  const test::Share away = linePixelsAwayFromPaint(f, 8.0f);
  printShare("bunny, A1 crop at s = 47, line pixels over 8 px from paint", away);
  EXPECT_GT(away.pixels, 2000u) << "the outline is drawn";
  EXPECT_LT(away.share, 0.1);
}

}  // namespace
