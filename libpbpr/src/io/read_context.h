#pragma once
// What the reading of one file shares with the loader, whichever reader
// the format table (io/format_table.h) hands it to: where progress goes, the
// warnings it adds, which reader took it, the format's own facts for the
// load report (LoadReport::Input::metadata), and, for a file that names
// other files (a .conf), the way to read one of them. No PCL headers here.

#include <pbpr/error.h>
#include <pbpr/io.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/raw_scan.h"

namespace pbpr::io {

struct ReadContext {
  using Clock = std::chrono::steady_clock;

  const std::function<void(const LoadProgress&)>* progress = nullptr;  ///< may be null
  std::vector<std::string>* warnings = nullptr;                        ///< may be null
  bool strict = false;  ///< LoadOptions::strict: warn() throws
  std::string reader;   ///< set by the reader that took the file
  /// The format's facts (e.g. "las.version"), set by its reader.
  std::map<std::string, std::string> metadata;
  /// Reads a file a container names (a .conf's scan) as one RawScan in
  /// double, through the format table, with the same options; set by the
  /// loader.
  std::function<RawScan(const std::string& path)> readMember;
  Clock::time_point start = Clock::now();
  mutable std::uint64_t bytesTotal = 0;  ///< the last report's total: what the load reads

  /// Calls the progress callback, if any.
  void report(const std::string& path, const char* stage, std::uint64_t done,
              std::uint64_t total) const;
  /// Adds a warning naming the file; throws pbpr::Error (strictError)
  /// instead when strict.
  void warn(const std::string& message) const;
  void setMetadata(const std::string& key, const std::string& value);
};

/// The error a warning becomes under LoadOptions::strict.
Error strictError(const std::string& warning);

/// Numbers as metadata values: %.17g, exact when read back with strtod;
/// several separated by spaces.
std::string exactText(double v);
std::string exactText(const glm::dvec3& v);

/// Reads the scans of a PTX file one after another (ptx_reader.cpp), each
/// registered into world coordinates with its grid, and hands each to
/// `onScan`; returns how many there were. Throws pbpr::Error naming the
/// file and the line.
int readPtx(const std::string& path, ReadContext& context,
            const std::function<void(RawScan&&)>& onScan);

/// Reads a Stanford .conf (conf_reader.cpp): each bmesh line's scan through
/// context.readMember, placed by its transform, merged. Throws pbpr::Error
/// naming the file and the line.
bool readConfIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                       std::size_t& dropped);

}  // namespace pbpr::io
