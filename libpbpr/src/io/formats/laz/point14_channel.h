#pragma once
// The state of one scanner channel in the point14 coder (point14_coder.h),
// the same for the decoder and the encoder: the models of every layer and
// the last point of the channel with the predictions kept beside it. A
// channel starts from the point before its first one (another channel's
// last), with fresh models; the models of rarer contexts (return counts,
// classes, flag and user-data values) are made when first needed.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "io/formats/laz/integer_compressor.h"
#include "io/formats/laz/models.h"
#include "io/formats/laz/point14_fields.h"
#include "io/formats/laz/streaming_median.h"

namespace pbpr::io::laz::point14 {

/// A model made on first use (LASzip makes these lazily; a fresh model is
/// the same whenever it is made, so only the cost differs).
class LazyModel {
 public:
  SymbolModel& get(std::uint32_t symbols) {
    if (!model_) model_.emplace(symbols);
    return *model_;
  }

 private:
  std::optional<SymbolModel> model_;
};

/// GPS times as up to four sequences (interleaved flight lines or pulses):
/// each keeps its last time and last difference, and a point's time is a
/// multiple of its sequence's difference plus a corrector, or a switch to
/// another sequence, or a new sequence with the full 64-bit time.
struct GpsSequences {
  SymbolModel multi{kGpsMultiSymbols};  ///< multiplier of the last difference, or escapes
  SymbolModel zeroDiff{5};              ///< after a zero difference: 32-bit, new, or switch
  IntegerCompressor diff{32, 9};
  std::uint32_t last = 0;  ///< the sequence the last time belongs to
  std::uint32_t next = 0;  ///< the sequence a new one replaces
  std::array<std::uint64_t, 4> time{};
  std::array<std::int32_t, 4> lastDiff{};
  std::array<std::int32_t, 4> extremeCount{};  ///< multipliers out of range in a row
};

struct ChannelState {
  /// A channel starting from `from`. Its models are copied from fresh ones
  /// made once: making the ~250 models anew for each channel of each chunk
  /// costs about four times the copy.
  static std::unique_ptr<ChannelState> start(const Fields& from) {
    static const ChannelState fresh;
    auto c = std::make_unique<ChannelState>(fresh);
    c->last = from;
    c->last.gpsTimeChanged = false;
    c->lastZ.fill(from.z);
    c->lastIntensity.fill(from.intensity);
    c->gps.time[0] = from.gpsTime;
    return c;
  }

  Fields last;  ///< the channel's last point

  // channel, returns, X and Y
  std::array<SymbolModel, 8> changedValues{SymbolModel(128), SymbolModel(128), SymbolModel(128),
                                           SymbolModel(128), SymbolModel(128), SymbolModel(128),
                                           SymbolModel(128), SymbolModel(128)};
  SymbolModel scannerChannel{3};
  std::array<LazyModel, 16> numberOfReturns;  ///< by the last number of returns
  std::array<LazyModel, 16> returnNumber;     ///< by the last return number (GPS time changed)
  SymbolModel returnNumberGpsSame{13};
  IntegerCompressor dx{32, 2};
  IntegerCompressor dy{32, 22};
  std::array<StreamingMedian5, 12> xMedian;
  std::array<StreamingMedian5, 12> yMedian;

  IntegerCompressor z{32, 20};
  std::array<std::int32_t, 8> lastZ{};  ///< by return level

  std::array<LazyModel, 64> classification;  ///< by last class and single return
  std::array<LazyModel, 64> flags;           ///< by the last flags
  std::array<LazyModel, 64> userData;        ///< by the last user data / 4

  IntegerCompressor intensity{16, 4};
  std::array<std::uint16_t, 8> lastIntensity{};  ///< by first/last return and GPS change

  IntegerCompressor scanAngle{16, 2};
  IntegerCompressor pointSource{16};
  GpsSequences gps;
};

/// The context of a return number r of n: single (3), first (1), last (2)
/// or intermediate (0).
inline std::uint32_t returnPosition(std::uint32_t r, std::uint32_t n) {
  return (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u);
}

/// The contexts of the dy and z integer compressors from dx's and dy's k.
inline std::uint32_t yContext(std::uint32_t kx, std::uint32_t n) {
  return (n == 1 ? 1u : 0u) + (kx < 20 ? (kx & ~1u) : 20u);
}
inline std::uint32_t zContext(std::uint32_t kx, std::uint32_t ky, std::uint32_t n) {
  const std::uint32_t k = (kx + ky) / 2;
  return (n == 1 ? 1u : 0u) + (k < 18 ? (k & ~1u) : 18u);
}

}  // namespace pbpr::io::laz::point14
