#pragma once
// The files a pbpr-batch sequence (turntable, path) writes besides its
// frames, and how: content hashes for the manifest, the manifest replaced
// atomically, the contact sheet, the video. Each is written under a temporary name and renamed into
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

/// Writes `bytes` to `path` through a temporary file beside it
/// (".NAME.tmp-PID-N") renamed into place. On any failure the temporary file
/// is removed, `path` is left as it was, and pbpr::Error names `path`, the
/// `what` ("manifest") and the reason ("No space left on device").
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes,
                         const std::string& what);

/// Writes `j` (indented) to `path` with writeFileAtomically.
void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& j);

/// Removes the temporary files that writes of `targets` (file names in
/// `dir`) left when a process died or a write failed: ".TARGET.tmp-*".
/// Only the caller's own targets, so that shards sharing the folder keep
/// theirs. Returns the files removed; throws pbpr::Error.
std::vector<std::filesystem::path> removeTemporaryFiles(const std::filesystem::path& dir,
                                                        const std::vector<std::string>& targets);

/// Thumbnails of `frames` (image files) in a grid, `columns` wide, each
/// `thumbWidth` pixels wide; throws pbpr::Error naming a frame it cannot read.
cv::Mat contactSheet(const std::vector<std::string>& frames, int columns, int thumbWidth);

}  // namespace pbpr::cli
