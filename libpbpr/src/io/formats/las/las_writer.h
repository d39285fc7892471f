#pragma once
// LAS point records and headers from a PointCloud: the pieces a LAS, LAZ or
// COPC writer puts together. A record plan fixes the point format, the
// quantization (scale and offset) and how intensities become uint16; the
// records are packed from any range of points (so chunks pack in
// parallel), each range's statistics (integer bounds, counts by return)
// merged for the header, which is written last.
//
// Formats 1, 3 (LAS 1.2) and 6, 7 (LAS 1.4) are written; what a record
// holds that the cloud does not (scan angle, user data, point source,
// flags, the number of returns) is 0, the number of returns the point's
// own return number.

#include <pbpr/point_cloud.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr::io {

/// How world coordinates become a record's int32s:
/// X = round((world - offset) / scale), world = X * scale + offset.
struct LasQuantization {
  glm::dvec3 scale{0.001};
  glm::dvec3 offset{0.0};
};

/// The quantization of a cloud that has none of its own. The scale is the
/// smallest power of ten (1e-9 at the least) not below the float
/// resolution of the cloud's positions (the spacing of floats at its
/// largest origin-relative coordinate: 1e-6 for a cloud within 1 to 2
/// units of its origin, 0.001 from 1024 to 8192): a step no coarser than ten
/// times what the
/// positions tell apart. It grows tenfold while the extent would not fit in
/// int32 steps. The offset is the world minimum rounded down to a whole
/// unit. Quantizing moves a point by at most half the scale.
LasQuantization chooseLasQuantization(const PointCloud& cloud);

/// True when `q` keeps every point of `cloud` within half a step and in
/// int32 range, i.e. the cloud's float positions are finer than q.scale
/// (a LAS input's own scale and offset are kept when they do).
bool lasQuantizationFits(const LasQuantization& q, const PointCloud& cloud);

/// What a file's records are made of.
struct LasRecordPlan {
  int pointFormat = 3;             ///< 1, 3, 6 or 7
  std::uint16_t recordLength = 0;  ///< bytes per record
  LasQuantization quantization;
  /// Intensity written = round(value * intensityScale), clamped to 0..65535:
  /// 1 when every value is a whole number in 0..65535 (LAS's own), else
  /// 65535 / max(1, largest value) (0..1 scans span the uint16 range).
  double intensityScale = 1.0;
};

/// The point format `requested` (1, 3, 6 or 7; 0: automatic) for `cloud`:
/// automatic is 3 with colour and 1 without, or 7 and 6 when a class is
/// above 31 or a return number above 7 (what formats 1 and 3 cannot hold).
/// Throws pbpr::Error naming `path` for another number, and for 1 or 3
/// with such a class or return number.
int chooseLasPointFormat(const std::string& path, const PointCloud& cloud, int requested);

/// The plan for `cloud` in `pointFormat`, with `quantization`.
LasRecordPlan planLasRecords(const PointCloud& cloud, int pointFormat,
                             const LasQuantization& quantization);

/// What packed records hold, for the header: integer bounds and the count
/// of points by return number (index 0: return 1; returns 0 and above 15
/// are not counted).
struct LasRecordStats {
  std::uint64_t points = 0;
  glm::ivec3 min{0}, max{0};
  std::array<std::uint64_t, 15> byReturn{};

  void merge(const LasRecordStats& other);
};

/// Packs points [begin, end) of `cloud` as records into `out`
/// ((end - begin) * plan.recordLength bytes), little endian.
LasRecordStats packLasRecords(const PointCloud& cloud, const LasRecordPlan& plan, std::size_t begin,
                              std::size_t end, std::uint8_t* out);
/// The same for the points `indices[0, count)` in that order (a node of an
/// octree, say), into count * plan.recordLength bytes.
LasRecordStats packLasRecordsOf(const PointCloud& cloud, const LasRecordPlan& plan,
                                const std::size_t* indices, std::size_t count, std::uint8_t* out);

/// The public header's fields a writer decides.
struct LasHeaderFields {
  int versionMinor = 2;  ///< 2 (formats 0-5) or 4
  int pointFormat = 3;
  std::uint16_t recordLength = 0;
  bool compressed = false;  ///< LAZ: bit 7 of the point format byte
  LasQuantization quantization;
  LasRecordStats stats;
  std::uint32_t vlrCount = 0;
  std::uint32_t pointDataOffset = 0;  ///< header, then the VLRs' bytes
  std::uint64_t evlrOffset = 0;       ///< LAS 1.4: where the first EVLR starts (0: none)
  std::uint32_t evlrCount = 0;
  std::uint16_t globalEncoding = 0;  ///< LAS 1.4 writes bit 4 (WKT) on top for formats 6-10
};

/// Bytes of the public header of LAS 1.`versionMinor` (227 for 1.2, 375 for 1.4).
std::size_t lasHeaderSize(int versionMinor);

/// The public header. Bounds are the stats' integer bounds in world
/// coordinates, so that they agree with the records exactly. The file
/// creation day and year are 0: the same cloud gives the same bytes.
/// Throws pbpr::Error naming `path` when LAS 1.2's 32-bit point count
/// cannot hold the points.
std::vector<std::uint8_t> lasHeaderBytes(const std::string& path, const LasHeaderFields& fields);

/// One VLR (its 54-byte header, then `payload`): `userId` up to 16 bytes,
/// `description` up to 32 (cut beyond).
std::vector<std::uint8_t> lasVlrBytes(const std::string& userId, std::uint16_t recordId,
                                      const std::string& description,
                                      const std::vector<std::uint8_t>& payload);

/// The LAS version a point format is written in: 2 for 0-5, 4 for 6-10.
inline int lasVersionMinorFor(int pointFormat) {
  return pointFormat >= 6 ? 4 : 2;
}

}  // namespace pbpr::io
