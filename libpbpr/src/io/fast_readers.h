#pragma once
// Readers of our own for the formats big clouds come in: binary PLY (the
// vertex element; elements after it, such as faces, are not read), ASCII PLY
// whose only element is `vertex`, `DATA binary` PCD, LAS, and PTX. They
// read the file in blocks of about 32 MB straight into the cloud's arrays
// (PTX through one RawScan per scan): no pcl::PCLPointCloud2 blob of the
// whole file and no double-precision copy, which is what made PCL's path
// slow and about 3x the cloud's size at 20 to 100 million points. Anything
// else (range grids, lists in the vertex element, binary_compressed or
// ascii PCD, types they do not take) is declined, untouched, and goes
// through PCL as before. LAS and PTX have no other reader: their errors are
// final. No PCL headers here.

#include <pbpr/io.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/raw_scan.h"

namespace pbpr::io {

/// What one file's reading shares with its caller: where progress goes, the
/// warnings it adds, which reader took it.
struct ReadContext {
  using Clock = std::chrono::steady_clock;

  const std::function<void(const LoadProgress&)>* progress = nullptr;  ///< may be null
  std::vector<std::string>* warnings = nullptr;                        ///< may be null
  std::string reader;                ///< set by the reader that took the file
  std::optional<LasHeaderInfo> las;  ///< set by the LAS reader
  Clock::time_point start = Clock::now();
  mutable std::uint64_t bytesTotal = 0;  ///< the last report's total: what the load reads

  /// Calls the progress callback, if any.
  void report(const std::string& path, const char* stage, std::uint64_t done,
              std::uint64_t total) const;
  void warn(const std::string& message) const;
};

/// Reads `path` (a .ply, .pcd, .las or .ptx) into `cloud` when a fast
/// reader handles its format, with the origin chosen as toPointCloud
/// chooses it (PLY and PCD: positions bit-identical to PCL's path; LAS: from
/// the header's bounds when the points agree with them); `droppedNonFinite`
/// counts the NaN/Inf points left out. Returns false, having read no data,
/// when the file is for PCL. Throws pbpr::Error naming the file; a .laz
/// file is refused (lazRefusal).
bool readFastIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                       std::size_t& droppedNonFinite);

/// The same into a RawScan in double (a .conf's scan, to be transformed).
/// A PTX file of several scans is an error here: a .conf places one scan.
bool readFastIntoScan(const std::string& path, ReadContext& context, RawScan& scan);

/// Reads the scans of a PTX file one after another (ptx_reader.cpp), each
/// registered into world coordinates with its grid, and hands each to
/// `onScan`; returns how many there were. Throws pbpr::Error naming the
/// file and the line.
int readPtx(const std::string& path, ReadContext& context,
            const std::function<void(RawScan&&)>& onScan);

/// The origin toPointCloud gives a scan with these bounds: the centre when
/// the coordinates are large next to the extent (geo-referenced scans), else 0.
glm::dvec3 chooseOrigin(const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace pbpr::io
