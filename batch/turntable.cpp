#include "turntable.h"

#include <pbpr/error.h>
#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

namespace pbpr::cli {
namespace {

bool parseInt(const std::string& s, int& out) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = std::stoi(s);
  return true;
}

std::atomic<int> gStopSignal{0};

extern "C" void onStopSignal(int sig) {
  gStopSignal.store(sig);
}

}  // namespace

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parseInt(text.substr(slash + 1), s.count) || s.count < 1) {
    throw UsageError("--shard expects I/N or auto/N with N >= 1, got '" + text + "'");
  }
  const std::string first = text.substr(0, slash);
  if (first == "auto") {
    const char* names[] = {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"};
    for (const char* name : names) {
      const char* v = std::getenv(name);
      if (v != nullptr && *v != '\0') {
        if (!parseInt(v, s.index))
          throw UsageError(std::string(name) + "='" + v + "' is not a shard index");
        if (s.index >= s.count) {
          throw UsageError(std::string(name) + "=" + v + " is not below the shard count " +
                           std::to_string(s.count));
        }
        return s;
      }
    }
    throw UsageError("--shard auto/N: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set");
  }
  if (!parseInt(first, s.index) || s.index >= s.count) {
    throw UsageError("--shard " + text + ": I must be 0 to N-1");
  }
  return s;
}

std::pair<int, int> parseFrameRange(const std::string& text, int frames) {
  const std::size_t colon = text.find(':');
  int a = 0;
  int b = frames;
  if (colon == std::string::npos || (colon > 0 && !parseInt(text.substr(0, colon), a)) ||
      (colon + 1 < text.size() && !parseInt(text.substr(colon + 1), b))) {
    throw UsageError("--frames-range expects A:B (frames A up to, not including, B), got '" + text +
                     "'");
  }
  if (a >= b || a >= frames) {
    throw UsageError("--frames-range " + text + " holds no frame of 0.." +
                     std::to_string(frames - 1));
  }
  return {a, std::min(b, frames)};
}

Progress::Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) == 1) {}

void Progress::update(int done, int rendered, double seconds) {
  if (quiet_) return;
  const double fps = seconds > 0.0 ? rendered / seconds : 0.0;
  const double eta = fps > 0.0 ? (total_ - done) / fps : 0.0;
  if (tty_) {
    const int width = 30;
    const int filled = total_ > 0 ? width * done / total_ : width;
    std::fprintf(stderr, "\r[%s%s] %d/%d frames, %.1f fps, ETA %.0f s   ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total_, fps, eta);
    std::fflush(stderr);
  } else if (lastPrint_ < 0.0 || seconds - lastPrint_ >= 2.0 || done == total_) {
    std::fprintf(stderr, "pbpr-batch: %d/%d frames, %.1f fps, ETA %.0f s\n", done, total_, fps,
                 eta);
    lastPrint_ = seconds;
  }
}

void Progress::finish(int done, int rendered, double seconds) {
  if (quiet_) return;
  if (tty_) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "pbpr-batch: %d/%d frames done (%d rendered) in %.1f s\n", done, total_,
               rendered, seconds);
}

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = &onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stopRequested() {
  return gStopSignal.load() != 0;
}
int stopSignal() {
  return gStopSignal.load();
}

namespace {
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

cv::Mat contactSheet(const std::vector<std::string>& frames, int columns, int thumbWidth) {
  if (frames.empty()) throw Error("contact sheet: no frames");
  std::vector<cv::Mat> thumbs;
  int thumbHeight = 0;
  for (const std::string& f : frames) {
    const cv::Mat img = cv::imread(f, cv::IMREAD_COLOR);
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

void writeVideo(const std::vector<std::string>& frames, const std::string& path, double fps) {
  if (frames.empty()) throw Error(path + ": no frames for the video");
  const cv::Mat first = cv::imread(frames.front(), cv::IMREAD_COLOR);
  if (first.empty()) throw Error(frames.front() + ": cannot read this frame for the video");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const int fourcc = ext == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                   : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  const std::filesystem::path tmp =
      std::filesystem::path(path).parent_path() /
      ("." + std::filesystem::path(path).filename().string() + ".tmp-" +
       std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}()) +
       ext);  // unique among shards sharing the folder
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
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot move the finished video into place: " + ec.message());
}

}  // namespace pbpr::cli
