// Renders builtin:sphere through the installed library's full API and
// checks that something other than the background came out. Given an
// image's path (README.md's example writes bunny.png), checks that image
// instead: 800 x 600, BGR, painted in part, read with the library's reader.
#include <pbpr/builtin.h>
#include <pbpr/context.h>
#include <pbpr/image_io.h>
#include <pbpr/renderer.h>
#include <pbpr/version.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace {

int checkFullApi() {
  auto context = pbpr::createContext({});
  pbpr::Renderer renderer(*context);
  renderer.setPointCloud(pbpr::makeSphere(2000));
  pbpr::PointsSettings settings;
  settings.width = settings.height = 32;
  const cv::Mat img = renderer.renderPoints(renderer.defaultCamera(1.0f), settings);
  const cv::Vec3b centre = img.at<cv::Vec3b>(16, 16);
  const bool drawn = centre != cv::Vec3b(255, 255, 255);
  std::printf("consumer: libpbpr %s on %s, centre pixel %s\n", pbpr::runtimeVersion(),
              context->info().renderer.c_str(), drawn ? "drawn" : "EMPTY");
  return drawn ? 0 : 1;
}

// The share of pixels unlike the top-left corner (the canvas).
double paintedFraction(const cv::Mat& bgr) {
  const cv::Vec3b canvas = bgr.at<cv::Vec3b>(0, 0);
  int painted = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      int largest = 0;
      for (int c = 0; c < 3; ++c) largest = std::max(largest, std::abs(p[c] - canvas[c]));
      painted += largest > 40 ? 1 : 0;
    }
  }
  return static_cast<double>(painted) / static_cast<double>(bgr.total());
}

int checkImage(const char* path) {
  const cv::Mat image = pbpr::readImage(path);
  const double painted = image.type() == CV_8UC3 ? paintedFraction(image) : 0.0;
  const bool ok = image.cols == 800 && image.rows == 600 && painted > 0.05 && painted < 0.8;
  std::printf("consumer: %s is %d x %d, %d channels, %.1f %% painted: %s\n", path, image.cols,
              image.rows, image.channels(), 100.0 * painted, ok ? "ok" : "NOT THE EXAMPLE'S");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return argc > 1 ? checkImage(argv[1]) : checkFullApi();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
