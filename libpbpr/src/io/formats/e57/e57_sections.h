#pragma once
// The two kinds of E57 section above the pages: the XML section parsed into
// the root's facts and its data3D scans (e57_xml.cpp), and a scan's
// compressed-vector section decoded into record blocks (e57_records.cpp).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "io/formats/e57/e57_file.h"
#include "io/formats/e57/e57_pages.h"

namespace pbpr::io::e57 {

/// What the XML section says.
struct XmlFacts {
  std::string guid;
  std::string formatName;
  std::string libraryVersion;
  std::string creationDateTime;
  std::vector<Scan> scans;
};

/// Parses the XML section's text (modified in place by pugixml). Throws
/// pbpr::Error naming `path` for XML that does not parse (the parser's
/// message and byte offset), no e57Root, a data3D entry without its points,
/// a prototype field of an unknown type, a number that is not one.
XmlFacts parseXmlSection(const std::string& path, std::string& text);

/// "scan 2 (\"Station 3\")", or "scan 2" for a scan without a name.
std::string scanLabel(const Scan& scan, std::size_t index);

/// Decodes `scan`'s compressed-vector section (its header checked against
/// the file and the XML, then its data packets in order) and hands its
/// records to `onBlock` in runs.
void decodeCompressedVector(const PagedFile& file, const Scan& scan, std::size_t scanIndex,
                            const std::function<void(const RecordBlock&)>& onBlock);

}  // namespace pbpr::io::e57
