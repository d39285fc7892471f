// Renders builtin:sphere through the installed library and checks that
// something other than the background came out.
#include <pbpr/builtin.h>
#include <pbpr/context.h>
#include <pbpr/renderer.h>
#include <pbpr/version.h>

#include <cstdio>

int main() {
  try {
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
