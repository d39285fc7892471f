#pragma once
// LASzip's arithmetic decoder: 32-bit interval arithmetic, big-endian
// renormalisation one byte at a time. It reads a stream that
// ArithmeticEncoder (arithmetic_encoder.h) or LASzip wrote, through the
// models of models.h, and raw bits, bytes and integers between them.
//
// Truncated input: past the end of its buffer the decoder reads zero bytes,
// up to kDecoderPaddingBytes of them (what a writer that leaves out the
// encoder's final zero padding omits; decoding them gives what the padding
// would), then throws CodecError. It never reads outside its buffer.

#include <cstddef>
#include <cstdint>

#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/models.h"

namespace pbpr::io::laz {

constexpr std::uint32_t kCoderMinLength = 0x01000000u;
constexpr std::uint32_t kCoderMaxLength = 0xFFFFFFFFu;
/// Zero bytes the decoder reads past its buffer before it calls the stream
/// truncated (the encoder ends every stream with 4 bytes that finish the
/// interval, 2 or 3 of them zeros).
constexpr std::size_t kDecoderPaddingBytes = 4;

class ArithmeticDecoder {
 public:
  ArithmeticDecoder() = default;
  /// Starts decoding `data[0, size)`: reads the first 4 bytes.
  ArithmeticDecoder(const std::uint8_t* data, std::size_t size) { start(data, size); }

  void start(const std::uint8_t* data, std::size_t size) {
    next_ = data;
    end_ = data + size;
    overrun_ = 0;
    length_ = kCoderMaxLength;
    value_ = 0;
    for (int i = 0; i < 4; ++i) value_ = (value_ << 8) | nextByte();
  }

  std::uint32_t decodeBit(BitModel& m) {
    const std::uint32_t x = m.bit0Prob * (length_ >> kBitModelLengthShift);
    std::uint32_t bit;
    if (value_ < x) {
      bit = 0;
      length_ = x;
      ++m.bit0Count;
    } else {
      bit = 1;
      value_ -= x;
      length_ -= x;
    }
    if (length_ < kCoderMinLength) renormalize();
    if (--m.bitsUntilUpdate == 0) m.update();
    return bit;
  }

  std::uint32_t decodeSymbol(SymbolModel& m) {
    std::uint32_t sym;
    std::uint32_t x;
    std::uint32_t y = length_;
    const std::uint32_t* distribution = m.distribution.data();
    if (m.tableSize != 0) {
      length_ >>= kSymbolModelLengthShift;
      const std::uint32_t dv = value_ / length_;
      std::uint32_t t = dv >> m.tableShift;
      if (t > m.tableSize) t = m.tableSize;  // only a corrupt stream goes past
      sym = m.table[t];
      std::uint32_t n = m.table[t + 1] + 1;
      while (n > sym + 1) {
        const std::uint32_t k = (sym + n) >> 1;
        const bool above = distribution[k] > dv;
        n = above ? k : n;
        sym = above ? sym : k;
      }
      x = distribution[sym] * length_;
      if (sym != m.lastSymbol) y = distribution[sym + 1] * length_;
    } else {
      x = 0;
      sym = 0;
      length_ >>= kSymbolModelLengthShift;
      std::uint32_t n = m.symbolCount;
      std::uint32_t k = n >> 1;
      do {
        const std::uint32_t z = length_ * distribution[k];
        if (z > value_) {
          n = k;
          y = z;
        } else {
          sym = k;
          x = z;
        }
      } while ((k = (sym + n) >> 1) != sym);
    }
    value_ -= x;
    length_ = y - x;
    if (length_ < kCoderMinLength) renormalize();
    ++m.counts[sym];
    if (--m.symbolsUntilUpdate == 0) m.update();
    return sym;
  }

  /// One raw bit.
  std::uint32_t readBit() { return readRaw(1); }
  /// `bits` (1 to 32) raw bits.
  std::uint32_t readBits(std::uint32_t bits) {
    if (bits > 19) {
      const std::uint32_t low = readRaw(16);
      return (readBits(bits - 16) << 16) | low;
    }
    return readRaw(bits);
  }
  std::uint32_t readByte() { return readRaw(8); }
  std::uint32_t readShort() { return readRaw(16); }
  /// Low 16 bits first.
  std::uint32_t readInt() {
    const std::uint32_t low = readShort();
    return (readShort() << 16) | low;
  }
  /// Low 32 bits first.
  std::uint64_t readInt64() {
    const std::uint64_t low = readInt();
    return (static_cast<std::uint64_t>(readInt()) << 32) | low;
  }

  /// Bytes of the buffer not read yet.
  std::size_t bytesLeft() const { return static_cast<std::size_t>(end_ - next_); }
  /// Zero bytes read past the end of the buffer (at most kDecoderPaddingBytes).
  std::size_t overrun() const { return overrun_; }

 private:
  std::uint32_t readRaw(std::uint32_t bits) {
    length_ >>= bits;
    std::uint32_t sym = value_ / length_;
    // A corrupt stream can hold a value past the interval; clamp the symbol
    // to its bits so that callers get the range they asked for.
    if (bits < 32 && sym >> bits) sym = (1u << bits) - 1;
    value_ -= length_ * sym;
    if (length_ < kCoderMinLength) renormalize();
    return sym;
  }

  std::uint8_t nextByte() {
    if (next_ < end_) return *next_++;
    if (++overrun_ > kDecoderPaddingBytes) throw CodecError("the compressed data ends early");
    return 0;
  }

  void renormalize() {
    do {
      value_ = (value_ << 8) | nextByte();
      length_ <<= 8;
    } while (length_ < kCoderMinLength);
  }

  const std::uint8_t* next_ = nullptr;
  const std::uint8_t* end_ = nullptr;
  std::size_t overrun_ = 0;
  std::uint32_t value_ = 0;
  std::uint32_t length_ = kCoderMaxLength;
};

}  // namespace pbpr::io::laz
