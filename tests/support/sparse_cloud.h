#pragma once
// A cloud file too big for this machine's memory, made as a sparse file (its
// data a hole, no disk used): for the tests that a loader refuses such a
// cloud, with its sizes, before allocating.

#include <cstdint>
#include <string>

namespace pbpr::test {

struct SparseCloud {
  std::string path;          ///< empty when it could not be made
  std::uint64_t points = 0;  ///< how many its header promises
  std::string whyNot;        ///< with an empty path: why (skip the test)
};

/// A binary PLY of float x, y, z in scratchDir(folder)/name whose header
/// promises 4x the points MemAvailable holds at 24 bytes each (12 for the
/// cloud, 12 for its GPU copy): 4x, so that a broken check fails to
/// allocate rather than swap the machine. Remove it when done.
SparseCloud writeCloudBeyondMemory(const std::string& folder, const std::string& name);

}  // namespace pbpr::test
