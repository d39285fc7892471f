#pragma once
// LASzip's integer compressor: an integer is coded as its difference from a
// prediction (the corrector), folded into the range of `bits` bits. The
// corrector's magnitude class k (the number of bits it needs) is a symbol
// of a per-context model; its position within the class is a symbol of a
// per-k model, where k is at most `bitsHigh`, and otherwise the top
// `bitsHigh` bits are a symbol and the rest are raw bits. k of the last
// integer (k()) is what the point items use as the next one's context.

#include <cstdint>
#include <vector>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/arithmetic_encoder.h"
#include "io/formats/laz/models.h"

namespace pbpr::io::laz {

class IntegerCompressor {
 public:
  /// Integers of `bits` bits (1 to 32; 32 codes any int32) with `contexts`
  /// contexts; `range` other than 0 limits the correctors to that range.
  explicit IntegerCompressor(std::uint32_t bits = 16, std::uint32_t contexts = 1,
                             std::uint32_t bitsHigh = 8, std::uint32_t range = 0);

  /// Decodes the integer predicted by `pred` in `context` (below contexts).
  std::int32_t decompress(ArithmeticDecoder& dec, std::int32_t pred, std::uint32_t context = 0) {
    const std::int32_t corrector = readCorrector(dec, bitModels_[context]);
    // Unsigned arithmetic: the sum wraps as the reference's int32 sum does.
    std::uint32_t real = static_cast<std::uint32_t>(pred) + static_cast<std::uint32_t>(corrector);
    if (static_cast<std::int32_t>(real) < 0) {
      real += corrRange_;
    } else if (real >= corrRange_) {
      real -= corrRange_;
    }
    return static_cast<std::int32_t>(real);
  }

  /// Encodes `real` predicted by `pred` in `context` (below contexts).
  void compress(ArithmeticEncoder& enc, std::int32_t pred, std::int32_t real,
                std::uint32_t context = 0);

  /// The magnitude class of the last integer coded or decoded.
  std::uint32_t k() const { return k_; }

 private:
  std::int32_t readCorrector(ArithmeticDecoder& dec, SymbolModel& kModel) {
    k_ = dec.decodeSymbol(kModel);
    if (k_ == 0) return static_cast<std::int32_t>(dec.decodeBit(corrector0_));
    if (k_ >= 32) return corrMin_;
    SymbolModel& position = correctors_[k_ - 1];
    std::uint32_t c;
    if (k_ <= bitsHigh_) {
      c = dec.decodeSymbol(position);
    } else {
      const std::uint32_t lowBits = k_ - bitsHigh_;
      c = dec.decodeSymbol(position) << lowBits;
      c |= dec.readBits(lowBits);
    }
    // [0, 2^(k-1)) holds -(2^k - 1) .. -2^(k-1); [2^(k-1), 2^k) holds 2^(k-1) + 1 .. 2^k.
    if (c >= (1u << (k_ - 1))) return static_cast<std::int32_t>(c + 1);
    return static_cast<std::int32_t>(c - ((1u << k_) - 1));
  }

  void writeCorrector(ArithmeticEncoder& enc, std::int32_t c, SymbolModel& kModel);

  std::uint32_t corrBits_ = 0;
  std::uint32_t corrRange_ = 0;  ///< 0 for 32 bits: no folding
  std::int32_t corrMin_ = 0;
  std::int32_t corrMax_ = 0;
  std::uint32_t bitsHigh_ = 8;
  std::uint32_t k_ = 0;
  std::vector<SymbolModel> bitModels_;   ///< per context: k
  BitModel corrector0_;                  ///< k = 0: the corrector is 0 or 1
  std::vector<SymbolModel> correctors_;  ///< k = 1 .. corrBits_: the position in the class
};

}  // namespace pbpr::io::laz
