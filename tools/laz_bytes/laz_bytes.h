#pragma once
// LAZ files made from LAS files' bytes, for tests and fuzz seeds: the
// records compressed chunk by chunk with the library's codec
// (io/formats/laz/laz_codec.h), the laszip VLR added after the file's
// VLRs, the chunk table after the chunks, the EVLRs moved behind it. What
// a writer of real files would not choose is a choice here: chunks of
// any size, fixed or variable, the chunk table's offset at the end of the
// file; and the places of the container's fields, for tests that damage a
// file on purpose.

#include <cstdint>
#include <string>
#include <vector>

namespace pbpr::test {

struct LazSpec {
  /// Points a chunk, or 0xFFFFFFFF: variable, `variableChunks` gives them.
  std::uint32_t chunkSize = 50000;
  std::vector<std::uint32_t> variableChunks;  ///< their sum must be the file's points
  /// The chunk table's offset stored as -1 at the point data's start and
  /// as the file's last 8 bytes (LASzip's writer on a stream it cannot seek).
  bool tableOffsetAtEnd = false;
  int point10Version = 2;  ///< the point10 family's item version (1 or 2)
};

/// `las` (a whole LAS file, uncompressed) as LAZ. Throws
/// std::runtime_error for a file it does not understand.
std::string lazFromLas(const std::string& las, const LazSpec& spec = {});

/// Where a LAZ file's container fields are (byte offsets into the file).
struct LazPlaces {
  std::uint64_t laszipVlr = 0;  ///< the laszip VLR's payload
  std::uint64_t pointData = 0;  ///< the 8 bytes of the chunk table's offset
  std::uint64_t chunkTable = 0;
  std::uint32_t chunks = 0;
  bool variable = false;  ///< the VLR's chunk size is 0xFFFFFFFF
};

/// Finds the places of `laz`'s fields; throws std::runtime_error when it
/// is not a LAZ file with a laszip VLR and a chunk table.
LazPlaces lazPlaces(const std::string& laz);

/// `laz` with its chunk table replaced by entries of these sizes (and
/// point counts, for a variable table: `points` empty otherwise), the
/// table's offset and the EVLRs' kept in step.
std::string withChunkTable(const std::string& laz, const std::vector<std::uint64_t>& bytes,
                           const std::vector<std::uint64_t>& points);

/// The chunk table's entries of `laz`: each chunk's bytes, and its points
/// when the table is variable.
void readChunkTable(const std::string& laz, std::vector<std::uint64_t>& bytes,
                    std::vector<std::uint64_t>& points);

}  // namespace pbpr::test
