#pragma once
// The codecs module, libpbpr_codecs.so (sys/module.h): OpenCV's image
// codecs (imgcodecs, which brings GDAL, GDCM and ~130 other libraries) and
// its video writer (videoio, which brings FFmpeg). image_io.cpp and
// palette.cpp call it; it loads at the first image read or written.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sys/module.h"

namespace pbpr::modules {

/// An open video file being written (OpenCV's VideoWriter in the module).
class VideoEncoder {
 public:
  virtual ~VideoEncoder() = default;
  /// Appends one BGR frame of the size the file was opened with.
  virtual void write(const cv::Mat& bgr) = 0;
  /// Finishes the file.
  virtual void release() = 0;
};

/// The module's table.
struct CodecsModule {
  sys::ModuleHeader header;
  /// cv::haveImageWriter.
  bool (*haveImageWriter)(const std::string& path);
  /// cv::imencode; throws cv::Exception as it does.
  bool (*encode)(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& bytes,
                 const std::vector<int>& params);
  /// cv::imdecode of the bytes in `bytes` (one row of CV_8U); throws cv::Exception.
  cv::Mat (*decode)(const cv::Mat& bytes, int flags);
  /// cv::imread.
  cv::Mat (*read)(const std::string& path, int flags);
  /// A video file at `path` (mp4v, or MJPG when `mjpeg`) of `fps` frames a
  /// second and frames of `size`; null when no encoder opens.
  std::unique_ptr<VideoEncoder> (*openVideo)(const std::string& path, bool mjpeg, double fps,
                                             cv::Size size);
};

/// The name of the C function that returns the table.
inline constexpr const char* kCodecsModuleEntry = "pbpr_codecs_module";

/// The loaded module (loads it at the first call; throws pbpr::Error when it
/// cannot be loaded).
const CodecsModule& codecs();

}  // namespace pbpr::modules
