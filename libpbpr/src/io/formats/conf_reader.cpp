// Stanford .conf alignment files: `bmesh FILE tx ty tz qx qy qz qw` lines,
// each scan read through the format table (ReadContext::readMember), placed
// by world = R(q)^T p + t and merged; `camera` lines are skipped, `mesh`
// lines skipped with a warning.
#include <pbpr/error.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/float_positions.h"
#include "io/format_table.h"
#include "io/read_context.h"
#include "io/utf8_bom.h"

namespace pbpr::io {
namespace fs = std::filesystem;
namespace {

// world = R(q)^T p + t, R(q) the rotation of the unit quaternion (x, y, z, w).
void applyConfTransform(RawScan& scan, const glm::dvec3& t, glm::dvec4 q) {
  const double len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  q /= len;
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  // Row-major R(q).
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  for (glm::dvec3& p : scan.xyz) {
    // R^T p: column i of R dotted with p.
    const glm::dvec3 rp(r[0][0] * p.x + r[1][0] * p.y + r[2][0] * p.z,
                        r[0][1] * p.x + r[1][1] * p.y + r[2][1] * p.z,
                        r[0][2] * p.x + r[1][2] * p.y + r[2][2] * p.z);
    p = rp + t;
  }
  // The file's normals turn with the scan (no translation).
  for (glm::vec3& n : scan.normals) {
    const glm::dvec3 m(n);
    n = glm::vec3(r[0][0] * m.x + r[1][0] * m.y + r[2][0] * m.z,
                  r[0][1] * m.x + r[1][1] * m.y + r[2][1] * m.z,
                  r[0][2] * m.x + r[1][2] * m.y + r[2][2] * m.z);
  }
  // So do the Gaussians' axes: world = R^T local, R^T the conjugate of q.
  const glm::dquat turn = glm::conjugate(glm::dquat(w, x, y, z));
  for (glm::quat& g : scan.splatRotations) g = glm::quat(glm::normalize(turn * glm::dquat(g)));
}

// The words of a .conf line: split at blanks, except that a word in double
// quotes ("my scan.ply") is one word, quotes removed (no escapes: a name
// cannot hold a '"').
std::vector<std::string> confWords(const std::string& line, const std::string& where) {
  std::vector<std::string> words;
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  for (std::size_t i = 0; i < line.size();) {
    if (blank(line[i])) {
      ++i;
      continue;
    }
    if (line[i] != '"') {
      const std::size_t start = i;
      while (i < line.size() && !blank(line[i])) ++i;
      words.push_back(line.substr(start, i - start));
      continue;
    }
    const std::size_t close = line.find('"', i + 1);
    if (close == std::string::npos)
      throw Error(where + ": a quoted name without its closing '\"': " + line.substr(i));
    if (close + 1 < line.size() && !blank(line[close + 1]))
      throw Error(where + ": a blank must follow the closing '\"' of " +
                  line.substr(i, close + 1 - i));
    words.push_back(line.substr(i + 1, close - i - 1));
    i = close + 1;
  }
  return words;
}

// Every point of every scan at one position leaves no surface: the error
// names the .conf and its scans' lines (the first three).
void refuseOnePosition(const std::string& path, const PointCloud& merged,
                       const std::vector<std::string>& placed) {
  if (merged.size() < 2) return;
  const Bounds b = merged.bounds();
  if (b.min != b.max) return;
  std::string scans;
  for (std::size_t k = 0; k < placed.size() && k < 3; ++k) scans += (k ? "; " : "") + placed[k];
  if (placed.size() > 3) scans += "; ...";
  throw Error(path + ": all " + std::to_string(merged.size()) + " points of its " +
              std::to_string(placed.size()) + (placed.size() == 1 ? " scan (" : " scans (") +
              scans + ") are at the same position: there is no surface to render");
}

}  // namespace

bool readConfIntoCloud(const std::string& path, ReadContext& context, PointCloud& merged,
                       std::size_t& dropped) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open for reading");
  const fs::path dir = fs::path(path).parent_path();
  merged = PointCloud{};
  dropped = 0;
  std::vector<std::string> placed;  // "FILE.conf:LINE: bmesh SCAN", one per scan
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineNo == 1) stripUtf8Bom(line);
    const std::string where = path + ":" + std::to_string(lineNo);
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> words = confWords(line, where);
    const std::string& key = words[0];
    if (key == "camera") continue;  // the scanner's viewpoint; not needed to place the points
    if (key == "mesh") {
      context.warn(where + ": skipped 'mesh " + (words.size() > 1 ? words[1] : "") +
                   "' (a scan that was never distributed)");
      continue;
    }
    if (key != "bmesh")
      throw Error(where + ": unknown entry '" + key + "' (expected camera, bmesh or mesh)");
    if (words.size() < 2)
      throw Error(where + ": bmesh needs a file name and 7 numbers (tx ty tz qx qy qz qw)");
    const std::string& file = words[1];
    if (words.size() < 9)
      throw Error(where + ": bmesh " + file + " needs 7 numbers (tx ty tz qx qy qz qw)");
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const std::string& tok = words[static_cast<std::size_t>(k) + 2];
      char* end = nullptr;
      v[k] = std::strtod(tok.c_str(), &end);
      if (tok.empty() || end != tok.c_str() + tok.size() || !std::isfinite(v[k]))
        throw Error(
            where + ": '" + tok + "' is not a number" +
            (k == 0 ? " (a file name with spaces goes in double quotes: \"my scan.ply\")" : ""));
    }
    if (words.size() > 9)
      throw Error(where + ": unexpected '" + words[9] + "' after the 7 numbers");
    const glm::dvec4 q(v[3], v[4], v[5], v[6]);
    if (std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) < 1e-12)
      throw Error(where + ": the quaternion is zero");
    if (lowerExtension(file) == ".conf")
      throw Error(where + ": bmesh " + file +
                  " is a .conf: a .conf names point files (.ply, .pcd, ...), not another .conf");
    const fs::path scanPath = fs::path(file).is_absolute() ? fs::path(file) : dir / file;
    std::error_code ec;
    if (!fs::exists(scanPath, ec))
      throw Error(where + ": scan file " + scanPath.string() + " does not exist");
    RawScan scan;
    try {
      scan = context.readMember(scanPath.string());
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    applyConfTransform(scan, glm::dvec3(v[0], v[1], v[2]), q);
    dropped += scan.droppedNonFinite;
    const std::size_t before = merged.size();
    try {
      // The scan's own checks, then its points where the merge put them.
      PointCloud one = toPointCloud(std::move(scan));
      one.validate();
      merged.append(one);
      checkPositions(merged, before, scanPath.string());
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    placed.push_back(where + ": bmesh " + file);
  }
  if (in.bad()) throw Error(path + ": read error");
  if (merged.scans.empty()) throw Error(path + ": no bmesh lines: the .conf names no scan");
  refuseOnePosition(path, merged, placed);
  merged.name = path;
  return true;
}

}  // namespace pbpr::io
