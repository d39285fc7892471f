#include "io/body_checks.h"

#include <pbpr/error.h>

#include <algorithm>
#include <vector>

#include "sys/block_file.h"

namespace pbpr::io {
namespace {

constexpr std::size_t kTextProbeBytes = 4096;

bool isNumberTextByte(char c) {
  return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E' ||
         c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

}  // namespace

bool bodyLooksLikeText(const std::string& path, std::uint64_t offset, std::uint64_t size) {
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(size, kTextProbeBytes));
  if (n == 0) return false;
  std::vector<char> bytes(n);
  sys::BlockFile file(path, offset);
  const std::size_t got = file.read(bytes.data(), n);
  bytes.resize(got);
  return !bytes.empty() && std::all_of(bytes.begin(), bytes.end(), isNumberTextByte) &&
         std::find(bytes.begin(), bytes.end(), '\n') != bytes.end();
}

void refuseTextBody(const std::string& path, const char* kind, std::uint64_t offset,
                    std::uint64_t size) {
  if (!bodyLooksLikeText(path, offset, size)) return;
  throw Error(path + ": not a valid " + kind +
              " file: the header says binary but the body is text (lines of numbers from byte " +
              std::to_string(offset) + "): make the header say ascii");
}

void refuseTrailingData(const std::string& path, const char* kind, std::uint64_t end,
                        std::uint64_t fileSize) {
  if (fileSize <= end) return;
  sys::BlockFile file(path, end);
  std::vector<char> buf(std::size_t(1) << 16);
  for (std::uint64_t at = end; at < fileSize;) {
    const std::size_t got = file.read(buf.data(), buf.size());
    if (got == 0) return;  // the file shrank: nothing more to refuse
    for (std::size_t i = 0; i < got; ++i) {
      if (!isTrailingPadding(buf[i])) {
        throw Error(path + ": not a valid " + kind + " file: " + std::to_string(fileSize - end) +
                    " bytes after the last element (the header's data ends at byte " +
                    std::to_string(end) + ", the file at byte " + std::to_string(fileSize) +
                    "; byte " + std::to_string(at + i) + " is neither whitespace nor zero)");
      }
    }
    at += got;
  }
}

}  // namespace pbpr::io
