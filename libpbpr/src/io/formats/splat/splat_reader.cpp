// The .splat reader (the web viewers' format, antimatter15/splat): no
// header, 32-byte little-endian records, each a Gaussian: x y z and its
// three scales (linear standard deviations) as float32, then R G B A and
// the rotation's w x y z as bytes (a quaternion component q is stored as
// q * 128 + 128). Records are read in blocks into the sink; a record whose
// position is not finite is dropped, as every reader drops such points.
#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "io/binary_values.h"
#include "io/formats/splat/gaussian.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "sys/block_file.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

constexpr std::uint64_t kRecordBytes = 32;

template <class Sink>
void decodeRecords(const char* data, std::size_t count, Sink& sink) {
  for (std::size_t i = 0; i < count; ++i) {
    const char* r = data + i * kRecordBytes;
    const auto f32 = [r](int k) { return loadRaw<float, kHostBigEndian>(r + 4 * k); };
    const glm::dvec3 p(f32(0), f32(1), f32(2));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      sink.dropNonFinite();
      continue;
    }
    std::uint8_t rgba[4], wxyz[4];
    std::memcpy(rgba, r + 24, 4);
    std::memcpy(wxyz, r + 28, 4);
    sink.add(p);
    addGaussian(sink, gaussianFromSplat(rgba, glm::vec3(f32(3), f32(4), f32(5)), wxyz));
  }
}

template <class Sink>
void readRecords(const std::string& path, std::uint64_t count, const ReadContext& context,
                 Sink& sink, const char* stage) {
  const std::uint64_t total = count * kRecordBytes;
  const std::uint64_t perBlock = std::max<std::uint64_t>(1, sys::kReadBlockBytes / kRecordBytes);
  sys::BlockBuffer block(static_cast<std::size_t>(std::min(count, perBlock) * kRecordBytes));
  sys::BlockFile file(path, 0);
  context.report(path, stage, 0, total);
  for (std::uint64_t done = 0; done < count;) {
    const std::size_t n = static_cast<std::size_t>(std::min(perBlock, count - done));
    file.readExactly(block.data(), n * kRecordBytes);
    decodeRecords(block.data(), n, sink);
    done += n;
    context.report(path, stage, done * kRecordBytes, total);
  }
}

}  // namespace

template <class Sink>
bool readSplatFast(const std::string& path, ReadContext& context, Sink& sink) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot tell its size: " + ec.message());
  if (size % kRecordBytes != 0) {
    throw Error(path + ": not a .splat file: its " + std::to_string(size) +
                " bytes are not whole 32-byte Gaussians (" + std::to_string(size / kRecordBytes) +
                " records and " + std::to_string(size % kRecordBytes) + " bytes more)");
  }
  const std::uint64_t count = size / kRecordBytes;
  SinkAttributes a;
  a.color = true;
  a.normals = true;
  a.splats = true;
  sys::checkMemory(path, count, Sink::bytesFor(count, a));
  context.reader = ".splat records";
  sink.begin(count, a);
  readRecords(path, count, context, sink, "reading");
  if (sink.endPass(true)) {
    readRecords(path, count, context, sink, "re-reading");
    sink.endPass(true);
  }
  sink.dropZeroNormals();
  sink.finish(path, 0, 0);
  context.setMetadata("splat.format", ".splat");
  context.setMetadata("splat.sh_degree", "0");
  return true;
}

template bool readSplatFast<CloudSink>(const std::string&, ReadContext&, CloudSink&);
template bool readSplatFast<ScanSink>(const std::string&, ReadContext&, ScanSink&);

}  // namespace pbpr::io
