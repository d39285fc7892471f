#pragma once
// Straight and premultiplied alpha. The GL targets hold premultiplied
// linear light, sRGB-encoded (a transparent background's coverage is the
// alpha the strokes and the surface leave); images leave the library with
// straight alpha, as PNG stores it.

#include <opencv2/core.hpp>

namespace pbpr {

/// In place, BGRA8: premultiplied colour (linear light, sRGB-encoded) to
/// straight colour, colour = encode(decode(c) / alpha); 0 where alpha is 0.
/// Opaque pixels keep their values.
void unpremultiplySrgb(cv::Mat& bgra);

}  // namespace pbpr
