#pragma once
// A token of a text file as an error message shows it: printable, short.

#include <cstdio>
#include <string>

namespace pbpr::io {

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

}  // namespace pbpr::io
