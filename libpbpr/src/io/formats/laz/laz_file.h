#pragma once
// The LAZ container (LASzip's `design/specification.rst`): a LAS header
// whose point format byte has its compression bit set, the laszip VLR
// (user id "laszip encoded", record id 22204: the compressor, the coder,
// LASzip's version, the chunk size and the record's items), then the point
// data: the chunk table's offset (8 bytes), the chunks, the chunk table,
// and the EVLRs. Everything is checked against the header before a chunk
// is decoded: the items against the point format and the record length,
// every chunk against the file, the chunks' points against the header's
// count. A chunk decodes (laz_codec.h) to the records a .las would hold.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/formats/las/las_header.h"
#include "io/formats/laz/laz_codec.h"
#include "io/read_context.h"

namespace pbpr::io::laz {

/// The laszip VLR's compressors.
enum class Compressor : std::uint16_t {
  None = 0,
  Pointwise = 1,         ///< one arithmetic stream, no chunks (early LASzip)
  PointwiseChunked = 2,  ///< the point10 family in chunks
  LayeredChunked = 3,    ///< the point14 family, each chunk in layers
};

/// The chunk size of a file whose chunk table gives each chunk's points.
inline constexpr std::uint32_t kVariableChunkSize = 0xFFFFFFFFu;

/// What the laszip VLR says.
struct LaszipVlr {
  Compressor compressor = Compressor::None;
  std::uint16_t coder = 0;  ///< 0: arithmetic, the only one
  std::uint8_t versionMajor = 0;
  std::uint8_t versionMinor = 0;
  std::uint16_t versionRevision = 0;
  std::uint32_t options = 0;
  std::uint32_t chunkSize = 0;  ///< points a chunk; kVariableChunkSize (or 0): the table's
  std::vector<Item> items;

  bool variableChunks() const { return chunkSize == kVariableChunkSize || chunkSize == 0; }
};

/// One variable length record before the point data: where its payload is.
struct Vlr {
  std::string userId;
  std::uint16_t recordId = 0;
  std::uint64_t offset = 0;  ///< the payload's first byte in the file
  std::uint64_t size = 0;
};

/// One chunk of compressed points.
struct Chunk {
  std::uint64_t offset = 0;  ///< its first byte in the file
  std::uint64_t bytes = 0;
  std::uint64_t points = 0;
  std::uint64_t firstPoint = 0;  ///< the index of its first point in the file
};

/// A LAZ file's container, checked: what a reader needs to decode it.
struct LazFile {
  std::string path;
  LasHeader las;
  std::vector<Vlr> vlrs;  ///< those that lie whole before the point data
  LaszipVlr laszip;
  std::uint64_t chunkTableOffset = 0;  ///< 0 for a pointwise file (no table)
  std::vector<Chunk> chunks;
  std::uint64_t largestChunkPoints = 0;
};

/// Reads and checks the container of `path`: the header (readLasHeader,
/// LasStorage::Laz), the laszip VLR, the chunk table. Throws pbpr::Error
/// naming the file (and the chunk, for a chunk the table puts outside the
/// file or whose points disagree with the header's) and the problem.
LazFile openLazFile(const std::string& path);

/// The VLRs of `h`'s file from its header to its point data; one that
/// would run past the point data ends the list (readLasHeader warns).
std::vector<Vlr> readVlrs(const std::string& path, const LasHeader& h);

/// Parses a laszip VLR's payload. Throws pbpr::Error naming the file when
/// it is shorter than its item count says or longer.
LaszipVlr parseLaszipVlr(const std::string& path, const std::uint8_t* data, std::size_t size);

/// Checks `vlr` against the header: a compressor and coder LASzip
/// defines, the items LASzip writes for the point format (in order, extra
/// bytes last), each of a version the codec decodes, their sizes summing to
/// the record length. Throws pbpr::Error naming the file.
void checkLaszipVlr(const std::string& path, const LaszipVlr& vlr, const LasHeader& h);

/// "chunk 3 of 10 (50000 points from point 100000, 5309 bytes from byte
/// 4567)": how messages name a chunk.
std::string chunkName(const LazFile& file, std::size_t index);

/// Decodes chunk `index` from its bytes (`data`, chunks[index].bytes long)
/// into `records` (its points times the record length). Throws pbpr::Error
/// naming the file and the chunk when the codec finds the bytes damaged.
void decodeFileChunk(const LazFile& file, std::size_t index, const std::uint8_t* data,
                     std::uint8_t* records, const LayerSkip& skip);

/// "point10 v2 (20 bytes), gpstime11 v2 (8 bytes)".
std::string itemsText(const std::vector<Item>& items);

/// The container's facts as the load report's metadata ("laz.compressor":
/// "pointwise chunked", "laz.chunk_size": "50000" or "variable",
/// "laz.items", "laz.chunks", "laz.version": LASzip's).
void addLazMetadata(const LazFile& file, ReadContext& context);

}  // namespace pbpr::io::laz
