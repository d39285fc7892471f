#pragma once
// pbpr-bench's load rows (--load-input): one cloud written once as LAS and
// as LAZ (the automatic point format: 3 with colour, 1 without) and as E57
// (one scan of double cartesian coordinates, tools/e57_writer) into a
// folder of the scratch directory, then each file loaded in this process
// (the median of --load-runs loads, no sampling interval): M points/s and
// the CPU time it took; and
// each file's first painterly frame in a child process (scale.h), from the
// child's start, so that LAZ's first frame is compared with LAS's.

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "measure.h"

namespace CLI {
class App;
}

namespace pbpr::bench {

struct LoadArgs {
  std::string input;  ///< e.g. builtin:dense:20M; empty: no load rows
  int runs = 3;       ///< loads of each file; the median is reported
  bool keep = false;  ///< keep the written files (else removed at the end)
};

/// One file of the comparison.
struct LoadRow {
  std::string format;  ///< "las", "laz" or "e57"
  std::string path;
  std::uint64_t bytes = 0;
  double writeMs = 0.0;  ///< writePointCloudLas (or the E57 writer), once
  double loadMs = 0.0;   ///< the median load
  /// The median load's CPU time, every thread (on a busy machine the wall
  /// time waits for the cores; this does not).
  double loadCpuMs = 0.0;
  double mpps() const { return loadMs > 0.0 ? points / (loadMs * 1000.0) : 0.0; }
  std::size_t points = 0;
  std::optional<ChildResult> firstFrame;  ///< none when the child failed (errors say why)
};

struct LoadComparison {
  std::string input;
  int pointFormat = 0;
  unsigned threads = 0;       ///< the machine's cores (what LAZ decodes on)
  std::vector<LoadRow> rows;  ///< LAS, LAZ, E57
  std::vector<std::string> errors;
  /// LAZ's first frame / LAS's; 0 without both.
  double firstFrameRatio() const;
};

/// --load-input, --load-runs, --load-keep.
void addLoadOptions(CLI::App& program, LoadArgs& load);

/// The rows of `load.input`; none without one. Throws pbpr::Error when the
/// input cannot be made or a file cannot be written or read.
std::optional<LoadComparison> measureLoad(const LoadArgs& load, const Args& args);

nlohmann::json loadJson(const std::optional<LoadComparison>& report);
void printLoad(const std::optional<LoadComparison>& report, std::ostream& out);

}  // namespace pbpr::bench
