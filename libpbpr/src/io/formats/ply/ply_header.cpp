#include "io/formats/ply/ply_header.h"

#include <pbpr/error.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "io/utf8_bom.h"

namespace pbpr::io {

void failPly(const std::string& path, const std::string& why) {
  throw Error(path + ": not a valid PLY file: " + why);
}

namespace {

// The scalar type a PLY header names; false when unknown.
bool parseType(const std::string& t, PlyType& out) {
  if (t == "char" || t == "int8") {
    out = PlyType::Int8;
  } else if (t == "uchar" || t == "uint8") {
    out = PlyType::UInt8;
  } else if (t == "short" || t == "int16") {
    out = PlyType::Int16;
  } else if (t == "ushort" || t == "uint16") {
    out = PlyType::UInt16;
  } else if (t == "int" || t == "int32") {
    out = PlyType::Int32;
  } else if (t == "uint" || t == "uint32") {
    out = PlyType::UInt32;
  } else if (t == "float" || t == "float32") {
    out = PlyType::Float32;
  } else if (t == "double" || t == "float64") {
    out = PlyType::Float64;
  } else {
    return false;
  }
  return true;
}

}  // namespace

ValueType plyValueType(PlyType t) {
  switch (t) {
    case PlyType::Int8: return ValueType::Int8;
    case PlyType::UInt8: return ValueType::UInt8;
    case PlyType::Int16: return ValueType::Int16;
    case PlyType::UInt16: return ValueType::UInt16;
    case PlyType::Int32: return ValueType::Int32;
    case PlyType::UInt32: return ValueType::UInt32;
    case PlyType::Float32: return ValueType::Float32;
    case PlyType::Float64: return ValueType::Float64;
  }
  return ValueType::Float64;  // not reached: the switch names every PlyType
}

int plyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

const char* plyTypeName(PlyType t) {
  switch (t) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "?";
}

const PlyProperty* PlyElement::find(const std::string& propertyName) const {
  for (const PlyProperty& p : properties) {
    if (p.name == propertyName) return &p;
  }
  return nullptr;
}

namespace {

// obj_info num_cols N / num_rows N: the size of a range grid. PCL sizes the
// cloud by the grid when the vertex element begins: a size given after it
// makes it write past the cloud (an assertion, SIGABRT).
void parseObjInfo(const std::string& path, std::istringstream& words, int lineNo, PlyHeader& h) {
  std::string what;
  words >> what;
  if (what != "num_cols" && what != "num_rows") return;
  if (!h.elements.empty())
    failPly(path, "header line " + std::to_string(lineNo) + ": obj_info " + what +
                      " after 'element " + h.elements.front().name +
                      "': a grid's size must come before the elements");
  h.gridDimensions = true;
  std::string value;
  words >> value;
  if (value.empty() || value.size() > 9 ||
      value.find_first_not_of("0123456789") != std::string::npos || std::stoull(value) == 0)
    failPly(path, "header line " + std::to_string(lineNo) + ": obj_info " + what +
                      " needs a positive whole number, not '" + value + "'");
  (what == "num_cols" ? h.gridCols : h.gridRows) = std::stoull(value);
}

void parseFormat(const std::string& path, const std::string& where, const std::string& format,
                 PlyHeader& h) {
  if (format == "ascii") {
    h.format = PlyHeader::Format::Ascii;
  } else if (format == "binary_little_endian") {
    h.format = PlyHeader::Format::BinaryLittleEndian;
  } else if (format == "binary_big_endian") {
    h.format = PlyHeader::Format::BinaryBigEndian;
  } else {
    failPly(path, where + ": unknown format '" + format + "'");
  }
}

void parseElement(const std::string& path, const std::string& where, std::istringstream& words,
                  PlyHeader& h) {
  PlyElement e;
  std::string count;
  if (!(words >> e.name >> count) || count.empty() || count.size() > 12 ||
      count.find_first_not_of("0123456789") != std::string::npos) {
    failPly(path, where + ": 'element' needs a name and a non-negative count");
  }
  e.count = std::stoull(count);
  h.elements.push_back(e);
}

void parseProperty(const std::string& path, const std::string& where, std::istringstream& words,
                   PlyHeader& h) {
  if (h.elements.empty()) failPly(path, where + ": a property before any element");
  std::string type;
  words >> type;
  PlyElement& e = h.elements.back();
  PlyProperty p;
  if (type == "list") {
    std::string countType, itemType;
    words >> countType >> itemType;
    if (!parseType(countType, p.countType) || !parseType(itemType, p.type))
      failPly(path, where + ": list of unknown types '" + countType + " " + itemType + "'");
    p.isList = true;
    e.hasList = true;
  } else {
    if (!parseType(type, p.type)) failPly(path, where + ": unknown property type '" + type + "'");
    e.fixedSize += static_cast<std::uint64_t>(plyTypeSize(p.type));
  }
  words >> p.name;
  e.properties.push_back(p);
}

// A range grid's cells, one per obj_info column x row: PCL reads them as
// an organized cloud, and a count that disagrees (0, say) gives points
// that are not in the file.
void checkGrid(const std::string& path, const PlyHeader& h) {
  if (h.gridCols == 0 || h.gridRows == 0)
    failPly(path, "obj_info gives num_cols or num_rows but not both");
  const std::uint64_t cells = h.gridCols * h.gridRows;
  const std::string grid = "a grid of " + std::to_string(h.gridCols) + " x " +
                           std::to_string(h.gridRows) + " = " + std::to_string(cells);
  bool rangeGrid = false;
  std::uint64_t vertices = 0;
  for (const PlyElement& e : h.elements) {
    if (e.name == "vertex") vertices = e.count;
    if (e.name == "range_grid") {
      rangeGrid = true;
      if (e.count != cells)
        failPly(path, "element range_grid has " + std::to_string(e.count) +
                          " cells, but obj_info gives " + grid);
    }
  }
  // PCL sizes the cloud by the grid: more vertices than cells are written
  // past it (an assertion, SIGABRT), fewer without a range_grid to place
  // them leave cells at the origin as points.
  if (vertices > cells || (!rangeGrid && vertices != cells))
    failPly(path, std::to_string(vertices) + " vertices, but obj_info gives " + grid +
                      (rangeGrid ? "" : " and there is no range_grid element to place them"));
}

}  // namespace

PlyHeader readPlyHeader(const std::string& path) {
  std::error_code ec;
  PlyHeader h;
  h.fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");

  std::string line;
  if (std::getline(in, line)) stripUtf8Bom(line);
  if (!in || (line != "ply" && line != "ply\r")) failPly(path, "it does not start with 'ply'");
  std::string format;
  int lineNo = 1;
  for (;;) {
    if (!std::getline(in, line)) failPly(path, "the header has no end_header line");
    ++lineNo;
    if (line.size() > 4096 || lineNo > 10000) failPly(path, "the header has no end_header line");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    if (key == "end_header") break;
    const std::string where = "header line " + std::to_string(lineNo);
    if (key == "obj_info") {
      parseObjInfo(path, words, lineNo, h);
    } else if (key == "format") {
      words >> format;
      parseFormat(path, where, format, h);
    } else if (key == "element") {
      parseElement(path, where, words, h);
    } else if (key == "property") {
      parseProperty(path, where, words, h);
    }
    // Comments and other lines (PCL accepts stray ones, e.g. Stanford's
    // own) are passed on.
  }
  if (format.empty()) failPly(path, "no format line");
  bool anyVertex = false;
  for (const PlyElement& e : h.elements) anyVertex = anyVertex || e.name == "vertex";
  if (!anyVertex) failPly(path, "no 'element vertex'");
  if (h.gridDimensions) checkGrid(path, h);
  h.dataOffset = static_cast<std::uint64_t>(in.tellg());
  h.headerLines = lineNo;
  return h;
}

std::uint64_t plyFixedBytes(const PlyHeader& header) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t need = 0;
  for (const PlyElement& e : header.elements) {
    if (e.hasList) break;
    if (e.fixedSize > 0 && e.count > (kMax - need) / e.fixedSize) return kMax;
    need += e.count * e.fixedSize;
  }
  return need;
}

PlyHeader checkPlyFile(const std::string& path) {
  PlyHeader h = readPlyHeader(path);
  checkPlyBody(path, h);
  return h;
}

}  // namespace pbpr::io
