// The body of an ascii PCD file against its header (pcd_header.h). PCL's
// reader turns a token that is not a number into 0 (atof), ignores values
// beyond the fields' and lines beyond POINTS, and throws out_of_range on a
// short line: the file and the line are named here first.
#include <pbpr/error.h>

#include <charconv>
#include <cmath>

#include "io/formats/pcd/pcd_header.h"
#include "io/line_reader.h"
#include "io/text_token.h"

namespace pbpr::io {
namespace {

// Whether [b, e) is a value of field `f`.
bool isValueOf(const PcdField& f, const char* b, const char* e) {
  if (*b == '+') ++b;  // from_chars takes no leading '+'
  if (f.type == 'F') {
    double v = 0.0;
    const auto r = std::from_chars(b, e, v);
    // Under- or overflow is still a number (PCL makes it 0 or inf).
    return (r.ec == std::errc() || r.ec == std::errc::result_out_of_range) && r.ptr == e;
  }
  const int bits = 8 * static_cast<int>(f.size);
  if (f.type == 'U') {
    unsigned long long v = 0;
    const auto r = std::from_chars(b, e, v);
    return r.ec == std::errc() && r.ptr == e && (bits == 64 || v <= (1ull << bits) - 1);
  }
  long long v = 0;
  const auto r = std::from_chars(b, e, v);
  const long long top = bits == 64 ? 0 : (1ll << (bits - 1));
  return r.ec == std::errc() && r.ptr == e && (bits == 64 || (v >= -top && v < top));
}

const char* typeName(const PcdField& f) {
  if (f.type == 'F') return "a number";
  return f.type == 'U' ? "a non-negative whole number of its size" : "a whole number of its size";
}

}  // namespace

void checkPcdAsciiBody(const std::string& path, const PcdHeader& header,
                       std::uint64_t headerLines) {
  std::uint64_t values = 0;
  for (const PcdField& f : header.fields) values += f.count;
  LineReader lines(path, header.dataOffset, headerLines);
  const char* b = nullptr;
  const char* e = nullptr;
  std::uint64_t points = 0;
  while (lines.next(b, e)) {
    const auto fail = [&](const std::string& why) {
      throw Error(path + ":" + std::to_string(lines.lineNo()) + ": " + why);
    };
    const char* q = b;
    const auto token = [&](const char*& tb, const char*& te) {
      while (q < e && isBlank(*q)) ++q;
      if (q == e) return false;
      tb = q;
      while (q < e && !isBlank(*q)) ++q;
      te = q;
      return true;
    };
    const char* tb = nullptr;
    const char* te = nullptr;
    if (!token(tb, te)) continue;  // blank lines are not points
    if (points == header.points) {
      fail("more lines than the header's POINTS (" + std::to_string(header.points) + "): '" +
           printableToken(tb, e) + "'");
    }
    q = tb;
    std::uint64_t n = 0;
    for (const PcdField& f : header.fields) {
      for (std::uint32_t c = 0; c < f.count; ++c, ++n) {
        if (!token(tb, te)) {
          fail(std::to_string(n) + " values, the fields need " + std::to_string(values) +
               " (the line ends before field " + f.name + ")");
        }
        // PCL skips the values of "_" (padding) fields.
        if (f.name != "_" && !isValueOf(f, tb, te)) {
          fail("'" + printableToken(tb, te) + "' is not " + typeName(f) + " (field " + f.name +
               ", TYPE " + f.type + " SIZE " + std::to_string(f.size) + ")");
        }
      }
    }
    if (token(tb, te)) {
      fail("'" + printableToken(tb, te) + "' after the " + std::to_string(values) +
           " values the fields describe");
    }
    ++points;
  }
  if (points < header.points) {
    throw Error(path + ": not a valid PCD file: truncated: the header promises " +
                std::to_string(header.points) + " points, the file has " + std::to_string(points) +
                " lines of them");
  }
}

}  // namespace pbpr::io
