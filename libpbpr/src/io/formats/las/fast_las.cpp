// The LAS reader: the public header checked (las_header.cpp), then the point
// records read in blocks straight into the cloud, as the fast PLY and PCD
// readers do. Per point: X Y Z as int32 times the scale plus the offset, in
// double, then made relative to the cloud's origin before they become
// floats; intensity (uint16, kept as its value), classification, return
// number, GPS time and RGB where the format has them. Bytes past the
// format's own in a record (extra bytes), the VLRs before the points and
// the EVLRs after them are skipped; waveform packets are not read. What the
// header says that the records contradict (its bounds, readLasHeader's
// inconsistencies) is a warning: the records are what is read.
#include <pbpr/error.h>

#include <algorithm>

#include "io/formats/las/las_header.h"
#include "io/formats/las/las_records.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "sys/block_file.h"

namespace pbpr::io {
namespace {

template <class Sink>
void readPass(const std::string& path, const LasHeader& h, LasDecoder& decoder,
              const ReadContext& context, Sink& sink, const char* stage) {
  const std::uint64_t stride = h.info.recordLength;
  const std::uint64_t count = h.info.headerPoints;
  const std::uint64_t total = h.pointDataOffset + count * stride;
  const std::uint64_t perBlock = std::max<std::uint64_t>(1, sys::kReadBlockBytes / stride);
  sys::BlockBuffer block(
      static_cast<std::size_t>(std::max<std::uint64_t>(std::min(count, perBlock), 1) * stride));
  sys::BlockFile file(path, h.pointDataOffset);
  context.report(path, stage, h.pointDataOffset, total);
  for (std::uint64_t done = 0; done < count;) {
    const std::size_t n = static_cast<std::size_t>(std::min(perBlock, count - done));
    file.readExactly(block.data(), n * stride);
    decoder.decode(block.data(), n, sink);
    done += n;
    context.report(path, stage, h.pointDataOffset + done * stride, total);
  }
}

}  // namespace

template <class Sink>
bool readLasFast(const std::string& path, ReadContext& context, Sink& sink) {
  const LasHeader h = readLasHeader(path);
  const LasHeaderInfo& i = h.info;
  const std::string reader =
      "LAS " + std::to_string(i.versionMajor) + "." + std::to_string(i.versionMinor);
  // The header's count is checked against the file's size.
  readLasPoints(path, h, i.headerPoints, reader, context, sink,
                [&](LasDecoder& decoder, const char* stage) {
                  readPass(path, h, decoder, context, sink, stage);
                });
  return true;
}

template bool readLasFast<CloudSink>(const std::string&, ReadContext&, CloudSink&);
template bool readLasFast<ScanSink>(const std::string&, ReadContext&, ScanSink&);

}  // namespace pbpr::io
