// A sequence's files besides its frames (turntable_files.h).

#include "turntable_files.h"

#include <fcntl.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <opencv2/imgproc.hpp>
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
  const cv::Mat img = tryReadImage(path, cv::IMREAD_UNCHANGED);
  if (img.empty() || img.type() != CV_8UC4) return tryReadImage(path, cv::IMREAD_COLOR);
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

void writeFileAtomically(const fs::path& path, const std::string& bytes, const std::string& what) {
  const fs::path tmp = temporaryBeside(path);
  // POSIX calls, not a stream: each failure keeps its errno (a full disk
  // shows at write() or close(), EFBIG under a file size limit), and the
  // temporary file goes on every way out.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error(path.string() + ": cannot write the " + what + " (creating " + tmp.string() + ": " +
                std::strerror(errno) + ")");
  }
  auto fail = [&](const char* step, int err) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(path.string() + ": cannot write the " + what + " (" + step + ": " +
                std::strerror(err) + ")");
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("writing", err);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("closing", errno);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(path.string() + ": cannot move the " + what + " into place: " + ec.message());
  }
}

void writeJsonAtomically(const fs::path& path, const nlohmann::json& j) {
  writeFileAtomically(path, j.dump(2) + "\n", "manifest");
}

std::vector<fs::path> removeTemporaryFiles(const fs::path& dir,
                                           const std::vector<std::string>& targets) {
  std::vector<fs::path> removed;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot list the folder: " + ec.message());
  std::vector<std::string> sorted = targets;
  std::sort(sorted.begin(), sorted.end());
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    // ".TARGET.tmp-PID-N" (with the target's extension again for images):
    // TARGET lies between the leading dot and the last ".tmp-".
    const std::string name = it->path().filename().string();
    const std::size_t tmp = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || tmp == std::string::npos || tmp < 1) continue;
    const std::string target = name.substr(1, tmp - 1);
    if (!std::binary_search(sorted.begin(), sorted.end(), target)) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) {
      removed.push_back(it->path());
    } else if (rm) {
      throw Error(it->path().string() +
                  ": cannot remove this stale temporary file: " + rm.message());
    }
  }
  if (ec) throw Error(dir.string() + ": cannot list the folder: " + ec.message());
  return removed;
}

}  // namespace pbpr::cli
