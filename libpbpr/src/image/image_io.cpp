#include <pbpr/error.h>
#include <pbpr/image_io.h>

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

namespace pbpr {

namespace fs = std::filesystem;

void checkImageOutputPath(const std::string& path) {
  const fs::path p(path);
  const std::string ext = p.extension().string();
  if (ext.empty()) throw UsageError(path + ": the file name needs an extension (.png, .tiff, ...)");
  if (!cv::haveImageWriter(path))
    throw UsageError(path + ": OpenCV cannot write '" + ext + "' files");
  // A writer may exist and still refuse what is written here (8-bit
  // colour; OpenEXR takes floats only): probed on one pixel, so -o x.exr
  // fails before the rendering rather than after it (issue 14).
  bool encodes = false;
  try {
    std::vector<unsigned char> probe;
    encodes = cv::imencode(ext, cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0)), probe);
  } catch (const cv::Exception&) {
  }
  if (!encodes)
    throw UsageError(path + ": OpenCV cannot write 8-bit images as '" + ext +
                     "' (use .png or .tiff)");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw Error(path + ": is a folder");
  if (::access(dir.c_str(), W_OK) != 0) {
    throw Error(path + ": folder " + dir.string() + " is not writable: " + std::strerror(errno));
  }
}

void writeImage(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw Error(path + ": refusing to write an empty image");
  checkImageOutputPath(path);
  const fs::path p(path);
  const std::string ext = p.extension().string();

  std::vector<unsigned char> bytes;
  try {
    if (!cv::imencode(ext, image, bytes)) throw UsageError(path + ": OpenCV cannot encode " + ext);
  } catch (const cv::Exception& e) {
    throw UsageError(path + ": cannot encode this image as " + ext + " (" + e.err + ")");
  }

  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;

  // Write beside the target, then rename: readers see the whole file or none.
  // Unique among processes that share the folder (shards on other hosts,
  // containers that all run as PID 1): the pid and a random token.
  std::random_device entropy;
  const fs::path tmp = dir / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                              "-" + std::to_string(entropy()) + ext);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      out.close();
      fs::remove(tmp, ec);
      throw Error(path + ": writing failed: " + why);
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

cv::Mat readImage(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not an image");
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": no such file");
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw Error(path + ": not an image OpenCV can read");
  return m;
}

}  // namespace pbpr
