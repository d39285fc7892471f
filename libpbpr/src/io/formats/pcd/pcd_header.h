#pragma once
// A check of PCD headers and sizes that runs before PCL sees a file: PCL
// 1.13's loadPCDFile crashes (segmentation fault) on some malformed files,
// random bytes among them. Throws pbpr::Error naming the file and the
// problem; returns the header when PCL (or the fast binary reader) can be
// trusted with the file.

#include <cstdint>
#include <string>
#include <vector>

namespace pbpr::io {

struct PcdField {
  std::string name;
  std::uint32_t size = 4;    ///< bytes of one value: 1, 2, 4 or 8
  char type = 'F';           ///< F, I or U
  std::uint32_t count = 1;   ///< values per point
  std::uint64_t offset = 0;  ///< within a point, as PCL lays it out
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  std::uint64_t pointSize = 0;   ///< bytes of one point
  std::string data;              ///< ascii, binary or binary_compressed
  std::uint64_t dataOffset = 0;  ///< bytes before the body
  std::uint64_t fileSize = 0;

  /// The first field called `name`, or nullptr.
  const PcdField* find(const std::string& name) const;
};

/// The header, then the body against it: a binary body's size, that it is
/// not text, and that nothing but whitespace or zero padding follows it
/// (PCL's binary_compressed writer pads); an ascii body's lines
/// (checkPcdAsciiBody). Duplicate header lines and a VIEWPOINT that is not 7
/// numbers are errors; a leading UTF-8 byte order mark is skipped.
PcdHeader checkPcdFile(const std::string& path);

/// An ascii body (pcd_body.cpp): one line per point, each with a value per
/// field and count, F fields numbers (nan and inf included), I and U fields
/// whole numbers in their type's range, then nothing but blank lines: PCL
/// reads a token that is not a number as 0 and skips lines beyond POINTS.
/// `headerLines` numbers the lines as an editor does.
void checkPcdAsciiBody(const std::string& path, const PcdHeader& header, std::uint64_t headerLines);

}  // namespace pbpr::io
