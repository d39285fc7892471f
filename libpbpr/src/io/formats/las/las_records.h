#pragma once
// LAS point records to points: the decoding loop of the LAS reader
// (fast_las.cpp), shared with the LAZ reader (formats/laz/fast_laz.cpp),
// whose chunks decode to the very records a .las holds. Per point: X Y Z
// as int32 times the scale plus the offset, in double; intensity (uint16,
// kept as its value), classification, return number, GPS time and RGB
// where the format has them. Bytes past the format's own are not read.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>

#include "io/binary_values.h"
#include "io/formats/las/las_header.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "sys/memory.h"

namespace pbpr::io {

inline std::uint16_t lasU16(const char* p) {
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
    const std::uint16_t r = lasU16(rgb), g = lasU16(rgb + 2), b = lasU16(rgb + 4);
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
      sink.addIntensity(static_cast<float>(lasU16(r + 12)));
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

// The origin the header's bounds call for, when they are usable: the first
// pass is read relative to it, so a geo-referenced file is read once.
inline glm::dvec3 originFromHeader(const LasHeaderInfo& i) {
  const glm::dvec3 lo = i.boundsMin, hi = i.boundsMax;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || lo[k] > hi[k]) return glm::dvec3(0.0);
  }
  return chooseOrigin(lo, hi);
}

/// What a LAS file's points carry into the sink.
inline SinkAttributes lasSinkAttributes(const LasHeader& h) {
  SinkAttributes a;
  a.color = h.layout.rgb >= 0;
  a.intensity = true;
  a.lidar = true;
  a.gpsTime = h.layout.gpsTime >= 0;
  return a;
}

/// Reads the points of a LAS (or LAZ) file whose header is `h` into
/// `sink`, reserving room for `capacity` of them (what the file can hold,
/// at most the header's count): the header's facts and warnings, the memory
/// check, then
/// `readPass(decoder, stage)`, which hands every record to the decoder in
/// file order, once, or twice when the first pass calls for another
/// origin; the records' bounds against the header's.
template <class Sink, class ReadPass>
void readLasPoints(const std::string& path, const LasHeader& h, std::uint64_t capacity,
                   const std::string& reader, ReadContext& context, Sink& sink,
                   ReadPass&& readPass) {
  const LasHeaderInfo& i = h.info;
  addLasMetadata(i, context);
  for (const std::string& inconsistency : h.inconsistencies) context.warn(inconsistency);
  if (i.waveform) {
    context.warn(path + ": point format " + std::to_string(i.pointFormat) +
                 " carries waveform packets, which libpbpr does not use: the points are read, "
                 "the waveforms ignored");
  }
  const SinkAttributes a = lasSinkAttributes(h);
  sys::checkMemory(path, i.headerPoints, Sink::bytesFor(i.headerPoints, a));
  context.reader = reader;
  sink.begin(std::min(capacity, i.headerPoints), a);
  sink.hintOrigin(originFromHeader(i));
  LasDecoder decoder{h, {}};
  readPass(decoder, "reading");
  if (sink.endPass(false)) {
    readPass(decoder, "re-reading");
    sink.endPass(true);
  }
  if (decoder.any) {
    const std::string mismatch = lasBoundsMismatch(path, i, decoder.lo, decoder.hi);
    if (!mismatch.empty()) context.warn(mismatch);
  }
  sink.finish(path, 0, 0);
}

}  // namespace pbpr::io
