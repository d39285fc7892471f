#include "io/formats/laz/models.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <string>

#include "io/formats/laz/laz_codec.h"

namespace pbpr::io::laz {

void BitModel::reset() {
  bit0Count = 1;
  bitCount = 2;
  bit0Prob = 1u << (kBitModelLengthShift - 1);
  updateCycle = 4;
  bitsUntilUpdate = 4;
}

void BitModel::update() {
  bitCount += updateCycle;
  if (bitCount > kBitModelMaxCount) {
    bitCount = (bitCount + 1) >> 1;
    bit0Count = (bit0Count + 1) >> 1;
    if (bit0Count == bitCount) ++bitCount;
  }
  const std::uint32_t scale = 0x80000000u / bitCount;
  bit0Prob = (bit0Count * scale) >> (31 - kBitModelLengthShift);
  updateCycle = (5 * updateCycle) >> 2;
  if (updateCycle > 64) updateCycle = 64;
  bitsUntilUpdate = updateCycle;
}

SymbolModel::SymbolModel(std::uint32_t symbols) : SymbolModel(fresh(symbols)) {}

// Every chunk starts some two hundred models afresh, and a fresh model of n
// symbols is always the same: each size is computed once, then copied.
const SymbolModel& SymbolModel::fresh(std::uint32_t symbols) {
  if (symbols < 2 || symbols > (1u << 11)) {
    throw CodecError("a symbol model of " + std::to_string(symbols) +
                     " symbols (models have 2 to 2048)");
  }
  // Zero-initialised (static storage); filled once per size, kept to exit.
  static std::array<std::atomic<const SymbolModel*>, (1u << 11) + 1> models;
  std::atomic<const SymbolModel*>& slot = models[symbols];
  const SymbolModel* model = slot.load(std::memory_order_acquire);
  if (model != nullptr) return *model;
  auto made = std::unique_ptr<SymbolModel>(new SymbolModel(symbols, Computed{}));
  if (slot.compare_exchange_strong(model, made.get(), std::memory_order_acq_rel)) {
    return *made.release();
  }
  return *model;  // another thread stored its copy first
}

SymbolModel::SymbolModel(std::uint32_t symbols, Computed) : symbolCount(symbols) {
  lastSymbol = symbols - 1;
  if (symbols > 4) {
    // Four slots per symbol or more (LASzip's table has a quarter slot per
    // symbol): the search within a slot, the decoder's costliest step, is
    // then rare. Any resolution finds the same symbol.
    std::uint32_t tableBits = 2;
    while ((1u << tableBits) < symbols) ++tableBits;
    tableBits = std::min(tableBits + 2, kSymbolModelLengthShift);
    tableSize = 1u << tableBits;
    tableShift = kSymbolModelLengthShift - tableBits;
    table.assign(tableSize + 2, 0);
  }
  distribution.assign(symbols, 0);
  counts.assign(symbols, 0);
  reset();
}

void SymbolModel::reset() {
  totalCount = 0;
  updateCycle = symbolCount;
  for (auto& count : counts) count = 1;
  update();
  updateCycle = (symbolCount + 6) >> 1;
  symbolsUntilUpdate = updateCycle;
}

void SymbolModel::update() {
  totalCount += updateCycle;
  if (totalCount > kSymbolModelMaxCount) {
    totalCount = 0;
    for (auto& count : counts) {
      count = (count + 1) >> 1;
      totalCount += count;
    }
  }
  const std::uint32_t scale = 0x80000000u / totalCount;
  std::uint32_t sum = 0;
  std::uint32_t slot = 0;
  for (std::uint32_t k = 0; k < symbolCount; ++k) {
    distribution[k] = (scale * sum) >> (31 - kSymbolModelLengthShift);
    sum += counts[k];
    if (tableSize != 0) {
      const std::uint32_t w = distribution[k] >> tableShift;
      while (slot < w) table[++slot] = static_cast<std::uint16_t>(k - 1);
    }
  }
  if (tableSize != 0) {
    table[0] = 0;
    while (slot <= tableSize) table[++slot] = static_cast<std::uint16_t>(symbolCount - 1);
  }
  updateCycle = (5 * updateCycle) >> 2;
  const std::uint32_t maxCycle = (symbolCount + 6) << 3;
  if (updateCycle > maxCycle) updateCycle = maxCycle;
  symbolsUntilUpdate = updateCycle;
}

}  // namespace pbpr::io::laz
