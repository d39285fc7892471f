// Plain-text point files: "x y z", "x y z intensity" or "x y z r g b" a line.
// A small hand parser (std::from_chars) rather than PCL's ASCIIReader, which
// needs the columns declared up front and reports bad lines without their
// number.
#include <pbpr/error.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "io/raw_scan.h"
#include "io/text_token.h"
#include "io/utf8_bom.h"

namespace pbpr::io {

RawScan readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open for reading");
  RawScan scan;
  scan.source = path;
  std::vector<glm::dvec3> rgb;
  bool colourAsUnitFloats = true;
  int columns = 0;
  std::string line;
  std::size_t lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (lineNo == 1) stripUtf8Bom(line);
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    double v[8];
    int n = 0;
    const char* p = line.data();
    const char* end = p + line.size();
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r' || *p == ';')) ++p;
      if (p >= end) break;
      if (n == 8)
        throw Error(path + ":" + std::to_string(lineNo) + ": more than 7 numbers on a line");
      const char* start = p;
      if (*p == '+') ++p;  // from_chars takes no leading '+'
      const auto r = std::from_chars(p, end, v[n]);
      if (r.ec != std::errc() || (r.ptr < end && *r.ptr != ' ' && *r.ptr != '\t' && *r.ptr != ',' &&
                                  *r.ptr != '\r' && *r.ptr != ';')) {
        const char* stop = start;
        while (stop < end && *stop != ' ' && *stop != '\t' && *stop != ',') ++stop;
        throw Error(path + ":" + std::to_string(lineNo) + ": '" + printableToken(start, stop) +
                    "' is not a number");
      }
      p = r.ptr;
      ++n;
    }
    if (n == 0) continue;
    if (n != 3 && n != 4 && n != 6) {
      throw Error(path + ":" + std::to_string(lineNo) +
                  ": expected 3 (x y z), 4 (x y z i) or 6 (x y z r g b) numbers, got " +
                  std::to_string(n));
    }
    if (columns == 0) columns = n;
    if (n != columns) {
      throw Error(path + ":" + std::to_string(lineNo) + ": " + std::to_string(n) +
                  " numbers, earlier lines had " + std::to_string(columns));
    }
    const glm::dvec3 xyz(v[0], v[1], v[2]);
    if (!std::isfinite(xyz.x) || !std::isfinite(xyz.y) || !std::isfinite(xyz.z)) {
      ++scan.droppedNonFinite;
      continue;
    }
    scan.xyz.push_back(xyz);
    if (n == 4) scan.intensities.push_back(static_cast<float>(v[3]));
    if (n == 6) {
      const glm::dvec3 c(v[3], v[4], v[5]);
      for (int k = 0; k < 3; ++k) {
        if (!(c[k] >= 0.0 && c[k] <= 255.0)) {
          throw Error(path + ":" + std::to_string(lineNo) + ": colour " + std::to_string(c[k]) +
                      " is outside 0..255");
        }
        if (c[k] > 1.0) colourAsUnitFloats = false;
      }
      rgb.push_back(c);
    }
  }
  if (in.bad()) throw Error(path + ": read error");
  const double scale = colourAsUnitFloats ? 255.0 : 1.0;
  scan.colors.reserve(rgb.size());
  for (const glm::dvec3& c : rgb) {
    scan.colors.emplace_back(static_cast<std::uint8_t>(std::lround(c.r * scale)),
                             static_cast<std::uint8_t>(std::lround(c.g * scale)),
                             static_cast<std::uint8_t>(std::lround(c.b * scale)));
  }
  return scan;
}

}  // namespace pbpr::io
