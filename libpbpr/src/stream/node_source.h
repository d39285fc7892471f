#pragma once
// A cloud that lives on disk as the nodes of an octree (a COPC file): what
// the streamed renderer asks of it. The hierarchy is known up front and
// small; a node's points are read and decoded only when a frame needs
// them, on the streamer's thread. The contract between the COPC reader
// (io/formats/laz/copc_*) and the streamer (stream/).

#include <pbpr/point_cloud.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

namespace pbpr::stream {

/// A node's place in the octree: depth 0 is the root; x, y, z in [0, 2^depth).
struct NodeKey {
  std::int32_t depth = 0;
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
};

struct NodeInfo {
  NodeKey key;
  Bounds box;                ///< the node's cell, in the source's local frame (origin())
  std::uint64_t points = 0;  ///< points the node holds (0: an empty cell)
  std::int64_t parent = -1;  ///< index into nodes(); -1 for the root
  std::uint64_t bytes = 0;   ///< compressed size on disk: the cost of reading it
};

/// What every node's points carry (as PointCloud's optional arrays).
struct NodeAttributes {
  bool color = false;
  bool intensity = false;
  bool lidar = false;  ///< classification, return number
  bool gpsTime = false;
};

class NodeSource {
 public:
  virtual ~NodeSource() = default;
  /// For messages: the file's path.
  virtual const std::string& name() const = 0;
  /// World = origin() + local position, for every node's points.
  virtual glm::dvec3 origin() const = 0;
  /// The box around every point of the file (the LAS header's bounds), in
  /// the local frame: the cloud's sphere, which the clip planes and the
  /// default camera are placed by, before any node is read.
  virtual Bounds bounds() const = 0;
  /// The nodes, parents before children (nodes()[0] is the root).
  virtual const std::vector<NodeInfo>& nodes() const = 0;
  virtual NodeAttributes attributes() const = 0;
  /// Reads and decodes node `index`: its points relative to origin(), in an
  /// order whose every prefix is a uniform subsample of the node (a seeded
  /// shuffle when the file's order is not). Safe to call from several
  /// threads at once. Throws pbpr::Error naming the file and the node.
  virtual PointCloud load(std::size_t index) const = 0;
};

/// Opens a COPC file (a .copc.laz) as a NodeSource: its header, info VLR and
/// hierarchy, no point. Throws pbpr::Error naming the file and the problem.
std::unique_ptr<NodeSource> openCopc(const std::string& path);

}  // namespace pbpr::stream
