// The codecs module (modules/codecs_module.h): OpenCV's image codecs and
// video writer behind the module's table. Built into libpbpr_codecs.so.
#include <pbpr/version.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "modules/codecs_module.h"

namespace pbpr::modules {
namespace {

class OpenCvVideo final : public VideoEncoder {
 public:
  OpenCvVideo(const std::string& path, int fourcc, double fps, cv::Size size)
      : writer_(path, fourcc, fps, size) {}
  bool isOpened() const { return writer_.isOpened(); }
  void write(const cv::Mat& bgr) override { writer_.write(bgr); }
  void release() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

bool haveImageWriter(const std::string& path) {
  return cv::haveImageWriter(path);
}

bool encode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& bytes,
            const std::vector<int>& params) {
  return cv::imencode(ext, image, bytes, params);
}

cv::Mat decode(const cv::Mat& bytes, int flags) {
  return cv::imdecode(bytes, flags);
}

cv::Mat read(const std::string& path, int flags) {
  return cv::imread(path, flags);
}

std::unique_ptr<VideoEncoder> openVideo(const std::string& path, bool mjpeg, double fps,
                                        cv::Size size) {
  const int fourcc = mjpeg ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                           : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  auto video = std::make_unique<OpenCvVideo>(path, fourcc, fps, size);
  if (!video->isOpened()) return nullptr;
  return video;
}

}  // namespace
}  // namespace pbpr::modules

extern "C" const void* pbpr_codecs_module() {
  namespace m = pbpr::modules;
  static const m::CodecsModule table{
      {pbpr::kVersionString}, &m::haveImageWriter, &m::encode, &m::decode, &m::read, &m::openVideo};
  return &table;
}
