#pragma once
// The lines of a text file read in blocks (BlockFile), handed out in place:
// no std::string per line, no iostream. For the big text formats (ASCII
// PLY, PTX), which come at tens of millions of lines.

#include <pbpr/error.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "sys/block_file.h"

namespace pbpr::io {

class LineReader {
 public:
  /// Reads `path` from byte `offset`; `lineNo` is the number of the line
  /// before the first one (the header's lines, for an editor's count).
  LineReader(const std::string& path, std::uint64_t offset, std::uint64_t lineNo = 0)
      : path_(path), file_(path, offset), buf_(sys::kReadBlockBytes), lineNo_(lineNo) {}

  /// The next line as [begin, end), without its '\n' (a '\r' before it is
  /// left to the caller); false at the end of the file. A last line without
  /// a newline is a line. Throws pbpr::Error on a line longer than a block.
  bool next(const char*& begin, const char*& end) {
    for (;;) {
      const char* p = buf_.data() + pos_;
      const char* stop = buf_.data() + have_;
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', have_ - pos_));
      if (nl != nullptr || (eof_ && p < stop)) {
        begin = p;
        end = nl != nullptr ? nl : stop;
        pos_ = static_cast<std::size_t>((nl != nullptr ? nl + 1 : stop) - buf_.data());
        ++lineNo_;
        return true;
      }
      if (eof_) return false;
      refill();
    }
  }

  /// The number of the line next() gave last.
  std::uint64_t lineNo() const { return lineNo_; }
  /// Bytes of the file consumed, counted from its start.
  std::uint64_t position() const { return file_.position() - (have_ - pos_); }
  /// Counts the blocks read, so that callers can report progress per block.
  std::uint64_t blocks() const { return blocks_; }

 private:
  void refill() {
    const std::size_t keep = have_ - pos_;
    std::memmove(buf_.data(), buf_.data() + pos_, keep);
    if (keep == buf_.size()) {
      throw Error(path_ + ":" + std::to_string(lineNo_ + 1) + ": a line longer than " +
                  std::to_string(buf_.size() >> 20) + " MB");
    }
    const std::size_t got = file_.read(buf_.data() + keep, buf_.size() - keep);
    eof_ = got == 0;
    have_ = keep + got;
    pos_ = 0;
    ++blocks_;
  }

  std::string path_;
  sys::BlockFile file_;
  sys::BlockBuffer buf_;
  std::size_t pos_ = 0;   ///< the first byte of buf_ not handed out
  std::size_t have_ = 0;  ///< bytes in buf_
  bool eof_ = false;
  std::uint64_t lineNo_ = 0;
  std::uint64_t blocks_ = 0;
};

}  // namespace pbpr::io
