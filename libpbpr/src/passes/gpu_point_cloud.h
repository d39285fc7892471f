#pragma once
// The GPU copy of a PointCloud: positions (vec3) and, when present, colours
// (normalised RGB8) in vertex buffers behind one vertex array.

#include <pbpr/point_cloud.h>

#include <vector>

#include "gl/objects.h"

namespace pbpr {

class GpuPointCloud {
 public:
  explicit GpuPointCloud(const PointCloud& cloud);

  void bind() const;
  GLsizei count() const { return count_; }
  bool hasColor() const { return hasColor_; }
  /// The vertex buffers, for the compute path to bind as storage buffers:
  /// positions as 3 floats a point; colours as 3 bytes a point, padded to
  /// a whole number of 32-bit words (empty when the cloud has no colour).
  const gl::Buffer& positions() const { return positions_; }
  const gl::Buffer& colors() const { return colors_; }
  /// Replaces the colours (one RGB8 a point, e.g. colour by attribute), or
  /// drops them (empty: the material colour). Throws Error when the count
  /// differs.
  void setColors(const std::vector<glm::u8vec3>& colors);

  /// The file's normals (PointCloud::normals) as PointAttribute::Normal and
  /// a storage buffer of 3 floats a point, uploaded when a frame first asks
  /// for them (NormalMode::File). Throws Error when the count differs.
  void setNormals(const std::vector<glm::vec3>& normals);
  bool hasNormals() const { return hasNormals_; }
  const gl::Buffer& normals() const { return normals_; }

  /// Per-point frames for anchored strokes (computePointFrames): normal,
  /// e1 and density as the vertex array's PointAttribute Normal, E1, Density.
  void setFrames(const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& e1,
                 const std::vector<float>& density);
  bool hasFrames() const { return hasFrames_; }
  /// Uploads the frames of the points `ids` alone (sorted or not; those
  /// set before keep theirs), after a setFrames of the same arrays:
  /// a frame's new anchors, without sending every point's again.
  void updateFrames(const std::vector<std::uint32_t>& ids, const std::vector<glm::vec3>& normals,
                    const std::vector<glm::vec3>& e1, const std::vector<float>& density);

  /// Its vertex array and buffers (what a pass that declares it binds).
  void listGlNames(std::vector<gl::ObjectName>& out) const;

  /// Bytes of GPU memory the copy holds.
  std::size_t gpuBytes() const {
    return positions_.size() + colors_.size() + frames_.size() + normals_.size();
  }

 private:
  gl::VertexArray vao_;
  gl::Buffer positions_;
  gl::Buffer colors_{gl::NoCreate};
  gl::Buffer frames_{gl::NoCreate};
  gl::Buffer normals_{gl::NoCreate};
  GLsizei count_ = 0;
  bool hasColor_ = false;
  bool hasFrames_ = false;
  bool hasNormals_ = false;
};

inline void listGlNames(const GpuPointCloud& cloud, std::vector<gl::ObjectName>& out) {
  cloud.listGlNames(out);
}

}  // namespace pbpr
