// Style JSON (pbpr::styleFromJson, what --style FILE and the viewer's
// presets go through). A style it accepts must also write back and read
// again to the same text (toJson, then styleFromJson): a preset saved by
// the viewer has to load; a difference is a finding like a crash.
#include <pbpr/style.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pbpr::fuzz::expectOnlyErrors("styleFromJson", [&] {
    const pbpr::Style style = pbpr::styleFromJson(text, "fuzz.json");
    pbpr::fuzz::checkRoundTrip(style, "styleFromJson");
  });
  return 0;
}
