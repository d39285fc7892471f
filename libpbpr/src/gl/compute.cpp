#include "gl/compute.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <string>

#include "gl/check.h"

namespace pbpr::gl {

namespace {
// A positive integer from the environment, or 0 when unset or malformed.
std::int64_t envLimit(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return 0;
  errno = 0;
  char* end = nullptr;
  const long long n = std::strtoll(v, &end, 10);
  if (errno != 0 || end == v || *end != '\0' || n <= 0) return 0;
  return static_cast<std::int64_t>(n);
}
}  // namespace

bool dropPointSubmissions() {
  const char* v = std::getenv("PBPR_GL_FAULT_DROP_POINTS");
  return v != nullptr && std::string(v) == "1";
}

Limits queryLimits(bool compute) {
  Limits l;
  if (!compute) return l;
  GLint64 block = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &block);
  GLint align = 1;
  glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &align);
  GLint groups = 0;
  glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &groups);
  PBPR_GL_CHECK("querying the compute limits");
  l.maxStorageBlockBytes = block;
  l.storageOffsetAlignment = std::max<std::int64_t>(1, align);
  l.maxWorkGroupsX = groups;
  if (const std::int64_t b = envLimit("PBPR_GL_MAX_STORAGE_BLOCK_BYTES");
      b > 0 && b < l.maxStorageBlockBytes) {
    l.maxStorageBlockBytes = b;
    l.forced = true;
  }
  if (const std::int64_t g = envLimit("PBPR_GL_MAX_WORK_GROUPS"); g > 0 && g < l.maxWorkGroupsX) {
    l.maxWorkGroupsX = g;
    l.forced = true;
  }
  return l;
}

void bindStorageRange(GLuint index, const Buffer& buffer, std::size_t offset, std::size_t bytes) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  glBindBufferRange(GL_SHADER_STORAGE_BUFFER, index, buffer.id(), static_cast<GLintptr>(offset),
                    static_cast<GLsizeiptr>(bytes));
  PBPR_GL_CHECK("binding a storage buffer range");
}

void bindStorage(GLuint index, const Buffer& buffer) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, index, buffer.id());
}

void clearStorage(const Buffer& buffer, std::uint32_t word) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer.id());
  glClearBufferData(GL_SHADER_STORAGE_BUFFER, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &word);
}

std::vector<std::uint32_t> readWords(const Buffer& buffer, std::size_t count) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  std::vector<std::uint32_t> out(count);
  if (count == 0) return out;
  glBindBuffer(GL_COPY_READ_BUFFER, buffer.id());
  glGetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(count * 4), out.data());
  glBindBuffer(GL_COPY_READ_BUFFER, 0);
  PBPR_GL_CHECK("reading a buffer back");
  return out;
}

void writeBuffer(const Buffer& buffer, std::size_t offset, const void* data, std::size_t bytes) {
  recordBinding(ObjectKind::Buffer, buffer.id());
  if (bytes == 0) return;
  glBindBuffer(GL_COPY_WRITE_BUFFER, buffer.id());
  glBufferSubData(GL_COPY_WRITE_BUFFER, static_cast<GLintptr>(offset),
                  static_cast<GLsizeiptr>(bytes), data);
  glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
  PBPR_GL_CHECK("writing into a buffer");
}

int dispatch1D(const Program& program, const char* baseUniform, std::uint64_t threads,
               std::uint32_t localSize, const Limits& limits) {
  if (threads == 0) return 0;
  if (limits.maxWorkGroupsX <= 0) throw GlError("compute dispatch without compute limits");
  const std::uint64_t groups = (threads + localSize - 1) / localSize;
  // The base is a uint in the shader: at most 2^32 invocations in all.
  if (threads > std::numeric_limits<std::uint32_t>::max()) {
    throw Error("compute pass over " + std::to_string(threads) +
                " points: more than 2^32 invocations");
  }
  const auto perDispatch = static_cast<std::uint64_t>(limits.maxWorkGroupsX);
  const GLint base = program.uniform(baseUniform);
  int dispatches = 0;
  if (dropPointSubmissions()) return 0;
  for (std::uint64_t g = 0; g < groups; g += perDispatch) {
    const std::uint64_t n = std::min(perDispatch, groups - g);
    glUniform1ui(base, static_cast<GLuint>(g * localSize));
    glDispatchCompute(static_cast<GLuint>(n), 1, 1);
    ++dispatches;
  }
  PBPR_GL_CHECK("a compute dispatch");
  return dispatches;
}

void storageBarrier() {
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

void drawPointRanges(const std::vector<std::uint32_t>& first,
                     const std::vector<std::uint32_t>& count) {
  if (first.size() != count.size()) throw GlError("drawPointRanges: first and count differ");
  std::vector<GLint> f;
  std::vector<GLsizei> c;
  f.reserve(first.size());
  c.reserve(count.size());
  constexpr std::uint32_t kMaxDraw = 1u << 30;
  for (std::size_t i = 0; i < first.size(); ++i) {
    // GLint/GLsizei are signed: split what passes 2^30 (first + count stay below 2^31 + 2^30).
    for (std::uint32_t done = 0; done < count[i]; done += kMaxDraw) {
      const std::uint64_t start = static_cast<std::uint64_t>(first[i]) + done;
      if (start > static_cast<std::uint64_t>(std::numeric_limits<GLint>::max()))
        throw Error("a point draw starting past 2^31 points");
      f.push_back(static_cast<GLint>(start));
      c.push_back(static_cast<GLsizei>(std::min(kMaxDraw, count[i] - done)));
    }
  }
  if (f.empty() || dropPointSubmissions()) return;
  glMultiDrawArrays(GL_POINTS, f.data(), c.data(), static_cast<GLsizei>(f.size()));
  PBPR_GL_CHECK("drawing point ranges");
}

void AnySamplesQuery::begin() {
  glBeginQuery(GL_ANY_SAMPLES_PASSED, query_.id());
}
void AnySamplesQuery::end() {
  glEndQuery(GL_ANY_SAMPLES_PASSED);
}
bool AnySamplesQuery::anyPassed() const {
  GLuint result = 0;
  glGetQueryObjectuiv(query_.id(), GL_QUERY_RESULT, &result);
  PBPR_GL_CHECK("reading an occlusion query");
  return result != 0;
}

}  // namespace pbpr::gl
