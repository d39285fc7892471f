// Images between OpenCV and numpy (bindings.h): the library's BGR(A) as
// RGB(A), single-channel and float images as they are; one copy, into the
// array's memory. Also pbpr.write_image() and pbpr.read_image(), through the
// library's image I/O (pbpr/image_io.h), so that a script needs no imaging
// package to save a frame.

#include <pbpr/error.h>
#include <pbpr/image_io.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <climits>

#include "arguments.h"
#include "bindings.h"
#include "gil.h"

namespace pbpr::python {
namespace {

template <typename T>
py::array copyOut(const cv::Mat& image) {
  const int channels = image.channels();
  std::vector<py::ssize_t> shape{image.rows, image.cols};
  if (channels > 1) shape.push_back(channels);
  py::array_t<T> out(shape);
  cv::Mat view(image.rows, image.cols, image.type(), out.mutable_data());
  if (channels == 3 && image.depth() != CV_32F) {
    cv::cvtColor(image, view, cv::COLOR_BGR2RGB);
  } else if (channels == 4 && image.depth() != CV_32F) {
    cv::cvtColor(image, view, cv::COLOR_BGRA2RGBA);
  } else {
    image.copyTo(view);
  }
  return std::move(out);
}

// A numpy image as a cv::Mat in OpenCV's order (RGB(A) -> BGR(A)).
cv::Mat fromNumpy(const py::object& in) {
  if (!py::isinstance<py::array>(in)) {
    raise(PyExc_TypeError, "image: expected a numpy array, got " + typeName(in));
  }
  const py::array a = py::array::ensure(in, py::array::c_style);
  if (!a || a.ndim() < 2 || a.ndim() > 3) {
    throw py::value_error("image: expected an H x W or H x W x C array, got shape " +
                          shapeText(py::reinterpret_borrow<py::array>(in)));
  }
  if (a.shape(0) == 0 || a.shape(1) == 0 || a.shape(0) > INT_MAX || a.shape(1) > INT_MAX) {
    throw py::value_error(
        "image: expected at least one pixel and at most 2147483647 a side, "
        "got shape " +
        shapeText(a));
  }
  const int channels = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  if (channels != 1 && channels != 3 && channels != 4)
    throw py::value_error("image: expected 1, 3 or 4 channels, got " + std::to_string(channels));
  int depth = -1;
  if (a.dtype().is(py::dtype::of<std::uint8_t>())) depth = CV_8U;
  if (a.dtype().is(py::dtype::of<std::uint16_t>())) depth = CV_16U;
  if (a.dtype().is(py::dtype::of<float>())) depth = CV_32F;
  if (depth < 0) {
    throw py::value_error("image: expected uint8, uint16 or float32 values, got " +
                          py::str(a.dtype()).cast<std::string>());
  }
  const cv::Mat view(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)),
                     CV_MAKETYPE(depth, channels), const_cast<void*>(a.data()));
  cv::Mat out;
  if (channels == 3 && depth != CV_32F) {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else if (channels == 4 && depth != CV_32F) {
    cv::cvtColor(view, out, cv::COLOR_RGBA2BGRA);
  } else {
    out = view.clone();
  }
  return out;
}

// The lower-case extension of `path` (".png"), or "".
std::string extensionOf(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The formats that store an image's depth as it is (the extension is
// checkImageOutputPath's to check first): uint8 goes anywhere,
// uint16 into PNG, TIFF and PNM, float32 into TIFF alone (lossless). Any
// other pair would be converted by the encoder (floats saturated to 0 or 1
// of 255: black), so it is refused.
void checkDepthFitsFormat(const std::string& path, int depth, const std::string& dtype) {
  const std::string ext = extensionOf(path);
  const bool tiff = ext == ".tif" || ext == ".tiff";
  if (depth == CV_16U && !(tiff || ext == ".png" || ext == ".pgm" || ext == ".ppm")) {
    raise(PyExc_ValueError, path + ": " + ext + " cannot hold " + dtype +
                                " values; .png, .tif/.tiff, .pgm and .ppm do (or convert: "
                                "(image >> 8).astype(numpy.uint8))");
  }
  if (depth == CV_32F && !tiff) {
    raise(PyExc_ValueError, path + ": " + ext + " cannot hold " + dtype +
                                " values; .tif/.tiff does (lossless), or convert: 0..1 to 8 bits "
                                "is (image.clip(0, 1) * 255).round().astype(numpy.uint8)");
  }
}

}  // namespace

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::tuple tupleOf(const glm::dvec3& v) {
  return py::make_tuple(v.x, v.y, v.z);
}

py::array toNumpy(const cv::Mat& image) {
  switch (image.depth()) {
    case CV_8U: return copyOut<std::uint8_t>(image);
    case CV_16U: return copyOut<std::uint16_t>(image);
    case CV_32F: return copyOut<float>(image);
    default:
      throw Error("no numpy conversion for an image of OpenCV type " +
                  std::to_string(image.type()));
  }
}

void bindImages(py::module_& m) {
  m.def(
      "write_image",
      [](const py::object& path, const py::object& image) {
        const std::string p = pathArg(path, "path");
        const cv::Mat mat = fromNumpy(image);
        checkImageOutputPath(p);  // the extension and the folder, before the depth
        checkDepthFitsFormat(p, mat.depth(), std::string(py::str(image.attr("dtype"))));
        const GilRelease release;
        writeImage(p, mat);
      },
      py::arg("path"), py::arg("image"), R"doc(
Writes a numpy image (H x W x 3 RGB or x 4 RGBA, or H x W; uint8, uint16 or
float32) to a file whose extension names the format (.png, .tiff, .jpg),
complete or not at all, as pbpr-batch writes its images. The values are
stored as they are: uint8 in any format, uint16 in .png, .tif/.tiff, .pgm
and .ppm, float32 in .tif/.tiff (lossless); another pair raises ValueError
(convert first).)doc");
  m.def(
      "read_image",
      [](const py::object& path) {
        const std::string p = pathArg(path, "path");
        cv::Mat mat;
        try {
          const GilRelease release;
          mat = readImage(p);
        } catch (const Error& e) {
          raiseIfFileProblem({p}, e);
          throw;
        }
        return toNumpy(mat);
      },
      py::arg("path"), "Reads an image file as numpy: RGB(A) channel order, its own depth");
}

}  // namespace pbpr::python
