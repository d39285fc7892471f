#pragma once
// Showing images in a window (the viewer): a texture that holds a cv::Mat,
// for a UI toolkit to draw, and a read of the window's pixels. The GL calls
// stay in the library; the texture's GL name, which the toolkit draws with,
// is in <pbpr/platform/window.h> (platform::textureName).

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

namespace pbpr {

class Context;

namespace platform {
struct DisplayTextureAccess;  // defined in the library: platform::textureName's way in
}

class DisplayTexture {
 public:
  /// The context must be current whenever the texture is used or destroyed.
  explicit DisplayTexture(Context& context);
  ~DisplayTexture();
  DisplayTexture(const DisplayTexture&) = delete;
  DisplayTexture& operator=(const DisplayTexture&) = delete;

  /// Uploads a BGR8 (CV_8UC3) image, top row first; reallocates on a size change.
  void upload(const cv::Mat& bgr);
  int width() const;
  int height() const;

 private:
  friend struct platform::DisplayTextureAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The default framebuffer's pixels (the window), BGR8, top row first.
cv::Mat readWindowPixels(Context& context, int width, int height);

}  // namespace pbpr
