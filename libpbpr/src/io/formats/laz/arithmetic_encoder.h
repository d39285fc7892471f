#pragma once
// LASzip's arithmetic encoder, the inverse of ArithmeticDecoder
// (arithmetic_decoder.h): the bytes it appends decode, with models in the
// same state, to the symbols, bits and raw values it was given, and are
// the bytes LASzip's encoder writes for them.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/models.h"

namespace pbpr::io::laz {

class ArithmeticEncoder {
 public:
  /// Appends the stream to `out` (what `out` holds already is kept).
  explicit ArithmeticEncoder(std::vector<std::uint8_t>& out) : out_(out), start_(out.size()) {}
  ArithmeticEncoder(const ArithmeticEncoder&) = delete;
  ArithmeticEncoder& operator=(const ArithmeticEncoder&) = delete;

  void encodeBit(BitModel& m, std::uint32_t bit) {
    const std::uint32_t x = m.bit0Prob * (length_ >> kBitModelLengthShift);
    if (bit == 0) {
      length_ = x;
      ++m.bit0Count;
    } else {
      advanceBase(x);
      length_ -= x;
    }
    if (length_ < kCoderMinLength) renormalize();
    if (--m.bitsUntilUpdate == 0) m.update();
  }

  /// `sym` must be below m.symbolCount.
  void encodeSymbol(SymbolModel& m, std::uint32_t sym) {
    const std::uint32_t* distribution = m.distribution.data();
    if (sym == m.lastSymbol) {
      const std::uint32_t x = distribution[sym] * (length_ >> kSymbolModelLengthShift);
      advanceBase(x);
      length_ -= x;
    } else {
      length_ >>= kSymbolModelLengthShift;
      const std::uint32_t x = distribution[sym] * length_;
      advanceBase(x);
      length_ = distribution[sym + 1] * length_ - x;
    }
    if (length_ < kCoderMinLength) renormalize();
    ++m.counts[sym];
    if (--m.symbolsUntilUpdate == 0) m.update();
  }

  void writeBit(std::uint32_t bit) { writeRaw(1, bit); }
  /// The low `bits` (1 to 32) bits of `value`.
  void writeBits(std::uint32_t bits, std::uint32_t value) {
    if (bits > 19) {
      writeRaw(16, value & 0xFFFFu);
      value >>= 16;
      bits -= 16;
    }
    writeRaw(bits, value);
  }
  void writeByte(std::uint32_t value) { writeRaw(8, value & 0xFFu); }
  void writeShort(std::uint32_t value) { writeRaw(16, value & 0xFFFFu); }
  void writeInt(std::uint32_t value) {
    writeShort(value & 0xFFFFu);
    writeShort(value >> 16);
  }
  void writeInt64(std::uint64_t value) {
    writeInt(static_cast<std::uint32_t>(value));
    writeInt(static_cast<std::uint32_t>(value >> 32));
  }

  /// Ends the stream: the bytes that settle the interval, then the zeros
  /// the decoder reads ahead. Nothing may be encoded after it.
  void done();

 private:
  void writeRaw(std::uint32_t bits, std::uint32_t value) {
    length_ >>= bits;
    advanceBase(value * length_);
    if (length_ < kCoderMinLength) renormalize();
  }

  void advanceBase(std::uint32_t x) {
    const std::uint32_t before = base_;
    base_ += x;
    if (before > base_) propagateCarry();
  }

  void propagateCarry();
  void renormalize() {
    do {
      out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
      base_ <<= 8;
      length_ <<= 8;
    } while (length_ < kCoderMinLength);
  }

  std::vector<std::uint8_t>& out_;
  std::size_t start_;  ///< where this stream begins in out_
  std::uint32_t base_ = 0;
  std::uint32_t length_ = kCoderMaxLength;
};

}  // namespace pbpr::io::laz
