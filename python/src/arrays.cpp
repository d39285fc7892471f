// Images between OpenCV and numpy (bindings.h): the library's BGR(A) as
// RGB(A), the float AOVs as they are; one copy, into the array's memory.

#include <pbpr/error.h>

#include <opencv2/imgproc.hpp>

#include "bindings.h"

namespace pbpr::python {

py::array toNumpy(const cv::Mat& image) {
  const auto rows = static_cast<py::ssize_t>(image.rows);
  const auto cols = static_cast<py::ssize_t>(image.cols);
  switch (image.type()) {
    case CV_8UC3:
    case CV_8UC4: {
      const int channels = image.channels();
      py::array_t<std::uint8_t> out({rows, cols, static_cast<py::ssize_t>(channels)});
      cv::Mat view(image.rows, image.cols, image.type(), out.mutable_data());
      cv::cvtColor(image, view, channels == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_BGRA2RGBA);
      return std::move(out);
    }
    case CV_32FC1: {
      py::array_t<float> out({rows, cols});
      image.copyTo(cv::Mat(image.rows, image.cols, CV_32FC1, out.mutable_data()));
      return std::move(out);
    }
    case CV_32FC3: {
      py::array_t<float> out({rows, cols, py::ssize_t{3}});
      image.copyTo(cv::Mat(image.rows, image.cols, CV_32FC3, out.mutable_data()));
      return std::move(out);
    }
    default:
      throw Error("internal: no numpy conversion for an image of OpenCV type " +
                  std::to_string(image.type()));
  }
}

}  // namespace pbpr::python
