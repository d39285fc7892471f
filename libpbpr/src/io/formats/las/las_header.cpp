// The LAS public header (LAS 1.4 specification, R15, table 3) and the
// point record formats (tables 7 to 17), with every check a reader needs
// before it trusts a size.
#include "io/formats/las/las_header.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/binary_values.h"

namespace pbpr::io {
namespace {

// Header bytes each version defines: 1.0 to 1.2, 1.3 (the waveform
// start), 1.4 (EVLRs and the 64-bit counts).
constexpr std::uint64_t kHeaderBytes12 = 227;
constexpr std::uint64_t kHeaderBytes13 = 235;
constexpr std::uint64_t kHeaderBytes14 = 375;

template <typename T>
T at(const char* header, std::size_t offset) {
  static_assert(!kHostBigEndian, "LAS is little endian; so is this machine");
  return loadRaw<T, false>(header + offset);
}

glm::dvec3 vec3At(const char* header, std::size_t offset) {
  return {at<double>(header, offset), at<double>(header, offset + 8),
          at<double>(header, offset + 16)};
}

std::string versionText(const LasHeaderInfo& i) {
  return std::to_string(i.versionMajor) + "." + std::to_string(i.versionMinor);
}

}  // namespace

void addLasMetadata(const LasHeaderInfo& i, ReadContext& context) {
  context.setMetadata("las.version", versionText(i));
  context.setMetadata("las.point_format", std::to_string(i.pointFormat));
  context.setMetadata("las.record_length", std::to_string(i.recordLength));
  context.setMetadata("las.extra_bytes", std::to_string(i.extraBytes));
  context.setMetadata("las.header_points", std::to_string(i.headerPoints));
  context.setMetadata("las.vlrs", std::to_string(i.vlrs));
  context.setMetadata("las.evlrs", std::to_string(i.evlrs));
  context.setMetadata("las.scale", exactText(i.scale));
  context.setMetadata("las.offset", exactText(i.offset));
  context.setMetadata("las.header_bounds_min", exactText(i.boundsMin));
  context.setMetadata("las.header_bounds_max", exactText(i.boundsMax));
  context.setMetadata("las.waveform", i.waveform ? "true" : "false");
}

LasRecordLayout lasRecordLayout(int pointFormat) {
  LasRecordLayout L;
  if (pointFormat >= 6) {  // the 1.4 formats: a byte more for returns, class on its own
    L.classification = 16;
    L.classMask = 0xff;
    L.returnMask = 0x0f;
    L.gpsTime = 22;
  }
  switch (pointFormat) {
    case 0: L.size = 20; break;
    case 1: L.size = 28, L.gpsTime = 20; break;
    case 2: L.size = 26, L.rgb = 20; break;
    case 3: L.size = 34, L.gpsTime = 20, L.rgb = 28; break;
    case 4: L.size = 57, L.gpsTime = 20, L.waveform = true; break;
    case 5: L.size = 63, L.gpsTime = 20, L.rgb = 28, L.waveform = true; break;
    case 6: L.size = 30; break;
    case 7: L.size = 36, L.rgb = 30; break;
    case 8: L.size = 38, L.rgb = 30; break;  // and near infrared at 36, not kept
    case 9: L.size = 59, L.waveform = true; break;
    case 10: L.size = 67, L.rgb = 30, L.waveform = true; break;
    default: break;
  }
  return L;
}

namespace {

// The public header's fields past the version (LAS 1.2 to 1.4 layout).
void readFields(const char* header, LasHeader& h) {
  LasHeaderInfo& i = h.info;
  h.pointDataOffset = at<std::uint32_t>(header, 96);
  i.vlrs = at<std::uint32_t>(header, 100);
  i.pointFormat = static_cast<std::uint8_t>(header[104]) & 0x3f;  // bits 6-7: LAZ
  i.recordLength = at<std::uint16_t>(header, 105);
  i.headerPoints = at<std::uint32_t>(header, 107);
  i.scale = vec3At(header, 131);
  i.offset = vec3At(header, 155);
  // Stored as max x, min x, max y, min y, max z, min z.
  i.boundsMax = {at<double>(header, 179), at<double>(header, 195), at<double>(header, 211)};
  i.boundsMin = {at<double>(header, 187), at<double>(header, 203), at<double>(header, 219)};
  if (i.versionMinor >= 4) {
    h.evlrOffset = at<std::uint64_t>(header, 235);
    i.evlrs = at<std::uint32_t>(header, 243);
    const auto count64 = at<std::uint64_t>(header, 247);
    if (count64 != 0 || i.headerPoints == 0) i.headerPoints = count64;
  }
}

// The point format, the record length, the scales and where the records
// are, against the format and the file.
void checkRecords(const std::string& path, std::uint64_t headerSize, LasHeader& h) {
  LasHeaderInfo& i = h.info;
  if (i.pointFormat > 10) {
    throw Error(path + ": point data record format " + std::to_string(i.pointFormat) +
                " is not defined (LAS 1.4 has formats 0 to 10)");
  }
  h.layout = lasRecordLayout(i.pointFormat);
  i.waveform = h.layout.waveform;
  if (i.recordLength < h.layout.size) {
    throw Error(path + ": the record length is " + std::to_string(i.recordLength) +
                " bytes, shorter than point format " + std::to_string(i.pointFormat) + " needs (" +
                std::to_string(h.layout.size) + " bytes)");
  }
  i.extraBytes = i.recordLength - h.layout.size;
  for (int k = 0; k < 3; ++k) {
    const char axis = "xyz"[k];
    if (!std::isfinite(i.scale[k]) || i.scale[k] == 0.0) {
      throw Error(path + ": the " + axis + " scale is " + std::to_string(i.scale[k]) +
                  ": coordinates are X * scale + offset, so a scale must be a finite non-zero "
                  "number");
    }
    if (!std::isfinite(i.offset[k]))
      throw Error(path + ": the " + axis + " offset is not a finite number");
  }
  if (h.pointDataOffset < headerSize) {
    throw Error(path + ": the point data would start at byte " + std::to_string(h.pointDataOffset) +
                ", inside the " + std::to_string(headerSize) + "-byte header");
  }
  if (h.pointDataOffset > h.fileSize) {
    throw Error(path + ": truncated: the point data should start at byte " +
                std::to_string(h.pointDataOffset) + ", the file ends at byte " +
                std::to_string(h.fileSize));
  }
  if (h.storage == LasStorage::Laz) return;  // the chunk table says where the records are
  const std::uint64_t room = (h.fileSize - h.pointDataOffset) / i.recordLength;
  if (i.headerPoints > room) {
    throw Error(path + ": truncated: the header promises " + std::to_string(i.headerPoints) +
                " points of " + std::to_string(i.recordLength) + " bytes from byte " +
                std::to_string(h.pointDataOffset) + ", the file ends at byte " +
                std::to_string(h.fileSize) + " (room for " + std::to_string(room) + ")");
  }
}

constexpr std::uint64_t kVlrHeaderBytes = 54;   // LAS 1.4 R15, table 4
constexpr std::uint64_t kEvlrHeaderBytes = 60;  // table 5

// Reads `n` bytes at `offset`; false when the file ends first.
bool readAt(std::ifstream& in, std::uint64_t offset, char* out, std::size_t n) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  return static_cast<bool>(in.read(out, static_cast<std::streamsize>(n)));
}

// A 1.4 point format in an older file, and LAS 1.4's two point counts.
void checkCounts(const std::string& path, const char* header, LasHeader& h) {
  const LasHeaderInfo& i = h.info;
  if (i.pointFormat >= 6 && i.versionMinor < 4) {
    h.inconsistencies.push_back(
        path + ": point data record format " + std::to_string(i.pointFormat) +
        " is defined from LAS 1.4 on, the header says LAS " + versionText(i) +
        " (the records are read as format " + std::to_string(i.pointFormat) + ")");
  }
  if (i.versionMinor < 4) return;
  const auto legacy = at<std::uint32_t>(header, 107);
  const auto count64 = at<std::uint64_t>(header, 247);
  if (legacy != 0 && legacy != count64) {
    h.inconsistencies.push_back(path + ": the legacy point count (" + std::to_string(legacy) +
                                ") disagrees with the 64-bit point count (" +
                                std::to_string(count64) + "); " + std::to_string(i.headerPoints) +
                                " points are read");
  }
}

// The VLRs between the header and the point data: each must end before
// the points start.
void checkVlrs(const std::string& path, std::ifstream& in, std::uint64_t headerSize, LasHeader& h) {
  std::uint64_t start = headerSize;
  for (std::uint32_t k = 0; k < h.info.vlrs; ++k) {
    char vlr[kVlrHeaderBytes];
    std::uint64_t end = start + kVlrHeaderBytes;
    if (end <= h.pointDataOffset && readAt(in, start, vlr, sizeof vlr))
      end += at<std::uint16_t>(vlr, 20);  // the record length after the header
    if (end <= h.pointDataOffset) {
      start = end;
      continue;
    }
    h.inconsistencies.push_back(
        path + ": VLR " + std::to_string(k + 1) + " of " + std::to_string(h.info.vlrs) +
        " (from byte " + std::to_string(start) + ") runs past the point data's start at byte " +
        std::to_string(h.pointDataOffset) + " (the point data offset or the VLRs are wrong)");
    return;
  }
}

// LAS 1.4's EVLRs after the point data: info.evlrs becomes the number of
// those that lie whole in the file.
void checkEvlrs(const std::string& path, std::ifstream& in, const char* header, LasHeader& h) {
  LasHeaderInfo& i = h.info;
  if (i.versionMinor < 4 || i.evlrs == 0) return;
  // LAZ: the compressed records' end is the chunk table's to say.
  const std::uint64_t pointsEnd =
      h.pointDataOffset + (h.storage == LasStorage::Raw ? i.headerPoints * i.recordLength : 0);
  const std::uint32_t stated = i.evlrs;
  std::uint64_t start = at<std::uint64_t>(header, 235);
  for (std::uint32_t k = 0; k < stated; ++k) {
    char evlr[kEvlrHeaderBytes];
    std::string where;
    if (start < pointsEnd) {
      where = "inside the point records (they end at byte " + std::to_string(pointsEnd) + ")";
    } else if (start > h.fileSize || h.fileSize - start < kEvlrHeaderBytes ||
               !readAt(in, start, evlr, sizeof evlr)) {
      where = "past the end of the file (" + std::to_string(h.fileSize) + " bytes)";
    } else if (at<std::uint64_t>(evlr, 20) > h.fileSize - start - kEvlrHeaderBytes) {
      where = "and holds " + std::to_string(at<std::uint64_t>(evlr, 20)) +
              " bytes, past the end of the file (" + std::to_string(h.fileSize) + " bytes)";
    } else {
      start += kEvlrHeaderBytes + at<std::uint64_t>(evlr, 20);
      continue;
    }
    i.evlrs = k;
    h.inconsistencies.push_back(path + ": EVLR " + std::to_string(k + 1) + " of " +
                                std::to_string(stated) + " starts at byte " +
                                std::to_string(start) + ", " + where + ": " + std::to_string(k) +
                                " EVLRs are in the file");
    return;
  }
}

// A bound as a message shows it: enough digits to tell a scale's step.
std::string boundText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The compression bits against the storage the caller reads.
void checkStorage(const std::string& path, std::uint8_t formatByte, LasStorage storage) {
  const bool compressed = (formatByte & 0xc0) != 0;
  if (compressed && storage == LasStorage::Raw) {
    throw Error(path +
                ": the point records are LAZ-compressed (the point format byte has its "
                "compression bit set): the LAZ reader reads them, not the LAS one");
  }
  if (!compressed && storage == LasStorage::Laz) {
    throw Error(path +
                ": not LAZ: the point format byte has no compression bit set, the records are "
                "plain LAS");
  }
}

}  // namespace

