#pragma once
// A cloud streamed from disk: a COPC file (.copc.laz) is not loaded whole.
// Its hierarchy is read up front; each frame's level of detail picks the
// octree's nodes the view needs (under the point budget and the memory
// limit), and the nodes not in memory are read and decoded on background
// threads, coarse nodes first; nodes out of view are evicted once the
// memory limit is reached. Renderer::setStreamedCloud draws it.
//
// A frame that waits (StreamOptions::waitForNodes, pbpr-batch) draws only
// once the nodes it selected are in: its image depends on its camera, its
// settings, the file and the memory limit, never on what earlier frames
// loaded. A frame that does not wait (the viewer) draws what is in,
// coarser nodes standing in for the missing ones.

#include <pbpr/point_cloud.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pbpr {

namespace stream {
class NodeSource;
}

struct StreamOptions {
  /// The bytes the streamed nodes, the frame's copy of them and its GPU
  /// copy may take in all; 0: defaultMemoryLimit().
  std::uint64_t memoryLimit = 0;
  /// Frames wait for the nodes they select (deterministic images).
  bool waitForNodes = true;
  /// Threads that read and decode nodes; 0: one per core, at most 4.
  int loaderThreads = 0;
};

/// Half of the memory available to this process, at least 256 MiB.
std::uint64_t defaultMemoryLimit();

/// A size as parseByteSize (pbpr/copc.h) reads it ("2G", "512M"), at
/// least 64 MiB. Throws UsageError naming `option`.
std::uint64_t parseMemorySize(const std::string& text, const std::string& option);

/// True when `inputs` is one COPC file (name ending in .copc.laz): what
/// pbpr-batch and pbpr-viewer stream; several inputs are loaded whole.
bool streamsInputs(const std::vector<std::string>& inputs);

class StreamedCloud {
 public:
  /// Opens a COPC file: its hierarchy, then its root node and the nodes
  /// the strokes' anchors come from. Throws Error naming the file.
  explicit StreamedCloud(const std::string& path, const StreamOptions& options = {});
  /// The same over any node source (a test's octree in memory).
  StreamedCloud(std::unique_ptr<stream::NodeSource> source, const StreamOptions& options);
  ~StreamedCloud();
  StreamedCloud(const StreamedCloud&) = delete;
  StreamedCloud& operator=(const StreamedCloud&) = delete;

  const std::string& name() const;
  std::uint64_t points() const;  ///< of the whole file
  std::size_t nodes() const;     ///< of the hierarchy
  /// The sphere a renderer of this cloud frames by default, world
  /// coordinates (Renderer::framingSphere): around the dense part of its
  /// coarse levels' points.
  WorldSphere framingSphere() const;

  struct Status {
    std::size_t wanted = 0;       ///< nodes the last frame selected
    std::size_t resident = 0;     ///< of those, in memory
    std::size_t held = 0;         ///< nodes in memory, wanted or not
    std::uint64_t bytes = 0;      ///< the nodes' bytes in memory
    std::uint64_t peakBytes = 0;  ///< the most they took
    std::uint64_t memoryLimit = 0;
    /// Of the limit: what the frame's copies of its nodes take (its cloud
    /// and its GPU copy) and what is set aside for the strokes' anchors,
    /// the frame's targets and the program. bytes + frameBytes stays
    /// within memoryLimit - reservedBytes.
    std::uint64_t frameBytes = 0;
    std::uint64_t reservedBytes = 0;
    std::size_t loads = 0;      ///< nodes read so far
    std::size_t evictions = 0;  ///< nodes dropped so far
    bool capped = false;        ///< the last frame's view wanted more than the limit holds
  };
  Status status() const;

  struct Impl;

 private:
  friend class Renderer;
  std::shared_ptr<Impl> impl_;
};

}  // namespace pbpr
