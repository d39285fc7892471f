#pragma once
// The point14 item of LASzip's layered chunks (versions 3 and 4 code it
// alike): the first 30 bytes of a format 6-10 record, as nine layers, each
// its own arithmetic-coded stream (layer order: point14_fields.h's Layer). The XY
// layer carries, per point, which fields changed from the last point of the
// same scanner channel (the "changed values" symbol: channel, point source,
// GPS time, scan angle, number of returns, return number); the other
// layers code the fields themselves, so that a reader may leave a layer
// undecoded. Each scanner channel has its own models and last point,
// started when the channel first appears in the chunk from the point
// before it. The other items of the record take their context from this
// item (itemContext()).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/arithmetic_encoder.h"
#include "io/formats/laz/point14_fields.h"

namespace pbpr::io::laz::point14 {

/// One layer's bytes in a chunk.
struct LayerBytes {
  const std::uint8_t* data = nullptr;
  std::uint32_t size = 0;
};

/// One layer of an encoder: its stream and whether it goes into the chunk
/// (a layer whose field no point changed is left out).
struct EncodedLayer {
  std::vector<std::uint8_t> bytes;
  ArithmeticEncoder encoder{bytes};
  bool changed = false;

  /// Ends the stream of a layer that goes into the chunk.
  void finish() {
    if (changed) encoder.done();
  }
  /// Appends the size (uint32 little-endian; 0 when left out) or the bytes.
  void appendSize(std::vector<std::uint8_t>& out) const;
  void appendBytes(std::vector<std::uint8_t>& out) const;
};

struct ChannelState;  // models and last point of one scanner channel

/// Decodes the point14 item of a chunk's points after the first.
class PointDecoder {
 public:
  /// `first`: the chunk's raw first record; `layers`: the nine layers.
  /// With `skipGpsTime` the GPS time layer is not read and every GPS time
  /// this decoder writes is zero.
  PointDecoder(const std::uint8_t* first, const std::array<LayerBytes, kLayerCount>& layers,
               bool skipGpsTime);
  ~PointDecoder();
  PointDecoder(const PointDecoder&) = delete;
  PointDecoder& operator=(const PointDecoder&) = delete;

  /// Decodes the next point into `record`'s first 30 bytes.
  void decode(std::uint8_t* record);
  /// The context of the other items for the last point: its scanner channel
  /// where it switched channel, else 0 (and for the chunk's first point its
  /// channel). LASzip hands the items a context that every point starts at
  /// 0 and only a switch sets, and its files are coded so.
  std::uint32_t itemContext() const { return itemContext_; }

 private:
  ChannelState& switchTo(std::uint32_t channel, const Fields& from);
  void decodeReturns(ChannelState& c, std::uint32_t changed);
  void decodeCoordinates(ChannelState& c, bool gpsChanged);
  void decodeAttributes(ChannelState& c, std::uint32_t changed);
  void decodeGpsTime(ChannelState& c);

  std::array<ArithmeticDecoder, kLayerCount> layers_;
  std::array<bool, kLayerCount> decoded_{};  ///< the layer has bytes and is read
  std::array<std::unique_ptr<ChannelState>, 4> channels_;
  std::uint32_t current_ = 0;
  std::uint32_t itemContext_ = 0;
};

/// Encodes the point14 item of a chunk's points after the first.
class PointEncoder {
 public:
  explicit PointEncoder(const std::uint8_t* first);
  ~PointEncoder();
  PointEncoder(const PointEncoder&) = delete;
  PointEncoder& operator=(const PointEncoder&) = delete;

  void encode(const std::uint8_t* record);
  /// As PointDecoder::itemContext().
  std::uint32_t itemContext() const { return itemContext_; }

  /// Ends the layers' streams; then the sizes and bytes may be appended
  /// (the XY and Z layers always go into the chunk).
  void finish();
  void appendSizes(std::vector<std::uint8_t>& out) const;
  void appendBytes(std::vector<std::uint8_t>& out) const;

 private:
  ChannelState& switchTo(std::uint32_t channel);
  void encodeReturns(ChannelState& c, const Fields& last, const Fields& p, std::uint32_t changed);
  void encodeCoordinates(ChannelState& c, const Fields& last, const Fields& p, bool gpsChanged);
  void encodeAttributes(ChannelState& c, const Fields& last, const Fields& p,
                        std::uint32_t changed);
  void encodeGpsTime(ChannelState& c, std::uint64_t gpsTime);

  std::array<EncodedLayer, kLayerCount> layers_;
  std::array<std::unique_ptr<ChannelState>, 4> channels_;
  std::uint32_t current_ = 0;
  std::uint32_t itemContext_ = 0;
};

}  // namespace pbpr::io::laz::point14
