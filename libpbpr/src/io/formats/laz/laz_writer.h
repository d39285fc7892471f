#pragma once
// Writing the LAZ container around laz_codec.h's chunks: the items LASzip
// writes for a point format, the laszip VLR that names them, chunks encoded
// in parallel and handed back in order, and the chunk table. A LAZ file is
// a LAS file whose point data is: the chunk table's offset (int64), the
// chunks, then the chunk table (version 0, the chunk count, the compressed
// entries); its header's point format byte has bit 7 set.
//
// The pieces are separate so that a writer of another layout (COPC: its
// own VLR first, variable-sized chunks, hierarchy EVLRs) reuses them.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/laz_file.h"

namespace pbpr::io::laz {

/// LASzip's default: chunks of 50,000 points.
inline constexpr std::uint32_t kDefaultChunkPoints = 50000;

/// The items LASzip writes for point format 0..10 (records of the format's
/// own length, plus `extraBytes` as a byte item): the point10 family,
/// version 2, for 0-5; the layered point14 family, version 3, for 6-10.
std::vector<Item> itemsForPointFormat(int pointFormat, int extraBytes = 0);

/// The laszip VLR whole (its 54-byte header, user id "laszip encoded",
/// record id 22204, then the payload): compressor 2 (pointwise chunked)
/// for point10 items, 3 (layered chunked) for point14 ones, the arithmetic
/// coder, `chunkSize` points a chunk (kVariableChunkSize: variable), the
/// items with their types, sizes and versions.
std::vector<std::uint8_t> laszipVlr(const std::vector<Item>& items, std::uint32_t chunkSize);

/// The chunk table as it follows the last chunk: version 0 (uint32), the
/// entry count (uint32), the entries (encodeChunkTable; point counts only
/// when `variable`).
std::vector<std::uint8_t> chunkTableBytes(const std::vector<ChunkEntry>& entries, bool variable);

/// One chunk for encodeChunksInOrder: `records` to fill with its raw LAS
/// records (resized by the callee), its point count returned.
using PackChunk =
    std::function<std::uint32_t(std::size_t chunk, std::vector<std::uint8_t>& records)>;
/// Receives chunk `chunk`'s encoded bytes, in chunk order.
using TakeChunk = std::function<void(std::size_t chunk, std::uint32_t points,
                                     const std::vector<std::uint8_t>& bytes)>;

/// Packs and encodes `chunks` chunks on `threads` threads (0: every core),
/// a few chunks per thread in flight, and hands each to `take` in order on
/// the calling thread. `pack` runs on the worker threads (concurrently for
/// different chunks). The first exception a pack, an encode or a take
/// throws stops the work and is rethrown here.
void encodeChunksInOrder(const std::vector<Item>& items, std::size_t chunks, const PackChunk& pack,
                         const TakeChunk& take, unsigned threads = 0);

}  // namespace pbpr::io::laz
