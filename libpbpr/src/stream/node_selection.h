#pragma once
// Which nodes of an octree on disk a frame wants: the level of detail of a
// streamed cloud. Pure CPU code over the hierarchy alone (no node need be
// read), so that the same camera wants the same nodes whatever is in
// memory: batch frames then depend on their camera and the file only.
//
// A node's own points are a uniform subsample of its cell, and a region
// at full resolution is the union of the points of its node and of every
// ancestor. Top-down, a node's children are wanted while the points of the
// node and its ancestors leave fewer than the frame's density rule asks
// for (pointsPerPixel in a buffer pixel at the child's nearest distance,
// the rule selectPoints() applies to chunks), under the point budget and a
// cap on the points held.

#include <cstdint>
#include <vector>

#include "lod/point_lod.h"
#include "stream/node_source.h"

namespace pbpr::stream {

/// What the selection knows of a node, from the hierarchy (and the root's
/// measured density, which calibrates the others').
struct NodeFacts {
  NodeKey key;
  Bounds box;  ///< its cell
  std::uint64_t points = 0;
  std::uint64_t subtree = 0;  ///< points of the node and of all its descendants
  std::int64_t parent = -1;
  std::vector<std::uint32_t> children;
  /// Points per unit area of the node's own points: its points over its
  /// cell's face, scaled by what the root's points measured against the
  /// root's cell (the share of a cell's face a surface covers).
  float density = 0.0f;
  /// density summed from the root down to this node: the points per unit
  /// area a frame draws here when it stops at this node.
  double cumulative = 0.0;
};

/// Node facts for every node of `nodes` (parents before children);
/// `rootDensity`: the root's points per unit area, measured from its
/// points (chunkDensity); 0 when unknown (the cell's face is taken as the
/// surface).
std::vector<NodeFacts> nodeFacts(const std::vector<NodeInfo>& nodes, float rootDensity);

/// The sampling interval of the whole cloud estimated from the hierarchy:
/// the median, over the leaves' points, of the nearest-neighbour spacing
/// of uniform points at the leaf's cumulative density (sqrt(ln 2 / (pi
/// density))).
double estimatedSamplingInterval(const std::vector<NodeFacts>& facts);

/// The nodes a frame wants.
struct NodeSelection {
  /// Node indices in key order (depth, then x, y, z): closed under
  /// ancestors (a node's parent is in whenever it is).
  std::vector<std::uint32_t> nodes;
  /// For each of `nodes`: points of its descendants that are not wanted
  /// (LodChunk::beyond).
  std::vector<std::uint64_t> beyond;
  std::uint64_t points = 0;  ///< points the wanted nodes hold
  bool capped = false;       ///< the cap on points held left out nodes the view asked for
  bool operator==(const NodeSelection& o) const { return nodes == o.nodes; }
  bool operator!=(const NodeSelection& o) const { return nodes != o.nodes; }
};

/// The nodes `view` wants (its density rule and budget), holding at most
/// `maxPoints` points (0: no cap; the root is always wanted): the nodes
/// that the cap leaves out are the deepest, and within a depth those the
/// view needs least.
NodeSelection selectNodes(const std::vector<NodeFacts>& facts, const LodView& view,
                          std::uint64_t maxPoints);

/// Orders node keys: depth, then z, y, x.
bool keyBefore(const NodeKey& a, const NodeKey& b);

}  // namespace pbpr::stream
