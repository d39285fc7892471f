#pragma once
// The public header of a LAS file (versions 1.0 to 1.4) and the layout of
// its point records (formats 0 to 10), checked before any point is read:
// every size and count against the file, so that a reader can trust them.
// LAZ (LASzip-compressed, COPC included) is recognised and refused with the
// way to decompress it: Debian packages no LASzip to read it with.

#include <pbpr/io.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <string>

namespace pbpr::io {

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

struct LasHeader {
  LasHeaderInfo info;                 ///< what `info` shows (io.h)
  std::uint64_t pointDataOffset = 0;  ///< where the first record starts
  std::uint64_t fileSize = 0;
  LasRecordLayout layout;
};

/// The message for a LAZ (or COPC) file: what it is and how to decompress it.
std::string lazRefusal(const std::string& path);

/// Reads and checks the header of `path`. Throws pbpr::Error naming the
/// file and the problem: not a LAS file, a header shorter than its version
/// needs, LAZ compression (lazRefusal), an unknown version or point format,
/// a record length shorter than the format needs, a scale of 0 or a
/// non-finite scale or offset, the point data outside the file, more points
/// than the file holds.
LasHeader readLasHeader(const std::string& path);

}  // namespace pbpr::io
