#pragma once
// A UTF-8 byte order mark at the start of a text file (or a text header):
// editors on Windows write one. Every reader of text accepts it (OBJ, PLY,
// PCD, PTX, XYZ and .conf headers and lines alike).

#include <cstddef>
#include <fstream>
#include <string>
#include <string_view>

namespace pbpr::io {

inline constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

/// Removes a leading UTF-8 byte order mark from `line` (a file's first
/// line); returns whether there was one.
inline bool stripUtf8Bom(std::string& line) {
  if (line.compare(0, kUtf8Bom.size(), kUtf8Bom) != 0) return false;
  line.erase(0, kUtf8Bom.size());
  return true;
}

/// Moves `begin` past a UTF-8 byte order mark at the start of the line
/// [begin, end) (a file's first line, read in place); returns whether there
/// was one.
inline bool skipUtf8Bom(const char*& begin, const char* end) {
  if (end - begin < static_cast<std::ptrdiff_t>(kUtf8Bom.size()) ||
      std::string_view(begin, kUtf8Bom.size()) != kUtf8Bom)
    return false;
  begin += kUtf8Bom.size();
  return true;
}

/// Whether the file at `path` starts with a UTF-8 byte order mark.
inline bool startsWithUtf8Bom(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[3] = {0, 0, 0};
  return in.read(head, 3) && std::string_view(head, 3) == kUtf8Bom;
}

}  // namespace pbpr::io
