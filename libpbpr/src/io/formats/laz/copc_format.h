#pragma once
// COPC 1.0 (copc.io) on disk: a LAS 1.4 file of point format 6, 7 or 8,
// LAZ-compressed, whose chunks are the nodes of an octree. What it adds to
// LAZ: the `copc` info VLR (record 1, the first VLR, at byte 375: the
// octree's cube, the spacing, where the root hierarchy page is, the GPS
// time range) and the hierarchy (EVLR `copc` record 1000): pages of 32-byte
// entries, one per node (key, offset and size of its chunk, point count),
// where a count of -1 points to a child page instead. Reading checks every
// offset, size, key and count against the file before any chunk is trusted.

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "io/formats/laz/laz_codec.h"
#include "stream/node_source.h"

namespace pbpr::io::copc {

inline constexpr std::size_t kLasHeaderBytes = 375;
inline constexpr std::size_t kVlrHeaderBytes = 54;
inline constexpr std::size_t kEvlrHeaderBytes = 60;
inline constexpr std::size_t kInfoBytes = 160;
inline constexpr std::size_t kEntryBytes = 32;
inline constexpr std::uint16_t kInfoRecordId = 1;
inline constexpr std::uint16_t kHierarchyRecordId = 1000;
inline constexpr std::uint16_t kLaszipRecordId = 22204;
/// Deeper keys cannot hold x, y, z < 2^depth in an int32.
inline constexpr std::int32_t kMaxDepth = 30;

/// The `copc` info VLR's payload.
struct CopcInfo {
  glm::dvec3 centre{0.0};  ///< of the octree's cube, file coordinates
  double halfSize = 0.0;   ///< half the cube's edge
  double spacing = 0.0;    ///< the root node's point spacing
  std::uint64_t rootPageOffset = 0;
  std::uint64_t rootPageSize = 0;
  double gpsTimeMin = 0.0;
  double gpsTimeMax = 0.0;
};

/// One hierarchy entry: a node (pointCount >= 0: its chunk at offset, of
/// byteSize bytes) or, with pointCount -1, a child page (offset, byteSize).
struct HierarchyEntry {
  stream::NodeKey key;
  std::uint64_t offset = 0;
  std::int32_t byteSize = 0;
  std::int32_t pointCount = 0;
};

/// What a reader needs of the LAS 1.4 header, the laszip VLR and the info
/// VLR of a COPC file.
struct CopcHeader {
  int pointFormat = 6;  ///< 6, 7 or 8 (the compression bit removed)
  int recordLength = 0;
  std::uint64_t pointDataOffset = 0;
  std::uint64_t points = 0;  ///< the 64-bit count
  std::uint64_t fileSize = 0;
  glm::dvec3 scale{1.0};
  glm::dvec3 offset{0.0};
  glm::dvec3 boundsMin{0.0};
  glm::dvec3 boundsMax{0.0};
  std::vector<laz::Item> items;  ///< of the laszip VLR
  CopcInfo info;
};

/// The cell of `key` in file coordinates (the cube split `key.depth` times).
void nodeCell(const CopcInfo& info, const stream::NodeKey& key, glm::dvec3& lo, glm::dvec3& hi);

/// "depth-x-y-z", as COPC tools print keys.
std::string keyText(const stream::NodeKey& key);

/// The info VLR's 160 bytes and back.
CopcInfo parseInfo(const std::uint8_t* data);
void appendInfo(const CopcInfo& info, std::vector<std::uint8_t>& out);

/// A page's entries (size a multiple of 32) and back.
std::vector<HierarchyEntry> parsePage(const std::uint8_t* data, std::size_t size);
void appendEntry(const HierarchyEntry& entry, std::vector<std::uint8_t>& out);

/// A laszip VLR payload (LASzip's specification: 34 bytes, then 6 an item)
/// for `items`, layered (point14) with variable-sized chunks.
void appendLaszipVlr(const std::vector<laz::Item>& items, std::vector<std::uint8_t>& out);

/// Reads and checks the header and VLRs of `path` (the LAZ container's
/// checks: readLasHeader, the laszip VLR against the point format), then
/// COPC's. Throws pbpr::Error naming the file: not LAS 1.4, not LAZ, a
/// point format other than 6-8, no laszip or copc VLR, an unusable cube.
CopcHeader readCopcHeader(const std::string& path);

/// Reads the hierarchy from the root page down: every page inside the
/// file and a multiple of 32 bytes, no page read twice (a cycle), keys
/// inside the cube and unique, each node's parent present, chunks inside
/// the point data, counts that sum to the header's. The nodes come parents
/// first (the root first), in a fixed order; boxes relative to `origin`.
/// Throws pbpr::Error naming the file, and the node or page.
std::vector<stream::NodeInfo> readHierarchy(const std::string& path, const CopcHeader& header,
                                            const glm::dvec3& origin,
                                            std::vector<HierarchyEntry>& entries);

}  // namespace pbpr::io::copc
