#pragma once
// Checks of a file's body that the PLY and PCD readers share:
// a text body under a header that says binary, and what follows the last
// element. Trailing whitespace (a newline an editor added) and zero bytes
// (PCL's own binary_compressed writer leaves a few thousand) are accepted;
// anything else after the data the header describes is an error.

#include <cstdint>
#include <string>

namespace pbpr::io {

/// Whether the body at `offset` (`size` bytes) reads as ASCII number
/// lines: every one of its first min(size, 4096) bytes is a digit, a sign,
/// '.', 'e', 'E', a space, a tab, '\r' or '\n', and at least one is '\n'.
/// Binary floats and integers almost never are (a float's exponent byte
/// for values near 1 is 0x3f or 0x40, zeros are 0x00).
bool bodyLooksLikeText(const std::string& path, std::uint64_t offset, std::uint64_t size);

/// Throws pbpr::Error "PATH: not a valid KIND file: the header says binary
/// but the body is text (...)" when bodyLooksLikeText.
void refuseTextBody(const std::string& path, const char* kind, std::uint64_t offset,
                    std::uint64_t size);

/// Throws pbpr::Error "PATH: not a valid KIND file: N bytes after the last
/// element (...)" when a byte from `end` to `fileSize` is neither
/// whitespace nor zero; reads up to the first such byte.
void refuseTrailingData(const std::string& path, const char* kind, std::uint64_t end,
                        std::uint64_t fileSize);

/// Whether `c` may follow the data: whitespace or a zero byte of padding.
inline bool isTrailingPadding(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || c == '\0';
}

}  // namespace pbpr::io
