#pragma once
// pbpr-bench --scale-copc 20M,200M: builtin:dense:N written once as COPC
// (reused by later runs), then streamed (pbpr/stream.h) under
// --memory-limit in a child process of its own, as pbpr-batch turntable
// streams it: the first frame from the child's start, the median frame of
// the turntable, the peak RSS.

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scale.h"

namespace pbpr::bench {

struct CopcScaleArgs {
  std::string sizes;               ///< --scale-copc LIST, e.g. 20M,200M
  std::string memoryLimit = "2G";  ///< --memory-limit of the streamed render
  std::string scratchDir;          ///< where the COPC files are kept
};

struct CopcScaleRow {
  std::size_t points = 0;
  std::string file;
  std::uint64_t fileBytes = 0;
  double writeSeconds = 0.0;  ///< 0: an earlier run's file, reused
  std::string memoryLimit;
  ChildResult child;
};

/// The rows, in the order of the list; a failed child is a row with
/// child.ok false and its error.
std::vector<CopcScaleRow> measureScaleCopc(const CopcScaleArgs& args, const FrameSettings& frame);

void printScaleCopc(const std::vector<CopcScaleRow>& rows, std::ostream& out);
nlohmann::json scaleCopcJson(const std::vector<CopcScaleRow>& rows);

}  // namespace pbpr::bench
