#include "io/formats/obj/obj_check.h"

#include <pbpr/error.h>

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pbpr::io {
namespace {

namespace fs = std::filesystem;

// An MTL file as large as this is no material library.
constexpr std::uintmax_t kMaxMtlBytes = std::uintmax_t(16) << 20;

// A line as PCL's readers see it: trimmed of white space (std::isspace),
// then split on spaces, tabs and carriage returns.
std::string trimmed(const std::string& line) {
  std::size_t b = 0, e = line.size();
  while (b < e && std::isspace(static_cast<unsigned char>(line[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(line[e - 1]))) --e;
  return line.substr(b, e - b);
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    std::size_t j = line.find_first_of("\t\r ", i);
    if (j == std::string::npos) j = line.size();
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j + 1;
  }
  if (out.empty()) out.emplace_back();
  return out;
}

[[noreturn]] void fail(const std::string& path, int lineNo, const std::string& why) {
  throw Error(path + ":" + std::to_string(lineNo) + ": " + why);
}

void checkMtlFile(const std::string& objPath, int objLine, const fs::path& mtl) {
  std::error_code ec;
  if (!fs::exists(mtl, ec)) return;  // PCL warns and goes on
  const std::string where = "mtllib " + mtl.string();
  if (!fs::is_regular_file(mtl, ec)) fail(objPath, objLine, where + " is not a regular file");
  if (fs::file_size(mtl, ec) > kMaxMtlBytes)
    fail(objPath, objLine, where + " is over 16 MiB: not a material library");
  std::ifstream in(mtl, std::ios::binary);
  std::string line;
  int lineNo = 0;
  bool material = false;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    const std::vector<std::string> w = words(trimmed(line));
    const std::string& key = w[0];
    const bool needsMaterial = key == "Ka" || key == "Kd" || key == "Ks" || key == "illum" ||
                               key == "d" || key == "Tr" || key == "Ns" || key == "map_Kd";
    if (key == "newmtl" || (needsMaterial && key != "map_Kd")) {
      if (w.size() < 2)
        fail(objPath, objLine,
             where + ":" + std::to_string(lineNo) + ": '" + key + "' needs a value");
    }
    if (needsMaterial && !material)
      fail(objPath, objLine,
           where + ":" + std::to_string(lineNo) + ": '" + key + "' before any newmtl");
    if (key == "newmtl") material = true;
  }
}

}  // namespace

void checkObjFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  std::string raw;
  int lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    if (raw.empty()) continue;
    if (raw.find_first_not_of("\t\r ") == std::string::npos)
      fail(path, lineNo, "a line of white space alone: PCL's OBJ reader misreads it; remove it");
    const std::string line = trimmed(raw);
    const std::vector<std::string> w = words(line);
    if (w[0] == "v") {
      // PCL counts the vertices as the lines that start with "v ", then
      // reads every line whose first word is "v".
      if (line.size() < 2 || line[1] != ' ')
        fail(path, lineNo,
             "'v' and a tab: PCL's OBJ reader writes such a vertex past its cloud; separate 'v' "
             "from the numbers with a space");
      if (w.size() < 4)
        fail(path, lineNo,
             "a vertex needs three numbers, the line has " + std::to_string(w.size() - 1));
    } else if (w[0] == "vn" && w.size() < 4) {
      fail(path, lineNo,
           "a normal needs three numbers, the line has " + std::to_string(w.size() - 1));
    } else if (line.compare(0, 6, "mtllib") == 0) {
      if (w.size() < 2) fail(path, lineNo, "mtllib names no file");
      checkMtlFile(path, lineNo, fs::path(path).parent_path() / w[1]);
    }
  }
  if (in.bad()) throw Error(path + ": read error");
}

}  // namespace pbpr::io
