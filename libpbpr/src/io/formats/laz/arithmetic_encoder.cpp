#include "io/formats/laz/arithmetic_encoder.h"

namespace pbpr::io::laz {

void ArithmeticEncoder::propagateCarry() {
  // The interval never leaves [0, 1), so a carry stops at a byte of this
  // stream below 0xFF.
  std::size_t i = out_.size();
  while (i > start_) {
    --i;
    if (out_[i] != 0xFFu) {
      ++out_[i];
      return;
    }
    out_[i] = 0;
  }
}

void ArithmeticEncoder::done() {
  bool anotherByte = true;
  if (length_ > 2 * kCoderMinLength) {
    advanceBase(kCoderMinLength);
    length_ = kCoderMinLength >> 1;
  } else {
    advanceBase(kCoderMinLength >> 1);
    length_ = kCoderMinLength >> 9;
    anotherByte = false;
  }
  renormalize();
  out_.push_back(0);
  out_.push_back(0);
  if (anotherByte) out_.push_back(0);
}

}  // namespace pbpr::io::laz
