#pragma once
// What the GL layer offers the compute and point passes beyond objects:
// the context's limits (queried once per context, lowerable from the
// environment so that tests can force the chunked paths on small clouds),
// storage-buffer binding of a byte range, compute dispatch split to respect
// the work-group count limit, and point draws over lists of ranges.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gl/objects.h"
#include "gl/program.h"

namespace pbpr::gl {

struct Limits {
  std::int64_t maxStorageBlockBytes = 0;    ///< GL_MAX_SHADER_STORAGE_BLOCK_SIZE
  std::int64_t storageOffsetAlignment = 1;  ///< GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT
  std::int64_t maxWorkGroupsX = 0;          ///< GL_MAX_COMPUTE_WORK_GROUP_COUNT[0]
  bool forced = false;                      ///< lowered by PBPR_GL_MAX_* variables
};

/// The current context's limits (compute ones are 0 below GL 4.3). The
/// environment variables PBPR_GL_MAX_STORAGE_BLOCK_BYTES and
/// PBPR_GL_MAX_WORK_GROUPS lower them (never raise them): the tests use them
/// to drive clouds of thousands of points through the paths that 100
/// million points take.
Limits queryLimits(bool compute);

/// True when PBPR_GL_FAULT_DROP_POINTS=1: dispatch1D and drawPointRanges
/// then submit nothing, as a driver that refuses them would (fault
/// injection for the test of the blank-frame guard).
bool dropPointSubmissions();

/// Binds `bytes` of `buffer` from `offset` to storage binding `index`
/// (offset a multiple of Limits::storageOffsetAlignment).
void bindStorageRange(GLuint index, const Buffer& buffer, std::size_t offset, std::size_t bytes);
/// Binds the whole buffer to storage binding `index`.
void bindStorage(GLuint index, const Buffer& buffer);
/// Fills a storage buffer with one 32-bit word.
void clearStorage(const Buffer& buffer, std::uint32_t word);
/// Reads `count` 32-bit words from the start of a buffer (waits for the GPU).
std::vector<std::uint32_t> readWords(const Buffer& buffer, std::size_t count);
/// Writes bytes at `offset` of an allocated buffer.
void writeBuffer(const Buffer& buffer, std::size_t offset, const void* data, std::size_t bytes);

/// Runs `program` (already in use) over `threads` invocations of a 1D
/// compute shader with `localSize` threads a group, in as many dispatches
/// as the work-group limit needs. Before each dispatch the uint uniform
/// `baseUniform` is set to the first invocation it covers; the shader adds it
/// to gl_GlobalInvocationID.x. Returns the number of dispatches.
int dispatch1D(const Program& program, const char* baseUniform, std::uint64_t threads,
               std::uint32_t localSize, const Limits& limits);

/// A storage barrier after compute writes that later passes read.
void storageBarrier();

/// GL_POINTS over each [first, first + count) of the bound vertex array, in
/// one multi-draw call (split when a range passes 2^31 points).
void drawPointRanges(const std::vector<std::uint32_t>& first,
                     const std::vector<std::uint32_t>& count);

/// An occlusion query that counts whether any sample passed.
class AnySamplesQuery {
 public:
  AnySamplesQuery() = default;
  void begin();
  void end();
  /// Waits for the result.
  bool anyPassed() const;

 private:
  Query query_;
};

}  // namespace pbpr::gl
