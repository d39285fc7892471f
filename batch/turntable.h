#pragma once
// Helpers of `pbpr-batch turntable`: shards and frame ranges, progress on
// stderr, stop signals, content hashes, contact sheets and video.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pbpr::cli {

/// Shard I of N: renders the frames f with f mod N = I.
struct Shard {
  int index = 0;
  int count = 1;
};

/// "I/N" or "auto/N" (I from SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX);
/// throws UsageError.
Shard parseShard(const std::string& text);

/// "A:B", frames A (inclusive) to B (exclusive), clamped to [0, frames);
/// throws UsageError.
std::pair<int, int> parseFrameRange(const std::string& text, int frames);

/// Progress on stderr: a live bar on a terminal, plain periodic lines
/// otherwise, nothing when quiet.
class Progress {
 public:
  Progress(int total, bool quiet);
  void update(int done, int rendered, double seconds);
  void finish(int done, int rendered, double seconds);

 private:
  int total_;
  bool quiet_;
  bool tty_;
  double lastPrint_ = -1.0;
};

/// SIGINT and SIGTERM set a flag instead of killing the process, so that a
/// frame is never left half-written; the loop checks it between frames.
void installStopHandlers();
bool stopRequested();
int stopSignal();

/// FNV-1a 64 of a file's bytes, as 16 hex digits (a content hash for the
/// manifest); throws pbpr::Error naming the file.
std::string fileHash(const std::string& path);
std::string textHash(const std::string& text);

/// Thumbnails of `frames` (image files) in a grid, `columns` wide, each
/// `thumbWidth` pixels wide; throws pbpr::Error naming a frame it cannot read.
cv::Mat contactSheet(const std::vector<std::string>& frames, int columns, int thumbWidth);

/// The frames as a video through OpenCV's VideoWriter (mp4v for .mp4,
/// MJPG for .avi); throws pbpr::Error when no encoder opens.
void writeVideo(const std::vector<std::string>& frames, const std::string& path, double fps);

}  // namespace pbpr::cli
