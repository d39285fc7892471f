// OBJ files as point clouds: the vertices ('v x y z', any values after the
// third ignored: w, or a colour) and the normals ('vn x y z', paired with
// the vertices in order, as PCL's reader paired them). A small parser of
// our own, like the text reader's: PCL 1.13's OBJReader indexes each line's
// words without counting them, and a line of white space alone (the blank
// line of a CRLF file), or 'v 0 0', is undefined behaviour there (SIGSEGV
// and bad frees); 'v' and a tab is read but not counted, so written past
// its cloud. It also opens every mtllib file, which a point cloud does not
// need.
#include <pbpr/error.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

#include "io/raw_scan.h"
#include "io/text_token.h"
#include "io/utf8_bom.h"

namespace pbpr::io {
namespace {

// The next word of [p, end), advancing p past it.
std::string_view word(const char*& p, const char* end) {
  while (p < end && isBlank(*p)) ++p;
  const char* b = p;
  while (p < end && !isBlank(*p)) ++p;
  return {b, static_cast<std::size_t>(p - b)};
}

// Three numbers after a 'v' or 'vn'.
glm::dvec3 threeNumbers(const std::string& path, std::size_t lineNo, const char* what,
                        const char*& p, const char* end) {
  glm::dvec3 v(0.0);
  for (int k = 0; k < 3; ++k) {
    const std::string_view w = word(p, end);
    if (w.empty()) {
      throw Error(path + ":" + std::to_string(lineNo) + ": " + what +
                  " needs three numbers, the line has " + std::to_string(k));
    }
    const char* b = w.data() + (w[0] == '+' ? 1 : 0);  // from_chars takes no leading '+'
    const auto r = std::from_chars(b, w.data() + w.size(), v[k]);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size()) {
      throw Error(path + ":" + std::to_string(lineNo) + ": '" +
                  printableToken(w.data(), w.data() + w.size()) + "' is not a number");
    }
  }
  return v;
}

}  // namespace

RawScan readObj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  std::vector<glm::dvec3> vertices;
  std::vector<glm::vec3> normals;
  std::string line;
  std::size_t lineNo = 0;
  while (std::getline(in, line)) {
    if (++lineNo == 1) stripUtf8Bom(line);  // as every text reader (utf8_bom.h)
    const char* p = line.data();
    const char* end = p + line.size();
    const std::string_view key = word(p, end);
    if (key == "v") {
      vertices.push_back(threeNumbers(path, lineNo, "a vertex", p, end));
    } else if (key == "vn") {
      normals.emplace_back(threeNumbers(path, lineNo, "a normal", p, end));
    }
    // Comments, faces, texture coordinates, groups, materials: not points.
  }
  if (in.bad()) throw Error(path + ": read error");
  RawScan scan;
  scan.source = path;
  scan.xyz.reserve(vertices.size());
  if (!normals.empty()) scan.normals.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const glm::dvec3& v = vertices[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      ++scan.droppedNonFinite;
      continue;
    }
    scan.xyz.push_back(v);
    if (normals.empty()) continue;
    // The i-th normal to the i-th vertex; a vertex past the normals, or a
    // normal that is not finite, gets (0, 0, 0), as through PCL.
    const glm::vec3 n = i < normals.size() ? normals[i] : glm::vec3(0.0f);
    scan.normals.push_back(
        std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) ? n : glm::vec3(0.0f));
  }
  return scan;
}

}  // namespace pbpr::io
