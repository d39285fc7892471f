#pragma once
// The files pbpr-batch turntable writes besides its frames, and how: content
// hashes for the manifest, the manifest replaced atomically, the contact
// sheet, the video. Each is written under a temporary name and renamed into
// place, so that shards sharing a folder never see half a file.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pbpr::cli {

/// FNV-1a 64 of a file's bytes, as 16 hex digits (a content hash for the
/// manifest); throws pbpr::Error naming the file.
std::string fileHash(const std::string& path);
std::string textHash(const std::string& text);

/// Writes `j` (indented) to `path` through a temporary file; throws
/// pbpr::Error.
void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& j);

/// Thumbnails of `frames` (image files) in a grid, `columns` wide, each
/// `thumbWidth` pixels wide; throws pbpr::Error naming a frame it cannot read.
cv::Mat contactSheet(const std::vector<std::string>& frames, int columns, int thumbWidth);

/// The frames as a video through OpenCV's VideoWriter (mp4v for .mp4,
/// MJPG for .avi); throws pbpr::Error when no encoder opens.
void writeVideo(const std::vector<std::string>& frames, const std::string& path, double fps);

}  // namespace pbpr::cli
