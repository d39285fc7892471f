#pragma once
// The adaptive models of LASzip's arithmetic coder (Amir Said's FastAC as
// LASzip adapts it): a binary model and a model of n symbols. Both start
// equiprobable and rescale their counts periodically, on a schedule that
// the encoder and the decoder share, so the two stay in step. The decoder
// and the encoder (arithmetic_decoder.h, arithmetic_encoder.h) read and
// update the fields directly.

#include <cstdint>
#include <vector>

namespace pbpr::io::laz {

/// Probabilities are fixed-point fractions of this many bits.
constexpr std::uint32_t kBitModelLengthShift = 13;
constexpr std::uint32_t kBitModelMaxCount = 1u << kBitModelLengthShift;
constexpr std::uint32_t kSymbolModelLengthShift = 15;
constexpr std::uint32_t kSymbolModelMaxCount = 1u << kSymbolModelLengthShift;

/// An adaptive model of one binary decision.
struct BitModel {
  BitModel() { reset(); }
  /// Back to equiprobable, with frequent updates.
  void reset();
  /// Rescales the probability of a 0 from the counts (every
  /// `bitsUntilUpdate` coded bits).
  void update();

  std::uint32_t bit0Prob = 0;  ///< P(0) in units of 2^-kBitModelLengthShift
  std::uint32_t bit0Count = 0;
  std::uint32_t bitCount = 0;
  std::uint32_t updateCycle = 0;
  std::uint32_t bitsUntilUpdate = 0;
};

/// An adaptive model of `symbols` symbols (2 to 2048). Models of more than
/// 4 symbols keep a table that narrows the decoder's search.
class SymbolModel {
 public:
  /// A fresh model. Throws CodecError for a symbol count outside [2, 2048].
  explicit SymbolModel(std::uint32_t symbols);
  /// Back to equiprobable counts.
  void reset();
  /// Recomputes the cumulative distribution (and the decoder's table) from
  /// the counts, halving them when their total passes kSymbolModelMaxCount.
  void update();

  std::uint32_t symbolCount = 0;  ///< 2 to 2048
  std::uint32_t lastSymbol = 0;
  std::uint32_t tableSize = 0;   ///< 0: no table (4 symbols or fewer)
  std::uint32_t tableShift = 0;  ///< distribution value >> tableShift = table index
  std::uint32_t totalCount = 0;
  std::uint32_t updateCycle = 0;
  std::uint32_t symbolsUntilUpdate = 0;
  std::vector<std::uint32_t> distribution;  ///< cumulative, in units of 2^-15
  std::vector<std::uint32_t> counts;
  std::vector<std::uint16_t> table;  ///< tableSize + 2 entries: first symbol per table slot

 private:
  struct Computed {};
  SymbolModel(std::uint32_t symbols, Computed);
  static const SymbolModel& fresh(std::uint32_t symbols);
};

}  // namespace pbpr::io::laz
