#pragma once
// The octree of a COPC file, built from point records: each point goes to
// exactly one node. Every point carries a rank, uniform in [0, 1) and
// independent of where it lies; a cell of m points left over from its
// ancestors, when m is more than a leaf holds, keeps those of rank below
// its threshold b = a + (1 - a) * nodePoints / m (a: its parent's), which
// are a uniform subsample of the cell, and passes the rest to its eight
// children; a cell of few enough points is a leaf and keeps them all.
//
// What fits the memory limit is built in memory. A larger set is read
// twice: once to count its points in the cells three levels down, once to
// write the points of the nodes of the three levels above them
// (thresholds from those counts) into a temporary file per node and the
// rest into one per cell. The nodes are then handed on one at a time, and
// each cell's file is built the same way, on its own.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>

#include "stream/node_source.h"

namespace pbpr::io::copc {

/// Where the records' int32 coordinates fall in the octree's cube.
struct OctreeFrame {
  glm::dvec3 scale{1.0};
  glm::dvec3 offset{0.0};
  glm::dvec3 cubeMin{0.0};
  double edge = 1.0;  ///< of the root cell

  /// The cell at `depth` holding the record's point (clamped to the cube).
  stream::NodeKey cellOf(const std::uint8_t* record, std::int32_t depth) const;
};

/// A build item: a point record of `recordLength` bytes, then its rank
/// (uint32, rank / 2^32 in [0, 1)).
inline std::size_t itemBytes(std::size_t recordLength) {
  return recordLength + 4;
}

/// Items that can be read more than once (the input, a temporary file).
class ItemSource {
 public:
  virtual ~ItemSource() = default;
  virtual std::uint64_t count() const = 0;
  /// Calls `batch(items, n)` for consecutive runs of items until all came.
  virtual void forEach(
      const std::function<void(const std::uint8_t*, std::size_t)>& batch) const = 0;
};

/// Receives each node once: its key and its items (itemBytes apart).
using NodeSink =
    std::function<void(const stream::NodeKey&, const std::uint8_t* items, std::size_t count)>;

struct OctreeBuildParams {
  std::size_t recordLength = 30;
  std::uint32_t nodePoints = 50000;
  std::uint32_t leafPoints = 100000;
  std::uint64_t memoryLimit = 1ull << 30;  ///< bytes of items held at once
  std::string tempDir;                     ///< an existing folder for the buckets
  std::string outputName;                  ///< for messages
};

struct OctreeBuildStats {
  int passes = 0;
  std::uint64_t tempBytes = 0;
};

/// Builds the octree of `input` and hands each node to `sink`, parents
/// before their children. Throws pbpr::Error naming the temporary file when
/// one cannot be written or read back.
void buildOctree(const ItemSource& input, const OctreeFrame& frame, const OctreeBuildParams& params,
                 const NodeSink& sink, OctreeBuildStats& stats);

}  // namespace pbpr::io::copc
