// AOVs as image files: the raw float AOVs of Renderer::readAov encoded as
// 16-bit PNG channels (encodeAov; what `pbpr-batch render --aov` writes).

#include <pbpr/eibpr.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace pbpr {

cv::Mat encodeAov(Aov aov, const cv::Mat& raw) {
  switch (aov) {
    case Aov::Color: return raw;
    case Aov::Normal:
    case Aov::E1: {
      CV_Assert(raw.type() == CV_32FC3);
      cv::Mat out(raw.size(), CV_16UC3, cv::Scalar::all(0));
      for (int y = 0; y < raw.rows; ++y) {
        for (int x = 0; x < raw.cols; ++x) {
          const cv::Vec3f v = raw.at<cv::Vec3f>(y, x);
          if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) continue;  // background
          auto q = [](float c) {
            return static_cast<ushort>(
                std::lround(std::clamp((c + 1.0f) * 0.5f, 0.0f, 1.0f) * 65535.0f));
          };
          out.at<cv::Vec3w>(y, x) =
              cv::Vec3w(q(v[2]), q(v[1]), q(v[0]));  // BGR: file RGB = (x, y, z)
        }
      }
      return out;
    }
    case Aov::Depth: return raw;
    case Aov::Count: {
      cv::Mat out;
      raw.convertTo(out, CV_16UC1);  // saturates at 65535
      return out;
    }
  }
  return raw;
}

}  // namespace pbpr
