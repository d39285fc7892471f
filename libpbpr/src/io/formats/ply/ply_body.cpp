// The body of a PLY file against its header (ply_header.h): what PCL's
// reader would take without a word. Its ASCII parser turns a token that is
// not a number into NaN (an integer into 0) and ignores lines after the
// last element; neither reader notices bytes after a binary body or a text
// body under a binary header. The fast readers check the parts
// they read themselves.
#include <pbpr/error.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "io/binary_values.h"
#include "io/body_checks.h"
#include "io/formats/ply/ply_header.h"
#include "io/line_reader.h"
#include "io/text_token.h"
#include "sys/block_file.h"

namespace pbpr::io {
namespace {

bool isFloatType(PlyType t) {
  return t == PlyType::Float32 || t == PlyType::Float64;
}

// The range of an integer type's values.
void integerRange(PlyType t, double& lo, double& hi) {
  const int bits = 8 * plyTypeSize(t);
  const bool isSigned = t == PlyType::Int8 || t == PlyType::Int16 || t == PlyType::Int32;
  lo = isSigned ? -std::ldexp(1.0, bits - 1) : 0.0;
  hi = isSigned ? std::ldexp(1.0, bits - 1) - 1.0 : std::ldexp(1.0, bits) - 1.0;
}

// "35947 vertex, 69451 face"
std::string elementCounts(const PlyHeader& h) {
  std::string s;
  for (const PlyElement& e : h.elements)
    s += (s.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
  return s;
}

// The ASCII body: each element a line of tokens, each token what its
// property's type reads.
class AsciiBodyCheck {
 public:
  AsciiBodyCheck(const std::string& path, const PlyHeader& h) : path_(path), h_(h) {}

  void run() {
    LineReader lines(path_, h_.dataOffset, static_cast<std::uint64_t>(h_.headerLines));
    std::uint64_t expected = 0, seen = 0;
    for (const PlyElement& e : h_.elements) expected += e.count;
    for (const PlyElement& e : h_.elements) {
      for (std::uint64_t i = 0; i < e.count; ++i) {
        if (!nextDataLine(lines)) {
          failPly(path_, "truncated: the header promises " + std::to_string(expected) +
                             " data lines (" + elementCounts(h_) + "), the file has " +
                             std::to_string(seen));
        }
        ++seen;
        element(e);
      }
    }
    if (nextDataLine(lines)) {
      const std::string what = h_.elements.size() == 1
                                   ? "the header's " + h_.elements[0].name + " count (" +
                                         std::to_string(h_.elements[0].count) + ")"
                                   : "the header's element counts (" + elementCounts(h_) + ")";
      failHere("more lines than " + what + ": '" + printableToken(b_, e_) + "'");
    }
  }

 private:
  [[noreturn]] void failHere(const std::string& why) const {
    throw Error(path_ + ":" + std::to_string(lineNo_) + ": " + why);
  }

  bool nextDataLine(LineReader& lines) {
    while (lines.next(b_, e_)) {
      lineNo_ = lines.lineNo();
      q_ = b_;
      skipBlanks();
      if (q_ != e_) return true;
    }
    return false;
  }

  void skipBlanks() {
    while (q_ < e_ && isBlank(*q_)) ++q_;
  }

  // The next token, or false at the end of the line.
  bool token(const char*& tb, const char*& te) {
    skipBlanks();
    if (q_ == e_) return false;
    tb = q_;
    while (q_ < e_ && !isBlank(*q_)) ++q_;
    te = q_;
    return true;
  }

  // An element of scalars only whose line has too few or too many values:
  // said as the fast reader says it.
  [[noreturn]] void wrongCount(const PlyElement& e) const {
    std::size_t n = 0;
    for (const char* q = b_; q < e_;) {
      while (q < e_ && isBlank(*q)) ++q;
      if (q == e_) break;
      ++n;
      while (q < e_ && !isBlank(*q)) ++q;
    }
    std::string names;
    for (const PlyProperty& p : e.properties) names += (names.empty() ? "" : " ") + p.name;
    failHere(std::to_string(n) + " values, the " + e.name + " element has " +
             std::to_string(e.properties.size()) + " properties (" + names + ")");
  }

  // One value of `type`; returns it (for list counts).
  double value(PlyType type, const PlyElement& e, const PlyProperty& p, const char* role) {
    const char* tb = nullptr;
    const char* te = nullptr;
    if (!token(tb, te)) {
      if (!e.hasList) wrongCount(e);
      failHere("the line ends before " + std::string(role) + "property " + p.name + " of element " +
               e.name + " (" + std::to_string(e.properties.size()) + " properties)");
    }
    const char* start = *tb == '+' ? tb + 1 : tb;  // from_chars takes no leading '+'
    double v = 0.0;
    if (isFloatType(type)) {
      const auto r = std::from_chars(start, te, v);
      const bool tiny = r.ec == std::errc::result_out_of_range;  // under- or overflow: a number
      if ((r.ec != std::errc() && !tiny) || r.ptr != te) {
        failHere("'" + printableToken(tb, te) + "' is not a number (property " + p.name +
                 " of element " + e.name + ")");
      }
      return v;
    }
    long long whole = 0;
    const auto r = std::from_chars(start, te, whole);
    double lo = 0.0, hi = 0.0;
    integerRange(type, lo, hi);
    if (r.ec != std::errc() || r.ptr != te || static_cast<double>(whole) < lo ||
        static_cast<double>(whole) > hi) {
      failHere("'" + printableToken(tb, te) + "' is not " + plyTypeName(type) +
               " (a whole number in " + std::to_string(static_cast<long long>(lo)) + ".." +
               std::to_string(static_cast<unsigned long long>(hi)) + ", " + role + "property " +
               p.name + " of element " + e.name + ")");
    }
    return static_cast<double>(whole);
  }

  void element(const PlyElement& e) {
    for (const PlyProperty& p : e.properties) {
      if (!p.isList) {
        value(p.type, e, p, "");
        continue;
      }
      const double n = value(p.countType, e, p, "the count of list ");
      if (n < 0.0) failHere("a list of " + std::to_string(static_cast<long long>(n)) + " items");
      for (double k = 0; k < n; ++k) value(p.type, e, p, "an item of list ");
    }
    const char* tb = nullptr;
    const char* te = nullptr;
    if (token(tb, te)) {
      if (!e.hasList) wrongCount(e);
      failHere("'" + printableToken(tb, te) + "' after the " + std::to_string(e.properties.size()) +
               " properties of element " + e.name);
    }
  }

  const std::string& path_;
  const PlyHeader& h_;
  const char* b_ = nullptr;  ///< the current line
  const char* e_ = nullptr;
  const char* q_ = nullptr;  ///< the next character of it
  std::uint64_t lineNo_ = 0;
};

// A binary body read front to back, for the elements with lists (whose
// size only their counts tell).
class BinaryCursor {
 public:
  BinaryCursor(const std::string& path, std::uint64_t offset)
      : file_(path, offset), buf_(std::size_t(1) << 20), at_(offset) {}

  // False when the file ends first.
  bool skip(std::uint64_t n) {
    while (n > 0) {
      if (pos_ == have_ && !refill()) return false;
      const std::uint64_t step = std::min<std::uint64_t>(n, have_ - pos_);
      pos_ += static_cast<std::size_t>(step);
      at_ += step;
      n -= step;
    }
    return true;
  }

  // Copies `n` (at most 8) bytes; false when the file ends first.
  bool take(char* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (pos_ == have_ && !refill()) return false;
      out[i] = buf_[pos_++];
      ++at_;
    }
    return true;
  }

  std::uint64_t position() const { return at_; }

 private:
  bool refill() {
    have_ = file_.read(buf_.data(), buf_.size());
    pos_ = 0;
    return have_ > 0;
  }

  sys::BlockFile file_;
  std::vector<char> buf_;
  std::size_t pos_ = 0;
  std::size_t have_ = 0;
  std::uint64_t at_ = 0;
};

// Walks the elements from the first one with a list; returns the byte the
// body ends at.
std::uint64_t walkListElements(const std::string& path, const PlyHeader& h,
                               std::uint64_t fixedBytes) {
  const bool swap = (h.format == PlyHeader::Format::BinaryBigEndian) != kHostBigEndian;
  BinaryCursor cursor(path, h.dataOffset + fixedBytes);
  bool walking = false;
  for (const PlyElement& e : h.elements) {
    walking = walking || e.hasList;
    if (!walking) continue;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        const auto cut = [&] {
          failPly(path, "truncated: the file ends at byte " + std::to_string(cursor.position()) +
                            ", in " + e.name + " " + std::to_string(i) + " of " +
                            std::to_string(e.count) + " (property " + p.name + ")");
        };
        if (!p.isList) {
          if (!cursor.skip(static_cast<std::uint64_t>(plyTypeSize(p.type)))) cut();
          continue;
        }
        char raw[8];
        if (!cursor.take(raw, static_cast<std::size_t>(plyTypeSize(p.countType)))) cut();
        const double n = swap ? loadAsDouble<true>(raw, plyValueType(p.countType))
                              : loadAsDouble<false>(raw, plyValueType(p.countType));
        if (!(n >= 0.0 && n <= 4294967295.0) || n != std::floor(n)) {
          failPly(path, e.name + " " + std::to_string(i) + ": list " + p.name + " has a count of " +
                            std::to_string(n));
        }
        if (!cursor.skip(static_cast<std::uint64_t>(n) *
                         static_cast<std::uint64_t>(plyTypeSize(p.type))))
          cut();
      }
    }
  }
  return cursor.position();
}

