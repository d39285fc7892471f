#pragma once
// The public header of a LAS file (versions 1.0 to 1.4) and the layout of
// its point records (formats 0 to 10), checked before any point is read:
// every size and count against the file, so that a reader can trust them.
// LAZ (LASzip-compressed, COPC included) has the same header with a
// compression bit in the point format byte; its records are checked by the
// LAZ container (formats/laz/laz_file.h).

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "io/read_context.h"

namespace pbpr::io {

/// What the public header of a LAS file says (the load report's metadata
/// holds it as "las.*", addLasMetadata).
struct LasHeaderInfo {
  int versionMajor = 1;
  int versionMinor = 0;
  int pointFormat = 0;             ///< point data record format, 0..10
  int recordLength = 0;            ///< bytes per point record, extra bytes included
  int extraBytes = 0;              ///< of each record, past the format's own (skipped)
  std::uint64_t headerPoints = 0;  ///< the header's point count (LAS 1.4: the 64-bit one)
  std::uint32_t vlrs = 0;          ///< variable length records before the points (skipped)
  std::uint32_t evlrs = 0;         ///< extended VLRs after the points (LAS 1.4; skipped)
  glm::dvec3 scale{1.0};           ///< coordinate = record's int32 * scale + offset
  glm::dvec3 offset{0.0};
  glm::dvec3 boundsMin{0.0};  ///< as the header states them (file coordinates)
  glm::dvec3 boundsMax{0.0};
  bool waveform = false;  ///< formats 4, 5, 9, 10: wave packets, not read (a warning says so)
};

/// Where a point record keeps what the cloud takes (byte offsets; -1: not
/// in this format).
struct LasRecordLayout {
  std::uint16_t size = 0;          ///< the format's own bytes (records may be longer)
  int rgb = -1;                    ///< three uint16
  int gpsTime = -1;                ///< double
  int classification = 15;         ///< the byte holding the class
  std::uint8_t classMask = 0x1f;   ///< formats 0-5 share the byte with three flags
  std::uint8_t returnMask = 0x07;  ///< return number: bits 0-2 (0-5), 0-3 (6-10)
  bool waveform = false;           ///< formats 4, 5, 9, 10: wave packet descriptors
};

/// The standard layout of point data record format 0..10.
LasRecordLayout lasRecordLayout(int pointFormat);

/// How a file's point records are stored: as they are (LAS), or
/// LASzip-compressed (LAZ: the point format byte's bit 7 or 6 set).
enum class LasStorage { Raw, Laz };

struct LasHeader {
  LasHeaderInfo info;            ///< what `pbpr-batch info` shows
  std::uint64_t headerSize = 0;  ///< where the VLRs start
  std::uint64_t pointDataOffset =
      0;                         ///< where the first record (LAZ: the chunk table's offset) starts
  std::uint64_t evlrOffset = 0;  ///< where the first EVLR starts (LAS 1.4; 0: none)
  std::uint64_t fileSize = 0;
  LasStorage storage = LasStorage::Raw;
  LasRecordLayout layout;
  /// What the header says that the file contradicts but the points can be
  /// read without: a point format newer than the version, a legacy count
  /// that disagrees with the 64-bit one, VLRs that run past the point
  /// data's start, EVLRs outside the file (info.evlrs then counts those in
  /// it). One message a field, each naming the file.
  std::vector<std::string> inconsistencies;
};

/// The header's facts as the load report's metadata ("las.version": "1.2",
/// "las.scale": "0.01 0.01 0.01", ...; numbers exact, %.17g).
void addLasMetadata(const LasHeaderInfo& info, ReadContext& context);

/// Reads and checks the header of `path`, whose records are stored as
/// `storage` says. Throws pbpr::Error naming the file and the problem: not
/// a LAS file, a header shorter than its version needs, compression bits
/// that disagree with `storage`, an unknown version or point format, a
/// record length shorter than the format needs, a scale of 0 or a
/// non-finite scale or offset, the point data outside the file, more raw
/// records than the file holds. What it can read past goes into
/// LasHeader::inconsistencies.
LasHeader readLasHeader(const std::string& path, LasStorage storage = LasStorage::Raw);

/// The header's bounds against the records' (`lo`, `hi`: what the reader
/// found, in file coordinates): a message naming the file and each bound
/// that is off by more than a step of its scale, or "" when they agree.
std::string lasBoundsMismatch(const std::string& path, const LasHeaderInfo& info,
                              const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace pbpr::io
