#include <pbpr/context.h>
#include <pbpr/display.h>
#include <pbpr/platform/window.h>

#include <opencv2/imgproc.hpp>

#include "gl/check.h"
#include "gl/objects.h"
#include "gl/state.h"

namespace pbpr {

struct DisplayTexture::Impl {
  explicit Impl(Context& c) : context(c) {}
  Context& context;
  gl::Texture2D texture{gl::NoCreate};
};

DisplayTexture::DisplayTexture(Context& context) : impl_(std::make_unique<Impl>(context)) {}
DisplayTexture::~DisplayTexture() {
  if (impl_) impl_->context.makeCurrent();
}

void DisplayTexture::upload(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  impl_->context.makeCurrent();
  cv::Mat rgba;
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  if (impl_->texture.id() == 0 || impl_->texture.width() != bgr.cols ||
      impl_->texture.height() != bgr.rows) {
    impl_->texture = gl::Texture2D(bgr.cols, bgr.rows, GL_RGBA8);
  }
  // Rows stay top first: the UI draws the texture with v = 0 at the top.
  gl::uploadRgba8(impl_->texture, rgba);
}

struct platform::DisplayTextureAccess {
  static std::uintptr_t name(const DisplayTexture& texture) { return texture.impl_->texture.id(); }
};

std::uintptr_t platform::textureName(const DisplayTexture& texture) {
  return DisplayTextureAccess::name(texture);
}
int DisplayTexture::width() const {
  return impl_->texture.width();
}
int DisplayTexture::height() const {
  return impl_->texture.height();
}

cv::Mat readWindowPixels(Context& context, int width, int height) {
  context.makeCurrent();
  gl::readFromWindow();
  const cv::Mat bgra = gl::readPixels(width, height, GL_BGRA, GL_UNSIGNED_BYTE, CV_8UC4);
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}

}  // namespace pbpr
