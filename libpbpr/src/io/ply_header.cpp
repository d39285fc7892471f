#include "io/ply_header.h"

#include <pbpr/error.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace pbpr::io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw Error(path + ": not a valid PLY file: " + why);
}

// Bytes of a scalar PLY type; 0 when unknown.
int scalarSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t fixedSize = 0;  ///< bytes per element when it has no list property
  bool hasList = false;
};

}  // namespace

void checkPlyFile(const std::string& path) {
  std::error_code ec;
  const std::uint64_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");

  std::string line;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r"))
    fail(path, "it does not start with 'ply'");
  std::string format;
  std::vector<Element> elements;
  int lineNo = 1;
  for (;;) {
    if (!std::getline(in, line)) fail(path, "the header has no end_header line");
    ++lineNo;
    if (line.size() > 4096 || lineNo > 10000) fail(path, "the header has no end_header line");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") continue;
    const std::string where = "header line " + std::to_string(lineNo);
    if (key == "format") {
      std::string version;
      words >> format >> version;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        fail(path, where + ": unknown format '" + format + "'");
      }
    } else if (key == "element") {
      Element e;
      std::string count;
      if (!(words >> e.name >> count) || count.empty() || count.size() > 12 ||
          count.find_first_not_of("0123456789") != std::string::npos) {
        fail(path, where + ": 'element' needs a name and a non-negative count");
      }
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail(path, where + ": a property before any element");
      std::string type;
      words >> type;
      Element& e = elements.back();
      if (type == "list") {
        std::string countType, itemType;
        words >> countType >> itemType;
        if (scalarSize(countType) == 0 || scalarSize(itemType) == 0) {
          fail(path, where + ": list of unknown types '" + countType + " " + itemType + "'");
        }
        e.hasList = true;
      } else {
        const int size = scalarSize(type);
        if (size == 0) fail(path, where + ": unknown property type '" + type + "'");
        e.fixedSize += static_cast<std::uint64_t>(size);
      }
    }
    // Other lines (PCL accepts stray ones, e.g. Stanford's own) are passed on.
  }
  if (format.empty()) fail(path, "no format line");
  if (elements.empty() || elements.front().name != "vertex") {
    bool any = false;
    for (const Element& e : elements) any = any || e.name == "vertex";
    if (!any) fail(path, "no 'element vertex'");
  }

  const std::uint64_t headerEnd = static_cast<std::uint64_t>(in.tellg());
  if (format == "ascii") {
    // Every element is one line; count the non-empty lines the data holds.
    std::uint64_t expected = 0;
    for (const Element& e : elements) expected += e.count;
    std::uint64_t lines = 0;
    while (std::getline(in, line) && lines < expected) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
    }
    if (lines < expected) {
      fail(path, "truncated: the header promises " + std::to_string(expected) + " data lines (" +
                     std::to_string(elements.front().count) + " " + elements.front().name +
                     "...), the file has " + std::to_string(lines));
    }
    return;
  }
  // Binary: the fixed-size elements before the first list element must fit.
  std::uint64_t need = 0;
  for (const Element& e : elements) {
    if (e.hasList) break;
    if (e.fixedSize > 0 && e.count > (std::uint64_t(1) << 40) / e.fixedSize)
      fail(path, "the element counts are absurdly large");
    need += e.count * e.fixedSize;
  }
  const std::uint64_t have = fileSize > headerEnd ? fileSize - headerEnd : 0;
  if (have < need) {
    fail(path, "truncated: the header promises " + std::to_string(need) + " bytes of " +
                   elements.front().name + " data, the file has " + std::to_string(have));
  }
}

}  // namespace pbpr::io
