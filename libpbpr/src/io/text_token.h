#pragma once
// A token of a text file as an error message shows it (printable, short),
// and a number read from one.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

namespace pbpr::io {

/// Blank inside a line: every white space but '\n' (space, tab, CR, VT, FF).
inline bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Space, tab or CR: what separates the tokens of a PLY or PTX line.
inline bool isSpaceTabOrReturn(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

inline std::string printableToken(const char* begin, const char* end) {
  std::string out;
  for (const char* p = begin; p < end && out.size() < 24; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (end - begin > 24) out += "...";
  return out;
}

/// std::from_chars for a double, except that a number too small for a
/// double (1e-400) is what strtod rounds it to: 0 with its sign, instead of
/// result_out_of_range. A number too large for one (1e400) stays
/// result_out_of_range, `v` unchanged.
inline std::from_chars_result doubleFromChars(const char* begin, const char* end, double& v) {
  std::from_chars_result r = std::from_chars(begin, end, v);
  if (r.ec != std::errc::result_out_of_range) return r;
  long double wide = 0.0L;  // x87's exponent reaches 1e-4951
  if (std::from_chars(begin, end, wide).ec == std::errc() &&
      std::isfinite(static_cast<double>(wide))) {
    v = static_cast<double>(wide);
    r.ec = std::errc();
    return r;
  }
  // Beyond even that: an underflow has a negative exponent.
  for (const char* p = begin; p + 1 < r.ptr; ++p) {
    if ((*p == 'e' || *p == 'E') && p[1] == '-') {
      v = *begin == '-' ? -0.0 : 0.0;
      r.ec = std::errc();
      return r;
    }
  }
  return r;
}

}  // namespace pbpr::io
