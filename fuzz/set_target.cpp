// `--set key=value` overrides (pbpr::applyOverrides on the default style):
// the input's lines are the overrides, one each, as pbpr-batch passes
// them. An accepted set must leave a style that writes back and reads again
// to the same text (checkRoundTrip).
#include <pbpr/style.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    overrides.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  pbpr::fuzz::expectOnlyErrors("applyOverrides", [&] {
    pbpr::Style style;
    pbpr::applyOverrides(style, overrides);
    pbpr::fuzz::checkRoundTrip(style, "applyOverrides");
  });
  return 0;
}
