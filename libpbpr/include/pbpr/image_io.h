#pragma once
// Writing images. Images leave the library as cv::Mat, top row first, in
// OpenCV's channel order (BGR/BGRA). The codecs are OpenCV's, loaded at the
// first image read or written (libpbpr_codecs.so, beside the library).

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace pbpr {

/// Writes `image` to `path` (format from the extension: .png, .tif/.tiff,
/// .jpg, ...). The bytes go to a temporary file in the same folder that is
/// renamed into place, so a reader never sees a half-written file. Throws
/// UsageError for an extension OpenCV cannot write and pbpr::Error naming the
/// file when it cannot be written.
void writeImage(const std::string& path, const cv::Mat& image);

/// Throws UsageError unless OpenCV can write the extension of `path`, and
/// pbpr::Error when the folder it names does not exist: the checks a program
/// makes before it spends time rendering.
void checkImageOutputPath(const std::string& path);

/// Reads an image file unchanged (any depth and channel count); throws
/// pbpr::Error naming the file when it cannot be read. A PNG or JPEG file
/// is checked whole first (a PNG's chunks and their CRCs up to IEND, a
/// JPEG's end marker), so that a truncated or damaged one is this one
/// error, without the codec's own lines on stderr.
cv::Mat readImage(const std::string& path);

/// The same, quietly: an empty image when the file is missing, incomplete
/// or unreadable. `flags` as cv::imread's.
cv::Mat tryReadImage(const std::string& path, int flags = cv::IMREAD_UNCHANGED);

/// Encodes the image files `frames` (all of one size) as a video at `path`
/// through OpenCV's VideoWriter: mp4v for .mp4, MJPG for .avi, `fps`
/// frames a second. Written under a temporary name and renamed into place;
/// throws pbpr::Error naming the frame or the file when a frame cannot be
/// read or no encoder opens.
void writeVideo(const std::vector<std::string>& frames, const std::string& path, double fps);

}  // namespace pbpr
