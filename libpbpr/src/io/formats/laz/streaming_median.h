#pragma once
// LASzip's running median of the last five values (the prediction of a
// coordinate difference): an insertion into a sorted window of five that
// alternately drops the smallest and the largest value.

#include <array>
#include <cstdint>

namespace pbpr::io::laz {

class StreamingMedian5 {
 public:
  std::int32_t get() const { return values_[2]; }

  void add(std::int32_t v) {
    auto& s = values_;
    if (high_) {
      if (v < s[2]) {
        s[4] = s[3];
        s[3] = s[2];
        if (v < s[0]) {
          s[2] = s[1];
          s[1] = s[0];
          s[0] = v;
        } else if (v < s[1]) {
          s[2] = s[1];
          s[1] = v;
        } else {
          s[2] = v;
        }
      } else {
        if (v < s[3]) {
          s[4] = s[3];
          s[3] = v;
        } else {
          s[4] = v;
        }
        high_ = false;
      }
    } else {
      if (s[2] < v) {
        s[0] = s[1];
        s[1] = s[2];
        if (s[4] < v) {
          s[2] = s[3];
          s[3] = s[4];
          s[4] = v;
        } else if (s[3] < v) {
          s[2] = s[3];
          s[3] = v;
        } else {
          s[2] = v;
        }
      } else {
        if (s[1] < v) {
          s[0] = s[1];
          s[1] = v;
        } else {
          s[0] = v;
        }
        high_ = true;
      }
    }
  }

 private:
  std::array<std::int32_t, 5> values_{};
  bool high_ = true;
};

}  // namespace pbpr::io::laz
