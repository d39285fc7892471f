#pragma once
// The point10 family's item coders (point formats 0-5), one class per item
// and version. Each starts from the chunk's first record (stored raw) and
// then decodes or encodes one record's item per call, in the order of the
// item list, through one arithmetic coder shared by the chunk's items.
// point10_items.cpp runs them over a chunk.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/arithmetic_encoder.h"
#include "io/formats/laz/integer_compressor.h"
#include "io/formats/laz/models.h"
#include "io/formats/laz/streaming_median.h"

namespace pbpr::io::laz {

/// The 20 bytes of a point10 item (little-endian, as in the LAS record).
struct Point10Fields {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t returnByte = 0;  ///< return number, number of returns, scan direction, edge
  std::uint8_t classification = 0;
  std::uint8_t scanAngle = 0;
  std::uint8_t userData = 0;
  std::uint16_t pointSource = 0;

  void load(const std::uint8_t* item);
  void store(std::uint8_t* item) const;
  std::uint32_t returnNumber() const { return returnByte & 7u; }
  std::uint32_t numberOfReturns() const { return (returnByte >> 3) & 7u; }
  std::uint32_t scanDirection() const { return (returnByte >> 6) & 1u; }
};

/// 256 symbol models made on first use, one per value of the previous
/// point's byte (the reference makes them lazily; their state is the same
/// either way, a fresh model).
class ModelsByPreviousByte {
 public:
  SymbolModel& operator[](std::uint8_t previous) {
    auto& model = models_[previous];
    if (!model) model = std::make_unique<SymbolModel>(256);
    return *model;
  }

