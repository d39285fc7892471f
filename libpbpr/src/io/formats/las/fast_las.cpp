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
#include <cmath>

#include "io/binary_values.h"
#include "io/formats/las/las_header.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "sys/block_file.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

std::uint16_t u16(const char* p) {
  return loadRaw<std::uint16_t, false>(p);
}

// Colour as the file stores it: 16 bits a channel by the specification,
// but many writers put 8-bit values in them. While no channel has exceeded
// 255 the values are taken as 8-bit; the first larger one makes the file's
// colour 16-bit, and what was kept so far is rescaled once.
class LasColor {
 public:
  template <class Sink>
  glm::u8vec3 operator()(const char* rgb, Sink& sink) {
    const std::uint16_t r = u16(rgb), g = u16(rgb + 2), b = u16(rgb + 4);
    if (!wide_ && std::max({r, g, b}) > 255) {
      wide_ = true;
      sink.mapColors([](glm::u8vec3 c) {
        return glm::u8vec3(channelTo8Bit(c.r, ChannelKind::UInt16),
                           channelTo8Bit(c.g, ChannelKind::UInt16),
                           channelTo8Bit(c.b, ChannelKind::UInt16));
      });
    }
    if (!wide_) return {r, g, b};
    return {channelTo8Bit(r, ChannelKind::UInt16), channelTo8Bit(g, ChannelKind::UInt16),
            channelTo8Bit(b, ChannelKind::UInt16)};
  }

 private:
  bool wide_ = false;
};

struct LasDecoder {
  const LasHeader& h;
  LasColor color;
  glm::dvec3 lo{0.0}, hi{0.0};  ///< of the finite points decoded, file coordinates
  bool any = false;

  template <bool Rgb, bool Gps, class Sink>
  void decode(const char* data, std::size_t count, Sink& sink) {
    const LasRecordLayout& L = h.layout;
    const std::size_t stride = h.info.recordLength;
    const glm::dvec3 scale = h.info.scale, offset = h.info.offset;
    for (std::size_t i = 0; i < count; ++i) {
      const char* r = data + i * stride;
      const glm::dvec3 xyz(loadRaw<std::int32_t, false>(r), loadRaw<std::int32_t, false>(r + 4),
                           loadRaw<std::int32_t, false>(r + 8));
      const glm::dvec3 p = xyz * scale + offset;
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        sink.dropNonFinite();
        continue;
      }
      lo = any ? glm::min(lo, p) : p;
      hi = any ? glm::max(hi, p) : p;
      any = true;
      sink.add(p);
      sink.addIntensity(static_cast<float>(u16(r + 12)));
      sink.addLidar(static_cast<std::uint8_t>(r[L.classification] & L.classMask),
                    static_cast<std::uint8_t>(r[14] & L.returnMask));
      if constexpr (Gps) sink.addGpsTime(loadRaw<double, false>(r + L.gpsTime));
      if constexpr (Rgb) sink.addColor(color(r + L.rgb, sink));
    }
  }

  template <class Sink>
  void decode(const char* data, std::size_t count, Sink& sink) {
    const bool rgb = h.layout.rgb >= 0, gps = h.layout.gpsTime >= 0;
    if (rgb && gps) return decode<true, true>(data, count, sink);
    if (rgb) return decode<true, false>(data, count, sink);
    if (gps) return decode<false, true>(data, count, sink);
    decode<false, false>(data, count, sink);
  }
};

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

// The origin the header's bounds call for, when they are usable: the first
// pass is read relative to it, so a geo-referenced file is read once.
glm::dvec3 originFromHeader(const LasHeaderInfo& i) {
  const glm::dvec3 lo = i.boundsMin, hi = i.boundsMax;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || lo[k] > hi[k]) return glm::dvec3(0.0);
  }
  return chooseOrigin(lo, hi);
}

}  // namespace

template <class Sink>
bool readLasFast(const std::string& path, ReadContext& context, Sink& sink) {
  const LasHeader h = readLasHeader(path);
  const LasHeaderInfo& i = h.info;
  addLasMetadata(i, context);
  for (const std::string& inconsistency : h.inconsistencies) context.warn(inconsistency);
  if (i.waveform) {
    context.warn(path + ": point format " + std::to_string(i.pointFormat) +
                 " carries waveform packets, which libpbpr does not use: the points are read, "
                 "the waveforms ignored");
  }
  SinkAttributes a;
  a.color = h.layout.rgb >= 0;
  a.intensity = true;
  a.lidar = true;
  a.gpsTime = h.layout.gpsTime >= 0;
  sys::checkMemory(path, i.headerPoints, Sink::bytesFor(i.headerPoints, a));
  context.reader = "LAS " + std::to_string(i.versionMajor) + "." + std::to_string(i.versionMinor);
  sink.begin(i.headerPoints, a);
  sink.hintOrigin(originFromHeader(i));
  LasDecoder decoder{h, {}};
  readPass(path, h, decoder, context, sink, "reading");
  if (sink.endPass(false)) {
    readPass(path, h, decoder, context, sink, "re-reading");
    sink.endPass(true);
  }
  if (decoder.any) {
    const std::string mismatch = lasBoundsMismatch(path, i, decoder.lo, decoder.hi);
    if (!mismatch.empty()) context.warn(mismatch);
  }
  sink.finish(path, 0, 0);
  return true;
}

template bool readLasFast<CloudSink>(const std::string&, ReadContext&, CloudSink&);
template bool readLasFast<ScanSink>(const std::string&, ReadContext&, ScanSink&);

}  // namespace pbpr::io
