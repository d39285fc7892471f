#pragma once
// The format table: one row per file format the loader knows, with its
// extensions, a probe of its first bytes, what it yields, its readers in the
// order "auto" tries them, and whether libpbpr writes it. The loader
// (load.cpp) resolves a file to its row once (formatFor) and hands it to the
// row's readers; pbpr::formats() and `pbpr-batch formats` print the table.
// docs/architecture.md, "How to add a format", says how a row is added.

#include <pbpr/io.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "io/raw_scan.h"
#include "io/read_context.h"

namespace pbpr::io {

/// One way of reading a format. Each function returns false, having read
/// nothing, when the file is one this reader does not take (another reader
/// of the row may); it throws pbpr::Error naming the file for a bad one.
struct FormatReader {
  const char* name;         ///< "pbpr" (libpbpr's own) or "pcl" (PCL's, behind our checks)
  const char* description;  ///< what it takes, for the table
  /// Into a cloud of its own (`dropped`: NaN/Inf points left out).
  bool (*intoCloud)(const std::string& path, ReadContext& context, PointCloud& cloud,
                    std::size_t& dropped);
  /// Into one RawScan in double (a .conf's scan, to be transformed).
  bool (*intoScan)(const std::string& path, ReadContext& context, RawScan& scan);
};

/// What a row's files can hold (FormatInfo::yields names them).
enum Yield : unsigned {
  kPoints = 1u << 0,
  kColor = 1u << 1,
  kIntensity = 1u << 2,
  kClasses = 1u << 3,  ///< classification, return number, GPS time (LAS)
  kNormals = 1u << 4,
  kScans = 1u << 5,  ///< several scans in one file
  kGrids = 1u << 6,  ///< a scan's row and column per point
  kMetadata = 1u << 7,
  kSplats = 1u << 8,  ///< Gaussians: opacity, scales, rotation (3D Gaussian splat captures)
};

struct Format {
  const char* name;
  const char* description;
  std::vector<std::string> extensions;  ///< lower case, with the dot
  const char* signature;                ///< what the probe looks for, in words
  /// Whether the first bytes (a UTF-8 byte order mark removed) are this
  /// format's. `magic`: a magic number, which outranks the extension.
  bool (*probe)(std::string_view head);
  bool magic;
  unsigned yields;
  std::vector<FormatReader> readers;  ///< empty: recognised, not read (`refusal` says why)
  std::string (*refusal)(const std::string& path);
  bool writes;
  bool container;  ///< names other files (its members are read through the table)
};

/// Every row, in the order content probes are tried.
const std::vector<Format>& formatTable();

/// The file's extension in lower case, with the dot ("" when none).
std::string lowerExtension(const std::string& path);

/// The row for a file extension, or null.
const Format* formatByExtension(const std::string& extension);

/// The row that reads `path` (which exists and is readable): its
/// extension's when the content agrees or names no other format by a magic
/// number; the content's when the extension lies (a warning through
/// `warnings` says so) or is unknown. Throws pbpr::Error naming the file,
/// its extension and what its content is when no row can read it.
const Format& formatFor(const std::string& path, std::vector<std::string>* warnings);

/// The rows' readers a load with LoadOptions::reader `choice` tries, in
/// order. Throws pbpr::Error naming the file when the row has none.
std::vector<const FormatReader*> readersFor(const Format& format, const std::string& choice,
                                            const std::string& path);

/// Throws pbpr::UsageError when `choice` is neither "auto" nor a reader
/// name of the table.
void validateReaderChoice(const std::string& choice);

}  // namespace pbpr::io
