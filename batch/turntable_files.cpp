// The turntable's files besides its frames (turntable_files.h).

#include "turntable_files.h"

#include <pbpr/error.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "cli_util.h"

namespace pbpr::cli {
namespace {

namespace fs = std::filesystem;

// FNV-1a 64, as 16 hex digits: the manifest's content hashes.
std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

// A name no other process sharing the folder uses: ".NAME.tmp-PID-RANDOM".
fs::path temporaryBeside(const fs::path& path) {
  return path.parent_path() /
         ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
          std::to_string(std::random_device{}()));
}

}  // namespace

std::string fileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read it to hash it");
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h = fnv1a(buf.data(), static_cast<std::size_t>(in.gcount()), h);
  }
  return hex(h);
}

std::string textHash(const std::string& text) {
  return hex(fnv1a(text.data(), text.size()));
}

// Thumbnails of `frames` (image files) in a grid, `columns` wide, each
// `thumbWidth` pixels wide.
namespace {
// A frame as BGR8: one with alpha (--background transparent) over the
// sheet's white.
cv::Mat sheetFrame(const std::string& path) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty() || img.type() != CV_8UC4) return cv::imread(path, cv::IMREAD_COLOR);
  cv::Mat colour, alpha;
  cv::cvtColor(img, colour, cv::COLOR_BGRA2BGR);
  colour.convertTo(colour, CV_32FC3);
  cv::extractChannel(img, alpha, 3);
  alpha.convertTo(alpha, CV_32F, 1.0 / 255.0);
  cv::cvtColor(alpha, alpha, cv::COLOR_GRAY2BGR);
  cv::Mat out = colour.mul(alpha) + (cv::Scalar::all(1.0) - alpha) * 255.0;
  out.convertTo(out, CV_8UC3);
  return out;
}
}  // namespace

cv::Mat contactSheet(const std::vector<std::string>& frames, int columns, int thumbWidth) {
  if (frames.empty()) throw Error("contact sheet: no frames");
  std::vector<cv::Mat> thumbs;
  int thumbHeight = 0;
  for (const std::string& f : frames) {
    const cv::Mat img = sheetFrame(f);
    if (img.empty()) throw Error(f + ": cannot read this frame for the contact sheet");
    cv::Mat t;
    const int h = std::max(1, img.rows * thumbWidth / std::max(img.cols, 1));
    cv::resize(img, t, cv::Size(thumbWidth, h), 0, 0, cv::INTER_AREA);
    thumbHeight = std::max(thumbHeight, h);
    thumbs.push_back(t);
  }
  const int rows = (static_cast<int>(thumbs.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * thumbHeight, columns * thumbWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < thumbs.size(); ++i) {
    const int r = static_cast<int>(i) / columns;
    const int c = static_cast<int>(i) % columns;
    thumbs[i].copyTo(
        sheet(cv::Rect(c * thumbWidth, r * thumbHeight, thumbs[i].cols, thumbs[i].rows)));
  }
  return sheet;
}

// The frames as a video through OpenCV's VideoWriter (mp4v for .mp4, MJPG
// for .avi), written under a temporary name and renamed into place.
void writeVideo(const std::vector<std::string>& frames, const std::string& path, double fps) {
  if (frames.empty()) throw Error(path + ": no frames for the video");
  const cv::Mat first = cv::imread(frames.front(), cv::IMREAD_COLOR);
  if (first.empty()) throw Error(frames.front() + ": cannot read this frame for the video");
  const std::string ext = lowerExtension(path);
  const int fourcc = ext == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                   : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  const fs::path tmp = temporaryBeside(path).string() + ext;  // the encoder goes by the extension
  cv::VideoWriter writer(tmp.string(), fourcc, fps, first.size());
  if (!writer.isOpened()) {
    throw Error(
        path + ": OpenCV's VideoWriter could not open an encoder for " + ext +
        " (this OpenCV build may lack FFmpeg; use --contact-sheet or encode the PNGs yourself)");
  }
  for (const std::string& f : frames) {
    const cv::Mat img = cv::imread(f, cv::IMREAD_COLOR);
    if (img.empty() || img.size() != first.size())
      throw Error(f + ": cannot add this frame to the video");
    writer.write(img);
  }
  writer.release();
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot move the finished video into place: " + ec.message());
}

void writeJsonAtomically(const fs::path& path, const nlohmann::json& j) {
  const fs::path tmp = temporaryBeside(path);
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw Error(path.string() + ": cannot write the manifest");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot move the manifest into place: " + ec.message());
}

}  // namespace pbpr::cli
