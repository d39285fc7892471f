#include "io/formats/laz/integer_compressor.h"

#include <algorithm>
#include <limits>
#include <string>

namespace pbpr::io::laz {

IntegerCompressor::IntegerCompressor(std::uint32_t bits, std::uint32_t contexts,
                                     std::uint32_t bitsHigh, std::uint32_t range)
    : bitsHigh_(bitsHigh) {
  if (contexts == 0 || bitsHigh == 0 || bitsHigh > 11) {
    throw CodecError("an integer compressor of " + std::to_string(contexts) + " contexts and " +
                     std::to_string(bitsHigh) + " high bits");
  }
  if (range != 0) {
    corrRange_ = range;
    corrBits_ = 0;
    for (std::uint32_t r = range; r != 0; r >>= 1) ++corrBits_;
    if (corrRange_ == (1u << (corrBits_ - 1))) --corrBits_;
    corrMin_ = -static_cast<std::int32_t>(corrRange_ / 2);
    corrMax_ = static_cast<std::int32_t>(static_cast<std::int64_t>(corrMin_) + corrRange_ - 1);
  } else if (bits != 0 && bits < 32) {
    corrBits_ = bits;
    corrRange_ = 1u << bits;
    corrMin_ = -static_cast<std::int32_t>(corrRange_ / 2);
    corrMax_ = static_cast<std::int32_t>(static_cast<std::int64_t>(corrMin_) + corrRange_ - 1);
  } else {
    corrBits_ = 32;
    corrRange_ = 0;
    corrMin_ = std::numeric_limits<std::int32_t>::min();
    corrMax_ = std::numeric_limits<std::int32_t>::max();
  }
  bitModels_.reserve(contexts);
  for (std::uint32_t i = 0; i < contexts; ++i) bitModels_.emplace_back(corrBits_ + 1);
  correctors_.reserve(corrBits_);
  for (std::uint32_t i = 1; i <= corrBits_; ++i) {
    correctors_.emplace_back(1u << std::min(i, bitsHigh_));
  }
}

void IntegerCompressor::compress(ArithmeticEncoder& enc, std::int32_t pred, std::int32_t real,
                                 std::uint32_t context) {
  // Unsigned arithmetic: the difference wraps as the reference's int32 one does.
  auto corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) -
                                        static_cast<std::uint32_t>(pred));
  if (corr < corrMin_) {
    corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr) + corrRange_);
  } else if (corr > corrMax_) {
    corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr) - corrRange_);
  }
  writeCorrector(enc, corr, bitModels_[context]);
}

void IntegerCompressor::writeCorrector(ArithmeticEncoder& enc, std::int32_t c,
                                       SymbolModel& kModel) {
  // The tightest class [-(2^k - 1), 2^k] that holds c.
  std::uint32_t magnitude =
      c <= 0 ? 0u - static_cast<std::uint32_t>(c) : static_cast<std::uint32_t>(c) - 1;
  k_ = 0;
  while (magnitude != 0) {
    magnitude >>= 1;
    ++k_;
  }
  enc.encodeSymbol(kModel, k_);
  if (k_ == 0) {
    enc.encodeBit(corrector0_, static_cast<std::uint32_t>(c));
    return;
  }
  if (k_ >= 32) return;  // c is corrMin_, the class says it all
  // Into [0, 2^k): negatives by adding 2^k - 1, positives by subtracting 1.
  const std::uint32_t position =
      c < 0 ? static_cast<std::uint32_t>(c) + ((1u << k_) - 1) : static_cast<std::uint32_t>(c) - 1;
  SymbolModel& model = correctors_[k_ - 1];
  if (k_ <= bitsHigh_) {
    enc.encodeSymbol(model, position);
  } else {
    const std::uint32_t lowBits = k_ - bitsHigh_;
    enc.encodeSymbol(model, position >> lowBits);
    enc.writeBits(lowBits, position & ((1u << lowBits) - 1));
  }
}

}  // namespace pbpr::io::laz