std::string lasBoundsMismatch(const std::string& path, const LasHeaderInfo& info,
                              const glm::dvec3& lo, const glm::dvec3& hi) {
  std::string fields;
  for (int k = 0; k < 3; ++k) {
    for (const bool isMax : {false, true}) {
      const double stated = isMax ? info.boundsMax[k] : info.boundsMin[k];
      const double found = isMax ? hi[k] : lo[k];
      // A step of the scale, and rounding in the writer's arithmetic.
      const double tolerance = std::abs(info.scale[k]) + 1e-9 * std::max(1.0, std::abs(found));
      if (std::abs(stated - found) <= tolerance) continue;  // false for NaN
      fields += (fields.empty() ? "" : ", ") + std::string(isMax ? "max " : "min ") + "xyz"[k] +
                " " + boundText(stated) + " (the records: " + boundText(found) + ")";
    }
  }
  if (fields.empty()) return "";
  return path + ": the header's bounds disagree with the point records: " + fields +
         "; the records' bounds are used";
}

LasHeader readLasHeader(const std::string& path, LasStorage storage) {
  LasHeader h;
  h.storage = storage;
  std::error_code ec;
  h.fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read the file's size: " + ec.message());
  char header[kHeaderBytes14] = {};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  in.read(header, static_cast<std::streamsize>(sizeof header));
  const auto got = static_cast<std::uint64_t>(in.gcount());
  if (got < 4 || std::memcmp(header, "LASF", 4) != 0)
    throw Error(path + ": not a LAS file: it does not start with the signature 'LASF'");
  const auto truncated = [&](std::uint64_t needed, const std::string& what) {
    throw Error(path + ": truncated header: " + what + " needs " + std::to_string(needed) +
                " bytes, the file has " + std::to_string(h.fileSize));
  };
  if (got < kHeaderBytes12) truncated(kHeaderBytes12, "a LAS public header");

  LasHeaderInfo& i = h.info;
  i.versionMajor = static_cast<std::uint8_t>(header[24]);
  i.versionMinor = static_cast<std::uint8_t>(header[25]);
  const auto formatByte = static_cast<std::uint8_t>(header[104]);
  checkStorage(path, formatByte, storage);
  if (i.versionMajor != 1 || i.versionMinor > 4)
    throw Error(path + ": LAS version " + versionText(i) +
                " is not one libpbpr reads (1.0 to 1.4)");
  const std::uint64_t headerSize = at<std::uint16_t>(header, 94);
  const std::uint64_t needed = i.versionMinor >= 4   ? kHeaderBytes14
                               : i.versionMinor == 3 ? kHeaderBytes13
                                                     : kHeaderBytes12;
  if (headerSize < needed) {
    throw Error(path + ": the header size is " + std::to_string(headerSize) + " bytes; LAS " +
                versionText(i) + "'s public header has " + std::to_string(needed));
  }
  if (h.fileSize < headerSize) truncated(headerSize, "the LAS " + versionText(i) + " header");
  h.headerSize = headerSize;

  readFields(header, h);
  checkRecords(path, headerSize, h);
  checkCounts(path, header, h);
  checkVlrs(path, in, headerSize, h);
  checkEvlrs(path, in, header, h);
  return h;
}

}  // namespace pbpr::io
