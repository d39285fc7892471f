// pbpr_paint_measures: the painting's defect measures (tests/support/
// paint_measures.h) over images on disk, for the docs and by hand.
//
//   pbpr_paint_measures darkened WITH.png WITHOUT.png DEPTH.tiff
//   pbpr_paint_measures speckle IMAGE.png DEPTH.tiff
//   pbpr_paint_measures canvas ON_MAGENTA.png ON_GREEN.png DEPTH.tiff
//   pbpr_paint_measures box DEPTH.tiff
//
// DEPTH.tiff is the frame's depth AOV (pbpr-batch render --aov depth).

#include <cstdio>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "paint_measures.h"

namespace {

cv::Mat load(const char* path, int flags) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error(std::string("cannot read the image ") + path);
  return m;
}

cv::Mat surfaceOf(const char* depthPath) {
  const cv::Mat depth = load(depthPath, cv::IMREAD_UNCHANGED);
  if (depth.type() != CV_32F)
    throw std::runtime_error(std::string(depthPath) + " is no 32-bit float depth AOV");
  return pbpr::test::surfaceMask(depth);
}

void print(const char* what, const pbpr::test::Share& s) {
  std::printf("%s %.4f%% (%zu of %zu pixels)\n", what, 100.0 * s.share, s.hits, s.pixels);
}

int usage() {
  std::fprintf(stderr,
               "usage: pbpr_paint_measures darkened WITH.png WITHOUT.png DEPTH.tiff\n"
               "       pbpr_paint_measures speckle IMAGE.png DEPTH.tiff\n"
               "       pbpr_paint_measures canvas ON_MAGENTA.png ON_GREEN.png DEPTH.tiff\n"
               "       pbpr_paint_measures box DEPTH.tiff\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pbpr::test;
  if (argc < 3) return usage();
  const std::string what = argv[1];
  try {
    if (what == "darkened" && argc == 5) {
      const cv::Mat with = load(argv[2], cv::IMREAD_COLOR),
                    without = load(argv[3], cv::IMREAD_COLOR);
      const cv::Mat surface = surfaceOf(argv[4]);
      print("interior darkened", interiorDarkened(with, without, surface));
      print("darkened pixels", darkenedPixels(with, without));
      print("edge pixels (15% darker)", edgePixels(with, without));
      print("interior edge pixels (15% darker, 7 px inside)",
            edgePixels(with, without, insetMask(surface, 7)));
    } else if (what == "speckle" && argc == 4) {
      const cv::Mat image = load(argv[2], cv::IMREAD_COLOR);
      const cv::Mat surface = surfaceOf(argv[3]);
      print("dark speckle", speckle(image, surface, Speckle::Dark));
      print("light speckle", speckle(image, surface, Speckle::Light));
    } else if (what == "canvas" && argc == 5) {
      const cv::Mat a = load(argv[2], cv::IMREAD_COLOR), b = load(argv[3], cv::IMREAD_COLOR);
      print("canvas shown", canvasShown(a, b, surfaceOf(argv[4])));
    } else if (what == "box" && argc == 3) {
      const ObjectBox b = objectBox(surfaceOf(argv[2]));
      std::printf("box %d,%d %dx%d: off centre %.4f x %.4f, sides %.4f x %.4f\n", b.box.x, b.box.y,
                  b.box.width, b.box.height, b.offsetX, b.offsetY, b.sideX, b.sideY);
    } else {
      return usage();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbpr_paint_measures: %s\n", e.what());
    return 1;
  }
  return 0;
}
