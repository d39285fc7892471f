#pragma once
// PLY headers, parsed once for two users: the check that runs before PCL's
// reader (PCL reports a broken PLY file only as "failed" and prints the
// reason to the console, so the cases a user meets, truncation, a count the
// data does not hold, an unknown property type, are found here and named),
// and the fast readers, which need the elements and their properties.
// Throws pbpr::Error naming the file.

#include <cstdint>
#include <string>
#include <vector>

#include "io/binary_values.h"

namespace pbpr::io {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// Bytes of one value of `t`.
int plyTypeSize(PlyType t);
/// The type tag binary_values.h loads it with.
ValueType plyValueType(PlyType t);
/// The header's spelling of `t` (uchar, float, ...).
const char* plyTypeName(PlyType t);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< the scalar type, or a list's item type
  bool isList = false;
  PlyType countType = PlyType::UInt8;  ///< a list's count type
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::uint64_t fixedSize = 0;  ///< bytes per element of the scalar properties
  bool hasList = false;

  /// The first property called `name`, or nullptr.
  const PlyProperty* find(const std::string& name) const;
};

struct PlyHeader {
  enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };
  Format format = Format::Ascii;
  std::vector<PlyElement> elements;
  std::uint64_t dataOffset = 0;  ///< bytes before the body (the header with end_header's newline)
  std::uint64_t fileSize = 0;
  int headerLines = 0;  ///< lines up to and including end_header
  /// An `obj_info num_cols` or `num_rows` line: PCL then reads the file as
  /// an organized cloud of those dimensions.
  bool gridDimensions = false;
  std::uint64_t gridCols = 0;  ///< obj_info num_cols (0: none given)
  std::uint64_t gridRows = 0;  ///< obj_info num_rows (0: none given)
};

/// Throws pbpr::Error "PATH: not a valid PLY file: WHY".
[[noreturn]] void failPly(const std::string& path, const std::string& why);

/// The header alone, with its checks (format, element counts, property
/// types, an 'element vertex'); does not look at the body.
PlyHeader readPlyHeader(const std::string& path);

/// The body against the header (ply_body.cpp), everything PCL's reader
/// takes without a word: an ASCII file must hold one line per element, each
/// token a number of its property's type (nan and inf are numbers; an
/// integer property takes whole numbers in its type's range), and after the
/// last element nothing but blank lines; a binary one the bytes of every
/// element (lists walked), nothing but whitespace after them, and no text
/// body under its binary header. Errors name the file (and the line).
void checkPlyBody(const std::string& path, const PlyHeader& header);

/// What the fast binary reader needs of a binary body without reading the
/// elements after the vertices: the fixed-size elements before the first
/// element with a list fit in the file, the body is not text, and, when no
/// element has a list (so that the end is known), nothing but whitespace
/// follows the last element.
void checkPlyBinaryLayout(const std::string& path, const PlyHeader& header);

/// readPlyHeader then checkPlyBody: everything PCL's reader is not trusted
/// to report.
PlyHeader checkPlyFile(const std::string& path);

/// For PCL's reader: every list property of the vertex element has the
/// first vertex's length in every vertex (ply_vertex_lists.cpp); throws
/// pbpr::Error naming the file and the first vertex that differs.
void checkPlyVertexLists(const std::string& path, const PlyHeader& header);

/// Bytes of the fixed-size elements before the first element with a list
/// (what checkPlyBody requires of a binary body), saturating at 2^64 - 1.
std::uint64_t plyFixedBytes(const PlyHeader& header);

}  // namespace pbpr::io
