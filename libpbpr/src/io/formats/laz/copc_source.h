#pragma once
// A COPC file as a stream::NodeSource: the header and the whole hierarchy
// read and checked when it opens, each node's chunk read (pread, so from
// any thread) and decoded when the streamer asks for it. stream::openCopc
// (stream/node_source.h) makes one.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "io/formats/laz/copc_format.h"
#include "stream/node_source.h"

namespace pbpr::io::copc {

class CopcSource : public stream::NodeSource {
 public:
  /// Opens `path` and reads its hierarchy; throws pbpr::Error naming the
  /// file (and the node or page) when it is not a COPC file or is damaged.
  explicit CopcSource(const std::string& path);
  ~CopcSource() override;
  CopcSource(const CopcSource&) = delete;
  CopcSource& operator=(const CopcSource&) = delete;

  const std::string& name() const override { return path_; }
  glm::dvec3 origin() const override { return origin_; }
  Bounds bounds() const override;
  const std::vector<stream::NodeInfo>& nodes() const override { return nodes_; }
  stream::NodeAttributes attributes() const override;
  PointCloud load(std::size_t index) const override;

  const CopcHeader& header() const { return header_; }
  /// The hierarchy entry of each node (the same order as nodes()).
  const std::vector<HierarchyEntry>& entries() const { return entries_; }

 private:
  std::vector<std::uint8_t> readChunk(std::size_t index) const;

  std::string path_;
  CopcHeader header_;
  glm::dvec3 origin_{0.0};
  std::vector<stream::NodeInfo> nodes_;
  std::vector<HierarchyEntry> entries_;
  int fd_ = -1;
};

/// True when the first bytes of a file are those of a COPC file: LAS 1.4,
/// LAZ-compressed, the first VLR (at byte 375) the copc info VLR.
bool looksLikeCopc(std::string_view head);

}  // namespace pbpr::io::copc