 private:
  std::array<std::unique_ptr<SymbolModel>, 256> models_;
};

class Point10V2 {
 public:
  explicit Point10V2(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  void decodeChangedFields(ArithmeticDecoder& dec, std::uint32_t changed, std::uint32_t m);
  void decodeCoordinates(ArithmeticDecoder& dec, std::uint32_t m, std::uint32_t l, std::uint32_t n);
  void encodeChangedFields(ArithmeticEncoder& enc, const Point10Fields& p, std::uint32_t changed,
                           std::uint32_t m);
  void encodeCoordinates(ArithmeticEncoder& enc, const Point10Fields& p, std::uint32_t m,
                         std::uint32_t l, std::uint32_t n);

  Point10Fields last_;
  std::array<std::uint16_t, 16> lastIntensity_{};
  std::array<StreamingMedian5, 16> lastXDiff_{};
  std::array<StreamingMedian5, 16> lastYDiff_{};
  std::array<std::int32_t, 8> lastHeight_{};
  SymbolModel changedValues_{64};
  IntegerCompressor intensity_{16, 4};
  SymbolModel scanAngle_[2] = {SymbolModel(256), SymbolModel(256)};
  IntegerCompressor pointSource_{16};
  ModelsByPreviousByte returnByte_;
  ModelsByPreviousByte classification_;
  ModelsByPreviousByte userData_;
  IntegerCompressor dx_{32, 2};
  IntegerCompressor dy_{32, 22};
  IntegerCompressor z_{32, 20};
};

class GpsTime11V2 {
 public:
  explicit GpsTime11V2(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  bool decodeStep(ArithmeticDecoder& dec);
  void decodeMultiple(ArithmeticDecoder& dec, std::int32_t multi);
  void decodeNewSequence(ArithmeticDecoder& dec);
  bool encodeStep(ArithmeticEncoder& enc, std::uint64_t time);
  void encodeDifference(ArithmeticEncoder& enc, std::int32_t diff);
  bool encodeOtherSequence(ArithmeticEncoder& enc, SymbolModel& model, std::uint32_t firstSymbol,
                           std::uint64_t time);
  void encodeNewSequence(ArithmeticEncoder& enc, SymbolModel& model, std::uint32_t symbol,
                         std::uint64_t time);
  void countExtreme(std::int32_t diff);

  std::uint32_t last_ = 0;
  std::uint32_t next_ = 0;
  std::array<std::uint64_t, 4> lastTime_{};
  std::array<std::int32_t, 4> lastDiff_{};
  std::array<std::int32_t, 4> extremeCount_{};
  SymbolModel multi_;
  SymbolModel zeroDiff_{6};
  IntegerCompressor time_{32, 9};
};

class Rgb12V2 {
 public:
  explicit Rgb12V2(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  std::array<std::uint16_t, 3> last_{};
  SymbolModel byteUsed_{128};
  SymbolModel diff_[6] = {SymbolModel(256), SymbolModel(256), SymbolModel(256),
                          SymbolModel(256), SymbolModel(256), SymbolModel(256)};
};

class ByteV2 {
 public:
  ByteV2(const std::uint8_t* first, std::size_t count);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  std::vector<std::uint8_t> last_;
  std::vector<SymbolModel> models_;
};

// Version 1 (LASzip 1.x files): simpler predictions, the same coder.
class Point10V1 {
 public:
  explicit Point10V1(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  std::int32_t medianX() const;
  std::int32_t medianY() const;
  void decodeChangedFields(ArithmeticDecoder& dec, std::uint32_t changed, std::uint32_t k);
  void remember(std::int32_t dx, std::int32_t dy);

  Point10Fields last_;
  std::array<std::int32_t, 3> lastXDiff_{};
  std::array<std::int32_t, 3> lastYDiff_{};
  std::uint32_t nextDiff_ = 0;
  IntegerCompressor dx_{32};
  IntegerCompressor dy_{32, 20};
  IntegerCompressor z_{32, 20};
  IntegerCompressor intensity_{16};
  IntegerCompressor scanAngle_{8, 2};
  IntegerCompressor pointSource_{16};
  SymbolModel changedValues_{64};
  ModelsByPreviousByte returnByte_;
  ModelsByPreviousByte classification_;
  ModelsByPreviousByte userData_;
};

class GpsTime11V1 {
 public:
  explicit GpsTime11V1(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  void decodeMultiple(ArithmeticDecoder& dec, std::int32_t multi);
  void encodeMultiple(ArithmeticEncoder& enc, std::int32_t diff);
  void countExtreme(std::int32_t diff);

  std::uint64_t lastTime_ = 0;
  std::int32_t lastDiff_ = 0;
  std::int32_t extremeCount_ = 0;
  SymbolModel multi_{512};
  SymbolModel zeroDiff_{3};
  IntegerCompressor time_{32, 6};
};

class Rgb12V1 {
 public:
  explicit Rgb12V1(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  std::array<std::uint8_t, 6> last_{};
  SymbolModel byteUsed_{64};
  IntegerCompressor bytes_{8, 6};
};

class ByteV1 {
 public:
  ByteV1(const std::uint8_t* first, std::size_t count);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  std::vector<std::uint8_t> last_;
  IntegerCompressor bytes_;
};

/// wavepacket13 (point formats 4 and 5; version 1 in files of either
/// version): the packet index, the waveform's offset and size, the return
/// point and the x, y, z parameters.
class Wavepacket13V1 {
 public:
  explicit Wavepacket13V1(const std::uint8_t* first);
  void decode(ArithmeticDecoder& dec, std::uint8_t* item);
  void encode(ArithmeticEncoder& enc, const std::uint8_t* item);

 private:
  struct Fields {
    std::uint64_t offset = 0;
    std::uint32_t packetSize = 0;
    std::int32_t returnPoint = 0;
    std::int32_t x = 0;
    std::int32_t y = 0;
    std::int32_t z = 0;
    void load(const std::uint8_t* p);
    void store(std::uint8_t* p) const;
  };

  Fields last_;
  std::int32_t lastOffsetDiff_ = 0;
  std::uint32_t lastOffsetKind_ = 0;
  SymbolModel packetIndex_{256};
  SymbolModel offsetKind_[4] = {SymbolModel(4), SymbolModel(4), SymbolModel(4), SymbolModel(4)};
  IntegerCompressor offsetDiff_{32};
  IntegerCompressor packetSize_{32};
  IntegerCompressor returnPoint_{32};
  IntegerCompressor xyz_{32, 3};
};

}  // namespace pbpr::io::laz
