#pragma once
// What StreamedCloud (pbpr/stream.h) holds: the node source, the
// hierarchy's facts, the cache and its loaders, and what the renderer
// takes of the whole file before any frame (bounds, spheres, sampling
// interval, the strokes' anchor pool). The renderer asks it for a frame's
// nodes (select) and their points as one cloud with a chunk per node
// (assemble).

#include <pbpr/stream.h>

#include <memory>
#include <vector>

#include "lod/point_lod.h"
#include "stream/node_cache.h"
#include "stream/node_selection.h"

namespace pbpr {

struct StreamedCloud::Impl {
  Impl(std::unique_ptr<stream::NodeSource> source, const StreamOptions& options);
  ~Impl();

  /// The nodes `view` wants under the memory limit; the missing ones are
  /// queued for loading, coarse first.
  stream::NodeSelection select(const LodView& view);
  /// The wanted nodes' points in key order, one LodChunk each (its box
  /// around its points, its estimated density, the points of its
  /// descendants left out as `beyond`). `wait`: every node of `selection`
  /// (throws Error when a load failed); else the nodes in memory, an
  /// ancestor standing for each missing one. `shown`: the nodes used.
  void assemble(const stream::NodeSelection& selection, bool wait, PointCloud& host, PointLod& lod,
                std::vector<std::uint32_t>& shown);
  /// The cache's byte limit once the frame's copies of `points` points
  /// (its cloud and its GPU copy) are counted.
  void reserveFrameCopies(std::uint64_t points);

  std::unique_ptr<stream::NodeSource> source;
  StreamOptions options;
  std::uint64_t memoryLimit = 0;
  std::vector<stream::NodeFacts> facts;
  std::uint64_t totalPoints = 0;
  std::uint64_t nodeBytesPerPoint = 0;  ///< a decoded node's, and the frame's copy
  std::uint64_t gpuBytesPerPoint = 0;   ///< the renderer's GPU copy
  std::uint64_t reservedBytes = 0;      ///< anchors, frame targets, the rest of the program
  std::uint64_t maxWorkingPoints = 0;   ///< the selection's cap
  std::uint64_t frameBytes = 0;         ///< reserveFrameCopies()
  Bounds bounds;
  BoundingSphere sphere;
  BoundingSphere framing;
  std::vector<glm::vec3> framingOutline;  ///< the dense part's points (framing.h)
  double samplingInterval = 0.0;
  PointCloud anchorPool;  ///< the coarse levels' points (StrokeAnchors' pool)
  stream::NodeSelection last;
  std::unique_ptr<stream::NodeCache> cache;  // last: its threads stop first
};

}  // namespace pbpr
