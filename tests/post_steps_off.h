#pragma once
// The post-processing tests' starting point: every step off (no grain, no
// edge darkening, no quantisation, saturation 1), so that a test turns on
// the one it measures.
#include <pbpr/post.h>

namespace pbpr::test {

inline PostSettings postStepsOff() {
  PostSettings p;
  p.canvasGrain = false;
  p.edgeDarkening = false;
  p.quantizeLevels = 0;
  p.saturation = 1.0f;
  return p;
}

}  // namespace pbpr::test
