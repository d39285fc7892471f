#include "image/alpha.h"

#include <pbpr/error.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "image/parallel_rows.h"
#include "image/srgb.h"

namespace pbpr {

void unpremultiplySrgb(cv::Mat& bgra) {
  if (bgra.type() != CV_8UC4) throw Error("unpremultiplySrgb: needs a CV_8UC4 image");
  static const std::array<float, 256> decoded = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = srgbToLinear(i / 255.0f);
    return t;
  }();
  parallelFor(cv::Range(0, bgra.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      std::uint8_t* p = bgra.ptr<std::uint8_t>(y);
      for (int x = 0; x < bgra.cols; ++x, p += 4) {
        const int a = p[3];
        if (a == 255) continue;
        if (a == 0) {
          p[0] = p[1] = p[2] = 0;
          continue;
        }
        const float scale = 255.0f / static_cast<float>(a);
        for (int c = 0; c < 3; ++c) {
          const float straight = std::min(decoded[p[c]] * scale, 1.0f);
          p[c] = static_cast<std::uint8_t>(std::lround(linearToSrgb(straight) * 255.0f));
        }
      }
    }
  });
}

}  // namespace pbpr