bool anyList(const PlyHeader& h) {
  for (const PlyElement& e : h.elements) {
    if (e.hasList) return true;
  }
  return false;
}

}  // namespace

void checkPlyBinaryLayout(const std::string& path, const PlyHeader& header) {
  // Compared with the file size first, so that a count no file could hold
  // reads as the truncation it is.
  const std::uint64_t need = plyFixedBytes(header);
  const std::uint64_t have =
      header.fileSize > header.dataOffset ? header.fileSize - header.dataOffset : 0;
  if (have < need) {
    failPly(path, "truncated: the header promises " +
                      (need == std::numeric_limits<std::uint64_t>::max() ? std::string("over 2^64")
                                                                         : std::to_string(need)) +
                      " bytes of " + header.elements.front().name + " data, the file has " +
                      std::to_string(have));
  }
  if (need > (std::uint64_t(1) << 40)) failPly(path, "the element counts are absurdly large");
  refuseTextBody(path, "PLY", header.dataOffset, have);
  if (!anyList(header)) refuseTrailingData(path, "PLY", header.dataOffset + need, header.fileSize);
}

void checkPlyBody(const std::string& path, const PlyHeader& header) {
  if (header.format == PlyHeader::Format::Ascii) {
    AsciiBodyCheck(path, header).run();
    return;
  }
  checkPlyBinaryLayout(path, header);
  if (anyList(header)) {
    const std::uint64_t end = walkListElements(path, header, plyFixedBytes(header));
    refuseTrailingData(path, "PLY", end, header.fileSize);
  }
}

}  // namespace pbpr::io
