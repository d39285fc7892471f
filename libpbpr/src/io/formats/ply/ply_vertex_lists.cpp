// PCL's PLY reader makes room for a list property of the vertex element
// from the first vertex's list alone and writes every vertex's items into
// that room: a longer list later writes past its cloud (an assertion,
// SIGABRT), a shorter one shifts the properties after it. Before PCL reads such a file, every
// vertex's list must be as long as the first one's.
#include <pbpr/error.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/binary_values.h"
#include "io/formats/ply/ply_header.h"

namespace pbpr::io {
namespace {

bool isInteger(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64;
}

// The lengths of one vertex's lists, compared with the first vertex's.
class ListLengths {
 public:
  ListLengths(const std::string& path, const PlyElement& vertex) : path_(path), vertex_(vertex) {}

  void add(std::size_t property, std::uint64_t length, std::uint64_t index) {
    if (first_.size() <= property) first_.resize(property + 1);
    if (index == 0) {
      first_[property] = length;
    } else if (first_[property] != length) {
      failPly(path_, "vertex " + std::to_string(index) + "'s list '" +
                         vertex_.properties[property].name + "' has " + std::to_string(length) +
                         " items, the first vertex's " + std::to_string(*first_[property]) +
                         "; PCL's PLY reader, which reads this file, needs one length for all");
    }
  }

 private:
  const std::string& path_;
  const PlyElement& vertex_;
  std::vector<std::optional<std::uint64_t>> first_;
};

void checkAscii(const std::string& path, const PlyHeader& header, std::size_t vertexIndex) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  in.seekg(static_cast<std::streamoff>(header.dataOffset));
  std::uint64_t skip = 0;  // the lines of the elements before the vertices
  for (std::size_t e = 0; e < vertexIndex; ++e) skip += header.elements[e].count;
  const PlyElement& vertex = header.elements[vertexIndex];
  ListLengths lengths(path, vertex);
  std::string line;
  for (std::uint64_t record = 0; record < skip + vertex.count && std::getline(in, line);) {
    const char* p = line.data();
    const char* end = p + line.size();
    const auto token = [&]() -> std::string_view {
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      const char* b = p;
      while (p < end && *p != ' ' && *p != '\t' && *p != '\r') ++p;
      return {b, static_cast<std::size_t>(p - b)};
    };
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (record++ < skip) continue;
    const std::uint64_t index = record - skip - 1;
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
      const PlyProperty& prop = vertex.properties[i];
      const std::string_view t = token();
      if (!prop.isList) continue;
      std::uint64_t n = 0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), n);
      if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() ||
          n >= (std::uint64_t(1) << (8 * plyTypeSize(prop.countType))))
        failPly(path, "vertex " + std::to_string(index) + ": '" + std::string(t) +
                          "' is not a length of list '" + prop.name + "'");
      lengths.add(i, n, index);
      for (std::uint64_t k = 0; k < n; ++k) token();
    }
  }
}

// A list's count from the file, in the file's byte order (any integer type).
std::int64_t readCount(std::ifstream& in, PlyType t, bool swap) {
  char b[4] = {};
  const int size = plyTypeSize(t);
  in.read(b, size);
  if (swap) std::reverse(b, b + size);
  const auto as = [&b](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<std::int64_t>(v);
  };
  switch (t) {
    case PlyType::Int8: return as(std::int8_t{});
    case PlyType::UInt8: return as(std::uint8_t{});
    case PlyType::Int16: return as(std::int16_t{});
    case PlyType::UInt16: return as(std::uint16_t{});
    case PlyType::Int32: return as(std::int32_t{});
    default: return as(std::uint32_t{});
  }
}

void checkBinary(const std::string& path, const PlyHeader& header, std::size_t vertexIndex) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  const bool swap = (header.format == PlyHeader::Format::BinaryBigEndian) != kHostBigEndian;
  std::uint64_t at = header.dataOffset;
  const auto truncated = [&] {
    failPly(path, "truncated: the file ends inside its " + header.elements[vertexIndex].name +
                      " data (list lengths)");
  };
  for (std::size_t e = 0; e <= vertexIndex; ++e) {
    const PlyElement& element = header.elements[e];
    if (!element.hasList && e < vertexIndex) {
      if (element.count > (header.fileSize - std::min(at, header.fileSize)) /
                              std::max<std::uint64_t>(1, element.fixedSize))
        truncated();
      at += element.count * element.fixedSize;
      continue;
    }
    ListLengths lengths(path, element);
    for (std::uint64_t r = 0; r < element.count; ++r) {
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const PlyProperty& prop = element.properties[i];
        if (!prop.isList) {
          at += static_cast<std::uint64_t>(plyTypeSize(prop.type));
          continue;
        }
        if (at >= header.fileSize) truncated();
        in.seekg(static_cast<std::streamoff>(at));
        const std::int64_t count = readCount(in, prop.countType, swap);
        if (!in) truncated();
        if (count < 0)
          failPly(path, element.name + " " + std::to_string(r) + ": list '" + prop.name +
                            "' has a negative length");
        const auto n = static_cast<std::uint64_t>(count);
        at += static_cast<std::uint64_t>(plyTypeSize(prop.countType));
        if (e == vertexIndex) lengths.add(i, n, r);
        at += n * static_cast<std::uint64_t>(plyTypeSize(prop.type));
      }
      if (at > header.fileSize) truncated();
    }
  }
}

}  // namespace

void checkPlyVertexLists(const std::string& path, const PlyHeader& header) {
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& vertex = header.elements[e];
    if (vertex.name != "vertex") continue;
    if (!vertex.hasList) return;
    for (const PlyProperty& p : vertex.properties) {
      if (p.isList && !isInteger(p.countType))
        failPly(path, "list '" + p.name + "' has a count of type " + plyTypeName(p.countType) +
                          "; a list's count is an integer type");
    }
    if (header.format == PlyHeader::Format::Ascii) {
      checkAscii(path, header, e);
    } else {
      checkBinary(path, header, e);
    }
    return;
  }
}

}  // namespace pbpr::io
